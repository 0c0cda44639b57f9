//! A model's stages as ISO 6336-1 method B sees them (`stiffness::dynamic_factor`): the
//! inputs of each stage and its resonance ratio at a mesh frequency.

use super::Model;
use crate::stage::{PerStage, Stage};
use crate::stiffness::dynamic_factor::{DynamicFactor, MethodBInput, method_b};

/// Method B's inputs for `stage`: `c' = k_t / b`, `c_ga = kbar / b`, the reference-circle load
/// of the stage's driving gear, and the deviations taken as the peak-to-peak static
/// transmission error `2 e_a` (the model's only geometric error); no tip relief.
pub fn method_b_input(model: &Model, stage: Stage) -> MethodBInput {
    let b_mm = model.params.face_width_mm;
    let per_width = |k: f64| k / (b_mm * 1e6);
    let wave = model.waves[stage];
    let f_t = model.driver_torque(stage) / model.gears[stage].driver.pitch_radius;
    let dev = 2.0 * model.params.te_amplitude_mm[stage] * 1e3;
    MethodBInput {
        contact_ratio: wave.contact_ratio,
        c_single: per_width(wave.k_t),
        c_mesh: per_width(wave.mean()),
        load_per_width: f_t / b_mm,
        f_pb_eff: dev,
        f_f_eff: dev,
        tip_relief: 0.0,
    }
}

/// Resonance ratio of `stage` at `omega`: `N = 2 pi f_mj / omega_Ej` with
/// `omega_Ej = sqrt(kbar_j / m_ej)` (ISO's `n_E1` from the reduced mass); stage I's equals
/// `Omega`, the others' are scaled by their mesh frequency and their own resonance.
pub fn resonance_ratio(model: &Model, stage: Stage, omega: f64) -> f64 {
    let kbar = model.mean_stiffness();
    let w_e = (kbar[stage] / model.m_e[stage]).sqrt();
    let mesh = model.mesh_frequency_ratios()[stage];
    omega * mesh * model.wn / w_e
}

/// `K_v` of every stage at `omega`.
pub fn dynamic_factors(model: &Model, omega: f64) -> PerStage<DynamicFactor> {
    model.teeth.map_stages(|stage, _| {
        method_b(
            resonance_ratio(model, stage, omega),
            &method_b_input(model, stage),
        )
    })
}

//! The theory read-out of a gear set: geometry, phasing, stiffness and linear modes in one
//! serialisable record (shared by `gearphase theory` and the dashboard).

use serde::Serialize;

use crate::model::{GeometryWarning, Model, Resonance, WarningKind};
use crate::stage::{Pair, PerStage, Shaft, Stage, gear_order};

/// Shaft-to-mesh torsional stiffness ratio below which the stages count as decoupled.
pub const DECOUPLED_RATIO: f64 = 0.05;

/// Everything `gearphase theory` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Theory {
    pub name: String,
    /// Teeth in gear order (JSON `[z1, z2, z3, z4]`).
    #[serde(with = "gear_order")]
    pub teeth: PerStage<Pair<u32>>,
    /// Contact ratio per stage as used (paper's formula unless `contact_ratio = "capped"`).
    pub contact_ratio: PerStage<f64>,
    pub contact_ratio_paper: PerStage<f64>,
    pub contact_ratio_capped: PerStage<f64>,
    pub gcd: u32,
    pub coprime: bool,
    /// Complete phasing range `g/z2` (stage-II mesh cycles).
    pub phase_range: f64,
    /// The same range as a relative angle of gear 3 against gear 2 \[deg\], `360 / lcm(z2, z3)`.
    pub phase_range_shaft_deg: f64,
    /// System period in stage-I mesh cycles `z2/g` (and stage-II cycles `z3/g`).
    pub system_period_mesh_cycles: u32,
    pub system_period_stage2_cycles: u32,
    pub mesh_ratio: f64,
    /// Single-pair and mean mesh stiffness per stage [N/m].
    pub k_t: PerStage<f64>,
    pub k_mean: PerStage<f64>,
    pub stiffness_method: String,
    /// Shaft stiffness [N m/rad].
    pub k_shaft: f64,
    /// `ks / min(kbar1 rb2^2, kbar2 rb3^2)`: how strongly the shaft couples the stages.
    pub shaft_coupling_ratio: f64,
    /// Gear inertias [kg m^2] in gear order.
    #[serde(with = "gear_order")]
    pub inertia: PerStage<Pair<f64>>,
    pub torque_in_nm: f64,
    pub torque_out_nm: f64,
    /// `wn = sqrt(kbar_1 / m_e1)` [rad/s].
    pub omega_n: f64,
    /// `w_k / wn`, ascending.
    pub natural_frequencies: Vec<f64>,
    /// Linear resonance predictions in Omega (ascending).
    pub resonances: Vec<Resonance>,
    pub warnings: Vec<GeometryWarning>,
}

impl Theory {
    pub fn new(model: &Model) -> Self {
        let ph = model.phasing;
        let modes = model.linear_modes();
        let kbar = model.mean_stiffness();
        // the shaft's gears: the driven one of stage I and the driver of stage II
        let (rb2, rb3) = (
            model.gears[Stage::I].driven.base_radius,
            model.gears[Stage::II].driver.base_radius,
        );
        let mesh_torsional = (kbar[Stage::I] * rb2 * rb2).min(kbar[Stage::II] * rb3 * rb3);
        let ks = model.shafts[Shaft::FIRST].stiffness;
        let coupling = ks / mesh_torsional;
        let mut warnings = model.warnings.clone();
        if coupling < DECOUPLED_RATIO {
            warnings.push(GeometryWarning {
                kind: WarningKind::SoftShaft,
                stage: None,
                gear: None,
                overshoot_mm: None,
                capped_contact_ratio: None,
                message: format!(
                    "the shaft is very soft (ks = {:.3e} N m/rad, {:.3} of the mesh torsional stiffness): \
                     the stages are nearly decoupled and the phase has little effect",
                    ks, coupling
                ),
                hint: None,
            });
        }
        Theory {
            name: model.params.name.clone(),
            teeth: model.teeth.clone(),
            contact_ratio: model.waves.map(|w| w.contact_ratio),
            contact_ratio_paper: model.contact_ratio_paper.clone(),
            contact_ratio_capped: model.contact_ratio_capped.clone(),
            gcd: ph.gcd(),
            coprime: ph.coprime(),
            phase_range: ph.phase_range(),
            phase_range_shaft_deg: ph.shaft_angle_range().to_degrees(),
            system_period_mesh_cycles: ph.system_period_cycles(),
            system_period_stage2_cycles: ph.system_period_stage2_cycles(),
            mesh_ratio: ph.mesh_ratio(),
            k_t: model.waves.map(|w| w.k_t),
            k_mean: kbar,
            stiffness_method: if model.params.kt.is_some() {
                "direct".into()
            } else {
                model.params.stiffness.to_string()
            },
            k_shaft: ks,
            shaft_coupling_ratio: coupling,
            inertia: model.inertia.clone(),
            torque_in_nm: model.torque_in,
            torque_out_nm: model.params.torque_out_nm,
            omega_n: model.wn,
            natural_frequencies: modes.natural_frequencies,
            resonances: modes.resonances,
            warnings,
        }
    }
}

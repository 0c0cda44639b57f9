//! The simulated dynamic-to-static mesh force ratio, what a designer compares with the ISO
//! dynamic factor `K_v` (`stiffness::dynamic_factor`).

use super::TimeSeries;
use crate::model::Model;
use crate::solve::{MeshSchedule, Phases};
use crate::stage::{PerStage, Stage};

/// The largest mesh force of each stage over the window divided by the static one:
/// dimensionless force `kappa_j f(u_j - e_j; beta_j)` against the static `F_j / (kbar_j b1)`
/// with `F_j` the stage's driver torque over its base radius (`F_1 = T_in / rb1`,
/// `F_2 = T_in (z2/z1) / rb3`).
pub fn mesh_force_ratio(model: &Model, series: &TimeSeries, phases: &Phases) -> PerStage<f64> {
    let sched = MeshSchedule::of(model, phases);
    let kbar = model.mean_stiffness();
    let b1 = model.params.backlash_mm[Stage::I] * 1e-3;
    // one pass over the samples, each sample's transmission errors computed once for all stages
    let mut max = PerStage::splat(model.teeth.len(), f64::MIN);
    for s in &series.samples {
        for (stage, m) in model.teeth.stages().zip(max.iter_mut()) {
            let j = stage.index();
            let e =
                model.te[j] * (2.0 * std::f64::consts::PI * sched.mesh_state(j, s.cycles)).sin();
            let beta = model.beta[stage];
            let d = s.mesh_displacement(stage) - e;
            *m = m.max(s.kappa[j] * model.contact_of(j, d).force_arg(d, beta));
        }
    }
    max.map_stages(|stage, &m| {
        let f_static =
            model.driver_torque(stage) / model.gears[stage].driver.base_radius / (kbar[stage] * b1);
        m / f_static
    })
}

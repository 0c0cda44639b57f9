//! Checks of the derived model: every SI quantity finite and positive, the dimensionless system
//! finite and well conditioned. Inputs inside their own ranges can still combine into a model
//! the integrators cannot run (a shaft 1e12 times stiffer than the meshes needs 1e6 substeps per
//! radian of the mesh modes); such models are refused here, by name (docs/limits.md).

use super::Model;
use crate::error::{Error, Hint, Result, require_non_negative, require_positive};
use crate::numfmt::num;

/// Allowed natural frequencies `w_k / wn` of the linear modes: a stiffness ratio of 1e6 either
/// way between the shaft, the two meshes and the inertias.
pub const NATURAL_FREQUENCY_RANGE: (f64, f64) = (1e-3, 1e3);

/// Largest static deflection `|u|` in half clearances: a hundredth of the solver's divergence
/// limit (`solve::DIVERGENCE_LIMIT`), so the dynamics around it has room before a state counts
/// as diverged.
pub const MAX_STATIC_DEFLECTION: f64 = 1e4;

/// What the coordinate `x_i` of a mode is made of, for the messages (`i` 0-based in
/// `(x_m1, x_s1, x_m2, ...)`, of a train of `stages`).
fn coordinate(i: usize, stages: usize) -> String {
    let stage = i / 2 + 1;
    if i.is_multiple_of(2) {
        format!(
            "the stage-{} mesh (kt, module, face width, inertias I{}, I{})",
            crate::stage::Stage::at(stage - 1).roman(),
            2 * stage - 1,
            2 * stage
        )
    } else {
        let which = if stages == 2 {
            "the intermediate shaft".to_string()
        } else {
            format!("intermediate shaft {stage}")
        };
        format!(
            "{which} (ks or shaft diameter and length, inertias I{}, I{})",
            2 * stage,
            2 * stage + 1
        )
    }
}

/// Refuse a model with a non-finite, non-positive or ill-conditioned derived quantity.
pub(super) fn check_derived(m: &Model) -> Result<()> {
    for (i, g) in m.gears.gears().enumerate() {
        require_positive(&format!("gear {} base radius [m]", i + 1), g.base_radius)?;
    }
    for (i, v) in m.inertia.gears().enumerate() {
        require_positive(&format!("inertia I{} [kg m^2]", i + 1), *v)?;
    }
    let kbar = m.mean_stiffness();
    for stage in m.teeth.stages() {
        require_positive(
            &format!("mean mesh stiffness stage {stage} [N/m]"),
            kbar[stage],
        )?;
        require_positive(&format!("equivalent mass stage {stage} [kg]"), m.m_e[stage])?;
        require_non_negative(
            &format!("mesh damping stage {stage} [N s/m]"),
            m.c_mesh[stage],
        )?;
    }
    for torsion in m.shafts.iter() {
        require_positive("shaft stiffness ks [N m/rad]", torsion.stiffness)?;
        require_non_negative("shaft damping [N m s/rad]", torsion.damping)?;
    }
    require_positive("omega_n [rad/s]", m.wn)?;
    let dimensionless =
        m.k.iter()
            .chain(m.c.iter())
            .flatten()
            .chain(m.p.iter())
            .chain(m.beta.iter())
            .chain(m.te.iter());
    if let Some(v) = dimensionless.copied().find(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "dimensionless model",
            v,
            "every stiffness, damping and force term must be finite: the inputs differ by too \
             many orders of magnitude (docs/limits.md)",
        ));
    }
    check_modes(m)?;
    check_static(m)
}

/// Every natural frequency inside [`NATURAL_FREQUENCY_RANGE`], named by the part it moves most.
fn check_modes(m: &Model) -> Result<()> {
    let modes = m.linear_modes();
    let kd = m.coordinate_stiffness();
    let (lo, hi) = NATURAL_FREQUENCY_RANGE;
    for (k, (&w, shape)) in modes
        .natural_frequencies
        .iter()
        .zip(&modes.shapes)
        .enumerate()
    {
        if w.is_finite() && (lo..=hi).contains(&w) {
            continue;
        }
        // the part storing most of the mode's strain energy, kd_i x_i^2
        let part = (0..m.dof())
            .max_by(|&a, &b| {
                let e = |i: usize| kd[i] * shape[i] * shape[i];
                e(a).total_cmp(&e(b))
            })
            .unwrap_or(0);
        let side = if w.is_finite() && w < lo {
            "too soft"
        } else {
            "too stiff"
        };
        return Err(Error::invalid(
            &format!("natural frequency {} (w/omega_n)", k + 1),
            num(w),
            &format!(
                "must lie in [{}, {}]: {} is {side} against the rest of the train \
                 (a stiffness ratio beyond 1e6; docs/limits.md)",
                num(lo),
                num(hi),
                coordinate(part, m.stages())
            ),
        ));
    }
    Ok(())
}

/// The static equilibrium finite and within [`MAX_STATIC_DEFLECTION`] half clearances.
fn check_static(m: &Model) -> Result<()> {
    let y = m.static_displacement();
    let worst = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if worst.is_finite() && worst <= MAX_STATIC_DEFLECTION {
        return Ok(());
    }
    Err(Error::invalid(
        "static deflection (half backlashes)",
        num(worst),
        &format!(
            "must be at most {}: the load deflects the teeth by that many stage-I half \
             backlashes (docs/limits.md)",
            num(MAX_STATIC_DEFLECTION)
        ),
    )
    .hinted([Hint::LargerBacklash, Hint::SmallerTorque]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_static_bound_leaves_the_dynamics_room_below_divergence() {
        assert_eq!(MAX_STATIC_DEFLECTION, crate::solve::DIVERGENCE_LIMIT * 1e-2);
        assert_eq!(NATURAL_FREQUENCY_RANGE.1, crate::solve::MAX_OMEGA);
    }
}

//! The assembly instruction for a phase: how far to turn gear 3 against gear 2 on the
//! intermediate shaft (docs/design-explorer.md, "The assembly instruction", with the sign
//! convention).
//!
//! Turning gear 3 by `theta` against gear 2 changes the phase by `z3 theta / (2 pi)` stage-II
//! mesh cycles (docs/model.md section 2.1), so phase `phi` is `theta = 2 pi phi / z3`: `360 phi
//! / z3` degrees, or `phi` tooth pitches of gear 3 (one stage-II mesh cycle is one tooth).

use serde::Serialize;

use crate::phase::TwoStagePhasing;

/// Phase `phi` as an angle of gear 3 against gear 2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Assembly {
    /// The phase \[stage-II mesh cycles\], in `[0, g/z2)`.
    pub phase: f64,
    /// The angle of gear 3 against gear 2 on the shaft \[deg\], forward (in the sense the
    /// intermediate shaft turns) from the reference position.
    pub gear3_degrees: f64,
    /// The same angle in tooth pitches of gear 3.
    pub gear3_teeth: f64,
    /// The angle that gives the same system again, `360 / lcm(z2, z3)` \[deg\]: any multiple of
    /// it may be added.
    pub repeat_degrees: f64,
}

/// The instruction for `phase` on a train with `phasing`.
pub fn assembly(phasing: &TwoStagePhasing, phase: f64) -> Assembly {
    let phase = phasing.canonical(phase);
    Assembly {
        phase,
        gear3_degrees: 360.0 * phase / phasing.z3 as f64,
        gear3_teeth: phase,
        repeat_degrees: phasing.shaft_angle_range().to_degrees(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ratio1 (12/24/12/24): phi 0.25 is a quarter tooth of the 12-tooth gear 3, 7.5 deg; the
    /// phasing range 0.5 is 15 deg, 360 / lcm(24, 12).
    #[test]
    fn angles_by_hand() {
        let p = TwoStagePhasing::new([12, 24, 12, 24]);
        let a = assembly(&p, 0.25);
        assert_eq!(a.gear3_teeth, 0.25);
        assert!((a.gear3_degrees - 7.5).abs() < 1e-12);
        assert!((a.repeat_degrees - 15.0).abs() < 1e-12);
        // turning back by the formula of docs/model.md 2.1 gives the phase
        assert!((p.phase_of_shaft_angle(a.gear3_degrees.to_radians()) - 0.25).abs() < 1e-12);
    }
}

//! A point of a branch: the orbit at one parameter value, measured, and its stability count.

use nalgebra::Complex;

use super::system::{Linearised, state};
use crate::error::Result;
use crate::measure::Impact;
use crate::orbit::{Floquet, Graze, Orbit, measure};
use crate::solve::OperatingPoint;
use crate::stage::PerStage;

/// One orbit on a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// The continuation parameter's value (Omega or phi).
    pub parameter: f64,
    pub point: OperatingPoint,
    pub orbit: Orbit,
    /// RMS about the mean of each stage's mesh velocity over one orbit period.
    pub rms: PerStage<f64>,
    pub impact: PerStage<Impact>,
}

impl BranchPoint {
    /// The orbit of a converged linearisation, measured over one period.
    pub fn of(lin: &mut Linearised, period_multiple: u32, iterations: u32) -> Result<Self> {
        let y = state(&lin.x);
        let record = measure(&mut lin.map, y)?;
        let monodromy = lin.image.monodromy.expect("mapped with the monodromy");
        let orbit = Orbit {
            state: y,
            period_multiple,
            period_cycles: lin.map.cycles() as u32,
            residual: lin.residual,
            newton_iterations: iterations,
            monodromy,
            floquet: Floquet::of(&monodromy),
            slowest_crossing: lin.image.slowest_crossing,
        };
        Ok(BranchPoint {
            parameter: lin.x[6],
            point: lin.map.operating_point(),
            orbit,
            rms: record.rms,
            impact: record.impact,
        })
    }

    /// Multipliers outside the unit circle.
    pub fn unstable_count(&self) -> usize {
        self.orbit
            .floquet
            .multipliers
            .iter()
            .filter(|m| m.norm() > 1.0)
            .count()
    }

    /// The multiplier nearest the unit circle.
    pub fn nearest_unit(&self) -> Complex<f64> {
        *self
            .orbit
            .floquet
            .multipliers
            .iter()
            .min_by(|a, b| (a.norm() - 1.0).abs().total_cmp(&(b.norm() - 1.0).abs()))
            .expect("six multipliers")
    }

    pub fn stable(&self) -> bool {
        self.orbit.floquet.stable
    }

    pub fn max_multiplier(&self) -> f64 {
        self.orbit.floquet.max_modulus()
    }

    /// The slowest backlash-boundary crossing of the orbit.
    pub fn slowest_crossing(&self) -> Option<Graze> {
        self.orbit.slowest_crossing
    }
}

//! A point of a branch: the orbit at one parameter value, measured, and its stability count.

use nalgebra::Complex;

use super::system::{Linearised, System};
use crate::error::Result;
use crate::measure::{Impact, Recorder};
use crate::orbit::{Floquet, Graze, Orbit};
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
    /// The orbit of a converged linearisation, measured over one period (each leg from its
    /// own start, as the orbit was shot).
    pub fn of(sys: &System, lin: &mut Linearised, iterations: u32) -> Result<Self> {
        let y = sys.leg_state(&lin.z, 0);
        let legs: Vec<(f64, f64, [f64; 6])> = (0..sys.legs())
            .map(|i| (sys.bounds[i], sys.bounds[i + 1], sys.leg_state(&lin.z, i)))
            .collect();
        let map = &mut lin.map;
        let settings = map.settings().clone();
        let mut rec = Recorder::new(
            map.model(),
            map.operating_point(),
            0.0,
            map.cycles() as u64,
            map.system_period(),
            &settings,
        );
        let last = map.observe_legs(&legs, &mut rec)?;
        let record = rec.finish(last, 0);
        let monodromy = lin.monodromy();
        let orbit = Orbit {
            state: y,
            period_multiple: sys.period_multiple,
            period_cycles: lin.map.cycles() as u32,
            residual: lin.residual,
            newton_iterations: iterations,
            monodromy,
            floquet: Floquet::of(&monodromy),
            slowest_crossing: lin.slowest_crossing(),
        };
        Ok(BranchPoint {
            parameter: lin.z[sys.dim() - 1],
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

    /// The multiplier nearest +1 (a fold's).
    pub fn nearest_plus_one(&self) -> Complex<f64> {
        let one = Complex::new(1.0, 0.0);
        *self
            .orbit
            .floquet
            .multipliers
            .iter()
            .min_by(|a, b| (*a - one).norm().total_cmp(&(*b - one).norm()))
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

//! Periodic orbits by shooting, and their Floquet stability.
//!
//! A steady state is a fixed point of the period map `P` over `k` system periods: Newton on
//! `P(y0) - y0 = 0` (`newton`) with the exact monodromy `dP/dy0` as Jacobian
//! (`monodromy`: the ordered product of the segments' exponentials, the saltation matrices
//! being the identity for this continuous force law), propagated by the exact engine
//! (`period_map`). The monodromy's eigenvalues are the Floquet multipliers (`floquet`).
//! The method and the checks are in docs/orbits.md.

pub mod continuation;
mod error;
mod floquet;
mod measure;
mod monodromy;
mod newton;
mod period_map;

pub use error::OrbitError;
pub use floquet::{Critical, Floquet};
pub use measure::{measure, measure_over};
pub use monodromy::Graze;
pub use newton::scaled_residual;
pub use period_map::{MapImage, PeriodMap};

use nalgebra::Matrix6;

use crate::error::Error;
use crate::model::Model;
use crate::solve::{OperatingPoint, SolveSettings};

/// Settings of the shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitSettings {
    /// System periods per orbit `k` (1; 2, 4, ... for period-doubled orbits).
    pub period_multiple: u32,
    /// Newton stops at this scaled residual ([`scaled_residual`]).
    pub tolerance: f64,
    pub max_iterations: u32,
    /// A boundary crossing slower than this (`|d(x - e)/dtau|`, half clearances per tau) on
    /// the converged orbit counts as grazing.
    pub grazing_velocity: f64,
}

impl Default for OrbitSettings {
    fn default() -> Self {
        OrbitSettings {
            period_multiple: 1,
            tolerance: 1e-10,
            max_iterations: 40,
            grazing_velocity: 1e-6,
        }
    }
}

impl OrbitSettings {
    pub fn validate(&self) -> Result<(), Error> {
        // beyond 1024 periods a period-doubling cascade has long turned chaotic, and each
        // Newton step would integrate the monodromy over as many periods
        if !(1..=1024).contains(&self.period_multiple) {
            return Err(Error::invalid(
                "period_multiple",
                self.period_multiple,
                "must be a whole number >= 1 and <= 1024 (system periods per orbit)",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(Error::invalid(
                "orbit tolerance",
                self.tolerance,
                "must be a finite number > 0",
            ));
        }
        if !(self.grazing_velocity.is_finite() && self.grazing_velocity >= 0.0) {
            return Err(Error::invalid(
                "grazing velocity",
                self.grazing_velocity,
                "must be a finite number >= 0",
            ));
        }
        Ok(())
    }
}

/// A periodic orbit found by shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    /// The state at the start of a system period, `[u1, u2, u3, u1', u2', u3']`.
    pub state: [f64; 6],
    pub period_multiple: u32,
    /// The orbit's period in stage-I mesh cycles (`k` system periods).
    pub period_cycles: u32,
    /// Scaled residual at `state` ([`scaled_residual`]).
    pub residual: f64,
    pub newton_iterations: u32,
    /// `dP/dy0` at `state`.
    pub monodromy: Matrix6<f64>,
    pub floquet: Floquet,
    /// The slowest backlash-boundary crossing on the orbit (none without contact changes).
    pub slowest_crossing: Option<Graze>,
}

/// The periodic orbit of `model` at `op` near `start` (a state at the start of a system
/// period), by damped Newton on the period map. `solve` gives the exact engine's sample grid.
pub fn shoot(
    model: &Model,
    op: OperatingPoint,
    start: [f64; 6],
    settings: &OrbitSettings,
    solve: &SolveSettings,
) -> Result<Orbit, OrbitError> {
    settings.validate()?;
    PeriodMap::new(model, op, settings.period_multiple, solve)?.shoot(start, settings)
}

impl PeriodMap<'_> {
    /// [`shoot`] on this map (to measure the orbit on it afterwards).
    pub fn shoot(
        &mut self,
        start: [f64; 6],
        settings: &OrbitSettings,
    ) -> Result<Orbit, OrbitError> {
        settings.validate()?;
        let map = self;
        let done = newton::solve(map, start, settings.tolerance, settings.max_iterations)?;
        let monodromy = done
            .image
            .monodromy
            .expect("Newton maps with the monodromy");
        if let Some(g) = done.image.slowest_crossing
            && g.relative_velocity.abs() < settings.grazing_velocity
        {
            return Err(OrbitError::Grazing {
                stage: g.stage,
                cycles: g.cycles,
                relative_velocity: g.relative_velocity,
                tolerance: settings.grazing_velocity,
            });
        }
        Ok(Orbit {
            state: done.state,
            period_multiple: settings.period_multiple,
            period_cycles: map.cycles() as u32,
            residual: done.residual,
            newton_iterations: done.iterations,
            monodromy,
            floquet: Floquet::of(&monodromy),
            slowest_crossing: done.image.slowest_crossing,
        })
    }
}

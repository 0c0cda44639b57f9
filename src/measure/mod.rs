//! Measurements on the steady-state response (docs/model.md sections 6 and 7): RMS, impact regime,
//! periodicity, spectrum and the optimal-phase rule.

mod approach;
mod force;
mod march;
pub mod objective;
mod optimal;
mod poincare;
mod record;
mod spectrum;
mod verdict;

pub use force::mesh_force_ratio;
pub(crate) use march::record_whole;
pub use march::{march, march_on};
pub(crate) use optimal::optimal_with_tolerance;
pub use optimal::{OptimalPhase, PhaseWorth, find_optimal_phases, find_optimal_phases_on};
pub use poincare::{POINCARE_TOLERANCE, poincare_period, section_mismatch};
pub use record::{Impact, Recorder, SteadyState, TimeSeries};
pub use spectrum::{Spectrum, SpectrumAnalyzer, mesh_harmonics};
pub use verdict::{
    MAX_SETTLING_PERIOD, MIN_VERDICT_POINTS, SETTLING_RATIO, SteadyVerdict, Verdict, VerdictCounts,
    steady_verdict,
};

/// Root mean square about the mean, `sqrt(mean((x - mean x)^2))`.
pub fn rms_about_mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

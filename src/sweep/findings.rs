//! What an optimal-phase distribution over Omega says about a gear set, in numbers: the
//! comparison's findings (`gearphase compare` states them per set; docs/paper-compare/).

use serde::Serialize;

use super::maps::{OptimalDistribution, PhaseStats, resonance_peaks};
use crate::model::Resonance;

/// Prominence, as a fraction of the peak, a maximum of the max-over-phi curve needs to count as
/// a resonance peak ([`resonance_peaks`]).
pub const PEAK_PROMINENCE: f64 = 0.1;

/// What choosing the phase is worth over an Omega band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Findings {
    /// Lowest Omega from which on, to the band's top, the phase has no effect; `None` when it
    /// still has one at the top.
    pub critical_omega: Option<f64>,
    /// The reduction `(max - min)/max` over phi as a fraction, averaged over Omega; where
    /// several responses were found at an Omega, the largest on one response alone
    /// ([`PhaseStats::phase_effect`]: a jump between responses is not the phase's effect).
    pub mean_reduction: f64,
    /// The Omega where the phase is worth the most ([`PhaseStats::phase_effect`]), and its
    /// worth there (the last of equal largest).
    pub most: PhaseStats,
    /// Means over Omega of the max and min RMS over phi and of the number of optimal phases.
    pub mean_rms_max: f64,
    pub mean_rms_min: f64,
    pub mean_optimal_count: f64,
    /// The resonance peaks of the max-over-phi curve, ascending in Omega.
    pub peaks: Vec<Peak>,
}

/// A resonance peak of the max-over-phi curve: the worth of the phase there and the linear
/// resonance nearest in Omega.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    pub stats: PhaseStats,
    pub nearest: Option<Resonance>,
}

impl Findings {
    /// The findings of `dist`, its peaks matched to the nearest of `resonances` (the linear
    /// prediction, `Model::linear_modes`); `None` for an empty band.
    pub fn of(dist: &OptimalDistribution, resonances: &[Resonance]) -> Option<Self> {
        let st = &dist.per_omega;
        let n = st.len() as f64;
        let mean = |f: &dyn Fn(&PhaseStats) -> f64| st.iter().map(f).sum::<f64>() / n;
        // the last of equal maxima, as `Iterator::max_by` picks it
        let most = st
            .iter()
            .max_by(|a, b| a.phase_effect().total_cmp(&b.phase_effect()))?;
        let peaks = resonance_peaks(st, PEAK_PROMINENCE)
            .into_iter()
            .map(|i| {
                let p = &st[i];
                let nearest = resonances
                    .iter()
                    .min_by(|a, b| {
                        (a.omega - p.omega)
                            .abs()
                            .total_cmp(&(b.omega - p.omega).abs())
                    })
                    .copied();
                Peak {
                    stats: p.clone(),
                    nearest,
                }
            })
            .collect();
        Some(Findings {
            critical_omega: dist.critical_omega,
            mean_reduction: mean(&|p| p.phase_effect()),
            most: most.clone(),
            mean_rms_max: mean(&|p| p.worth.rms_max),
            mean_rms_min: mean(&|p| p.worth.rms_min),
            mean_optimal_count: mean(&|p| p.worth.optimal.len() as f64),
            peaks,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::Verdict;
    use crate::stage::{PerStage, Stage};
    use crate::sweep::{Direction, SweepRow, optimal_distribution};

    const RANGE: f64 = 0.5;
    const PHASES: usize = 8;

    /// A hand-built map: at Omega `w_k` the RMS over phi is `a_k + b_k cos(2 pi phi / range)`,
    /// whose max and min over the grid are `a_k +- b_k` (the grid holds phi = 0 and range/2),
    /// reached at phi = 0 and phi = range/2.
    fn map(omegas: &[f64], a: &[f64], b: &[f64]) -> OptimalDistribution {
        let phases: Vec<f64> = (0..PHASES)
            .map(|i| RANGE * i as f64 / PHASES as f64)
            .collect();
        let mut rows = Vec::new();
        for (io, &w) in omegas.iter().enumerate() {
            for (ip, &phi) in phases.iter().enumerate() {
                let rms = a[io] + b[io] * (std::f64::consts::TAU * phi / RANGE).cos();
                rows.push(SweepRow {
                    omega: w,
                    phi,
                    rms: PerStage::from([rms, rms]),
                    impact: PerStage::from([Some(crate::measure::Impact::None); 2]),
                    direction: Direction::Independent,
                    start: 0,
                    found_by: 1,
                    periodic: true,
                    steady: crate::steady::SteadyPath::March,
                    verdict: Verdict::Periodic,
                    period_mesh_cycles: None,
                    stable: None,
                    max_multiplier: None,
                    final_state: None,
                    i_omega: io,
                    i_phi: ip,
                });
            }
        }
        optimal_distribution(
            &rows,
            omegas,
            &phases,
            RANGE,
            Direction::Independent,
            Stage::I,
            0.01,
        )
        .unwrap()
    }

    fn resonance(omega: f64) -> Resonance {
        Resonance {
            mode: 1,
            stage: Stage::I,
            harmonic: 1,
            omega,
        }
    }

    /// Reductions `2 b / (a + b)` by hand: 0.2/1.1, 1.0/1.5, 0.4/1.2 and 0 (b = 0: no effect,
    /// from there to the top of the band the critical Omega); the most at the second Omega with
    /// best phase range/2 and worst 0; the max-over-phi curve 1.1, 1.5, 1.2, 1.0 peaks at the
    /// second Omega, nearest the resonance at 0.55.
    #[test]
    fn findings_of_a_hand_built_map() {
        let omegas = [0.4, 0.6, 0.8, 1.0];
        let (a, b) = ([1.0, 1.0, 1.0, 1.0], [0.1, 0.5, 0.2, 0.0]);
        let f = Findings::of(
            &map(&omegas, &a, &b),
            &[resonance(0.3), resonance(0.55), resonance(0.9)],
        )
        .unwrap();
        let reductions = [0.2 / 1.1, 1.0 / 1.5, 0.4 / 1.2, 0.0];
        let mean = reductions.iter().sum::<f64>() / 4.0;
        assert!(
            (f.mean_reduction - mean).abs() < 1e-12,
            "{}",
            f.mean_reduction
        );
        assert_eq!(f.critical_omega, Some(1.0));
        assert_eq!(f.most.omega, 0.6);
        assert!((f.most.worth.reduction() - reductions[1]).abs() < 1e-12);
        assert_eq!(
            (f.most.worth.best_phase, f.most.worth.worst_phase),
            (RANGE / 2.0, 0.0)
        );
        assert!((f.mean_rms_max - (1.1 + 1.5 + 1.2 + 1.0) / 4.0).abs() < 1e-12);
        assert!((f.mean_rms_min - (0.9 + 0.5 + 0.8 + 1.0) / 4.0).abs() < 1e-12);
        // one optimal phase (the minimum at range/2) where the phase has an effect
        assert!((f.mean_optimal_count - 0.75).abs() < 1e-12);
        assert_eq!(f.peaks.len(), 1);
        let peak = &f.peaks[0];
        assert_eq!(peak.stats.omega, 0.6);
        assert_eq!(peak.nearest.map(|r| r.omega), Some(0.55));
    }

    /// Where the phase matters at the top of the band there is no critical Omega, and a
    /// monotone max curve has no peak.
    #[test]
    fn no_critical_omega_and_no_peak_on_a_rising_curve() {
        let omegas = [0.5, 1.0, 1.5];
        let f = Findings::of(&map(&omegas, &[1.0, 2.0, 3.0], &[0.1, 0.3, 0.2]), &[]).unwrap();
        assert_eq!(f.critical_omega, None);
        // max over phi 1.1, 2.3, 3.2: rising
        assert!(f.peaks.is_empty());
        // reductions 0.2/1.1, 0.6/2.3, 0.4/3.2
        assert_eq!(f.most.omega, 1.0);
    }
}

//! One steady-state verdict for every front end (docs/verdict.md): periodic with a period in
//! stage-I mesh cycles, not settled (the transient was too short), not periodic, or
//! undetermined (the record is too short to tell the last two apart).

use serde::Serialize;

use super::SteadyState;
use super::approach::{Approach, linear_approach};
use super::poincare::{POINCARE_TOLERANCE, poincare_period, section_mismatch};
use crate::choices::Steady;
use crate::error::Hint;

/// Largest period, in system periods, tried when telling a settling response from a
/// non-periodic one (period doublings 1, 2, 4, 8 and everything between).
pub const MAX_SETTLING_PERIOD: usize = 8;
/// A response is still settling when the section's largest mismatch falls from each quarter of
/// the record to the next and the last quarter's is below this fraction of the first's: it
/// decays, so a longer transient will find the period. A quasi-periodic or chaotic response
/// keeps its mismatch from window to window. (A slow decay, e.g. ratio1 at Omega 2.0, phi
/// 0.4, loses only a third per half record.)
pub const SETTLING_RATIO: f64 = 0.8;
/// Fewest Poincare points for the quarter-by-quarter comparison (four mismatches at `p = 1`).
pub const MIN_SECTION_POINTS: usize = 5;
/// Fewest Poincare points on which a section that neither repeats nor visibly decays is called
/// `not-periodic`; a shorter one is `undetermined`. On fewer a slow approach with a complex
/// multiplier does not fall quarter by quarter: the set 19/48/17/53 at Omega 1.86 (system
/// period 48 cycles) reads "not periodic" on 5 and 8 points after 3360 cycles and repeats
/// after 5000 (docs/verdict.md). 8 is the section of a default record of a 25-cycle system
/// period (ratio2), whose "not periodic" cells hold at ten times their transient.
pub const MIN_VERDICT_POINTS: usize = 8;
/// Sections shorter than this on which a linear approach fits are `undetermined`: so few
/// points fit a slow spiral and a quasi-periodic curve alike (docs/verdict.md).
pub const MAX_UNCONFIRMED_FIT_POINTS: usize = 32;
/// Factor on the extra transient the decay rate asks for (see `suggest_transient`).
pub const SUGGESTION_MARGIN: f64 = 1.5;
/// Largest transient the hint suggests [stage-I cycles]; slower decays say "at least" this.
pub const MAX_SUGGESTED_TRANSIENT: u64 = 100_000;

crate::spelling::spelled! {
    /// What the record is (JSON/CSV key `verdict`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    #[strum(serialize_all = "kebab-case")]
    pub enum Verdict for "verdict" {
        /// The Poincare section repeats: a periodic steady state.
        Periodic,
        /// No repetition yet, but the mismatch decays: the transient was too short.
        NotSettled,
        /// No repetition and no decay: quasi-periodic or chaotic (the RMS is a window average).
        NotPeriodic,
        /// No repetition on a section too short to show a decay ([`MIN_VERDICT_POINTS`]): a
        /// slow approach and a response that never repeats look alike there.
        Undetermined,
        /// The start grew without bound (the solver's divergence limit): no steady state and
        /// no RMS. Set by the grid and sweep runners, never by [`steady_verdict`].
        Diverged,
    }
}

/// The verdict on one steady-state record, with what it rests on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyVerdict {
    pub verdict: Verdict,
    /// The response's period in stage-I mesh cycles (a multiple of the system period), or
    /// `None` when it is not periodic.
    pub period_mesh_cycles: Option<u32>,
    /// Largest relative mismatch of the section with itself one period later over the record's
    /// second half, at the best period tried (0 when periodic to rounding).
    pub mismatch: f64,
    /// For `not-settled`: a transient [stage-I cycles] after which the section should repeat,
    /// from the mismatch's decay rate.
    pub suggested_transient_cycles: Option<u64>,
}

/// The verdict on `state` (docs/verdict.md). The mismatch of period `p` is the section
/// against itself `p` system periods later ([`section_mismatch`]); it *decays* when its largest
/// value falls from each quarter of the record to the next and ends below [`SETTLING_RATIO`]
/// of the first quarter's.
/// 1. The section repeats with a smallest period `p` ([`poincare_period`] at
///    [`POINCARE_TOLERANCE`]): `periodic` with period `p` system periods, unless the mismatch of
///    a shorter period still decays (a transient converging to it with a negative or complex
///    multiplier can repeat at `p` first): then `not-settled`.
/// 2. No repetition: `not-settled` when the mismatch of the period `p <= MAX_SETTLING_PERIOD`
///    least over the last quarter decays, or when the section is a linear approach to a fixed
///    point of some `p`-period map ([`linear_approach`]: a slow spiral whose mismatch rises and
///    falls within the record), else `not-periodic` on a section of at least
///    [`MIN_VERDICT_POINTS`] points and `undetermined` on a shorter one (fewer than
///    [`MIN_SECTION_POINTS`]: `undetermined` without a decay test).
pub fn steady_verdict(state: &SteadyState) -> SteadyVerdict {
    let points = &state.poincare;
    let found = poincare_period(points, POINCARE_TOLERANCE);
    let not_settled = |mismatch: f64, suggested| SteadyVerdict {
        verdict: Verdict::NotSettled,
        period_mesh_cycles: None,
        mismatch,
        suggested_transient_cycles: suggested,
    };
    let open = |mismatch: f64| SteadyVerdict {
        verdict: if points.len() < MIN_VERDICT_POINTS {
            Verdict::Undetermined
        } else {
            Verdict::NotPeriodic
        },
        period_mesh_cycles: None,
        mismatch,
        suggested_transient_cycles: None,
    };
    let periodic = |p: usize| SteadyVerdict {
        verdict: Verdict::Periodic,
        period_mesh_cycles: Some(p as u32 * state.system_period_cycles),
        mismatch: section_mismatch(points, p)
            .iter()
            .copied()
            .fold(0.0, f64::max),
        suggested_transient_cycles: None,
    };
    if points.len() < MIN_SECTION_POINTS {
        return match found {
            Some(p) => periodic(p),
            None => open(
                section_mismatch(points, 1)
                    .iter()
                    .copied()
                    .fold(0.0, f64::max),
            ),
        };
    }
    let max_p = MAX_SETTLING_PERIOD.min(points.len() - 4).max(1);
    let quarters_of = |p: usize| quarters(&section_mismatch(points, p));
    let settling = |q: [f64; 4]| not_settled(q[3], Some(suggest_transient(state, q[0], q[3])));
    if let Some(p) = found {
        return match (1..p.min(max_p + 1)).map(quarters_of).find(decays) {
            Some(q) => settling(q),
            None => periodic(p),
        };
    }
    let (p, q) = (1..=max_p)
        .map(|p| (p, quarters_of(p)))
        .min_by(|a, b| a.1[3].total_cmp(&b.1[3]))
        .expect("at least one period tried");
    // an approach to a fixed point of the p-period map decays at 2p too; a chaotic record's
    // mismatch at one period can fall over three quarters by chance (19/48/17/53 at Omega 2.4:
    // at p = 4 of a 16-point section, not at 8)
    if decays(&q) && (2 * p > max_p || decays(&quarters_of(2 * p))) {
        return settling(q);
    }
    let fit_p = MAX_SETTLING_PERIOD.min(points.len() / 3);
    let fit = (1..=fit_p).find_map(|p| linear_approach(points, p));
    match fit {
        // a few points fit a slow spiral and a quasi-periodic curve alike (ratio2's 8-point
        // sections: every fitted one checked stays not periodic after 50 000 cycles)
        Some(_) if points.len() < MAX_UNCONFIRMED_FIT_POINTS => SteadyVerdict {
            verdict: Verdict::Undetermined,
            ..open(q[3])
        },
        Some(a) if approach_shown(&quarters_of(a.period), &a, points.len()) => {
            not_settled(q[3], Some(suggest_from_multiplier(state, q[3], &a)))
        }
        _ => open(q[3]),
    }
}

/// Whether a long record bears out a fitted approach: the last quarter's mismatch must have
/// fallen at least half as fast (in logarithm) as the multiplier predicts over three quarters
/// of the section, and by more than [`SETTLING_RATIO`]. A quasi-periodic response fits a
/// recurrence of modulus just below 1 yet keeps its mismatch: ratio1 at Omega 1.76, phi 0.34
/// fits modulus 0.994 per 7 periods on 1000 points (predicted fall 0.53, observed 0.997) and
/// reads 1.5e-2 after 20 000 and after 200 000 cycles.
fn approach_shown(q: &[f64; 4], a: &Approach, points: usize) -> bool {
    let predicted = a.modulus.powf(0.75 * points as f64 / a.period as f64);
    predicted <= SETTLING_RATIO && q[3] <= q[0] * predicted.sqrt()
}

/// Whether quarter maxima `q` fall quarter by quarter to below [`SETTLING_RATIO`] of the first.
fn decays(q: &[f64; 4]) -> bool {
    q.windows(2).all(|w| w[1] < w[0]) && q[3] < SETTLING_RATIO * q[0]
}

/// Largest mismatch over each quarter of the record (at least one mismatch each).
fn quarters(mismatch: &[f64]) -> [f64; 4] {
    let n = mismatch.len();
    let max = |s: &[f64]| s.iter().copied().fold(0.0, f64::max);
    [0, 1, 2, 3].map(|k| max(&mismatch[k * n / 4..(k + 1) * n / 4]))
}

/// The transient after which the mismatch, decaying geometrically from `first` (the record's
/// first quarter) to `last` (its last quarter, three quarters of a record later), falls to a
/// tenth of [`POINCARE_TOLERANCE`] at the record's start; rounded up to 100 cycles, at most
/// [`MAX_SUGGESTED_TRANSIENT`]. The decay is rarely smooth (multipliers of different moduli), so
/// the extra transient is taken [`SUGGESTION_MARGIN`] times longer than the estimate.
fn suggest_transient(state: &SteadyState, first: f64, last: f64) -> u64 {
    let apart = 0.75 * state.poincare.len() as f64;
    let rate = (last.max(f64::MIN_POSITIVE) / first).ln() / apart;
    let periods = ((0.1 * POINCARE_TOLERANCE) / first).ln() / rate;
    let cycles = state.transient_cycles as f64
        + SUGGESTION_MARGIN * periods.max(1.0) * state.system_period_cycles as f64;
    let rounded = (cycles / 100.0).ceil() * 100.0;
    if rounded.is_finite() {
        (rounded as u64).min(MAX_SUGGESTED_TRANSIENT)
    } else {
        MAX_SUGGESTED_TRANSIENT
    }
}

/// The transient after which a linear approach whose mismatch is `now` at the record's end falls
/// to a tenth of [`POINCARE_TOLERANCE`] at the governing multiplier's modulus, times
/// [`SUGGESTION_MARGIN`]; rounded up to 100 cycles, at most [`MAX_SUGGESTED_TRANSIENT`].
fn suggest_from_multiplier(state: &SteadyState, now: f64, a: &Approach) -> u64 {
    let periods = a.period as f64 * ((0.1 * POINCARE_TOLERANCE) / now).ln() / a.modulus.ln();
    let cycles = (state.transient_cycles + state.record_cycles) as f64
        + SUGGESTION_MARGIN * periods.max(1.0) * state.system_period_cycles as f64;
    let rounded = (cycles / 100.0).ceil() * 100.0;
    if rounded.is_finite() {
        (rounded as u64).min(MAX_SUGGESTED_TRANSIENT)
    } else {
        MAX_SUGGESTED_TRANSIENT
    }
}

impl SteadyVerdict {
    /// "periodic, period 4 mesh cycles", "NOT SETTLED", "NOT PERIODIC" and the like.
    pub fn describe(&self) -> String {
        match (self.verdict, self.period_mesh_cycles) {
            (Verdict::Periodic, Some(c)) => format!("periodic, period {c} stage-I mesh cycles"),
            (Verdict::Periodic, None) => "periodic".into(),
            (Verdict::NotSettled, _) => "NOT SETTLED: the transient was too short".into(),
            (Verdict::NotPeriodic, _) => "NOT PERIODIC: quasi-periodic or chaotic".into(),
            (Verdict::Undetermined, _) => {
                "UNDETERMINED: the record is too short to tell settling from not periodic".into()
            }
            (Verdict::Diverged, _) => "DIVERGED: the response is unbounded".into(),
        }
    }

    /// What would settle a verdict other than `periodic` (nothing when periodic): a transient
    /// of the suggested length or the `auto` steady-state mode for a response still settling, a
    /// longer window when the record is too short to tell, a longer record for a window average.
    pub fn hints(&self) -> Vec<Hint> {
        match (self.verdict, self.suggested_transient_cycles) {
            (Verdict::Periodic, _) => Vec::new(),
            (Verdict::NotSettled, Some(cycles)) => vec![
                Hint::Transient {
                    cycles,
                    at_least: cycles >= MAX_SUGGESTED_TRANSIENT,
                },
                Hint::SteadyMode(Steady::Auto),
            ],
            (Verdict::NotSettled, None) => vec![Hint::LongerWindow],
            (Verdict::NotPeriodic, _) => vec![Hint::LongerRecord],
            (Verdict::Undetermined, _) => vec![Hint::LongerRecord, Hint::SteadyMode(Steady::Auto)],
            (Verdict::Diverged, _) => Vec::new(),
        }
    }

    /// What a verdict other than `periodic` means for the numbers, where the verdict alone
    /// does not say it.
    pub fn caveat(&self) -> Option<&'static str> {
        match (self.verdict, self.suggested_transient_cycles) {
            (Verdict::NotSettled, None) => Some("the record holds too few system periods to tell"),
            (Verdict::NotPeriodic, _) => Some("the RMS is an average over the record"),
            (Verdict::Undetermined, _) => Some(
                "the record holds too few system periods to tell; the RMS is an average over it",
            ),
            (Verdict::Diverged, _) => Some("the start grew without bound: there is no RMS"),
            _ => None,
        }
    }

    /// Whether the response is periodic.
    pub fn is_periodic(&self) -> bool {
        self.verdict == Verdict::Periodic
    }
}

/// How many of a curve's or a grid's verdicts are not periodic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct VerdictCounts {
    pub total: usize,
    pub not_settled: usize,
    pub not_periodic: usize,
    /// Records too short to tell (left out of JSON when none, as before the verdict existed).
    #[serde(skip_serializing_if = "is_zero")]
    pub undetermined: usize,
    /// Starts that grew without bound (left out of JSON when none).
    #[serde(skip_serializing_if = "is_zero")]
    pub diverged: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl VerdictCounts {
    /// The counts of `verdicts`.
    pub fn of(verdicts: impl IntoIterator<Item = Verdict>) -> Self {
        let mut c = VerdictCounts::default();
        for v in verdicts {
            c.total += 1;
            match v {
                Verdict::Periodic => {}
                Verdict::NotSettled => c.not_settled += 1,
                Verdict::NotPeriodic => c.not_periodic += 1,
                Verdict::Undetermined => c.undetermined += 1,
                Verdict::Diverged => c.diverged += 1,
            }
        }
        c
    }

    /// Whether every verdict is `periodic`.
    pub fn all_periodic(&self) -> bool {
        self.not_settled == 0
            && self.not_periodic == 0
            && self.undetermined == 0
            && self.diverged == 0
    }

    /// What settles the points not settled (a longer transient) and tells the undetermined
    /// ones (a longer record).
    pub fn hints(&self) -> Vec<Hint> {
        let mut hints = Vec::new();
        if self.not_settled > 0 {
            hints.push(Hint::LongerTransient);
        }
        if self.undetermined > 0 {
            hints.push(Hint::LongerRecord);
        }
        hints
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(poincare: Vec<crate::solve::StateVector>) -> SteadyState {
        SteadyState {
            omega: 1.0,
            phase: 0.0,
            phase_canonical: 0.0,
            rms: [1.0, 1.0].into(),
            rms_halves: [(); 2].map(|_| [1.0, 1.0].into()),
            halves_difference: 0.0,
            periodic: true,
            impact: [crate::measure::Impact::None; 2].into(),
            transient_cycles: 300,
            record_cycles: 2 * poincare.len() as u64,
            system_period_cycles: 2,
            poincare,
            final_state: [0.0; 6].into(),
            series: None,
        }
    }

    fn pt(x: f64) -> crate::solve::StateVector {
        [1.0 + x, 0.0, 1.0, 0.0, 0.0, 0.0].into()
    }

    #[test]
    fn a_repeating_section_is_periodic_with_its_period_in_mesh_cycles() {
        let two: Vec<_> = (0..40).map(|i| pt(0.5 * (i % 2) as f64)).collect();
        let v = steady_verdict(&state(two));
        assert_eq!(v.verdict, Verdict::Periodic);
        assert_eq!(v.period_mesh_cycles, Some(4));
        assert!(v.hints().is_empty());
    }

    /// x_i = 1e-3 (-0.9)^i converges to a fixed point, alternating: it repeats at period 2
    /// within the tolerance before period 1, and must not be called period-2.
    #[test]
    fn a_decaying_section_is_not_settled_with_a_longer_transient_suggested() {
        let decaying: Vec<_> = (0..100).map(|i| pt(1e-3 * (-0.9f64).powi(i))).collect();
        let v = steady_verdict(&state(decaying));
        assert_eq!(v.verdict, Verdict::NotSettled, "{v:?}");
        let n = v.suggested_transient_cycles.unwrap();
        // 1e-3 (0.9)^k reaches 1e-6 (a tenth of the tolerance) after k = 66 periods = 131
        // cycles; with the margin 1.5 and rounding: 300 + 197 -> 500
        assert_eq!(n, 500);
    }

    #[test]
    fn an_irrational_rotation_is_not_periodic() {
        let quasi: Vec<_> = (0..100)
            .map(|i| pt(0.1 * (i as f64 * 2f64.sqrt() * std::f64::consts::TAU).sin()))
            .collect();
        let v = steady_verdict(&state(quasi));
        assert_eq!(v.verdict, Verdict::NotPeriodic, "{v:?}");
        assert_eq!(v.hints(), [Hint::LongerRecord]);
    }

    #[test]
    fn the_counts_count_what_is_not_periodic() {
        use Verdict::*;
        assert!(VerdictCounts::of([Periodic, Periodic]).all_periodic());
        let c = VerdictCounts::of([Periodic, NotSettled, NotPeriodic, NotSettled]);
        assert_eq!((c.total, c.not_settled, c.not_periodic), (4, 2, 1));
        assert_eq!(c.hints(), [Hint::LongerTransient]);
    }
}

//! What the phase is worth on a periodic RMS-versus-phase curve: its extremes and the
//! optimal-phase rule (docs/model.md section 7).

use serde::Serialize;

/// A refined optimal phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OptimalPhase {
    /// Phase of the minimum, refined by a parabola through the grid minimum and its neighbours
    /// when [`refined`](Self::refined), else the grid phase.
    pub phase: f64,
    /// Parabola estimate of the RMS there (the grid value when not refined).
    pub rms: f64,
    /// Whether the parabola refinement was kept (the refinement rule of docs/model.md
    /// section 7.1: three samples on one response, a vertex at most the tolerance below them).
    pub refined: bool,
    /// The smaller of the rises to the neighbouring maxima.
    pub depth: f64,
    /// Index of the grid minimum.
    pub index: usize,
}

/// What choosing the phase is worth on one RMS-versus-phase curve over the complete phasing
/// range: the grid phases of the smallest and largest RMS, the share of the worst RMS the best
/// phase removes, and the optimal phases by the depth rule (docs/model.md section 7). One type
/// for a phase sweep's stages, a map's Omegas and a comparison's findings.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct PhaseWorth {
    /// Grid phases of the smallest and the largest RMS (the first of equal extremes; the grid
    /// values, not the refined optimal phases).
    pub best_phase: f64,
    pub worst_phase: f64,
    pub rms_min: f64,
    pub rms_max: f64,
    pub rms_mean: f64,
    /// `100 (max - min) / max` [%] (0 when the curve is 0); [`PhaseWorth::reduction`] is the
    /// same as a fraction.
    pub reduction_percent: f64,
    /// True when `max - min` over phi is below the tolerance: the phase has no effect (and
    /// there is no optimal phase).
    pub no_effect: bool,
    /// The depth an optimal phase must exceed, `tolerance_fraction x mean`.
    pub tolerance: f64,
    /// The optimal phases, by phase.
    pub optimal: Vec<OptimalPhase>,
}

impl PhaseWorth {
    /// The worth of the periodic curve `rms[i]` at grid phases `phase[i]` (`i range / n`, as
    /// given, so the best and worst phase are the grid's own values); `tolerance_fraction` of
    /// the mean RMS is the depth an optimal phase must exceed.
    ///
    /// Optimal phases are circular local minima whose depth (the smaller of the rises to the
    /// nearest local maximum on each side, going round the circle) exceeds the tolerance.
    /// Wiggles smaller than the tolerance are first merged away (a minimum-maximum pair whose
    /// difference is below the tolerance is removed, smallest first), so a numerical bump
    /// beside a deep minimum cannot hide it; without such wiggles this is exactly the depth rule
    /// of docs/model.md section 7. If `max - min < tolerance` the phase has no effect and there
    /// is no optimal phase.
    pub fn of_curve(phase: &[f64], rms: &[f64], range: f64, tolerance_fraction: f64) -> Self {
        Self::of_curve_on(
            phase,
            rms,
            range,
            tolerance_fraction,
            &vec![true; rms.len()],
        )
    }

    /// [`PhaseWorth::of_curve`] where `joined[i]` says samples `i` and `i + 1` (mod n) lie on
    /// one response.
    ///
    /// The refinement rule (docs/model.md section 7.1): a minimum is refined by the parabola
    /// through it and its two neighbours only when both neighbours are joined to it (a fit
    /// never crosses a jump), and the refined RMS is kept only when it lies at most the
    /// tolerance below the grid minimum (the samples resolve the minimum to within the
    /// calculation error); else the grid phase and RMS are reported unrefined.
    pub fn of_curve_on(
        phase: &[f64],
        rms: &[f64],
        range: f64,
        tolerance_fraction: f64,
        joined: &[bool],
    ) -> Self {
        let n = rms.len().min(phase.len());
        let rms = &rms[..n];
        let mean = if n == 0 {
            0.0
        } else {
            rms.iter().sum::<f64>() / n as f64
        };
        let tolerance = tolerance_fraction * mean;
        let pick = |better: fn(f64, f64) -> bool| {
            (0..n).reduce(|k, i| if better(rms[i], rms[k]) { i } else { k })
        };
        let (lo, hi) = match (pick(|a, b| a < b), pick(|a, b| a > b)) {
            (Some(lo), Some(hi)) => (lo, hi),
            _ => {
                return PhaseWorth {
                    no_effect: true,
                    ..PhaseWorth::default()
                };
            }
        };
        let (rms_min, rms_max) = (rms[lo], rms[hi]);
        let step = range / n as f64;
        let (no_effect, optimal) = optimal_with_tolerance(rms, step, tolerance, &joined[..n]);
        PhaseWorth {
            best_phase: phase[lo],
            worst_phase: phase[hi],
            rms_min,
            rms_max,
            rms_mean: mean,
            reduction_percent: if rms_max > 0.0 {
                100.0 * (rms_max - rms_min) / rms_max
            } else {
                0.0
            },
            no_effect,
            tolerance,
            optimal,
        }
    }

    /// `(max - min) / max` as a fraction (the percent over 100).
    pub fn reduction(&self) -> f64 {
        self.reduction_percent / 100.0
    }
}

/// [`PhaseWorth::of_curve`] on the periodic grid `phase[i] = range i / n`.
pub fn find_optimal_phases(rms: &[f64], range: f64, tolerance_fraction: f64) -> PhaseWorth {
    let n = rms.len();
    let phase: Vec<f64> = (0..n).map(|i| range * i as f64 / n as f64).collect();
    PhaseWorth::of_curve(&phase, rms, range, tolerance_fraction)
}

/// [`PhaseWorth::of_curve_on`] on the periodic grid `phase[i] = i step`.
pub fn find_optimal_phases_on(
    rms: &[f64],
    step: f64,
    tolerance_fraction: f64,
    joined: &[bool],
) -> PhaseWorth {
    let n = rms.len();
    let phase: Vec<f64> = (0..n).map(|i| step * i as f64).collect();
    PhaseWorth::of_curve_on(&phase, rms, step * n as f64, tolerance_fraction, joined)
}

/// Whether the curve `rms[i]` at `phase[i] = i step` has no phase effect, and its optimal
/// phases with an absolute `tolerance` (see [`PhaseWorth::of_curve_on`]).
pub(crate) fn optimal_with_tolerance(
    rms: &[f64],
    step: f64,
    tolerance: f64,
    joined: &[bool],
) -> (bool, Vec<OptimalPhase>) {
    let n = rms.len();
    let min = rms.iter().copied().fold(f64::INFINITY, f64::min);
    let max = rms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let spread = max - min;
    if n < 3 || spread.is_nan() || spread < tolerance || max == min {
        return (true, Vec::new());
    }
    let mut optimal = Vec::new();
    let mut ext = circular_extrema(rms);
    // merge sub-tolerance minimum/maximum pairs, smallest difference first
    while ext.len() > 2 {
        let m = ext.len();
        let (k, diff) = (0..m)
            .map(|k| (k, (rms[ext[k].0] - rms[ext[(k + 1) % m].0]).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("non-empty");
        if diff >= tolerance {
            break;
        }
        let k1 = (k + 1) % m;
        // remove the pair (k, k1), keeping alternation of minima and maxima
        let (hi, lo) = if k1 > k { (k1, k) } else { (k, k1) };
        ext.remove(hi);
        ext.remove(lo);
    }
    let m = ext.len();
    for k in 0..m {
        let (i, is_min) = ext[k];
        if !is_min {
            continue;
        }
        let left = rms[ext[(k + m - 1) % m].0] - rms[i];
        let right = rms[ext[(k + 1) % m].0] - rms[i];
        let depth = left.min(right);
        if depth > tolerance {
            let fit = refine(rms, i, tolerance, joined);
            let (delta, value) = fit.unwrap_or((0.0, rms[i]));
            let phase = (i as f64 + delta) * step;
            optimal.push(OptimalPhase {
                phase: phase.rem_euclid(step * n as f64),
                rms: value,
                refined: fit.is_some(),
                depth,
                index: i,
            });
        }
    }
    optimal.sort_by(|a, b| a.phase.total_cmp(&b.phase));
    (false, optimal)
}

/// The parabola refinement of the grid minimum `i` by the rule of [`PhaseWorth::of_curve_on`]:
/// the offset in grid steps and the RMS, or `None` when the rule refuses it.
fn refine(rms: &[f64], i: usize, tolerance: f64, joined: &[bool]) -> Option<(f64, f64)> {
    let n = rms.len();
    let (below, above) = ((i + n - 1) % n, (i + 1) % n);
    let (ym, y0, yp) = (rms[below], rms[i], rms[above]);
    let denom = ym - 2.0 * y0 + yp;
    if !(joined[below] && joined[i]) || denom <= 0.0 {
        return None;
    }
    let delta = (0.5 * (ym - yp) / denom).clamp(-0.5, 0.5);
    let vertex = y0 - 0.25 * (ym - yp) * delta;
    (y0 - vertex <= tolerance).then_some((delta, vertex))
}

/// Alternating circular extrema `(index, is_minimum)` of a periodic sequence, plateaus collapsed
/// to their first index. Empty for a constant sequence.
fn circular_extrema(y: &[f64]) -> Vec<(usize, bool)> {
    let n = y.len();
    // start right after a strict change so plateaus are not split across the wrap
    let Some(start) = (0..n).find(|&i| y[i] != y[(i + n - 1) % n]) else {
        return Vec::new();
    };
    let mut ext: Vec<(usize, bool)> = Vec::new();
    let mut prev_dir = 0i8; // direction arriving at the current run
    let mut run_start = start;
    let mut prev_val = y[(start + n - 1) % n];
    if y[start] > prev_val {
        prev_dir = 1;
    } else if y[start] < prev_val {
        prev_dir = -1;
    }
    prev_val = y[start];
    for off in 1..=n {
        let i = (start + off) % n;
        let v = y[i];
        if v == prev_val {
            continue;
        }
        let dir = if v > prev_val { 1 } else { -1 };
        if dir != prev_dir {
            // the run that began at run_start is an extremum
            ext.push((run_start, prev_dir == -1 && dir == 1));
        }
        prev_dir = dir;
        run_start = i;
        prev_val = v;
    }
    // rotate so that output is in index order
    ext.sort_by_key(|e| e.0);
    ext.dedup_by_key(|e| e.0);
    ext
}

#[cfg(test)]
mod tests {
    use super::{PhaseWorth, find_optimal_phases_on};

    /// A parabola's vertex is exact for samples of a parabola (a closed form); it is refused
    /// across a jump and where it would drop more than the tolerance below the samples.
    #[test]
    fn refinement_is_exact_on_a_parabola_and_refused_across_a_jump() {
        // y = 1 + (x - 2.3)^2 / 100 near its minimum, a bump far away to close the circle
        let y: Vec<f64> = (0..8)
            .map(|i| 1.0 + ((i as f64 - 2.3) * (i as f64 - 2.3)).min(9.0) / 100.0)
            .collect();
        let v = find_optimal_phases_on(&y, 1.0, 0.01, &[true; 8]);
        assert_eq!(v.optimal.len(), 1);
        let o = v.optimal[0];
        assert!(o.refined && (o.phase - 2.3).abs() < 1e-12 && (o.rms - 1.0).abs() < 1e-12);
        let mut joined = [true; 8];
        joined[2] = false; // samples 2 and 3 on different responses
        let o = find_optimal_phases_on(&y, 1.0, 0.01, &joined).optimal[0];
        assert!(!o.refined && o.phase == 2.0 && o.rms == y[2]);
        // a minimum beside a step: the vertex would drop 0.049 below 0.2456, tolerance 0.0045
        let step = [
            0.2456, 0.2460, 0.2470, 0.2480, 0.6554, 0.6560, 0.6550, 0.6540,
        ];
        let v = find_optimal_phases_on(&step, 0.002, 0.01, &[true; 8]);
        let low = step.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(v.optimal.iter().all(|o| o.rms >= low - v.tolerance));
    }

    #[test]
    fn worth_is_the_spread_against_the_worst_phase() {
        // by hand: max 0.5 at phi 0.1, min 0.4 at phi 0.3, (0.5 - 0.4) / 0.5 = 20 %, mean 0.4425
        let w = PhaseWorth::of_curve(&[0.0, 0.1, 0.2, 0.3], &[0.45, 0.5, 0.42, 0.4], 0.4, 0.01);
        assert_eq!((w.worst_phase, w.best_phase), (0.1, 0.3));
        assert_eq!((w.rms_max, w.rms_min), (0.5, 0.4));
        assert!((w.reduction_percent - 20.0).abs() < 1e-12);
        assert!((w.reduction() - 0.2).abs() < 1e-15);
        assert!((w.rms_mean - 0.4425).abs() < 1e-15);
        assert!(!w.no_effect);
        let flat = PhaseWorth::of_curve(&[0.0], &[0.0], 0.5, 0.01);
        assert_eq!(flat.reduction_percent, 0.0);
        assert!(flat.no_effect);
        assert!(PhaseWorth::of_curve(&[], &[], 0.5, 0.01).optimal.is_empty());
    }
}

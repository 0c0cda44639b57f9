//! The optimal-phase rule (docs/model.md section 7) on a periodic RMS-versus-phase curve.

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

/// What a phase sweep says about the phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseVerdict {
    /// True when `max - min` over phi is below the tolerance: the phase has no effect.
    pub no_effect: bool,
    pub optimal: Vec<OptimalPhase>,
    pub mean: f64,
    pub min: f64,
    pub max: f64,
    /// Absolute tolerance `tolerance_fraction * mean`.
    pub tolerance: f64,
}

/// Optimal phases of the periodic curve `rms[i]` at `phase[i] = i range / n`, every neighbour
/// on one response ([`find_optimal_phases_on`] with every sample joined).
pub fn find_optimal_phases(rms: &[f64], range: f64, tolerance_fraction: f64) -> PhaseVerdict {
    let n = rms.len().max(1);
    find_optimal_phases_on(
        rms,
        range / n as f64,
        tolerance_fraction,
        &vec![true; rms.len()],
    )
}

/// Optimal phases of the periodic curve `rms[i]` at `phase[i] = i step`, where `joined[i]` says
/// samples `i` and `i + 1` (mod n) lie on one response.
///
/// Minima are circular local minima whose depth (the smaller of the rises to the nearest local
/// maximum on each side, going round the circle) exceeds `tolerance_fraction * mean(rms)`.
/// Wiggles smaller than the tolerance are first merged away (a minimum-maximum pair whose
/// difference is below the tolerance is removed, smallest first), so a numerical bump beside
/// a deep minimum cannot hide it; without such wiggles this is exactly the depth rule of
/// docs/model.md section 7.
/// If `max - min < tolerance` the phase has no effect and there is no optimal phase.
///
/// The refinement rule (docs/model.md section 7.1): a minimum is refined by the parabola
/// through it and its two neighbours only when both neighbours are joined to it (a fit never
/// crosses a jump), and the refined RMS is kept only when it lies at most the tolerance below
/// the grid minimum (the samples resolve the minimum to within the calculation error); else
/// the grid phase and RMS are reported unrefined.
pub fn find_optimal_phases_on(
    rms: &[f64],
    step: f64,
    tolerance_fraction: f64,
    joined: &[bool],
) -> PhaseVerdict {
    let n = rms.len();
    let mean = if n == 0 {
        0.0
    } else {
        rms.iter().sum::<f64>() / n as f64
    };
    optimal_with_tolerance(rms, step, tolerance_fraction * mean, joined, mean)
}

/// [`find_optimal_phases_on`] with an absolute `tolerance` (and the `mean` to report).
pub(crate) fn optimal_with_tolerance(
    rms: &[f64],
    step: f64,
    tolerance: f64,
    joined: &[bool],
    mean: f64,
) -> PhaseVerdict {
    let n = rms.len();
    let min = rms.iter().copied().fold(f64::INFINITY, f64::min);
    let max = rms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut verdict = PhaseVerdict {
        no_effect: true,
        optimal: Vec::new(),
        mean,
        min,
        max,
        tolerance,
    };
    let spread = max - min;
    if n < 3 || spread.is_nan() || spread < tolerance || max == min {
        return verdict;
    }
    verdict.no_effect = false;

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
            verdict.optimal.push(OptimalPhase {
                phase: phase.rem_euclid(step * n as f64),
                rms: value,
                refined: fit.is_some(),
                depth,
                index: i,
            });
        }
    }
    verdict.optimal.sort_by(|a, b| a.phase.total_cmp(&b.phase));
    verdict
}

/// The parabola refinement of the grid minimum `i` by the rule of [`find_optimal_phases_on`]:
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

/// What choosing the phase is worth on an RMS-versus-phase curve: the grid phases of the
/// smallest and largest RMS and the share of the worst RMS the best phase removes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PhaseWorth {
    pub best_phase: f64,
    pub worst_phase: f64,
    pub rms_min: f64,
    pub rms_max: f64,
    /// `100 (max - min) / max` [%] (0 when the curve is 0).
    pub reduction_percent: f64,
}

/// [`PhaseWorth`] of the grid `rms[i]` at `phase[i]` (the grid values, not the parabola
/// refinement of the optimal phases; the first of equal extremes). `None` for an empty curve.
pub fn phase_worth(phase: &[f64], rms: &[f64]) -> Option<PhaseWorth> {
    let pick = |better: fn(f64, f64) -> bool| {
        (0..rms.len().min(phase.len())).reduce(|k, i| if better(rms[i], rms[k]) { i } else { k })
    };
    let (lo, hi) = (pick(|a, b| a < b)?, pick(|a, b| a > b)?);
    let (rms_min, rms_max) = (rms[lo], rms[hi]);
    Some(PhaseWorth {
        best_phase: phase[lo],
        worst_phase: phase[hi],
        rms_min,
        rms_max,
        reduction_percent: if rms_max > 0.0 {
            100.0 * (rms_max - rms_min) / rms_max
        } else {
            0.0
        },
    })
}

#[cfg(test)]
mod tests {
    use super::{find_optimal_phases_on, phase_worth};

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
        // by hand: max 0.5 at phi 0.1, min 0.4 at phi 0.3, (0.5 - 0.4) / 0.5 = 20 %
        let w = phase_worth(&[0.0, 0.1, 0.2, 0.3], &[0.45, 0.5, 0.42, 0.4]).unwrap();
        assert_eq!((w.worst_phase, w.best_phase), (0.1, 0.3));
        assert_eq!((w.rms_max, w.rms_min), (0.5, 0.4));
        assert!((w.reduction_percent - 20.0).abs() < 1e-12);
        assert_eq!(phase_worth(&[0.0], &[0.0]).unwrap().reduction_percent, 0.0);
        assert!(phase_worth(&[], &[]).is_none());
    }
}

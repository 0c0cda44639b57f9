//! What the phase is worth on a periodic RMS-versus-phase curve: its extremes and the
//! optimal-phase rule (docs/model.md section 7).

use serde::Serialize;

/// A refined optimal phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OptimalPhase {
    /// Phase of the minimum, refined by a parabola through the grid minimum and its neighbours.
    pub phase: f64,
    /// Parabola estimate of the RMS there.
    pub rms: f64,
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
        let (no_effect, optimal) = optimal_phases(rms, range, tolerance);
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

/// Whether the curve has no phase effect, and its optimal phases (see [`PhaseWorth::of_curve`]).
fn optimal_phases(rms: &[f64], range: f64, tolerance: f64) -> (bool, Vec<OptimalPhase>) {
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
            let (ym, y0, yp) = (rms[(i + n - 1) % n], rms[i], rms[(i + 1) % n]);
            let denom = ym - 2.0 * y0 + yp;
            let delta = if denom > 0.0 {
                (0.5 * (ym - yp) / denom).clamp(-0.5, 0.5)
            } else {
                0.0
            };
            let step = range / n as f64;
            let phase = (i as f64 + delta) * step;
            optimal.push(OptimalPhase {
                phase: phase.rem_euclid(range),
                rms: y0 - 0.25 * (ym - yp) * delta,
                depth,
                index: i,
            });
        }
    }
    optimal.sort_by(|a, b| a.phase.total_cmp(&b.phase));
    (false, optimal)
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
    use super::PhaseWorth;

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

//! The band objective and the phase tolerance (docs/design-explorer.md, "The rules"): which
//! single assembly phase is best over a speed band, and what of it survives an assembly error.
//! Pure functions over a phase grid, a band grid and an RMS table, for every command that picks
//! one phase for a band.
//!
//! The table holds one stage's RMS at every (Omega, phi) of the band x phase grid, band-major:
//! `values[io * phases + ip]`, with `phases` evenly spaced phases `ip range / phases` over the
//! complete phasing range (the periodic grid of docs/model.md section 2.2).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::phase::TwoStagePhasing;

crate::spelling::spelled! {
    /// How the RMS over the band is reduced to one number per phase.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Objective for "objective" {
        /// The largest RMS over the band (the worst speed).
        #[default]
        Max,
        /// The mean RMS over the band's points.
        Mean,
        /// The 95th percentile by nearest rank: the `ceil(0.95 n)`-th smallest of the `n` values.
        P95,
    }
}

impl Objective {
    /// The objective of the band's values (at least one).
    pub fn of(self, band: &[f64]) -> f64 {
        match self {
            Objective::Max => band.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Objective::Mean => band.iter().sum::<f64>() / band.len() as f64,
            Objective::P95 => {
                let mut v = band.to_vec();
                v.sort_by(f64::total_cmp);
                v[p95_rank(v.len()) - 1]
            }
        }
    }

    /// A value the objective of `total` band values cannot go below, from the `known` ones of
    /// them (the others unknown but >= 0, as an RMS is): `max` of the known; for `mean` their
    /// sum over `total` (a rounded sum of non-negative terms only grows as terms are added);
    /// for `p95` the `(r - unknown)`-th smallest known, since at most `unknown` values can lie
    /// below the `r`-th smallest of all (0 when `r <= unknown`).
    pub fn lower_bound(self, known: &[f64], total: usize) -> f64 {
        if known.is_empty() {
            return 0.0;
        }
        let unknown = total - known.len();
        match self {
            Objective::Max => Objective::Max.of(known),
            Objective::Mean => known.iter().sum::<f64>() / total as f64,
            Objective::P95 => {
                let r = p95_rank(total);
                if r <= unknown {
                    return 0.0;
                }
                let mut v = known.to_vec();
                v.sort_by(f64::total_cmp);
                v[r - unknown - 1]
            }
        }
    }
}

/// The nearest rank of the 95th percentile of `n` values, `ceil(0.95 n)` (1-based; at least 1),
/// in integers (`0.95 n` is not exact in floating point).
pub fn p95_rank(n: usize) -> usize {
    (95 * n).div_ceil(100).max(1)
}

/// One stage's RMS over the band x phase grid, band-major (`values[io * phases + ip]`).
#[derive(Debug, Clone, Copy)]
pub struct BandTable<'a> {
    pub values: &'a [f64],
    /// Phases per band point, evenly spaced over the complete phasing range.
    pub phases: usize,
}

impl BandTable<'_> {
    /// Band points (Omegas).
    pub fn band_points(&self) -> usize {
        self.values.len() / self.phases
    }

    /// The RMS at band point `io` and grid phase `ip`.
    pub fn at(&self, io: usize, ip: usize) -> f64 {
        self.values[io * self.phases + ip]
    }

    /// The band's values at grid phase `ip`.
    pub fn column(&self, ip: usize) -> Vec<f64> {
        (0..self.band_points()).map(|io| self.at(io, ip)).collect()
    }
}

/// The objective at every grid phase.
pub fn objective_by_phase(objective: Objective, table: BandTable) -> Vec<f64> {
    (0..table.phases)
        .map(|ip| objective.of(&table.column(ip)))
        .collect()
}

/// The best and the worst grid phase for the band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandOptimum {
    /// Grid indices of the smallest and the largest objective (the first of equal ones).
    pub best: usize,
    pub worst: usize,
    pub best_value: f64,
    pub worst_value: f64,
}

impl BandOptimum {
    /// `(worst - best) / worst`: the share of the worst phase's objective the best removes.
    pub fn reduction(&self) -> f64 {
        reduction(self.worst_value, self.best_value)
    }
}

/// `(worst - value) / worst`, 0 when `worst` is 0.
pub fn reduction(worst: f64, value: f64) -> f64 {
    if worst > 0.0 {
        (worst - value) / worst
    } else {
        0.0
    }
}

/// The best and worst of `by_phase` (at least one value).
pub fn band_optimum(by_phase: &[f64]) -> BandOptimum {
    let pick = |better: fn(f64, f64) -> bool| {
        (0..by_phase.len())
            .reduce(|k, i| {
                if better(by_phase[i], by_phase[k]) {
                    i
                } else {
                    k
                }
            })
            .expect("at least one phase")
    };
    let (best, worst) = (pick(|a, b| a < b), pick(|a, b| a > b));
    BandOptimum {
        best,
        worst,
        best_value: by_phase[best],
        worst_value: by_phase[worst],
    }
}

/// The worst objective within `half_width` phase (stage-II mesh cycles) either side of `centre`,
/// each band point's RMS taken linear in phi between neighbouring grid phases (periodically over
/// `range`). A piecewise-linear function is largest at an end of the interval or a grid phase
/// inside it, and so is the max or the mean of several; their 95th percentile (the `r`-th
/// smallest) is also largest at a crossing of two of them, so those are tried too. With
/// `2 half_width >= range` the whole range is within reach.
pub fn worst_within(
    objective: Objective,
    table: BandTable,
    range: f64,
    centre: f64,
    half_width: f64,
) -> f64 {
    let step = range / table.phases as f64;
    let (lo, hi) = if 2.0 * half_width >= range {
        (0.0, range)
    } else {
        (centre - half_width, centre + half_width)
    };
    let mut candidates = vec![lo, hi];
    // grid phases strictly inside, on the unwrapped axis
    let first = (lo / step).floor() as i64 + 1;
    let last = (hi / step).ceil() as i64 - 1;
    for k in first..=last {
        candidates.push(k as f64 * step);
    }
    if objective == Objective::P95 {
        candidates.extend(crossings(table, step, lo, hi, first - 1, last + 1));
    }
    candidates
        .into_iter()
        .map(|phi| objective.of(&interpolated(table, step, phi)))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Phases in `[lo, hi]` where two band points' interpolated RMS cross, on the grid segments
/// `k0..k1` (unwrapped indices).
fn crossings(table: BandTable, step: f64, lo: f64, hi: f64, k0: i64, k1: i64) -> Vec<f64> {
    let n = table.band_points();
    let mut out = Vec::new();
    for k in k0..k1 {
        let (a, b) = (wrap_index(k, table.phases), wrap_index(k + 1, table.phases));
        for i in 0..n {
            for j in i + 1..n {
                // d(t) = d0 + t (d1 - d0) between the two curves over the segment, t in (0, 1)
                let d0 = table.at(i, a) - table.at(j, a);
                let d1 = table.at(i, b) - table.at(j, b);
                if (d0 < 0.0) != (d1 < 0.0) && d0 != d1 {
                    let phi = (k as f64 + d0 / (d0 - d1)) * step;
                    if (lo..=hi).contains(&phi) {
                        out.push(phi);
                    }
                }
            }
        }
    }
    out
}

fn wrap_index(k: i64, n: usize) -> usize {
    k.rem_euclid(n as i64) as usize
}

/// Every band point's RMS at phase `phi` (any real number; periodic), linear between the grid
/// phases; exactly the grid value at a grid phase.
pub fn interpolated(table: BandTable, step: f64, phi: f64) -> Vec<f64> {
    let x = phi / step;
    let k = x.floor();
    let t = x - k;
    let (a, b) = (
        wrap_index(k as i64, table.phases),
        wrap_index(k as i64 + 1, table.phases),
    );
    (0..table.band_points())
        .map(|io| {
            let (ya, yb) = (table.at(io, a), table.at(io, b));
            if t == 0.0 { ya } else { ya + t * (yb - ya) }
        })
        .collect()
}

/// An assembly error of the phase, as given: a share of the phasing range (`2%`), stage-II mesh
/// cycles (`0.001`), or an angle of gear 3 against gear 2 on the shaft (`0.5deg`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PhaseTolerance {
    /// A fraction of each gear set's phasing range `g/z2` (at most one half).
    OfRange(f64),
    /// Stage-II mesh cycles, the same for every gear set.
    Cycles(f64),
    /// Degrees of gear 3 on the shaft: `z3 deg / 360` stage-II mesh cycles.
    ShaftDegrees(f64),
}

/// The default assembly error: 2 % of the phasing range.
pub const DEFAULT_PHASE_TOLERANCE: PhaseTolerance = PhaseTolerance::OfRange(0.02);

impl PhaseTolerance {
    /// The half width in stage-II mesh cycles for a gear set with `phasing`.
    pub fn cycles(self, phasing: &TwoStagePhasing) -> f64 {
        match self {
            PhaseTolerance::OfRange(f) => f * phasing.phase_range(),
            PhaseTolerance::Cycles(c) => c,
            PhaseTolerance::ShaftDegrees(d) => phasing.phase_of_shaft_angle(d.to_radians()),
        }
    }
}

impl PhaseTolerance {
    /// [`cycles`](Self::cycles), refused when it is above half the phasing range (an error
    /// that large reaches every phase: nothing of an optimum can survive it).
    pub fn checked_cycles(self, phasing: &TwoStagePhasing) -> Result<f64> {
        let d = self.cycles(phasing);
        let half = 0.5 * phasing.phase_range();
        if !(d.is_finite() && d >= 0.0 && d <= half * (1.0 + 1e-12)) {
            return Err(Error::invalid(
                "phase-tol",
                format!("{self} ({d} stage-II mesh cycles)"),
                &format!(
                    "must be from 0 to half the phasing range, {half} stage-II mesh cycles \
                     ({} deg of gear 3, 50%)",
                    crate::numfmt::num(phasing.shaft_angle_range().to_degrees() / 2.0)
                ),
            ));
        }
        Ok(d)
    }
}

impl std::fmt::Display for PhaseTolerance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PhaseTolerance::OfRange(x) => write!(f, "{}%", crate::numfmt::num(100.0 * x)),
            PhaseTolerance::Cycles(c) => write!(f, "{c}"),
            PhaseTolerance::ShaftDegrees(d) => write!(f, "{d}deg"),
        }
    }
}

impl std::str::FromStr for PhaseTolerance {
    type Err = Error;

    /// `2%` (of the phasing range, 0 to 50 %), `0.5deg` (gear 3 on the shaft) or a number of
    /// stage-II mesh cycles, never negative.
    fn from_str(text: &str) -> Result<Self> {
        let t = text.trim().to_ascii_lowercase();
        let bad = |why: &str| {
            Error::invalid(
                "phase-tol",
                format!("'{text}'"),
                &format!(
                    "{why}; allowed: a share of the phasing range from 0% to 50% (2%), stage-II \
                     mesh cycles >= 0 (0.001), or degrees of gear 3 on the shaft >= 0 (0.5deg)"
                ),
            )
        };
        let number = |s: &str| -> Result<f64> {
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
                Ok(_) => Err(bad("the tolerance must be a finite number >= 0")),
                Err(_) => Err(bad("not a number")),
            }
        };
        if let Some(p) = t.strip_suffix('%') {
            let p = number(p)?;
            if p > 50.0 {
                return Err(bad("above half the phasing range"));
            }
            return Ok(PhaseTolerance::OfRange(p / 100.0));
        }
        if let Some(d) = t.strip_suffix("deg") {
            return Ok(PhaseTolerance::ShaftDegrees(number(d)?));
        }
        Ok(PhaseTolerance::Cycles(number(&t)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strum::VariantArray;

    /// A seeded generator (splitmix64) for the brute-force comparisons.
    fn next(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn objectives_by_hand() {
        let v = [0.3, 0.1, 0.4, 0.2];
        assert_eq!(Objective::Max.of(&v), 0.4);
        assert_eq!(Objective::Mean.of(&v), (0.3 + 0.1 + 0.4 + 0.2) / 4.0);
        // ceil(0.95 * 4) = 4: the largest; of 25 values the 24th smallest
        assert_eq!(Objective::P95.of(&v), 0.4);
        assert_eq!(p95_rank(25), 24);
        assert_eq!(p95_rank(20), 19);
        assert_eq!(p95_rank(1), 1);
        let w: Vec<f64> = (1..=25).map(|i| i as f64).collect();
        assert_eq!(Objective::P95.of(&w), 24.0);
    }

    /// The lower bound from part of the band never exceeds the objective of the whole band,
    /// whatever the unknown values are, and equals it when everything is known.
    #[test]
    fn lower_bounds_hold_for_any_unknown_values() {
        let mut seed = 7;
        for &objective in Objective::VARIANTS {
            for trial in 0..400 {
                let n = 1 + trial % 30;
                let all: Vec<f64> = (0..n).map(|_| next(&mut seed)).collect();
                let m = (next(&mut seed) * (n + 1) as f64) as usize;
                let known = &all[..m.min(n)];
                let lb = objective.lower_bound(known, n);
                assert!(lb <= objective.of(&all), "{objective} n {n} m {m}");
                assert_eq!(objective.lower_bound(&all, n), objective.of(&all));
            }
        }
    }

    #[test]
    fn best_and_worst_are_the_first_of_equal_values() {
        let o = band_optimum(&[0.5, 0.2, 0.7, 0.2, 0.7]);
        assert_eq!((o.best, o.worst), (1, 2));
        assert!((o.reduction() - 0.5 / 0.7).abs() < 1e-15);
    }

    fn random_table(seed: &mut u64, bands: usize, phases: usize) -> Vec<f64> {
        (0..bands * phases).map(|_| 0.1 + next(seed)).collect()
    }

    /// The exact worst within +-D equals (to rounding) the largest of a dense sampling of the
    /// interpolated objective, and is never below it.
    #[test]
    fn worst_within_matches_dense_brute_force() {
        let mut seed = 11;
        for &objective in Objective::VARIANTS {
            for trial in 0..60 {
                let (bands, phases) = (1 + trial % 7, 3 + trial % 9);
                let values = random_table(&mut seed, bands, phases);
                let table = BandTable {
                    values: &values,
                    phases,
                };
                let range = 0.04 + next(&mut seed);
                let step = range / phases as f64;
                let centre = (next(&mut seed) * phases as f64).floor() * step;
                let half = next(&mut seed) * 0.7 * range;
                let exact = worst_within(objective, table, range, centre, half);
                let (lo, hi) = if 2.0 * half >= range {
                    (0.0, range)
                } else {
                    (centre - half, centre + half)
                };
                let samples = 20_000;
                let brute = (0..=samples)
                    .map(|i| lo + (hi - lo) * i as f64 / samples as f64)
                    .map(|phi| objective.of(&interpolated(table, step, phi)))
                    .fold(f64::NEG_INFINITY, f64::max);
                // slopes are at most 1/step per unit phase: the sampling misses at most that
                let missed = (hi - lo) / samples as f64 / step;
                assert!(brute <= exact + 1e-12, "{objective}: {brute} > {exact}");
                assert!(
                    exact - brute <= missed + 1e-12,
                    "{objective}: {exact} vs {brute}"
                );
            }
        }
    }

    #[test]
    fn zero_tolerance_is_the_grid_value_and_the_whole_range_is_the_worst() {
        let values = [0.3, 0.1, 0.4, 0.2, 0.5, 0.6];
        let table = BandTable {
            values: &values,
            phases: 3,
        };
        let by = objective_by_phase(Objective::Max, table);
        assert_eq!(by, vec![0.3, 0.5, 0.6]);
        for (ip, &value) in by.iter().enumerate() {
            let phi = ip as f64 * 0.5 / 3.0;
            assert_eq!(worst_within(Objective::Max, table, 0.5, phi, 0.0), value);
        }
        assert_eq!(worst_within(Objective::Max, table, 0.5, 0.0, 0.25), 0.6);
    }

    #[test]
    fn tolerances_parse_in_three_forms() {
        let ratio1 = TwoStagePhasing::new([12, 24, 12, 24]);
        let t: PhaseTolerance = "2%".parse().unwrap();
        assert_eq!(t, PhaseTolerance::OfRange(0.02));
        assert!((t.cycles(&ratio1) - 0.01).abs() < 1e-15);
        let d: PhaseTolerance = "1.5deg".parse().unwrap();
        // 12 teeth x 1.5 / 360 = 0.05 stage-II mesh cycles
        assert!((d.cycles(&ratio1) - 0.05).abs() < 1e-15);
        assert_eq!(
            "0.001".parse::<PhaseTolerance>().unwrap(),
            PhaseTolerance::Cycles(0.001)
        );
        for bad in ["-1%", "51%", "-0.1", "x", "nan", "-2deg", "inf"] {
            let e = bad.parse::<PhaseTolerance>().unwrap_err().to_string();
            assert!(e.contains("phase-tol"), "{bad}: {e}");
        }
    }
}

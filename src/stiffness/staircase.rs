//! The stiffness the dynamics uses (`--tvms`): the rectangular wave, or the mesh curve `k(s)`
//! itself (for the Runge-Kutta reference) and its staircase of cell means (for the exact
//! engine, which needs stiffness constant between instants known in advance).

use super::quadrature::gauss_legendre;
use super::wave::RectangularWave;
use crate::error::{Error, Result};
use crate::spelling::spelled;

spelled! {
    /// Which stiffness drives the dynamics.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Tvms for "stiffness mode (tvms)" {
        /// The paper's rectangular wave, its levels `n k_t, (n + 1) k_t` from the method's mean.
        #[default]
        Rect,
        /// The method's mesh curve `k(s)` (a staircase of cell means in the exact engine).
        Curve,
    }
}

/// Fewest and most staircase levels per mesh cycle: the exact engine keeps one system per
/// level of each stage and contact region, `levels^2 x 9` of them.
pub const MIN_LEVELS: u32 = 2;
pub const MAX_LEVELS: u32 = 64;

/// `--tvms-levels` within `MIN_LEVELS..=MAX_LEVELS`.
pub fn check_levels(levels: u32) -> Result<()> {
    if (MIN_LEVELS..=MAX_LEVELS).contains(&levels) {
        return Ok(());
    }
    Err(Error::invalid(
        "tvms_levels",
        levels,
        &format!(
            "the staircase takes {MIN_LEVELS} to {MAX_LEVELS} levels per mesh cycle (the exact \
             engine keeps levels^2 x 9 linear systems)"
        ),
    ))
}

/// Nodes of the single-pair table over the contact `u in [0, eps]`.
const TABLE: usize = 2000;
/// Composite Gauss-Legendre panels and nodes for a staircase cell's mean.
const CELL_PANELS: usize = 8;
const CELL_NODES: usize = 4;

/// One stage's mesh curve relative to the wave's mean, `kappa(s) = k(s) / kbar`, from the
/// single-pair curve tabulated at [`TABLE`] nodes and read by linear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshCurve {
    wave: RectangularWave,
    /// `k(u_i) / kbar` at `u_i = eps i / TABLE`.
    table: Vec<f64>,
}

impl MeshCurve {
    /// The curve of a pair of stiffness `pair(u)` [N/m] at contact age `u` (base pitches).
    pub fn new(wave: RectangularWave, pair: impl Fn(f64) -> f64) -> Self {
        let eps = wave.contact_ratio;
        let kbar = wave.mean();
        let table = (0..=TABLE)
            .map(|i| pair(eps * i as f64 / TABLE as f64) / kbar)
            .collect();
        MeshCurve { wave, table }
    }

    fn pair(&self, u: f64) -> f64 {
        let x = (u / self.wave.contact_ratio * TABLE as f64).clamp(0.0, TABLE as f64);
        let i = (x.floor() as usize).min(TABLE - 1);
        let f = x - i as f64;
        self.table[i] * (1.0 - f) + self.table[i + 1] * f
    }

    /// `kappa` at cycle position `s` with `pairs` in contact (ages `s, s + 1, ...`); `s` may
    /// sit at either end of its zone, so a step ending on a switch sees its own side.
    pub fn kappa(&self, s: f64, pairs: u32) -> f64 {
        (0..pairs).map(|k| self.pair(s + k as f64)).sum()
    }

    /// `kappa` at any mesh state `s` (reduced mod 1).
    pub fn kappa_at(&self, s: f64) -> f64 {
        let s = s.rem_euclid(1.0);
        self.kappa(s, self.wave.pairs(s))
    }

    /// Mean of `kappa` over `[a, b]` within one zone of `pairs`.
    fn mean(&self, a: f64, b: f64, pairs: u32) -> f64 {
        let h = (b - a) / CELL_PANELS as f64;
        let sum: f64 = (0..CELL_PANELS)
            .flat_map(|i| gauss_legendre(CELL_NODES, a + i as f64 * h, a + (i + 1) as f64 * h))
            .map(|(s, w)| w * self.kappa(s, pairs))
            .sum();
        sum / (b - a)
    }
}

/// One stage's stiffness as constant levels over a mesh cycle: level `ids[i]` on
/// `[starts[i], starts[i + 1])`, relative stiffness `kappa[level]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Staircase {
    pub starts: Vec<f64>,
    pub ids: Vec<usize>,
    pub kappa: Vec<f64>,
}

impl Staircase {
    /// The rectangular wave: level 0 the `n`-pair stiffness, level 1 the `n + 1`-pair one
    /// (the `n + 1` zone first in the cycle).
    pub fn rect(w: &RectangularWave) -> Self {
        let n = w.min_pairs();
        let kappa = vec![w.relative(n), w.relative(n + 1)];
        let sp = w.switch_point();
        let (starts, ids) = if sp > 0.0 {
            (vec![0.0, sp], vec![1, 0])
        } else {
            (vec![0.0], vec![0])
        };
        Staircase { starts, ids, kappa }
    }

    /// `levels` cells of the curve's means, the double- and single-contact zones cut apart
    /// (no cell straddles the jump) and split in proportion to their lengths.
    pub fn of_curve(curve: &MeshCurve, levels: u32) -> Self {
        let w = curve.wave;
        let sp = w.switch_point();
        let n = levels as usize;
        let in_double = if sp > 0.0 {
            ((n as f64 * sp).round() as usize).clamp(1, n - 1)
        } else {
            0
        };
        let zones = [
            (0.0, sp, in_double, w.min_pairs() + 1),
            (sp, 1.0, n - in_double, w.min_pairs()),
        ];
        let mut starts = Vec::with_capacity(n);
        let mut kappa = Vec::with_capacity(n);
        for (a, b, cells, pairs) in zones {
            for i in 0..cells {
                let lo = a + (b - a) * i as f64 / cells as f64;
                let hi = a + (b - a) * (i + 1) as f64 / cells as f64;
                starts.push(lo);
                kappa.push(curve.mean(lo, hi, pairs));
            }
        }
        Staircase {
            ids: (0..n).collect(),
            starts,
            kappa,
        }
    }

    /// Number of levels.
    pub fn count(&self) -> usize {
        self.kappa.len()
    }

    /// Level at cycle position `s in [0, 1)`.
    pub fn level_at(&self, s: f64) -> usize {
        let i = self.starts.partition_point(|&b| b <= s).saturating_sub(1);
        self.ids[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear single-pair curve `k(u) = 1 + u`: the cell means are the curve at the cell
    /// centres (exact for a linear function), and the staircase's mean is the curve's.
    #[test]
    fn staircase_of_a_linear_pair_curve_has_the_cell_centre_values() {
        let wave = RectangularWave::new(1.6, 1.0);
        let curve = MeshCurve::new(wave, |u| 1.0 + u);
        let st = Staircase::of_curve(&curve, 10);
        assert_eq!(st.count(), 10);
        // 6 cells in the double zone [0, 0.6), 4 in the single zone
        assert!((st.starts[6] - 0.6).abs() < 1e-15);
        for i in 0..10 {
            let hi = if i + 1 < 10 { st.starts[i + 1] } else { 1.0 };
            let mid = 0.5 * (st.starts[i] + hi);
            let pairs = if mid < 0.6 { 2 } else { 1 };
            let want: f64 = (0..pairs).map(|k| 1.0 + mid + k as f64).sum::<f64>() / 1.6;
            assert!((st.kappa[i] - want).abs() < 1e-12, "cell {i}");
            assert_eq!(st.level_at(mid), i);
        }
    }

    #[test]
    fn rect_staircase_has_the_wave_levels() {
        let wave = RectangularWave::new(1.6, 3.0);
        let st = Staircase::rect(&wave);
        assert_eq!(st.kappa, vec![1.0 / 1.6, 2.0 / 1.6]);
        assert_eq!(st.level_at(0.3), 1);
        assert_eq!(st.level_at(0.7), 0);
        assert!(check_levels(65).is_err() && check_levels(1).is_err());
    }
}

//! Exponentials at the rungs of a fine ladder, `e^{A j d}` for `j = 0..=RUNGS`, `d = h / RUNGS`
//! (`h` the longest substep): an advance of any length `t <= h` is then one product with the
//! nearest rung and a short power series over the rest, `|t - j d| <= d / 2`.
//!
//! Over half a rung (`rho t <= 1 / (2 RUNGS)`) the series needs about half the terms it needs
//! over a whole substep (`rho t` up to one radian). The crossings' two advances of arbitrary
//! length (to the crossing, and from it to the next grid point) are most of the engine's
//! work, so this is where it pays. More rungs take fewer instructions in the advances but more
//! to build (a product per rung) and more memory; [`RUNGS`] is the count that ran fastest (the
//! figures: `docs/engine-perf.md`, numbers behind the constants).

use super::expm::{Mat, Operator, Series, Vector, expm};

/// Rungs per longest substep.
pub const RUNGS: usize = 8;

pub struct Ladder<const N: usize> {
    d: f64,
    inv_d: f64,
    /// `e^{A j d}`, `j = 0..=RUNGS` (rung 0, the identity, is not used).
    rungs: Vec<Mat<N>>,
}

impl<const N: usize> Ladder<N> {
    /// The ladder of `a` up to `h`. Rung `j` is formed from rungs `j / 2` and 1 (`log2 j`
    /// products deep, so its round-off is a few ulps).
    pub fn new(a: &Mat<N>, h: f64) -> Self {
        let d = h / RUNGS as f64;
        let mut rungs = Vec::with_capacity(RUNGS + 1);
        rungs.push(Mat::<N>::identity());
        rungs.push(expm(a, d));
        for j in 2..=RUNGS {
            let half = rungs[j / 2];
            let e = if j % 2 == 0 {
                half * half
            } else {
                rungs[j - 1] * rungs[1]
            };
            rungs.push(e);
        }
        Ladder {
            d,
            inv_d: 1.0 / d,
            rungs,
        }
    }

    /// `e^{A t} z` for `a` (the same `A`, applied through its structure): the nearest rung,
    /// then the series over the rest. Lengths off the ladder (`t < 0` or past `h`) go by the
    /// series alone.
    #[inline]
    pub fn advance(&self, a: &impl Operator<N>, z: &Vector<N>, t: f64) -> Vector<N> {
        // round by truncation (no libm call on baseline x86-64; a negative t goes below)
        let j = (t * self.inv_d + 0.5) as usize;
        if t < 0.0 || j > RUNGS {
            return Series::advance(a, z, t);
        }
        let r = t - j as f64 * self.d;
        if j == 0 {
            Series::advance(a, z, r)
        } else {
            Series::advance(a, &(self.rungs[j] * z), r)
        }
    }
}

/// `z(t)` on a step from `z` (at 0) to `zb` (at `len`), `0 <= t <= len`: from `z` by the ladder
/// when there is one, else by the series from the nearer end (the shorter series).
#[inline]
pub fn within_step<const N: usize>(
    ladder: Option<&Ladder<N>>,
    a: &impl Operator<N>,
    [z, zb]: [&Vector<N>; 2],
    len: f64,
    t: f64,
) -> Vector<N> {
    match ladder {
        Some(l) => l.advance(a, z, t),
        None if t <= 0.5 * len => Series::advance(a, z, t),
        None => Series::advance(a, zb, t - len),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::params::GearTrainParams;
    use crate::solve::exact::system::Lti;

    /// Every length on and between the rungs gives `expm(A t) z` (scaling and squaring, another
    /// path) to round-off, in states with and without contact, and lengths off the ladder fall
    /// back to the series. (Both paths round at a few ulps of `|z| = 1`: 2.0e-15 at worst here.)
    #[test]
    fn rung_and_rest_match_the_exponential() {
        let model = Model::new(&GearTrainParams::load("ratio1").unwrap()).unwrap();
        let lti = Lti::<7>::new(&model, 0.8);
        let h = 1.0 / lti.rho;
        let z = Vector::<7>::from_column_slice(&[0.3, -0.2, 0.5, 0.04, -0.7, 0.2, 1.0]);
        for s in [0, 4, 18, 35] {
            let ladder = Ladder::new(&lti.a[s], h);
            for i in 0..=97 {
                let t = h * i as f64 / 96.0;
                let got = ladder.advance(&lti.fast[s], &z, t);
                let want = expm(&lti.a[s], t) * z;
                assert!((got - want).amax() < 4e-15, "s {s} t {t}: {got} vs {want}");
            }
            let back = ladder.advance(&lti.fast[s], &z, -0.3 * h);
            assert_eq!(back, Series::advance(&lti.fast[s], &z, -0.3 * h));
        }
    }
}

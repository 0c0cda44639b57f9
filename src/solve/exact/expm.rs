//! Matrix exponentials of the augmented LTI system and their integrals, on the stack (no heap).
//!
//! `exp(A t)` by scaling and squaring with a Taylor core (Moler & Van Loan, "Nineteen dubious
//! ways to compute the exponential of a matrix, twenty-five years later", SIAM Review 45, 2003,
//! method 3): scale so `||A t 2^-s||_1 <= 1/4`, Taylor of degree 12 (truncation `< 3e-18`),
//! square `s` times. The step integrals are the blocks of Van Loan's block exponential
//! (C. Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC 23, 1978):
//! `exp([[-A^T, Q], [0, A]] h) = [[F11, F12], [0, F22]]`, `F22 = e^{Ah}`,
//! `int_0^h e^{A^T t} Q e^{A t} dt = F22^T F12`. Squaring the block matrix is the doubling rule
//! `M(2d) = M(d) + E(d)^T M(d) E(d)`, so we form `M` on the scaled step by its Taylor series and
//! double it along with `E`, never building the 2N x 2N matrix.

use nalgebra::{SMatrix, SVector};

pub type Mat<const N: usize> = SMatrix<f64, N, N>;
pub type Vector<const N: usize> = SVector<f64, N>;

/// Taylor degree on the scaled matrix.
const DEGREE: usize = 12;
// `taylor` splits the degree as 3 x 4
const _: () = assert!(DEGREE == 12);
/// Largest `||A t||_1` of the scaled matrix.
const SCALED_NORM: f64 = 0.25;
/// Terms of the vector series `e^{At} z = sum (At)^k z / k!` (used for `||A t|| <= 1`):
/// `1/21! < 2e-20`.
pub const SERIES_TERMS: usize = 22;

/// `||A||_1`, the largest column sum.
pub fn norm1<const N: usize>(a: &Mat<N>) -> f64 {
    let mut best: f64 = 0.0;
    for j in 0..N {
        let mut col = 0.0;
        for i in 0..N {
            col += a[(i, j)].abs();
        }
        best = best.max(col);
    }
    best
}

/// `s` and `t 2^-s` with `||A t 2^-s||_1 <= 1/4`.
fn scaling<const N: usize>(a: &Mat<N>, t: f64) -> (u32, f64) {
    let nrm = norm1(a) * t.abs();
    let s = if nrm <= SCALED_NORM {
        0
    } else {
        (nrm / SCALED_NORM).log2().ceil() as u32
    };
    (s, t / 2f64.powi(s as i32))
}

/// Taylor polynomial of `e^{A d}` (degree [`DEGREE`] = 12) by the Paterson-Stockmeyer scheme
/// (M. Paterson & L. Stockmeyer, SIAM J. Comput. 2, 1973): with `X = A d`,
/// `p = B0 + X^4 (B1 + X^4 (B2 + X^4 B3))`, `B_i = sum_{j<4} X^j / (4i + j)!` (`B3 = I / 12!`):
/// five matrix products (`X^2`, `X^3`, `X^4` and two in the outer Horner: its innermost
/// `X^4 B3` is a scaling) instead of twelve.
fn taylor<const N: usize>(a: &Mat<N>, d: f64) -> Mat<N> {
    let x1 = a * d;
    let x2 = x1 * x1;
    let x3 = x2 * x1;
    let x4 = x2 * x2;
    let f = &FACTORIAL_INV;
    // `B_i` element by element in one pass, summed in the order `((I f0 + X f1) + X^2 f2) +
    // X^3 f3` (the same bits as the matrix expression, without its temporaries)
    let block = |i: usize| {
        let [f0, f1, f2, f3] = [0, 1, 2, 3].map(|j| f[4 * i + j]);
        Mat::<N>::from_fn(|r, c| {
            let one = if r == c { f0 } else { 0.0 };
            ((one + x1[(r, c)] * f1) + x2[(r, c)] * f2) + x3[(r, c)] * f3
        })
    };
    // `X^4 (I / 12!)` as a scaling: the same bits as the product (its other terms are exact
    // zeros)
    let mut p = x4 * f[DEGREE] + block(2);
    for i in (0..2).rev() {
        p = x4 * p + block(i);
    }
    p
}

/// `1 / k!` for `k <= DEGREE`, each from the one before (as a loop at run time would).
const FACTORIAL_INV: [f64; DEGREE + 1] = {
    let mut f = [1.0; DEGREE + 1];
    let mut k = 1;
    while k <= DEGREE {
        f[k] = f[k - 1] / k as f64;
        k += 1;
    }
    f
};

/// `e^{A t}`.
pub fn expm<const N: usize>(a: &Mat<N>, t: f64) -> Mat<N> {
    let (s, d) = scaling(a, t);
    let mut e = taylor(a, d);
    for _ in 0..s {
        e = e * e;
    }
    e
}

/// A linear map applied to vectors: a matrix, or a matrix applied through its known structure
/// ([`super::system::Structured`]), with what the power series needs to know of its size.
pub trait Operator<const N: usize> {
    fn apply(&self, v: &Vector<N>) -> Vector<N>;
    /// [`Operator::apply`] to a vector whose constant (last) component is zero, as every power
    /// `A^k z`, `k >= 1`, is (the last row of `A` is zero): the constant column can be skipped.
    #[inline]
    fn apply_power(&self, v: &Vector<N>) -> Vector<N> {
        self.apply(v)
    }
    /// `(rho, g)` with `|A^k v|_inf <= g rho^k |v|_inf` for every `k` and every `v` whose
    /// constant (last) component is zero.
    fn bound(&self) -> (f64, f64);
}

impl<const N: usize> Operator<N> for Mat<N> {
    #[inline]
    fn apply(&self, v: &Vector<N>) -> Vector<N> {
        self * v
    }
    fn bound(&self) -> (f64, f64) {
        let rho = (0..N)
            .map(|i| (0..N).map(|j| self[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        (rho, 1.0)
    }
}

/// A row vector `w` for scalar outputs `w . z` (dense, or [`super::system::Sparse`]).
pub trait Row<const N: usize> {
    fn dot(&self, z: &Vector<N>) -> f64;
}

impl<const N: usize> Row<N> for Vector<N> {
    #[inline]
    fn dot(&self, z: &Vector<N>) -> f64 {
        self.dot(z)
    }
}

/// Exact integrals over one step of length `h` for two measured components `rows` of `z`
/// (`z(t) = e^{At} z0`): `lin[m] . z0 = int_0^h z_r(t) dt` and
/// `z0^T quad[m] z0 = int_0^h z_r(t)^2 dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepIntegrals<const N: usize> {
    pub lin: [Vector<N>; 2],
    pub quad: [Mat<N>; 2],
    /// The state's solution with constant velocities `z_a` (`system::drift`), the rows' values
    /// `v_r` along it, and the step `h`: the forms are applied to `z0 - z_a`, and
    /// `int (v_r + d) = v_r h + int d`, `int (v_r + d)^2 = v_r^2 h + 2 v_r int d + int d^2`
    /// (as the sample sums, `sampling::SampleTable`: a small vibration keeps its digits).
    pub center: Option<(Vector<N>, [f64; 2], f64)>,
}

impl<const N: usize> StepIntegrals<N> {
    /// `[int z_r, int z_r^2]` for both components from the start state `z0`. (Not inlined:
    /// only the closed-form RMS calls it, and inlined it made the compiler's choices in the
    /// propagation loop worse for the sampled RMS too.)
    #[inline(never)]
    pub fn apply(&self, z0: &Vector<N>) -> [[f64; 2]; 2] {
        let d = match &self.center {
            Some((za, _, _)) => z0 - za,
            None => *z0,
        };
        let f = |m: usize| [self.lin[m].dot(&d), d.dot(&(self.quad[m] * d))];
        let mut out = [f(0), f(1)];
        if let Some((_, v, h)) = &self.center {
            for (a, &v) in out.iter_mut().zip(v) {
                a[1] += v * (h * v + 2.0 * a[0]);
                a[0] += h * v;
            }
        }
        out
    }

    /// Centred on `za` (see [`StepIntegrals::center`]) when there is one and `rows` are
    /// velocities (constant along it); `h` the step these integrals span.
    pub fn centered(mut self, za: Option<Vector<N>>, rows: [usize; 2], h: f64) -> Self {
        self.center = za
            .filter(|_| rows.iter().all(|r| (3..6).contains(r)))
            .map(|za| (za, rows.map(|r| za[r]), h));
        self
    }
}

/// `e^{A h}` and the [`StepIntegrals`] of components `rows` (Van Loan, by doubling).
pub fn expm_with_integrals<const N: usize>(
    a: &Mat<N>,
    h: f64,
    rows: [usize; 2],
) -> (Mat<N>, StepIntegrals<N>) {
    let (s, d) = scaling(a, h);
    let mut e = taylor(a, d);
    let mut out = StepIntegrals {
        lin: [Vector::<N>::zeros(); 2],
        quad: [Mat::<N>::zeros(); 2],
        center: None,
    };
    for (m, &r) in rows.iter().enumerate() {
        // r(t) = e^{A^T t} e_r = sum_k q_k t^k with q_k = (A^T)^k e_r / k!
        let mut q = [Vector::<N>::zeros(); DEGREE + 1];
        q[0][r] = 1.0;
        for k in 1..=DEGREE {
            q[k] = a.tr_mul(&q[k - 1]) / k as f64;
        }
        // weights w_j = d^(j+1) / (j+1) of int_0^d t^j dt
        let mut w = [0.0; 2 * DEGREE + 1];
        let mut dp = d;
        for (j, wj) in w.iter_mut().enumerate() {
            *wj = dp / (j + 1) as f64;
            dp *= d;
        }
        let mut lin = Vector::<N>::zeros();
        let mut quad = Mat::<N>::zeros();
        for k in 0..=DEGREE {
            lin += q[k] * w[k];
            // sum_l w_{k+l} q_k q_l^T = q_k (sum_l w_{k+l} q_l)^T: one rank-1 update per k
            let mut r = Vector::<N>::zeros();
            for l in 0..=DEGREE {
                r += q[l] * w[k + l];
            }
            quad.ger(1.0, &q[k], &r, 1.0);
        }
        out.lin[m] = lin;
        out.quad[m] = quad;
    }
    for _ in 0..s {
        for m in 0..2 {
            out.lin[m] += e.tr_mul(&out.lin[m]);
            out.quad[m] += e.tr_mul(&(out.quad[m] * e));
        }
        e = e * e;
    }
    (e, out)
}

/// The Taylor terms `v_k = (A t)^k z / k!`-generating vectors `A^k z / k!` of the solution from
/// `z`, so that `z(t) = sum_k v_k t^k` for `|t| ||A|| <= 1` (truncation below 1e-19 relative).
#[derive(Debug, Clone, Copy)]
pub struct Series<const N: usize> {
    pub v: [Vector<N>; SERIES_TERMS],
    /// Terms in use (the rest are zero).
    pub n: usize,
}

impl<const N: usize> Series<N> {
    /// All [`SERIES_TERMS`] terms.
    pub fn new(a: &impl Operator<N>, z: &Vector<N>) -> Self {
        Self::within(a, z, f64::INFINITY)
    }

    /// Enough terms for [`SERIES_TOL`] `max|z|` at `|t| <= len`, counted before they are
    /// formed. The terms after the first are `v_k = A^(k-1) v_1 / k!` and `v_1` has a zero
    /// constant component, so (Operator::bound) `|v_k| len^k <= g |v_1| len x^(k-1) / k!` with
    /// `x = rho len`, and once `x <= (k+1) / 2` the tail after `k` is at most that bound again.
    pub fn within(a: &impl Operator<N>, z: &Vector<N>, len: f64) -> Self {
        let mut s = Self::empty();
        s.fill(a, z, len);
        s
    }

    /// The series of the zero state (a buffer for [`Series::fill`]).
    pub fn empty() -> Self {
        Series {
            v: [Vector::<N>::zeros(); SERIES_TERMS],
            n: 1,
        }
    }

    /// [`Series::within`] in place (terms past `n` are left as they were, unused).
    pub fn fill(&mut self, a: &impl Operator<N>, z: &Vector<N>, len: f64) {
        let v = &mut self.v;
        v[0] = *z;
        v[1] = a.apply(z);
        let n = if len.is_finite() {
            terms(a, z, &v[1], len)
        } else {
            SERIES_TERMS
        };
        for k in 2..n {
            v[k] = a.apply_power(&v[k - 1]) * INV[k - 1];
        }
        self.n = n;
    }

    /// The number of terms [`Series::within`] takes for `z` over `len`.
    pub fn terms_for(a: &impl Operator<N>, z: &Vector<N>, len: f64) -> usize {
        terms(a, z, &a.apply(z), len)
    }

    /// `e^{A t} z` without keeping the terms: the series summed as it is formed, with the same
    /// term count as [`Series::within`] for `len = |t|`.
    pub fn advance(a: &impl Operator<N>, z: &Vector<N>, t: f64) -> Vector<N> {
        // the powers `A^k z` unscaled, and their coefficients `t^k / k!` in a scalar chain of
        // their own: the vector chain, which bounds the time, is then the products alone; the
        // term count's bound (`Truncation`, as in `terms`) runs alongside in a third
        let mut power = a.apply(z);
        let mut bound = Truncation::new(a, z, &power, t);
        let mut c = t;
        let mut sum = *z + power * c;
        let mut k = 1;
        while bound.more(k) {
            k += 1;
            bound.next(k);
            power = a.apply_power(&power);
            c *= t * INV[k - 1];
            sum += power * c;
        }
        sum
    }

    /// `z(t)` by Horner's rule.
    #[inline]
    pub fn at(&self, t: f64) -> Vector<N> {
        let mut z = self.v[self.n - 1];
        for k in (0..self.n - 1).rev() {
            z = z * t + self.v[k];
        }
        z
    }

    /// The gap rows `(A^T)^k w / k!` for every term: `w . z(t) = sum_k (rows[k] . z) t^k`, so
    /// a scalar's series costs one dot per term instead of a state series.
    pub fn rows(a: &Mat<N>, w: &Vector<N>) -> [Vector<N>; SERIES_TERMS] {
        let mut rows = [Vector::<N>::zeros(); SERIES_TERMS];
        rows[0] = *w;
        for k in 1..SERIES_TERMS {
            rows[k] = a.tr_mul(&rows[k - 1]) * INV[k - 1];
        }
        rows
    }

    /// Coefficients `c_k = w . v_k` of the scalar `w . z(t) = sum c_k t^k`.
    #[inline]
    pub fn project(&self, w: &impl Row<N>) -> Poly {
        let mut c = [0.0; SERIES_TERMS];
        for (k, ck) in c.iter_mut().enumerate().take(self.n) {
            *ck = Row::dot(w, &self.v[k]);
        }
        Poly { c, n: self.n }
    }

    /// `[int_0^t z_r, int_0^t z_r^2]` for both components `rows`, from the polynomial
    /// `z_r(s) = sum b_k (s/t)^k`: `t sum b_k / (k+1)` and `t sum_{k,l} b_k b_l / (k+l+1)`.
    #[allow(clippy::needless_range_loop)]
    pub fn integrals(&self, t: f64, rows: [usize; 2]) -> [[f64; 2]; 2] {
        let n = self.n;
        rows.map(|r| {
            let mut b = [0.0; SERIES_TERMS];
            let mut tk = 1.0;
            for k in 0..n {
                b[k] = self.v[k][r] * tk;
                tk *= t;
            }
            let mut lin = 0.0;
            let mut sq = 0.0;
            for k in 0..n {
                lin += b[k] * INV[k];
                // symmetric double sum: diagonal once, off-diagonal twice
                let mut row = 0.5 * b[k] * INV[2 * k];
                for l in k + 1..n {
                    row += b[l] * INV[k + l];
                }
                sq += 2.0 * b[k] * row;
            }
            [t * lin, t * sq]
        })
    }
}

/// The number of terms for [`SERIES_TOL`] `max|z|` at `|t| <= len` (see [`Series::within`]), given
/// `v1 = A z`.
fn terms<const N: usize>(a: &impl Operator<N>, z: &Vector<N>, v1: &Vector<N>, len: f64) -> usize {
    let mut bound = Truncation::new(a, z, v1, len);
    let mut k = 1;
    while bound.more(k) {
        k += 1;
        bound.next(k);
    }
    k + 1
}

/// Truncation tolerance of the vector series, relative to `max|z|`: half the unit round-off
/// (`2^-53 = 1.1e-16`), the criterion of Al-Mohy & Higham's `expmv` (SIAM J. Sci. Comput. 33,
/// 2011), so the terms left out are below the rounding of the sum itself.
pub const SERIES_TOL: f64 = 0.5e-16;

/// The bound `b_k >= |A^k z| len^k / k!` (`g rho^k`, [`Operator::bound`]) against the series'
/// tolerance [`SERIES_TOL`] `max|z|`: the one term count of [`terms`] and [`Series::advance`].
struct Truncation {
    x: f64,
    tol: f64,
    b: f64,
}

impl Truncation {
    /// `b_1` from `v1 = A z`.
    #[inline]
    fn new<const N: usize>(a: &impl Operator<N>, z: &Vector<N>, v1: &Vector<N>, len: f64) -> Self {
        let (rho, g) = a.bound();
        Truncation {
            x: rho * len.abs(),
            tol: SERIES_TOL * amax(z),
            b: g * amax(v1) * len.abs(),
        }
    }

    /// Whether a term past the first `k` is needed: its bound is above the tolerance, or the
    /// terms have not yet passed their peak (`k + 1 < 2 x`).
    #[inline]
    fn more(&self, k: usize) -> bool {
        k + 1 < SERIES_TERMS && (self.b > self.tol || 2.0 * self.x > (k + 1) as f64)
    }

    /// `b_k` from `b_(k-1)`.
    #[inline]
    fn next(&mut self, k: usize) {
        self.b *= self.x * INV[k - 1];
    }
}

/// `max_i |v_i|`, in plain code: nalgebra's generic `amax` goes through simba's SIMD traits
/// and costs several times more here (a NaN is skipped; the engine's finiteness check sees it).
#[inline]
fn amax<const N: usize>(v: &Vector<N>) -> f64 {
    let mut m = 0.0;
    for x in v.iter() {
        let a = x.abs();
        if a > m {
            m = a;
        }
    }
    m
}

/// `1 / (j + 1)`.
const INV: [f64; 2 * SERIES_TERMS] = {
    let mut t = [0.0; 2 * SERIES_TERMS];
    let mut j = 0;
    while j < 2 * SERIES_TERMS {
        t[j] = 1.0 / (j + 1) as f64;
        j += 1;
    }
    t
};

/// A truncated power series in `t`: `sum_{k < n} c_k t^k`.
#[derive(Debug, Clone, Copy)]
pub struct Poly {
    pub c: [f64; SERIES_TERMS],
    pub n: usize,
}

impl Poly {
    /// The first `n` coefficients of `w . z(t)` from the rows of [`Series::rows`].
    #[inline]
    pub fn from_rows<const N: usize>(
        rows: &[Vector<N>; SERIES_TERMS],
        z: &Vector<N>,
        n: usize,
    ) -> Self {
        let mut c = [0.0; SERIES_TERMS];
        for (ck, r) in c.iter_mut().zip(rows).take(n) {
            *ck = r.dot(z);
        }
        Poly { c, n }
    }

    /// From coefficients (the rest zero).
    pub fn from_coefficients(c: &[f64]) -> Self {
        let mut q = [0.0; SERIES_TERMS];
        q[..c.len()].copy_from_slice(c);
        Poly {
            c: q,
            n: c.len().max(1),
        }
    }

    /// Value and first two derivatives at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let c = &self.c;
        let (mut p, mut dp, mut ddp) = (c[self.n - 1], 0.0, 0.0);
        for k in (0..self.n - 1).rev() {
            ddp = ddp * t + 2.0 * dp;
            dp = dp * t + p;
            p = p * t + c[k];
        }
        (p, dp, ddp)
    }

    /// Value and slope at `t`.
    #[inline]
    pub fn value_slope(&self, t: f64) -> (f64, f64) {
        let c = &self.c;
        let (mut p, mut dp) = (c[self.n - 1], 0.0);
        for k in (0..self.n - 1).rev() {
            dp = dp * t + p;
            p = p * t + c[k];
        }
        (p, dp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator() -> Mat<3> {
        // x'' = -w^2 x - 2 z w x' + f, augmented with the constant 1
        let (w, z, f) = (1.7, 0.05, 0.8);
        Mat::<3>::new(0.0, 1.0, 0.0, -w * w, -2.0 * z * w, f, 0.0, 0.0, 0.0)
    }

    #[test]
    fn expm_matches_nalgebra_exp() {
        let a = oscillator();
        for t in [1e-3, 0.3, 2.0, 17.0] {
            let e = expm(&a, t);
            let r = (a * t).exp();
            assert!((e - r).norm() < 1e-12 * r.norm(), "t {t}");
        }
    }

    #[test]
    fn series_matches_expm_inside_its_range() {
        let a = oscillator();
        let z = Vector::<3>::new(0.3, -0.2, 1.0);
        let s = Series::new(&a, &z);
        let t = 1.0 / norm1(&a);
        assert!((s.at(t) - expm(&a, t) * z).norm() < 1e-15);
        // summed as formed, forwards and backwards
        for t in [t, -t, 0.01 * t] {
            assert!((Series::advance(&a, &z, t) - expm(&a, t) * z).norm() < 1e-15);
        }
        let (p, dp, _) = s.project(&Vector::<3>::new(1.0, 0.0, 0.0)).eval(t);
        let ze = expm(&a, t) * z;
        assert!((p - ze[0]).abs() < 1e-15 && (dp - ze[1]).abs() < 1e-14);
    }

    #[test]
    fn van_loan_integrals_match_fine_quadrature() {
        let a = oscillator();
        let z = Vector::<3>::new(0.3, -0.2, 1.0);
        let h = 2.5;
        let (e, ints) = expm_with_integrals(&a, h, [0, 1]);
        assert!((e - (a * h).exp()).norm() < 1e-12);
        let got = ints.apply(&z);
        // composite Simpson on 20000 intervals of the exact solution
        let n = 20000;
        let mut acc = [[0.0; 2]; 2];
        for i in 0..=n {
            let t = h * i as f64 / n as f64;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            } * h
                / (3.0 * n as f64);
            let zt = expm(&a, t) * z;
            for (m, r) in [0, 1].into_iter().enumerate() {
                acc[m][0] += w * zt[r];
                acc[m][1] += w * zt[r] * zt[r];
            }
        }
        for m in 0..2 {
            for q in 0..2 {
                assert!(
                    (got[m][q] - acc[m][q]).abs() < 1e-11 * acc[m][q].abs().max(1.0),
                    "{m} {q}: {} vs {}",
                    got[m][q],
                    acc[m][q]
                );
            }
        }
        // the series integrals agree on a short step
        let hs = 0.3;
        let (_, short) = expm_with_integrals(&a, hs, [0, 1]);
        let poly = Series::new(&a, &z).integrals(hs, [0, 1]);
        let exact = short.apply(&z);
        for m in 0..2 {
            for q in 0..2 {
                assert!((poly[m][q] - exact[m][q]).abs() < 1e-15);
            }
        }
    }
}

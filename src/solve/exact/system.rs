//! The 36 linear time-invariant systems between events, in augmented homogeneous form.
//!
//! With stiffness levels and contact regions frozen, `u'' = p - K D (u - e(t) - o) - C u'`
//! (model/mod.rs) with `D = diag(kappa1 [contact1], 1, kappa2 [contact2])` and offsets
//! `o_j = +beta_j` (drive side), `-beta_j` (back side). The state is augmented to
//! `z = [u, u', (sin th1, cos th1, sin th2, cos th2,) 1]` so that `z' = A z` carries the constant
//! forcing `p + K D o` in its last column and, when the static transmission error
//! `e_j = te_j sin th_j` is on (N = 11), the two mesh-frequency oscillators
//! `th1' = Omega`, `th2' = (z3/z2) Omega` exactly: still LTI, no approximation.

use super::expm::{Mat, Operator, Row, Vector};
use crate::model::{Contact, Model};

/// Contact regions of both stages (3 per stage).
pub const CONTACTS: usize = 9;

/// Systems of `model`: stiffness levels of both stages (`Model::stairs`; 2 each for the
/// rectangular wave, 36 systems) x contact regions.
pub fn state_count(model: &Model) -> usize {
    model.stairs[0].count() * model.stairs[1].count() * CONTACTS
}

/// The combined stiffness level of `levels` (stage II's count `n1`).
#[inline]
pub fn level_index(levels: [usize; 2], n1: usize) -> usize {
    levels[0] * n1 + levels[1]
}

/// Index of the state with combined stiffness `level` ([`level_index`]) and `contact`.
#[inline]
pub fn state_index(level: usize, contact: [Contact; 2]) -> usize {
    (level * 3 + contact[0].index()) * 3 + contact[1].index()
}

/// Augmented dimension without (7) and with (11) the transmission-error oscillators.
pub const PLAIN: usize = 7;
pub const WITH_TE: usize = 11;

pub struct Lti<const N: usize> {
    /// `A` per state.
    pub a: Vec<Mat<N>>,
    /// Gap `d_j = u_j - e_j = gap[j] . z` per stage, sparse and dense.
    pub gap: [Sparse<N>; 2],
    pub gap_dense: [Vector<N>; 2],
    /// `A` per state applied through its structure (the power series' operator).
    pub fast: Vec<Structured<N>>,
    /// `A^T gap[j]` per state: `d_j' = rate[s][j] . z`.
    pub rate: Vec<[Sparse<N>; 2]>,
    /// `(A^T)^2 gap[j]` per state: `d_j'' = accel[s][j] . z`.
    pub accel: Vec<[Vector<N>; 2]>,
    /// Bound on the spectral radius of every dynamic block (all but the constant row and
    /// column): the largest diagonally scaled infinity norm, see [`scaled_norm`].
    pub rho: f64,
    /// Angular frequencies of the transmission-error oscillators in `tau`.
    pub te_omega: [f64; 2],
    /// The solution of constant velocity per state ([`drift`]), which the closed-form RMS sums
    /// are centred on.
    pub drift: Vec<Option<Vector<N>>>,
}

impl<const N: usize> Lti<N> {
    /// The systems of `model` at `Omega` (`d tau / d c = 2 pi / Omega`).
    pub fn new(model: &Model, omega: f64) -> Self {
        assert!(N == PLAIN || N == WITH_TE, "augmented dimension 7 or 11");
        let te = N == WITH_TE;
        let te_omega = [omega, model.mesh_ratio() * omega];
        let states = state_count(model);
        let n1 = model.stairs[1].count();
        let mut a = Vec::with_capacity(states);
        let mut rate = Vec::with_capacity(states);
        let mut accel = Vec::with_capacity(states);
        let mut fast = Vec::with_capacity(states);
        let mut gap = [Vector::<N>::zeros(); 2];
        gap[0][0] = 1.0;
        gap[1][2] = 1.0;
        if te {
            gap[0][6] = -model.te[0];
            gap[1][8] = -model.te[1];
        }
        let mut rho: f64 = 0.0;
        let mut drifts = Vec::with_capacity(states);
        for l0 in 0..model.stairs[0].count() {
            for l1 in 0..n1 {
                for c0 in Contact::ALL {
                    for c1 in Contact::ALL {
                        let levels = [l0, l1];
                        let contact = [c0, c1];
                        debug_assert_eq!(state_index(level_index(levels, n1), contact), a.len());
                        let m = Self::matrix(model, levels, contact, te, te_omega);
                        let bound = scaled_norm(&m);
                        rho = rho.max(bound.0);
                        let rates = gap.map(|g| m.tr_mul(&g));
                        rate.push(rates.map(|r| Sparse::new(&r)));
                        accel.push(rates.map(|r| m.tr_mul(&r)));
                        fast.push(Structured::new(&m, te_omega, bound));
                        drifts.push(drift(&m));
                        a.push(m);
                    }
                }
            }
        }
        Lti {
            a,
            fast,
            gap: gap.map(|g| Sparse::new(&g)),
            gap_dense: gap,
            rate,
            accel,
            rho,
            te_omega,
            drift: drifts,
        }
    }

    fn matrix(
        model: &Model,
        levels: [usize; 2],
        contact: [Contact; 2],
        te: bool,
        te_omega: [f64; 2],
    ) -> Mat<N> {
        let d = model.stiffness_factors(&levels, &contact);
        let offset = |c: Contact, beta: f64| match c {
            Contact::Drive => beta,
            Contact::Separated => 0.0,
            Contact::Back => -beta,
        };
        let o = [
            offset(contact[0], model.beta[0]),
            0.0,
            offset(contact[1], model.beta[1]),
        ];
        // the dynamic block from the model, then the forcing (and oscillator) columns
        let mut m = Mat::<N>::zeros();
        m.fixed_view_mut::<6, 6>(0, 0)
            .copy_from(&model.dynamic_matrix(&levels, &contact));
        for i in 0..3 {
            let mut f = model.p[i];
            for j in 0..3 {
                f += model.k[i][j] * d[j] * o[j];
            }
            m[(3 + i, N - 1)] = f;
            if te {
                m[(3 + i, 6)] = model.k[i][0] * d[0] * model.te[0];
                m[(3 + i, 8)] = model.k[i][2] * d[2] * model.te[1];
            }
        }
        if te {
            for (j, w) in te_omega.iter().enumerate() {
                m[(6 + 2 * j, 7 + 2 * j)] = *w;
                m[(7 + 2 * j, 6 + 2 * j)] = -*w;
            }
        }
        m
    }

    /// Augment `y` at mesh states `s` (stage-I and stage-II cycles).
    pub fn augment(&self, y: &crate::solve::StateVector, s: [f64; 2]) -> Vector<N> {
        let mut z = Vector::<N>::zeros();
        for i in 0..6 {
            z[i] = y[i];
        }
        if N == WITH_TE {
            for j in 0..2 {
                let th = 2.0 * std::f64::consts::PI * s[j];
                z[6 + 2 * j] = th.sin();
                z[7 + 2 * j] = th.cos();
            }
        }
        z[N - 1] = 1.0;
        z
    }
}

/// A row vector by its nonzeros, at most two: a gap is one coordinate (`u1` or `u3`), less
/// `te_j` times an oscillator state with transmission error, and its rate `A^T gap` is the
/// matching velocity and the other oscillator state. So `w . z` is two products, branch-free
/// (an unused slot has weight zero), instead of N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sparse<const N: usize> {
    idx: [usize; 2],
    val: [f64; 2],
}

impl<const N: usize> Sparse<N> {
    /// # Panics
    /// If `v` has more than two nonzeros (the gap rows and rates never do).
    pub fn new(v: &Vector<N>) -> Self {
        let mut out = Sparse {
            idx: [0; 2],
            val: [0.0; 2],
        };
        let mut n = 0;
        for (i, &x) in v.iter().enumerate() {
            if x != 0.0 {
                assert!(n < 2, "a gap row or rate with more than two nonzeros");
                out.idx[n] = i;
                out.val[n] = x;
                n += 1;
            }
        }
        out
    }
}

impl<const N: usize> Row<N> for Sparse<N> {
    #[inline]
    fn dot(&self, z: &Vector<N>) -> f64 {
        // through the slice: one bound check per index, where nalgebra's indexing checks both
        // the row and the column
        let z = z.as_slice();
        self.val[0] * z[self.idx[0]] + self.val[1] * z[self.idx[1]]
    }
}

/// An augmented `A` applied through its structure: rows 0-2 pick the velocities, rows 3-5 are
/// dense (the equations of motion), the oscillator rows rotate their pair, the constant row is
/// zero: 21 products instead of 49 (N = 7).
#[derive(Debug, Clone, Copy)]
pub struct Structured<const N: usize> {
    rows: [[f64; N]; 3],
    te_omega: [f64; 2],
    /// [`scaled_norm`] and its factor (`Operator::bound`).
    bound: (f64, f64),
}

impl<const N: usize> Structured<N> {
    /// `bound` is `scaled_norm(a)`, formed once for `rho` too.
    fn new(a: &Mat<N>, te_omega: [f64; 2], bound: (f64, f64)) -> Self {
        Structured {
            rows: std::array::from_fn(|i| std::array::from_fn(|j| a[(3 + i, j)])),
            te_omega,
            bound,
        }
    }
}

impl<const N: usize> Structured<N> {
    /// The transmission-error oscillators' rows of `A v` (none for `N = 7`).
    #[inline]
    fn oscillators(&self, v: &Vector<N>, out: &mut Vector<N>) {
        if N == WITH_TE {
            for j in 0..2 {
                let w = self.te_omega[j];
                out[6 + 2 * j] = w * v[7 + 2 * j];
                out[7 + 2 * j] = -w * v[6 + 2 * j];
            }
        }
    }
}

impl<const N: usize> Operator<N> for Structured<N> {
    #[inline]
    fn apply(&self, v: &Vector<N>) -> Vector<N> {
        // the dynamic columns, then the constant one: `(even + odd) + r[N-1] v[N-1]` per row
        let mut out = self.apply_power(v);
        for i in 0..3 {
            out[3 + i] += self.rows[i][N - 1] * v[N - 1];
        }
        out
    }

    /// `apply` without the constant column (`v[N - 1] = 0`).
    #[inline]
    fn apply_power(&self, v: &Vector<N>) -> Vector<N> {
        let mut out = Vector::<N>::zeros();
        for i in 0..3 {
            out[i] = v[3 + i];
            // two partial sums halve the dependency chain
            let r = &self.rows[i];
            let (mut even, mut odd) = (0.0, 0.0);
            for j in (0..N - 1).step_by(2) {
                even += r[j] * v[j];
                odd += r[j + 1] * v[j + 1];
            }
            out[3 + i] = even + odd;
        }
        self.oscillators(v, &mut out);
        out
    }

    fn bound(&self) -> (f64, f64) {
        self.bound
    }
}

/// `||S^-1 A S||_inf` of the dynamic block of `a` with `S = diag(1, 1, 1, s, s, s, 1, ...)`:
/// velocities scaled by `s`. Every such norm bounds the spectral radius; the unscaled one
/// overstates it by the stiffness row sums (several times for the presets). With the row sums
/// of the displacement (and oscillator) columns `a_i` and of the velocity columns `c_i` of
/// row `3 + i`, the norm is `max(s, max_i a_i / s + c_i, |oscillator rows|)`, smallest at
/// `s = max_i (c_i + sqrt(c_i^2 + 4 a_i)) / 2`.
///
/// Returns the norm and `max(s, 1/s)^2`, the factor that carries a bound in the scaled norm
/// back to the plain one (`Operator::bound`).
pub fn scaled_norm<const N: usize>(a: &Mat<N>) -> (f64, f64) {
    let row = |i: usize, cols: &mut dyn Iterator<Item = usize>| -> f64 {
        cols.map(|j| a[(i, j)].abs()).sum::<f64>()
    };
    let mut s: f64 = 0.0;
    let mut rows = [(0.0, 0.0); 3];
    for (i, r) in rows.iter_mut().enumerate() {
        let disp = row(3 + i, &mut (0..3).chain(6..N - 1));
        let vel = row(3 + i, &mut (3..6));
        *r = (disp, vel);
        s = s.max(0.5 * (vel + (vel * vel + 4.0 * disp).sqrt()));
    }
    let s = s.max(1e-300);
    let mut norm = (0..3)
        .map(|i| row(i, &mut (0..N - 1)) * s)
        .fold(0.0, f64::max);
    for (disp, vel) in rows {
        norm = norm.max(disp / s + vel);
    }
    for i in 6..N - 1 {
        norm = norm.max(row(i, &mut (0..N - 1)));
    }
    (norm, s.max(1.0 / s).powi(2))
}

/// The solution of `z' = A z` (augmented, without transmission error: `N = PLAIN`) whose
/// velocities are constant, `z_p(t) = z_a + t [v, 0, 0]`, as `z_a` (last component 1): in
/// contact the static equilibrium (`v = 0`); with a stage separated its gear drifts at the
/// velocity where the (always acting) mesh damping balances the load. It needs
/// `-K D u - C v + f = 0` with `K D v = 0` (a separated stage's position is free: 0 here), and
/// is kept only if it holds to round-off (it does not without damping, where a separated gear
/// accelerates).
///
/// The recorder's sample sums are taken about it (`super::sampling::SampleTable`): the
/// velocity of `z` is that of `z - z_a` plus `v`, and `z - z_a` is as small as the vibration,
/// where `z` holds displacements near the half clearance and the constant 1 (a vibration
/// below about 1e-5 of them lost its digits to cancellation in the quadratic forms).
pub fn drift<const N: usize>(a: &Mat<N>) -> Option<Vector<N>> {
    if N != PLAIN {
        return None;
    }
    // rows 3..6 of A are [-K D, -C, f]. A separated stage j has a zero column j in -K D (the
    // other columns are independent: K is positive definite), so K D v = 0 puts v on the
    // separated coordinates, and the accelerations vanish for the 3 unknowns
    // (u_j in contact, v_j separated): the columns of -K D or of -C, one 3x3 solve.
    let separated: [bool; 3] = std::array::from_fn(|j| (0..3).all(|i| a[(3 + i, j)] == 0.0));
    let m = nalgebra::Matrix3::from_fn(|i, j| {
        let col = if separated[j] { 3 + j } else { j };
        a[(3 + i, col)]
    });
    let f = nalgebra::Vector3::from_fn(|i, _| -a[(3 + i, N - 1)]);
    let x = m.lu().solve(&f)?;
    let mut z = Vector::<N>::zeros();
    for j in 0..3 {
        if separated[j] {
            z[3 + j] = x[j];
        } else {
            z[j] = x[j];
        }
    }
    z[N - 1] = 1.0;
    // the accelerations there, to round-off (not without damping: a separated gear accelerates)
    let residual = (0..3)
        .map(|i| (a.row(3 + i) * z)[0].abs())
        .fold(0.0, f64::max);
    let scale = (0..3)
        .map(|i| (0..N).map(|k| (a[(3 + i, k)] * z[k]).abs()).sum::<f64>())
        .fold(0.0, f64::max);
    (x.iter().all(|v| v.is_finite()) && residual <= 1e-12 * scale.max(1e-300)).then_some(z)
}

/// The physical state `[u, u']` of `dof` coordinates of an augmented one.
#[inline]
pub fn physical<const N: usize>(z: &Vector<N>, dof: usize) -> crate::solve::StateVector {
    crate::solve::StateVector::from_fn(dof, |i| z[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GearTrainParams;

    /// The structured product equals the dense one in every state (with transmission error), and
    /// the scaled norm bounds every eigenvalue while staying below the plain norm.
    #[test]
    fn structured_product_and_scaled_norm() {
        let params = GearTrainParams {
            te_amplitude_mm: [0.01, 0.02].into(),
            ..GearTrainParams::default()
        };
        let model = Model::new(&params).unwrap();
        let lti = Lti::<WITH_TE>::new(&model, 0.8);
        let z = Vector::<WITH_TE>::from_fn(|i, _| 0.3 + 0.17 * i as f64 - 0.05 * (i * i) as f64);
        for (a, f) in lti.a.iter().zip(&lti.fast) {
            let d = (f.apply(&z) - a * z).amax();
            assert!(d <= 1e-15 * (a * z).amax(), "{d:e}");
            let dynamic = a.fixed_view::<10, 10>(0, 0).into_owned();
            let radius = dynamic
                .complex_eigenvalues()
                .iter()
                .map(|e| e.norm())
                .fold(0.0, f64::max);
            let plain = (0..10)
                .map(|i| (0..10).map(|j| a[(i, j)].abs()).sum::<f64>())
                .fold(0.0, f64::max);
            let scaled = scaled_norm(a).0;
            assert!(
                radius <= scaled && scaled < plain,
                "{radius} {scaled} {plain}"
            );
        }
    }

    /// `A z` reproduces `Model::acceleration` in every state, with and without transmission error.
    #[test]
    fn matrices_reproduce_model_acceleration() {
        let params = GearTrainParams {
            te_amplitude_mm: [0.01, 0.02].into(),
            ..GearTrainParams::default()
        };
        let model = Model::new(&params).unwrap();
        let lti = Lti::<WITH_TE>::new(&model, 0.8);
        let y = [1.3, -0.4, 0.7, 0.2, -0.1, 0.3];
        let s = [0.17, 0.61];
        let z = lti.augment(&y.into(), s);
        let e = model.transmission_error(s);
        for l0 in 0..2 {
            for l1 in 0..2 {
                for c0 in Contact::ALL {
                    for c1 in Contact::ALL {
                        let idx = state_index(level_index([l0, l1], 2), [c0, c1]);
                        let kappa = [0, 1].map(|j| {
                            let w = model.waves[j];
                            w.relative(w.min_pairs() + [l0, l1][j] as u32)
                        });
                        let acc = model.acceleration(
                            [y[0], y[1], y[2]],
                            [y[3], y[4], y[5]],
                            kappa,
                            [c0, c1],
                            e,
                        );
                        let dz = lti.a[idx] * z;
                        for i in 0..3 {
                            assert!((dz[i] - y[3 + i]).abs() < 1e-14);
                            assert!((dz[3 + i] - acc[i]).abs() < 1e-12 * (1.0 + acc[i].abs()));
                        }
                        // the gap rate is the relative velocity minus e'
                        let de1 = model.te[0]
                            * 2.0
                            * std::f64::consts::PI
                            * (2.0 * std::f64::consts::PI * s[0]).cos()
                            * (0.8 / (2.0 * std::f64::consts::PI));
                        assert!((Row::dot(&lti.rate[idx][0], &z) - (y[3] - de1)).abs() < 1e-12);
                    }
                }
            }
        }
    }
}

//! The floor of another design: the arithmetic an eigen-basis ("modal") exact engine would do
//! per event, with none of its control flow, for issue 5's question whether any exact engine
//! could be 20x faster than RK at 1e-4 (`docs/engine-perf.md`, pass 7). `cargo bench --bench
//! floor`.
//!
//! In the modal basis of a state, `y(t) = y_p + 2 Re sum_k v_k q_k e^{lambda_k t}` over the three
//! modes with `Im lambda > 0` (ratio1's drive-drive state at Omega 0.8, from nalgebra's
//! eigenvalues), so an advance is three complex exponentials and a gap is three complex dots:
//!
//! - an advance of arbitrary length `t <= h` (to a crossing, or from it to the grid): the
//!   nearest of 1024 rungs `e^{lambda j d}` times a 4-term Taylor series of `e^{lambda r}`,
//!   `|lambda r| <= 1/2048` (to 4.5e-16 of libm's `exp`, checked below), and the gap: the
//!   cheapest form measured (64 rungs and 7 terms took 52-56 ns, libm 45 ns). Timed as
//!   throughput (independent advances) and as latency (each length depends on the last gap, as in
//!   Newton's iteration for a crossing);
//! - the same with libm's `exp` and `sin_cos` (what a plain implementation would call);
//! - a cached substep `q_k <- e^{lambda_k h} q_k` with the gap, its slope and a bound test;
//! - the change of basis at an event (`q' = T q + c`: a 6x6 real mat-vec).
//!
//! These are the pieces only; the benchmark asserts nothing about them.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Complex, Matrix6, Vector6};
use std::hint::black_box;

use gearphase::model::Contact;
use gearphase::solve::exact::system::{Lti, PLAIN, level_index, state_index};
use gearphase::{GearTrainParams, Model};

type C = Complex<f64>;
const RUNGS: usize = 1024;
/// `1/k` for the Horner form of `sum x^k / k!`, `k <= 4`.
const INV: [f64; 5] = [1.0, 1.0, 0.5, 1.0 / 3.0, 0.25];

struct Modal {
    lambda: [C; 3],
    /// Gap row in the modal basis.
    w: [C; 3],
    rungs: [Vec<C>; 3],
    d: f64,
    inv_d: f64,
    step: [C; 3],
}

impl Modal {
    fn new(model: &Model) -> (Self, f64) {
        let lti = Lti::<PLAIN>::new(model, 0.8);
        let a = lti.a[state_index(level_index([1, 0], 2), [Contact::Drive, Contact::Drive])];
        let a6: Matrix6<f64> = a.fixed_view::<6, 6>(0, 0).into_owned();
        let mut up: Vec<C> = a6
            .complex_eigenvalues()
            .iter()
            .copied()
            .filter(|l| l.im > 0.0)
            .collect();
        assert_eq!(
            up.len(),
            3,
            "three underdamped modes in drive-drive contact"
        );
        up.sort_by(|x, y| x.im.total_cmp(&y.im));
        let lambda = [up[0], up[1], up[2]];
        let h = 1.0 / lti.rho;
        let d = h / RUNGS as f64;
        let rungs = lambda.map(|l| (0..=RUNGS).map(|j| (l * (j as f64 * d)).exp()).collect());
        let modal = Modal {
            lambda,
            w: [C::new(0.3, -0.1), C::new(0.1, 0.2), C::new(-0.05, 0.02)],
            rungs,
            d,
            inv_d: 1.0 / d,
            step: lambda.map(|l| (l * h).exp()),
        };
        (modal, h)
    }

    /// `q_k e^{lambda_k t}` by the nearest rung and the series, and the gap there.
    #[inline(always)]
    fn advance(&self, q: &[C; 3], t: f64) -> ([C; 3], f64) {
        let j = ((t * self.inv_d + 0.5) as usize).min(RUNGS);
        let r = t - j as f64 * self.d;
        let mut out = [C::new(0.0, 0.0); 3];
        let mut gap = 0.0;
        for k in 0..3 {
            let x = self.lambda[k] * r;
            let mut e = C::new(1.0, 0.0);
            for inv in INV[1..].iter().rev() {
                e = C::new(1.0, 0.0) + x * e * *inv;
            }
            out[k] = self.rungs[k][j] * e * q[k];
            gap += 2.0 * (self.w[k] * out[k]).re;
        }
        (out, gap)
    }

    /// The same by libm.
    #[inline(always)]
    fn advance_libm(&self, q: &[C; 3], t: f64) -> ([C; 3], f64) {
        let mut out = [C::new(0.0, 0.0); 3];
        let mut gap = 0.0;
        for k in 0..3 {
            let (s, c) = (self.lambda[k].im * t).sin_cos();
            let e = (self.lambda[k].re * t).exp();
            out[k] = C::new(e * c, e * s) * q[k];
            gap += 2.0 * (self.w[k] * out[k]).re;
        }
        (out, gap)
    }
}

fn floor(c: &mut Criterion) {
    let model = Model::new(&GearTrainParams::load("ratio1").unwrap()).unwrap();
    let (m, h) = Modal::new(&model);
    let q = [C::new(0.2, 0.1), C::new(-0.1, 0.3), C::new(0.05, -0.02)];
    let worst = (0..1000)
        .map(|i| {
            let t = h * i as f64 / 1000.0;
            let (v, _) = m.advance(&q, t);
            (0..3)
                .map(|k| (v[k] - (m.lambda[k] * t).exp() * q[k]).norm() / q[k].norm())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-15, "rung and series against libm: {worst:e}");

    let mut i = 0u32;
    c.bench_function("modal advance, rung and series (throughput)", |b| {
        b.iter(|| {
            i = (i + 1) % 997;
            m.advance(black_box(&q), h * i as f64 / 997.0)
        })
    });
    let mut t = 0.3 * h;
    c.bench_function(
        "modal advance, rung and series (latency, as in Newton)",
        |b| {
            b.iter(|| {
                let (_, g) = m.advance(black_box(&q), t);
                t = 0.3 * h + 1e-6 * g;
                g
            })
        },
    );
    c.bench_function("modal advance by libm exp and sin_cos (throughput)", |b| {
        b.iter(|| {
            i = (i + 1) % 997;
            m.advance_libm(black_box(&q), h * i as f64 / 997.0)
        })
    });
    let mut qq = q;
    c.bench_function("modal cached substep with gap, slope and bound test", |b| {
        b.iter(|| {
            let (mut g, mut dg) = (0.0, 0.0);
            for (k, q) in qq.iter_mut().enumerate() {
                *q *= m.step[k];
                let wq = m.w[k] * *q;
                g += 2.0 * wq.re;
                dg += 2.0 * (wq * m.lambda[k]).re;
            }
            if qq[0].norm_sqr() < 1e-30 {
                qq = q;
            }
            g - 0.5 * dg.abs() < -1.0
        })
    });
    let basis = Matrix6::<f64>::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 0.01);
    let offset = Vector6::<f64>::repeat(0.01);
    let mut y = Vector6::<f64>::repeat(0.1);
    c.bench_function("change of basis at an event (6x6 mat-vec)", |b| {
        b.iter(|| {
            y = black_box(&basis) * y + offset;
            y[0]
        })
    });
}

criterion_group!(benches, floor);
criterion_main!(benches);

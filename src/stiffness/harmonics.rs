//! The harmonic picture of phasing (docs/teaching.md, "Why one phase is quieter"): the Fourier
//! components of each stage's stiffness wave and their resultant torque on the intermediate
//! shaft as the phase changes, in the linear model at the static deflection.
//!
//! Stage I meshes at `s1 = c`, stage II at `s2 = r c + phi` with `r = z3/z2` (`c` in stage-I
//! mesh cycles). With `kappa_j(s) = sum_h c_jh e^{i 2 pi h s}` and static mesh forces
//! `F_j`, the fluctuating mesh forces at the static deflection are `(kappa_j - c_j0) F_j`; on the
//! shaft they act as `rb2 F1 (kappa_1 - c_10) - rb3 F2 (kappa_2 - c_20)`, and static balance
//! `rb2 F1 = rb3 F2 = T2` leaves the dimensionless shaft torque
//! `q(c; phi) = (kappa_1(c) - c_10) - (kappa_2(r c + phi) - c_20)`. Its harmonics meet where
//! `h z2 = m z3`, i.e. `(h, m) = k (z3, z2) / gcd`: only there does phi change the sum.

use std::f64::consts::PI;

use rustfft::num_complex::Complex64;

use super::Staircase;

/// Harmonics of each wave kept for the resultant (the cross terms beyond fall as `1/h^2`).
pub const RESULTANT_HARMONICS: u32 = 2048;

/// Fourier coefficient `c_h = integral_0^1 kappa(s) e^{-i 2 pi h s} ds` of a staircase, exact
/// for its piecewise-constant levels.
pub fn fourier_coefficient(stairs: &Staircase, h: u32) -> Complex64 {
    let ends = stairs.starts.iter().skip(1).copied().chain([1.0]);
    stairs
        .starts
        .iter()
        .zip(ends)
        .zip(&stairs.ids)
        .map(|((&a, b), &id)| {
            let k = stairs.kappa[id];
            if h == 0 {
                return Complex64::new(k * (b - a), 0.0);
            }
            let w = 2.0 * PI * h as f64;
            // integral_a^b e^{-i w s} ds = (e^{-i w a} - e^{-i w b}) / (i w)
            (Complex64::from_polar(1.0, -w * a) - Complex64::from_polar(1.0, -w * b))
                / Complex64::new(0.0, w)
                * k
        })
        .sum()
}

/// The mean square of the fluctuation `kappa - c_0` over a mesh cycle (exact).
fn fluctuation_mean_square(stairs: &Staircase) -> f64 {
    let mean = fourier_coefficient(stairs, 0).re;
    let ends = stairs.starts.iter().skip(1).copied().chain([1.0]);
    stairs
        .starts
        .iter()
        .zip(ends)
        .zip(&stairs.ids)
        .map(|((&a, b), &id)| (stairs.kappa[id] - mean).powi(2) * (b - a))
        .sum()
}

/// One harmonic of a stage's wave as the phasor diagram shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Harmonic number `h` of the stage's own mesh frequency.
    pub number: u32,
    /// Its frequency in stage-I mesh orders (`h` for stage I, `h z3/z2` for stage II).
    pub order: f64,
    /// The phasor `c_h` (stage II: turned by `2 pi h phi`); the real wave is `2 Re(c e^{..})`.
    pub phasor: Complex64,
}

/// The two waves' harmonics and their resultant on the intermediate shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftExcitation {
    /// `c_1h` and `c_2h` for `h = 1..=RESULTANT_HARMONICS` (index `h - 1`).
    coefficients: [Vec<Complex64>; 2],
    /// `z3 / g` and `z2 / g`: stage-I harmonic `k p` meets stage-II harmonic `k q`.
    p: u32,
    q: u32,
    mean_square: [f64; 2],
}

impl ShaftExcitation {
    /// From the staircases the engines use and the teeth of gears 2 and 3.
    pub fn new(stairs: [&Staircase; 2], z2: u32, z3: u32) -> Self {
        let g = gcd(z2, z3);
        ShaftExcitation {
            coefficients: stairs.map(|s| {
                (1..=RESULTANT_HARMONICS)
                    .map(|h| fourier_coefficient(s, h))
                    .collect()
            }),
            p: z3 / g,
            q: z2 / g,
            mean_square: stairs.map(fluctuation_mean_square),
        }
    }

    /// The first `count` harmonics of stage `j` (0 or 1) at phase `phase` (stage-II cycles).
    pub fn harmonics(&self, j: usize, count: u32, phase: f64) -> Vec<Harmonic> {
        let ratio = self.p as f64 / self.q as f64;
        (1..=count.min(RESULTANT_HARMONICS))
            .map(|h| {
                let c = self.coefficients[j][h as usize - 1];
                let (order, turn) = match j {
                    0 => (h as f64, 1.0.into()),
                    _ => (h as f64 * ratio, turn(h, phase)),
                };
                Harmonic {
                    number: h,
                    order,
                    phasor: c * turn,
                }
            })
            .collect()
    }

    /// The meeting harmonics `(h of stage I, m of stage II)`, lowest first, up to `count`.
    pub fn meetings(&self, count: usize) -> Vec<(u32, u32)> {
        (1..)
            .map(|k| (k * self.p, k * self.q))
            .take_while(|&(h, m)| h.max(m) <= RESULTANT_HARMONICS)
            .take(count)
            .collect()
    }

    /// The resultant phasor `c_1h - c_2m e^{i 2 pi m phi}` of a meeting `(h, m)`.
    pub fn resultant(&self, (h, m): (u32, u32), phase: f64) -> Complex64 {
        self.coefficients[0][h as usize - 1] - self.coefficients[1][m as usize - 1] * turn(m, phase)
    }

    /// The RMS over a system period of the shaft torque `q(c; phi)` in units of the static
    /// shaft torque: `sqrt(ms1 + ms2 - 2 sum_k 2 Re(conj(c_1,kp) c_2,kq e^{i 2 pi kq phi}))`
    /// (Parseval; the mean squares exact, the cross terms to `RESULTANT_HARMONICS`).
    pub fn rms(&self, phase: f64) -> f64 {
        let cross: f64 = self
            .meetings(usize::MAX)
            .into_iter()
            .map(|(h, m)| {
                let (a, b) = (
                    self.coefficients[0][h as usize - 1],
                    self.coefficients[1][m as usize - 1],
                );
                2.0 * (a.conj() * b * turn(m, phase)).re
            })
            .sum();
        (self.mean_square[0] + self.mean_square[1] - 2.0 * cross)
            .max(0.0)
            .sqrt()
    }

    /// The resultant's RMS at `n` phases spread over `[0, range)`, and where it is lowest: each
    /// run of grid phases within `1e-3` of the curve's spread of the lowest value (rectangular
    /// waves give flat stretches), with its lowest point refined by golden-section search.
    /// None when the curve is flat to `1e-9` (no meeting harmonics that matter).
    pub fn curve(&self, range: f64, n: usize) -> (Vec<(f64, f64)>, Vec<Optimum>) {
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let phi = range * i as f64 / n as f64;
                (phi, self.rms(phi))
            })
            .collect();
        let (lo, hi) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        if hi - lo <= 1e-9 * hi.max(1e-300) {
            return (pts, Vec::new());
        }
        // the truncated series ripples where the exact curve has kinks: only the lowest
        // values count, one optimum per run of grid points below the threshold
        let low = |i: usize| pts[i % n].1 <= lo + 1e-3 * (hi - lo);
        let step = range / n as f64;
        let mut optima = Vec::new();
        for i in (0..n).filter(|&i| low(i) && !low(i + n - 1)) {
            let mut end = i;
            while end + 1 < i + n && low(end + 1) {
                end += 1;
            }
            let best = (i..=end)
                .min_by(|&a, &b| pts[a % n].1.total_cmp(&pts[b % n].1))
                .unwrap_or(i);
            let phi = golden_min(
                |x| self.rms(x),
                (best as f64 - 1.0) * step,
                (best as f64 + 1.0) * step,
            );
            optima.push(Optimum {
                phase: phi.rem_euclid(range),
                from: pts[i].0,
                to: (end as f64 * step).rem_euclid(range),
                rms: self.rms(phi),
            });
        }
        (pts, optima)
    }
}

/// Where the shaft resultant is lowest: the phase of its least value and the stretch of phases
/// (`from` to `to`, wrapping past the range) within `1e-3` of the curve's spread of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Optimum {
    pub phase: f64,
    pub from: f64,
    pub to: f64,
    pub rms: f64,
}

/// `e^{i 2 pi m phi}`: stage-II harmonic `m` turned by the phase.
fn turn(m: u32, phase: f64) -> Complex64 {
    Complex64::from_polar(1.0, 2.0 * PI * m as f64 * phase)
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The minimum of a unimodal `f` on `[a, b]` by golden-section search.
fn golden_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let tol = 1e-9 * (b - a);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - r * (b - a), a + r * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > tol {
        if f1 < f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - r * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + r * (b - a);
            f2 = f(x2);
        }
    }
    0.5 * (a + b)
}

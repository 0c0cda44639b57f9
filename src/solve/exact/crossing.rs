//! Backlash boundary crossings located on the exact solution of one step.
//!
//! Per boundary of the current contact region, `h(t) = sign (d_j(t) - edge)` is positive inside.
//! Steps are short (`rho h <= 1` with `rho` a scaled norm that bounds every eigenvalue, so under
//! one radian of the fastest mode), so the endpoint values
//! and slopes (a Hermite cubic) tell whether the step can leave the region: by a sign change, or
//! by a dip between two inside endpoints (a graze). Only then is the exact power series of `h`
//! formed (`Series::project`); its first root is bracketed and refined by safeguarded Newton
//! iteration to machine precision.
//!
//! Grazing without chattering: a state that has just crossed sits on the boundary (`|h| <=
//! ON_BOUNDARY`, round-off). From there the exit is the first root after the trajectory has
//! entered (`h > GRAZE` at the interior maximum); excursions smaller than `GRAZE` (in units of
//! the half backlash b1) across the boundary are ignored, since the backlash force is continuous
//! there and such a sliver changes nothing but the event count. A step also accepts at most
//! `MAX_EVENTS_PER_STEP` events.

use super::expm::{Operator, Poly, Row, Series, Vector};
use super::ladder::{Ladder, within_step};
use crate::model::Contact;

/// `|h|` below which a state is on the boundary (round-off of a located crossing).
pub const ON_BOUNDARY: f64 = 1e-11;
/// Excursions across a boundary smaller than this are grazes, not crossings.
pub const GRAZE: f64 = 1e-10;
/// Crossings located in one step before the rest of it is accepted as it is.
pub const MAX_EVENTS_PER_STEP: u32 = 16;

/// A boundary of the current region of one stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    pub edge: f64,
    pub sign: f64,
    /// Region entered when leaving through it.
    pub next: Contact,
}

/// The boundaries of `region` for half clearance `beta` (one or two).
pub fn boundaries(region: Contact, beta: f64) -> ([Boundary; 2], usize) {
    let drive = Boundary {
        edge: beta,
        sign: -1.0,
        next: Contact::Drive,
    };
    let back = Boundary {
        edge: -beta,
        sign: 1.0,
        next: Contact::Back,
    };
    match region {
        Contact::Drive => (
            [
                Boundary {
                    edge: beta,
                    sign: 1.0,
                    next: Contact::Separated,
                },
                drive,
            ],
            1,
        ),
        Contact::Back => (
            [
                Boundary {
                    edge: -beta,
                    sign: -1.0,
                    next: Contact::Separated,
                },
                back,
            ],
            1,
        ),
        Contact::Separated => ([drive, back], 2),
    }
}

/// Endpoint data of `h` over a step of length `len`: values and slopes.
#[derive(Debug, Clone, Copy)]
pub struct Ends {
    pub ha: f64,
    pub dha: f64,
    pub hb: f64,
    pub dhb: f64,
    pub len: f64,
}

impl Ends {
    /// The endpoint data of boundary `b` from the gap and its rate `(d, d')` at both ends of
    /// a step of length `len`.
    #[inline]
    pub fn across(b: &Boundary, (da, va): (f64, f64), (db, vb): (f64, f64), len: f64) -> Self {
        Ends {
            ha: b.sign * (da - b.edge),
            dha: b.sign * va,
            hb: b.sign * (db - b.edge),
            dhb: b.sign * vb,
            len,
        }
    }

    /// Hermite cubic `a s^3 + b s^2 + c s + d` on `s = t / len in [0, 1]`.
    fn cubic(&self) -> [f64; 4] {
        let (h0, h1, d0, d1) = (self.ha, self.hb, self.dha * self.len, self.dhb * self.len);
        [
            2.0 * (h0 - h1) + d0 + d1,
            3.0 * (h1 - h0) - 2.0 * d0 - d1,
            d0,
            h0,
        ]
    }

    /// Interior extremum of the cubic (`want_min`: a minimum, else a maximum) as `(t, value)`.
    fn cubic_extremum(&self, want_min: bool) -> Option<(f64, f64)> {
        let [a, b, c, d] = self.cubic();
        let val = |s: f64| ((a * s + b) * s + c) * s + d;
        let curv = |s: f64| 6.0 * a * s + 2.0 * b;
        let ok = |s: f64| s > 0.0 && s < 1.0 && ((curv(s) > 0.0) == want_min);
        let (qa, qb, qc) = (3.0 * a, 2.0 * b, c);
        let mut best: Option<f64> = None;
        if qa.abs() < 1e-300 {
            if qb != 0.0 {
                let s = -qc / qb;
                if ok(s) {
                    best = Some(s);
                }
            }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let sq = disc.sqrt();
                for s in [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)] {
                    if ok(s) && best.is_none_or(|b0| s < b0) {
                        best = Some(s);
                    }
                }
            }
        }
        best.map(|s| (s * self.len, val(s)))
    }

    /// The root of the cubic between an inside start and an outside end (`ha > 0 > hb`), by a
    /// few Newton steps from the secant: a starting point within the cubic's error of the exact
    /// root, so that Newton on the exact series converges in two steps.
    fn cubic_root(&self) -> Option<f64> {
        if !(self.ha > 0.0 && self.hb < 0.0) {
            return None;
        }
        let [a, b, c, d] = self.cubic();
        let mut s = self.ha / (self.ha - self.hb);
        for _ in 0..4 {
            let f = ((a * s + b) * s + c) * s + d;
            let df = (3.0 * a * s + 2.0 * b) * s + c;
            if df >= 0.0 {
                // not monotone here: keep the last point
                break;
            }
            s = (s - f / df).clamp(0.0, 1.0);
        }
        Some(s * self.len)
    }

    /// The root of the quintic Hermite interpolant, which also matches the second derivatives
    /// `dd0`, `dd1` at the ends: within `len^6 max|h^(6)| / 46080` of `h`, so its root is
    /// within about `1e-6 len` of the exit for `rho len <= 1`. Newton from the secant, until a
    /// step is below `1e-4 len`: the error after it is of the order of its square, under the
    /// quintic's own, and the state's Halley steps do the rest. (A tighter stop takes a step
    /// more for most roots, and the root is latency bound: hence also Estrin's scheme for the
    /// polynomials.)
    pub fn quintic_root(&self, dd0: f64, dd1: f64) -> Option<f64> {
        if !(self.ha > 0.0 && self.hb < 0.0) {
            return None;
        }
        let s0 = self.ha / (self.ha - self.hb);
        let l2 = self.len * self.len;
        let (c0, c1, c2) = (self.ha, self.dha * self.len, 0.5 * dd0 * l2);
        let a = self.hb - c0 - c1 - c2;
        let b = self.dhb * self.len - c1 - 2.0 * c2;
        let c = dd1 * l2 - 2.0 * c2;
        let c3 = 10.0 * a - 4.0 * b + 0.5 * c;
        let c4 = -15.0 * a + 7.0 * b - c;
        let c5 = 6.0 * a - 3.0 * b + 0.5 * c;
        let (d2, d3, d4, d5) = (2.0 * c2, 3.0 * c3, 4.0 * c4, 5.0 * c5);
        let mut s = s0;
        for _ in 0..6 {
            // Estrin's scheme: about half the latency of Horner's rule on this chain
            let (s2, s4) = (s * s, (s * s) * (s * s));
            let f = (c0 + c1 * s) + s2 * (c2 + c3 * s) + s4 * (c4 + c5 * s);
            let df = (c1 + d2 * s) + s2 * (d3 + d4 * s) + s4 * d5;
            if df >= 0.0 {
                break;
            }
            let sn = (s - f / df).clamp(0.0, 1.0);
            let done = (sn - s).abs() <= 1e-4;
            s = sn;
            if done {
                break;
            }
        }
        Some(s * self.len)
    }

    /// Whether the step may leave the region: cheap test on the endpoint data.
    pub fn suspect(&self) -> bool {
        if self.hb < 0.0 || (self.ha <= ON_BOUNDARY && self.dha < 0.0) {
            return true;
        }
        let slopes = self.len * (self.dha.abs() + self.dhb.abs());
        let margin = 0.02 * (self.ha.abs() + self.hb.abs() + slopes);
        // the Hermite basis bounds the cubic below by min(ha, hb) - (4/27) len (|dha| + |dhb|)
        if self.ha.min(self.hb) - 0.15 * slopes > margin {
            return false;
        }
        self.cubic_extremum(true).is_some_and(|(_, v)| v < margin)
    }
}

/// A step of one state from `z` to `zb`, and what moves a state along it: the state's operator
/// `a` and its ladder, once built.
pub struct StepStates<'a, A, const N: usize> {
    pub a: &'a A,
    pub ladder: Option<&'a Ladder<N>>,
    pub z: &'a Vector<N>,
    pub zb: &'a Vector<N>,
}

/// The rows of one stage's gap on the state, which give a boundary's `h = sign (gap . z -
/// edge)`, `h' = sign (rate . z)` and `h'' = sign (accel . z)`.
pub struct GapRows<'a, G, R, const N: usize> {
    pub gap: &'a G,
    pub rate: &'a R,
    pub accel: &'a Vector<N>,
}

/// Halley iterations of [`exit_on_state`] before it gives the step to the polynomial.
const STATE_ITERATIONS: usize = 8;

/// The exit of a step that starts inside (`ha > ON_BOUNDARY`) and ends outside (`hb < 0`), by
/// Halley's method on the exact solution itself rather than on a polynomial of `h`. From the
/// root of the quintic Hermite interpolant (values, slopes and curvatures at both ends), the
/// state there is advanced from the start of the step by the ladder when there is one (a rung
/// and a short series), else by the series from the nearer end. Each iterate then moves it by the
/// Halley correction `-2 h h' / (2 h'^2 - h h'')`, with
/// `h = sign (gap . z - edge)`, `h' = sign (rate . z)` and `h'' = sign (accel . z)` exact for
/// the state in hand. The quintic's root is within about `1e-6 len`, so the corrections are
/// short series of a few terms; the convergence is cubic, so once a correction is below
/// `1e-6 len` the next would be at round-off, and the iteration stops.
///
/// Returns `(t, z(t))`, or `None` (the caller then uses [`first_exit`]) if an iterate leaves the
/// step, `h'` is not negative (no clean exit there), or it has not converged in
/// `STATE_ITERATIONS`.
pub fn exit_on_state<const N: usize>(
    step: &StepStates<'_, impl Operator<N>, N>,
    rows: &GapRows<'_, impl Row<N>, impl Row<N>, N>,
    e: &Ends,
    b: &Boundary,
) -> Option<(f64, Vector<N>)> {
    let StepStates { a, ladder, z, zb } = *step;
    let GapRows { gap, rate, accel } = *rows;
    let mut t = e.quintic_root(b.sign * accel.dot(z), b.sign * accel.dot(zb))?;
    let mut zt = within_step(ladder, a, [z, zb], e.len, t);
    for _ in 0..STATE_ITERATIONS {
        let h = b.sign * (gap.dot(&zt) - b.edge);
        let dh = b.sign * rate.dot(&zt);
        if dh.is_nan() || dh >= 0.0 {
            return None;
        }
        // Halley, the Newton step `-h / h'` corrected for the curvature (cubic convergence):
        // `-2 h h' / (2 h'^2 - h h'')`, one division (the iteration is latency bound); plain
        // Newton where the correction would be large (`|h h''| >= h'^2`)
        let hdd = h * b.sign * accel.dot(&zt);
        let d = if hdd.abs() < dh * dh {
            -2.0 * h * dh / (2.0 * dh * dh - hdd)
        } else {
            -h / dh
        };
        let tn = t + d;
        if !(0.0..=e.len).contains(&tn) {
            return None;
        }
        zt = Series::advance(a, &zt, d);
        t = tn;
        if d.abs() <= 1e-6 * e.len {
            return Some((t, zt));
        }
    }
    None
}

/// `h(t) = p(t)` exactly: the first exit time in `[0, len]`, if any.
pub fn first_exit(p: &Poly, e: &Ends) -> Option<f64> {
    let on = e.ha <= ON_BOUNDARY;
    if e.hb < 0.0 {
        if !on {
            return Some(root_near(p, 0.0, e.len, e.cubic_root()));
        }
        // starts on the boundary: exit after the excursion inside, or at once if it never enters
        return match extremum(p, e, false) {
            Some((tm, hm)) if hm > GRAZE => Some(root(p, tm, e.len)),
            _ => Some(0.0),
        };
    }
    // ends inside: a dip outside in between?
    let (tm, hm) = extremum(p, e, true)?;
    if on {
        if hm >= -GRAZE {
            return None;
        }
        if e.dha <= 0.0 {
            return Some(0.0);
        }
        let (tx, hx) = extremum_between(p, 0.0, tm, false)?;
        return if hx > GRAZE {
            Some(root(p, tx, tm))
        } else {
            Some(0.0)
        };
    }
    (hm < 0.0).then(|| root(p, 0.0, tm))
}

/// The exact interior extremum near the cubic's one, by Newton on `p'`.
fn extremum(p: &Poly, e: &Ends, want_min: bool) -> Option<(f64, f64)> {
    let (t0, _) = e.cubic_extremum(want_min)?;
    let t = newton_stationary(p, t0, 0.0, e.len);
    let (v, _, dd) = p.eval(t);
    ((dd > 0.0) == want_min || dd == 0.0).then_some((t, v))
}

/// An extremum of `p` inside `(lo, hi)` from the midpoint.
fn extremum_between(p: &Poly, lo: f64, hi: f64, want_min: bool) -> Option<(f64, f64)> {
    let t = newton_stationary(p, 0.5 * (lo + hi), lo, hi);
    let (v, _, dd) = p.eval(t);
    ((dd > 0.0) == want_min).then_some((t, v))
}

fn newton_stationary(p: &Poly, mut t: f64, lo: f64, hi: f64) -> f64 {
    for _ in 0..12 {
        let (_, d, dd) = p.eval(t);
        if dd == 0.0 {
            break;
        }
        let tn = (t - d / dd).clamp(lo, hi);
        if (tn - t).abs() <= 1e-15 * hi.abs().max(1e-300) {
            t = tn;
            break;
        }
        t = tn;
    }
    t
}

/// Root of `p` in `[lo, hi]` with `p(lo) > 0 >= p(hi)` (assumed), by Newton safeguarded with
/// bisection, to machine precision. Returns a point with `p <= 0` (on the far side).
pub fn root(p: &Poly, lo: f64, hi: f64) -> f64 {
    root_near(p, lo, hi, None)
}

/// [`root`] starting from `guess` (when inside the bracket) instead of the secant. With a guess
/// the caller vouches for `p(hi) <= 0` (it has the exact value there), which saves an
/// evaluation. Newton converges quadratically from a good guess, so once its step is below
/// `1e-7 hi` the next iterate is taken as converged and only its side is checked.
pub fn root_near(p: &Poly, lo: f64, hi: f64, guess: Option<f64>) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let fa = if lo == 0.0 {
        p.c[0]
    } else {
        p.value_slope(a).0
    };
    if fa <= 0.0 {
        return a;
    }
    let guess = guess.filter(|&g| g > a && g < b);
    let fb = match guess {
        Some(_) => None,
        None => Some(p.value_slope(b).0),
    };
    if fb.is_some_and(|f| f > 0.0) {
        return b;
    }
    let scale = hi.abs().max(1e-300);
    let eps = 2.0 * f64::EPSILON * scale;
    let mut t = guess.unwrap_or_else(|| {
        let fb = fb.expect("evaluated without a guess");
        a + (b - a) * fa / (fa - fb)
    });
    for _ in 0..100 {
        if b - a <= 2.0 * eps {
            break;
        }
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        let (f, d) = p.value_slope(t);
        if f > 0.0 {
            a = t;
        } else {
            b = t;
            if f == 0.0 {
                break;
            }
        }
        let tn = if d != 0.0 { t - f / d } else { 0.5 * (a + b) };
        let step = (tn - t).abs();
        if step <= eps {
            // converged: close the bracket from the side Newton did not reach
            if f > 0.0 {
                b = far_side(p, a, b, eps);
            } else {
                let probe = t - eps;
                if probe > a && p.value_slope(probe).0 <= 0.0 {
                    b = probe;
                }
            }
            break;
        }
        if step <= 1e-7 * scale && tn > a && tn < b {
            // quadratic convergence: tn is within a few ulps of the root; find its side
            let f = p.value_slope(tn).0;
            if f <= 0.0 {
                b = tn;
                break;
            }
            a = tn;
            b = far_side(p, a, b, eps);
            break;
        }
        t = tn;
    }
    b
}

/// With `p(a) > 0` at a converged Newton iterate `a` (the root a few ulps to the right) and
/// `p(b) <= 0`: the sign change right of `a` to within `eps`, found by steps that double from
/// `eps` and then bisection. Newton approaching from one side (a convex falling `p`) never moves
/// `b`, so `b` itself may be far from the root and must not be returned.
fn far_side(p: &Poly, mut a: f64, mut b: f64, eps: f64) -> f64 {
    let mut dt = eps;
    while a + dt < b {
        let probe = a + dt;
        if p.value_slope(probe).0 <= 0.0 {
            b = probe;
            break;
        }
        a = probe;
        dt *= 2.0;
    }
    while b - a > eps {
        let m = 0.5 * (a + b);
        if p.value_slope(m).0 <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gap polynomial from the engine (17/41/19/37, Omega 0.5): Newton overshoots once, then
    /// approaches from the left, converging where `p` is +7e-17; one probe 2 ulps right was
    /// still positive, and the old iteration returned the stale far end 0.2934 (the gap already
    /// 7.8e-3 past the boundary) instead of the root 0.26592.
    #[test]
    fn converging_from_the_left_does_not_return_the_stale_far_end() {
        let p = poly(&[
            0.08284888484761055,
            -0.3299987546980425,
            0.052473628721006804,
            0.06581462705346577,
            -0.007524968905078836,
            -0.003907918407444862,
            0.0003836810320821711,
            0.00010966532333452235,
            -9.94126601610172e-6,
            -1.7779809762188354e-6,
            1.5533950383527982e-7,
            1.8646485785779312e-8,
            -1.6189231125781342e-9,
            -1.3594225611128767e-10,
            1.2028422060256708e-11,
            7.236173953815947e-13,
            -6.68130403140654e-14,
            -2.9104252022524873e-15,
            2.875175930246244e-16,
        ]);
        let len = 5.534243136027089e-1;
        let e = ends(&p, len);
        for guess in [None, e.cubic_root()] {
            let t = root_near(&p, 0.0, len, guess);
            assert!(p.eval(t).0 <= 0.0);
            assert!((t - 0.265923860277721).abs() < 1e-14, "{guess:?}: {t}");
        }
    }

    /// Newton from the left on a convex falling polynomial stays left of the root, so the far
    /// end of the bracket never moves; the root returned must still be the root (it once was
    /// the stale far end: a crossing placed late by up to a tenth of a step).
    #[test]
    fn one_sided_newton_returns_the_root_not_the_far_end() {
        for i in 0..200 {
            let r = 0.1 + 0.8 * (i as f64 * 0.618_033_988_749_895).fract();
            for k in [0.5, 3.0, 20.0] {
                // p(t) = (r - t) + k (r - t)^2, falling up to its vertex at r + 1/(2k)
                let p = poly(&[r + k * r * r, -1.0 - 2.0 * k * r, k]);
                let hi = (r + 0.5 / k).min(1.0);
                for guess in [None, Some(0.5 * r), Some(r - 1e-9)] {
                    let t = root_near(&p, 0.0, hi, guess);
                    assert!(p.eval(t).0 <= 0.0, "r {r} k {k}: p({t}) > 0");
                    // the root to the evaluation's round-off (sum |c_j| r^j / |p'(r)| ulps, and
                    // |p'| >= 1 here) plus the iteration's resolution (2 ulps of the bracket)
                    let cond = p.c[0].abs() + p.c[1].abs() * r + p.c[2].abs() * r * r;
                    let tol = f64::EPSILON * (8.0 * cond + 4.0 * hi);
                    assert!((t - r).abs() <= tol, "r {r} k {k} {guess:?}: {t} vs {r}");
                }
            }
        }
    }

    /// Newton on the state finds the exit that bisection on the matrix exponential (`expm`,
    /// another code path) finds, to round-off, and returns the state there.
    #[test]
    fn exit_on_state_matches_bisection_on_the_exponential() {
        use crate::solve::exact::expm::{Mat, expm};
        // x'' = -w^2 x - 2 z w x' + f, augmented; the gap is x, the region x < edge (a drive
        // contact left through the edge 0.2, as `boundaries(Drive, 0.2)` has it)
        let (w, zeta, f) = (1.7, 0.05, 0.8);
        let a = Mat::<3>::new(0.0, 1.0, 0.0, -w * w, -2.0 * zeta * w, f, 0.0, 0.0, 0.0);
        let gap = Vector::<3>::new(1.0, 0.0, 0.0);
        let rate = a.transpose() * gap;
        let b = boundaries(Contact::Separated, 0.2).0[0];
        let len = 0.5;
        let ladder = Ladder::new(&a, len);
        let mut found = 0;
        for i in 0..40 {
            let z0 = Vector::<3>::new(0.1 + 0.002 * i as f64, 0.3, 1.0);
            let zb = expm(&a, len) * z0;
            let h = |z: &Vector<3>| b.sign * (gap.dot(z) - b.edge);
            let ends = Ends {
                ha: h(&z0),
                dha: b.sign * rate.dot(&z0),
                hb: h(&zb),
                dhb: b.sign * rate.dot(&zb),
                len,
            };
            if !(ends.ha > ON_BOUNDARY && ends.hb < 0.0) {
                continue;
            }
            let accel = a.transpose() * rate;
            let (mut lo, mut hi) = (0.0, len);
            while hi - lo > 1e-16 {
                let m = 0.5 * (lo + hi);
                if h(&(expm(&a, m) * z0)) > 0.0 {
                    lo = m
                } else {
                    hi = m
                }
            }
            // by the series from the nearer end, and from the start by the ladder's rungs
            for ladder in [None, Some(&ladder)] {
                let step = StepStates {
                    a: &a,
                    ladder,
                    z: &z0,
                    zb: &zb,
                };
                let rows = GapRows {
                    gap: &gap,
                    rate: &rate,
                    accel: &accel,
                };
                let (t, zt) = exit_on_state(&step, &rows, &ends, &b).expect("clean exit");
                assert!((t - lo).abs() < 1e-14, "z0 {z0:?}: {t} vs {lo}");
                assert!((zt - expm(&a, t) * z0).amax() < 1e-15);
                assert!(h(&zt).abs() < 1e-15);
            }
            found += 1;
        }
        assert!(found > 10, "only {found} exits in the sample");
    }

    fn poly(c: &[f64]) -> Poly {
        Poly::from_coefficients(c)
    }

    fn ends(p: &Poly, len: f64) -> Ends {
        let (ha, dha, _) = p.eval(0.0);
        let (hb, dhb, _) = p.eval(len);
        Ends {
            ha,
            dha,
            hb,
            dhb,
            len,
        }
    }

    #[test]
    fn root_of_a_quadratic_to_machine_precision() {
        // (t - 0.3)(t + 2) = t^2 + 1.7 t - 0.6, negated so it is positive before the root
        let p = poly(&[0.6, -1.7, -1.0]);
        let t = root(&p, 0.0, 1.0);
        assert!((t - 0.3).abs() <= 4.0 * f64::EPSILON, "{t}");
        assert!(p.eval(t).0 <= 0.0);
    }

    #[test]
    fn dip_between_inside_endpoints_is_found() {
        // h = (t - 0.5)^2 - 0.01: inside at both ends, outside on (0.4, 0.6)
        let p = poly(&[0.24, -1.0, 1.0]);
        let e = ends(&p, 1.0);
        assert!(e.suspect());
        let t = first_exit(&p, &e).unwrap();
        assert!((t - 0.4).abs() < 1e-15, "{t}");
    }

    #[test]
    fn tangent_touch_is_a_graze_not_a_crossing() {
        // h = (t - 0.5)^2 - 1e-13 just after a crossing... and a pure tangency
        for depth in [0.0, 1e-13] {
            let p = poly(&[0.25 - depth, -1.0, 1.0]);
            let e = ends(&p, 1.0);
            let hit = first_exit(&p, &e);
            assert!(hit.is_some_and(|t| (t - 0.5).abs() < 1e-6) || hit.is_none());
        }
        // starting on the boundary, moving in, coming back tangentially: no event
        let p = poly(&[0.0, 1.0, -1.0, 0.0]);
        let e = ends(&p, 0.9);
        assert_eq!(first_exit(&p, &e), None);
    }

    #[test]
    fn starting_on_the_boundary_finds_the_later_exit() {
        // h = t (0.7 - t): on the boundary at 0, inside until 0.7
        let p = poly(&[0.0, 0.7, -1.0]);
        let e = ends(&p, 1.0);
        let t = first_exit(&p, &e).unwrap();
        assert!((t - 0.7).abs() < 1e-15, "{t}");
        // heading out from the boundary: exit at once
        let p = poly(&[0.0, -0.7, -1.0]);
        assert_eq!(first_exit(&p, &ends(&p, 1.0)), Some(0.0));
    }
}

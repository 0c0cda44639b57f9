//! The reference engine: classical 4th-order Runge-Kutta with a fixed number of steps per stage-I
//! mesh cycle, step edges on every stiffness switching instant, and backlash boundary crossings
//! located inside the step (the step is integrated with the contact region frozen, and the
//! crossing instant is found by the Illinois method on the RK4 step length).

use super::observer::{Observer, Segment};
use super::point::Phases;
use super::schedule::{MeshSchedule, Stretch};
use super::{Engine, Propagator, SimState, Staged, StateVector, cancel, check_finite};
use crate::error::{Error, Hint, Result};
use crate::model::with_stages;
use crate::model::{Contact, Model};

/// Crossings located in one step before the step is accepted as it is (grazing guard).
const MAX_EVENTS_PER_STEP: usize = 16;

/// `|lambda| h` above which a step is refused: the smallest radius of RK4's stability region in
/// the left half-plane, where `|1 + z + z^2/2 + z^3/6 + z^4/24| = 1` (2.62, at 120 degrees;
/// 2.83 on the imaginary axis, 2.79 on the real one). Beyond it the fastest mode grows, and the
/// run diverges or returns a bounded but meaningless response.
pub const RK4_STABILITY_RADIUS: f64 = 2.6;

/// `|lambda| h` above which a step is coarse: RK4's error in a lightly damped mode goes as
/// `(|lambda| h)^4` per radian, and below this the RMS stays within 1e-4 of the exact
/// engine's (measured at a small Omega: `docs/engine-perf.md`, numbers behind the constants).
pub const RK4_RESOLVED: f64 = 0.5;

/// `|lambda|_max h` for RK at `omega` with `steps` per stage-I cycle: the longest step (steps
/// are also split at the switching instants) against the fastest mode of any state
/// ([`Model::fastest_rate`]).
pub fn step_rate(model: &Model, omega: f64, steps: u32) -> f64 {
    model.fastest_rate() * step_tau(omega, steps as f64)
}

/// Steps per stage-I cycle at `omega` for `|lambda|_max h <= target`.
pub fn steps_for(model: &Model, omega: f64, target: f64) -> u64 {
    steps_at(model.fastest_rate(), omega, target)
}

/// A stage-I cycle of `2 pi / Omega` in `steps` steps: the step in tau.
fn step_tau(omega: f64, steps: f64) -> f64 {
    2.0 * std::f64::consts::PI / omega / steps
}

/// [`steps_for`] with the fastest rate known.
fn steps_at(rate: f64, omega: f64, target: f64) -> u64 {
    (rate * step_tau(omega, target)).ceil() as u64
}

/// Refuse a step outside RK4's stability region ([`RK4_STABILITY_RADIUS`]), naming the steps per
/// cycle it would need. Small Omega is where this bites: a stage-I cycle is `2 pi / Omega` in
/// tau, so a fixed number of steps per cycle grows with it.
pub fn check_step(model: &Model, omega: f64, steps: u32) -> Result<()> {
    let rate = model.fastest_rate();
    let h = step_tau(omega, steps as f64);
    if rate * h <= RK4_STABILITY_RADIUS {
        return Ok(());
    }
    Err(Error::invalid(
        "steps_per_cycle",
        steps,
        &format!(
            "at Omega = {omega} a Runge-Kutta step is {h:.3} time units, and the fastest mode \
             (|lambda| = {rate:.3}) needs |lambda| h <= {RK4_STABILITY_RADIUS} to stay inside \
             RK4's stability region"
        ),
    )
    .hinted([
        Hint::StepsPerCycle {
            min: steps_at(rate, omega, RK4_STABILITY_RADIUS),
            accurate: steps_at(rate, omega, RK4_RESOLVED),
        },
        Hint::Engine(Engine::Exact),
    ]))
}

/// The stiffness over one piece: its level, or the mesh curve (`tvms = "curve"`) with the
/// piece's pair counts and the start of its mesh cycle per stage.
#[derive(Debug, Clone, Copy)]
enum Stiff<const S: usize> {
    Level([f64; S]),
    Curve {
        level: [f64; S],
        pairs: [u32; S],
        base: [f64; S],
    },
}

/// The RK engine of a train of any stage count (1 to 4), by [`RkEngine`] at its sizes.
pub fn rk_engine<'m>(
    model: &'m Model,
    omega: f64,
    phases: &Phases,
    steps_per_cycle: u32,
) -> Box<dyn Propagator + 'm> {
    with_stages!(model.stages(), S, D, M => {
        Box::new(RkEngine::<S, D, M>::new(model, omega, phases, steps_per_cycle))
    })
}

/// The RK engine for `S` stages, `D = 2S - 1` coordinates and `M = 2D` state values.
pub struct RkEngine<'m, const S: usize, const D: usize, const M: usize> {
    model: &'m Model,
    sched: MeshSchedule,
    /// `d tau / d c = 2 pi / Omega`.
    dtau_dc: f64,
    steps_per_cycle: f64,
    /// Whether the model has a static transmission error (asked at every derivative).
    has_te: bool,
}

/// The engine's own state: its time, `[u, u']` and the regions.
#[derive(Debug, Clone, Copy)]
struct Local<const S: usize, const M: usize> {
    c: f64,
    y: [f64; M],
    contact: [Contact; S],
}

/// A step's segment, its times from the start of its system period `base` (absolute).
struct RkSegment<const S: usize, const M: usize> {
    base: f64,
    c0: f64,
    c1: f64,
    y0: [f64; M],
    y1: [f64; M],
    f0: [f64; M],
    f1: [f64; M],
    dtau_dc: f64,
    contact: [Contact; S],
    kappa: [f64; S],
}

impl<const S: usize, const M: usize> Segment for RkSegment<S, M> {
    fn start(&self) -> f64 {
        self.base + self.c0
    }
    fn end(&self) -> f64 {
        self.base + self.c1
    }
    fn contact(&self) -> Staged<Contact> {
        Staged::from(self.contact)
    }
    fn kappa(&self) -> Staged<f64> {
        Staged::from(self.kappa)
    }
    /// Cubic Hermite interpolation from the end values and slopes (4th-order accurate).
    fn state_at(&self, c: f64) -> StateVector {
        let h = self.c1 - self.c0;
        if h <= 0.0 {
            return StateVector::from_fn(M / 2, |i| self.y1[i]);
        }
        let t = ((c - self.base - self.c0) / h).clamp(0.0, 1.0);
        let ht = h * self.dtau_dc;
        let (t2, t3) = (t * t, t * t * t);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        StateVector::from_fn(M / 2, |i| {
            h00 * self.y0[i] + h10 * ht * self.f0[i] + h01 * self.y1[i] + h11 * ht * self.f1[i]
        })
    }
}

impl<'m, const S: usize, const D: usize, const M: usize> RkEngine<'m, S, D, M> {
    pub fn new(model: &'m Model, omega: f64, phases: &Phases, steps_per_cycle: u32) -> Self {
        assert!(
            model.stages() == S && D == 2 * S - 1 && M == 2 * D,
            "an RK engine of {S} stages on a train of {}",
            model.stages()
        );
        RkEngine {
            model,
            sched: MeshSchedule::of(model, phases),
            dtau_dc: 2.0 * std::f64::consts::PI / omega,
            steps_per_cycle: steps_per_cycle as f64,
            has_te: model.te.iter().any(|&e| e != 0.0),
        }
    }

    /// `dy/dtau` with frozen contact and the piece's stiffness.
    #[inline]
    fn deriv(&self, y: &[f64; M], c: f64, kappa: Stiff<S>, contact: [Contact; S]) -> [f64; M] {
        let e = self.te_at(c);
        let kappa = self.kappa_at(kappa, c);
        let u: [f64; D] = std::array::from_fn(|i| y[i]);
        let v: [f64; D] = std::array::from_fn(|i| y[D + i]);
        let a = self.model.acceleration(u, v, kappa, contact, e);
        std::array::from_fn(|i| if i < D { y[D + i] } else { a[i - D] })
    }

    /// `kappa` at `c`: the piece's level, or the mesh curve at the piece's own side of its
    /// switches (the cycle position unwrapped from the piece's cycle, its pair count fixed).
    #[inline]
    fn kappa_at(&self, k: Stiff<S>, c: f64) -> [f64; S] {
        match (k, &self.model.curve) {
            (Stiff::Curve { pairs, base, .. }, Some(curve)) => std::array::from_fn(|j| {
                let s = if j == 0 {
                    c - base[0]
                } else {
                    self.sched.ratios[j] * c + self.sched.phases[j] - base[j]
                };
                curve[j].kappa(s, pairs[j])
            }),
            (Stiff::Level(k), _) | (Stiff::Curve { level: k, .. }, None) => k,
        }
    }

    #[inline]
    fn te_at(&self, c: f64) -> [f64; S] {
        if !self.has_te {
            [0.0; S]
        } else {
            self.model
                .transmission_error(self.sched.mesh_states_of::<S>(c))
        }
    }

    /// One RK4 step of `h` cycles from `(c, y)`, with `k1 = f(c, y)` given.
    #[inline]
    fn rk4(
        &self,
        y: &[f64; M],
        k1: &[f64; M],
        c: f64,
        h: f64,
        kappa: Stiff<S>,
        contact: [Contact; S],
    ) -> [f64; M] {
        let ht = h * self.dtau_dc;
        let add = |a: &[f64; M], k: &[f64; M], s: f64| -> [f64; M] {
            std::array::from_fn(|i| a[i] + s * k[i])
        };
        let k2 = self.deriv(&add(y, k1, 0.5 * ht), c + 0.5 * h, kappa, contact);
        let k3 = self.deriv(&add(y, &k2, 0.5 * ht), c + 0.5 * h, kappa, contact);
        let k4 = self.deriv(&add(y, &k3, ht), c + h, kappa, contact);
        std::array::from_fn(|i| y[i] + ht / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// Signed distance of stage `j` from boundary `edge` (+beta or -beta) at `(c, y)`.
    #[inline]
    fn gap(&self, j: usize, y: &[f64; M], c: f64, edge: f64) -> f64 {
        y[2 * j] - self.te_at(c)[j] - edge
    }

    /// Regions of every stage at `(c, y)`.
    #[inline]
    fn regions(&self, y: &[f64; M], c: f64) -> [Contact; S] {
        let e = self.te_at(c);
        std::array::from_fn(|j| self.model.contact_of(j, y[2 * j] - e[j]))
    }

    /// Advance `state` to `c_end` (inside one piece, constant `kappa`), locating crossings.
    /// Times from the start of the period, `base`.
    fn step_to(
        &self,
        state: &mut Local<S, M>,
        c_end: f64,
        kappa: Stiff<S>,
        base: f64,
        obs: &mut Option<&mut dyn Observer>,
    ) -> Result<()> {
        let mut events = 0;
        loop {
            let h = c_end - state.c;
            if h <= 0.0 {
                return Ok(());
            }
            let k1 = self.deriv(&state.y, state.c, kappa, state.contact);
            let y1 = self.rk4(&state.y, &k1, state.c, h, kappa, state.contact);
            check_finite(&y1, base + c_end, self.dtau_dc)?;
            let end = self.regions(&y1, c_end);
            if end == state.contact || events >= MAX_EVENTS_PER_STEP {
                self.emit(obs, state, &k1, (base, c_end), y1, kappa);
                state.y = y1;
                state.c = c_end;
                state.contact = end;
                return Ok(());
            }
            // earliest boundary crossing among the stages whose region changed
            let mut best: Option<(f64, usize, Contact)> = None;
            for (j, (&to, &from)) in end.iter().zip(&state.contact).enumerate() {
                if to == from {
                    continue;
                }
                let beta = self.model.beta[j];
                let (edge, next) = match (from, to) {
                    (Contact::Drive, _) => (beta, Contact::Separated),
                    (Contact::Back, _) => (-beta, Contact::Separated),
                    (Contact::Separated, Contact::Drive) => (beta, Contact::Drive),
                    (Contact::Separated, _) => (-beta, Contact::Back),
                };
                let g = |hh: f64| {
                    let y = self.rk4(&state.y, &k1, state.c, hh, kappa, state.contact);
                    self.gap(j, &y, state.c + hh, edge)
                };
                let hstar = illinois(g, self.gap(j, &state.y, state.c, edge), 0.0, h);
                if best.is_none_or(|(hb, _, _)| hstar < hb) {
                    best = Some((hstar, j, next));
                }
            }
            let (hstar, j, next) = best.expect("a changed region has a crossing");
            let c_star = state.c + hstar;
            let y_star = self.rk4(&state.y, &k1, state.c, hstar, kappa, state.contact);
            self.emit(obs, state, &k1, (base, c_star), y_star, kappa);
            state.y = y_star;
            state.c = c_star;
            state.contact[j] = next;
            events += 1;
        }
    }

    /// The step from `state` to `(y1, c1)`, `c1` and the state's time from `base`.
    fn emit(
        &self,
        obs: &mut Option<&mut dyn Observer>,
        state: &Local<S, M>,
        k1: &[f64; M],
        (base, c1): (f64, f64),
        y1: [f64; M],
        kappa: Stiff<S>,
    ) {
        if let Some(o) = obs.as_deref_mut() {
            let seg = RkSegment {
                base,
                c0: state.c,
                c1,
                y0: state.y,
                y1,
                f0: *k1,
                f1: self.deriv(&y1, c1, kappa, state.contact),
                dtau_dc: self.dtau_dc,
                contact: state.contact,
                // the curve's value at the segment's middle
                kappa: self.kappa_at(kappa, 0.5 * (state.c + c1)),
            };
            o.segment(&seg);
        }
    }

    fn piece_stiffness(&self, stretch: &Stretch) -> Stiff<S> {
        let p = &stretch.piece;
        let level = p.kappa.head::<S>();
        if self.model.curve.is_none() {
            return Stiff::Level(level);
        }
        // in the stretch's own time (from its period start), as the steps are taken
        let mid = 0.5 * (p.start + p.end);
        let base = std::array::from_fn(|j| {
            if j == 0 {
                mid.floor()
            } else {
                (self.sched.ratios[j] * mid + self.sched.phases[j]).floor()
            }
        });
        Stiff::Curve {
            level,
            pairs: p.pairs.head(),
            base,
        }
    }
}

impl<const S: usize, const D: usize, const M: usize> Propagator for RkEngine<'_, S, D, M> {
    fn schedule(&self) -> &MeshSchedule {
        &self.sched
    }

    fn run(
        &mut self,
        state: &mut SimState,
        c_end: f64,
        mut obs: Option<&mut dyn Observer>,
    ) -> Result<()> {
        let mut cursor = self.sched.cursor(state.c, c_end);
        let mut at = Local {
            c: state.c,
            y: state.y.fixed::<M>(),
            contact: state.contact.fixed::<S>(),
        };
        let mut done = Ok(());
        while let Some(stretch) = cursor.next(&self.sched) {
            // stepped in time from the period start, the same arithmetic in every period
            let mut local = Local {
                c: stretch.local_start,
                ..at
            };
            let step = self.advance_stretch(&mut local, &stretch, &mut obs);
            // the end, or where a failed run stopped, in absolute time
            let c = match step {
                Ok(()) => stretch.end,
                Err(_) => stretch.period_start + local.c,
            };
            at = Local { c, ..local };
            if step.is_err() {
                done = step;
                break;
            }
        }
        *state = SimState {
            c: at.c,
            y: StateVector::from_fn(D, |i| at.y[i]),
            contact: Staged::from(at.contact),
        };
        done
    }
}

impl<const S: usize, const D: usize, const M: usize> RkEngine<'_, S, D, M> {
    /// Advance `local` (its time from the period start) over `stretch` in equal steps.
    fn advance_stretch(
        &self,
        local: &mut Local<S, M>,
        stretch: &Stretch,
        obs: &mut Option<&mut dyn Observer>,
    ) -> Result<()> {
        let len = stretch.local_end - local.c;
        if len <= 0.0 {
            return Ok(());
        }
        let n = (len * self.steps_per_cycle - 1e-9).ceil().max(1.0) as usize;
        let c0 = local.c;
        let kappa = self.piece_stiffness(stretch);
        for k in 1..=n {
            if k % cancel::POLL_EVERY as usize == 0 && cancel::requested() {
                return Err(Error::Cancelled);
            }
            let target = if k == n {
                stretch.local_end
            } else {
                c0 + len * k as f64 / n as f64
            };
            self.step_to(local, target, kappa, stretch.period_start, obs)?;
        }
        Ok(())
    }
}

/// Root of `g` on `[lo, hi]` with `g(lo) = g_lo` and a sign change; returns a point at or just
/// past the crossing (on the far side), to about 1e-14 relative in the bracket.
fn illinois(g: impl Fn(f64) -> f64, g_lo: f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (g_lo, g(hi));
    if fa == 0.0 {
        return a;
    }
    if fa.signum() == fb.signum() {
        return b;
    }
    let mut side = 0;
    for _ in 0..100 {
        if (b - a).abs() <= 1e-14 * hi.abs().max(1e-300) {
            break;
        }
        let c = (a * fb - b * fa) / (fb - fa);
        let c = if c.is_finite() && c > a && c < b {
            c
        } else {
            0.5 * (a + b)
        };
        let fc = g(c);
        if fc == 0.0 {
            return c;
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    b
}

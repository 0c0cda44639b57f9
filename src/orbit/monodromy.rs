//! The exact monodromy of the piecewise-linear flow, accumulated segment by segment.
//!
//! Between events the physical state obeys `y' = A_s y + forcing` with `A_s` the model's
//! [`Model::dynamic_matrix`] of the segment, so its derivative with respect to the initial
//! state is `e^{A_s dtau}`. At a backlash boundary `|x - e| = b` the vector field is continuous
//! (the force `f(x; b)` is), so the saltation matrix `I + (f+ - f-) n^T / (n^T f-)` is the
//! identity for a transversal crossing; stiffness switches happen at fixed times, with no
//! correction either. The monodromy is therefore the ordered product of the segments'
//! exponentials. A tangential crossing (`n^T f- = 0`) is not covered: it is recorded as the
//! smallest crossing speed met ([`Graze`]).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use nalgebra::Matrix6;

use crate::model::{Contact, Model};
use crate::solve::exact::expm::expm;
use crate::solve::{Observer, Segment};

/// The segments' exponentials `e^{A dtau}`, kept by the map from run to run (every Newton
/// iteration maps the same period again).
///
/// - A whole piece recurs exactly, every period and every iteration: kept per (stiffness
///   levels, contact, dtau bits), from its flow ([`Segment::flow`]: the power of the engine's
///   substep exponential, a few products).
/// - A segment ending on a crossing has a new length each iteration, but near the last run's
///   segment of the same place: `e^{A t'} = e^{A t} e^{A (t' - t)}`, the short factor by its
///   Taylor series (a few terms as Newton converges) instead of a new scaling and squaring.
///   Chains of such updates are cut after [`MAX_CHAIN`] so round-off cannot build up.
/// - Otherwise it is formed by the exact engine's scaling and squaring (`solve::exact::expm`: a
///   degree-12 Taylor polynomial in five products, then the squarings).
#[derive(Default)]
pub struct Exponentials {
    whole: HashMap<(Class, u64), Matrix6<f64>, BuildHasherDefault<KeyHasher>>,
    /// The last run's segments in their order: its state matrix, length and exponential, and
    /// the updates chained since one was formed afresh.
    last_run: Vec<Option<Near>>,
}

/// A state matrix's stiffness levels and contact (the back side as the drive side).
type Class = ([usize; 2], [Contact; 2]);

#[derive(Clone, Copy)]
struct Near {
    class: Class,
    dtau: f64,
    e: Matrix6<f64>,
    chain: u32,
}

/// Largest `||A (t' - t)||_1` updated from the last run's exponential: the series' terms fall
/// below 1e-17 by the seventh.
const NEAR: f64 = 1e-2;
/// Updates chained from one exponential formed afresh, at most.
const MAX_CHAIN: u32 = 8;

impl Exponentials {
    /// `e^{A dtau}` of the `index`-th segment of a run, in `class` (levels, contact with the
    /// back side as the drive side), `whole` its flow when the engine has it.
    fn of(
        &mut self,
        model: &Model,
        index: usize,
        class: Class,
        dtau: f64,
        whole: impl FnOnce() -> Option<Matrix6<f64>>,
    ) -> Matrix6<f64> {
        let key = (class, dtau.to_bits());
        if let Some(e) = self.whole.get(&key) {
            return *e;
        }
        if let Some(e) = whole() {
            self.whole.insert(key, e);
            return e;
        }
        let a = model.dynamic_matrix(&class.0, &class.1);
        let near = self.last_run.get(index).copied().flatten();
        let (e, chain) = match near {
            Some(n) if n.class == class && n.chain < MAX_CHAIN => {
                let x = a * (dtau - n.dtau);
                if norm1(&x) <= NEAR {
                    (n.e * short_exp(&x), n.chain + 1)
                } else {
                    (expm(&a, dtau), 0)
                }
            }
            _ => (expm(&a, dtau), 0),
        };
        if self.last_run.len() <= index {
            self.last_run.resize(index + 1, None);
        }
        self.last_run[index] = Some(Near {
            class,
            dtau,
            e,
            chain,
        });
        e
    }
}

/// `e^x` for `||x||_1 <= NEAR` by its Taylor series, to terms below 1e-17.
fn short_exp(x: &Matrix6<f64>) -> Matrix6<f64> {
    let mut sum = Matrix6::identity() + x;
    let mut term = *x;
    for k in 2..=12 {
        term = term * x / k as f64;
        sum += term;
        if norm1(&term) <= 1e-17 {
            break;
        }
    }
    sum
}

/// The largest column sum.
fn norm1(m: &Matrix6<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// A multiply-rotate hash of the key's words (the keys are not chosen by an adversary).
#[derive(Default)]
pub struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

/// The slowest boundary crossing seen: where and how fast the teeth met or parted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Graze {
    /// The stage whose teeth met or parted.
    pub stage: crate::stage::Stage,
    /// Stage-I mesh cycles from the start of the map.
    pub cycles: f64,
    /// `d(x - e)/dtau` at the crossing (dimensionless: half clearances per tau).
    pub relative_velocity: f64,
}

/// The transmission-error clock, to form the relative velocity `d(u - e)/dtau`.
#[derive(Debug, Clone, Copy)]
pub struct TeClock {
    /// `e_j = te_j sin(2 pi s_j)` with `s_1 = c`, `s_2 = ratio c + phase`.
    pub te: [f64; 2],
    pub ratio: f64,
    pub phase: f64,
    pub dtau_dc: f64,
}

impl TeClock {
    /// `de_j/dtau` at `c` stage-I cycles.
    fn rate(&self, j: usize, c: f64) -> f64 {
        use std::f64::consts::TAU;
        let (s, ds_dc) = if j == 0 {
            (c, 1.0)
        } else {
            (self.ratio * c + self.phase, self.ratio)
        };
        self.te[j] * TAU * (TAU * s).cos() * ds_dc / self.dtau_dc
    }
}

/// Accumulates `dP/dy0` over one run and the slowest boundary crossing.
pub struct MonodromyObserver<'a> {
    model: &'a Model,
    clock: TeClock,
    /// Origin of the map in absolute stage-I cycles.
    origin: f64,
    product: Matrix6<f64>,
    /// `dP/dOmega` so far, when it is formed (see [`OmegaDerivative`]).
    omega: Option<OmegaDerivative>,
    last_contact: Option<[Contact; 2]>,
    slowest: Option<Graze>,
    exps: &'a mut Exponentials,
    /// Segments seen so far in this run.
    segments: usize,
}

/// `dy/dOmega` accumulated along the run, at fixed `y0` and fixed length in mesh cycles.
///
/// In mesh cycles `c` the flow is `dy/dc = (2 pi / Omega) F(y, c)`, and without static
/// transmission error `F = A_s y + g_s` has no other dependence on Omega (the stiffness
/// switches are at fixed `c`). So `s = dy/dOmega` obeys `ds/dc = (2 pi / Omega) A_s s - (1 /
/// Omega) dy/dc`; on a segment `e^{A_s (tau - t)} dy/dtau (t)` is `dy/dtau` at the segment's end
/// for every `t` (the derivative solves the homogeneous equation), so the segment adds
/// `-(dtau / Omega) dy/dtau (end)`: `s <- e^{A_s dtau} s - (dtau / Omega) F(y_end)`. A
/// transversal crossing needs no correction (the field is continuous there, as for the
/// monodromy). With transmission error the forcing's oscillators make the integral another
/// one; it is not formed then.
struct OmegaDerivative {
    omega: f64,
    s: [f64; 6],
    /// The previous segment's `dtau`, stiffness and contact: its term needs the state at its
    /// end, which is the next segment's start (or the run's end state).
    pending: Option<(f64, [f64; 2], [Contact; 2])>,
}

impl OmegaDerivative {
    /// Add the pending segment's term with `y_end` the state at its end.
    fn settle(&mut self, model: &Model, y_end: &[f64; 6]) {
        let Some((dtau, kappa, contact)) = self.pending.take() else {
            return;
        };
        let u = [y_end[0], y_end[1], y_end[2]];
        let v = [y_end[3], y_end[4], y_end[5]];
        let acc = model.acceleration(u, v, kappa, contact, [0.0; 2]);
        let w = dtau / self.omega;
        for i in 0..3 {
            self.s[i] -= w * v[i];
            self.s[3 + i] -= w * acc[i];
        }
    }
}

impl<'a> MonodromyObserver<'a> {
    /// With `omega`, `dP/dOmega` is formed too (only without static transmission error).
    pub fn new(
        model: &'a Model,
        clock: TeClock,
        origin: f64,
        exps: &'a mut Exponentials,
        omega: Option<f64>,
    ) -> Self {
        let omega = omega.filter(|_| model.te == [0.0; 2]);
        MonodromyObserver {
            model,
            clock,
            origin,
            product: Matrix6::identity(),
            omega: omega.map(|omega| OmegaDerivative {
                omega,
                s: [0.0; 6],
                pending: None,
            }),
            last_contact: None,
            slowest: None,
            exps,
            segments: 0,
        }
    }

    /// The monodromy, `dP/dOmega` when formed (`y_end` the state the run ended in), and the
    /// slowest crossing (none when no boundary was crossed).
    pub fn finish(self, y_end: &[f64; 6]) -> (Matrix6<f64>, Option<[f64; 6]>, Option<Graze>) {
        let model = self.model;
        let omega = self.omega.map(|mut d| {
            d.settle(model, y_end);
            d.s
        });
        (self.product, omega, self.slowest)
    }

    /// The stiffness levels (of `Model::stairs`) whose relative stiffness is nearest `kappa`.
    fn levels(&self, kappa: [f64; 2]) -> [usize; 2] {
        [0, 1].map(|j| {
            let levels = &self.model.stairs[j].kappa;
            (0..levels.len())
                .min_by(|&a, &b| {
                    let da = (levels[a] - kappa[j]).abs();
                    let db = (levels[b] - kappa[j]).abs();
                    da.total_cmp(&db)
                })
                .unwrap_or(0)
        })
    }

    fn note_crossings(&mut self, seg: &dyn Segment, y: &[f64; 6]) {
        let contact = seg.contact();
        if let Some(prev) = self.last_contact {
            for j in 0..2 {
                if prev[j] != contact[j] {
                    let c = seg.start();
                    let v = y[3 + 2 * j] - self.clock.rate(j, c);
                    let slower = self
                        .slowest
                        .is_none_or(|g| v.abs() < g.relative_velocity.abs());
                    if slower {
                        self.slowest = Some(Graze {
                            stage: crate::stage::Stage::at(j),
                            cycles: c - self.origin,
                            relative_velocity: v,
                        });
                    }
                }
            }
        }
        self.last_contact = Some(contact.fixed::<2>());
    }
}

impl Observer for MonodromyObserver<'_> {
    fn segment(&mut self, seg: &dyn Segment) {
        let y = seg.state_at(seg.start()).fixed::<6>();
        self.note_crossings(seg, &y);
        let dtau = (seg.end() - seg.start()) * self.clock.dtau_dc;
        if dtau <= 0.0 {
            return;
        }
        let model = self.model;
        if let Some(d) = &mut self.omega {
            d.settle(model, &y);
        }
        let levels = self.levels(seg.kappa().fixed::<2>());
        // back-side contact has the drive side's matrix
        let contact = seg.contact().fixed::<2>().map(|c| match c {
            Contact::Back => Contact::Drive,
            c => c,
        });
        let index = self.segments;
        self.segments += 1;
        let e = self.exps.of(model, index, (levels, contact), dtau, || {
            let mut m = Matrix6::zeros();
            seg.flow_into(m.as_mut_slice()).then_some(m)
        });
        self.product = e * self.product;
        if let Some(d) = &mut self.omega {
            let s = e * nalgebra::Vector6::from(d.s);
            d.s = s.into();
            d.pending = Some((dtau, seg.kappa().fixed::<2>(), seg.contact().fixed::<2>()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A length near the last run's at the same place is updated from its exponential (and
    /// equals scaling and squaring to 1e-13); a chain of updates is cut after `MAX_CHAIN`, a
    /// far length or another state starts afresh.
    #[test]
    fn near_lengths_are_updated_from_the_last_run() {
        let model = Model::new(&crate::GearTrainParams::load("ratio1").unwrap()).unwrap();
        let class = ([0, 1], [Contact::Drive, Contact::Drive]);
        let a = model.dynamic_matrix(&class.0, &class.1);
        let mut exps = Exponentials::default();
        let chain = |e: &Exponentials| e.last_run[0].unwrap().chain;
        let mut t = 1.3;
        exps.of(&model, 0, class, t, || None);
        assert_eq!(chain(&exps), 0);
        for k in 1..=MAX_CHAIN + 1 {
            t += 1e-4;
            let e = exps.of(&model, 0, class, t, || None);
            let want = expm(&a, t);
            let err = (e - want).abs().max() / want.abs().max();
            assert!(err <= 1e-13, "update {k}: {err:e}");
            assert_eq!(chain(&exps), k % (MAX_CHAIN + 1));
        }
        exps.of(&model, 0, class, t + 0.5, || None);
        assert_eq!(chain(&exps), 0, "a far length");
        let other = ([1, 1], class.1);
        exps.of(&model, 0, other, t + 0.5 + 1e-4, || None);
        assert_eq!(chain(&exps), 0, "another state");
    }

    /// `de/dtau` against central differences of the model's transmission error.
    #[test]
    fn te_rate_is_the_derivative_of_the_transmission_error() {
        let params = crate::GearTrainParams {
            te_amplitude_mm: [0.01, 0.02].into(),
            ..Default::default()
        };
        let model = Model::new(&params).unwrap();
        let (omega, phase) = (0.8, 0.3);
        let sched = crate::solve::MeshSchedule::new(&model, phase);
        let clock = TeClock {
            te: model.te.to_array().expect("two stages"),
            ratio: sched.ratio,
            phase: sched.phase,
            dtau_dc: 2.0 * std::f64::consts::PI / omega,
        };
        let e = |c: f64| model.transmission_error(sched.mesh_states(c));
        for c in [0.1, 0.77, 1.4] {
            let h = 1e-6;
            for j in 0..2 {
                let fd = (e(c + h)[j] - e(c - h)[j]) / (2.0 * h) / clock.dtau_dc;
                let rate = clock.rate(j, c);
                assert!(
                    (rate - fd).abs() <= 1e-8 * rate.abs().max(1e-3),
                    "{rate} vs {fd}"
                );
            }
        }
    }
}

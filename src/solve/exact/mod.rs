//! The fast engine: exact piecewise-linear propagation (docs/model.md section 5.1).
//!
//! Between events the dimensionless system is LTI, `z' = A_s z` in augmented homogeneous form
//! ([`system`]), one `A_s` per stiffness level x contact region (36). Each schedule piece is cut
//! into `n` equal substeps of `h <= 1 / rho` (`rho` a diagonally scaled norm of `A` that bounds
//! its spectral radius, [`system::scaled_norm`]: under one radian of the fastest mode) so that a
//! crossing cannot hide inside a step ([`crossing`]); the substep exponentials `e^{A_s h}` recur
//! every system period and are cached per (substep length, state), built on first use by
//! scaling and squaring ([`expm`]). The advances of arbitrary length (to a crossing, and from
//! it to the next substep edge) take the nearest rung of a per-state ladder `e^{A j h / 8}`
//! ([`ladder`]) and the exact power series over the rest, so no exponential of an arbitrary
//! length is ever formed in the loop. Nothing is allocated once the caches are warm.
//!
//! Runs of whole substeps with no suspect boundary, and a single clean crossing with its bridge,
//! go through a short path (`glide`); everything else (grazes, several events in a step, the
//! closed-form RMS's integrals) through the general loop, with the same operations. The
//! Omega-only parts (the systems, the recorder's sample tables) may be shared between the
//! engines of one Omega ([`shared`]).
//!
//! Static transmission error: handled exactly by two oscillator states per stage (N = 11),
//! not by a fallback.

pub mod crossing;
pub mod expm;
pub mod ladder;
pub mod sampling;
mod segment;
pub mod shared;
pub mod system;

use std::cell::{Cell, RefCell};
use std::sync::Arc;

use self::crossing::{
    Boundary, Ends, MAX_EVENTS_PER_STEP, ON_BOUNDARY, boundaries, exit_on_state, first_exit,
};
use self::expm::{
    Mat, Poly, Row, SERIES_TERMS, Series, StepIntegrals, Vector, expm, expm_with_integrals,
};
use self::ladder::{Ladder, within_step};
use self::sampling::SumLedger;
pub use self::segment::ExactSegment;
use self::shared::RMS_ROWS;
pub use self::shared::{OmegaCache, Shared};
use self::system::{PLAIN, STATES, WITH_TE, physical, state_index};
use super::observer::{Observer, SegmentIntegrals};
use super::schedule::MeshSchedule;
use super::{Propagator, SimState, SolveSettings, check_finite};
use crate::error::Result;
use crate::model::{Contact, Model};

/// Empty cache slot.
const EMPTY: u32 = u32::MAX;
/// System periods a run must span for its sample sums to be deferred (`sampling::SumLedger`):
/// a key is summed one by one for its first `DEFER_AFTER` (2) recurrences, and a deferred key
/// costs about nine runs' worth when it is resolved.
const DEFER_PERIODS: f64 = 40.0;
/// Advances of arbitrary length a state takes by the series alone before its ladder is built
/// ([`ladder::Ladder`]: about 14 000 instructions, what some 40 advances save by it). Most
/// runs visit a few states only in passing (ratio1 at the bench point: 8 of its 18 states
/// take 1-7 advances, the others 127-489), so 8 builds none for those and costs the others
/// little (1 % fewer instructions per steady state than building on first use).
const LADDER_AFTER: u32 = 8;

/// How one schedule piece is cut into substeps.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PiecePlan {
    levels: [usize; 2],
    substeps: u32,
    /// Substep length in tau, in cycles, and the inverse of that (no division per piece).
    h: f64,
    hc: f64,
    inv_hc: f64,
    /// Index of `h` among the distinct substep lengths.
    class: usize,
}

/// Counters of the work done (for the benchmark's events-per-cycle figures).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct ExactStats {
    /// Cached substeps taken.
    pub substeps: u64,
    /// Steps bridged by the power series (offsets after crossings, ends of runs).
    pub series_steps: u64,
    /// Backlash boundary crossings located.
    pub crossings: u64,
    /// Suspected steps whose exact check found no crossing (grazes and near misses).
    pub checks: u64,
    /// Exponentials built (cache fills).
    pub exponentials: u64,
}

/// The exact engine with augmented dimension `N` (7, or 11 with transmission error).
pub struct ExactEngine<'m, const N: usize> {
    /// Built for one model and not to outlive it (`exact_engine` returns a `Propagator + 'm`),
    /// though nothing of it is borrowed after construction.
    _model: std::marker::PhantomData<&'m Model>,
    sched: MeshSchedule,
    /// The Omega-only parts: the 36 systems and the sample tables (shared by the engines of
    /// one Omega in a grid, `shared::OmegaCache`).
    shared: Arc<Shared<N>>,
    plan: Vec<PiecePlan>,
    step_slot: Vec<u32>,
    steps: Vec<Mat<N>>,
    ints_slot: Vec<u32>,
    ints: Vec<StepIntegrals<N>>,
    /// The sample sums deferred during a run (`sampling::SumLedger`), drained at its end, and
    /// whether this run defers: only when it spans at least [`DEFER_PERIODS`] system periods,
    /// so that a periodic response's segments recur often enough to pay for it.
    ledger: RefCell<SumLedger<N>>,
    defer: bool,
    /// The boundaries of each contact region, per stage (`crossing::boundaries`).
    bounds: [[([Boundary; 2], usize); 3]; 2],
    /// Power-series buffer, reused (taken out while a piece is advanced).
    series: Option<Box<Series<N>>>,
    /// Gap rows per state and stage (`Series::rows`), built on first use.
    gap_rows: Vec<Option<Box<[[Vector<N>; SERIES_TERMS]; 2]>>>,
    /// Advances of arbitrary length per state, until its ladder is built ([`LADDER_AFTER`]).
    series_uses: [Cell<u32>; STATES],
    pub stats: ExactStats,
}

/// A located crossing: the time into the current step (tau), the stage and the region it
/// enters, the state there, and where the step ends.
struct Crossing<const N: usize> {
    t: f64,
    stage: usize,
    next: Contact,
    z: Vector<N>,
    target: f64,
}

/// The open segment being accumulated.
struct Open<const N: usize> {
    c: f64,
    z: Vector<N>,
    acc: [[f64; 2]; 2],
}

/// Build the exact engine for `model` at `(omega, phase)` (7 states, or 11 with transmission
/// error), on the Omega-only parts from `cache` when given (shared with the other engines of
/// that Omega), else on its own.
pub fn exact_engine<'m>(
    model: &'m Model,
    omega: f64,
    phase: f64,
    settings: &SolveSettings,
    cache: Option<&OmegaCache>,
) -> Box<dyn Propagator + 'm> {
    if model.te == [0.0, 0.0] {
        let shared = Shared::<PLAIN>::from_cache(cache, model, omega, settings);
        Box::new(ExactEngine::with_shared(model, phase, shared))
    } else {
        let shared = Shared::<WITH_TE>::from_cache(cache, model, omega, settings);
        Box::new(ExactEngine::with_shared(model, phase, shared))
    }
}

impl<'m, const N: usize> ExactEngine<'m, N> {
    pub fn new(model: &'m Model, omega: f64, phase: f64, settings: &SolveSettings) -> Self {
        Self::with_shared(model, phase, Arc::new(Shared::new(model, omega, settings)))
    }

    /// The engine at `phase` on the Omega-only parts `shared` (built for this model, Omega and
    /// settings, and perhaps used by other engines of the same Omega).
    pub fn with_shared(model: &'m Model, phase: f64, shared: Arc<Shared<N>>) -> Self {
        let sched = MeshSchedule::new(model, phase);
        let dtau_dc = shared.dtau_dc;
        let h_max = 1.0 / shared.lti.rho;
        let mut lengths: Vec<f64> = Vec::new();
        let plan = sched
            .pieces
            .iter()
            .map(|p| {
                let len = (p.end - p.start) * dtau_dc;
                let substeps = (len / h_max).ceil().max(1.0) as u32;
                let h = len / substeps as f64;
                let class = match lengths.iter().position(|&l| (l - h).abs() <= 1e-13 * h) {
                    Some(i) => i,
                    None => {
                        lengths.push(h);
                        lengths.len() - 1
                    }
                };
                let levels = [0, 1].map(|j| (p.pairs[j] - model.waves[j].min_pairs()) as usize);
                PiecePlan {
                    levels,
                    substeps,
                    h,
                    hc: h / dtau_dc,
                    inv_hc: dtau_dc / h,
                    class,
                }
            })
            .collect();
        let slots = lengths.len() * STATES;
        ExactEngine {
            _model: std::marker::PhantomData,
            sched,
            plan,
            step_slot: vec![EMPTY; slots],
            steps: Vec::new(),
            ints_slot: vec![EMPTY; slots],
            ints: Vec::new(),
            ledger: RefCell::new(SumLedger::default()),
            defer: false,
            shared,
            bounds: [0, 1].map(|j| Contact::ALL.map(|c| boundaries(c, model.beta[j]))),
            series: Some(Box::new(Series::empty())),
            gap_rows: (0..STATES).map(|_| None).collect(),
            series_uses: std::array::from_fn(|_| Cell::new(0)),
            stats: ExactStats::default(),
        }
    }

    /// Slot of the substep exponential of `class` in state `s`, built on first use. With exact
    /// RMS the integrals are built with it: Van Loan's doubling forms the same `e^{A h}` (the
    /// same operations as [`expm`], so the same bits) on the way.
    fn step_slot(&mut self, class: usize, s: usize, h: f64) -> usize {
        let k = class * STATES + s;
        if self.step_slot[k] == EMPTY {
            if self.shared.exact_rms {
                self.fill_both(k, s, h);
            } else {
                self.step_slot[k] = self.steps.len() as u32;
                self.steps.push(expm(&self.shared.lti.a[s], h));
                self.stats.exponentials += 1;
            }
        }
        self.step_slot[k] as usize
    }

    /// Slot of the substep integrals of `class` in state `s`, built on first use.
    fn ints_slot(&mut self, class: usize, s: usize, h: f64) -> usize {
        let k = class * STATES + s;
        if self.ints_slot[k] == EMPTY {
            self.fill_both(k, s, h);
        }
        self.ints_slot[k] as usize
    }

    /// Build `e^{A_s h}` and its integrals into the empty ones of slot `k`.
    fn fill_both(&mut self, k: usize, s: usize, h: f64) {
        let lti = &self.shared.lti;
        let (e, ints) = expm_with_integrals(&lti.a[s], h, RMS_ROWS);
        let ints = ints.centered(lti.drift[s], RMS_ROWS, h);
        if self.step_slot[k] == EMPTY {
            self.step_slot[k] = self.steps.len() as u32;
            self.steps.push(e);
        }
        if self.ints_slot[k] == EMPTY {
            self.ints_slot[k] = self.ints.len() as u32;
            self.ints.push(ints);
        }
        self.stats.exponentials += 1;
    }

    /// The ladder of state `s` for an advance of arbitrary length, from this engine's
    /// [`LADDER_AFTER`]th advance in the state on. Counted per engine even when another engine
    /// of the Omega has built it, so that a point's result does not depend on which others ran
    /// before it (the same bits in a grid as alone).
    fn ladder(&self, s: usize) -> Option<&Ladder<N>> {
        let n = self.series_uses[s].get();
        if n >= LADDER_AFTER {
            return Some(self.shared.ladder(s));
        }
        self.series_uses[s].set(n + 1);
        None
    }

    /// `e^{A_s t} z` for `0 <= t <= h` (a substep or less), by the ladder when there is one.
    fn reach(&self, s: usize, z: &Vector<N>, t: f64) -> Vector<N> {
        let a = &self.shared.lti.fast[s];
        match self.ladder(s) {
            Some(l) => l.advance(a, z, t),
            None => Series::advance(a, z, t),
        }
    }

    /// The augmented state of `(c, y)`.
    fn augment(&self, c: f64, y: &[f64; 6]) -> Vector<N> {
        self.shared.lti.augment(y, self.sched.mesh_states(c))
    }

    /// Hand the segment from `open` to `(c1, z1)` to the observer.
    fn emit(
        &mut self,
        obs: &mut Option<&mut dyn Observer>,
        open: &Open<N>,
        c1: f64,
        s: usize,
        contact: [Contact; 2],
        kappa: [f64; 2],
    ) {
        let Some(o) = obs.as_deref_mut() else {
            return;
        };
        let (sample, built) = self.shared.sample(s);
        self.stats.exponentials += built as u64;
        let integrals = self.shared.exact_rms.then(|| SegmentIntegrals {
            duration: c1 - open.c,
            sum: [0, 1].map(|m| open.acc[m][0] / self.shared.dtau_dc),
            sumsq: [0, 1].map(|m| open.acc[m][1] / self.shared.dtau_dc),
        });
        let seg = ExactSegment {
            c0: open.c,
            c1,
            z0: open.z,
            contact,
            kappa,
            a: &self.shared.lti.fast[s],
            sample,
            state: s,
            ledger: self.defer.then_some(&self.ledger),
            sample_dt: self.shared.sample_dt,
            per_sample: self.shared.per_sample,
            dtau_dc: self.shared.dtau_dc,
            integrals,
            memo: Cell::new((open.c, open.z)),
        };
        o.segment(&seg);
    }

    /// Advance from `state` (inside piece `i` of the period starting at `base`) to `seg_end`,
    /// at most the piece end.
    fn advance_piece(
        &mut self,
        i: usize,
        base: f64,
        state: &mut SimState,
        z: &mut Vector<N>,
        seg_end: f64,
        obs: &mut Option<&mut dyn Observer>,
    ) {
        let plan = self.plan[i];
        let piece = self.sched.pieces[i];
        let t0 = base + piece.start;
        let piece_end = base + piece.end;
        let (hc, inv_hc) = (plan.hc, plan.inv_hc);
        let integrate = obs.is_some() && self.shared.exact_rms;
        let mut open = Open {
            c: state.c,
            z: *z,
            acc: [[0.0; 2]; 2],
        };
        let mut events = 0u32;
        // the end of the next whole substep, when `glide` stopped at it as suspect
        let mut pending: Option<Vector<N>> = None;
        // the end of the next partial step (to that grid point), formed and found suspect
        let mut partial: Option<(f64, Vector<N>)> = None;
        let mut sr = self.series.take().expect("series buffer");
        while state.c < seg_end {
            let pos = (state.c - t0) * inv_hc;
            // round and ceil by truncation (pos >= -0.5): no libm call on baseline x86-64
            let k = (pos + 0.5) as i64 as f64;
            let aligned = (pos - k).abs() <= 1e-9;
            let next = if aligned {
                k + 1.0
            } else {
                let t = pos as i64 as f64;
                if t < pos { t + 1.0 } else { t }
            };
            let glide = aligned && !integrate && events == 0 && pending.is_none();
            if glide && next <= plan.substeps as f64 {
                let (taken, zb, exit) =
                    self.glide(&plan, [t0, piece_end], hc, next, seg_end, state, z);
                if let Some(x) = exit {
                    let target = x.target;
                    self.cross(obs, &mut open, state, z, piece.kappa, plan.levels, x);
                    events += 1;
                    // and the rest of the step to its grid point in the new region, when that
                    // leaves no boundary suspect (else the general loop takes it from here)
                    let len = (target - state.c) * self.shared.dtau_dc;
                    // (a crossing within 1e-9 of a grid point counts as on it, as in the loop)
                    let pos = (state.c - t0) * inv_hc;
                    let on_grid = (pos - (pos + 0.5) as i64 as f64).abs() <= 1e-9;
                    if len > 0.0 && !on_grid {
                        let s = state_index(plan.levels, state.contact);
                        let zb = self.reach(s, z, len);
                        if !self.any_suspect(s, state.contact, z, &zb, len) {
                            *z = zb;
                            state.c = target;
                            events = 0;
                            self.stats.series_steps += 1;
                        } else {
                            partial = Some((target, zb));
                        }
                    }
                    continue;
                }
                pending = zb;
                if taken > 0 {
                    continue;
                }
            }
            let grid_c = if next >= plan.substeps as f64 {
                // a run may end up to 1e-12 past the piece end (see `run`): end there
                piece_end.max(seg_end)
            } else {
                t0 + next * hc
            };
            let target = grid_c.min(seg_end);
            if target <= state.c {
                // nothing left in this piece (guards against a stall on round-off)
                break;
            }
            let full = aligned && next <= plan.substeps as f64 && target == grid_c;
            let len = if full {
                plan.h
            } else {
                (target - state.c) * self.shared.dtau_dc
            };
            let s = state_index(plan.levels, state.contact);
            let step = full.then(|| self.step_slot(plan.class, s, plan.h));
            let ints = (full && integrate).then(|| self.ints_slot(plan.class, s, plan.h));
            let a = &self.shared.lti.fast[s];
            // Whether `sr` holds the series of this step. It is needed only for the closed-form
            // RMS (its integrals); otherwise a partial step is summed as it is formed, the gap's
            // series comes from the gap rows and the state at a crossing from the nearer end.
            let mut have = false;
            let zb = match step {
                Some(k) => pending.take().unwrap_or_else(|| self.steps[k] * *z),
                None if integrate => {
                    sr.fill(a, z, len);
                    have = true;
                    sr.at(len)
                }
                None => match partial.take() {
                    Some((c, zb)) if c == target => zb,
                    _ => self.reach(s, z, len),
                },
            };
            // only ever for this step
            pending = None;
            partial = None;
            let mut terms = None;
            // earliest exit through a boundary of the current regions
            // (time, stage, region entered, the state there if already known)
            let mut hit: Option<(f64, usize, Contact, Option<Vector<N>>)> = None;
            let mut checks = 0;
            if events < MAX_EVENTS_PER_STEP {
                for j in 0..2 {
                    let w = &self.shared.lti.gap[j];
                    let r = &self.shared.lti.rate[s][j];
                    let (from, to) = ((w.dot(z), r.dot(z)), (w.dot(&zb), r.dot(&zb)));
                    let (bs, nb) = &self.bounds[j][state.contact[j].index()];
                    for b in &bs[..*nb] {
                        let ends = Ends::across(b, from, to, len);
                        if !ends.suspect() {
                            continue;
                        }
                        if !integrate && ends.ha > ON_BOUNDARY && ends.hb < 0.0 {
                            // a clean exit: Newton on the state itself, no polynomial
                            if let Some((t, zt)) = exit_on_state(
                                a,
                                self.ladder(s),
                                z,
                                &zb,
                                &ends,
                                w,
                                r,
                                &self.shared.lti.accel[s][j],
                                b,
                            ) {
                                if hit.is_none_or(|(tb, ..)| t < tb) {
                                    hit = Some((t, j, b.next, Some(zt)));
                                }
                                continue;
                            }
                        }
                        let mut p = if integrate {
                            if !have {
                                sr.fill(a, z, len);
                                have = true;
                            }
                            sr.project(w)
                        } else {
                            let n = *terms.get_or_insert_with(|| Series::terms_for(a, z, len));
                            let (lti, rows) = (&self.shared.lti, &mut self.gap_rows[s]);
                            let rows = rows.get_or_insert_with(|| {
                                Box::new(lti.gap_dense.map(|g| Series::rows(&lti.a[s], &g)))
                            });
                            Poly::from_rows(&rows[j], z, n)
                        };
                        p.c[0] -= b.edge;
                        for c in p.c[..p.n].iter_mut() {
                            *c *= b.sign;
                        }
                        match first_exit(&p, &ends) {
                            Some(t) if hit.is_none_or(|(tb, ..)| t < tb) => {
                                hit = Some((t, j, b.next, None))
                            }
                            Some(_) => {}
                            None => checks += 1,
                        }
                    }
                }
            }
            self.stats.checks += checks;
            match hit {
                None => {
                    if integrate {
                        let add = match ints {
                            Some(k) => self.ints[k].apply(z),
                            None => {
                                if !have {
                                    sr.fill(a, z, len);
                                }
                                sr.integrals(len, RMS_ROWS)
                            }
                        };
                        accumulate(&mut open.acc, add);
                    }
                    if full {
                        self.stats.substeps += 1;
                    } else {
                        self.stats.series_steps += 1;
                    }
                    *z = zb;
                    state.c = target;
                    if target == grid_c {
                        events = 0;
                    }
                }
                Some((t, j, next, known)) => {
                    let zs = if let Some(zt) = known {
                        zt
                    } else if have {
                        sr.at(t)
                    } else {
                        let a = &self.shared.lti.fast[s];
                        within_step(self.ladder(s), a, [z, &zb], len, t)
                    };
                    if integrate && t > 0.0 {
                        accumulate(&mut open.acc, sr.integrals(t, RMS_ROWS));
                    }
                    let x = Crossing {
                        t,
                        stage: j,
                        next,
                        z: zs,
                        target,
                    };
                    self.cross(obs, &mut open, state, z, piece.kappa, plan.levels, x);
                    events += 1;
                }
            }
        }
        self.series = Some(sr);
        let s = state_index(plan.levels, state.contact);
        self.emit(obs, &open, state.c, s, state.contact, piece.kappa);
    }
}

impl<const N: usize> ExactEngine<'_, N> {
    /// Take crossing `x`: the state moves to it, the open segment up to it goes to the
    /// observer, the stage enters its new region and a new segment opens there.
    #[allow(clippy::too_many_arguments)]
    fn cross(
        &mut self,
        obs: &mut Option<&mut dyn Observer>,
        open: &mut Open<N>,
        state: &mut SimState,
        z: &mut Vector<N>,
        kappa: [f64; 2],
        levels: [usize; 2],
        x: Crossing<N>,
    ) {
        let cs = (state.c + x.t * self.shared.dc_dtau).min(x.target);
        *z = x.z;
        state.c = cs;
        let s = state_index(levels, state.contact);
        self.emit(obs, open, cs, s, state.contact, kappa);
        state.contact[x.stage] = x.next;
        *open = Open {
            c: cs,
            z: x.z,
            acc: [[0.0; 2]; 2],
        };
        self.stats.crossings += 1;
    }

    /// Whether a step from `z` to `zb` (length `len`) in state `s` may leave any boundary of
    /// the regions `contact` (`Ends::suspect`, as the general loop tests it).
    fn any_suspect(
        &self,
        s: usize,
        contact: [Contact; 2],
        z: &Vector<N>,
        zb: &Vector<N>,
        len: f64,
    ) -> bool {
        let lti = &self.shared.lti;
        (0..2).any(|j| {
            let (w, r) = (&lti.gap[j], &lti.rate[s][j]);
            let (from, to) = ((w.dot(z), r.dot(z)), (w.dot(zb), r.dot(zb)));
            let (bs, nb) = &self.bounds[j][contact[j].index()];
            bs[..*nb]
                .iter()
                .any(|b| Ends::across(b, from, to, len).suspect())
        })
    }

    /// The common case in short: whole cached substeps from grid point `next - 1`, the piece's
    /// last included, while no boundary is suspect (`Ends::suspect`). The same operations as the
    /// general loop in [`ExactEngine::advance_piece`] (so the same bits), with the gaps and
    /// rates at the start carried over from the previous end, and the first suspect step left
    /// to the general loop. Returns the substeps taken and, if it stopped at a suspect one,
    /// that substep's end (for the general loop, which would form the same product).
    #[allow(clippy::too_many_arguments)]
    fn glide(
        &mut self,
        plan: &PiecePlan,
        [t0, piece_end]: [f64; 2],
        hc: f64,
        mut next: f64,
        seg_end: f64,
        state: &mut SimState,
        z: &mut Vector<N>,
    ) -> (u64, Option<Vector<N>>, Option<Crossing<N>>) {
        let s = state_index(plan.levels, state.contact);
        let k = self.step_slot(plan.class, s, plan.h);
        let (e, gap, rate) = (
            &self.steps[k],
            &self.shared.lti.gap,
            &self.shared.lti.rate[s],
        );
        // explicit pairs, not `[0, 1].map`: array `map` was 7 % of the bare engine's instructions
        let bounds = [
            &self.bounds[0][state.contact[0].index()],
            &self.bounds[1][state.contact[1].index()],
        ];
        let ends_of = |z: &Vector<N>| {
            [
                (gap[0].dot(z), rate[0].dot(z)),
                (gap[1].dot(z), rate[1].dot(z)),
            ]
        };
        let mut at = ends_of(z);
        let mut taken = 0;
        let mut suspect = None;
        let mut exit = None;
        while next <= plan.substeps as f64 {
            // the grid point the general loop would step to (the piece's last is its end)
            let c = if next >= plan.substeps as f64 {
                piece_end.max(seg_end)
            } else {
                t0 + next * hc
            };
            if c > seg_end {
                break;
            }
            let zb = e * *z;
            let end = ends_of(&zb);
            let clear = (0..2).all(|j| {
                let (bs, nb) = bounds[j];
                bs[..*nb]
                    .iter()
                    .all(|b| !Ends::across(b, at[j], end[j], plan.h).suspect())
            });
            if !clear {
                // a single clean exit is located here, as the general loop would; the rest is its.
                // (The tests are taken again here, counting: one counting pass for every substep
                // instead of the short-circuit `all` above was 4 % more instructions per run.)
                let mut only = None;
                let mut count = 0;
                for j in 0..2 {
                    let (bs, nb) = bounds[j];
                    for b in &bs[..*nb] {
                        let ends = Ends::across(b, at[j], end[j], plan.h);
                        if ends.suspect() {
                            count += 1;
                            only = Some((j, *b, ends));
                        }
                    }
                }
                if let (1, Some((j, b, ends))) = (count, only)
                    && ends.ha > ON_BOUNDARY
                    && ends.hb < 0.0
                {
                    let lti = &self.shared.lti;
                    let (a, accel) = (&lti.fast[s], &lti.accel[s][j]);
                    let ladder = self.ladder(s);
                    exit = exit_on_state(a, ladder, z, &zb, &ends, &gap[j], &rate[j], accel, &b)
                        .map(|(t, zs)| Crossing {
                            t,
                            stage: j,
                            next: b.next,
                            z: zs,
                            target: c,
                        });
                }
                if exit.is_none() {
                    suspect = Some(zb);
                }
                break;
            }
            *z = zb;
            state.c = c;
            at = end;
            next += 1.0;
            taken += 1;
        }
        self.stats.substeps += taken;
        (taken, suspect, exit)
    }
}

fn accumulate(acc: &mut [[f64; 2]; 2], add: [[f64; 2]; 2]) {
    for m in 0..2 {
        acc[m][0] += add[m][0];
        acc[m][1] += add[m][1];
    }
}

impl<const N: usize> Propagator for ExactEngine<'_, N> {
    fn schedule(&self) -> &MeshSchedule {
        &self.sched
    }

    fn run(
        &mut self,
        state: &mut SimState,
        c_end: f64,
        mut obs: Option<&mut dyn Observer>,
    ) -> Result<()> {
        self.defer = (c_end - state.c) / self.sched.period >= DEFER_PERIODS;
        let done = self.propagate(state, c_end, &mut obs);
        // the deferred sample sums belong to this run's observer, whatever the outcome
        if let Some(o) = obs {
            let shared = &self.shared;
            self.ledger.borrow_mut().drain(
                |s| shared.sample_built(s),
                |tag, samples, sums| o.deferred_sums(tag, samples, sums),
            );
        }
        done
    }
}

impl<const N: usize> ExactEngine<'_, N> {
    fn propagate(
        &mut self,
        state: &mut SimState,
        c_end: f64,
        obs: &mut Option<&mut dyn Observer>,
    ) -> Result<()> {
        let mut z = self.augment(state.c, &state.y);
        let mut cursor = self.sched.cursor(state.c, c_end);
        while let Some(stretch) = cursor.next(&self.sched) {
            if stretch.end > state.c {
                self.advance_piece(
                    stretch.index,
                    stretch.period_start,
                    state,
                    &mut z,
                    stretch.end,
                    obs,
                );
            }
            state.c = stretch.end;
            state.y = physical(&z);
            check_finite(&state.y, state.c, self.shared.dtau_dc)?;
            if N == WITH_TE && !stretch.last {
                // re-phase the oscillators from the clock, so they never drift
                z = self.augment(state.c, &state.y);
            }
        }
        Ok(())
    }
}

impl<const N: usize> ExactEngine<'_, N> {
    /// Substeps per stage-I cycle of the plan (for the benchmark).
    pub fn substeps_per_cycle(&self) -> f64 {
        self.plan.iter().map(|p| p.substeps as f64).sum::<f64>() / self.sched.period
    }
}

//! The fast engine: exact piecewise-linear propagation (docs/model.md section 5.1).
//!
//! Between events the dimensionless system is LTI, `z' = A_s z` in augmented homogeneous form
//! ([`system`]), one `A_s` per stiffness level x contact region (36). Each schedule piece is cut
//! into `n` equal substeps of `h <= 1 / rho` (`rho` a diagonally scaled norm of `A` that bounds
//! its spectral radius, [`system::scaled_norm`]: under one radian of the fastest mode) so that a
//! crossing cannot hide inside a step ([`crossing`]); the substep exponentials `e^{A_s h}` recur
//! every system period and are cached per (substep length, state), built on first use by
//! scaling and squaring (`expm`). The advances of arbitrary length (to a crossing, and from
//! it to the next substep edge) take the nearest rung of a per-state ladder `e^{A j h / 8}`
//! ([`ladder`]) and the exact power series over the rest, so no exponential of an arbitrary
//! length is ever formed in the loop. Nothing is allocated once the caches are warm.
//!
//! Runs of whole substeps with no suspect boundary, and a single clean crossing with its bridge,
//! go through a short path (`glide`); everything else (grazes, several events in a step, the
//! closed-form RMS's integrals) through the general loop, with the same operations. The
//! Omega-only parts (the systems, the recorder's sample tables) may be shared between the
//! engines of one Omega (`shared`).
//!
//! Static transmission error: handled exactly by two oscillator states per stage (N = 11),
//! not by a fallback.

// Public only for the project's benchmarks and `gearphase bench`; not part of the API.
#[doc(hidden)]
pub mod crossing;
#[doc(hidden)]
pub mod expm;
#[doc(hidden)]
pub mod ladder;
mod sampling;
mod segment;
mod shared;
#[doc(hidden)]
pub mod system;
mod systems_cache;

use std::cell::{Cell, RefCell};
use std::sync::Arc;

use self::crossing::{
    Boundary, Ends, GapRows, MAX_EVENTS_PER_STEP, ON_BOUNDARY, StepStates, boundaries,
    exit_on_state, first_exit,
};
use self::expm::{
    Mat, Operator, Poly, Row, SERIES_TERMS, Series, StepIntegrals, Vector, expm_with_integrals,
};
use self::ladder::{Ladder, within_step};
use self::sampling::SumLedger;
pub(crate) use self::segment::ExactSegment;
use self::shared::RMS_ROWS;
pub use self::shared::{KEPT, OmegaCache, Shared};
use self::system::{CONTACTS, PLAIN, WITH_TE, level_index, physical, state_count, state_index};
use super::observer::{Observer, SegmentIntegrals};
use super::round;
use super::schedule::MeshSchedule;
use super::{Propagator, SimState, SolveSettings, Staged, StateVector, cancel, check_finite};
use crate::error::{Error, Result};
use crate::model::{Contact, Model};
use crate::stage::MAX_STAGES;

/// Coordinates of the two-stage train the engine runs.
const DOF2: usize = 3;

/// Empty cache slot.
const EMPTY: u32 = u32::MAX;
/// System periods a run must span for its sample sums to be deferred (`sampling::SumLedger`):
/// a key is summed one by one for its first [`sampling::DEFER_AFTER`] recurrences, and a
/// deferred key costs several runs' worth when it is resolved, so it must recur often enough
/// after that to pay (the figures: `docs/engine-perf.md`, numbers behind the constants).
const DEFER_PERIODS: f64 = 40.0;
/// Advances of arbitrary length a state takes by the series alone before its ladder is built
/// ([`ladder::Ladder`]: a build costs what some tens of advances save by it). Most runs visit
/// a few states only in passing and the others many times, so a short wait builds none for
/// the first and costs the others little (the figures: `docs/engine-perf.md`).
const LADDER_AFTER: u32 = 8;

/// How one schedule piece is cut into substeps.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PiecePlan {
    /// Combined stiffness level ([`level_index`]).
    level: usize,
    substeps: u32,
    /// Substep length in tau, in cycles, and the inverse of that (no division per piece).
    h: f64,
    hc: f64,
    inv_hc: f64,
    /// How far from a grid point (in substeps) a time still counts as on it ([`on_grid`]).
    on_grid: f64,
    /// Index of `(h, level)` among the distinct substep lengths and levels.
    class: usize,
}

/// How far from a grid point (in substeps of `hc` cycles) a time in a period of `period`
/// cycles counts as on it: 1e-9 of a substep, or the round-off of a grid point's position
/// where that is more (a substep of a few ulps of the time, at a very small Omega in a long
/// period). Below that round-off a grid point the engine stepped to could be taken as
/// before it: the step would be to the point it is on, nothing would be left, and the rest
/// of the piece would be skipped.
fn on_grid(period: f64, hc: f64) -> f64 {
    // a position `(c - t0) / hc` with `c` and `t0` in the period is off by under 2 ulps of
    // the period (the sum `t0 + k hc`, its product and the difference), in cycles
    1e-9f64.max(4.0 * f64::EPSILON * period / hc)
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
    series_uses: Vec<Cell<u32>>,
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

impl<const N: usize> Open<N> {
    /// A segment opening at `(c, z)`, with nothing accumulated yet.
    fn at(c: f64, z: Vector<N>) -> Self {
        Open {
            c,
            z,
            acc: [[0.0; 2]; 2],
        }
    }
}

/// The piece being advanced: its plan, its substep grid in cycles from the start of its period
/// `base` (from `t0` to `end`), where this advance stops, its stiffness, and whether the
/// closed-form RMS's integrals are accumulated (an observer and `RmsMethod::Exact`).
struct PieceRun {
    plan: PiecePlan,
    base: f64,
    t0: f64,
    end: f64,
    seg_end: f64,
    kappa: [f64; 2],
    integrate: bool,
}

impl PieceRun {
    /// The position of `c` on the grid, in substeps from the piece start.
    #[inline(always)]
    fn pos(&self, c: f64) -> f64 {
        (c - self.t0) * self.plan.inv_hc
    }

    /// Grid point `next` in cycles. The piece's last is its end, or the advance's end when that
    /// is later: a run may end up to 1e-12 past the piece end (see `run`), and ends there.
    #[inline(always)]
    fn grid_point(&self, next: f64) -> f64 {
        if next >= self.plan.substeps as f64 {
            self.end.max(self.seg_end)
        } else {
            self.t0 + next * self.plan.hc
        }
    }

    /// Whether grid point `next` is a whole substep of the piece (its last included).
    #[inline(always)]
    fn within(&self, next: f64) -> bool {
        next <= self.plan.substeps as f64
    }
}

/// Where a time stands on the substep grid: on a grid point (to [`on_grid`]), and the index of
/// the next grid point after it.
#[derive(Clone, Copy)]
struct GridCursor {
    aligned: bool,
    next: f64,
}

impl GridCursor {
    /// The cursor at time `c` of `run` (not before its piece).
    #[inline(always)]
    fn at(run: &PieceRun, c: f64) -> Self {
        let pos = run.pos(c);
        let k = round::nearest(pos);
        let aligned = (pos - k).abs() <= run.plan.on_grid;
        let next = if aligned { k + 1.0 } else { round::ceil(pos) };
        GridCursor { aligned, next }
    }
}

/// What the stepping loop carries from one step to the next within a piece: the state (its
/// time, regions and augmented vector `z`) and the open segment.
struct Walk<'s, const N: usize> {
    state: &'s mut SimState,
    z: &'s mut Vector<N>,
    open: Open<N>,
    /// Crossings taken since the last grid point reached.
    events: u32,
    /// The end of the next whole substep, when `glide` stopped at it as suspect.
    pending: Option<Vector<N>>,
    /// The end of the next partial step, formed and found suspect.
    partial: Option<Partial<N>>,
}

/// A partial step formed ahead: its end `c` (a grid point) and the state there.
struct Partial<const N: usize> {
    c: f64,
    zb: Vector<N>,
}

/// The step the general loop takes: to `target` (grid point `grid_c`, or the advance's end
/// before it), `len` tau, a whole cached substep or not, in state `s`; the slot of its cached
/// integrals (a whole substep under the closed-form RMS), and the state at its end.
struct Step<const N: usize> {
    grid_c: f64,
    target: f64,
    full: bool,
    len: f64,
    s: usize,
    ints: Option<usize>,
    zb: Vector<N>,
}

/// The power-series buffer, and whether it holds the current step's series. The series is
/// needed only for the closed-form RMS (its integrals); otherwise a partial step is summed as
/// it is formed, the gap's series comes from the gap rows and the state at a crossing from the
/// nearer end.
struct StepSeries<const N: usize> {
    sr: Box<Series<N>>,
    have: bool,
}

impl<const N: usize> StepSeries<N> {
    /// The series of the step from `z` over `len`, formed unless it is held.
    #[inline(always)]
    fn of(&mut self, a: &impl Operator<N>, z: &Vector<N>, len: f64) -> &Series<N> {
        if !self.have {
            self.sr.fill(a, z, len);
            self.have = true;
        }
        &self.sr
    }
}

/// The earliest exit found in a step: the time into it (tau), the stage, the region it enters,
/// and the state there when already known.
struct Exit<const N: usize> {
    t: f64,
    stage: usize,
    next: Contact,
    z: Option<Vector<N>>,
}

/// What `glide` did: the substeps taken; the end of the substep it stopped at as suspect, or
/// the single clean exit it located there.
struct Glide<const N: usize> {
    taken: u64,
    suspect: Option<Vector<N>>,
    exit: Option<Crossing<N>>,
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
        Self::with_shared(
            model,
            phase,
            Arc::new(Shared::new(model, omega, settings, None)),
        )
    }

    /// The engine at `phase` on the Omega-only parts `shared` (built for this model, Omega and
    /// settings, and perhaps used by other engines of the same Omega).
    pub fn with_shared(model: &'m Model, phase: f64, shared: Arc<Shared<N>>) -> Self {
        let sched = MeshSchedule::new(model, phase);
        let dtau_dc = shared.dtau_dc;
        let h_max = 1.0 / shared.lti.rho;
        let n1 = model.stairs[1].count();
        let mut lengths: Vec<(f64, usize)> = Vec::new();
        let plan = sched
            .pieces
            .iter()
            .map(|p| {
                let len = (p.end - p.start) * dtau_dc;
                let substeps = (len / h_max).ceil().max(1.0) as u32;
                let h = len / substeps as f64;
                let level = level_index(p.levels.head(), n1);
                let same = |&(l, v): &(f64, usize)| v == level && (l - h).abs() <= 1e-13 * h;
                let class = match lengths.iter().position(same) {
                    Some(i) => i,
                    None => {
                        lengths.push((h, level));
                        lengths.len() - 1
                    }
                };
                PiecePlan {
                    level,
                    substeps,
                    h,
                    hc: h / dtau_dc,
                    inv_hc: dtau_dc / h,
                    on_grid: on_grid(sched.period, h / dtau_dc),
                    class,
                }
            })
            .collect();
        let slots = lengths.len() * CONTACTS;
        let states = state_count(model);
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
            bounds: [0, 1].map(|j| {
                // the linear contact law never leaves drive-side contact: no boundary to cross
                let crossed = model.params.contact.is_backlash();
                Contact::ALL.map(|c| {
                    let (bs, n) = boundaries(c, model.beta[j]);
                    (bs, if crossed { n } else { 0 })
                })
            }),
            series: Some(Box::new(Series::empty())),
            gap_rows: (0..states).map(|_| None).collect(),
            series_uses: (0..states).map(|_| Cell::new(0)).collect(),
            stats: ExactStats::default(),
        }
    }

    /// Slot of the substep exponential of `class` in state `s`, built on first use. With exact
    /// RMS the integrals are built with it: Van Loan's doubling forms the same `e^{A h}` (the
    /// same operations as [`expm`], so the same bits) on the way.
    fn step_slot(&mut self, class: usize, s: usize, h: f64) -> usize {
        let k = class * CONTACTS + s % CONTACTS;
        if self.step_slot[k] == EMPTY {
            if self.shared.exact_rms {
                self.fill_both(k, s, h);
            } else {
                let (e, formed) = self.shared.step(s, h);
                self.step_slot[k] = self.steps.len() as u32;
                self.steps.push(e);
                self.stats.exponentials += formed as u64;
            }
        }
        self.step_slot[k] as usize
    }

    /// Slot of the substep integrals of `class` in state `s`, built on first use.
    fn ints_slot(&mut self, class: usize, s: usize, h: f64) -> usize {
        let k = class * CONTACTS + s % CONTACTS;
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

    /// The augmented state of `(c, y)`, `c` in the system period (or absolute: the same mesh
    /// states, less exactly).
    fn augment(&self, c: f64, y: &StateVector) -> Vector<N> {
        self.shared.lti.augment(y, self.sched.mesh_states(c))
    }

    /// Hand the segment from `open` to `c1`, in regions `contact`, to the observer.
    fn emit(
        &mut self,
        obs: &mut Option<&mut dyn Observer>,
        run: &PieceRun,
        open: &Open<N>,
        c1: f64,
        contact: [Contact; 2],
    ) {
        let Some(o) = obs.as_deref_mut() else {
            return;
        };
        let s = state_index(run.plan.level, contact);
        let integrals = self.shared.exact_rms.then(|| SegmentIntegrals {
            duration: c1 - open.c,
            sum: per_stage(|m| open.acc[m][0] / self.shared.dtau_dc),
            sumsq: per_stage(|m| open.acc[m][1] / self.shared.dtau_dc),
        });
        // the whole piece in whole cached substeps: its flow is their power
        let slot = self.step_slot[run.plan.class * CONTACTS + s % CONTACTS];
        let whole =
            open.c == run.t0 && c1 == run.grid_point(run.plan.substeps as f64) && slot != EMPTY;
        let seg = ExactSegment {
            base: run.base,
            c0: open.c,
            c1,
            z0: open.z,
            substeps: whole.then(|| (&self.steps[slot as usize], run.plan.substeps)),
            contact: Staged::from(contact),
            kappa: Staged::from(run.kappa),
            a: &self.shared.lti.fast[s],
            shared: &self.shared,
            built: Cell::new(false),
            state: s,
            ledger: self.defer.then_some(&self.ledger),
            due: Cell::new(None),
            sample_dt: self.shared.sample_dt,
            per_sample: self.shared.per_sample,
            dtau_dc: self.shared.dtau_dc,
            integrals,
            memo: Cell::new((open.c, open.z)),
        };
        o.segment(&seg);
        if let Some(d) = seg.due.take() {
            o.sample_sums(d.half, d.samples, &d.sums);
        }
        self.stats.exponentials += seg.built.get() as u64;
    }

    /// Advance from `state` (inside piece `i` of the period starting at `base`, its time `c`
    /// counted from there) to `seg_end` (also from there), at most the piece end: whole
    /// substeps by `glide` while it can, else one step at a time to the next grid point,
    /// crossing the earliest exit on the way.
    fn advance_piece(
        &mut self,
        i: usize,
        base: f64,
        state: &mut SimState,
        z: &mut Vector<N>,
        seg_end: f64,
        obs: &mut Option<&mut dyn Observer>,
    ) {
        let piece = self.sched.pieces[i];
        let run = PieceRun {
            plan: self.plan[i],
            base,
            t0: piece.start,
            end: piece.end,
            seg_end,
            kappa: piece.kappa.head(),
            integrate: obs.is_some() && self.shared.exact_rms,
        };
        let mut walk = Walk {
            open: Open::at(state.c, *z),
            state,
            z,
            events: 0,
            pending: None,
            partial: None,
        };
        let mut ser = StepSeries {
            sr: self.series.take().expect("series buffer"),
            have: false,
        };
        while walk.state.c < seg_end {
            // a cancelled run stops here; `propagate` reports it
            if cancel::requested() {
                break;
            }
            let at = GridCursor::at(&run, walk.state.c);
            let glide = at.aligned && !run.integrate && walk.events == 0 && walk.pending.is_none();
            if glide && run.within(at.next) && !self.glide_on(obs, &run, at.next, &mut walk) {
                continue;
            }
            let Some(step) = self.step(&run, at, &mut walk, &mut ser) else {
                // nothing left in this piece (guards against a stall on round-off)
                break;
            };
            let exit = if walk.events < MAX_EVENTS_PER_STEP {
                self.earliest_exit(&run, &step, &walk, &mut ser)
            } else {
                None
            };
            match exit {
                None => self.take_step(&run, &step, &mut walk, &mut ser),
                Some(x) => self.cross_in_step(obs, &run, &step, &mut walk, &mut ser, x),
            }
        }
        self.series = Some(ser.sr);
        self.emit(
            obs,
            &run,
            &walk.open,
            walk.state.c,
            walk.state.contact.head(),
        );
    }

    /// From grid point `next - 1`: whole substeps by `glide`, and a clean exit it located
    /// crossed, with the rest of that step to its grid point in the new region when that leaves
    /// no boundary suspect (else the general loop takes it from there). Returns whether the
    /// general loop is to take the step from here (`glide` stopped before taking any).
    #[inline(always)]
    fn glide_on(
        &mut self,
        obs: &mut Option<&mut dyn Observer>,
        run: &PieceRun,
        next: f64,
        walk: &mut Walk<'_, N>,
    ) -> bool {
        let g = self.glide(run, next, walk.state, walk.z);
        let Some(x) = g.exit else {
            walk.pending = g.suspect;
            return g.taken == 0;
        };
        let target = x.target;
        self.cross(obs, run, walk, x);
        let (state, z) = (&mut *walk.state, &mut *walk.z);
        let len = (target - state.c) * self.shared.dtau_dc;
        // (a crossing within `on_grid` of a grid point counts as on it, as in the loop)
        if len > 0.0 && !GridCursor::at(run, state.c).aligned {
            let contact = state.contact.head();
            let s = state_index(run.plan.level, contact);
            let zb = self.reach(s, z, len);
            if !self.any_suspect(s, contact, z, &zb, len) {
                *z = zb;
                state.c = target;
                walk.events = 0;
                self.stats.series_steps += 1;
            } else {
                walk.partial = Some(Partial { c: target, zb });
            }
        }
        false
    }

    /// The step from here to the next grid point (or the advance's end) and the state at its
    /// end: the cached substep for a whole one (or the end `glide` formed), else the series
    /// (the partial step formed ahead when it is this one). `None` when nothing is left of the
    /// piece.
    #[inline(always)]
    fn step(
        &mut self,
        run: &PieceRun,
        at: GridCursor,
        walk: &mut Walk<'_, N>,
        ser: &mut StepSeries<N>,
    ) -> Option<Step<N>> {
        let (plan, c, z) = (&run.plan, walk.state.c, &*walk.z);
        let grid_c = run.grid_point(at.next);
        let target = grid_c.min(run.seg_end);
        if target <= c {
            return None;
        }
        let full = at.aligned && run.within(at.next) && target == grid_c;
        let len = if full {
            plan.h
        } else {
            (target - c) * self.shared.dtau_dc
        };
        let s = state_index(plan.level, walk.state.contact.head());
        let slot = full.then(|| self.step_slot(plan.class, s, plan.h));
        let ints = (full && run.integrate).then(|| self.ints_slot(plan.class, s, plan.h));
        let a = &self.shared.lti.fast[s];
        ser.have = false;
        let zb = match slot {
            Some(k) => walk.pending.take().unwrap_or_else(|| self.steps[k] * *z),
            None if run.integrate => ser.of(a, z, len).at(len),
            None => match walk.partial.take() {
                Some(p) if p.c == target => p.zb,
                _ => self.reach(s, z, len),
            },
        };
        // only ever for this step
        walk.pending = None;
        walk.partial = None;
        Some(Step {
            grid_c,
            target,
            full,
            len,
            s,
            ints,
            zb,
        })
    }

    /// The earliest exit through a boundary of the current regions in `step`: a clean exit by
    /// Newton on the state itself, else the first root of the gap's exact series.
    #[inline(always)]
    fn earliest_exit(
        &mut self,
        run: &PieceRun,
        step: &Step<N>,
        walk: &Walk<'_, N>,
        ser: &mut StepSeries<N>,
    ) -> Option<Exit<N>> {
        let (s, len, z, zb) = (step.s, step.len, &*walk.z, &step.zb);
        let a = &self.shared.lti.fast[s];
        let mut terms = None;
        let mut hit: Option<Exit<N>> = None;
        let mut checks = 0;
        for j in 0..2 {
            let w = &self.shared.lti.gap[j];
            let r = &self.shared.lti.rate[s][j];
            let (from, to) = ((w.dot(z), r.dot(z)), (w.dot(zb), r.dot(zb)));
            let (bs, nb) = &self.bounds[j][walk.state.contact[j].index()];
            for b in &bs[..*nb] {
                let ends = Ends::across(b, from, to, len);
                if !ends.suspect() {
                    continue;
                }
                if !run.integrate && ends.ha > ON_BOUNDARY && ends.hb < 0.0 {
                    // a clean exit: Newton on the state itself, no polynomial
                    let step = StepStates {
                        a,
                        ladder: self.ladder(s),
                        z,
                        zb,
                    };
                    let rows = GapRows {
                        gap: w,
                        rate: r,
                        accel: &self.shared.lti.accel[s][j],
                    };
                    if let Some((t, zt)) = exit_on_state(&step, &rows, &ends, b) {
                        if hit.as_ref().is_none_or(|h| t < h.t) {
                            hit = Some(Exit {
                                t,
                                stage: j,
                                next: b.next,
                                z: Some(zt),
                            });
                        }
                        continue;
                    }
                }
                let mut p = if run.integrate {
                    ser.of(a, z, len).project(w)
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
                    Some(t) if hit.as_ref().is_none_or(|h| t < h.t) => {
                        hit = Some(Exit {
                            t,
                            stage: j,
                            next: b.next,
                            z: None,
                        })
                    }
                    Some(_) => {}
                    None => checks += 1,
                }
            }
        }
        self.stats.checks += checks;
        hit
    }

    /// Take the whole step: its integrals into the open segment (closed-form RMS) and the
    /// state to its end; at a grid point the events start again from none.
    #[inline(always)]
    fn take_step(
        &mut self,
        run: &PieceRun,
        step: &Step<N>,
        walk: &mut Walk<'_, N>,
        ser: &mut StepSeries<N>,
    ) {
        if run.integrate {
            let add = match step.ints {
                Some(k) => self.ints[k].apply(walk.z),
                None => {
                    let a = &self.shared.lti.fast[step.s];
                    ser.of(a, walk.z, step.len).integrals(step.len, RMS_ROWS)
                }
            };
            accumulate(&mut walk.open.acc, add);
        }
        if step.full {
            self.stats.substeps += 1;
        } else {
            self.stats.series_steps += 1;
        }
        *walk.z = step.zb;
        walk.state.c = step.target;
        if step.target == step.grid_c {
            walk.events = 0;
        }
    }

    /// Take the step up to its exit `x`, and cross there.
    #[inline(always)]
    fn cross_in_step(
        &mut self,
        obs: &mut Option<&mut dyn Observer>,
        run: &PieceRun,
        step: &Step<N>,
        walk: &mut Walk<'_, N>,
        ser: &mut StepSeries<N>,
        x: Exit<N>,
    ) {
        let zs = if let Some(zt) = x.z {
            zt
        } else if ser.have {
            ser.sr.at(x.t)
        } else {
            let a = &self.shared.lti.fast[step.s];
            within_step(self.ladder(step.s), a, [walk.z, &step.zb], step.len, x.t)
        };
        if run.integrate && x.t > 0.0 {
            accumulate(&mut walk.open.acc, ser.sr.integrals(x.t, RMS_ROWS));
        }
        let x = Crossing {
            t: x.t,
            stage: x.stage,
            next: x.next,
            z: zs,
            target: step.target,
        };
        self.cross(obs, run, walk, x);
    }
}

impl<const N: usize> ExactEngine<'_, N> {
    /// Take crossing `x`: the state moves to it, the open segment up to it goes to the
    /// observer, the stage enters its new region and a new segment opens there. (Inlined, so
    /// that the `Walk` stays in registers.)
    #[inline(always)]
    fn cross(
        &mut self,
        obs: &mut Option<&mut dyn Observer>,
        run: &PieceRun,
        walk: &mut Walk<'_, N>,
        x: Crossing<N>,
    ) {
        let cs = (walk.state.c + x.t * self.shared.dc_dtau).min(x.target);
        *walk.z = x.z;
        walk.state.c = cs;
        self.emit(obs, run, &walk.open, cs, walk.state.contact.head());
        walk.state.contact[x.stage] = x.next;
        walk.open = Open::at(cs, x.z);
        walk.events += 1;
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
    /// to the general loop, or its exit located here when it is a single clean one.
    ///
    /// (It takes the state and `z`, not the `Walk`: handing the walk to this out-of-line
    /// function would keep the loop's carried state in memory.)
    fn glide(
        &mut self,
        run: &PieceRun,
        mut next: f64,
        state: &mut SimState,
        z: &mut Vector<N>,
    ) -> Glide<N> {
        let plan = &run.plan;
        let s = state_index(plan.level, state.contact.head());
        let k = self.step_slot(plan.class, s, plan.h);
        let (e, gap, rate) = (
            &self.steps[k],
            &self.shared.lti.gap,
            &self.shared.lti.rate[s],
        );
        // explicit pairs, not `[0, 1].map`: array `map` compiles to an array drain here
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
        while run.within(next) {
            if (taken + 1) % cancel::POLL_EVERY as u64 == 0 && cancel::requested() {
                break;
            }
            // the grid point the general loop would step to
            let c = run.grid_point(next);
            if c > run.seg_end {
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
                // (The tests are taken again here, counting, for the suspect substep only: the
                // short-circuit `all` above is cheaper on the clear ones, which are most.)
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
                    let step = StepStates {
                        a: &lti.fast[s],
                        ladder: self.ladder(s),
                        z,
                        zb: &zb,
                    };
                    let rows = GapRows {
                        gap: &gap[j],
                        rate: &rate[j],
                        accel: &lti.accel[s][j],
                    };
                    exit = exit_on_state(&step, &rows, &ends, &b).map(|(t, zs)| Crossing {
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
        Glide {
            taken,
            suspect,
            exit,
        }
    }
}

/// `f(j)` for the two stages, 0 past them.
fn per_stage(f: impl Fn(usize) -> f64) -> [f64; MAX_STAGES] {
    std::array::from_fn(|j| if j < 2 { f(j) } else { 0.0 })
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
                |d| o.sample_sums(d.half, d.samples, &d.sums),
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
        let mut cursor = self.sched.cursor(state.c, c_end);
        let mut z = self.augment(self.sched.split(state.c).1, &state.y);
        while let Some(stretch) = cursor.next(&self.sched) {
            // stepped in time from the period start, the same arithmetic in every period
            state.c = stretch.local_start;
            if stretch.local_end > state.c {
                self.advance_piece(
                    stretch.index,
                    stretch.period_start,
                    state,
                    &mut z,
                    stretch.local_end,
                    obs,
                );
                if cancel::requested() {
                    // where it stopped, in absolute time
                    state.c += stretch.period_start;
                    state.y = physical(&z, DOF2);
                    return Err(Error::Cancelled);
                }
            }
            state.c = stretch.end;
            state.y = physical(&z, DOF2);
            check_finite(state.y.as_slice(), state.c, self.shared.dtau_dc)?;
            if N == WITH_TE && !stretch.last {
                // re-phase the oscillators from the clock, so they never drift
                z = self.augment(stretch.local_end, &state.y);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A piece whose substeps are a few ulps of its time (a very small Omega in a long period):
    /// a grid point's recomputed position is off by more than 1e-9 of a substep, yet the time
    /// the engine set there is on the grid and steps to the next point (taken as off it, the
    /// step would be to the point it is on: nothing left, and the piece's rest skipped).
    #[test]
    fn a_time_set_to_a_grid_point_is_on_it_however_small_the_substep() {
        let (hc, period) = (1e-7, 25.0);
        let run = PieceRun {
            plan: PiecePlan {
                level: 0,
                substeps: 1000,
                h: 1.0,
                hc,
                inv_hc: 1.0 / hc,
                on_grid: on_grid(period, hc),
                class: 0,
            },
            base: 0.0,
            t0: 20.0,
            end: 20.0 + 1000.0 * hc,
            seg_end: 20.0 + 1000.0 * hc,
            kappa: [1.0; 2],
            integrate: false,
        };
        let mut off = 0;
        for k in 1..1000 {
            let c = run.grid_point(k as f64);
            let pos = run.pos(c);
            off += ((pos - k as f64).abs() > 1e-9) as u32;
            let at = GridCursor::at(&run, c);
            assert!(at.aligned, "grid point {k} at position {pos}");
            assert_eq!(at.next, k as f64 + 1.0);
        }
        // the case arises: most points' positions are off by more than the tolerance
        assert!(off > 500, "{off}");
    }
}

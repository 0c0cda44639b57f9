//! The dashboard's state: the gear set and operating point being explored, what the workers
//! have sent for them, and what the user is doing (selection, focus, typing, help).
//!
//! The state is pure: keys and worker messages change it, and it records what the runtime
//! must ask of the workers in [`Requests`]. Each input of a worker has a generation counter;
//! a change bumps it and clears the old results, and a message of another generation is
//! dropped, so results for old parameters are never shown as current.

use std::cell::RefCell;
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::measure::{SteadyVerdict, find_optimal_phases, steady_verdict};
use crate::orbit::continuation::Branch;
use crate::params::GearTrainParams;
use crate::report::Theory;
use crate::solve::MeshSchedule;
use crate::sweep::{GridCell, PhaseSweep};
use crate::{Model, OperatingPoint, SolveSettings};
use ratatui::layout::Rect;

use super::fields::{Edit, FIELDS, Field};
use super::response::{Response, response};
use super::stiffness_cache::StiffnessCurves;
use super::theme::{ColorMode, Theme};
use super::worker::Cancel;
use super::worker::branch::{BranchJob, BranchMsg};
use super::worker::map::{MapJob, MapMsg};
use super::worker::sim::{LiveFrame, Measured, SimJob};
use super::worker::sweep::{SweepJob, SweepMsg};

/// Presets on keys 1, 2, 3.
pub const PRESET_KEYS: [&str; 3] = ["ratio1", "ratio2", "ratio3"];
/// Points of the phase sweep's passes: a quick coarse curve, then the full one.
pub const SWEEP_PASSES: [usize; 2] = [12, 48];
/// Optimal-phase depth tolerance, fraction of the mean RMS: the library's default.
pub const SWEEP_TOLERANCE: f64 = crate::sweep::DEFAULT_TOLERANCE_FRACTION;
/// The map's grid: Omega from `MAP_OMEGA.0` to `MAP_OMEGA.1` in `MAP_OMEGA.2` points, and
/// `MAP_PHASES` phases over the complete range.
pub const MAP_OMEGA: (f64, f64, usize) = (0.3, 1.8, 48);
pub const MAP_PHASES: usize = 16;
/// Stage-I cycles the phasing diagram shows at first (all of a shorter system period).
pub const PHASING_CYCLES: u32 = 4;
/// The names of the two measured quantities, stage I and stage II.
pub const QUANTITY: [&str; 2] = ["u1'", "u3'"];

/// The panes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pane {
    Params,
    Theory,
    Time,
    Phasing,
    Spectrum,
    Rms,
    Map,
}

impl Pane {
    /// Focus order (Tab).
    pub const ORDER: [Pane; 7] = [
        Pane::Params,
        Pane::Theory,
        Pane::Time,
        Pane::Phasing,
        Pane::Spectrum,
        Pane::Rms,
        Pane::Map,
    ];
    /// The views that share one area in the compact layout.
    pub const VIEWS: [Pane; 5] = [
        Pane::Time,
        Pane::Phasing,
        Pane::Spectrum,
        Pane::Rms,
        Pane::Map,
    ];

    pub fn title(self) -> &'static str {
        match self {
            Pane::Params => "Parameters",
            Pane::Theory => "Theory",
            Pane::Time => "Time response",
            Pane::Phasing => "Phasing diagram",
            Pane::Spectrum => "Spectrum",
            Pane::Rms => "RMS vs phase",
            Pane::Map => "Map",
        }
    }
}

/// A line shown to the user: an outcome or a refusal.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub text: String,
    pub error: bool,
}

/// What the runtime must send to the workers after an event.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Requests {
    pub sim: bool,
    pub sweep: bool,
    pub map: bool,
    pub branch: bool,
    pub pause: Option<bool>,
    pub export: bool,
    pub quit: bool,
}

/// The phase sweep at the current Omega as it fills in.
#[derive(Debug, Clone, Default)]
pub struct SweepView {
    /// Cells of the pass in progress.
    pub partial: Vec<GridCell>,
    /// Pass in progress and its points.
    pub pass: usize,
    pub points: usize,
    /// The last finished pass.
    pub result: Option<Arc<PhaseSweep>>,
    pub complete: bool,
    pub error: Option<String>,
}

/// The (Omega, phi) map as it fills in.
#[derive(Debug, Clone, Default)]
pub struct MapView {
    pub omegas: Vec<f64>,
    pub phases: Vec<f64>,
    /// The phasing range the phases cover.
    pub phase_range: f64,
    /// RMS of `u1'` and `u3'` per cell, Omega-major.
    pub cells: Vec<Option<[f64; 2]>>,
    /// Cells at an optimal phase of RMS `u1'` in their Omega column (the library's rule, known
    /// once the column is complete): the optimal-phase ridge; `ridge_u3` the same for `u3'`.
    pub ridge: Vec<bool>,
    pub ridge_u3: Vec<bool>,
    /// Cells whose steady-state verdict (the library's, docs/verdict.md) is not `periodic`:
    /// not settled or not periodic, so their RMS is a window average.
    pub unsteady: Vec<bool>,
    /// Smallest and largest RMS `u1'` of the cells so far (the colour scale); `rms_range_u3`
    /// the same for `u3'`.
    pub rms_range: Option<[f64; 2]>,
    pub rms_range_u3: Option<[f64; 2]>,
    pub done: usize,
    pub started: bool,
    pub complete: bool,
    pub error: Option<String>,
}

impl MapView {
    /// An empty map over `omegas` x `phases` (a grid of the phasing range `phase_range`).
    fn new(omegas: Vec<f64>, phases: Vec<f64>, phase_range: f64) -> Self {
        let n = omegas.len() * phases.len();
        MapView {
            omegas,
            phases,
            phase_range,
            cells: vec![None; n],
            ridge: vec![false; n],
            ridge_u3: vec![false; n],
            unsteady: vec![false; n],
            ..MapView::default()
        }
    }

    /// The ridge and the colour scale of quantity `j` (0: `u1'`, 1: `u3'`).
    pub fn ridge_of(&self, j: usize) -> &[bool] {
        if j == 0 { &self.ridge } else { &self.ridge_u3 }
    }

    pub fn range_of(&self, j: usize) -> Option<[f64; 2]> {
        if j == 0 {
            self.rms_range
        } else {
            self.rms_range_u3
        }
    }

    /// Store a finished cell (once) and whether its steady state is not periodic; when its
    /// Omega column is complete, mark the column's optimal phases of both quantities on their
    /// ridges.
    fn insert(&mut self, index: usize, rms: [f64; 2], unsteady: bool) {
        match self.cells.get_mut(index) {
            Some(slot @ None) => *slot = Some(rms),
            _ => return,
        }
        self.unsteady[index] = unsteady;
        self.done += 1;
        let widen = |r: Option<[f64; 2]>, v: f64| {
            let [lo, hi] = r.unwrap_or([v; 2]);
            Some([lo.min(v), hi.max(v)])
        };
        self.rms_range = widen(self.rms_range, rms[0]);
        self.rms_range_u3 = widen(self.rms_range_u3, rms[1]);
        let np = self.phases.len();
        let first = index / np * np;
        for j in 0..2 {
            let column: Option<Vec<f64>> = self.cells[first..first + np]
                .iter()
                .map(|c| c.map(|c| c[j]))
                .collect();
            if let Some(column) = column {
                let verdict = find_optimal_phases(&column, self.phase_range, SWEEP_TOLERANCE);
                let ridge = if j == 0 {
                    &mut self.ridge
                } else {
                    &mut self.ridge_u3
                };
                for o in verdict.optimal {
                    ridge[first + o.index] = true;
                }
            }
        }
    }
}

/// The branch of periodic orbits over Omega at the current phase, as its parts arrive.
#[derive(Debug, Clone, Default)]
pub struct BranchView {
    /// Omega from `range[0]` (the marched start) to `range[1]`, at phase `phase`.
    pub range: [f64; 2],
    pub phase: f64,
    /// The main branch first, then the period-2 branches switched to.
    pub branches: Vec<Arc<Branch>>,
    pub started: bool,
    pub complete: bool,
    pub error: Option<String>,
}

/// The Omega range of the branch view: the map's, widened to hold `omega` (by 10% beyond it).
pub fn branch_range(omega: f64) -> [f64; 2] {
    let (lo, hi, _) = MAP_OMEGA;
    [lo.min(0.9 * omega), hi.max(1.1 * omega)]
}

/// Where things were drawn (for the mouse).
#[derive(Debug, Clone, Default)]
pub struct HitAreas {
    pub panes: Vec<(Pane, Rect)>,
    /// Plot areas: phi across the RMS curve; Omega across and phi up the map.
    pub rms_plot: Option<Rect>,
    pub map_plot: Option<Rect>,
    pub tabs: Vec<(Pane, Rect)>,
    /// Theory lines that did not fit in its pane: the largest scroll.
    pub theory_hidden: u16,
}

/// Generation counters of the workers' inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Generations {
    pub sim: u64,
    pub sweep: u64,
    pub map: u64,
    pub branch: u64,
}

pub struct App {
    pub params: GearTrainParams,
    pub model: Arc<Model>,
    pub theory: Theory,
    /// Current operating point, phase in its canonical range.
    pub op: OperatingPoint,
    /// The meshes' stiffness schedule at the current phase (the phasing diagram).
    pub schedule: MeshSchedule,
    pub settings: SolveSettings,
    pub selected: usize,
    pub focus: Pane,
    /// The view shown in the compact layout.
    pub view: Pane,
    /// First theory line shown, where the pane is too short for all of them.
    pub theory_scroll: u16,
    /// Text being typed for the selected parameter.
    pub input: Option<String>,
    /// The typed text was refused: the next character typed replaces it.
    pub input_refused: bool,
    pub message: Option<Message>,
    pub paused: bool,
    pub help: bool,
    /// The help page shown (an index into [`help_pages`](super::panes::help::pages)) and its
    /// first line.
    pub help_page: usize,
    pub help_scroll: u16,
    /// The quantity the optimum jump `o` and the map follow: 0 for `u1'`, 1 for `u3'` (key `v`).
    pub quantity: usize,
    /// Stage-I mesh cycles the phasing diagram shows from 0 (keys `+`/`-`), at most the system
    /// period.
    pub phasing_cycles: u32,
    pub quit: bool,
    /// Show displacements u1, u3 beside the velocities.
    pub show_displacement: bool,
    /// Stage-I cycles shown in the time response.
    pub window_cycles: u32,
    pub generation: Generations,
    pub live: Option<LiveFrame>,
    /// The library's steady-state verdict on the live simulation's record (once measured).
    pub verdict: Option<SteadyVerdict>,
    verdict_for: Option<Arc<Measured>>,
    pub sweep: SweepView,
    pub map: MapView,
    pub branch: BranchView,
    /// The map's place shows the branch view instead (key `b`).
    pub branch_shown: bool,
    /// The phasing diagram's place shows the stiffness view instead (key `K`).
    pub stiffness_shown: bool,
    /// The stiffness view's samples, taken again only when what they show changed.
    pub stiffness_curves: StiffnessCurves,
    pub hits: HitAreas,
    pub theme: Theme,
    /// When the current phase sweep was asked for, and how long it took to complete.
    pub sweep_started: Option<Instant>,
    pub sweep_took: Option<Duration>,
    requests: Requests,
    /// The status bar's verdict and what it was derived from: drawn every frame, derived
    /// again only when a branch arrives or Omega or the live RMS changes.
    orbit_verdict: RefCell<Option<(VerdictInputs, Response)>>,
}

/// What [`App::response`] depends on: the branch view's generation and progress, Omega and
/// the live RMS (bits).
#[derive(Clone, Copy, PartialEq)]
struct VerdictInputs {
    generation: u64,
    branches: usize,
    complete: bool,
    failed: bool,
    omega: u64,
    live_rms: Option<u64>,
}

impl App {
    /// Start on `params` at `op`; asks the workers for everything.
    pub fn new(
        params: GearTrainParams,
        op: OperatingPoint,
        settings: SolveSettings,
    ) -> crate::Result<Self> {
        let model = Model::new(&params)?;
        op.validate()?;
        settings.validate()?;
        let op = OperatingPoint::new(op.omega, model.phasing.canonical(op.phase));
        let theory = Theory::new(&model);
        let schedule = MeshSchedule::new(&model, op.phase);
        let mut app = App {
            params,
            model: Arc::new(model),
            theory,
            op,
            schedule,
            settings,
            selected: 0,
            focus: Pane::Params,
            view: Pane::Time,
            theory_scroll: 0,
            input: None,
            input_refused: false,
            message: None,
            paused: false,
            help: false,
            help_page: 0,
            help_scroll: 0,
            quantity: 0,
            phasing_cycles: PHASING_CYCLES,
            quit: false,
            show_displacement: false,
            window_cycles: 8,
            generation: Generations::default(),
            live: None,
            verdict: None,
            verdict_for: None,
            sweep: SweepView::default(),
            map: MapView::default(),
            branch: BranchView::default(),
            branch_shown: false,
            stiffness_shown: false,
            stiffness_curves: StiffnessCurves::default(),
            hits: HitAreas::default(),
            theme: Theme::new(ColorMode::detect()),
            sweep_started: None,
            sweep_took: None,
            requests: Requests::default(),
            orbit_verdict: RefCell::new(None),
        };
        app.reset_map_view();
        app.reset_branch_view();
        // the map starts when the first phase sweep is complete (the sweep has priority)
        app.requests = Requests {
            sim: true,
            sweep: true,
            ..Requests::default()
        };
        Ok(app)
    }

    pub fn field(&self) -> Field {
        FIELDS[self.selected]
    }

    /// What the runtime must do now (cleared).
    pub fn take_requests(&mut self) -> Requests {
        std::mem::take(&mut self.requests)
    }

    pub fn info(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: false,
        });
    }

    pub fn refuse(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: true,
        });
    }

    /// Apply a validated edit.
    pub fn apply(&mut self, edit: Edit) {
        match edit {
            Edit::Params(p) => self.set_params(*p),
            Edit::Operating(op) => {
                let note = self.operating_note(op);
                self.set_operating_point(op);
                if let Some(note) = note {
                    self.info(note);
                }
            }
        }
    }

    /// What a user should be told about a new operating point before it is applied: a phase
    /// reduced to its canonical range, an Omega off the map.
    pub fn operating_note(&self, op: OperatingPoint) -> Option<String> {
        let range = self.model.phasing.phase_range();
        let canonical = self.model.phasing.canonical(op.phase);
        if (canonical - op.phase).abs() > 1e-12 * range.max(1.0) {
            return Some(format!(
                "phi {} is the same system as {canonical:.4}: phases repeat every g/z2 = {range:.4}",
                trim_number(op.phase)
            ));
        }
        off_map(op.omega).map(|side| {
            let (lo, hi, _) = MAP_OMEGA;
            format!(
                "Omega {} is {side} the map's range {lo}-{hi}: no marker on the map",
                trim_number(op.omega)
            )
        })
    }

    /// A new gear set (validated by `Model::new` before): everything restarts.
    pub fn set_params(&mut self, params: GearTrainParams) {
        let model = match Model::new(&params) {
            Ok(m) => m,
            Err(e) => return self.refuse(crate::tui::hints::error_text(&e)),
        };
        self.theory = Theory::new(&model);
        self.op.phase = model.phasing.canonical(self.op.phase);
        self.schedule = MeshSchedule::new(&model, self.op.phase);
        self.model = Arc::new(model);
        self.params = params;
        self.generation.sim += 1;
        self.generation.sweep += 1;
        self.generation.map += 1;
        self.live = None;
        self.sweep = SweepView::default();
        self.reset_map_view();
        self.reset_branch_view();
        self.requests.sim = true;
        self.requests.sweep = true;
    }

    /// A new operating point: the live simulation restarts; a new Omega also restarts the
    /// phase sweep (the map does not depend on the operating point).
    pub fn set_operating_point(&mut self, op: OperatingPoint) {
        if op.validate().is_err() {
            return;
        }
        let op = OperatingPoint::new(op.omega, self.model.phasing.canonical(op.phase));
        if op == self.op {
            return;
        }
        if op.omega != self.op.omega {
            self.generation.sweep += 1;
            self.sweep = SweepView::default();
            self.requests.sweep = true;
        }
        if op.phase != self.op.phase {
            self.schedule = MeshSchedule::new(&self.model, op.phase);
        }
        let [lo, hi] = self.branch.range;
        let covered = (lo.min(hi)..=lo.max(hi)).contains(&op.omega);
        let branch_moved = op.phase != self.branch.phase || !covered;
        self.op = op;
        if branch_moved {
            self.reset_branch_view();
            // it starts once the phase sweep is done (the sweep has priority)
            self.requests.branch = self.sweep.complete;
        }
        self.generation.sim += 1;
        self.live = None;
        self.requests.sim = true;
    }

    /// The next steady-state mode (march, shoot, auto) for the phase sweep and the map, which
    /// restart; the live simulation always marches.
    pub fn cycle_steady(&mut self) {
        use strum::VariantArray;
        let all = crate::solve::Steady::VARIANTS;
        let i = all
            .iter()
            .position(|&v| v == self.settings.steady)
            .unwrap_or(0);
        let next = SolveSettings {
            steady: all[(i + 1) % all.len()],
            ..self.settings.clone()
        };
        if let Err(e) = next.validate() {
            return self.refuse(crate::tui::hints::error_text(&e));
        }
        self.settings = next;
        self.generation.sweep += 1;
        self.generation.map += 1;
        self.sweep = SweepView::default();
        self.reset_map_view();
        self.requests.sweep = true;
        self.info(format!(
            "steady states of the sweep and map: {}",
            self.settings.steady
        ));
    }

    /// Load a shipped preset, keeping Omega and phi (reduced to the new range).
    pub fn load_preset(&mut self, name: &str) {
        match GearTrainParams::preset(name) {
            Ok(p) => {
                self.set_params(p);
                self.info(format!("preset {name} loaded"));
            }
            Err(e) => self.refuse(e.to_string()),
        }
    }

    fn reset_map_view(&mut self) {
        let (lo, hi, n) = MAP_OMEGA;
        let omegas: Vec<f64> = (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect();
        let phases = self.model.phasing.grid(MAP_PHASES);
        self.map = MapView::new(omegas, phases, self.model.phasing.phase_range());
    }

    /// A new generation of the branch view for the current phase and Omega range.
    fn reset_branch_view(&mut self) {
        self.generation.branch += 1;
        self.branch = BranchView {
            range: branch_range(self.op.omega),
            phase: self.op.phase,
            ..BranchView::default()
        };
    }

    /// Show the branch view in the map's place, or the map again; focuses it.
    pub fn toggle_branch(&mut self) {
        self.branch_shown = !self.branch_shown;
        self.focus_pane(Pane::Map);
    }

    /// Show the stiffness view in the phasing diagram's place, or the diagram again; focuses it.
    pub fn toggle_stiffness(&mut self) {
        self.stiffness_shown = !self.stiffness_shown;
        self.focus_pane(Pane::Phasing);
    }

    /// What the response at the current Omega is, from the branches computed so far.
    pub fn response(&self) -> Response {
        let live = self.live.as_ref().and_then(|l| l.measured.as_ref());
        let live_rms = live.map(|m| m.state.rms[0]);
        let inputs = VerdictInputs {
            generation: self.generation.branch,
            branches: self.branch.branches.len(),
            complete: self.branch.complete,
            failed: self.branch.error.is_some(),
            omega: self.op.omega.to_bits(),
            live_rms: live_rms.map(f64::to_bits),
        };
        let mut memo = self.orbit_verdict.borrow_mut();
        if let Some((seen, verdict)) = memo.as_ref()
            && *seen == inputs
        {
            return verdict.clone();
        }
        let verdict = if inputs.failed {
            Response::NotFound
        } else {
            response(
                &self.branch.branches,
                self.op.omega,
                live_rms,
                self.branch.complete,
            )
        };
        *memo = Some((inputs, verdict.clone()));
        verdict
    }

    /// Step the selected parameter.
    pub fn nudge(&mut self, dir: i32, coarse: bool) {
        let range = self.model.phasing.phase_range();
        match self
            .field()
            .nudge(&self.params, self.op, range, dir, coarse)
        {
            Ok(edit) => {
                self.message = None;
                self.apply(edit);
            }
            Err(e) => self.refuse(e),
        }
    }

    /// Open the edit box on the selected parameter.
    pub fn start_input(&mut self) {
        self.focus_pane(Pane::Params);
        self.input = Some(String::new());
        self.input_refused = false;
        self.message = None;
    }

    /// Apply the typed text to the selected parameter. On refusal the box stays open on the
    /// same field with the text for fixing (Backspace edits it; a typed character replaces
    /// it), so the next value cannot land in another field.
    pub fn commit_input(&mut self) {
        let Some(text) = self.input.clone() else {
            return;
        };
        let units = crate::units::Units::of(&self.model);
        match self.field().set_text(&self.params, self.op, &units, &text) {
            Ok(edit) => {
                self.input = None;
                self.input_refused = false;
                self.message = None;
                self.apply(edit);
            }
            Err(e) => {
                self.input_refused = true;
                self.refuse(format!(
                    "{e} (still editing {}: type a new value, Esc cancels)",
                    self.field().label()
                ));
            }
        }
    }

    /// A typed character in the edit box: after a refusal it starts a new value.
    pub fn type_char(&mut self, c: char) {
        let refused = std::mem::take(&mut self.input_refused);
        if let Some(buf) = self.input.as_mut() {
            if refused {
                buf.clear();
            }
            if buf.len() < 32 {
                buf.push(c);
            }
        }
    }

    /// Backspace in the edit box: fixes the kept text.
    pub fn erase_char(&mut self) {
        self.input_refused = false;
        if let Some(buf) = self.input.as_mut() {
            buf.pop();
        }
    }

    /// Close the edit box without applying it.
    pub fn cancel_input(&mut self) {
        self.input = None;
        self.input_refused = false;
        self.message = None;
    }

    /// A key or click that would leave the edit box: refused, the box stays on its field.
    pub fn refuse_while_typing(&mut self) {
        let label = self.field().label();
        self.refuse(format!("still editing {label}: Enter applies, Esc cancels"));
    }

    pub fn select(&mut self, delta: i32) {
        if self.input.is_some() {
            return self.refuse_while_typing();
        }
        let n = FIELDS.len() as i32;
        self.selected = (self.selected as i32 + delta).rem_euclid(n) as usize;
    }

    /// Scroll the theory pane by `delta` lines, within what the last frame could not show.
    pub fn scroll_theory(&mut self, delta: i32) {
        let max = self.hits.theory_hidden as i32;
        self.theory_scroll = (self.theory_scroll as i32 + delta).clamp(0, max) as u16;
    }

    pub fn cycle_focus(&mut self, delta: i32) {
        let order = Pane::ORDER;
        let i = order.iter().position(|p| *p == self.focus).unwrap_or(0) as i32;
        self.focus = order[(i + delta).rem_euclid(order.len() as i32) as usize];
        if Pane::VIEWS.contains(&self.focus) {
            self.view = self.focus;
        }
    }

    pub fn focus_pane(&mut self, pane: Pane) {
        self.focus = pane;
        if Pane::VIEWS.contains(&pane) {
            self.view = pane;
        }
    }

    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.requests.pause = Some(self.paused);
    }

    /// Restart the live simulation from the static equilibrium (a new generation: the worker
    /// takes it as a new job and drops the old one).
    pub fn reset(&mut self) {
        self.generation.sim += 1;
        self.live = None;
        self.requests.sim = true;
    }

    pub fn request_export(&mut self) {
        self.requests.export = true;
    }

    pub fn request_quit(&mut self) {
        self.quit = true;
        self.requests.quit = true;
    }

    /// Jump to the next optimal phase of the selected quantity in the current sweep, if any;
    /// says which of how many it is.
    pub fn next_optimal(&mut self) {
        let name = QUANTITY[self.quantity];
        let Some(sweep) = &self.sweep.result else {
            return self.refuse("no phase sweep yet at this Omega");
        };
        let v = &sweep.worth[crate::stage::Stage::at(self.quantity)];
        if v.no_effect || v.optimal.is_empty() {
            return self.info(format!(
                "{name}: the phase has no effect at this Omega: no optimal phase (v switches u1'/u3')"
            ));
        }
        let k = v
            .optimal
            .iter()
            .position(|o| o.phase > self.op.phase + 1e-9)
            .unwrap_or(0);
        let (next, count) = (v.optimal[k].phase, v.optimal.len());
        self.set_operating_point(OperatingPoint::new(self.op.omega, next));
        self.info(format!(
            "optimal phase {} of {count} for {name}: phi {next:.4}",
            k + 1
        ));
    }

    /// Switch the quantity `o` and the map follow between `u1'` and `u3'`.
    pub fn toggle_quantity(&mut self) {
        self.quantity = 1 - self.quantity;
        let stage = ["stage I", "stage II"][self.quantity];
        self.info(format!(
            "o and the map now follow {} ({stage})",
            QUANTITY[self.quantity]
        ));
    }

    /// Show fewer (`zoom_in`) or more stage-I cycles in the phasing diagram, within one system
    /// period.
    pub fn zoom_phasing(&mut self, zoom_in: bool) {
        let period = self.model.phasing.system_period_cycles().max(1);
        let now = self.phasing_cycles.min(period);
        self.phasing_cycles = if zoom_in {
            (now / 2).max(1)
        } else {
            (now * 2).min(period)
        };
    }

    /// Open the help at the page of the focused pane.
    pub fn open_help(&mut self) {
        self.help = true;
        self.help_page =
            super::panes::help::page_of(self.focus, self.branch_shown, self.stiffness_shown);
        self.help_scroll = 0;
    }

    /// Open the help at `page`.
    pub fn open_help_at(&mut self, page: super::panes::help::Page) {
        self.help = true;
        self.help_page = super::panes::help::index_of(page);
        self.help_scroll = 0;
    }

    pub fn set_window(&mut self, longer: bool) {
        let max = super::worker::sim::HISTORY_CYCLES;
        self.window_cycles = if longer {
            (self.window_cycles * 2).min(max)
        } else {
            (self.window_cycles / 2).max(2)
        };
    }

    /// A frame from the simulation worker; false if it belongs to an older generation.
    pub fn on_frame(&mut self, frame: LiveFrame) -> bool {
        if frame.generation != self.generation.sim {
            return false;
        }
        // once per record, not per drawn frame
        let same = match (&self.verdict_for, &frame.measured) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if !same {
            self.verdict = frame.measured.as_ref().map(|m| steady_verdict(&m.state));
            self.verdict_for = frame.measured.clone();
        }
        self.live = Some(frame);
        true
    }

    pub fn on_sweep(&mut self, msg: SweepMsg) -> bool {
        match msg {
            SweepMsg::Cell {
                generation,
                pass,
                points,
                cell,
            } => {
                if generation != self.generation.sweep {
                    return false;
                }
                if pass != self.sweep.pass || points != self.sweep.points {
                    self.sweep.pass = pass;
                    self.sweep.points = points;
                    self.sweep.partial.clear();
                }
                self.sweep.partial.push(cell);
            }
            SweepMsg::Done {
                generation,
                last,
                sweep,
                pass,
            } => {
                if generation != self.generation.sweep {
                    return false;
                }
                self.sweep.result = Some(sweep);
                self.sweep.partial.clear();
                self.sweep.pass = pass + 1;
                self.sweep.complete = last;
                if last {
                    self.sweep_took = self.sweep_started.map(|t| t.elapsed());
                }
                if last && !self.map.started {
                    self.requests.map = true;
                }
                if last && !self.branch.started {
                    self.requests.branch = true;
                }
            }
            SweepMsg::Failed { generation, error } => {
                if generation != self.generation.sweep {
                    return false;
                }
                self.sweep.error = Some(error);
                self.sweep.complete = true;
                if !self.map.started {
                    self.requests.map = true;
                }
                if !self.branch.started {
                    self.requests.branch = true;
                }
            }
        }
        true
    }

    pub fn on_map(&mut self, msg: MapMsg) -> bool {
        match msg {
            MapMsg::Cell { generation, cell } => {
                if generation != self.generation.map {
                    return false;
                }
                let unsteady = cell.verdict != crate::measure::Verdict::Periodic;
                self.map
                    .insert(cell.index, [cell.rms[0], cell.rms[1]], unsteady);
            }
            MapMsg::Done { generation } => {
                if generation != self.generation.map {
                    return false;
                }
                self.map.complete = true;
            }
            MapMsg::Failed { generation, error } => {
                if generation != self.generation.map {
                    return false;
                }
                self.map.error = Some(error);
                self.map.complete = true;
            }
        }
        true
    }

    pub fn on_branch(&mut self, msg: BranchMsg) -> bool {
        match msg {
            BranchMsg::Branch { generation, branch } => {
                if generation != self.generation.branch {
                    return false;
                }
                self.branch.branches.push(branch);
            }
            BranchMsg::Done { generation } => {
                if generation != self.generation.branch {
                    return false;
                }
                self.branch.complete = true;
            }
            BranchMsg::Failed { generation, error } => {
                if generation != self.generation.branch {
                    return false;
                }
                self.branch.error = Some(error);
                self.branch.complete = true;
            }
        }
        true
    }

    /// The branch job; marks the branch view as started.
    pub fn branch_job(&mut self, cancel: Cancel) -> BranchJob {
        self.branch.started = true;
        BranchJob {
            generation: self.generation.branch,
            model: self.model.clone(),
            phase: self.branch.phase,
            range: self.branch.range,
            settings: self.settings.clone(),
            switch: true,
            cancel,
        }
    }

    /// The live simulation job for the current state.
    pub fn sim_job(&self) -> SimJob {
        SimJob {
            generation: self.generation.sim,
            model: self.model.clone(),
            op: self.op,
            settings: self.settings.clone(),
        }
    }

    /// The phase-sweep job; starts the completion clock.
    pub fn sweep_job(&mut self, cancel: Cancel) -> SweepJob {
        self.sweep_started = Some(Instant::now());
        self.sweep_took = None;
        SweepJob {
            generation: self.generation.sweep,
            model: self.model.clone(),
            omega: self.op.omega,
            settings: self.settings.clone(),
            tolerance: SWEEP_TOLERANCE,
            passes: SWEEP_PASSES.to_vec(),
            cancel,
        }
    }

    /// The map job; marks the map as started.
    pub fn map_job(&mut self, cancel: Cancel) -> MapJob {
        self.map.started = true;
        MapJob {
            generation: self.generation.map,
            model: self.model.clone(),
            omegas: self.map.omegas.clone(),
            phases: self.map.phases.clone(),
            settings: self.settings.clone(),
            cancel,
        }
    }
}

/// Which side of the map's Omega range `omega` lies, if outside.
pub fn off_map(omega: f64) -> Option<&'static str> {
    let (lo, hi, _) = MAP_OMEGA;
    if omega < lo {
        Some("below")
    } else if omega > hi {
        Some("above")
    } else {
        None
    }
}

/// A typed number as short as it reads (`7.3`, not `7.300000`).
fn trim_number(x: f64) -> String {
    let t = format!("{x:.6}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    t.to_string()
}

//! The one update path: [`update`] applies an [`Action`] to the [`State`] and says in
//! [`Effects`] what the workers must be asked; the runtime builds the jobs from the state. It
//! never computes more than a frame's worth: models, steady states, sweeps, samples and files
//! are the workers' (cheap library checks of an edit are done here).

use std::ops::BitOrAssign;
use std::time::Instant;

use super::action::{Action, DesignAction};
use super::fields::{Field, Proposal, check_point};
use super::panes::help;
use super::panes::phasing::PhasingWaves;
use super::pin::Pinned;
use super::results::{BranchView, Exporting, MapView, PointView, SweepView, TorusView};
use super::stage::{self, sweep_curves};
use super::state::State;
use super::study::{Building, MapRange};
use super::view::{EditBox, Exit, HelpView, Pane};
use super::worker::Report;
use super::worker::model::ModelMsg;
use crate::OperatingPoint;
use crate::params::{ContactLaw, GearTrainParams};

/// Presets on keys 1, 2, 3.
pub const PRESET_KEYS: [&str; 3] = ["ratio1", "ratio2", "ratio3"];

/// What the runtime must ask of the workers after an update (jobs are built from the state).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Effects {
    pub model: bool,
    pub sim: bool,
    pub point: bool,
    pub sweep: bool,
    pub map: bool,
    pub branch: bool,
    /// The phase map of three or four stages (in the sweep's place).
    pub torus: bool,
    pub stiffness: bool,
    pub export: bool,
    /// Write a snapshot of the screen as last drawn (the runtime has it).
    pub snapshot: bool,
    /// Read the design search the design view lists.
    pub design: bool,
    pub pause: Option<bool>,
}

impl BitOrAssign for Effects {
    fn bitor_assign(&mut self, o: Self) {
        self.model |= o.model;
        self.sim |= o.sim;
        self.point |= o.point;
        self.sweep |= o.sweep;
        self.map |= o.map;
        self.branch |= o.branch;
        self.torus |= o.torus;
        self.stiffness |= o.stiffness;
        self.export |= o.export;
        self.snapshot |= o.snapshot;
        self.design |= o.design;
        self.pause = o.pause.or(self.pause);
    }
}

/// The jobs a fresh study starts: the live simulation, the steady state and the phase sweep
/// (the map and the branch wait for the sweep, which the user watches).
pub fn start(s: &mut State) -> Effects {
    let mut fx = restart_all(s);
    fx |= refresh(s);
    unsimulated(s, fx)
}

/// Apply `action`.
pub fn update(s: &mut State, action: Action) -> Effects {
    let mut fx = Effects::default();
    match action {
        Action::Up | Action::Down if on_phase_map(s) => {
            let dir = if matches!(action, Action::Up) { 1 } else { -1 };
            fx |= move_cursor(s, 1, dir);
        }
        Action::Nudge { dir, coarse } if on_phase_map(s) => {
            fx |= move_cursor(s, 0, dir * if coarse { 4 } else { 1 });
        }
        Action::Up | Action::Down => {
            let dir = if matches!(action, Action::Up) { -1 } else { 1 };
            if s.view.focus == Pane::Theory {
                scroll_theory(s, dir);
            } else {
                let n = s.rows().len() as i32;
                s.view.selected = (s.view.selected as i32 + dir).rem_euclid(n) as usize;
            }
        }
        Action::Nudge { dir, coarse } => {
            let field = s.field();
            match field.nudge(&s.study, dir, coarse) {
                Ok(p) => {
                    s.view.message = None;
                    fx |= accept(s, p, Some(field), None);
                }
                Err(e) => s.view.refuse(e),
            }
        }
        Action::StartEdit => {
            s.view.focus_pane(Pane::Params);
            s.view.edit = Some(EditBox::default());
            s.view.message = None;
        }
        Action::TypeChar(c) => {
            if let Some(edit) = s.view.edit.as_mut() {
                if std::mem::take(&mut edit.refused) {
                    edit.text.clear();
                }
                if edit.text.chars().count() < 32 {
                    edit.text.push(c);
                }
            }
        }
        Action::EraseChar => {
            if let Some(edit) = s.view.edit.as_mut() {
                edit.refused = false;
                edit.text.pop();
            }
        }
        Action::CommitEdit => fx |= commit_edit(s),
        Action::CancelEdit => {
            s.view.edit = None;
            s.view.message = None;
        }
        Action::StayInEdit => {
            let label = s.field().label();
            s.view
                .refuse(format!("still editing {label}: Enter applies, Esc cancels"));
        }
        Action::LoadPreset(i) => fx |= load_preset(s, i),
        Action::NextOptimal => fx |= next_optimal(s),
        Action::ToggleQuantity => {
            s.view.quantity = (s.view.quantity + 1) % s.stages().max(1);
            let j = s.view.quantity;
            s.view.info(format!(
                "o and the map now follow {} (stage {})",
                stage::quantity(j),
                stage::roman(j)
            ));
        }
        Action::ZoomPhasing(fewer) => {
            let period = s.study.model.phasing.system_period_cycles().max(1);
            let now = s.view.phasing_cycles.min(period);
            s.view.phasing_cycles = if fewer {
                (now / 2).max(1)
            } else {
                (now * 2).min(period)
            };
        }
        Action::TimeWindow(longer) => {
            let max = super::worker::sim::HISTORY_CYCLES;
            let w = s.view.window_cycles;
            s.view.window_cycles = if longer {
                (w * 2).min(max)
            } else {
                (w / 2).max(2)
            };
        }
        Action::ToggleBranch => {
            s.view.branch_shown = !s.view.branch_shown;
            s.view.focus_pane(Pane::Map);
        }
        Action::ToggleStiffness => s.view.toggle_phasing_view(0),
        Action::ToggleHarmonics => s.view.toggle_phasing_view(1),
        Action::ToggleGears => s.view.toggle_phasing_view(2),
        Action::ToggleLinear => fx |= toggle_linear(s),
        Action::PinA => pin(s),
        Action::ToggleDisplacement => s.view.show_displacement = !s.view.show_displacement,
        Action::CycleSteady => {
            // the library's order after the default auto: march, shoot, auto
            match Field::Steady.nudge(&s.study, 1, false) {
                Ok(p) => fx |= accept(s, p, Some(Field::Steady), None),
                Err(e) => s.view.refuse(e),
            }
        }
        Action::TogglePause => {
            s.view.paused = !s.view.paused;
            fx.pause = Some(s.view.paused);
        }
        Action::Restart => {
            s.results.generation.sim += 1;
            s.results.live = None;
            fx.sim = s.study.building.is_none();
        }
        Action::Export => fx |= export(s),
        Action::Snapshot => fx |= snapshot(s),
        Action::FocusNext | Action::FocusPrev => {
            let delta = if matches!(action, Action::FocusNext) {
                1
            } else {
                -1
            };
            let order = Pane::ORDER;
            let i = order.iter().position(|p| *p == s.view.focus).unwrap_or(0) as i32;
            let next = order[(i + delta).rem_euclid(order.len() as i32) as usize];
            s.view.focus_pane(next);
        }
        Action::Focus(pane) => s.view.focus_pane(pane),
        Action::OpenHelp => {
            let page = help::page_of(s.view.focus, &s.view);
            s.view.help = Some(HelpView { page, scroll: 0 });
        }
        Action::OpenWarnings => {
            let page = help::index_of(help::Page::Warnings);
            s.view.help = Some(HelpView { page, scroll: 0 });
        }
        Action::HelpPage(d) => {
            let n = help::pages().len() as i32;
            if let Some(h) = s.view.help.as_mut() {
                h.page = (h.page as i32 + d).rem_euclid(n) as usize;
                h.scroll = 0;
            }
        }
        Action::HelpScroll(d) => {
            let hidden = help::hidden_rows(s);
            if let Some(h) = s.view.help.as_mut() {
                h.scroll = (h.scroll as i32 + d).clamp(0, hidden as i32) as u16;
            }
        }
        Action::CloseHelp => s.view.help = None,
        Action::Quit => {
            if s.study.unsaved() {
                s.view.confirm_quit = true;
                s.view.info(quit_question(s));
            } else {
                s.view.exit = Some(Exit::Quit);
            }
        }
        Action::QuitNow => s.view.exit = Some(Exit::Quit),
        Action::KeepRunning => {
            s.view.confirm_quit = false;
            s.view.message = None;
        }
        Action::Dismiss => s.view.message = None,
        Action::PickPhase(fx_) => {
            let range = s.study.model.phasing.phase_range();
            s.view.focus_pane(Pane::Rms);
            let op = s.study.op.with_phase(fx_ * range);
            fx |= pick(s, op);
        }
        Action::PickMapPoint(fx_, fy) => {
            let MapRange { lo, hi, .. } = s.study.map_range;
            let omega = ((lo + fx_ * (hi - lo)) / 0.001).round() * 0.001;
            let range = s.study.model.phasing.phase_range();
            s.view.focus_pane(Pane::Map);
            let op = s.study.op.with_omega(omega).with_phase((1.0 - fy) * range);
            fx |= pick(s, op);
        }
        Action::Resize(w, h) => {
            s.view.size = (w, h);
            scroll_theory(s, 0);
        }
        Action::Signal(n) => s.view.exit = Some(Exit::Signal(n)),
        Action::Report(r) => fx |= receive(s, r),
        Action::Design(a) => fx |= design_action(s, a),
    }
    fx |= refresh(s);
    unsimulated(s, fx)
}

/// Whether the arrow keys move the phase map's cursor: the RMS pane is focused and shows the
/// phase map of three or four stages.
fn on_phase_map(s: &State) -> bool {
    s.view.focus == Pane::Rms && s.stages() >= 3 && s.view.edit.is_none()
}

/// Move the operating point's phase of shaft `axis + 1` by `steps` nodes of the phase map's
/// grid (the cursor stays on nodes); the phases are then reduced to the fundamental box as
/// any typed phase is.
fn move_cursor(s: &mut State, axis: usize, steps: i32) -> Effects {
    let points = super::worker::torus::points_for(s.stages()) as f64;
    let side = super::fields::phase_side(&s.study, axis);
    let mut phases = s.study.op.phases.as_slice().to_vec();
    let Some(phi) = phases.get_mut(axis) else {
        return Effects::default();
    };
    // on the node nearest the phase, then `steps` nodes on
    let node = (*phi / side * points).round() + steps as f64;
    *phi = node * side / points;
    match crate::solve::Phases::from_slice(&phases) {
        Ok(p) => pick(s, OperatingPoint::with_phases(s.study.op.omega, p)),
        Err(e) => {
            s.view.refuse(super::text::error_text(&e));
            Effects::default()
        }
    }
}

/// A train the engines do not simulate yet (`solve::require_simulated`) runs no job: the live
/// run, the steady state, the sweep or phase map, the map and the branch each say why, in the
/// library's words, where their results would be.
fn unsimulated(s: &mut State, fx: Effects) -> Effects {
    let jobs = fx.sim || fx.point || fx.sweep || fx.torus || fx.map || fx.branch;
    if !jobs || s.study.building.is_some() {
        return fx;
    }
    let Err(e) = crate::tui::study::require_simulated(&s.study.model) else {
        return fx;
    };
    let text = super::text::error_text(&e);
    let r = &mut s.results;
    if fx.sim {
        r.live = Some(super::worker::sim::LiveFrame::refused(
            r.generation.sim,
            text.clone(),
        ));
    }
    if fx.point {
        r.point = PointView::Failed(text.clone());
    }
    // the map and the branch wait for the sweep (or the phase map): refused with it
    if fx.sweep || fx.torus || fx.map || fx.branch {
        r.sweep.error = Some(text.clone());
        r.sweep.complete = true;
        if r.torus.map.is_none() {
            r.torus.error = Some(text.clone());
        }
        r.map.error = Some(text.clone());
        r.map.started = true;
        r.map.complete = true;
        r.branch.error = Some(text);
        r.branch.started = true;
        r.branch.complete = true;
        r.branch.locate(s.study.op.omega, None);
    }
    Effects {
        sim: false,
        point: false,
        sweep: false,
        torus: false,
        map: false,
        branch: false,
        ..fx
    }
}

/// The question `q` asks when the gear set was edited and not exported.
pub fn quit_question(s: &State) -> String {
    let teeth: Vec<String> = s.study.params.teeth.gears().map(u32::to_string).collect();
    format!(
        "quit? gear set {} was edited and not exported: q quits, e exports it, any other key \
         stays",
        teeth.join("/")
    )
}

/// Scroll the theory pane by `delta` lines, within what its area cannot show.
fn scroll_theory(s: &mut State, delta: i32) {
    let max = super::panes::theory::hidden_rows(s) as i32;
    s.view.theory_scroll = (s.view.theory_scroll as i32 + delta).clamp(0, max.max(0)) as u16;
}

/// A click picked an operating point: checked by the library's rule like a typed one.
pub(super) fn pick(s: &mut State, op: OperatingPoint) -> Effects {
    match check_point(&s.study, op) {
        Ok(op) => accept(s, Proposal::Point(op), None, None),
        Err(e) => {
            s.view.refuse(e);
            Effects::default()
        }
    }
}

fn commit_edit(s: &mut State) -> Effects {
    let Some(edit) = s.view.edit.clone() else {
        return Effects::default();
    };
    let field = s.field();
    match field.parse(&s.study, &edit.text) {
        Ok(p) => {
            s.view.edit = None;
            s.view.message = None;
            accept(s, p, Some(field), Some(edit.text))
        }
        Err(e) => {
            refuse_in_box(s, field, &edit.text, &e);
            Effects::default()
        }
    }
}

/// Keep `text` in the edit box of `field` (selected), refused with `error`: a typed character
/// replaces it, Backspace fixes it, Esc cancels.
fn refuse_in_box(s: &mut State, field: Field, text: &str, error: &str) {
    if let Some(i) = s.rows().iter().position(|f| *f == field) {
        s.view.selected = i;
    }
    s.view.focus_pane(Pane::Params);
    s.view.edit = Some(EditBox {
        text: text.to_string(),
        refused: true,
    });
    s.view.refuse(format!(
        "{error} (still editing {}: type a new value, Esc cancels)",
        field.label()
    ));
}

/// Take an accepted edit of `field` (typed as `typed`).
fn accept(s: &mut State, p: Proposal, field: Option<Field>, typed: Option<String>) -> Effects {
    match p {
        Proposal::Params(params) => {
            let building = Building {
                id: 0,
                field,
                typed,
                note: None,
                phase: None,
            };
            rebuild(s, *params, building)
        }
        Proposal::Point(op) => {
            let note = operating_note(s, op);
            let fx = set_point(s, op);
            if let Some(note) = note {
                s.view.info(note);
            }
            fx
        }
        Proposal::MapRange(r) => {
            s.study.map_range = r;
            let mut fx = reset_map(s);
            fx |= reset_branch(s, false);
            let how = if r.follows {
                "follows Omega"
            } else {
                "fixed; type auto to follow Omega"
            };
            s.view.info(format!(
                "map over Omega {}-{} ({how})",
                super::fields::short(r.lo),
                super::fields::short(r.hi)
            ));
            fx
        }
        Proposal::Settings(settings) => {
            s.study.settings = settings;
            let r = &mut s.results;
            r.generation.sweep += 1;
            r.generation.point += 1;
            r.sweep = SweepView::default();
            r.point = PointView::Settling;
            let mut fx = reset_map(s);
            fx.point = true;
            fx |= start_sweep(s);
            s.view.info(format!(
                "steady states of status, sweep and map: {}",
                s.study.settings.steady
            ));
            only_if_built(s, fx)
        }
    }
}

/// Pin the operating point's steady state, record and sweep as A, or unpin them.
fn pin(s: &mut State) {
    if s.pinned.take().is_some() {
        s.view.info("A unpinned");
        return;
    }
    let super::results::PointView::Settled(settled) = &s.results.point else {
        s.view
            .refuse("a pins the steady state here once the status bar gives its verdict");
        return;
    };
    let pinned = Pinned {
        op: s.study.op,
        contact: s.study.model.params.contact,
        settled: settled.clone(),
        measured: s.results.live.as_ref().and_then(|l| l.measured.clone()),
        sweep: s.results.sweep.result.clone(),
    };
    s.view.info(format!(
        "{} pinned; move to B (a again unpins)",
        pinned.label()
    ));
    s.pinned = Some(pinned);
}

/// Switch the contact law between backlash and linear: a new model (on the worker).
fn toggle_linear(s: &mut State) -> Effects {
    let mut params = s.study.params.clone();
    let (law, note) = match params.contact {
        ContactLaw::Backlash => (
            ContactLaw::Linear,
            "linear model: teeth always in contact, no backlash (n again: backlash)",
        ),
        ContactLaw::Linear => (ContactLaw::Backlash, "backlash model (the paper's)"),
    };
    params.contact = law;
    let building = Building {
        id: 0,
        field: None,
        typed: None,
        note: Some(note.into()),
        phase: None,
    };
    rebuild(s, params, building)
}

/// Jobs wait while a model is being built: they start when it arrives.
fn only_if_built(s: &State, fx: Effects) -> Effects {
    if s.study.building.is_some() {
        Effects {
            model: fx.model,
            export: fx.export,
            snapshot: fx.snapshot,
            pause: fx.pause,
            ..Effects::default()
        }
    } else {
        fx
    }
}

/// Ask the model worker for `params`; every result of the old gear set goes at once (the
/// panes say they wait for the model).
pub(super) fn rebuild(s: &mut State, params: GearTrainParams, building: Building) -> Effects {
    if params == s.study.params && s.study.building.is_none() {
        if let Some(note) = building.note {
            s.view.info(note);
        }
        return Effects::default();
    }
    s.study.build(params, building);
    clear_results(s);
    Effects {
        model: true,
        ..Effects::default()
    }
}

/// New generations for every worker and empty results.
fn clear_results(s: &mut State) {
    let g = &mut s.results.generation;
    g.sim += 1;
    g.point += 1;
    g.sweep += 1;
    g.map += 1;
    g.branch += 1;
    g.torus += 1;
    let r = &mut s.results;
    r.live = None;
    r.point = PointView::Settling;
    r.sweep = SweepView::default();
    r.torus = TorusView::default();
    r.map = MapView::default();
    r.branch = BranchView::default();
    r.stiffness = None;
    r.stiffness_asked = None;
}

/// Every job again for the study's model (a new model, or the old one after a refused one).
fn restart_all(s: &mut State) -> Effects {
    clear_results(s);
    let mut fx = reset_map(s);
    fx |= reset_branch(s, true);
    fx.sim = true;
    fx.point = true;
    fx |= start_sweep(s);
    only_if_built(s, fx)
}

/// A new phase sweep at the current Omega (its clock starts now); for three or four stages
/// the phase map over the torus in its place; a single pair has no phase: the map and the
/// branch need not wait.
fn start_sweep(s: &mut State) -> Effects {
    match s.stages() {
        1 => {
            s.results.sweep.complete = true;
            sweep_finished(s)
        }
        2 => {
            s.results.sweep.started = Some(Instant::now());
            Effects {
                sweep: true,
                ..Effects::default()
            }
        }
        _ => {
            s.results.generation.torus += 1;
            s.results.torus = TorusView {
                started: Some(Instant::now()),
                ..TorusView::default()
            };
            Effects {
                torus: true,
                ..Effects::default()
            }
        }
    }
}

/// A new generation of the map over the study's range; it starts now if the phase sweep is
/// done, else when it is (the sweep has priority).
fn reset_map(s: &mut State) -> Effects {
    s.results.generation.map += 1;
    s.results.map = MapView::new(
        s.study.map_range.omegas(),
        s.study.map_phases(),
        s.study.model.phasing.phase_range(),
    );
    let go = s.results.sweep.complete;
    s.results.map.started = go;
    only_if_built(
        s,
        Effects {
            map: go,
            ..Effects::default()
        },
    )
}

/// A new generation of the branch view for the current phase and Omega range (when `always`,
/// or when the phase changed or the branch's range does not hold Omega); it starts if the
/// phase sweep is done.
fn reset_branch(s: &mut State, always: bool) -> Effects {
    let range = s.study.branch_range();
    let b = &s.results.branch;
    let [lo, hi] = [b.range[0].min(b.range[1]), b.range[0].max(b.range[1])];
    let covered = (lo..=hi).contains(&s.study.op.omega);
    if !always && b.phase == s.study.op.phase() && covered {
        return Effects::default();
    }
    s.results.generation.branch += 1;
    s.results.branch = BranchView {
        range,
        phase: s.study.op.phase(),
        ..BranchView::default()
    };
    let go = s.results.sweep.complete;
    s.results.branch.started = go;
    only_if_built(
        s,
        Effects {
            branch: go,
            ..Effects::default()
        },
    )
}

/// What a user should be told about a new operating point before it is applied: a phase
/// reduced to its canonical range, an Omega off a fixed map.
fn operating_note(s: &State, op: OperatingPoint) -> Option<String> {
    if s.stages() >= 3 {
        let canonical = op.canonical(&s.study.model);
        let moved = (canonical.phases.as_slice().iter())
            .zip(op.phases.as_slice())
            .any(|(a, b)| (a - b).abs() > 1e-12);
        if moved {
            let list = |p: &[f64]| {
                let t: Vec<String> = p.iter().map(|x| format!("{x:.4}")).collect();
                t.join(", ")
            };
            return Some(format!(
                "phases ({}) are the same system as ({}) in the phase torus's fundamental box",
                list(op.phases.as_slice()),
                list(canonical.phases.as_slice())
            ));
        }
    }
    let ph = &s.study.model.phasing;
    let range = ph.phase_range();
    let canonical = ph.canonical(op.phase());
    if s.stages() == 2 && (canonical - op.phase()).abs() > 1e-12 * range.max(1.0) {
        return Some(format!(
            "phi {} is the same system as {canonical:.4}: phases repeat every g/z2 = {range:.4}",
            trim_number(op.phase())
        ));
    }
    let r = s.study.map_range;
    r.side(op.omega).filter(|_| !r.follows).map(|side| {
        format!(
            "Omega {} is {side} the map's range {}-{}: no marker on the map",
            trim_number(op.omega),
            super::fields::short(r.lo),
            super::fields::short(r.hi)
        )
    })
}

/// A new operating point: the live simulation and the steady state restart; a new Omega also
/// restarts the phase sweep, moves a map that follows it and the branch view if it left
/// their ranges; a new phase moves the branch view.
fn set_point(s: &mut State, op: OperatingPoint) -> Effects {
    let before = s.study.op;
    s.study.set_point(op);
    let op = s.study.op;
    if op == before {
        return Effects::default();
    }
    let mut fx = Effects::default();
    if op.omega != before.omega {
        s.results.generation.sweep += 1;
        s.results.sweep = SweepView::default();
        fx |= start_sweep(s);
        let moved = s.study.map_range.following(op.omega);
        if moved != s.study.map_range {
            s.study.map_range = moved;
            fx |= reset_map(s);
            s.view.info(format!(
                "the map moved to Omega {}-{} to follow the operating point",
                super::fields::short(moved.lo),
                super::fields::short(moved.hi)
            ));
        }
    }
    fx |= reset_branch(s, false);
    let g = &mut s.results.generation;
    g.sim += 1;
    g.point += 1;
    s.results.live = None;
    s.results.point = PointView::Settling;
    fx.sim = true;
    fx.point = true;
    let rms = s.results.settled_rms();
    s.results.branch.locate(op.omega, rms);
    only_if_built(s, fx)
}

fn load_preset(s: &mut State, i: usize) -> Effects {
    let name = PRESET_KEYS[i.min(PRESET_KEYS.len() - 1)];
    match GearTrainParams::preset(name) {
        Ok(p) => {
            let building = Building {
                id: 0,
                field: None,
                typed: None,
                note: Some(format!("preset {name} loaded")),
                phase: None,
            };
            s.view.info(format!("loading preset {name}..."));
            rebuild(s, p, building)
        }
        Err(e) => {
            s.view.refuse(super::text::error_text(&e));
            Effects::default()
        }
    }
}

/// Jump to the next optimal phase of the selected quantity in the current sweep, if any;
/// says which of how many it is.
fn next_optimal(s: &mut State) -> Effects {
    let j = s.view.quantity;
    let name = stage::quantity(j);
    let Some(sweep) = s.results.sweep.result.clone() else {
        s.view.refuse("no phase sweep yet at this Omega");
        return Effects::default();
    };
    let curves = sweep_curves(&sweep);
    let Some(v) = curves.get(j).map(|c| c.worth) else {
        return Effects::default();
    };
    if v.no_effect || v.optimal.is_empty() {
        s.view.info(format!(
            "{name}: the phase has no effect at this Omega: no optimal phase (v switches the \
             quantity)"
        ));
        return Effects::default();
    }
    let k = v
        .optimal
        .iter()
        .position(|o| o.phase > s.study.op.phase() + 1e-9)
        .unwrap_or(0);
    let (next, count) = (v.optimal[k].phase, v.optimal.len());
    let fx = pick(s, s.study.op.with_phase(next));
    s.view.info(format!(
        "optimal phase {} of {count} for {name}: phi {next:.4}",
        k + 1
    ));
    fx
}

fn export(s: &mut State) -> Effects {
    s.view.confirm_quit = false;
    if let Some(e) = s.results.exporting {
        s.view.refuse(format!(
            "an export is still being written (started {:.0} s ago): wait for its message",
            e.started.elapsed().as_secs_f64()
        ));
        return Effects::default();
    }
    s.results.exporting = Some(Exporting {
        started: Instant::now(),
    });
    s.view.info("exporting to CSV...");
    Effects {
        export: true,
        ..Effects::default()
    }
}

/// The snapshot key: the screen as last drawn and the focused pane's data go to the snapshot
/// worker, one snapshot at a time.
fn snapshot(s: &mut State) -> Effects {
    if let Some(e) = s.results.snapshotting {
        s.view.refuse(format!(
            "a snapshot is still being written (started {:.0} s ago): wait for its message",
            e.started.elapsed().as_secs_f64()
        ));
        return Effects::default();
    }
    s.results.snapshotting = Some(Exporting {
        started: Instant::now(),
    });
    s.view
        .info("writing the snapshot: the screen as SVG, the focused pane as PNG...");
    Effects {
        snapshot: true,
        ..Effects::default()
    }
}

/// A worker's report.
fn receive(s: &mut State, report: Report) -> Effects {
    use super::worker::branch::BranchMsg;
    use super::worker::map::MapMsg;
    use super::worker::sweep::SweepMsg;
    let g = s.results.generation;
    let mut fx = Effects::default();
    match report {
        Report::Model(m) => fx |= model_arrived(s, m),
        Report::Frame(f) if f.generation == g.sim => s.results.live = Some(f),
        Report::Point(m) if m.generation == g.point => {
            s.results.point = match m.result {
                Ok(settled) => PointView::Settled(settled),
                Err(e) => PointView::Failed(e),
            };
            let rms = s.results.settled_rms();
            s.results.branch.locate(s.study.op.omega, rms);
        }
        Report::Sweep(SweepMsg::Cell {
            generation,
            pass,
            points,
            cell,
        }) if generation == g.sweep => s.results.sweep.add_cell(pass, points, cell),
        Report::Sweep(SweepMsg::Done {
            generation,
            last,
            sweep,
            pass,
        }) if generation == g.sweep => {
            s.results.sweep.finish_pass(pass, last, sweep);
            if last {
                fx |= sweep_finished(s);
            }
        }
        Report::Sweep(SweepMsg::Failed { generation, error }) if generation == g.sweep => {
            s.results.sweep.error = Some(error);
            s.results.sweep.complete = true;
            fx |= sweep_finished(s);
        }
        Report::Torus(m) => fx |= torus_report(s, m),
        Report::Map(MapMsg::Cell { generation, cell }) if generation == g.map => {
            s.results.map.insert(&cell);
            s.results.rescale_branch();
        }
        Report::Map(MapMsg::Coexisting { generation, cells }) if generation == g.map => {
            s.results.map.coexisting = cells
        }
        Report::Map(MapMsg::Done { generation }) if generation == g.map => {
            s.results.map.complete = true
        }
        Report::Map(MapMsg::Failed { generation, error }) if generation == g.map => {
            s.results.map.error = Some(error);
            s.results.map.complete = true;
        }
        Report::Branch(BranchMsg::Branch { generation, branch }) if generation == g.branch => {
            s.results.branch.branches.push(branch);
            s.results.rescale_branch();
        }
        Report::Branch(BranchMsg::Done { generation }) if generation == g.branch => {
            s.results.branch.complete = true;
            let rms = s.results.settled_rms();
            s.results.branch.locate(s.study.op.omega, rms);
        }
        Report::Branch(BranchMsg::Failed { generation, error }) if generation == g.branch => {
            s.results.branch.error = Some(error);
            s.results.branch.complete = true;
            s.results.branch.locate(s.study.op.omega, None);
        }
        Report::Stiffness(m) if s.results.stiffness_asked.as_ref() == Some(&m.0.key) => {
            s.results.stiffness = Some(m.0);
        }
        Report::Design(m) => super::design::loaded(s, m.generation, m.result),
        Report::Export(m) => {
            s.results.exporting = None;
            match m.result {
                Ok(text) => {
                    s.study.saved = m.job.params.clone();
                    s.view.info(text);
                }
                // what was missing, or why a file could not be written
                Err(e) => s.view.refuse(e),
            }
        }
        Report::Snapshot(m) => {
            s.results.snapshotting = None;
            match m.result {
                Ok(text) => s.view.info(text),
                Err(e) => s.view.refuse(format!("snapshot failed: {e}")),
            }
        }
        // a report of an older generation: its inputs have changed since
        _ => {}
    }
    fx
}

/// The phase-map worker's report (of the current generation): its progress, its map or its
/// refusal; once done the map and the branch start if they wait.
fn torus_report(s: &mut State, m: super::worker::torus::TorusMsg) -> Effects {
    use super::worker::torus::TorusMsg;
    let current = s.results.generation.torus;
    let t = &mut s.results.torus;
    match m {
        TorusMsg::Progress {
            generation,
            done,
            total,
        } if generation == current => {
            t.done = t.done.max(done);
            t.total = total;
            Effects::default()
        }
        TorusMsg::Done { generation, map } if generation == current => {
            t.done = map.phases.len();
            t.total = map.phases.len();
            t.map = Some(map);
            t.error = None;
            t.took = t.started.map(|i| i.elapsed());
            sweep_finished(s)
        }
        TorusMsg::Failed { generation, error } if generation == current => {
            t.error = Some(error);
            sweep_finished(s)
        }
        _ => Effects::default(),
    }
}

/// A key of the design view.
fn design_action(s: &mut State, a: DesignAction) -> Effects {
    use super::design;
    match a {
        DesignAction::Open => design::open(s),
        DesignAction::Close => design::close(s),
        DesignAction::Select(d) => design::select(s, d),
        DesignAction::OpenSet => return design::open_set(s),
    }
    Effects::default()
}

/// The phase sweep is complete (or failed): the map and the branch start if they wait.
fn sweep_finished(s: &mut State) -> Effects {
    let mut fx = Effects::default();
    if !s.results.map.started {
        s.results.map.started = true;
        fx.map = true;
    }
    if !s.results.branch.started {
        s.results.branch.started = true;
        fx.branch = true;
    }
    fx
}

/// The model worker's answer: the newest request's model is taken and everything restarts;
/// a refusal goes back to the row that asked, the last model staying.
fn model_arrived(s: &mut State, m: ModelMsg) -> Effects {
    let Some(building) = s.study.building.clone().filter(|b| b.id == m.id) else {
        return Effects::default(); // an older request: a newer one is being built
    };
    match m.result {
        Ok(built) => {
            if let Some(phase) = building.phase {
                s.study.op = s.study.op.with_phase(phase);
            }
            s.study.adopt(built);
            s.view.quantity = s.view.quantity.min(s.stages().saturating_sub(1));
            match building.note {
                Some(note) => s.view.info(note),
                None => {
                    if s.view.message.as_ref().is_some_and(|m| !m.error) {
                        s.view.message = None;
                    }
                }
            }
            restart_all(s)
        }
        Err(e) => {
            s.study.revert();
            match (building.field, &building.typed) {
                (Some(field), Some(text)) => refuse_in_box(s, field, text, &e),
                (Some(field), None) => s.view.refuse(format!("{}: {e}", field.label())),
                (None, _) => s.view.refuse(e),
            }
            restart_all(s)
        }
    }
}

/// Derived views whose inputs changed: the phasing diagram's waves are sampled (a few
/// thousand look-ups), the stiffness view's samples are asked of their worker.
fn refresh(s: &mut State) -> Effects {
    let study = &s.study;
    let span = s.view.phasing_cycles as f64;
    let fresh = s
        .results
        .phasing
        .as_ref()
        .is_some_and(|w| w.is_for(&study.model, study.op.phases.as_slice(), span));
    if !fresh {
        let waves = PhasingWaves::new(&study.model, study.op.phases.as_slice(), span);
        s.results.phasing = Some(std::sync::Arc::new(waves));
    }
    let wanted = s.stiffness_wanted();
    let have = s.results.stiffness.as_ref().map(|m| &m.key);
    let mut fx = Effects::default();
    if let Some(key) = wanted
        && have != Some(&key)
        && s.results.stiffness_asked.as_ref() != Some(&key)
    {
        s.results.stiffness_asked = Some(key);
        fx.stiffness = true;
    }
    fx
}

/// A typed number as short as it reads (`7.3`, not `7.300000`).
fn trim_number(x: f64) -> String {
    let t = format!("{x:.6}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    t.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effects_combine_by_or() {
        let mut a = Effects {
            sim: true,
            ..Effects::default()
        };
        a |= Effects {
            map: true,
            pause: Some(true),
            ..Effects::default()
        };
        assert!(a.sim && a.map && a.pause == Some(true) && !a.sweep);
    }

    #[test]
    fn a_following_map_range_moves_to_hold_omega() {
        let r = MapRange::default();
        assert_eq!(r.following(0.8), r);
        let moved = r.following(0.137);
        assert!(moved.contains(0.137), "{moved:?}");
        assert!(((moved.hi / moved.lo) - r.hi / r.lo).abs() < 0.05);
        let fixed = MapRange {
            follows: false,
            ..r
        };
        assert_eq!(fixed.following(0.137), fixed);
    }
}

//! Driving the dashboard's state in TestBackend tests as the runtime does: terminal events go
//! through the keymap into `update`, worker reports are fed in, the screen is drawn from the
//! state (shared by the dashboard tests). Models of edited gear sets are built here with
//! the model worker's own function (`Built::new`) and delivered as its message.

#![allow(dead_code)]

use gearphase::measure::PhaseWorth;
use gearphase::params::GearTrainParams;
use gearphase::solve::Phases;
use gearphase::stage::PerStage;
use gearphase::sweep::PhaseSweep;
use gearphase::tui::action::Action;
use gearphase::tui::fields::Field;
use gearphase::tui::keymap::{key_action, mouse_action};
use gearphase::tui::results::SWEEP_TOLERANCE;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::ui::HitAreas;
use gearphase::tui::update::{Effects, start, update};
use gearphase::tui::worker::Report;
use gearphase::tui::worker::model::{Built, ModelMsg};
use gearphase::tui::worker::sweep::SweepMsg;
use gearphase::tui::{State, ui};
use gearphase::{OperatingPoint, SolveSettings};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use std::sync::Arc;

/// Short windows so the workers measure quickly.
pub fn quick() -> SolveSettings {
    SolveSettings {
        transient_cycles: 40,
        record_cycles: 8,
        samples_per_cycle: 64,
        steps_per_cycle: 128,
        ..SolveSettings::default()
    }
}

/// A preset's dashboard at Omega 0.81 in colour mode `mode`, its start's effects taken.
pub fn app_in(preset: &str, mode: ColorMode) -> Dash {
    let mut a = Dash::preset(preset, 0.81, quick());
    a.s.view.theme = Theme::new(mode);
    a.take_effects();
    a
}

/// The phases of a sweep of `n` points over the dashboard's phasing range.
pub fn sweep_phases(a: &Dash, n: usize) -> Vec<f64> {
    let range = a.s.study.model.phasing.phase_range();
    (0..n).map(|i| range * i as f64 / n as f64).collect()
}

/// `2 pi i / n`: the angle of point `i` of `n` round the phasing range.
pub fn turn(i: usize, n: usize) -> f64 {
    std::f64::consts::TAU * i as f64 / n as f64
}

/// A finished phase sweep over the phasing range with the curves `u1` and `u3` (values of a
/// known shape, not a simulation's), delivered as the sweep worker's last pass with the
/// library's worth of each curve.
pub fn finish_sweep(a: &mut Dash, u1: Vec<f64>, u3: Vec<f64>) -> PhaseSweep {
    let n = u1.len();
    let range = a.s.study.model.phasing.phase_range();
    let phase = sweep_phases(a, n);
    let rms = PerStage::from([u1, u3]);
    let sweep = PhaseSweep {
        omega: a.s.study.op.omega,
        phase_range: range,
        worth: rms.map(|curve| PhaseWorth::of_curve(&phase, curve, range, SWEEP_TOLERANCE)),
        phase,
        rms,
        periodic: vec![true; n],
        cells: Vec::new(),
        responses: Default::default(),
    };
    let generation = a.s.results.generation.sweep;
    a.report(Report::Sweep(SweepMsg::Done {
        generation,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep.clone()),
    }));
    sweep
}

/// A dashboard without a terminal: its state, the effects asked for since they were last
/// taken, and where the last frame drew things.
pub struct Dash {
    pub s: State,
    pub fx: Effects,
    pub hits: HitAreas,
}

impl Dash {
    /// The dashboard on `params` at `op` with `settings`, without colour, at 120x40.
    pub fn with(params: GearTrainParams, op: OperatingPoint, settings: SolveSettings) -> Dash {
        let built = Built::new(&params).expect("a valid gear set");
        let mut s = State::new(built, op, settings).expect("a valid start");
        s.view.theme = Theme::new(ColorMode::Mono);
        let mut d = Dash {
            s,
            fx: Effects::default(),
            hits: HitAreas::default(),
        };
        d.act(Action::Resize(120, 40));
        d.fx = start(&mut d.s);
        d
    }

    /// A shipped preset at Omega `omega`, every shaft's phase 0, with `settings`.
    pub fn preset(name: &str, omega: f64, settings: SolveSettings) -> Dash {
        let params = GearTrainParams::preset(name).unwrap();
        let phases = Phases::splat(params.stages() - 1, 0.0);
        Dash::with(params, OperatingPoint::with_phases(omega, phases), settings)
    }

    pub fn act(&mut self, a: Action) -> Effects {
        let fx = update(&mut self.s, a);
        self.fx |= fx;
        fx
    }

    /// A worker's report.
    pub fn report(&mut self, r: Report) -> Effects {
        self.act(Action::Report(r))
    }

    /// The effects asked for since the last call.
    pub fn take_effects(&mut self) -> Effects {
        std::mem::take(&mut self.fx)
    }

    pub fn key(&mut self, code: KeyCode, modifiers: KeyModifiers) {
        if let Some(a) = key_action(self.s.mode(), &KeyEvent::new(code, modifiers)) {
            self.act(a);
        }
    }

    pub fn press(&mut self, code: KeyCode) {
        self.key(code, KeyModifiers::NONE);
    }

    pub fn press_shift(&mut self, code: KeyCode) {
        self.key(code, KeyModifiers::SHIFT);
    }

    pub fn type_text(&mut self, text: &str) {
        for c in text.chars() {
            self.press(KeyCode::Char(c));
        }
    }

    /// Enter, the text, Enter; then the model of a gear set it edited, built.
    pub fn type_value(&mut self, text: &str) {
        self.press(KeyCode::Enter);
        self.type_text(text);
        self.press(KeyCode::Enter);
        self.build_model();
    }

    pub fn mouse(&mut self, kind: MouseEventKind, x: u16, y: u16) {
        let m = MouseEvent {
            kind,
            column: x,
            row: y,
            modifiers: KeyModifiers::NONE,
        };
        if let Some(a) = mouse_action(self.s.mode(), &self.hits, &m) {
            self.act(a);
        }
    }

    pub fn click(&mut self, x: u16, y: u16) {
        self.mouse(MouseEventKind::Down(MouseButton::Left), x, y);
    }

    /// Select the parameter row with this label.
    pub fn select(&mut self, label: &str) {
        for _ in 0..self.s.rows().len() {
            if self.s.field().label() == label {
                return;
            }
            self.press(KeyCode::Down);
        }
        panic!("no parameter {label}");
    }

    pub fn field(&self) -> Field {
        self.s.field()
    }

    /// The model the model worker would build for the gear set being built, delivered as its
    /// message (nothing when none is being built).
    pub fn build_model(&mut self) {
        let Some(job) = self.s.model_job() else {
            return;
        };
        let result = Built::new(&job.params).map_err(|e| e.to_string());
        self.report(Report::Model(ModelMsg { id: job.id, result }));
    }

    /// Press a key, then build the model it asked for.
    pub fn press_built(&mut self, code: KeyCode) {
        self.press(code);
        self.build_model();
    }

    /// The message line's text, or "".
    pub fn message(&self) -> String {
        self.s
            .view
            .message
            .as_ref()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    /// The screen drawn at `w` x `h` (the state's size) on a `TestBackend`, as a buffer.
    pub fn buffer(&mut self, w: u16, h: u16) -> Buffer {
        if self.s.view.size != (w, h) {
            self.act(Action::Resize(w, h));
        }
        let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
        let mut hits = HitAreas::default();
        term.draw(|f| hits = ui::draw(f, &self.s)).unwrap();
        self.hits = hits;
        term.backend().buffer().clone()
    }

    /// The whole screen drawn at `w` x `h` (the state's size), one line per row.
    pub fn screen(&mut self, w: u16, h: u16) -> String {
        let buf = self.buffer(w, h);
        (0..h)
            .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>())
            .collect::<Vec<_>>()
            .join("\n")
    }
}

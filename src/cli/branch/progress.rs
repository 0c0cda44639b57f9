//! Progress of a long step on stderr (a branch, the marching sweeps of its plot): a bar that
//! appears once the step has run for a second, on a terminal only.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use gearphase::orbit::continuation::{Parameter, Progress};
use gearphase::units::Units;

use crate::cli::sig;

/// A step shorter than this shows no bar.
const QUIET_FOR: Duration = Duration::from_secs(1);
/// Positions of a bar over a range.
const LENGTH: u64 = 1000;

/// One step's bar, hidden until [`QUIET_FOR`] has passed (and always when stderr is not a
/// terminal).
pub struct Stage {
    bar: ProgressBar,
    started: Instant,
    shown: bool,
    terminal: bool,
}

impl Stage {
    pub fn new(label: &str, length: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(length), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("{prefix} {bar:30} {msg} [{elapsed}]") {
            bar.set_style(style);
        }
        bar.set_prefix(label.to_string());
        Stage {
            bar,
            started: Instant::now(),
            shown: false,
            terminal: std::io::stderr().is_terminal(),
        }
    }

    pub fn set(&mut self, position: u64, message: String) {
        if !self.shown && self.terminal && self.started.elapsed() >= QUIET_FOR {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(position);
        self.bar.set_message(message);
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// A branch's bar: how far it has come towards the far end of its range, where it is now,
/// and its points.
pub struct BranchBar {
    stage: Stage,
    parameter: Parameter,
    range: [f64; 2],
    units: Units,
    furthest: f64,
}

impl BranchBar {
    pub fn new(label: &str, parameter: Parameter, range: [f64; 2], units: Units) -> Self {
        BranchBar {
            stage: Stage::new(label, LENGTH),
            parameter,
            range,
            units,
            furthest: 0.0,
        }
    }

    pub fn watch(&mut self, p: &Progress) {
        let [a, b] = self.range;
        let fraction = ((p.parameter - a) / (b - a)).clamp(0.0, 1.0);
        self.furthest = self.furthest.max(fraction);
        let at = match self.parameter {
            Parameter::Omega => format!(
                "Omega {} ({} rpm)",
                sig(p.parameter),
                sig(self.units.input_rpm(p.parameter))
            ),
            Parameter::Phase => format!("phi {}", sig(p.parameter)),
        };
        let position = (self.furthest * LENGTH as f64) as u64;
        self.stage
            .set(position, format!("{at}, {} points", p.points));
    }
}

//! The view state: what is shown and how (selection, focus, the edit box, help, zoom, the
//! message line, the terminal's size and colours). It never changes a result.

use super::theme::{ColorMode, Theme};

/// Stage-I cycles the phasing diagram shows at first (all of a shorter system period).
pub const PHASING_CYCLES: u32 = 4;
/// Stage-I cycles the time response shows at first.
pub const WINDOW_CYCLES: u32 = 8;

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

/// The edit box on the selected row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EditBox {
    pub text: String,
    /// The typed text was refused: the next character typed replaces it.
    pub refused: bool,
}

/// The help overlay: the page shown (an index into
/// [`pages`](super::panes::help::pages)) and its first line.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HelpView {
    pub page: usize,
    pub scroll: u16,
}

/// Why the dashboard ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// The user quit: exit status 0.
    Quit,
    /// A signal: exit status `128 + N`, as a shell expects.
    Signal(i32),
}

impl Exit {
    pub fn code(self) -> i32 {
        match self {
            Exit::Quit => 0,
            Exit::Signal(n) => 128 + n,
        }
    }
}

#[derive(Debug, Clone)]
pub struct View {
    /// The selected row of the Parameters pane.
    pub selected: usize,
    pub focus: Pane,
    /// The view shown in the compact layout.
    pub tab: Pane,
    /// First line shown of the Theory and Parameters panes, where they are too short.
    pub theory_scroll: u16,
    pub edit: Option<EditBox>,
    pub message: Option<Message>,
    pub paused: bool,
    pub help: Option<HelpView>,
    /// The stage whose quantity the optimum jump `o`, the status bar and the map follow (`v`).
    pub quantity: usize,
    /// Stage-I mesh cycles the phasing diagram shows from 0 (`+`/`-`), at most the system
    /// period.
    pub phasing_cycles: u32,
    /// Stage-I cycles shown in the time response (`[`/`]`).
    pub window_cycles: u32,
    /// Also plot the displacements beside the velocities (`u`).
    pub show_displacement: bool,
    /// The map's place shows the branch view (`b`); the phasing diagram's the stiffness (`K`).
    pub branch_shown: bool,
    pub stiffness_shown: bool,
    /// The phasing diagram's place shows the harmonics (`f`) or the gears (`g`) instead.
    pub harmonics_shown: bool,
    pub gears_shown: bool,
    /// `q` with an edited gear set asks first: this is the question being shown.
    pub confirm_quit: bool,
    pub exit: Option<Exit>,
    /// The terminal's size (the layout follows from it).
    pub size: (u16, u16),
    pub theme: Theme,
}

impl Default for View {
    fn default() -> Self {
        View {
            // z1, under the stages row: where a user starts editing a gear set
            selected: 1,
            focus: Pane::Params,
            tab: Pane::Time,
            theory_scroll: 0,
            edit: None,
            message: None,
            paused: false,
            help: None,
            quantity: 0,
            phasing_cycles: PHASING_CYCLES,
            window_cycles: WINDOW_CYCLES,
            show_displacement: false,
            branch_shown: false,
            stiffness_shown: false,
            harmonics_shown: false,
            gears_shown: false,
            confirm_quit: false,
            exit: None,
            size: (120, 40),
            theme: Theme::new(ColorMode::detect()),
        }
    }
}

impl View {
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

    /// Show `which` of the phasing diagram's alternatives (0 stiffness, 1 harmonics, 2 gears),
    /// or the diagram again when it is shown.
    pub fn toggle_phasing_view(&mut self, which: usize) {
        let shown = [self.stiffness_shown, self.harmonics_shown, self.gears_shown];
        let now = !shown[which];
        self.stiffness_shown = which == 0 && now;
        self.harmonics_shown = which == 1 && now;
        self.gears_shown = which == 2 && now;
        self.focus_pane(Pane::Phasing);
    }

    pub fn focus_pane(&mut self, pane: Pane) {
        self.focus = pane;
        if Pane::VIEWS.contains(&pane) {
            self.tab = pane;
        }
    }
}

//! What can happen to the dashboard: an [`Action`] is what a key, a click, a resize, a signal
//! or a worker's report asks of [`update`](super::update::update). The keymap
//! ([`super::keymap`]) turns terminal events into actions; nothing else changes the state.

use super::view::Pane;
use super::worker::Report;

#[derive(Debug, Clone)]
pub enum Action {
    /// Select the previous / next parameter row (or scroll the Theory pane when it has the
    /// focus).
    Up,
    Down,
    /// Step the selected parameter by `dir` fine (or coarse) steps.
    Nudge {
        dir: i32,
        coarse: bool,
    },
    /// Open the edit box on the selected row.
    StartEdit,
    /// Load shipped preset number `n` (0-based in [`PRESET_KEYS`](super::update::PRESET_KEYS)).
    LoadPreset(usize),
    NextOptimal,
    ToggleQuantity,
    /// Fewer (`true`) or more cycles in the phasing diagram.
    ZoomPhasing(bool),
    /// A longer (`true`) or shorter window of the time response.
    TimeWindow(bool),
    ToggleBranch,
    ToggleStiffness,
    /// The harmonics view (`f`) and the gears view (`g`) in the phasing diagram's place.
    ToggleHarmonics,
    ToggleGears,
    /// Backlash or the linear contact law (`n`): the model is rebuilt.
    ToggleLinear,
    /// Pin the operating point's results as A, or unpin them (`a`).
    PinA,
    ToggleDisplacement,
    CycleSteady,
    TogglePause,
    Restart,
    Export,
    /// The screen as SVG and the focused pane's data as PNG.
    Snapshot,
    FocusNext,
    FocusPrev,
    Focus(Pane),
    OpenHelp,
    OpenWarnings,
    /// `q`: quit, or ask first when the gear set was edited and not exported.
    Quit,
    /// Ctrl+C, or `q` again at the question: quit at once.
    QuitNow,
    /// Esc outside an edit box, help or question: the message line is cleared.
    Dismiss,

    // the edit box
    TypeChar(char),
    EraseChar,
    CommitEdit,
    CancelEdit,
    /// A key or click that would leave the edit box: refused, the box keeps its row.
    StayInEdit,

    // the help overlay
    HelpPage(i32),
    HelpScroll(i32),
    CloseHelp,

    // the quit question
    KeepRunning,

    /// A click on the RMS curve: go to the phase at `fx` (0 to 1) across it.
    PickPhase(f64),
    /// A click on the map: go to the (Omega, phi) at `fx` across, `fy` down.
    PickMapPoint(f64, f64),

    Resize(u16, u16),
    /// SIGTERM, SIGHUP or SIGINT: quit at once, with the status a shell expects.
    Signal(i32),
    Report(Report),
    /// The design view (`d`).
    Design(DesignAction),
}

/// What a key asks of the design view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignAction {
    Open,
    Close,
    /// Select the previous (`-1`) / next (`1`) set.
    Select(i32),
    /// Open the selected set at its best phase in the live study.
    OpenSet,
}

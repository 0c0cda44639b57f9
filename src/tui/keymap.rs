//! The one keymap: every key and mouse gesture the dashboard answers, per mode, as rows of
//! [`KEYMAP`]. The same rows turn terminal events into [`Action`]s, write the help's key
//! pages, the key-hint line and the keys table of docs/dashboard.md (tested), so the keys shown
//! are the keys that work. Presses only (not releases).

use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Position, Rect};

use super::action::{Action, DesignAction};
use super::ui::HitAreas;
use super::view::Pane;

/// What keys mean depends on what is open.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Normal,
    /// The edit box is open on a parameter row.
    Editing,
    Help,
    /// `q` asked whether to quit with an edited gear set.
    Question,
    /// The design view (`d`) is open.
    Design,
}

impl Mode {
    /// The heading of the mode's keys on the help's key pages.
    pub fn heading(self) -> &'static str {
        match self {
            Mode::Normal => "",
            Mode::Editing => "While typing a value:",
            Mode::Help => "In the help:",
            Mode::Question => "When q asks before quitting:",
            Mode::Design => "In the design view (d):",
        }
    }
}

/// A key or mouse gesture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Input {
    /// This key without Ctrl; a key other than a character (or Shift+Tab) also without Shift.
    Key(KeyCode),
    Shift(KeyCode),
    Ctrl(char),
    /// Any character (the edit box).
    Char,
    /// Any other key.
    Other,
    /// The mouse wheel (up steps up).
    Wheel,
    /// A left click on a target.
    Click(Target),
}

/// What a click lands on, most specific first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Tab,
    RmsPlot,
    MapPlot,
    Pane,
    Anywhere,
}

/// What an input does.
#[derive(Debug, Clone)]
pub enum Then {
    Do(Action),
    /// The character typed goes into the edit box.
    Typed,
    /// Wheel up steps the selected parameter up, down steps it down.
    Step,
    /// What was clicked: a tab or pane takes the focus, the RMS curve a phase, the map a point.
    Pick,
}

/// A word on the key-hint line: `keys word`, the lower the rank the sooner it is shown.
#[derive(Debug, Clone, Copy)]
pub struct Hint {
    pub keys: &'static str,
    pub word: &'static str,
    pub rank: u8,
}

/// One row of the keymap: the keys as the help writes them, what they do, and the inputs.
#[derive(Debug, Clone)]
pub struct Row {
    pub modes: &'static [Mode],
    pub keys: &'static str,
    pub what: &'static str,
    pub hint: Option<Hint>,
    pub inputs: &'static [(Input, Then)],
}

const NORMAL: &[Mode] = &[Mode::Normal];
const EVERY: &[Mode] = &[
    Mode::Normal,
    Mode::Editing,
    Mode::Help,
    Mode::Question,
    Mode::Design,
];
const DESIGN: &[Mode] = &[Mode::Design];

const fn hint(keys: &'static str, word: &'static str, rank: u8) -> Option<Hint> {
    Some(Hint { keys, word, rank })
}

use Input::{Click, Ctrl, Key, Shift};
use KeyCode::{BackTab, Backspace, Char, Down, Enter, Esc, Left, Right, Tab, Up};
use Then::Do;

/// Every binding of the dashboard, in the order the help lists them.
pub const KEYMAP: &[Row] = &[
    Row {
        modes: NORMAL,
        keys: "Up/Down, k/j",
        what: "select a parameter (focused: scroll Theory; phase map cursor in phi2)",
        hint: hint("↑↓", "select", 3),
        inputs: &[
            (Key(Up), Do(Action::Up)),
            (Key(Char('k')), Do(Action::Up)),
            (Key(Down), Do(Action::Down)),
            (Key(Char('j')), Do(Action::Down)),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "Left/Right, h/l",
        what: "adjust the selected parameter (fine; focused phase map: cursor in phi1)",
        hint: hint("←→", "adjust", 4),
        inputs: &[
            (
                Key(Left),
                Do(Action::Nudge {
                    dir: -1,
                    coarse: false,
                }),
            ),
            (
                Key(Char('h')),
                Do(Action::Nudge {
                    dir: -1,
                    coarse: false,
                }),
            ),
            (
                Key(Right),
                Do(Action::Nudge {
                    dir: 1,
                    coarse: false,
                }),
            ),
            (
                Key(Char('l')),
                Do(Action::Nudge {
                    dir: 1,
                    coarse: false,
                }),
            ),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "Shift+Left/Right, H/L",
        what: "adjust by a coarse step (x10; 5 teeth)",
        hint: hint("H/L", "coarse", 9),
        inputs: &[
            (
                Shift(Left),
                Do(Action::Nudge {
                    dir: -1,
                    coarse: true,
                }),
            ),
            (
                Key(Char('H')),
                Do(Action::Nudge {
                    dir: -1,
                    coarse: true,
                }),
            ),
            (
                Shift(Right),
                Do(Action::Nudge {
                    dir: 1,
                    coarse: true,
                }),
            ),
            (
                Key(Char('L')),
                Do(Action::Nudge {
                    dir: 1,
                    coarse: true,
                }),
            ),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "Enter",
        what: "type a value for the selected parameter",
        hint: hint("Enter", "type", 5),
        inputs: &[(Key(Enter), Do(Action::StartEdit))],
    },
    Row {
        modes: NORMAL,
        keys: "1 / 2 / 3",
        what: "load preset ratio1 / ratio2 / ratio3",
        hint: hint("1/2/3", "presets", 8),
        inputs: &[
            (Key(Char('1')), Do(Action::LoadPreset(0))),
            (Key(Char('2')), Do(Action::LoadPreset(1))),
            (Key(Char('3')), Do(Action::LoadPreset(2))),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "o",
        what: "jump to the next optimal phase of u1' (or u3') here",
        hint: hint("o", "optimal", 10),
        inputs: &[(Key(Char('o')), Do(Action::NextOptimal))],
    },
    Row {
        modes: NORMAL,
        keys: "v",
        what: "switch the quantity o and the map follow: u1' / u3'",
        hint: None,
        inputs: &[(Key(Char('v')), Do(Action::ToggleQuantity))],
    },
    Row {
        modes: NORMAL,
        keys: "Tab / Shift+Tab",
        what: "focus the next / previous pane (compact: the view)",
        hint: hint("Tab", "pane", 6),
        inputs: &[
            (Key(Tab), Do(Action::FocusNext)),
            (Key(BackTab), Do(Action::FocusPrev)),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "[ / ]",
        what: "show fewer / more mesh cycles in the time response",
        hint: None,
        inputs: &[
            (Key(Char('[')), Do(Action::TimeWindow(false))),
            (Key(Char(']')), Do(Action::TimeWindow(true))),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "+ / -",
        what: "show fewer / more cycles in the phasing diagram",
        hint: None,
        inputs: &[
            (Key(Char('+')), Do(Action::ZoomPhasing(true))),
            (Key(Char('=')), Do(Action::ZoomPhasing(true))),
            (Key(Char('-')), Do(Action::ZoomPhasing(false))),
        ],
    },
    Row {
        modes: NORMAL,
        keys: "b",
        what: "branch of periodic orbits vs Omega in the map's place",
        hint: None,
        inputs: &[(Key(Char('b')), Do(Action::ToggleBranch))],
    },
    Row {
        modes: NORMAL,
        keys: "K",
        what: "mesh stiffness curves in the phasing diagram's place",
        hint: None,
        inputs: &[(Key(Char('K')), Do(Action::ToggleStiffness))],
    },
    Row {
        modes: NORMAL,
        keys: "f",
        what: "the harmonic picture of phasing (phasing's place)",
        hint: None,
        inputs: &[(Key(Char('f')), Do(Action::ToggleHarmonics))],
    },
    Row {
        modes: NORMAL,
        keys: "g",
        what: "gears 2 and 3 drawn, turned by phi (phasing's place)",
        hint: None,
        inputs: &[(Key(Char('g')), Do(Action::ToggleGears))],
    },
    Row {
        modes: NORMAL,
        keys: "n",
        what: "the linear model: no backlash, always in contact",
        hint: None,
        inputs: &[(Key(Char('n')), Do(Action::ToggleLinear))],
    },
    Row {
        modes: NORMAL,
        keys: "a",
        what: "pin this point as A, compare B with it; again: unpin",
        hint: None,
        inputs: &[(Key(Char('a')), Do(Action::PinA))],
    },
    Row {
        modes: NORMAL,
        keys: "u",
        what: "also plot the displacements u1, u3",
        hint: None,
        inputs: &[(Key(Char('u')), Do(Action::ToggleDisplacement))],
    },
    Row {
        modes: NORMAL,
        keys: "s",
        what: "steady state of status, sweep, map: auto/march/shoot",
        hint: None,
        inputs: &[(Key(Char('s')), Do(Action::CycleSteady))],
    },
    Row {
        modes: NORMAL,
        keys: "p",
        what: "pause / resume the live simulation",
        hint: hint("p", "pause", 7),
        inputs: &[(Key(Char('p')), Do(Action::TogglePause))],
    },
    Row {
        modes: NORMAL,
        keys: "r",
        what: "restart the live simulation from static equilibrium",
        hint: None,
        inputs: &[(Key(Char('r')), Do(Action::Restart))],
    },
    Row {
        modes: &[Mode::Normal, Mode::Question],
        keys: "e",
        what: "export time series, spectrum and RMS curve to CSV",
        hint: hint("e", "export", 2),
        inputs: &[(Key(Char('e')), Do(Action::Export))],
    },
    Row {
        modes: NORMAL,
        keys: "c",
        what: "snapshot: the screen as SVG, the focused pane as PNG",
        hint: None,
        inputs: &[(Key(Char('c')), Do(Action::Snapshot))],
    },
    Row {
        modes: &[Mode::Normal, Mode::Design],
        keys: "?",
        what: "help on the focused pane (Left/Right: other pages)",
        hint: hint("?", "help", 0),
        inputs: &[(Key(Char('?')), Do(Action::OpenHelp))],
    },
    Row {
        modes: NORMAL,
        keys: "w",
        what: "the gear set's warnings (a help page)",
        hint: None,
        inputs: &[(Key(Char('w')), Do(Action::OpenWarnings))],
    },
    Row {
        modes: NORMAL,
        keys: "d",
        what: "the design view: a search's ranked tooth sets",
        hint: hint("d", "designs", 11),
        inputs: &[(Key(Char('d')), Do(Action::Design(DesignAction::Open)))],
    },
    Row {
        modes: &[Mode::Normal, Mode::Help, Mode::Design],
        keys: "q",
        what: "quit, asking first if the edited gear set is unsaved",
        hint: hint("q", "quit", 1),
        inputs: &[(Key(Char('q')), Do(Action::Quit))],
    },
    Row {
        modes: NORMAL,
        keys: "Esc",
        what: "clear the message line (Esc never quits)",
        hint: None,
        inputs: &[(Key(Esc), Do(Action::Dismiss))],
    },
    Row {
        modes: EVERY,
        keys: "Ctrl+C",
        what: "quit at once, from anywhere",
        hint: None,
        inputs: &[(Ctrl('c'), Do(Action::QuitNow))],
    },
    Row {
        modes: NORMAL,
        keys: "mouse click",
        what: "focus a pane",
        hint: None,
        inputs: &[(Click(Target::Pane), Then::Pick)],
    },
    Row {
        modes: NORMAL,
        keys: "click RMS curve",
        what: "jump to that phase",
        hint: None,
        inputs: &[(Click(Target::RmsPlot), Then::Pick)],
    },
    Row {
        modes: NORMAL,
        keys: "click map",
        what: "jump to that (Omega, phase)",
        hint: None,
        inputs: &[(Click(Target::MapPlot), Then::Pick)],
    },
    Row {
        modes: NORMAL,
        keys: "click a tab",
        what: "show that view (compact layout)",
        hint: None,
        inputs: &[(Click(Target::Tab), Then::Pick)],
    },
    Row {
        modes: NORMAL,
        keys: "mouse wheel",
        what: "adjust the selected parameter",
        hint: None,
        inputs: &[(Input::Wheel, Then::Step)],
    },
    Row {
        modes: &[Mode::Editing],
        keys: "Enter",
        what: "apply the value (a refused one stays in its box)",
        hint: hint("Enter", "applies", 0),
        inputs: &[(Key(Enter), Do(Action::CommitEdit))],
    },
    Row {
        modes: &[Mode::Editing],
        keys: "Esc",
        what: "cancel typing: the last value stays",
        hint: hint("Esc", "cancels", 1),
        inputs: &[(Key(Esc), Do(Action::CancelEdit))],
    },
    Row {
        modes: &[Mode::Editing],
        keys: "Backspace",
        what: "erase a character (fixes a refused value)",
        hint: hint("Backspace", "erases", 2),
        inputs: &[(Key(Backspace), Do(Action::EraseChar))],
    },
    Row {
        modes: &[Mode::Editing],
        keys: "Up/Down, Tab, mouse",
        what: "refused while typing: the box keeps its row",
        hint: None,
        inputs: &[
            (Key(Up), Do(Action::StayInEdit)),
            (Key(Down), Do(Action::StayInEdit)),
            (Key(Tab), Do(Action::StayInEdit)),
            (Key(BackTab), Do(Action::StayInEdit)),
            (Input::Wheel, Do(Action::StayInEdit)),
            (Click(Target::Anywhere), Do(Action::StayInEdit)),
        ],
    },
    Row {
        modes: &[Mode::Editing],
        keys: "characters",
        what: "typed into the box (after a refusal: a new value)",
        hint: None,
        inputs: &[(Input::Char, Then::Typed)],
    },
    Row {
        modes: &[Mode::Help],
        keys: "Left/Right, h/l, Tab",
        what: "the previous / next help page",
        hint: hint("←→", "pages", 0),
        inputs: &[
            (Key(Left), Do(Action::HelpPage(-1))),
            (Key(Char('h')), Do(Action::HelpPage(-1))),
            (Key(BackTab), Do(Action::HelpPage(-1))),
            (Key(Right), Do(Action::HelpPage(1))),
            (Key(Char('l')), Do(Action::HelpPage(1))),
            (Key(Tab), Do(Action::HelpPage(1))),
        ],
    },
    Row {
        modes: &[Mode::Help],
        keys: "Up/Down, k/j",
        what: "scroll a page taller than the screen",
        hint: hint("↑↓", "scroll", 2),
        inputs: &[
            (Key(Up), Do(Action::HelpScroll(-1))),
            (Key(Char('k')), Do(Action::HelpScroll(-1))),
            (Key(Down), Do(Action::HelpScroll(1))),
            (Key(Char('j')), Do(Action::HelpScroll(1))),
        ],
    },
    Row {
        modes: &[Mode::Help],
        keys: "other keys, click",
        what: "close the help",
        hint: hint("Esc", "closes", 1),
        inputs: &[
            (Input::Other, Do(Action::CloseHelp)),
            (Click(Target::Anywhere), Do(Action::CloseHelp)),
        ],
    },
    Row {
        modes: DESIGN,
        keys: "Up/Down, k/j",
        what: "select a tooth set",
        hint: hint("↑↓", "select", 2),
        inputs: &[
            (Key(Up), Do(Action::Design(DesignAction::Select(-1)))),
            (Key(Char('k')), Do(Action::Design(DesignAction::Select(-1)))),
            (Key(Down), Do(Action::Design(DesignAction::Select(1)))),
            (Key(Char('j')), Do(Action::Design(DesignAction::Select(1)))),
        ],
    },
    Row {
        modes: DESIGN,
        keys: "Enter",
        what: "open the set at its best phase in the live panes",
        hint: hint("Enter", "opens at best phase", 0),
        inputs: &[(Key(Enter), Do(Action::Design(DesignAction::OpenSet)))],
    },
    Row {
        modes: DESIGN,
        keys: "Esc, d",
        what: "back to the live panes",
        hint: hint("Esc", "back", 1),
        inputs: &[
            (Key(Esc), Do(Action::Design(DesignAction::Close))),
            (Key(Char('d')), Do(Action::Design(DesignAction::Close))),
        ],
    },
    Row {
        modes: &[Mode::Question],
        keys: "q, y",
        what: "quit without exporting the edited gear set",
        hint: None,
        inputs: &[
            (Key(Char('q')), Do(Action::QuitNow)),
            (Key(Char('y')), Do(Action::QuitNow)),
        ],
    },
    Row {
        modes: &[Mode::Question],
        keys: "other keys, click",
        what: "keep running",
        hint: None,
        inputs: &[
            (Input::Other, Do(Action::KeepRunning)),
            (Click(Target::Anywhere), Do(Action::KeepRunning)),
        ],
    },
];

impl Input {
    fn matches_key(self, ev: &KeyEvent) -> bool {
        let ctrl = ev.modifiers.contains(KeyModifiers::CONTROL);
        let shift = ev.modifiers.contains(KeyModifiers::SHIFT);
        match self {
            Input::Ctrl(c) => ctrl && ev.code == KeyCode::Char(c),
            _ if ctrl => false,
            // a character carries its own case; Shift+Tab comes as BackTab with Shift
            Input::Key(code) => ev.code == code && (matches!(code, Char(_) | BackTab) || !shift),
            Input::Shift(code) => shift && ev.code == code,
            Input::Char => matches!(ev.code, Char(_)),
            Input::Other => true,
            Input::Wheel | Input::Click(_) => false,
        }
    }
}

/// The rows of `mode`, in order.
pub fn rows(mode: Mode) -> impl Iterator<Item = &'static Row> {
    KEYMAP.iter().filter(move |r| r.modes.contains(&mode))
}

/// The action of a key event in `mode` (`None`: the key does nothing there).
pub fn key_action(mode: Mode, ev: &KeyEvent) -> Option<Action> {
    if ev.kind == KeyEventKind::Release {
        return None;
    }
    let then = rows(mode)
        .flat_map(|r| r.inputs.iter())
        .find(|(input, _)| input.matches_key(ev))
        .map(|(_, then)| then)?;
    match (then, ev.code) {
        (Do(a), _) => Some(a.clone()),
        (Then::Typed, Char(c)) => Some(Action::TypeChar(c)),
        _ => None,
    }
}

/// The action of a mouse event in `mode`, given where the last frame drew things.
pub fn mouse_action(mode: Mode, hits: &HitAreas, m: &MouseEvent) -> Option<Action> {
    let dir = match m.kind {
        MouseEventKind::ScrollUp => 1,
        MouseEventKind::ScrollDown => -1,
        MouseEventKind::Down(MouseButton::Left) => 0,
        _ => return None,
    };
    let find = |input: Input| {
        rows(mode)
            .flat_map(|r| r.inputs.iter())
            .find(|(i, _)| *i == input)
            .map(|(_, then)| then)
    };
    if dir != 0 {
        return match find(Input::Wheel)? {
            Do(a) => Some(a.clone()),
            Then::Step => Some(Action::Nudge { dir, coarse: false }),
            _ => None,
        };
    }
    let pos = Position::new(m.column, m.row);
    let spot = hits.spot(pos);
    // the most specific target that has a binding in this mode
    let targets = [spot.map(|s| s.target), Some(Target::Anywhere)];
    let (then, spot) = targets
        .into_iter()
        .flatten()
        .find_map(|t| find(Click(t)).map(|then| (then, spot)))?;
    match then {
        Do(a) => Some(a.clone()),
        Then::Pick => spot.map(Spot::action),
        _ => None,
    }
}

/// Where a click landed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spot {
    pub target: Target,
    pub pane: Pane,
    /// Position inside the target as fractions of its width and height (cell centres).
    pub fx: f64,
    pub fy: f64,
}

impl Spot {
    pub fn new(target: Target, pane: Pane, r: Rect, pos: Position) -> Self {
        let fx = ((pos.x - r.x) as f64 + 0.5) / r.width.max(1) as f64;
        let fy = ((pos.y - r.y) as f64 + 0.5) / r.height.max(1) as f64;
        Spot {
            target,
            pane,
            fx,
            fy,
        }
    }

    fn action(self) -> Action {
        match self.target {
            Target::RmsPlot => Action::PickPhase(self.fx),
            Target::MapPlot => Action::PickMapPoint(self.fx, self.fy),
            Target::Tab | Target::Pane | Target::Anywhere => Action::Focus(self.pane),
        }
    }
}

/// The key hints of `mode` that fit in `width` columns, in the keymap's order: the hints are
/// taken by rank while they fit whole.
pub fn hints(mode: Mode, width: usize) -> String {
    let mut all: Vec<(usize, Hint)> = rows(mode)
        .enumerate()
        .filter_map(|(i, r)| r.hint.map(|h| (i, h)))
        .collect();
    all.sort_by_key(|(_, h)| h.rank);
    let mut used = 0;
    let mut chosen: Vec<(usize, Hint)> = Vec::new();
    for (i, h) in all {
        let w = h.keys.chars().count() + 1 + h.word.chars().count() + 2;
        if used + w > width {
            break;
        }
        used += w;
        chosen.push((i, h));
    }
    chosen.sort_by_key(|(i, _)| *i);
    let words: Vec<String> = chosen
        .iter()
        .map(|(_, h)| format!("{} {}", h.keys, h.word))
        .collect();
    words.join("  ")
}

//! Colours: the 16 ANSI colours on the terminal's own background by default, `NO_COLOR`
//! honoured (no colour at all, an ASCII ramp for the heat map), and a heat-map ramp in
//! truecolor, 256 colours or 16 colours depending on what the terminal advertises.

use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;

/// The colours of the stages' curves, stage I first.
const STAGE_COLOURS: [Color; 4] = [
    Color::Cyan,
    Color::Yellow,
    Color::LightGreen,
    Color::LightMagenta,
];
/// Without colour: each stage's marker and the glyph its legend shows.
const MONO_MARKERS: [(Marker, &str); 4] = [
    (Marker::Braille, "⠒"),
    (Marker::Dot, "•"),
    (Marker::Block, "█"),
    (Marker::Bar, "▄"),
];

/// How many colours the terminal can show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorMode {
    /// `NO_COLOR` set: attributes only.
    Mono,
    Ansi16,
    Indexed256,
    TrueColor,
}

impl ColorMode {
    /// From the environment: `NO_COLOR` (non-empty) or `TERM=dumb` give no colour; then
    /// `COLORTERM`, then `TERM`.
    pub fn detect() -> Self {
        let var = |k: &str| std::env::var(k).unwrap_or_default();
        Self::from_env(&var("NO_COLOR"), &var("COLORTERM"), &var("TERM"))
    }

    pub fn from_env(no_color: &str, colorterm: &str, term: &str) -> Self {
        if !no_color.is_empty() || term == "dumb" {
            ColorMode::Mono
        } else if colorterm.contains("truecolor") || colorterm.contains("24bit") {
            ColorMode::TrueColor
        } else if term.contains("256color") {
            ColorMode::Indexed256
        } else {
            ColorMode::Ansi16
        }
    }
}

/// The heat-map ramp in 16 colours, low to high.
const RAMP16: [Color; 8] = [
    Color::Blue,
    Color::LightBlue,
    Color::Cyan,
    Color::Green,
    Color::LightGreen,
    Color::Yellow,
    Color::LightRed,
    Color::Red,
];
/// The heat-map ramp without colour, low to high.
pub const RAMP_ASCII: [char; 9] = [' ', '.', ':', '-', '=', '+', '*', '#', '@'];
/// Key points of a perceptual ramp (viridis-like), for truecolor and 256 colours.
const RAMP_RGB: [(u8, u8, u8); 6] = [
    (48, 18, 59),
    (40, 110, 210),
    (30, 190, 170),
    (120, 220, 80),
    (250, 200, 40),
    (220, 50, 30),
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Theme {
    pub mode: ColorMode,
}

impl Theme {
    pub fn new(mode: ColorMode) -> Self {
        Theme { mode }
    }

    pub fn colored(&self) -> bool {
        self.mode != ColorMode::Mono
    }

    /// A foreground colour, or plain text without colour.
    pub fn fg(&self, c: Color) -> Style {
        if self.colored() {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    }

    pub fn dim(&self) -> Style {
        if self.colored() {
            Style::new().fg(Color::DarkGray)
        } else {
            Style::new().add_modifier(Modifier::DIM)
        }
    }
    pub fn error(&self) -> Style {
        self.fg(Color::Red).add_modifier(Modifier::BOLD)
    }
    pub fn good(&self) -> Style {
        self.fg(Color::Green)
    }
    pub fn marker(&self) -> Style {
        self.fg(Color::Magenta).add_modifier(Modifier::BOLD)
    }
    pub fn title(&self, focused: bool) -> Style {
        if focused {
            self.fg(Color::LightCyan).add_modifier(Modifier::BOLD)
        } else {
            Style::new().add_modifier(Modifier::BOLD)
        }
    }
    pub fn border(&self, focused: bool) -> Style {
        if focused {
            self.fg(Color::LightCyan)
        } else {
            self.dim()
        }
    }
    /// The style of stage `j`'s curves.
    pub fn stage(&self, j: usize) -> Style {
        self.fg(STAGE_COLOURS[j % STAGE_COLOURS.len()])
    }

    /// The marker of stage `j`'s curves: braille for every stage in colour; without colour each
    /// stage gets its own glyph (stage II bold dots), so the curves differ in shape.
    pub fn stage_marker(&self, j: usize) -> Marker {
        if self.colored() {
            Marker::Braille
        } else {
            MONO_MARKERS[j % MONO_MARKERS.len()].0
        }
    }

    /// The name of stage `j`'s quantity as a legend: with its glyph where colour cannot tell
    /// the curves apart (`u1'⠒`, `u3'•`).
    pub fn stage_label(&self, j: usize) -> String {
        let name = super::stage::quantity(j);
        if self.colored() {
            name
        } else {
            format!("{name}{}", MONO_MARKERS[j % MONO_MARKERS.len()].1)
        }
    }

    pub fn selected(&self) -> Style {
        Style::new().add_modifier(Modifier::REVERSED)
    }

    /// Heat-map colour of `t` in `[0, 1]` (`None` without colour: use [`Theme::heat_char`]).
    pub fn heat(&self, t: f64) -> Option<Color> {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        match self.mode {
            ColorMode::Mono => None,
            ColorMode::Ansi16 => {
                let i = ((t * RAMP16.len() as f64) as usize).min(RAMP16.len() - 1);
                Some(RAMP16[i])
            }
            ColorMode::TrueColor => {
                let (r, g, b) = rgb(t);
                Some(Color::Rgb(r, g, b))
            }
            ColorMode::Indexed256 => {
                let (r, g, b) = rgb(t);
                let q = |v: u8| ((v as u16 * 5 + 127) / 255) as u8;
                Some(Color::Indexed(16 + 36 * q(r) + 6 * q(g) + q(b)))
            }
        }
    }

    /// ASCII ramp character of `t` in `[0, 1]`.
    pub fn heat_char(t: f64) -> char {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let n = RAMP_ASCII.len();
        RAMP_ASCII[((t * n as f64) as usize).min(n - 1)]
    }
}

/// Linear interpolation along [`RAMP_RGB`].
fn rgb(t: f64) -> (u8, u8, u8) {
    let x = t * (RAMP_RGB.len() - 1) as f64;
    let i = (x.floor() as usize).min(RAMP_RGB.len() - 2);
    let f = x - i as f64;
    let (a, b) = (RAMP_RGB[i], RAMP_RGB[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_color_wins_over_everything() {
        assert_eq!(
            ColorMode::from_env("1", "truecolor", "xterm-256color"),
            ColorMode::Mono
        );
        assert_eq!(
            ColorMode::from_env("", "truecolor", "xterm"),
            ColorMode::TrueColor
        );
        assert_eq!(
            ColorMode::from_env("", "", "tmux-256color"),
            ColorMode::Indexed256
        );
        assert_eq!(ColorMode::from_env("", "", "linux"), ColorMode::Ansi16);
        assert_eq!(
            ColorMode::from_env("", "truecolor", "dumb"),
            ColorMode::Mono
        );
    }

    #[test]
    fn heat_ramps_cover_both_ends() {
        let t = Theme::new(ColorMode::Ansi16);
        assert_eq!(t.heat(0.0), Some(Color::Blue));
        assert_eq!(t.heat(1.0), Some(Color::Red));
        assert_eq!(Theme::new(ColorMode::Mono).heat(0.5), None);
        assert_eq!(Theme::heat_char(0.0), ' ');
        assert_eq!(Theme::heat_char(1.0), '@');
        assert_eq!(t.heat(f64::NAN), Some(Color::Blue));
    }
}

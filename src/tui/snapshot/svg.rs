//! The screen as SVG: a pure function of a ratatui [`Buffer`], cell by cell. Text and braille
//! stay text (`<text>` runs of cells of one style, monospace, `xml:space="preserve"`, each run
//! stretched to its cells with `textLength` so a fallback font for braille cannot shift the
//! columns); colours are the cells' own, as xterm's palette shows the 16 and 256 indexed ones.
//! Without colour (`NO_COLOR`) the file carries no colour at all: black text on the page,
//! bold and underline kept.

use std::fmt::Write;

use ratatui::buffer::{Buffer, Cell};
use ratatui::style::{Color, Modifier};

/// One cell's size in the SVG \[px\]; the font size makes a monospace advance of 0.6 em fit it.
pub const CELL_WIDTH: u32 = 10;
pub const CELL_HEIGHT: u32 = 20;
const FONT_SIZE: u32 = 16;
/// The terminal's own colours where a cell says `Reset` (xterm's defaults).
const DEFAULT_FG: &str = "#e5e5e5";
const DEFAULT_BG: &str = "#000000";

/// xterm's 16 ANSI colours.
const ANSI: [&str; 16] = [
    "#000000", "#cd0000", "#00cd00", "#cdcd00", "#0000ee", "#cd00cd", "#00cdcd", "#e5e5e5",
    "#7f7f7f", "#ff0000", "#00ff00", "#ffff00", "#5c5cff", "#ff00ff", "#00ffff", "#ffffff",
];

/// `#rrggbb` of `c`; `None` for `Reset` (the terminal's default).
pub fn hex(c: Color) -> Option<String> {
    let ansi = |i: usize| Some(ANSI[i].to_string());
    match c {
        Color::Reset => None,
        Color::Black => ansi(0),
        Color::Red => ansi(1),
        Color::Green => ansi(2),
        Color::Yellow => ansi(3),
        Color::Blue => ansi(4),
        Color::Magenta => ansi(5),
        Color::Cyan => ansi(6),
        Color::Gray => ansi(7),
        Color::DarkGray => ansi(8),
        Color::LightRed => ansi(9),
        Color::LightGreen => ansi(10),
        Color::LightYellow => ansi(11),
        Color::LightBlue => ansi(12),
        Color::LightMagenta => ansi(13),
        Color::LightCyan => ansi(14),
        Color::White => ansi(15),
        Color::Rgb(r, g, b) => Some(format!("#{r:02x}{g:02x}{b:02x}")),
        Color::Indexed(i) => Some(indexed(i)),
    }
}

/// xterm's 256-colour palette: the 16 ANSI colours, the 6x6x6 cube, 24 greys.
fn indexed(i: u8) -> String {
    const LEVELS: [u8; 6] = [0, 95, 135, 175, 215, 255];
    match i {
        0..=15 => ANSI[i as usize].to_string(),
        16..=231 => {
            let k = i - 16;
            let [r, g, b] = [k / 36, k / 6 % 6, k % 6].map(|v| LEVELS[v as usize]);
            format!("#{r:02x}{g:02x}{b:02x}")
        }
        _ => {
            let v = 8 + 10 * (i - 232);
            format!("#{v:02x}{v:02x}{v:02x}")
        }
    }
}

/// What a run of cells shares: colours as drawn (reversed applied) and the attributes kept.
#[derive(Debug, Clone, PartialEq)]
struct Look {
    fg: Option<String>,
    bg: Option<String>,
    bold: bool,
    dim: bool,
    italic: bool,
    underline: bool,
}

fn look(cell: &Cell, colour: bool) -> Look {
    let m = cell.modifier;
    let reversed = m.contains(Modifier::REVERSED);
    let (fg, bg) = if !colour {
        (None, None)
    } else if reversed {
        let fg = hex(cell.bg).unwrap_or_else(|| DEFAULT_BG.into());
        let bg = hex(cell.fg).unwrap_or_else(|| DEFAULT_FG.into());
        (Some(fg), Some(bg))
    } else {
        (hex(cell.fg), hex(cell.bg))
    };
    Look {
        fg,
        bg,
        bold: m.contains(Modifier::BOLD),
        dim: colour && m.contains(Modifier::DIM),
        italic: m.contains(Modifier::ITALIC),
        // without colour a reversed cell (a selection) is told by its underline
        underline: m.contains(Modifier::UNDERLINED) || (!colour && reversed),
    }
}

/// The SVG of `buf`, in colour or (`colour` false) without any.
pub fn svg(buf: &Buffer, colour: bool) -> String {
    let area = buf.area;
    let (w, h) = (
        u32::from(area.width) * CELL_WIDTH,
        u32::from(area.height) * CELL_HEIGHT,
    );
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans Mono, Menlo, Consolas, monospace\" \
         font-size=\"{FONT_SIZE}\" xml:space=\"preserve\">"
    );
    if colour {
        let _ = writeln!(
            out,
            "<rect width=\"{w}\" height=\"{h}\" fill=\"{DEFAULT_BG}\"/>"
        );
    }
    for row in 0..area.height {
        let cells: Vec<&Cell> = (0..area.width)
            .map(|col| &buf[(area.x + col, area.y + row)])
            .collect();
        write_row(&mut out, row, &cells, colour);
    }
    out.push_str("</svg>\n");
    out
}

/// One screen row: runs of cells of one look, their background then their text.
fn write_row(out: &mut String, row: u16, cells: &[&Cell], colour: bool) {
    let mut col = 0;
    while col < cells.len() {
        let first = look(cells[col], colour);
        let end = (col..cells.len())
            .find(|&c| look(cells[c], colour) != first)
            .unwrap_or(cells.len());
        let text: String = cells[col..end].iter().map(|c| c.symbol()).collect();
        write_run(out, (row, col), end - col, &text, &first, colour);
        col = end;
    }
}

fn write_run(
    out: &mut String,
    (row, col): (u16, usize),
    len: usize,
    text: &str,
    look: &Look,
    colour: bool,
) {
    let x = col as u32 * CELL_WIDTH;
    let y = u32::from(row) * CELL_HEIGHT;
    let width = len as u32 * CELL_WIDTH;
    if let Some(bg) = &look.bg {
        let _ = writeln!(
            out,
            "<rect x=\"{x}\" y=\"{y}\" width=\"{width}\" height=\"{CELL_HEIGHT}\" fill=\"{bg}\"/>"
        );
    }
    if text.chars().all(|c| c == ' ') && !look.underline {
        return;
    }
    let mut attrs = String::new();
    if colour {
        let fg = look.fg.as_deref().unwrap_or(DEFAULT_FG);
        let _ = write!(attrs, " fill=\"{fg}\"");
    }
    if look.bold {
        attrs.push_str(" font-weight=\"bold\"");
    }
    if look.italic {
        attrs.push_str(" font-style=\"italic\"");
    }
    if look.underline {
        attrs.push_str(" text-decoration=\"underline\"");
    }
    if look.dim {
        attrs.push_str(" opacity=\"0.6\"");
    }
    // the baseline about four fifths down the cell
    let base = y + CELL_HEIGHT * 4 / 5;
    let _ = writeln!(
        out,
        "<text x=\"{x}\" y=\"{base}\" textLength=\"{width}\" lengthAdjust=\"spacingAndGlyphs\"{attrs}>{}</text>",
        escape(text)
    );
}

/// `text` with XML's five special characters escaped.
fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            // a control character is not allowed in XML 1.0: a terminal shows nothing there
            c if c.is_control() => s.push(' '),
            c => s.push(c),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_matches_xterm() {
        assert_eq!(hex(Color::Indexed(16)).unwrap(), "#000000");
        assert_eq!(hex(Color::Indexed(196)).unwrap(), "#ff0000");
        assert_eq!(hex(Color::Indexed(231)).unwrap(), "#ffffff");
        assert_eq!(hex(Color::Indexed(232)).unwrap(), "#080808");
        assert_eq!(hex(Color::Indexed(255)).unwrap(), "#eeeeee");
        assert_eq!(hex(Color::Indexed(9)), hex(Color::LightRed));
        assert_eq!(hex(Color::Rgb(1, 2, 255)).unwrap(), "#0102ff");
        assert_eq!(hex(Color::Reset), None);
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}

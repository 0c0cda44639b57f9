//! Plots of maps and curves as PNG and SVG (`plot` feature), drawn with `plotters` and the
//! DejaVu Sans font shipped in `assets/fonts/` (registered with ab_glyph, so no system font
//! library is needed at run time). Files are written to a temporary sibling and renamed.

mod branch;
mod frame;
mod heatmap;
mod lines;

pub use branch::{BranchCurve, BranchPlot, Dots, Marks};
pub use frame::SeriesStyle;
pub use heatmap::{HeatMap, UNSTEADY_LEGEND, UNSTEADY_MARK};
pub use lines::{LinePlot, Series};

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

/// Size of every figure \[px\].
pub const FIGURE_SIZE: (u32, u32) = (1000, 700);

/// Font family name the figures use.
pub const FONT: &str = "sans-serif";

static FONT_ONCE: Once = Once::new();

/// Register the shipped DejaVu Sans as the `sans-serif` family (once per process).
pub fn register_font() {
    FONT_ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        // the font is compiled in and known to parse; a failure would show as missing text
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, bytes);
    });
}

/// Something that draws itself on any plotters backend.
pub trait Figure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String>;
}

/// Text of a plotting error.
pub(crate) fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn plot_err(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(message),
    }
}

/// Draw `fig` into `stem.png` and `stem.svg` (atomically) and return both paths.
pub fn save(stem: &Path, fig: &impl Figure) -> Result<Vec<PathBuf>> {
    register_font();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    write_png(&png, fig)?;
    write_svg(&svg, fig)?;
    Ok(vec![png, svg])
}

/// Draw `fig` into `path`, PNG or SVG by its extension (atomically).
pub fn save_as(path: &Path, fig: &impl Figure) -> Result<()> {
    register_font();
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    match ext.to_ascii_lowercase().as_str() {
        "svg" => write_svg(path, fig),
        "png" => write_png(path, fig),
        _ => Err(Error::invalid(
            "plot",
            path.display(),
            "the file name must end in .png or .svg",
        )),
    }
}

fn write_png(path: &Path, fig: &impl Figure) -> Result<()> {
    // the encoder picks the format from the extension, so the temporary keeps ".png"
    crate::io::write_atomic_by_name(path, ".png", |tmp| {
        let root = BitMapBackend::new(tmp, FIGURE_SIZE).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present().map_err(msg))
            .map_err(|e| plot_err(path, e))
    })
}

fn write_svg(path: &Path, fig: &impl Figure) -> Result<()> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, FIGURE_SIZE).into_drawing_area();
        fig.draw(&root).map_err(|e| plot_err(path, e))?;
        root.present().map_err(|e| plot_err(path, msg(e)))?;
    }
    crate::io::write_atomic(path, |w| w.write_all(text.as_bytes()))
}

/// A perceptually ordered colour ramp (viridis, 9 stops, linear between them) at `t` in [0, 1].
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// Distinct line colours for series (Okabe-Ito, colour-blind safe).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// `[lo, hi]` of finite values, widened when empty or flat.
pub(crate) fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let pad = 0.5 * hi.abs().max(1e-3);
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}

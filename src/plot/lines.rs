//! Line and scatter plots with a legend and labelled axes.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::frame::{Labels, SeriesStyle, draw_curve, frame, legend_box, name_in_legend};
use super::{Figure, PALETTE, extent, msg};

/// One named curve.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
    /// Index into the palette.
    pub colour: usize,
}

/// Curves on shared axes, with optional vertical markers (e.g. mesh harmonics).
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// `(x, label)` drawn as thin grey vertical lines.
    pub markers: Vec<(f64, String)>,
    /// Fixed y range (else the data's extent).
    pub y_range: Option<(f64, f64)>,
}

impl Figure for LinePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let (xlo, xhi) = extent(all().map(|p| p.0));
        let (ylo, yhi) = self.y_range.unwrap_or_else(|| {
            let (lo, hi) = extent(all().map(|p| p.1));
            let pad = 0.05 * (hi - lo);
            (lo - pad, hi + pad)
        });
        let labels = Labels {
            title: &self.title,
            x: &self.x_label,
            y: &self.y_label,
        };
        let mut chart = frame(root, &labels, xlo..xhi, ylo..yhi)?;
        let grey = RGBColor(150, 150, 150);
        for (x, _) in self.markers.iter().filter(|m| m.0 >= xlo && m.0 <= xhi) {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(*x, ylo), (*x, yhi)],
                    grey.stroke_width(1),
                )))
                .map_err(msg)?;
        }
        for s in &self.series {
            let c = PALETTE[s.colour % PALETTE.len()];
            let drawn = draw_curve(&mut chart, &s.points, s.style, c)?;
            name_in_legend(drawn, &s.name, s.style, c);
        }
        if self.series.iter().any(|s| !s.name.is_empty()) {
            legend_box(&mut chart)?;
        }
        Ok(())
    }
}

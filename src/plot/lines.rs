//! Line and scatter plots with a legend and labelled axes.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{FONT, Figure, PALETTE, extent, msg};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    Line,
    Dashed,
    Points,
}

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
        root.fill(&WHITE).map_err(msg)?;
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let (xlo, xhi) = extent(all().map(|p| p.0));
        let (ylo, yhi) = self.y_range.unwrap_or_else(|| {
            let (lo, hi) = extent(all().map(|p| p.1));
            let pad = 0.05 * (hi - lo);
            (lo - pad, hi + pad)
        });
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 24))
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(xlo..xhi, ylo..yhi)
            .map_err(msg)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(msg)?;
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
            let legend = match s.style {
                SeriesStyle::Line => chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))
                    .map_err(msg)?,
                SeriesStyle::Dashed => chart
                    .draw_series(DashedLineSeries::new(
                        s.points.iter().copied(),
                        8,
                        5,
                        c.stroke_width(2),
                    ))
                    .map_err(msg)?,
                SeriesStyle::Points => chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(msg)?,
            };
            let name = s.name.as_str();
            if s.style == SeriesStyle::Points {
                legend
                    .label(name)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
            } else {
                legend.label(name).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            }
        }
        if self.series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, 16))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(msg)?;
        }
        Ok(())
    }
}

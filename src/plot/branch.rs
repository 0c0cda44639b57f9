//! The bifurcation diagram of a branch: RMS against the parameter, stable parts solid,
//! unstable parts dashed, bifurcations as labelled symbols, and marching sweeps as dots.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::frame::{Chart, Labels, SeriesStyle, draw_curve, frame, legend_box, name_in_legend};
use super::{Figure, PALETTE, extent, msg};

/// One branch as runs of equal stability: `(stable, points)`.
pub struct BranchCurve {
    pub name: String,
    pub runs: Vec<(bool, Vec<(f64, f64)>)>,
}

/// Points of one kind of bifurcation, drawn with one symbol named in the legend.
pub struct Marks {
    pub label: String,
    /// 0 filled triangle, 1 ring, 2 cross, 3 dot, 4 open square.
    pub symbol: usize,
    pub points: Vec<(f64, f64)>,
}

/// Dots of a marching sweep.
pub struct Dots {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

pub struct BranchPlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Curves; an empty name shares the legend entry of an earlier curve.
    pub curves: Vec<BranchCurve>,
    pub marks: Vec<Marks>,
    pub dots: Vec<Dots>,
    /// Fixed upper end of the y axis (else the data's extent).
    pub y_max: Option<f64>,
}

impl Figure for BranchPlot {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String> {
        let curve_points = self
            .curves
            .iter()
            .flat_map(|c| c.runs.iter().flat_map(|r| r.1.iter()));
        let all: Vec<(f64, f64)> = curve_points
            .chain(self.dots.iter().flat_map(|d| d.points.iter()))
            .copied()
            .collect();
        let (xlo, xhi) = extent(all.iter().map(|p| p.0));
        let (lo, hi) = extent(all.iter().map(|p| p.1));
        let hi = self.y_max.map_or(hi, |m| m.min(hi));
        let pad = 0.05 * (hi - lo);
        let labels = Labels {
            title: &self.title,
            x: &self.x_label,
            y: &self.y_label,
        };
        let mut chart = frame(root, &labels, xlo..xhi, (lo - pad)..(hi + pad))?;
        for (k, d) in self.dots.iter().enumerate() {
            let c = PALETTE[(k + 3) % PALETTE.len()];
            let drawn = draw_curve(&mut chart, &d.points, SeriesStyle::Points, c)?;
            name_in_legend(drawn, &d.name, SeriesStyle::Points, c);
        }
        let mut colour = 0;
        for curve in &self.curves {
            if !curve.name.is_empty() {
                colour += 1;
            }
            let c = PALETTE[(colour + PALETTE.len() - 1) % PALETTE.len()];
            for (i, (stable, pts)) in curve.runs.iter().enumerate() {
                let style = if *stable {
                    SeriesStyle::Line
                } else {
                    SeriesStyle::Dashed
                };
                let drawn = draw_curve(&mut chart, pts, style, c)?;
                if i == 0 && !curve.name.is_empty() {
                    name_in_legend(drawn, &curve.name, style, c);
                }
            }
        }
        draw_marks(&mut chart, &self.marks)?;
        legend_box(&mut chart)
    }
}

/// Each kind of bifurcation in black with its symbol, named in the legend.
fn draw_marks<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    marks: &[Marks],
) -> std::result::Result<(), String> {
    let black = RGBColor(0, 0, 0);
    for m in marks {
        let k = m.symbol;
        let square = move |(x, y): (i32, i32)| {
            Rectangle::new([(x - 6, y - 6), (x + 6, y + 6)], black.stroke_width(2))
        };
        let drawn = match k % 5 {
            0 => chart.draw_series(
                m.points
                    .iter()
                    .map(|&p| TriangleMarker::new(p, 7, black.filled())),
            ),
            1 => chart.draw_series(
                m.points
                    .iter()
                    .map(|&p| Circle::new(p, 6, black.stroke_width(2))),
            ),
            2 => chart.draw_series(
                m.points
                    .iter()
                    .map(|&p| Cross::new(p, 6, black.stroke_width(2))),
            ),
            3 => chart.draw_series(m.points.iter().map(|&p| Circle::new(p, 3, black.filled()))),
            _ => chart.draw_series(
                m.points
                    .iter()
                    .map(|&p| EmptyElement::at(p) + square((0, 0))),
            ),
        }
        .map_err(msg)?;
        drawn.label(m.label.as_str()).legend(move |(x, y)| {
            let at = (x + 10, y);
            match k % 5 {
                0 => TriangleMarker::new(at, 7, black.filled()).into_dyn(),
                1 => Circle::new(at, 6, black.stroke_width(2)).into_dyn(),
                2 => Cross::new(at, 6, black.stroke_width(2)).into_dyn(),
                3 => Circle::new(at, 3, black.filled()).into_dyn(),
                _ => square(at).into_dyn(),
            }
        });
    }
    Ok(())
}

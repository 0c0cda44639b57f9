//! What the line and branch plots share: the page with its title, labelled axes and light grid,
//! curves drawn solid, dashed or as dots with their legend keys, and the legend box.

use std::ops::Range;

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{FONT, msg};

/// A chart with `f64` axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    Line,
    Dashed,
    Points,
}

/// Title and axis labels of a chart.
pub(crate) struct Labels<'a> {
    pub title: &'a str,
    pub x: &'a str,
    pub y: &'a str,
}

/// A white page with the title, and axes over `x` by `y` with their labels and a light grid.
pub(crate) fn frame<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    labels: &Labels,
    x: Range<f64>,
    y: Range<f64>,
) -> Result<Chart<'a, DB>, String> {
    root.fill(&WHITE).map_err(msg)?;
    let mut chart = ChartBuilder::on(root)
        .caption(labels.title, (FONT, 24))
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(msg)?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(msg)?;
    Ok(chart)
}

/// Draw `points` in colour `c` as `style`; the result takes the series' legend entry.
pub(crate) fn draw_curve<'c, 'a, DB: DrawingBackend + 'a>(
    chart: &'c mut Chart<'a, DB>,
    points: &[(f64, f64)],
    style: SeriesStyle,
    c: RGBColor,
) -> Result<&'c mut SeriesAnno<'a, DB>, String> {
    let points = points.iter().copied();
    match style {
        SeriesStyle::Line => chart.draw_series(LineSeries::new(points, c.stroke_width(2))),
        SeriesStyle::Dashed => {
            chart.draw_series(DashedLineSeries::new(points, 8, 5, c.stroke_width(2)))
        }
        SeriesStyle::Points => chart.draw_series(points.map(|p| Circle::new(p, 3, c.filled()))),
    }
    .map_err(msg)
}

/// Name a series drawn by [`draw_curve`] in the legend, with a key of its colour: a dot for
/// points, a solid line otherwise.
pub(crate) fn name_in_legend<DB: DrawingBackend>(
    series: &mut SeriesAnno<DB>,
    name: &str,
    style: SeriesStyle,
    c: RGBColor,
) {
    let series = series.label(name);
    if style == SeriesStyle::Points {
        series.legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
    } else {
        series.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
}

/// The legend box, top right.
pub(crate) fn legend_box<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(msg)
}

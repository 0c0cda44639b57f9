//! A heat map of a value over a rectangular (x, y) grid with a colour bar.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{FONT, Figure, extent, msg, viridis};

/// `z[ix * y.len() + iy]` over the grid `x` by `y` (cell edges halfway between grid values).
pub struct HeatMap<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub z_label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub z: &'a [f64],
    /// Cells (indexed as `z`) whose steady-state verdict is not `periodic` (not settled or not
    /// periodic, docs/verdict.md): each gets a red dot, and the figure a legend line saying so.
    /// Empty: none marked.
    pub unsteady: &'a [bool],
    /// Points `(x, y)` to mark with a white ring and their legend line (a phase map's optimal
    /// sets). Empty: none.
    pub marks: &'a [(f64, f64)],
    pub marks_legend: &'a str,
}

/// The ring on a marked point: white on the viridis ramp, with a black edge.
const MARK_RADIUS: i32 = 7;

/// The mark on a cell whose steady state is not periodic: a colour outside the viridis ramp.
pub const UNSTEADY_MARK: RGBColor = RGBColor(230, 20, 20);
/// The legend line beside a dot of the mark.
pub const UNSTEADY_LEGEND: &str =
    "steady state not periodic: not settled or not periodic (see the verdict column of the CSV)";

/// Cell edges of grid values `v` (halfway between neighbours, half a step beyond the ends).
fn edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    if n == 1 {
        let h = 0.5 * v[0].abs().max(1e-3);
        return vec![v[0] - h, v[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    for i in 0..n - 1 {
        e.push(0.5 * (v[i] + v[i + 1]));
    }
    e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    e
}

impl Figure for HeatMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w.saturating_sub(140));
        let marked = |k: usize| self.unsteady.get(k).copied().unwrap_or(false);
        let any_marked = (0..self.z.len()).any(marked);
        // a strip below the map for the mark's legend
        let (_, h) = main.dim_in_pixel();
        let (main, legend) = main.split_vertically(if any_marked { h - 24 } else { h });
        let (zlo, zhi) = extent(self.z.iter().copied());
        let (xe, ye) = (edges(self.x), edges(self.y));
        let mut chart = ChartBuilder::on(&main)
            .caption(&self.title, (FONT, 24))
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])
            .map_err(msg)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .draw()
            .map_err(msg)?;
        let ny = self.y.len();
        chart
            .draw_series((0..self.x.len()).flat_map(|ix| {
                let (xe, ye) = (&xe, &ye);
                (0..ny).map(move |iy| {
                    let t = (self.z[ix * ny + iy] - zlo) / (zhi - zlo);
                    Rectangle::new(
                        [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                        viridis(t).filled(),
                    )
                })
            }))
            .map_err(msg)?;
        if any_marked {
            chart
                .draw_series((0..self.z.len()).filter(|&k| marked(k)).map(|k| {
                    let (ix, iy) = (k / ny, k % ny);
                    let centre = (self.x[ix], self.y[iy]);
                    Circle::new(centre, 4, UNSTEADY_MARK.filled())
                }))
                .map_err(msg)?;
            legend
                .draw(&Circle::new((96, 8), 4, UNSTEADY_MARK.filled()))
                .map_err(msg)?;
            legend
                .draw_text(
                    UNSTEADY_LEGEND,
                    &TextStyle::from((FONT, 15).into_font()).color(&BLACK),
                    (104, 0),
                )
                .map_err(msg)?;
        }
        if !self.marks.is_empty() {
            chart
                .draw_series(
                    self.marks
                        .iter()
                        .map(|&p| Circle::new(p, MARK_RADIUS, WHITE.stroke_width(3))),
                )
                .map_err(msg)?;
            chart
                .draw_series(
                    self.marks
                        .iter()
                        .map(|&p| Circle::new(p, MARK_RADIUS + 2, BLACK.stroke_width(1))),
                )
                .map_err(msg)?;
            if !self.marks_legend.is_empty() {
                main.draw_text(
                    &format!("o  {}", self.marks_legend),
                    &TextStyle::from((FONT, 15).into_font()).color(&BLACK),
                    (96, 40),
                )
                .map_err(msg)?;
            }
        }
        // colour bar
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(60)
            .margin_bottom(70)
            .margin_right(15)
            .y_label_area_size(75)
            .caption(&self.z_label, (FONT, 16))
            .build_cartesian_2d(0.0..1.0, zlo..zhi)
            .map_err(msg)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style((FONT, 14))
            .draw()
            .map_err(msg)?;
        let steps = 128;
        cb.draw_series((0..steps).map(|k| {
            let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, zlo + a * (zhi - zlo)), (1.0, zlo + b * (zhi - zlo))],
                viridis(0.5 * (a + b)).filled(),
            )
        }))
        .map_err(msg)?;
        Ok(())
    }
}

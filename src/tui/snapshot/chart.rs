//! The focused pane's data as a PNG through the plotting module: the time response, the
//! spectrum, the RMS-vs-phase curve or the map as a heat map. Any other pane (or one with
//! nothing to chart yet) gives the reason instead.

use std::path::Path;
use std::sync::Arc;

use super::super::results::MapView;
use super::super::state::State;
use super::super::view::Pane;
use super::super::worker::sim::{LiveSample, Measured};
use crate::sweep::PhaseSweep;

/// The data of the focused pane, taken when the key is pressed (shared, not copied).
#[derive(Debug, Clone)]
pub enum ChartData {
    /// The time response's window from `start` (stage-I cycles), with the displacements too
    /// when they are shown.
    Time {
        history: Arc<Vec<LiveSample>>,
        start: f64,
        displacement: bool,
    },
    Spectrum(Arc<Measured>),
    Rms(Arc<PhaseSweep>),
    /// The map of stage `quantity`'s RMS, complete.
    Map {
        map: Box<MapView>,
        quantity: usize,
    },
    /// Why the focused pane has no chart.
    Nothing(String),
}

/// Why no PNG was written (a pane without chartable data, or a failed write).
#[derive(Debug, Clone, PartialEq)]
pub struct NoChart(pub String);

impl ChartData {
    /// The data of `s`'s focused pane.
    pub fn of(s: &State) -> ChartData {
        let nothing = |why: &str| ChartData::Nothing(why.to_string());
        let v = &s.view;
        match v.focus {
            Pane::Time => match &s.results.live {
                Some(live) if !live.history.is_empty() => ChartData::Time {
                    history: live.history.clone(),
                    start: (live.cycles - v.window_cycles as f64).max(0.0),
                    displacement: v.show_displacement,
                },
                _ => nothing("the time response has no samples yet"),
            },
            Pane::Spectrum => match s.results.live.as_ref().and_then(|l| l.measured.clone()) {
                Some(m) => ChartData::Spectrum(m),
                None => nothing("the spectrum waits for the first record window"),
            },
            Pane::Rms => match &s.results.sweep.result {
                Some(r) => ChartData::Rms(r.clone()),
                None => nothing("the phase sweep has not finished a pass yet"),
            },
            Pane::Map if v.branch_shown => nothing("the branch view has no chart; the SVG has it"),
            Pane::Map if !s.results.map.complete => nothing("the map is not complete yet"),
            Pane::Map => ChartData::Map {
                map: Box::new(s.results.map.clone()),
                quantity: v.quantity,
            },
            Pane::Phasing | Pane::Params | Pane::Theory => {
                nothing("the focused pane has no chart data (focus time, spectrum, RMS or map)")
            }
        }
    }
}

/// Draw `data` into `path` (atomically), its title starting with `name` (the gear set and the
/// operating point).
#[cfg(feature = "plot")]
pub fn write_png(data: &ChartData, name: &str, path: &Path) -> Result<(), NoChart> {
    use super::super::stage::{STAGES, displacement, quantity, sweep_curves};
    use crate::plot::{HeatMap, LinePlot, Series, SeriesStyle, save_as};
    let failed = |e: crate::Error| NoChart(format!("writing it failed: {e}"));
    let line = |title: String, x: &str, y: &str, series: Vec<Series>| LinePlot {
        title,
        x_label: x.into(),
        y_label: y.into(),
        series,
        markers: Vec::new(),
        y_range: None,
    };
    let curve = |name: String, points: Vec<(f64, f64)>, colour: usize| Series {
        name,
        points,
        style: SeriesStyle::Line,
        colour,
    };
    match data {
        ChartData::Time {
            history,
            start,
            displacement: with_u,
        } => {
            let shown: Vec<&LiveSample> = history.iter().filter(|x| x.cycles >= *start).collect();
            let pts =
                |f: &dyn Fn(&LiveSample) -> f64| shown.iter().map(|x| (x.cycles, f(x))).collect();
            let mut series: Vec<Series> = (0..STAGES)
                .map(|j| curve(quantity(j), pts(&|x| x.velocity[j]), j))
                .collect();
            if *with_u {
                series.extend(
                    (0..STAGES)
                        .map(|j| curve(displacement(j), pts(&|x| x.displacement[j]), STAGES + j)),
                );
            }
            let title = format!("{name}: time response");
            save_as(
                path,
                &line(title, "t [stage-I mesh cycles]", "dimensionless", series),
            )
            .map_err(failed)
        }
        ChartData::Spectrum(m) => {
            // the pane's log scale: log10 of the amplitude, the silent bins left out
            let series = m
                .spectrum
                .iter()
                .enumerate()
                .map(|(j, sp)| {
                    let pts = sp
                        .order
                        .iter()
                        .zip(&sp.amplitude)
                        .filter(|(_, a)| **a > 0.0)
                        .map(|(o, a)| (*o, a.log10()))
                        .collect();
                    curve(quantity(j), pts, j)
                })
                .collect();
            let title = format!("{name}: amplitude spectrum (Hann window)");
            save_as(
                path,
                &line(
                    title,
                    "order [stage-I mesh orders]",
                    "log10 amplitude",
                    series,
                ),
            )
            .map_err(failed)
        }
        ChartData::Rms(r) => {
            let series = sweep_curves(r)
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    curve(
                        format!("RMS {}", quantity(j)),
                        r.phase.iter().copied().zip(c.rms.iter().copied()).collect(),
                        j,
                    )
                })
                .collect();
            let title = format!("{name}: RMS vs phase");
            save_as(
                path,
                &line(
                    title,
                    "phase phi [stage-II mesh cycles]",
                    "RMS (dimensionless)",
                    series,
                ),
            )
            .map_err(failed)
        }
        ChartData::Map { map, quantity: j } => {
            let z: Vec<f64> = map
                .cells
                .iter()
                .map(|c| c.map_or(f64::NAN, |r| r[*j]))
                .collect();
            let q = quantity(*j);
            save_as(
                path,
                &HeatMap {
                    title: format!("{name}: RMS of {q} over (Omega, phi)"),
                    x_label: "Omega (dimensionless)".into(),
                    y_label: "phase phi [stage-II mesh cycles]".into(),
                    z_label: format!("RMS {q}"),
                    x: &map.omegas,
                    y: &map.phases,
                    z: &z,
                    unsteady: &map.unsteady,
                    marks: &[],
                    marks_legend: "",
                },
            )
            .map_err(failed)
        }
        ChartData::Nothing(why) => Err(NoChart(why.clone())),
    }
}

#[cfg(not(feature = "plot"))]
pub fn write_png(data: &ChartData, _name: &str, _path: &Path) -> Result<(), NoChart> {
    match data {
        ChartData::Nothing(why) => Err(NoChart(why.clone())),
        _ => Err(NoChart("this build has no plots (feature `plot`)".into())),
    }
}

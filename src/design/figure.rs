//! A top set's figure: the judged RMS over the band, its max and min over phi, at the best
//! phase, and the worst response the spread starts reached there, in m/s (feature `plot`).

use super::evaluate::{BandPoint, Coexisting, SetEvaluation};
use super::output::{response, teeth_text};
use super::search::SetOutcome;
use super::spec::{BandUnit, Search};
use crate::plot::{LinePlot, Series, SeriesStyle};

/// The band axis of a set's figure: its label and the set's band points in the band's unit.
fn figure_axis(search: &Search, e: &SetEvaluation) -> (&'static str, Vec<f64>) {
    match search.spec.band.unit {
        BandUnit::Omega => ("Omega (stage-I mesh frequency / omega_n)", e.omegas.clone()),
        BandUnit::Rpm => ("input speed [rpm]", search.band_values()),
        BandUnit::MeshHz => ("stage-I mesh frequency [Hz]", search.band_values()),
    }
}

/// The figure of an evaluated `outcome`.
pub fn band_figure(search: &Search, outcome: &SetOutcome, e: &SetEvaluation) -> LinePlot {
    let units = search.units(&outcome.teeth, e.wn);
    let j = search.rules.stage.index();
    let (x_label, x) = figure_axis(search, e);
    let series = |name: &str, colour, style, f: &dyn Fn(&BandPoint) -> f64| Series {
        name: name.into(),
        points: x
            .iter()
            .zip(&e.band)
            .map(|(&x, p)| (x, units.velocity_m_per_s(f(p))))
            .collect(),
        style,
        colour,
    };
    let mut all = vec![
        series("max over phi", 1, SeriesStyle::Dashed, &|p| p.max[j]),
        series("min over phi", 2, SeriesStyle::Dashed, &|p| p.min[j]),
        series("at the best phase", 0, SeriesStyle::Line, &|p| p.at_best[j]),
    ];
    if matches!(
        e.coexisting,
        Coexisting::Found { .. } | Coexisting::NotFound { .. }
    ) {
        all.push(series(
            "at the best phase, the worst response of the spread starts",
            3,
            SeriesStyle::Points,
            &|p| p.worse_at_best,
        ));
    }
    LinePlot {
        title: format!(
            "z = {}: RMS {} over the band",
            teeth_text(&outcome.teeth),
            response(search)
        ),
        x_label: x_label.into(),
        y_label: format!("RMS {} [m/s]", response(search)),
        series: all,
        markers: Vec::new(),
        y_range: None,
    }
}

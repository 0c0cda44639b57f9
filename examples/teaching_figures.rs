//! The figures of docs/teaching.md: for a gear set at one speed, the RMS of both stages over the
//! phasing range with backlash and with the linear contact law, beside the linear picture's
//! shaft torque (docs/teaching.md, "Why one phase is quieter"), each curve over its own mean so
//! that their variations compare.
//!
//! `cargo run --release --example teaching_figures -- ratio1 0.8 docs/figures/teaching_ratio1.png`

use std::path::Path;

use gearphase::params::ContactLaw;
use gearphase::plot::{LinePlot, Series, SeriesStyle, save_as};
use gearphase::solve::Cancel;
use gearphase::stage::Stage;
use gearphase::stiffness::harmonics::ShaftExcitation;
use gearphase::sweep::{GridCell, phase_sweep};
use gearphase::{GearTrainParams, Model, SolveSettings};

/// `points` over their own mean.
fn relative(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let mean = points.iter().map(|p| p.1).sum::<f64>() / points.len() as f64;
    points.into_iter().map(|(x, y)| (x, y / mean)).collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [preset, omega, out] = &args[..] else {
        return Err("usage: teaching_figures PRESET OMEGA OUT.png".into());
    };
    let omega: f64 = omega.parse()?;
    let mut series = Vec::new();
    let quiet = |_: &GridCell, _: usize, _: usize| {};
    for (law, style) in [
        (ContactLaw::Backlash, SeriesStyle::Line),
        (ContactLaw::Linear, SeriesStyle::Dashed),
    ] {
        let params = GearTrainParams {
            contact: law,
            ..GearTrainParams::preset(preset)?
        };
        let model = Model::new(&params)?;
        let sweep = phase_sweep(
            &model,
            omega,
            48,
            0.01,
            &SolveSettings::default(),
            &Cancel::new(),
            &quiet,
        )?;
        for (j, stage) in [Stage::I, Stage::II].into_iter().enumerate() {
            let points = sweep
                .phase
                .iter()
                .copied()
                .zip(sweep.rms[stage].iter().copied());
            series.push(Series {
                name: format!("u{}' {law}", 2 * j + 1),
                points: relative(points.collect()),
                style,
                colour: j,
            });
        }
        if law == ContactLaw::Backlash {
            let ex = ShaftExcitation::new(
                [&model.stairs[0], &model.stairs[1]],
                model.teeth[Stage::I].driven,
                model.teeth[Stage::II].driver,
            );
            let (curve, _) = ex.curve(model.phasing.phase_range(), 240);
            series.push(Series {
                name: "shaft torque, linear picture".into(),
                points: relative(curve),
                style: SeriesStyle::Line,
                colour: 2,
            });
        }
    }
    let fig = LinePlot {
        title: format!("{preset} at Omega {omega}: RMS over phase, each over its mean"),
        x_label: "phase phi [stage-II mesh cycles]".into(),
        y_label: "RMS / mean over phase".into(),
        series,
        markers: Vec::new(),
        y_range: None,
    };
    save_as(Path::new(out), &fig)?;
    Ok(())
}

//! A gear set of one's own: tooth counts, module and load set in code, validated, then the
//! steady state at a few speeds with its verdicts (impact regime, periodic or not).
//!
//! `cargo run --release --example custom_gear_set`

use gearphase::stage::{Pair, Stage};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

fn main() -> gearphase::Result<()> {
    let params = GearTrainParams {
        name: "14/28/21/42".into(),
        // stage I: gear 1 (14 teeth) drives gear 2 (28); stage II: 21 drives 42
        teeth: [Pair::new(14, 28), Pair::new(21, 42)].into(),
        module_mm: 2.5,
        face_width_mm: 15.0,
        torque_out_nm: 250.0,
        ..GearTrainParams::default()
    };
    params.validate()?;
    let model = Model::new(&params)?;
    for warning in &model.warnings {
        eprintln!("warning: {}", warning.message);
    }

    let settings = SolveSettings::default();
    println!("Omega   RMS u1'   RMS u3'   stage I / stage II       periodic");
    for omega in [0.4, 0.6, 0.8, 1.0] {
        let ss = steady_state(&model, OperatingPoint::new(omega, 0.0), &settings)?.state;
        println!(
            "{omega:<7} {:<9.5} {:<9.5} {:<24} {}",
            ss.rms[Stage::I],
            ss.rms[Stage::II],
            format!("{} / {}", ss.impact[Stage::I], ss.impact[Stage::II]),
            ss.periodic
        );
    }
    Ok(())
}

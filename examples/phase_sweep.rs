//! The phase sweep at one speed: the RMS of both stages' mesh velocity over the whole phasing
//! range, and the optimal phases the rule of docs/model.md section 5 finds in it.
//!
//! `cargo run --release --example phase_sweep`

use gearphase::solve::Cancel;

use gearphase::sweep::{GridCell, phase_sweep};
use gearphase::{GearTrainParams, Model, SolveSettings};

fn main() -> gearphase::Result<()> {
    let model = Model::new(&GearTrainParams::preset("ratio1")?)?;
    let cancel = Cancel::new();
    let quiet = |_: &GridCell, _: usize, _: usize| {};
    let omega = 0.6;
    let sweep = phase_sweep(
        &model,
        omega,
        41,
        0.01,
        &SolveSettings::default(),
        &cancel,
        &quiet,
    )?;

    println!(
        "Omega {omega}: phase range [0, {}) stage-II mesh cycles",
        sweep.phase_range
    );
    for (stage, worth) in sweep.worth.enumerate() {
        println!(
            "stage {stage}: RMS {:.4} .. {:.4} over phi; the best phase {:.4} lowers it by {:.1} %",
            worth.rms_min, worth.rms_max, worth.best_phase, worth.reduction_percent
        );
        if worth.no_effect {
            println!("  the phase has no effect (max - min below the tolerance)");
        }
        for opt in &worth.optimal {
            println!(
                "  optimal phi {:.4}: RMS {:.4} (depth {:.4})",
                opt.phase, opt.rms, opt.depth
            );
        }
    }
    Ok(())
}

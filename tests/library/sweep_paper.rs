//! The paper's findings on the three presets, with the optimal-phase machinery.

use gearphase::solve::Cancel;

use gearphase::sweep::{Direction, Mode, SweepPlan, SweepRow, optimal_distribution, run_sweep};
use gearphase::{GearTrainParams, Model, SolveSettings};

fn model(name: &str) -> Model {
    Model::new(&GearTrainParams::preset(name).unwrap()).unwrap()
}

#[test]
fn ratio1_and_ratio3_share_phasing_range_and_system_period_ratio2_does_not() {
    // hand values: g = gcd(z2, z3); range g/z2; period z2/g stage-I cycles
    let (r1, r2, r3) = (model("ratio1"), model("ratio2"), model("ratio3"));
    assert_eq!(r1.phasing.phase_range(), 12.0 / 24.0);
    assert_eq!(r3.phasing.phase_range(), 12.0 / 24.0);
    assert_eq!(r2.phasing.phase_range(), 1.0 / 25.0);
    assert_eq!(r1.phasing.system_period_cycles(), 2);
    assert_eq!(r3.phasing.system_period_cycles(), 2);
    assert_eq!(r2.phasing.system_period_cycles(), 25);
}

/// Mean over the band of `(max - min) / mean` of RMS u1' over the complete phasing range.
fn phase_effect(name: &str) -> f64 {
    let m = model(name);
    let s = SolveSettings {
        transient_cycles: 100,
        record_cycles: 50,
        steps_per_cycle: 128,
        samples_per_cycle: 64,
        ..SolveSettings::default()
    };
    let plan = SweepPlan {
        omegas: (0..13).map(|i| 0.3 + 0.1 * i as f64).collect(),
        phases: m.phasing.grid(8),
        mode: Mode::Independent,
    };
    let none = |_: &[SweepRow], _: u64, _: u64| {};
    let rows = run_sweep(&m, &plan, &s, Vec::new(), &Cancel::new(), &none).unwrap();
    let d = optimal_distribution(
        &rows,
        &plan.omegas,
        &plan.phases,
        m.phasing.phase_range(),
        Direction::Independent,
        gearphase::stage::Stage::I,
        0.01,
    )
    .unwrap();
    d.per_omega
        .iter()
        .map(|p| (p.worth.rms_max - p.worth.rms_min) / p.worth.rms_mean)
        .sum::<f64>()
        / d.per_omega.len() as f64
}

#[test]
fn phase_changes_rms_far_less_for_coprime_ratio2_than_for_ratio1_and_ratio3() {
    let (e1, e2, e3) = (
        phase_effect("ratio1"),
        phase_effect("ratio2"),
        phase_effect("ratio3"),
    );
    assert!(e2 < 0.5 * e1, "ratio2 {e2} vs ratio1 {e1}");
    assert!(e2 < 0.5 * e3, "ratio2 {e2} vs ratio3 {e3}");
}

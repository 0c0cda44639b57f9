//! The one steady-state verdict (docs/verdict.md) on ratio1's known cases, checked against
//! the time series itself and against a longer run, and through `simulate`.

use std::process::Command;

use gearphase::measure::{SteadyState, Verdict, steady_verdict};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

fn run(omega: f64, phase: f64, transient: u32, keep_series: bool) -> SteadyState {
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let settings = SolveSettings {
        transient_cycles: transient,
        keep_series,
        // the verdict of a march of that transient (auto, the default, lengthens it)
        steady: gearphase::solve::Steady::March,
        ..SolveSettings::default()
    };
    steady_state(&model, OperatingPoint::new(omega, phase), &settings)
        .unwrap()
        .state
}

/// Largest |u1'(t + lag) - u1'(t)| over the record, relative to the largest |u1'|.
fn series_mismatch(s: &SteadyState, lag_cycles: usize) -> f64 {
    let series = s.series.as_ref().unwrap();
    let u1dot = series.mesh_velocity(gearphase::stage::Stage::I);
    let lag = lag_cycles * series.samples_per_cycle as usize;
    let scale = u1dot.iter().map(|v| v.abs()).fold(0.0, f64::max);
    (0..u1dot.len() - lag)
        .map(|i| (u1dot[i + lag] - u1dot[i]).abs() / scale)
        .fold(0.0, f64::max)
}

/// ratio1, Omega 0.8, phi 0.1: after the default 300 cycles the record halves agree to 6e-7
/// (the old halves test said periodic) but the Poincare section still drifts; 3000 cycles show
/// the orbit it drifts to. The verdict must say "not settled" and suggest a transient that
/// does settle it.
#[test]
fn a_short_transient_is_named_not_settled_and_its_hint_settles_it() {
    let short = run(0.8, 0.1, 300, false);
    assert!(short.periodic, "the halves test passes here");
    let v = steady_verdict(&short);
    assert_eq!(v.verdict, Verdict::NotSettled, "{v:?}");
    assert_eq!(v.period_mesh_cycles, None);
    let suggested = v.suggested_transient_cycles.expect("a suggestion");
    assert!(suggested > 300 && suggested <= 3000, "{suggested}");
    assert!(
        v.hints().contains(&gearphase::error::Hint::Transient {
            cycles: suggested,
            at_least: false
        }),
        "{:?}",
        v.hints()
    );

    let long = steady_verdict(&run(0.8, 0.1, 3000, false));
    assert_eq!(long.verdict, Verdict::Periodic);
    assert_eq!(long.period_mesh_cycles, Some(2));
    let followed = steady_verdict(&run(0.8, 0.1, suggested as u32, false));
    assert_eq!(
        followed.verdict,
        Verdict::Periodic,
        "after the hint: {followed:?}"
    );
}

/// ratio1, Omega 0.8, phi 0: a period-doubled response, period 4 stage-I mesh cycles (two
/// system periods of 2). Checked on the time series: u1' repeats after 4 cycles to rounding
/// but not after 2.
#[test]
fn a_period_doubled_response_is_named_period_four() {
    let s = run(0.8, 0.0, 300, true);
    let v = steady_verdict(&s);
    assert_eq!(v.verdict, Verdict::Periodic, "{v:?}");
    assert_eq!(v.period_mesh_cycles, Some(4));
    assert_eq!(s.system_period_cycles, 2);
    assert!(series_mismatch(&s, 4) < 1e-8, "{}", series_mismatch(&s, 4));
    assert!(series_mismatch(&s, 2) > 1e-2, "{}", series_mismatch(&s, 2));
}

/// ratio1, Omega 2.0, phi 0: no period after 300 nor after 3000 cycles, and the mismatch does
/// not shrink with the transient: not periodic (quasi-periodic or chaotic).
#[test]
fn a_response_without_period_is_named_not_periodic() {
    let short = steady_verdict(&run(2.0, 0.0, 300, true));
    let long_state = run(2.0, 0.0, 3000, true);
    let long = steady_verdict(&long_state);
    for v in [short, long] {
        assert_eq!(v.verdict, Verdict::NotPeriodic, "{v:?}");
        assert_eq!(v.period_mesh_cycles, None);
        assert!(v.caveat().unwrap().contains("average"));
        assert_eq!(v.hints(), [gearphase::error::Hint::LongerRecord]);
    }
    assert!(
        long.mismatch > 0.5 * short.mismatch,
        "{long:?} vs {short:?}"
    );
    // the series itself repeats after no lag up to 8 system periods
    for lag in (2..=16).step_by(2) {
        assert!(series_mismatch(&long_state, lag) > 1e-3, "lag {lag}");
    }
}

/// `simulate` prints one verdict, in text and JSON, with the hint; no second, contradicting one.
#[test]
fn simulate_prints_one_verdict_with_its_hint() {
    let bin = env!("CARGO_BIN_EXE_gearphase");
    // marching: auto, the default, settles this one (it shoots the orbit)
    let args = [
        "simulate", "--omega", "0.8", "--phase", "0.1", "--steady", "march",
    ];
    let text = Command::new(bin).args(args).output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("NOT SETTLED"), "{text}");
    assert!(text.contains("raise --transient-cycles"), "{text}");
    assert!(!text.contains("periodic (halves"), "{text}");
    assert!(!text.contains("no repetition"), "{text}");
    let out = Command::new(bin).args(args).arg("--json").output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verdict"], "not-settled");
    assert!(v["period_mesh_cycles"].is_null());
    assert_eq!(v["periodic"], false);
    assert!(
        v["verdict_hint"]
            .as_str()
            .unwrap()
            .contains("--transient-cycles")
    );
    let out = Command::new(bin)
        .args(["simulate", "--omega", "0.8", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verdict"], "periodic");
    assert_eq!(v["period_mesh_cycles"], 4);
    assert!(v["verdict_hint"].is_null());
}

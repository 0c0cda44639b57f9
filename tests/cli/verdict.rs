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

/// The set 19/48/17/53 (module 3.2 mm, face width 16 mm): its system period is 48 stage-I
/// cycles, so a default record (240 cycles) holds a 5-point Poincare section.
fn coprime() -> Model {
    let mut p = GearTrainParams::load("defaults").unwrap();
    p.teeth = gearphase::stage::PerStage::from_gears(vec![19, 48, 17, 53]).unwrap();
    p.module_mm = 3.2;
    p.face_width_mm = 16.0;
    Model::new(&p).unwrap()
}

fn coprime_run(
    omega: f64,
    phase: f64,
    transient: u32,
    record: u32,
    steady: gearphase::solve::Steady,
) -> SteadyState {
    let settings = SolveSettings {
        transient_cycles: transient,
        record_cycles: record,
        steady,
        ..SolveSettings::default()
    };
    steady_state(&coprime(), OperatingPoint::new(omega, phase), &settings)
        .unwrap()
        .state
}

/// Omega 2.3, phi 0: a slow spiral into a stable period-48 orbit (largest multiplier 0.95 per
/// system period): the mismatch rises and falls within a 16-point section after 3360 cycles,
/// which the quarter-by-quarter test read as not periodic. A 30 000-cycle march repeats with
/// period 48, so the short section must not say "not periodic"; so few points fit a spiral and
/// a quasi-periodic curve alike, so it says "undetermined".
#[test]
fn a_slow_spiral_on_a_short_section_is_not_called_not_periodic() {
    use gearphase::solve::Steady::March;
    let v = steady_verdict(&coprime_run(2.3, 0.0, 3360, 768, March));
    assert_eq!(v.verdict, Verdict::Undetermined, "{v:?}");
    let long = steady_verdict(&coprime_run(2.3, 0.0, 30_000, 960, March));
    assert_eq!(long.verdict, Verdict::Periodic, "{long:?}");
    assert_eq!(long.period_mesh_cycles, Some(48));
}

/// Omega 1.86, phi 0: by default (auto) not "not periodic", which 5000 cycles contradict; a
/// 5-point section that neither repeats nor decays is "undetermined" when marched.
#[test]
fn a_short_section_says_undetermined_and_auto_lengthens_it() {
    use gearphase::solve::Steady::{Auto, March};
    let short = coprime_run(1.86, 0.0, 3360, 240, March);
    assert_eq!(short.poincare.len(), 5);
    let v = steady_verdict(&short);
    assert_eq!(v.verdict, Verdict::Undetermined, "{v:?}");
    assert!(v.caveat().unwrap().contains("too few system periods"));
    let by_default = steady_verdict(&coprime_run(1.86, 0.0, 300, 200, Auto));
    assert_ne!(by_default.verdict, Verdict::NotPeriodic, "{by_default:?}");
    assert_ne!(by_default.verdict, Verdict::Undetermined, "{by_default:?}");
    let long = steady_verdict(&coprime_run(1.86, 0.0, 5000, 960, March));
    assert_eq!(long.verdict, Verdict::Periodic, "{long:?}");
}

/// Omega 1.3, phi 0 repeats with period 96 cycles (two system periods): records asked for 5
/// and 6 system periods (240, 288 cycles) are both taken over whole periods of the response,
/// and their RMS equals a 10-period record after a long march (not the partial window's,
/// which differed by 1.7e-3).
#[test]
fn the_record_covers_whole_periods_so_the_rms_does_not_depend_on_its_length() {
    use gearphase::solve::Steady::March;
    let reference = coprime_run(1.3, 0.0, 5000, 960, March);
    assert_eq!(steady_verdict(&reference).period_mesh_cycles, Some(96));
    for record in [240, 288] {
        let s = coprime_run(1.3, 0.0, 3000, record, March);
        let v = steady_verdict(&s);
        assert_eq!(v.period_mesh_cycles, Some(96), "record {record}");
        assert_eq!(
            s.record_cycles % 96,
            0,
            "record {record}: {}",
            s.record_cycles
        );
        for (a, b) in s.rms.iter().zip(reference.rms.iter()) {
            assert!((a - b).abs() <= 1e-9 * b, "record {record}: {a} vs {b}");
        }
    }
}

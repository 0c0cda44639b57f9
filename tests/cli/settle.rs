//! The settled answer by default (`--steady auto`) against marching much longer, which `auto`
//! does not use: a sample of the cells of scripts/steady_evidence.py (the compare maps, Omega
//! 0.1:2.5:121, phi full:26), cheap enough for the suite; the whole count is in docs/orbits.md.

use crate::cli_support::{gearphase, json};

use gearphase::measure::{SteadyState, Verdict, steady_verdict};
use gearphase::model::Model;
use gearphase::stage::PerStage;
use gearphase::steady::SteadyPath;
use gearphase::{GearTrainParams, OperatingPoint, SolveSettings, steady_state};

/// The long march of the evidence [stage-I cycles].
const LONG: u32 = 5000;

fn preset(name: &str) -> Model {
    Model::new(&GearTrainParams::load(name).unwrap()).unwrap()
}

/// The set 19/48/17/53, module 3.2 mm, face width 16 mm, the rest the defaults.
fn coprime() -> Model {
    let mut p = GearTrainParams::load("defaults").unwrap();
    p.teeth = PerStage::from_gears(vec![19, 48, 17, 53]).unwrap();
    p.module_mm = 3.2;
    p.face_width_mm = 16.0;
    Model::new(&p).unwrap()
}

fn marched(model: &Model, op: OperatingPoint, transient: u64) -> SteadyState {
    let settings = SolveSettings {
        transient_cycles: transient as u32,
        steady: gearphase::solve::Steady::March,
        ..SolveSettings::default()
    };
    steady_state(model, op, &settings).unwrap().state
}

fn rel(a: &PerStage<f64>, b: &PerStage<f64>) -> f64 {
    a.stages()
        .map(|j| (a[j] - b[j]).abs() / b[j].abs())
        .fold(0.0, f64::max)
}

/// A cell where the default march (300 + 200 cycles) has not settled: the default (auto) is
/// periodic, and equals the 5000-cycle march to 1e-4 with the same period.
fn settles_as_the_long_march(model: &Model, omega: f64, phase: f64, path: SteadyPath) {
    let op = OperatingPoint::new(omega, phase);
    let short = marched(model, op, 300);
    assert!(
        !steady_verdict(&short).is_periodic(),
        "Omega {omega} phi {phase}: the case needs an unsettled march"
    );
    let got = steady_state(model, op, &SolveSettings::default()).unwrap();
    assert_eq!(
        got.path, path,
        "Omega {omega} phi {phase}: {:?}",
        got.fallback
    );
    let v = steady_verdict(&got.state);
    assert!(v.is_periodic(), "Omega {omega} phi {phase}: {v:?}");
    let long = marched(model, op, LONG as u64);
    let lv = steady_verdict(&long);
    assert_eq!(
        lv.period_mesh_cycles, v.period_mesh_cycles,
        "Omega {omega} phi {phase}"
    );
    let d = rel(&got.state.rms, &long.rms);
    assert!(d <= 1e-4, "Omega {omega} phi {phase}: RMS apart by {d:e}");
}

/// A cell the default calls not periodic: marching ten times longer than the transient that
/// verdict rests on still does not repeat.
fn stays_not_periodic(model: &Model, omega: f64, phase: f64) {
    let op = OperatingPoint::new(omega, phase);
    let got = steady_state(model, op, &SolveSettings::default()).unwrap();
    let v = steady_verdict(&got.state);
    assert_eq!(v.verdict, Verdict::NotPeriodic, "Omega {omega} phi {phase}");
    // the default lengthened the transient tenfold before saying so
    let asked = SolveSettings::default()
        .window(got.state.system_period_cycles)
        .0;
    assert_eq!(
        got.state.transient_cycles,
        10 * asked,
        "Omega {omega} phi {phase}"
    );
    let longer = marched(model, op, 10 * got.state.transient_cycles);
    let lv = steady_verdict(&longer);
    assert!(
        !lv.is_periodic(),
        "Omega {omega} phi {phase}: {lv:?} after {} cycles",
        longer.transient_cycles
    );
}

#[test]
fn ratio1_sample() {
    let m = preset("ratio1");
    // lengthened from 300 cycles until the record repeats
    settles_as_the_long_march(&m, 0.58, 0.1346153846153846, SteadyPath::AutoMarch);
    // shot where marching heads for a stable orbit slowly
    settles_as_the_long_march(&m, 1.28, 0.038461538461538464, SteadyPath::AutoShoot);
    stays_not_periodic(&m, 2.0, 0.11538461538461539);
}

#[test]
fn ratio2_sample() {
    let m = preset("ratio2");
    settles_as_the_long_march(&m, 0.62, 0.03692307692307692, SteadyPath::AutoMarch);
    settles_as_the_long_march(&m, 1.3, 0.024615384615384615, SteadyPath::AutoShoot);
    stays_not_periodic(&m, 0.62, 0.0);
}

#[test]
fn ratio3_sample() {
    let m = preset("ratio3");
    settles_as_the_long_march(&m, 0.66, 0.0, SteadyPath::AutoMarch);
    settles_as_the_long_march(&m, 1.26, 0.4423076923076923, SteadyPath::AutoShoot);
    stays_not_periodic(&m, 1.7, 0.0);
}

#[test]
fn coprime_set_sample() {
    let m = coprime();
    settles_as_the_long_march(&m, 0.32, 0.004807692307692308, SteadyPath::AutoMarch);
    settles_as_the_long_march(&m, 0.78, 0.0, SteadyPath::AutoShoot);
    // short sections are lengthened or undetermined (docs/verdict.md). Omega 2.32, phi 0 was
    // called not periodic; it is a slow approach: marching 30 000 and 60 000 cycles the
    // mismatch still falls (1.7e-3, 1.8e-4). The default's 16-point section fits a spiral,
    // which so few points cannot tell from a quasi-periodic curve: undetermined
    let op = OperatingPoint::new(2.32, 0.0);
    let v = steady_verdict(
        &steady_state(&m, op, &SolveSettings::default())
            .unwrap()
            .state,
    );
    assert_eq!(v.verdict, Verdict::Undetermined, "{v:?}");
    let (a, b) = (marched(&m, op, 30_000), marched(&m, op, 60_000));
    assert!(steady_verdict(&b).mismatch < 0.5 * steady_verdict(&a).mismatch);
}

/// The case: 300 + 200 cycles of marching leave it not periodic-looking; the default
/// shoots the period-48 orbit, whose RMS a 3000-cycle march reaches to 1e-6.
#[test]
fn the_coprime_set_at_omega_1_2_is_periodic_with_period_48_by_default() {
    let m = coprime();
    let op = OperatingPoint::new(1.2, 0.0);
    let got = steady_state(&m, op, &SolveSettings::default()).unwrap();
    let v = steady_verdict(&got.state);
    assert_eq!(v.verdict, Verdict::Periodic, "{v:?}");
    assert_eq!(v.period_mesh_cycles, Some(48));
    let long = marched(&m, op, 3000);
    assert_eq!(steady_verdict(&long).period_mesh_cycles, Some(48));
    assert!(rel(&got.state.rms, &long.rms) <= 1e-6);
    let out = json(&[
        "simulate",
        "--teeth",
        "19,48,17,53",
        "--module-mm",
        "3.2",
        "--face-width-mm",
        "16",
        "--omega",
        "1.2",
        "--json",
    ]);
    assert_eq!(out["verdict"], "periodic");
    assert_eq!(out["period_mesh_cycles"], 48);
}

/// `auto` is the default of every command that takes `--steady`, the dashboard's included,
/// from the one default in the library; `orbit` (which always shoots) takes `march` only.
#[test]
fn every_command_defaults_to_auto() {
    let default_of = |cmd: &str| {
        let out = gearphase(&[cmd, "--help"]);
        let help = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = help.lines().collect();
        let at = lines.iter().position(|l| l.contains("--steady <")).unwrap();
        // the option's help, short (one line) or long (the lines up to the next option)
        let text: String = lines[at..]
            .iter()
            .take_while(|l| !l.trim_start().starts_with("--") || l.contains("--steady <"))
            .copied()
            .collect();
        text.split("[default: ")
            .nth(1)
            .unwrap()
            .split(']')
            .next()
            .unwrap()
            .to_string()
    };
    for cmd in [
        "simulate",
        "phase-sweep",
        "sweep",
        "optimal",
        "compare",
        "tui",
        "spectrum",
    ] {
        assert_eq!(default_of(cmd), "auto", "{cmd}");
    }
    assert_eq!(default_of("orbit"), "march");
}

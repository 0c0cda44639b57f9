//! Steady states by shooting (`--steady shoot|auto`) against marching, which the shooting does
//! not use beyond its short transient: the same RMS where marching settles on a periodic orbit,
//! marching's own result where `auto` falls back, and the flag through every front end.

use crate::cli_support::{gearphase, json};
use gearphase::stage::PerStage;

use gearphase::measure::steady_verdict;
use gearphase::model::Model;
use gearphase::solve::{Engine, Steady};
use gearphase::steady::{SteadyOutcome, SteadyPath};
use gearphase::sweep::{Direction, SweepRow, parse_csv, sweep_header, write_csv};
use gearphase::{GearTrainParams, OperatingPoint, SolveSettings, steady_state};

fn ratio1() -> Model {
    Model::new(&GearTrainParams::load("ratio1").unwrap()).unwrap()
}

fn with(model: &Model, omega: f64, steady: Steady) -> SteadyOutcome {
    let settings = SolveSettings {
        steady,
        ..SolveSettings::default()
    };
    steady_state(model, OperatingPoint::new(omega, 0.0), &settings).unwrap()
}

fn marched(model: &Model, omega: f64) -> gearphase::measure::SteadyState {
    steady_state(
        model,
        OperatingPoint::new(omega, 0.0),
        &SolveSettings::default().marching(),
    )
    .unwrap()
    .state
}

/// Marching with a `transient`-cycle transient, the rest of the settings default.
fn marched_for(
    model: &Model,
    op: OperatingPoint,
    transient: u64,
) -> gearphase::measure::SteadyState {
    let settings = SolveSettings {
        transient_cycles: transient as u32,
        steady: Steady::March,
        ..SolveSettings::default()
    };
    steady_state(model, op, &settings).unwrap().state
}

fn assert_same_rms(a: &PerStage<f64>, b: &PerStage<f64>, tol: f64) {
    for stage in a.stages() {
        let rel = (a[stage] - b[stage]).abs() / b[stage].abs();
        assert!(
            rel < tol,
            "stage {stage}: RMS {} vs {} (rel {rel:e})",
            a[stage],
            b[stage]
        );
    }
}

/// Where marching settles on a stable period-1 orbit (Poincare period 1), shooting and `auto`
/// find the same orbit: RMS to 1e-6 (the rest is marching's transient remainder, 4e-8 at 0.5).
#[test]
fn shoot_and_auto_equal_marching_on_settled_period_one_orbits() {
    let model = ratio1();
    for omega in [0.5, 1.3] {
        let march = marched(&model, omega);
        for (mode, path) in [
            (Steady::Shoot, SteadyPath::Shoot),
            (Steady::Auto, SteadyPath::AutoShoot),
        ] {
            let got = with(&model, omega, mode);
            assert_eq!(got.path, path, "Omega {omega} {mode}: {:?}", got.fallback);
            let orbit = got.orbit.as_ref().unwrap();
            assert_eq!(orbit.period_multiple, 1);
            assert_eq!(orbit.period_cycles, march.system_period_cycles);
            assert!(orbit.stable && orbit.max_multiplier < 1.0);
            assert!(got.state.periodic);
            assert_same_rms(&got.state.rms, &march.rms, 1e-6);
            assert_eq!(got.state.impact, march.impact);
        }
    }
}

/// ratio1 at Omega 0.8: marching settles on a period-2 orbit. The period-1 orbit is unstable
/// through -1, so shooting doubles the period and finds the stable period-2 orbit marching
/// reached.
#[test]
fn shooting_doubles_the_period_where_marching_finds_period_two() {
    let model = ratio1();
    let march = marched(&model, 0.8);
    for (mode, path) in [
        (Steady::Shoot, SteadyPath::Shoot),
        (Steady::Auto, SteadyPath::AutoShoot),
    ] {
        let got = with(&model, 0.8, mode);
        assert_eq!(got.path, path, "{mode}: {:?}", got.fallback);
        let orbit = got.orbit.as_ref().unwrap();
        assert_eq!(orbit.period_multiple, 2);
        assert_eq!(orbit.period_cycles, 2 * march.system_period_cycles);
        assert!(orbit.stable);
        assert_same_rms(&got.state.rms, &march.rms, 1e-6);
    }
}

/// ratio1 at Omega 2.0: marching is not periodic (record halves differ) and the period-1 orbit
/// is unstable (Neimark-Sacker). The marched states never repeat, so `auto` does not shoot and
/// marches, lengthening the transient tenfold (the record never repeats): its result is
/// marching's with that transient, to rounding (the lengthened march stops at other whole
/// periods than one march does: 1e-15 here, on a chaotic response, so the trajectories are
/// the same); `shoot` reports the unstable orbit as unstable.
#[test]
fn auto_falls_back_to_marching_where_marching_is_not_periodic() {
    let model = ratio1();
    let march = marched(&model, 2.0);
    assert!(!march.periodic, "the case needs a non-periodic march");
    let auto = with(&model, 2.0, Steady::Auto);
    assert_eq!(auto.path, SteadyPath::AutoMarch);
    assert!(!auto.state.periodic);
    assert_eq!(auto.state.transient_cycles, 3000);
    let long = marched_for(&model, OperatingPoint::new(2.0, 0.0), 3000);
    assert_same_rms(&auto.state.rms, &long.rms, 1e-12);
    assert!((auto.state.halves_difference - long.halves_difference).abs() <= 1e-12);
    let why = auto.fallback.unwrap();
    assert!(why.contains("not tried"), "{why}");
    assert!(why.contains("lengthened from 300 to 3000"), "{why}");
    assert!(auto.orbit.is_none());
    let shot = with(&model, 2.0, Steady::Shoot);
    assert_eq!(shot.path, SteadyPath::Shoot);
    let orbit = shot.orbit.unwrap();
    assert!(!orbit.stable && orbit.max_multiplier > 1.0);
    assert_eq!(orbit.critical, gearphase::orbit::Critical::NeimarkSacker);
}

/// `auto`'s fallback marches on from where it stopped (where it shot, or where the approach to a
/// rejected orbit ended) instead of starting over, lengthening the transient while the record
/// has not settled; the engine's runs stop at whole system periods, so the result is `march`'s
/// with the transient `auto` ended with: to the bit where it was not lengthened (RMS, the
/// Poincare section, the record halves), to rounding where it was. One cell of each reason (marched states that never repeat, Newton failing, an
/// unstable orbit, marching not close to the orbit within the transient), cells of ratio1's
/// 121 x 26 map.
#[test]
fn auto_fallback_continues_marchings_own_trajectory() {
    let model = ratio1();
    for (omega, phase, reason) in [
        (0.2, 0.09615384615384616, "did not repeat"),
        (0.52, 0.0, "Newton did not converge"),
        (1.6, 0.4423076923076923, "unstable"),
        (0.64, 0.11538461538461539, "did not come close"),
    ] {
        let op = OperatingPoint::new(omega, phase);
        let settings = SolveSettings {
            steady: Steady::Auto,
            ..SolveSettings::default()
        };
        let auto = steady_state(&model, op, &settings).unwrap();
        // the transient `auto` ended with (lengthened while the record had not settled)
        let march = marched_for(&model, op, auto.state.transient_cycles);
        assert_eq!(auto.path, SteadyPath::AutoMarch, "Omega {omega}");
        let why = auto.fallback.unwrap();
        assert!(why.contains(reason), "Omega {omega}: {why}");
        if auto.state.transient_cycles == 300 {
            assert_eq!(auto.state.rms, march.rms, "Omega {omega}");
            assert_eq!(auto.state.poincare, march.poincare, "Omega {omega}");
            assert_eq!(auto.state.halves_difference, march.halves_difference);
        } else if steady_verdict(&march).is_periodic() {
            // lengthened: the same trajectory to rounding
            assert_same_rms(&auto.state.rms, &march.rms, 1e-9);
        } else {
            // lengthened on a response that never repeats: the runs stop at other whole
            // periods than one march does, and the rounding grows; the verdict is the same
            assert_eq!(
                steady_verdict(&auto.state).verdict,
                steady_verdict(&march).verdict
            );
        }
        assert_eq!(auto.state.transient_cycles, march.transient_cycles);
    }
}

/// Against marching with a 20 000-cycle transient (settled far beyond `march`'s 300 cycles, and
/// run by the engine alone, without the shooting): every cell `auto` shoots in two rows of
/// ratio1's map has the long march's RMS to 1e-6 and its period. The rows hold period-1,
/// period-2 and period-4 orbits and orbits approached with a multiplier near -1, whose marched
/// states repeat with period 2 before period 1 (the period reported must be the least one).
#[test]
fn auto_shot_cells_are_the_attractor_a_long_march_settles_on() {
    let model = ratio1();
    let auto = SolveSettings {
        steady: Steady::Auto,
        ..SolveSettings::default()
    };
    let long = SolveSettings {
        transient_cycles: 20_000,
        steady: Steady::March,
        ..SolveSettings::default()
    };
    let mut shot = 0;
    for omega in [0.12, 1.68] {
        for j in 0..8 {
            let op = OperatingPoint::new(omega, j as f64 / 16.0);
            let got = steady_state(&model, op, &auto).unwrap();
            if got.path != SteadyPath::AutoShoot {
                continue;
            }
            shot += 1;
            let reference = steady_state(&model, op, &long).unwrap().state;
            assert_same_rms(&got.state.rms, &reference.rms, 1e-6);
            let period = gearphase::measure::poincare_period(&reference.poincare, 1e-5).unwrap();
            let orbit = got.orbit.unwrap();
            assert_eq!(
                orbit.period_cycles as usize,
                period * reference.system_period_cycles as usize,
                "Omega {omega} phi {}",
                op.phase()
            );
        }
    }
    // 11 of the 16 are shot; the others are tori or beyond period 4 (fallbacks)
    assert!(shot >= 10, "only {shot} of 16 cells shot");
}

#[test]
fn auto_is_the_default_and_marching_is_unchanged() {
    let model = ratio1();
    assert_eq!(SolveSettings::default().steady, Steady::Auto);
    let got = with(&model, 0.5, Steady::March);
    assert_eq!(got.path, SteadyPath::March);
    assert!(got.orbit.is_none() && got.fallback.is_none());
    assert_eq!(got.state.rms, marched(&model, 0.5).rms);
}

/// `shoot` needs the exact engine's period map; `auto` (the default) with the Runge-Kutta
/// engine marches, lengthening the transient as it does with the exact engine.
#[test]
fn shooting_needs_the_exact_engine() {
    let settings = SolveSettings {
        engine: Engine::Rk,
        steady: Steady::Shoot,
        ..SolveSettings::default()
    };
    let err = settings.validate().unwrap_err();
    assert!(
        err.to_string().contains("steady-state mode = shoot"),
        "{err}"
    );
    // the library names the setting, the command line its flag
    assert!(
        err.hints()
            .contains(&gearphase::error::Hint::Engine(Engine::Exact)),
        "{err:?}"
    );
    assert!(!err.to_string().contains("--"), "{err}");
    let rk = SolveSettings {
        engine: Engine::Rk,
        ..SolveSettings::default()
    };
    let op = OperatingPoint::new(0.5, 0.0);
    let got = steady_state(&ratio1(), op, &rk).unwrap();
    assert_eq!(got.path, SteadyPath::AutoMarch);
    assert!(got.fallback.unwrap().contains("Runge-Kutta"));
    let march = SolveSettings {
        steady: Steady::March,
        ..rk
    };
    assert_eq!(
        got.state.rms,
        steady_state(&ratio1(), op, &march).unwrap().state.rms
    );
}

#[test]
fn sweep_tables_carry_the_path_and_read_old_tables_as_marched() {
    let row = SweepRow {
        omega: 0.5,
        phi: 0.25,
        rms: [0.2, 0.1].into(),
        impact: [Some(gearphase::measure::Impact::None); 2].into(),
        direction: Direction::Independent,
        start: 0,
        found_by: 1,
        periodic: true,
        steady: SteadyPath::AutoShoot,
        verdict: gearphase::measure::Verdict::Periodic,
        period_mesh_cycles: Some(4),
        stable: Some(true),
        max_multiplier: Some(0.5),
        final_state: None,
        i_omega: 0,
        i_phi: 0,
    };
    let mut buf = Vec::new();
    write_csv(&mut buf, std::slice::from_ref(&row)).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(
        text.starts_with(&sweep_header(2))
            && sweep_header(2)
                .ends_with(",periodic,steady,verdict,period_mesh_cycles,stable,max_multiplier")
    );
    let back = parse_csv(&text, "t.csv".as_ref()).unwrap();
    assert_eq!(back, vec![row.clone()]);
    let old = "omega_nd,phi_cycles,rms_u1_dot_nd,rms_u3_dot_nd,impact_stage1,impact_stage2,\
               direction,start,found_by,periodic\n0.5,0.25,0.2,0.1,none,none,independent,0,1,true\n";
    let back = parse_csv(old, "old.csv".as_ref()).unwrap();
    assert_eq!(back[0].steady, SteadyPath::March);
    assert_eq!(back[0].verdict, gearphase::measure::Verdict::Periodic);
}

// ---------------------------------------------------------------- the CLI

#[test]
fn every_command_takes_the_flag_and_reports_the_path() {
    let v = json(&["simulate", "--omega", "0.5", "--steady", "auto", "--json"]);
    assert_eq!(v["steady"], "auto-shoot");
    assert_eq!(v["orbit"]["period_cycles"], 2);
    assert!(v["orbit"]["max_multiplier"].as_f64().unwrap() < 1.0);
    let v = json(&["simulate", "--omega", "0.5", "--json"]);
    assert_eq!(v["steady"], "auto-shoot", "auto is the default");
    let v = json(&["simulate", "--omega", "0.5", "--steady", "march", "--json"]);
    assert_eq!(v["steady"], "march");
    assert!(v["orbit"].is_null());
    let v = json(&[
        "phase-sweep",
        "--omega",
        "2.0",
        "--points",
        "3",
        "--steady",
        "auto",
        "--json",
    ]);
    assert_eq!(v["steady"].as_array().unwrap().len(), 3);
    assert!(
        v["steady"]
            .as_array()
            .unwrap()
            .contains(&"auto-march".into())
    );
    let v = json(&[
        "sweep", "--omega", "0.5", "--phase", "full:2", "--steady", "shoot", "--json",
    ]);
    for p in v["points"].as_array().unwrap() {
        assert_eq!(p["steady"], "shoot");
    }
}

#[test]
fn a_bad_mode_is_refused_with_the_allowed_ones() {
    for cmd in ["simulate", "phase-sweep", "sweep"] {
        let out = gearphase(&[cmd, "--omega", "0.5", "--steady", "newton"]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("unknown steady-state mode 'newton' (allowed: march, shoot, auto)"),
            "{cmd}: {err}"
        );
    }
}

/// A sweep journal's fingerprint serialises the settings: marching leaves the mode out (old
/// journals resume), another mode changes it (its journal is not resumed by a marched run).
#[test]
fn the_mode_is_in_the_fingerprint_only_when_not_marching() {
    let march = SolveSettings {
        steady: Steady::March,
        ..SolveSettings::default()
    };
    let auto = SolveSettings {
        steady: Steady::Auto,
        ..SolveSettings::default()
    };
    assert!(!serde_json::to_string(&march).unwrap().contains("steady"));
    assert!(
        serde_json::to_string(&auto)
            .unwrap()
            .contains("\"steady\":\"auto\"")
    );
    assert_ne!(
        gearphase::sweep::fingerprint(&march),
        gearphase::sweep::fingerprint(&auto)
    );
    // a settings file that names no mode was written by marching (before auto was the default)
    let back: SolveSettings =
        serde_json::from_str(&serde_json::to_string(&march).unwrap()).unwrap();
    assert_eq!(back.steady, Steady::March);
}

//! Branches of periodic orbits by continuation, against independent evidence: the jumps of
//! marching sweeps up and down, the period marching finds, the period map's own residual.

mod cli_support;
use cli_support::assert_ok;

use gearphase::solve::Cancel;
use std::process::Command;

use gearphase::measure::{POINCARE_TOLERANCE, poincare_period};
use gearphase::orbit::continuation::{
    Branch, BranchEnd, BranchSettings, Parameter, continue_branch, switch_at_period_doubling,
};
use gearphase::orbit::{PeriodMap, scaled_residual};
use gearphase::sweep::{Continuation, Direction, Mode, SweepPlan, SweepRow, run_sweep};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

fn ratio1() -> Model {
    Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap()
}

/// The branch through the marched steady state at `range[0]` (phi = 0).
fn branch(m: &Model, range: [f64; 2], s: &SolveSettings) -> Branch {
    let op = OperatingPoint::new(range[0], 0.0);
    let start = steady_state(m, op, s).unwrap().state.poincare[0];
    let settings = BranchSettings::default();
    continue_branch(m, op, Parameter::Omega, range, start, &settings, s).unwrap()
}

/// The Omega bracket `[w_i, w_i+1]` of the largest RMS step of a marching sweep.
fn jump(rows: &[SweepRow], d: Direction) -> [f64; 2] {
    let mut r: Vec<&SweepRow> = rows.iter().filter(|r| r.direction == d).collect();
    r.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    let (i, _) = r
        .windows(2)
        .map(|w| (w[1].rms[0] - w[0].rms[0]).abs())
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    [r[i].omega, r[i + 1].omega]
}

/// Marching sweeps on a grid of `omegas` (ascending) in `d`, from `initial` at the first.
fn march(m: &Model, omegas: &[f64], d: Continuation, initial: Option<[f64; 6]>) -> Vec<SweepRow> {
    let plan = SweepPlan {
        omegas: omegas.to_vec(),
        phases: vec![0.0],
        mode: Mode::Continuation(d),
    };
    let s = SolveSettings {
        initial,
        ..SolveSettings::default()
    };
    let none = |_: &[SweepRow], _: u64, _: u64| {};
    run_sweep(m, &plan, &s, Vec::new(), &Cancel::new(), &none).unwrap()
}

/// ratio1, phi 0, Omega 0.8 down to 0.68: the branch through the marched orbit at 0.8 folds
/// twice (an S). Marching down from 0.8 jumps off the upper part; marching up from where the
/// down sweep landed (the lower part at 0.68) jumps off the lower part: each jump lies within
/// a grid step of a fold where the branch turns, and the branch, having turned twice, still
/// reaches the far end of its range.
#[test]
fn folds_bracket_the_jumps_of_the_marching_sweeps() {
    let m = ratio1();
    let s = SolveSettings::default();
    let (lo, hi, n) = (0.68, 0.8, 13);
    let dw = (hi - lo) / (n - 1) as f64;
    let omegas: Vec<f64> = (0..n).map(|i| lo + dw * i as f64).collect();
    let down = march(&m, &omegas, Continuation::Down, None);
    let landed = down
        .iter()
        .find(|r| r.direction == Direction::Down && r.omega == lo)
        .and_then(|r| r.final_state);
    let up = march(&m, &omegas, Continuation::Up, landed);
    let b = branch(&m, [hi, lo], &s);
    let folds: Vec<f64> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind.name() == "fold" && f.parameter_turns)
        .map(|f| f.point.point.omega)
        .collect();
    assert!(folds.len() >= 2, "folds {folds:?}");
    for (rows, d) in [(&down, Direction::Down), (&up, Direction::Up)] {
        let [a, c] = jump(rows, d);
        assert!(
            folds.iter().any(|&f| f >= a - dw && f <= c + dw),
            "{d:?} jump in [{a}, {c}] not bracketing a fold: folds {folds:?}"
        );
    }
    let turns_back = b.points.windows(2).any(|w| w[1].parameter > w[0].parameter);
    assert!(turns_back, "the branch never turns in Omega");
    assert_eq!(b.end, BranchEnd::RangeEnd);
    let last = b.points.last().unwrap();
    assert!(
        (last.parameter - lo).abs() < 1e-12,
        "ends at {}",
        last.parameter
    );
    // and the far end is the orbit marching up found there (the lower part)
    let marched = up
        .iter()
        .find(|r| r.direction == Direction::Up && r.omega == lo)
        .unwrap();
    assert!(
        (last.rms[0] - marched.rms[0]).abs() < 1e-3 * marched.rms[0],
        "branch end RMS {} against marching {}",
        last.rms[0],
        marched.rms[0]
    );
}

/// Every point's scaled residual is at most the tolerance, checked on a fresh period map
/// (not the continuation's own evaluation).
#[test]
fn every_point_is_a_fixed_point_of_the_period_map() {
    let m = ratio1();
    let s = SolveSettings::default();
    let b = branch(&m, [1.0, 1.1], &s);
    assert!(b.points.len() >= 3);
    for p in &b.points {
        assert!(p.orbit.residual <= 1e-10, "{}", p.orbit.residual);
        let mut map = PeriodMap::new(&m, p.point, 1, &s).unwrap();
        let py = map.map(p.orbit.state).unwrap();
        let r = scaled_residual(&p.orbit.state, &py);
        assert!(r <= 2e-10, "Omega {}: residual {r}", p.parameter);
    }
}

/// ratio1 at Omega 0.8 is period-doubled by marching (Poincare period 2) and period 1 at
/// 0.78: the branch from 0.76 has a period doubling between, with a multiplier within 1e-3 of -1, and
/// the switched period-2 branch carries marching's RMS at 0.8.
#[test]
fn period_doubling_where_marching_doubles_its_period() {
    let m = ratio1();
    let s = SolveSettings::default();
    let period = |w: f64| {
        let st = steady_state(&m, OperatingPoint::new(w, 0.0), &s)
            .unwrap()
            .state;
        (poincare_period(&st.poincare, POINCARE_TOLERANCE), st.rms[0])
    };
    let (p_lo, _) = period(0.78);
    let (p_hi, rms_hi) = period(0.8);
    assert_eq!((p_lo, p_hi), (Some(1), Some(2)));
    let b = branch(&m, [0.76, 0.8], &s);
    let pd = b
        .bifurcations
        .iter()
        .find(|f| f.kind.name() == "period-doubling")
        .expect("a period doubling in 0.76-0.8");
    assert!(
        (pd.multiplier - nalgebra::Complex::new(-1.0, 0.0)).norm() < 1e-3,
        "{}",
        pd.multiplier
    );
    let w = pd.point.point.omega;
    assert!(w > 0.78 && w < 0.8, "{w}");
    let settings = BranchSettings::default();
    let op = OperatingPoint::new(0.76, 0.0);
    let two = switch_at_period_doubling(&m, op, Parameter::Omega, [0.76, 0.8], pd, &settings, &s)
        .unwrap();
    assert_eq!(two.period_multiple, 2);
    let end = two.points.last().unwrap();
    assert!((end.parameter - 0.8).abs() < 1e-12, "{}", end.parameter);
    assert!(end.stable());
    assert!(
        (end.rms[0] - rms_hi).abs() < 1e-3 * rms_hi,
        "period-2 orbit RMS {} against marching {rms_hi}",
        end.rms[0]
    );
}

fn gearphase(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(args)
        .output()
        .unwrap()
}

fn fails_with(args: &[&str], words: &[&str]) {
    let out = gearphase(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    for w in words {
        assert!(err.contains(w), "{args:?}: '{w}' not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn cli_refuses_bad_input_with_one_error_line() {
    fails_with(&["branch", "--omega", "1:1"], &["--omega", "empty"]);
    fails_with(
        &["branch", "--omega", "1:1.1", "--period-multiple", "0"],
        &["period_multiple", ">= 1"],
    );
    fails_with(&["branch", "--omega", "1:x"], &["--omega", "'x'"]);
    fails_with(
        &["branch", "--omega", "1:1.1", "--plot", "b.pdf"],
        &["--plot", ".png or .svg"],
    );
    fails_with(
        &["branch", "--omega", "1:1.1", "--phase", "0:0.1"],
        &["only one of them"],
    );
    fails_with(
        &[
            "branch",
            "--omega",
            "1:1.1",
            "--initial-state",
            "1e9,0,0,0,0,0",
        ],
        &["initial"],
    );
}

#[test]
fn cli_json_has_points_bifurcations_and_switched() {
    let out = gearphase(&["branch", "--omega", "1.0:1.05", "--json"]);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &v["points"][0];
    for key in [
        "omega",
        "state",
        "rms_u1_dot",
        "rms_u3_dot",
        "stable",
        "max_multiplier",
        "impact",
        "period_mesh_cycles",
    ] {
        assert!(!p[key].is_null(), "points[0].{key} missing: {p}");
    }
    assert!(v["bifurcations"].is_array() && v["switched"].is_array());
    assert_eq!(p["omega"].as_f64(), Some(1.0));
}

/// A start far from any orbit is refused with the shooting's error, not a branch of one point.
#[test]
fn a_start_that_diverges_is_an_error() {
    let m = ratio1();
    let s = SolveSettings::default();
    let op = OperatingPoint::new(1.0, 0.0);
    let settings = BranchSettings::default();
    let far = [9e5, -9e5, 9e5, 9e5, -9e5, 9e5];
    let e = continue_branch(&m, op, Parameter::Omega, [1.0, 1.1], far, &settings, &s)
        .expect_err("no orbit from there");
    eprintln!("{e}");
    assert!(
        matches!(
            e,
            gearphase::orbit::OrbitError::Diverged { .. }
                | gearphase::orbit::OrbitError::NotConverged { .. }
        ),
        "{e:?}"
    );
    let empty = continue_branch(&m, op, Parameter::Omega, [1.0, 1.0], far, &settings, &s)
        .expect_err("empty range");
    assert!(empty.to_string().contains("empty"), "{empty}");
}

/// The same continuation in phi (ratio1, Omega 1.1, phi 0.1 to 0.3): the branch ends at 0.3 on
/// the orbit marching finds there.
#[test]
fn continuation_in_phase_ends_on_the_marched_orbit() {
    let m = ratio1();
    let s = SolveSettings::default();
    let op = OperatingPoint::new(1.1, 0.1);
    let start = steady_state(&m, op, &s).unwrap().state.poincare[0];
    let settings = BranchSettings::default();
    let b = continue_branch(&m, op, Parameter::Phase, [0.1, 0.3], start, &settings, &s).unwrap();
    assert_eq!(b.end, BranchEnd::RangeEnd);
    let last = b.points.last().unwrap();
    assert!((last.point.phase - 0.3).abs() < 1e-12 && last.point.omega == 1.1);
    let marched = steady_state(&m, OperatingPoint::new(1.1, 0.3), &s)
        .unwrap()
        .state;
    assert!(
        (last.rms[0] - marched.rms[0]).abs() < 1e-6 * marched.rms[0],
        "branch {} marching {}",
        last.rms[0],
        marched.rms[0]
    );
}

/// The exact `dP/dOmega` of the continuation's Jacobian against central differences of the
/// period map in Omega (h = 1e-6: truncation ~h^2, round-off ~1e-15/h), at fixed state, where
/// the teeth separate (ratio1 Omega 0.8 and 0.5) and where they do not (1.3): 1e-6 of the
/// largest entry. With static transmission error it is not formed (the difference is used).
#[test]
fn omega_derivative_is_the_derivative_of_the_period_map() {
    let m = ratio1();
    let s = SolveSettings::default();
    for omega in [0.8, 0.5, 1.3] {
        let op = OperatingPoint::new(omega, 0.0);
        let y = steady_state(&m, op, &s).unwrap().state.poincare[0];
        let image = PeriodMap::new(&m, op, 1, &s)
            .unwrap()
            .with_monodromy(y)
            .unwrap();
        let exact = image.omega_derivative.expect("no transmission error");
        let h = 1e-6;
        let at = |w: f64| {
            PeriodMap::new(&m, OperatingPoint::new(w, 0.0), 1, &s)
                .unwrap()
                .map(y)
                .unwrap()
        };
        let (up, down) = (at(omega + h), at(omega - h));
        let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let worst = (0..6)
            .map(|i| ((up[i] - down[i]) / (2.0 * h) - exact[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-6 * scale,
            "Omega {omega}: {worst:e} of {scale:e}"
        );
    }
    let mut with_te = GearTrainParams::preset("ratio1").unwrap();
    with_te.te_amplitude_mm = [0.01, 0.01].into();
    let with_te = Model::new(&with_te).unwrap();
    let op = OperatingPoint::new(0.8, 0.0);
    let image = PeriodMap::new(&with_te, op, 1, &s)
        .unwrap()
        .with_monodromy(with_te.static_state())
        .unwrap();
    assert_eq!(image.omega_derivative, None);
}

//! Branches of periodic orbits by continuation, against independent evidence: the jumps of
//! marching sweeps up and down, the period marching finds, where marching loses contact, the
//! period map's own residual; and over the whole Omega range, that no branch runs back over
//! itself and each ends where and why it says.

use crate::cli_support::assert_ok;

use std::process::Command;

use gearphase::measure::{Impact, POINCARE_TOLERANCE, poincare_period};
use gearphase::orbit::continuation::{
    BifurcationKind, Branch, BranchEnd, BranchSettings, Parameter, Task, continue_branch,
    continue_branch_watched, cover_range, switch_at_period_doubling,
};
use gearphase::orbit::{PeriodMap, scaled_residual};
use gearphase::solve::Cancel;
use gearphase::sweep::{Continuation, Direction, Mode, SweepPlan, SweepRow, run_sweep};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

fn ratio1() -> Model {
    preset("ratio1")
}

fn preset(name: &str) -> Model {
    Model::new(&GearTrainParams::preset(name).unwrap()).unwrap()
}

/// The issue's own gear set: 19/48/17/53 teeth, module 3.2 mm, face width 16 mm.
fn own_set() -> Model {
    let mut p = GearTrainParams::preset("ratio1").unwrap();
    p.teeth = gearphase::stage::PerStage::from_gears(vec![19, 48, 17, 53]).unwrap();
    p.module_mm = 3.2;
    p.face_width_mm = 16.0;
    Model::new(&p).unwrap()
}

/// The branch through the marched steady state at `range[0]` (phi = 0).
fn branch(m: &Model, range: [f64; 2], s: &SolveSettings) -> Branch {
    branch_with(m, range, s, &BranchSettings::default())
}

fn branch_with(m: &Model, range: [f64; 2], s: &SolveSettings, settings: &BranchSettings) -> Branch {
    let op = OperatingPoint::new(range[0], 0.0);
    let start = steady_state(m, op, s).unwrap().state.poincare[0].fixed::<6>();
    continue_branch(m, op, Parameter::Omega, range, start, settings, s).unwrap()
}

/// `(y, Omega)` of a point.
fn at(p: &gearphase::orbit::continuation::BranchPoint) -> [f64; 7] {
    let y = p.orbit.state;
    [y[0], y[1], y[2], y[3], y[4], y[5], p.parameter]
}

fn dist(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The distance from `x` to the chord from `a` to `b`.
fn to_chord(x: &[f64; 7], a: &[f64; 7], b: &[f64; 7]) -> f64 {
    let ab: Vec<f64> = (0..7).map(|i| b[i] - a[i]).collect();
    let len2: f64 = ab.iter().map(|v| v * v).sum();
    let s = if len2 > 0.0 {
        ((0..7).map(|i| (x[i] - a[i]) * ab[i]).sum::<f64>() / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let foot: Vec<f64> = (0..7).map(|i| a[i] + s * ab[i]).collect();
    (0..7).map(|i| (x[i] - foot[i]).powi(2)).sum::<f64>().sqrt()
}

/// The points of `b` that retrace it: nearer than half their step (the chord from the point
/// before) to a stretch more than ten steps of arclength back, moving along that stretch
/// (either way, within 26 degrees). A branch that comes back near itself across (a tight S, a
/// loop passing by) is not retracing; one that runs back over its own stretch is.
fn retracing(b: &Branch) -> Vec<(f64, f64)> {
    let x: Vec<[f64; 7]> = b.points.iter().map(at).collect();
    let mut arc = vec![0.0];
    for w in x.windows(2) {
        arc.push(arc.last().unwrap() + dist(&w[0], &w[1]));
    }
    let mut found = Vec::new();
    for j in 1..x.len() {
        let step = dist(&x[j], &x[j - 1]);
        if step == 0.0 {
            continue;
        }
        let hit = (0..j.saturating_sub(1))
            .take_while(|&i| arc[j] - arc[i + 1] > 10.0 * step)
            .find(|&i| {
                let old = dist(&x[i + 1], &x[i]);
                let cos = (0..7)
                    .map(|k| (x[j][k] - x[j - 1][k]) * (x[i + 1][k] - x[i][k]))
                    .sum::<f64>()
                    / (step * old);
                old > 0.0 && to_chord(&x[j], &x[i], &x[i + 1]) < 0.5 * step && cos.abs() > 0.9
            });
        if let Some(i) = hit {
            found.push((x[j][6], x[i][6]));
        }
    }
    found
}

/// The branch of `m` over Omega 0.05-2.5 at phi 0 from the marched orbit at 0.05 (the CLI's
/// point budget), with what its end says checked: at the range's end its last point lies
/// there; an amplitude limit has the last point's state 100 times the first's; a grazing
/// point the branch could not pass has an orbit crossing a boundary slowly there.
fn whole_range(m: &Model) -> Branch {
    let s = SolveSettings::default();
    let settings = BranchSettings {
        max_points: 3000,
        ..BranchSettings::default()
    };
    let b = branch_with(m, [0.05, 2.5], &s, &settings);
    let back = retracing(&b);
    assert!(
        back.is_empty(),
        "{}: retraces at (Omega, onto) {back:?}",
        m.params.name
    );
    let size = |p: &gearphase::orbit::continuation::BranchPoint| {
        p.orbit.state.iter().fold(1.0f64, |a, v| a.max(v.abs()))
    };
    let (first, last) = (b.points.first().unwrap(), b.points.last().unwrap());
    match &b.end {
        BranchEnd::RangeEnd => assert!((last.parameter - 2.5).abs() < 1e-12),
        BranchEnd::StateLimit { at } => {
            assert_eq!(*at, last.parameter);
            assert!(
                size(last) > 100.0 * size(first),
                "{} {}",
                size(last),
                size(first)
            );
        }
        BranchEnd::GrazingNotPassable { at, .. } => {
            assert_eq!(*at, last.parameter);
            let g = last
                .slowest_crossing()
                .expect("a boundary crossing")
                .relative_velocity;
            assert!(g.abs() < 0.05, "crossing speed {g}");
        }
        e => assert!(e.at().is_some(), "{e:?}"),
    }
    b
}

/// ratio1 and ratio3 over Omega 0.05-2.5: each branch follows every superharmonic resonance
/// below 0.7 and the main resonance, never runs back over itself, and climbs towards the
/// parametric instability of the linear mesh near Omega 1.8, where its amplitude grows
/// 100-fold (about 1300 points, 0.4 s each).
#[test]
fn ratio1_and_ratio3_branches_reach_1_8_without_retracing() {
    for name in ["ratio1", "ratio3"] {
        let b = whole_range(&preset(name));
        assert!(
            matches!(b.end, BranchEnd::StateLimit { .. }),
            "{name}: {:?}",
            b.end
        );
        let top = b.points.iter().map(|p| p.parameter).fold(0.0, f64::max);
        assert!(top > 1.75, "{name}: reaches Omega {top}");
        let folds = b
            .bifurcations
            .iter()
            .filter(|f| f.kind == BifurcationKind::Fold)
            .count();
        assert!(folds >= 30, "{name}: {folds} folds");
    }
}

/// ratio2 and the gear set over Omega 0.05-2.5: the period-1 branch enters a stretch
/// of strongly unstable orbits (largest multipliers 1e4 to 1e10) that graze the stage-II
/// boundary again and again, and ends there at a named cause without retracing.
#[test]
#[ignore = "5 and 3 s of CPU: run with --ignored"]
fn ratio2_and_the_coprime_set_end_at_a_named_cause_without_retracing() {
    for m in [preset("ratio2"), own_set()] {
        let b = whole_range(&m);
        assert!(
            !matches!(b.end, BranchEnd::PointLimit { .. } | BranchEnd::RangeEnd),
            "{}: {:?}",
            m.params.name,
            b.end
        );
    }
}

/// The palindrome: ratio3 over compare's Omega range 0.1-2.5 listed its folds
/// forwards and back (0.6900, 0.6228, 0.6279, ... 0.1483) and stopped below 0.72. Now no fold
/// is met twice and the branch goes on past the main resonance.
#[test]
fn the_ratio3_branch_of_compare_meets_each_fold_once() {
    let m = preset("ratio3");
    let settings = BranchSettings {
        max_points: 3000,
        ..BranchSettings::default()
    };
    let b = branch_with(&m, [0.1, 2.5], &SolveSettings::default(), &settings);
    let folds: Vec<[f64; 2]> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::Fold)
        .map(|f| [f.point.parameter, f.point.rms[0]])
        .collect();
    for (i, f) in folds.iter().enumerate() {
        for g in &folds[i + 1..] {
            let same = (f[0] - g[0]).abs() < 1e-6 && (f[1] - g[1]).abs() < 1e-6 * f[1];
            assert!(!same, "the fold at Omega {} is met twice", f[0]);
        }
    }
    let top = b.points.iter().map(|p| p.parameter).fold(0.0, f64::max);
    assert!(top > 1.5, "reaches Omega {top}: {:?}", b.end);
    assert!(retracing(&b).is_empty());
}

/// Where ratio1 (phi 0) loses stage-I contact near Omega 0.406, found twice: by bisection
/// on Omega of the impact regime marching measures (from static at each Omega; the orbit is
/// stable, largest multiplier 0.87), and by the branch's located grazing. They agree to 1e-6.
#[test]
fn a_grazing_point_is_where_marching_loses_contact() {
    let m = ratio1();
    let s = SolveSettings::default();
    let regime = |w: f64| {
        steady_state(&m, OperatingPoint::new(w, 0.0), &s)
            .unwrap()
            .state
            .impact[0]
    };
    let (mut lo, mut hi) = (0.395, 0.42);
    assert_eq!(
        (regime(lo), regime(hi)),
        (Impact::SingleSided, Impact::None)
    );
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if regime(mid) == Impact::SingleSided {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let b = branch(&m, [0.395, 0.42], &s);
    assert_eq!(b.end, BranchEnd::RangeEnd);
    let grazing: Vec<f64> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::Grazing)
        .map(|f| f.point.parameter)
        .collect();
    assert_eq!(grazing.len(), 1, "{grazing:?}");
    assert!(
        (grazing[0] - lo).abs() < 1e-6,
        "branch {} marching {lo}",
        grazing[0]
    );
}

/// The gear set from Omega 0.09 (the case that crept 125 points at 0.0939 and called
/// the creep a fold). Marching up jumps between 0.0935 and 0.094 and marching down does not:
/// the branch folds there, where the tangent's parameter component changes sign, its
/// multiplier at +1, and then follows the fold's middle branch (multipliers beyond 1e3) down
/// to the lower fold. Further on, where the upper branch's orbits graze the stage-II boundary,
/// small steps fail and the branch steps over the point (marked grazing, stepped over), on an
/// orbit crossing the boundary slowly, and goes on past it without retracing.
#[test]
fn the_own_set_folds_at_the_jump_and_steps_over_a_grazing_point() {
    let m = own_set();
    let s = SolveSettings::default();
    let omegas: Vec<f64> = (0..21).map(|i| 0.09 + 0.0005 * i as f64).collect();
    let rows = march(&m, &omegas, Continuation::Both, None);
    let [a, c] = jump(&rows, Direction::Up);
    assert!(
        (a - 0.0935).abs() < 1e-9 && (c - 0.094).abs() < 1e-9,
        "up jump [{a}, {c}]"
    );
    let settings = BranchSettings {
        max_points: 400,
        ..BranchSettings::default()
    };
    let b = branch_with(&m, [0.09, 0.18], &s, &settings);
    let fold = b
        .bifurcations
        .iter()
        .find(|f| f.kind == BifurcationKind::Fold)
        .expect("a fold");
    let w = fold.point.parameter;
    assert!(w > a && w < c, "fold at {w}, jump in [{a}, {c}]");
    assert!(fold.parameter_turns);
    assert!((fold.multiplier - nalgebra::Complex::new(1.0, 0.0)).norm() < 1e-6);
    let (before, after) = (&b.points[fold.after], &b.points[fold.after + 1]);
    let up_to = b.points[..=fold.after]
        .windows(2)
        .all(|p| p[1].parameter > p[0].parameter);
    assert!(
        up_to && before.parameter < w && after.parameter < w,
        "no turn at {w}"
    );
    let middle = b
        .points
        .iter()
        .map(|p| p.max_multiplier())
        .fold(0.0, f64::max);
    assert!(middle > 1e3, "largest multiplier {middle}");
    let over = b
        .bifurcations
        .iter()
        .find(|f| f.stepped_over)
        .expect("a grazing point stepped over");
    assert_eq!(over.kind, BifurcationKind::Grazing);
    let g = over.point.slowest_crossing().unwrap().relative_velocity;
    assert!(g.abs() < 0.05, "crossing speed {g}");
    assert!(
        b.points.len() > over.after + 2,
        "nothing past the step over"
    );
    assert!(retracing(&b).is_empty());
}

/// ratio1 over Omega 0.05-2.5 covered by branches: the first stops where its amplitude grows
/// 100-fold near 1.81; the next starts from marching just beyond the furthest point covered
/// and reaches 2.5. Its first orbit is a fixed point of a fresh period map, the unstable
/// period-1 orbit (a Neimark-Sacker pair outside the circle) that marching there circles on
/// a torus (marching's RMS within 2 % of the orbit's).
#[test]
fn a_range_is_covered_on_from_marching_past_where_a_branch_stops() {
    let m = ratio1();
    let s = SolveSettings::default();
    let op = OperatingPoint::new(0.05, 0.0);
    let start = steady_state(&m, op, &s).unwrap().state.poincare[0].fixed::<6>();
    let settings = BranchSettings::default();
    let task = Task {
        model: &m,
        base: op,
        parameter: Parameter::Omega,
        range: [0.05, 2.5],
        settings: &settings,
        solve: &s,
    };
    let c = cover_range(&task, start, &mut |_| {}).unwrap();
    assert_eq!(c.short, None);
    assert_eq!(
        c.branches.len(),
        2,
        "{:?}",
        c.branches.iter().map(|b| &b.end).collect::<Vec<_>>()
    );
    let (first, next) = (&c.branches[0], &c.branches[1]);
    assert!(
        matches!(first.end, BranchEnd::StateLimit { .. }),
        "{:?}",
        first.end
    );
    let reached = first.points.iter().map(|p| p.parameter).fold(0.0, f64::max);
    let q = next.restarted_at.expect("restarted");
    assert!(
        q > reached && q < reached + 0.05,
        "restart at {q}, covered to {reached}"
    );
    let p = &next.points[0];
    let py = PeriodMap::new(&m, p.point, 1, &s)
        .unwrap()
        .map(p.orbit.state)
        .unwrap();
    assert!(scaled_residual(&p.orbit.state, &py) <= 2e-10);
    let marched = steady_state(&m, OperatingPoint::new(q, 0.0), &s)
        .unwrap()
        .state;
    let rms = p.rms[0];
    assert!(
        (rms - marched.rms[0]).abs() < 0.02 * rms,
        "{rms} vs marching {}",
        marched.rms[0]
    );
    assert_eq!(next.end, BranchEnd::RangeEnd);
    assert!((next.points.last().unwrap().parameter - 2.5).abs() < 1e-12);
}

/// A cancelled branch (the flag set by the watcher after 5 points) ends `cancelled` with the
/// points it had.
#[test]
fn a_cancelled_branch_keeps_its_points() {
    let m = ratio1();
    let s = SolveSettings::default();
    let op = OperatingPoint::new(0.3, 0.0);
    let start = steady_state(&m, op, &s).unwrap().state.poincare[0].fixed::<6>();
    let settings = BranchSettings::default();
    let task = Task {
        model: &m,
        base: op,
        parameter: Parameter::Omega,
        range: [0.3, 2.0],
        settings: &settings,
        solve: &s,
    };
    let token = Cancel::new();
    let b = token
        .watch(|| {
            continue_branch_watched(&task, start, &mut |p| {
                if p.points >= 5 {
                    token.cancel();
                }
            })
        })
        .unwrap();
    assert!(matches!(b.end, BranchEnd::Cancelled { .. }), "{:?}", b.end);
    assert!(
        b.points.len() >= 5 && b.points.len() <= 6,
        "{}",
        b.points.len()
    );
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
fn march(
    m: &Model,
    omegas: &[f64],
    d: Continuation,
    initial: Option<gearphase::solve::StateVector>,
) -> Vec<SweepRow> {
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
    fails_with(&["branch", "--rpm=-5:2000"], &["--rpm", "> 0"]);
    fails_with(&["branch", "--mesh-hz", "0:400"], &["--mesh-hz", "> 0"]);
    fails_with(&["branch", "--omega", "1:2", "--rpm", "3000"], &["--rpm"]);
    fails_with(&["branch"], &["--omega", "--rpm", "--mesh-hz"]);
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
        "input_rpm",
        "mesh_hz",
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
    assert_eq!(v["end_cause"], "reached end", "{}", v["end"]);
}

/// `--rpm A:B` is the Omega range of those input speeds: the mesh frequency at an input speed
/// is `rpm z1 / 60` (ratio1: z1 = 12, so 2000 rpm is 400 Hz), and the JSON and CSV carry both.
#[test]
fn cli_rpm_range_is_the_range_of_those_speeds() {
    let csv = std::env::temp_dir().join(format!("branch_rpm_{}.csv", std::process::id()));
    let out = gearphase(&[
        "branch",
        "--rpm",
        "2000:2400",
        "--no-switch",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let points = v["points"].as_array().unwrap();
    let (first, last) = (&points[0], points.last().unwrap());
    let close = |x: &serde_json::Value, want: f64| (x.as_f64().unwrap() - want).abs() < 1e-9 * want;
    assert!(
        close(&first["input_rpm"], 2000.0) && close(&first["mesh_hz"], 400.0),
        "{first}"
    );
    assert!(
        close(&last["input_rpm"], 2400.0) && close(&last["mesh_hz"], 480.0),
        "{last}"
    );
    // Omega = 2 pi f / wn with wn = sqrt(kbar1 / m_e1), printed by `theory` as omega_n
    let wn = v["units"]["wn"].as_f64().unwrap();
    let omega = first["omega"].as_f64().unwrap();
    assert!((omega - 2.0 * std::f64::consts::PI * 400.0 / wn).abs() < 1e-12);
    let text = std::fs::read_to_string(&csv).unwrap();
    let _ = std::fs::remove_file(&csv);
    // the run record's `#` lines, then the header
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    for col in ["input_rpm", "mesh_hz", "event", "stepped_over"] {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    let text = gearphase(&["branch", "--rpm", "2000:2400", "--no-switch"]);
    assert_ok(&text);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("input rpm") && text.contains("2000.00"),
        "{text}"
    );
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
    let start = steady_state(&m, op, &s).unwrap().state.poincare[0].fixed::<6>();
    let settings = BranchSettings::default();
    let b = continue_branch(&m, op, Parameter::Phase, [0.1, 0.3], start, &settings, &s).unwrap();
    assert_eq!(b.end, BranchEnd::RangeEnd);
    let last = b.points.last().unwrap();
    assert!((last.point.phase() - 0.3).abs() < 1e-12 && last.point.omega == 1.1);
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
        let y = steady_state(&m, op, &s).unwrap().state.poincare[0].fixed::<6>();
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
        .with_monodromy(with_te.static_state().fixed::<6>())
        .unwrap();
    assert_eq!(image.omega_derivative, None);
}

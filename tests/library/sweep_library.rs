//! Frequency sweeps against single steady-state calls, continuation branches and several starts.

use gearphase::solve::Cancel;

use gearphase::sweep::{
    Continuation, Direction, Distinctness, Mode, SweepPlan, SweepRow, parse_csv, run_sweep,
    write_csv,
};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

fn model(name: &str) -> Model {
    Model::new(&GearTrainParams::preset(name).unwrap()).unwrap()
}

/// Short windows: enough for exactness checks, which do not need a converged steady state.
fn short() -> SolveSettings {
    SolveSettings {
        transient_cycles: 40,
        record_cycles: 20,
        steps_per_cycle: 128,
        samples_per_cycle: 64,
        // the sweep against `steady_state` (marching) point by point
        steady: gearphase::solve::Steady::March,
        ..SolveSettings::default()
    }
}

fn run(m: &Model, plan: &SweepPlan, s: &SolveSettings) -> Vec<SweepRow> {
    let none = |_: &[SweepRow], _: u64, _: u64| {};
    run_sweep(m, plan, s, Vec::new(), &Cancel::new(), &none).unwrap()
}

#[test]
fn independent_rows_equal_single_steady_state_calls_and_cover_the_grid_once() {
    let m = model("ratio1");
    let s = short();
    let plan = SweepPlan {
        omegas: vec![0.5, 0.8, 1.1],
        phases: vec![0.0, 0.1, 0.3],
        mode: Mode::Independent,
    };
    let rows = run(&m, &plan, &s);
    assert_eq!(rows.len(), 9);
    for w in &plan.omegas {
        for p in &plan.phases {
            let hits: Vec<&SweepRow> = rows
                .iter()
                .filter(|r| r.omega == *w && r.phi == *p)
                .collect();
            assert_eq!(hits.len(), 1, "point ({w}, {p}) must appear once");
            let single = steady_state(&m, OperatingPoint::new(*w, *p), &s)
                .unwrap()
                .state;
            assert_eq!(hits[0].rms[0].to_bits(), single.rms[0].to_bits());
            assert_eq!(hits[0].rms[1].to_bits(), single.rms[1].to_bits());
            assert_eq!(hits[0].impact, single.impact.map_stages(|_, &i| Some(i)));
            assert_eq!(hits[0].periodic, single.periodic);
        }
    }
    // the CSV parses back to the same rows, bit for bit
    let mut buf = Vec::new();
    write_csv(&mut buf, &rows).unwrap();
    let back = parse_csv(std::str::from_utf8(&buf).unwrap(), "mem.csv".as_ref()).unwrap();
    assert_eq!(back.len(), rows.len());
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!(a.omega.to_bits(), b.omega.to_bits());
        assert_eq!(a.phi.to_bits(), b.phi.to_bits());
        assert_eq!(a.rms[0].to_bits(), b.rms[0].to_bits());
        assert_eq!(a.rms[1].to_bits(), b.rms[1].to_bits());
        assert_eq!(
            (a.impact.clone(), a.direction, a.periodic),
            (b.impact.clone(), b.direction, b.periodic)
        );
    }
}

#[test]
fn continuation_starts_each_omega_from_the_previous_final_state() {
    let m = model("ratio1");
    let s = short();
    let plan = SweepPlan {
        omegas: vec![0.7, 0.75, 0.8],
        phases: vec![0.05],
        mode: Mode::Continuation(Continuation::Down),
    };
    let rows = run(&m, &plan, &s);
    // recompute the chain by hand: 0.8 from the static state, then each from the last final state
    let mut initial = None;
    for &w in plan.omegas.iter().rev() {
        let st = steady_state(
            &m,
            OperatingPoint::new(w, 0.05),
            &SolveSettings {
                initial,
                ..s.clone()
            },
        )
        .unwrap()
        .state;
        let row = rows.iter().find(|r| r.omega == w).unwrap();
        assert_eq!(row.direction, Direction::Down);
        assert_eq!(row.rms[0].to_bits(), st.rms[0].to_bits());
        initial = Some(st.final_state);
    }
}

/// ratio1 at the Table-1 defaults (mesh damping 0.05: a lightly damped pair) near its stage-I
/// primary peak, which contact loss bends down to Omega ~ 0.74: a softening jump. Found by
/// scanning with `gearphase sweep --omega 0.5:1.2:36 --phase 0 --continuation both`.
#[test]
fn up_and_down_branches_agree_off_the_jump_differ_on_it_and_several_starts_find_both() {
    let m = model("ratio1");
    let s = SolveSettings::default();
    let plan = SweepPlan {
        omegas: (0..8).map(|i| 0.66 + 0.02 * i as f64).collect(),
        phases: vec![0.0],
        mode: Mode::Continuation(Continuation::Both),
    };
    let rows = run(&m, &plan, &s);
    let at = |dir, w: f64| {
        rows.iter()
            .find(|r| r.direction == dir && (r.omega - w).abs() < 1e-9)
            .unwrap()
            .rms[0]
    };
    // above the jump (Omega >= 0.76) both branches are the same steady state
    for w in [0.76, 0.78, 0.8] {
        let (u, d) = (at(Direction::Up, w), at(Direction::Down, w));
        assert!((u - d).abs() < 1e-6 * u, "Omega {w}: up {u} down {d}");
    }
    // at 0.70 the up branch stays on the impacting large-amplitude orbit, the down branch on
    // the small contact-keeping one
    let (u, d) = (at(Direction::Up, 0.7), at(Direction::Down, 0.7));
    assert!(
        u > 2.0 * d,
        "Omega 0.70: up {u} down {d} should be far apart"
    );

    let multi = SweepPlan {
        omegas: vec![0.7],
        phases: vec![0.0],
        mode: Mode::MultiStart {
            starts: 8,
            distinct: Distinctness::default(),
        },
    };
    let found = run(&m, &multi, &s);
    assert!(
        found.len() >= 2,
        "expected coexisting states, got {found:?}"
    );
    for branch in [u, d] {
        assert!(
            found
                .iter()
                .any(|r| (r.rms[0] - branch).abs() < 1e-3 * branch),
            "branch RMS {branch} not among the states found: {found:?}"
        );
    }
    assert_eq!(found.iter().map(|r| r.found_by).sum::<usize>(), 8);
}

#[test]
fn distinct_states_need_a_difference_beyond_the_tolerance() {
    let m = model("ratio1");
    let s = short();
    let st = steady_state(&m, OperatingPoint::new(1.0, 0.0), &s)
        .unwrap()
        .state;
    let tol = Distinctness::default();
    assert!(gearphase::sweep::same_steady_state(&st, &st, &tol));
    let mut other = st.clone();
    other.rms[0] *= 1.0 + 2.0 * tol.rms_relative;
    assert!(!gearphase::sweep::same_steady_state(&st, &other, &tol));
    let mut moved = st.clone();
    for p in &mut moved.poincare {
        p[3] += 2.0 * tol.poincare;
    }
    if st.periodic {
        assert!(!gearphase::sweep::same_steady_state(&moved, &st, &tol));
    }
}

/// Cancel each kind of sweep after a few rows, keep what the sink saw, resume: same result.
#[test]
fn cancelled_sweeps_resume_to_the_uninterrupted_result() {
    use std::sync::Mutex;
    let m = model("ratio1");
    let s = short();
    for mode in [
        Mode::Independent,
        Mode::Continuation(Continuation::Both),
        Mode::MultiStart {
            starts: 3,
            distinct: Distinctness::default(),
        },
    ] {
        let plan = SweepPlan {
            omegas: vec![0.6, 0.7, 0.8, 0.9],
            phases: vec![0.0, 0.2],
            mode,
        };
        let full = run(&m, &plan, &s);
        let cancel = Cancel::new();
        let kept = Mutex::new(Vec::new());
        let sink = |rows: &[SweepRow], _: u64, _: u64| {
            let mut k = kept.lock().unwrap();
            k.extend_from_slice(rows);
            if k.len() >= 3 {
                cancel.cancel();
            }
        };
        let err = run_sweep(&m, &plan, &s, Vec::new(), &cancel, &sink).unwrap_err();
        assert!(
            matches!(err, gearphase::Error::Cancelled),
            "{mode:?}: {err}"
        );
        let kept = kept.into_inner().unwrap();
        assert!(!kept.is_empty() && kept.len() < full.len(), "{mode:?}");
        let none = |_: &[SweepRow], _: u64, _: u64| {};
        let resumed = run_sweep(&m, &plan, &s, kept, &Cancel::new(), &none).unwrap();
        assert_eq!(resumed.len(), full.len(), "{mode:?}");
        for (a, b) in resumed.iter().zip(&full) {
            assert_eq!(
                (a.omega, a.phi, a.direction, a.start, a.found_by),
                (b.omega, b.phi, b.direction, b.start, b.found_by)
            );
            assert_eq!(a.rms[0].to_bits(), b.rms[0].to_bits(), "{mode:?}");
            assert_eq!(a.rms[1].to_bits(), b.rms[1].to_bits(), "{mode:?}");
        }
    }
}

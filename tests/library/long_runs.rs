//! The same answer at any run length (docs/engine.md, "The same answer at any run length").
//!
//! The mesh schedule repeats every system period, so the flow over a period does not depend on
//! which period it is: a state carried over `k` periods from the start of period 0 and from
//! the start of period 10^7 must end the same. That symmetry is the independent truth here;
//! the engines once broke it by stepping on absolute times, whose round-off grows with the run
//! (ratio1 at Omega 0.8 drifted to another response past about 6e5 cycles).

use std::time::Instant;

use gearphase::measure::{Recorder, section_mismatch};
use gearphase::model::Contact;
use gearphase::solve::{Engine, SimState, Simulation};
use gearphase::stage::PerStage;
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

fn model(preset: &str, edit: impl FnOnce(&mut GearTrainParams)) -> Model {
    let mut p = GearTrainParams::load(preset).unwrap();
    edit(&mut p);
    Model::new(&p).unwrap()
}

/// Both stages' RMS `a` within `tol` (relative) of `b`.
fn assert_rms_close(a: &PerStage<f64>, b: &PerStage<f64>, tol: f64) {
    for j in 0..2 {
        let rel = (a[j] - b[j]).abs() / b[j].abs();
        assert!(
            rel < tol,
            "stage {}: {} vs {} ({rel:.1e})",
            j + 1,
            a[j],
            b[j]
        );
    }
}

/// A state on the settled response of `model` at `op` (the start of a system period).
fn settled(model: &Model, op: OperatingPoint) -> [f64; 6] {
    let st = SolveSettings {
        transient_cycles: 3000,
        ..SolveSettings::default().marching()
    };
    steady_state(model, op, &st).unwrap().state.poincare[0].fixed::<6>()
}

/// A simulation in state `y` at the start of system period `start_period`.
fn at_period<'m>(
    model: &'m Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    y: [f64; 6],
    start_period: f64,
) -> Simulation<'m> {
    let mut sim = Simulation::new(model, op, settings).unwrap();
    let e = model.transmission_error(sim.engine.schedule().mesh_states(0.0));
    sim.state = SimState {
        c: start_period * sim.period() as f64,
        y: y.into(),
        contact: [
            Contact::of(y[0] - e[0], model.beta[0]),
            Contact::of(y[2] - e[1], model.beta[1]),
        ]
        .into(),
    };
    sim
}

/// The check: ratio1 at Omega 0.8 marched through 2,000,000 transient cycles gives the
/// 300-cycle answer (RMS 0.524885, period 4). It gave 0.388445 when the engine stepped on
/// absolute times. (About 6 s of marching in a release build.)
#[test]
fn ratio1_after_two_million_transient_cycles_equals_the_300_cycle_answer() {
    let m = model("ratio1", |_| {});
    let op = OperatingPoint::new(0.8, 0.0);
    let short = steady_state(&m, op, &SolveSettings::default().marching())
        .unwrap()
        .state;
    let long_settings = SolveSettings {
        transient_cycles: 2_000_000,
        ..SolveSettings::default().marching()
    };
    let t = Instant::now();
    let long = steady_state(&m, op, &long_settings).unwrap().state;
    eprintln!(
        "2e6 cycles in {:.1} s: rms {:?} against {:?}",
        t.elapsed().as_secs_f64(),
        long.rms,
        short.rms
    );
    assert_rms_close(&long.rms, &short.rms, 1e-9);
    assert!(long.periodic);
    let mismatch = section_mismatch(&long.poincare, 2);
    assert!(mismatch.iter().all(|&d| d < 1e-12), "{mismatch:?}");
}

/// The mechanism: both engines carry a state over `k` system periods to the same bits from
/// period 0 and from period 10^7 (where an ulp of the absolute time is 3.7e-9 cycles for
/// ratio1), with and without transmission error (the exact engine's oscillators are phased
/// from the clock).
/// Before, from period 10^7 the exact engine's ratio1 state differed by 2.9 and RK's by 2.4e-8.
#[test]
fn a_state_carried_over_k_periods_does_not_depend_on_where_the_run_is() {
    let cases = [
        ("ratio1", model("ratio1", |_| {}), 0.8, 0.0),
        ("ratio2", model("ratio2", |_| {}), 0.74, 0.013),
        (
            "ratio1 with transmission error",
            model("ratio1", |p| p.te_amplitude_mm = [0.005, 0.003].into()),
            0.8,
            0.0,
        ),
    ];
    for (name, m, omega, phase) in &cases {
        let op = OperatingPoint::new(*omega, *phase);
        let y0 = settled(m, op);
        for engine in [Engine::Exact, Engine::Rk] {
            let st = SolveSettings {
                engine,
                ..SolveSettings::default().marching()
            };
            let end = |start: f64| {
                let mut sim = at_period(m, op, &st, y0, start);
                let periods = if engine == Engine::Rk { 4.0 } else { 20.0 };
                let c_end = (start + periods) * sim.period() as f64;
                sim.advance_to(c_end, None).unwrap();
                assert_eq!(sim.state.c, c_end);
                (sim.state.y, sim.state.contact)
            };
            let first = end(0.0);
            for start in [1e3, 1e5, 1e7] {
                assert_eq!(
                    end(start),
                    first,
                    "{name}, {engine:?}, from period {start:e}"
                );
            }
        }
    }
}

/// The dashboard's live stream (`Simulation::advance_to` in chunks of whole cycles, then of
/// a third of a cycle, with a recorder over whole system periods) 2^24 cycles into a run
/// records what a run from the start records: the RMS and the Poincare section to round-off.
/// There ratio1's stream recorded an RMS u1' of 0.411 instead of 0.525 before.
#[test]
fn the_live_stream_does_not_drift_far_into_a_run() {
    let m = model("ratio1", |_| {});
    let op = OperatingPoint::new(0.8, 0.0);
    let st = SolveSettings::default().marching();
    let y0 = settled(&m, op);
    let record = |start_period: f64| {
        let mut sim = at_period(&m, op, &st, y0, start_period);
        let n = sim.period();
        let start = sim.state.c;
        let cycles = 100 * n as u64;
        let mut rec = Recorder::new(&m, op, start, cycles, n, &st);
        let (mut c, mut k) = (start, 0);
        let end = start + cycles as f64;
        while c < end {
            // whole cycles as the dashboard computes, then playback's fractions
            c = (c + [4.0, 4.0, 1.0 / 3.0, 0.33][k % 4]).min(end);
            sim.advance_to(c, Some(&mut rec)).unwrap();
            k += 1;
        }
        rec.finish(sim.state, start as u64)
    };
    let near = record(0.0);
    let far = record(2f64.powi(23));
    assert_rms_close(&far.rms, &near.rms, 1e-12);
    assert_eq!(far.poincare.len(), near.poincare.len());
    for (a, b) in far.poincare.iter().zip(&near.poincare) {
        for i in 0..6 {
            assert!((a[i] - b[i]).abs() < 1e-12, "{a:?} vs {b:?}");
        }
    }
}

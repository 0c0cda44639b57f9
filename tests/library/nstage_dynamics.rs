//! Dynamics of trains of 1, 3 and 4 stages on the Runge-Kutta engine (the exact engine runs
//! two stages): the single pair's softening jump, the convergence of the RK steps, and the
//! refusal of the exact engine for another stage count.

use gearphase::solve::{Engine, OperatingPoint, Phases, SolveSettings};
use gearphase::steady::steady_state;
use gearphase::{GearTrainParams, Model};

fn model(preset: &str) -> Model {
    Model::new(&GearTrainParams::preset(preset).unwrap()).unwrap()
}

fn rk(steps: u32) -> SolveSettings {
    SolveSettings {
        engine: Engine::Rk,
        steps_per_cycle: steps,
        transient_cycles: 300,
        record_cycles: 100,
        samples_per_cycle: 128,
        ..SolveSettings::default().marching()
    }
}

/// Stage I's RMS along a marching sweep over `omegas`, each point started from the previous
/// one's final state (the first from the static equilibrium).
fn sweep(m: &Model, omegas: &[f64]) -> Vec<f64> {
    let mut initial = None;
    omegas
        .iter()
        .map(|&w| {
            let s = SolveSettings { initial, ..rk(128) };
            let st = steady_state(m, OperatingPoint::with_phases(w, Phases::NONE), &s)
                .unwrap()
                .state;
            initial = Some(st.final_state);
            st.rms[0]
        })
        .collect()
}

/// The single pair with backlash is the classic softening oscillator (Kahraman and Singh,
/// J. Sound Vib. 146, 1991): the downward sweep stays on the contact-losing high branch below
/// its resonance until it jumps down, the upward sweep stays on the low branch until it jumps
/// up; so the sweeps differ inside a band below Omega = 1 (0.6 to 0.75 here) and agree away
/// from it.
#[test]
fn the_single_pair_jumps_with_hysteresis_near_its_resonance() {
    let m = model("single");
    let up: Vec<f64> = (0..=24).map(|i| 0.5 + 0.05 * i as f64).collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let (a, mut b) = (sweep(&m, &up), sweep(&m, &down));
    b.reverse();
    let rel: Vec<f64> = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / x.max(*y))
        .collect();
    for (w, (r, (x, y))) in up.iter().zip(rel.iter().zip(a.iter().zip(&b))) {
        eprintln!("Omega {w:.2}: up {x:.5} down {y:.5} rel {r:.2e}");
    }
    // agree at both ends of the sweep
    for k in [0, 1, up.len() - 2, up.len() - 1] {
        assert!(rel[k] < 1e-3, "Omega {}: {:e}", up[k], rel[k]);
    }
    // differ somewhere below 1.2 by more than 10 %
    let band: Vec<usize> = (0..up.len()).filter(|&k| rel[k] > 0.1).collect();
    assert!(!band.is_empty(), "no hysteresis band");
    assert!(
        band.iter().all(|&k| up[k] > 0.55 && up[k] < 1.6),
        "{band:?}"
    );
}

/// Halving the RK step changes the RMS by the fourth power of the step: with the linear contact
/// law (a linear time-varying system, no coexisting or chaotic responses to tell apart) the
/// RMS of every mesh at 1024 and 2048 steps per cycle agrees to 1e-4 (n = 1, 3 and 4).
#[test]
fn rk_converges_for_one_three_and_four_stages() {
    for (preset, omega) in [("single", 1.6), ("reducer3", 1.6), ("reducer4", 1.6)] {
        let mut p = GearTrainParams::preset(preset).unwrap();
        p.contact = gearphase::params::ContactLaw::Linear;
        let m = Model::new(&p).unwrap();
        let op = OperatingPoint::with_phases(omega, Phases::splat(m.stages() - 1, 0.1));
        let short = |steps| SolveSettings {
            transient_cycles: 0,
            record_cycles: 20,
            ..rk(steps)
        };
        let a = steady_state(&m, op, &short(1024)).unwrap().state;
        let b = steady_state(&m, op, &short(2048)).unwrap().state;
        assert_eq!(a.rms.len(), m.stages());
        for (x, y) in a.rms.iter().zip(b.rms.iter()) {
            assert!(x.is_finite() && *x > 0.0, "{preset}: {x}");
            assert!((x - y).abs() <= 1e-4 * x.max(*y), "{preset}: {x} vs {y}");
        }
    }
}

/// The exact engine refuses a train that is not two stages, naming the engine that runs it.
#[test]
fn the_exact_engine_refuses_other_stage_counts_clearly() {
    let m = model("reducer3");
    let op = OperatingPoint::with_phases(0.8, Phases::splat(2, 0.0));
    let s = SolveSettings::default();
    let e = steady_state(&m, op, &s).unwrap_err().to_string();
    assert!(
        e.contains("exact engine") && e.contains("Runge-Kutta"),
        "{e}"
    );
}

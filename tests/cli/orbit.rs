//! Periodic orbits by shooting, each against something the shooting did not produce: finite
//! differences of the period map, Floquet theory of the linear system by another route,
//! marching, and the square of a period-1 monodromy.

use crate::cli_support::assert_ok;

use std::process::{Command, Output};

use nalgebra::{Complex, Matrix6};

use gearphase::measure::Impact;
use gearphase::model::Contact;
use gearphase::model::Model;
use gearphase::orbit::{
    Critical, Orbit, OrbitError, OrbitSettings, PeriodMap, measure, scaled_residual,
};
use gearphase::solve::{MeshSchedule, Observer, Segment, Simulation};
use gearphase::{GearTrainParams, OperatingPoint, SolveSettings, steady_state};

fn ratio1() -> Model {
    Model::new(&GearTrainParams::load("ratio1").unwrap()).unwrap()
}

/// ratio1 with static transmission error (the engine's oscillator states in the flow).
fn ratio1_with_te() -> Model {
    let mut p = GearTrainParams::load("ratio1").unwrap();
    p.te_amplitude_mm = [0.01, 0.01].into();
    Model::new(&p).unwrap()
}

/// `[[0, I], [-K D, -C]]` with `D = diag(d)`, built from the model's `K` and `C`.
fn linear_matrix(model: &Model, d: [f64; 3]) -> Matrix6<f64> {
    Matrix6::from_fn(|r, c| match (r < 3, c < 3) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(c - 3 == r)),
        (false, true) => -model.k[r - 3][c] * d[c],
        (false, false) => -model.c[r - 3][c - 3],
    })
}

/// The state at the start of the marched record (where `gearphase orbit` starts by default).
fn marched_start(model: &Model, op: OperatingPoint) -> [f64; 6] {
    steady_state(model, op, &SolveSettings::default())
        .unwrap()
        .state
        .poincare[0]
        .fixed::<6>()
}

fn orbit_at(model: &Model, omega: f64, k: u32, start: [f64; 6]) -> (Orbit, PeriodMap<'_>) {
    let op = OperatingPoint::new(omega, 0.0);
    let mut map = PeriodMap::new(model, op, k, &SolveSettings::default()).unwrap();
    let settings = OrbitSettings {
        period_multiple: k,
        ..OrbitSettings::default()
    };
    let orbit = map.shoot(start, &settings).unwrap();
    (orbit, map)
}

fn max_abs(m: &Matrix6<f64>) -> f64 {
    m.iter().map(|v| v.abs()).fold(0.0, f64::max)
}

/// Central differences of `P`, column by column, step `h`.
fn central_differences(map: &mut PeriodMap, y: [f64; 6], h: f64) -> Matrix6<f64> {
    let mut fd = Matrix6::zeros();
    for i in 0..6 {
        let (mut yp, mut ym) = (y, y);
        yp[i] += h;
        ym[i] -= h;
        let (pp, pm) = (map.map(yp).unwrap(), map.map(ym).unwrap());
        for r in 0..6 {
            fd[(r, i)] = (pp[r] - pm[r]) / (2.0 * h);
        }
    }
    fd
}

/// Where the teeth separate (ratio1 at Omega 0.8 and 0.5, single-sided impact; and with static
/// transmission error at a non-zero phase), the product of the segments' exponentials is the
/// derivative of the period map: central differences (h = 1e-5: truncation ~h^2, round-off
/// ~1e-14/h) agree to 1e-6 of the largest entry.
#[test]
fn monodromy_is_the_derivative_of_the_period_map_with_contact_loss() {
    let with_te = ratio1_with_te();
    let plain = ratio1();
    for (model, omega, phase) in [
        (&plain, 0.8, 0.0),
        (&plain, 0.5, 0.0),
        (&with_te, 0.8, 0.03),
    ] {
        let op = OperatingPoint::new(omega, phase);
        let y = marched_start(model, op);
        let mut map = PeriodMap::new(model, op, 1, &SolveSettings::default()).unwrap();
        let image = map.with_monodromy(y).unwrap();
        let crossing = image
            .slowest_crossing
            .expect("contact is lost and regained");
        assert!(crossing.relative_velocity.abs() > 1e-3, "{crossing:?}");
        let m = image.monodromy.unwrap();
        let fd = central_differences(&mut map, y, 1e-5);
        let err = max_abs(&(m - fd)) / max_abs(&m);
        assert!(
            err <= 1e-6,
            "Omega {omega} phi {phase}: relative difference {err:e}"
        );
    }
}

/// Newton maps the period again and again from nearby states: the exponentials of segments
/// ending on a crossing are then updated from the last run's (`e^{A t'} = e^{A t} e^{A dt}`).
/// The monodromy so formed equals the one a fresh map forms by scaling and squaring, to 1e-12
/// of its largest entry, step after step (ratio1 at Omega 0.8 and 0.5: contact lost and
/// regained every period).
#[test]
fn monodromy_updated_run_to_run_equals_one_formed_afresh() {
    let model = ratio1();
    for omega in [0.8, 0.5] {
        let op = OperatingPoint::new(omega, 0.0);
        let y = marched_start(&model, op);
        let mut map = PeriodMap::new(&model, op, 1, &SolveSettings::default()).unwrap();
        map.with_monodromy(y).unwrap();
        for step in 1..=10 {
            let h = 1e-5 * step as f64;
            let yt: [f64; 6] = std::array::from_fn(|i| y[i] + h * (i as f64 - 2.5));
            let updated = map.with_monodromy(yt).unwrap().monodromy.unwrap();
            let fresh = PeriodMap::new(&model, op, 1, &SolveSettings::default())
                .unwrap()
                .with_monodromy(yt)
                .unwrap()
                .monodromy
                .unwrap();
            let err = max_abs(&(updated - fresh)) / max_abs(&fresh);
            assert!(err <= 1e-12, "Omega {omega} step {step}: {err:e}");
        }
    }
}

/// `e^{A t}` by a Taylor series with scaling and squaring (not the library's route).
fn taylor_exp(a: &Matrix6<f64>, t: f64) -> Matrix6<f64> {
    let x = a * t;
    let squarings = (max_abs(&x) * 6.0).log2().ceil().max(0.0) as i32 + 4;
    let x = x / 2f64.powi(squarings);
    let mut term = Matrix6::identity();
    let mut sum = Matrix6::identity();
    for n in 1..=30 {
        term = term * x / n as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// The linear model's monodromy over `k` system periods from the schedule's pieces, in drive
/// contact, its matrix built from `K`, `C` and the pieces' relative stiffness.
fn linear_monodromy(model: &Model, omega: f64, phase: f64, k: u32) -> Matrix6<f64> {
    let sched = MeshSchedule::new(model, phase);
    let dtau_dc = 2.0 * std::f64::consts::PI / omega;
    let mut m = Matrix6::identity();
    for _ in 0..k {
        for p in &sched.pieces {
            let a = linear_matrix(model, [p.kappa[0], 1.0, p.kappa[1]]);
            m = taylor_exp(&a, (p.end - p.start) * dtau_dc) * m;
        }
    }
    m
}

/// A flow the exact engine handed with a segment: `(flow, kappa, contact, cycles)`.
type Flow = (Matrix6<f64>, [f64; 2], [Contact; 2], f64);

/// The flows handed, and the count of all segments.
#[derive(Default)]
struct Flows(Vec<Flow>, usize);

impl Observer for Flows {
    fn segment(&mut self, seg: &dyn Segment) {
        self.1 += 1;
        let mut flow = Matrix6::zeros();
        if seg.flow_into(flow.as_mut_slice()) {
            let len = seg.end() - seg.start();
            let (kappa, contact) = (seg.kappa().fixed::<2>(), seg.contact().fixed::<2>());
            self.0.push((flow, kappa, contact, len));
        }
    }
}

/// A whole schedule piece the exact engine takes in its cached substeps hands their power as
/// its flow: equal to `e^{A t}` by the Taylor series, `A` built from `K`, `C` and the piece's
/// stiffness and contact, to 1e-12; with contact lost (Omega 0.8) and kept (1.3), and with the
/// transmission error's oscillators in the state.
#[test]
fn whole_pieces_hand_the_power_of_their_substeps_as_flow() {
    let with_te = ratio1_with_te();
    let plain = ratio1();
    for (model, omega) in [(&plain, 0.8), (&plain, 1.3), (&with_te, 0.8)] {
        let op = OperatingPoint::new(omega, 0.0);
        let mut sim = Simulation::new(model, op, &SolveSettings::default()).unwrap();
        let mut flows = Flows::default();
        sim.advance_to(40.0, Some(&mut flows)).unwrap();
        // at 1.3 contact is kept after the first periods: nearly every piece is whole
        let (whole, all) = (flows.0.len(), flows.1);
        let least = if omega == 1.3 { all * 9 / 10 } else { 10 };
        assert!(
            whole >= least,
            "Omega {omega}: {whole} flows of {all} segments"
        );
        let dtau_dc = 2.0 * std::f64::consts::PI / omega;
        for (flow, kappa, contact, len) in &flows.0 {
            let on = |c: Contact| f64::from(u8::from(c != Contact::Separated));
            let d = [kappa[0] * on(contact[0]), 1.0, kappa[1] * on(contact[1])];
            let a = linear_matrix(model, d);
            let want = taylor_exp(&a, len * dtau_dc);
            let err = max_abs(&(flow - want)) / max_abs(&want);
            assert!(err <= 1e-12, "Omega {omega}: {err:e}");
        }
    }
}

fn sorted_eigenvalues(m: &Matrix6<f64>) -> Vec<Complex<f64>> {
    let mut e: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    e
}

/// Where the teeth never separate (ratio1 at Omega 1.3: no impact on either stage) the model is
/// linear with periodic stiffness; its multipliers are those of the product of the pieces'
/// exponentials, formed here by a Taylor series: agreement to 1e-8.
#[test]
fn multipliers_of_the_linear_model_are_floquet_theory() {
    let model = ratio1();
    let omega = 1.3;
    let (orbit, mut map) = orbit_at(&model, omega, 1, model.static_state().fixed::<6>());
    let record = measure(&mut map, orbit.state).unwrap();
    assert_eq!(record.impact, [Impact::None, Impact::None]);
    assert!(orbit.slowest_crossing.is_none());
    let reference = linear_monodromy(&model, omega, 0.0, 1);
    let err = max_abs(&(orbit.monodromy - reference)) / max_abs(&reference);
    assert!(err <= 1e-10, "monodromy differs by {err:e}");
    let expected = sorted_eigenvalues(&reference);
    for (got, want) in orbit.floquet.multipliers.iter().zip(&expected) {
        assert!((got - want).norm() <= 1e-8, "{got} vs {want}");
    }
    assert!(orbit.floquet.stable);
    assert_eq!(orbit.floquet.critical, Critical::None);
    assert!((orbit.floquet.max_modulus() - expected[0].norm()).abs() <= 1e-8);
}

/// A stable orbit (ratio1, Omega 0.5, single-sided impact) is where marching goes: 200 cycles
/// marched from its state stay on it (RMS to 1e-8, every Poincare point within 1e-8), and the
/// default marching from the static state (300 + 200 cycles) settles to its RMS.
#[test]
fn a_stable_orbit_is_where_marching_settles() {
    let model = ratio1();
    let op = OperatingPoint::new(0.5, 0.0);
    let (orbit, mut map) = orbit_at(&model, op.omega, 1, model.static_state().fixed::<6>());
    assert!(orbit.floquet.stable, "{:?}", orbit.floquet);
    assert!(orbit.residual <= 1e-10);
    let on_orbit = measure(&mut map, orbit.state).unwrap();
    assert_eq!(on_orbit.impact[0], Impact::SingleSided);
    let from_orbit = SolveSettings {
        transient_cycles: 0,
        record_cycles: 200,
        initial: Some(orbit.state.into()),
        ..SolveSettings::default()
    };
    let marched = steady_state(&model, op, &from_orbit).unwrap().state;
    for j in 0..2 {
        let rel = (marched.rms[j] - on_orbit.rms[j]).abs() / on_orbit.rms[j];
        assert!(rel <= 1e-8, "stage {j}: {rel:e}");
    }
    for p in &marched.poincare {
        assert!(
            scaled_residual(&orbit.state, &p.fixed::<6>()) <= 1e-8,
            "{p:?}"
        );
    }
    let settled = steady_state(&model, op, &SolveSettings::default())
        .unwrap()
        .state;
    for j in 0..2 {
        let rel = (settled.rms[j] - on_orbit.rms[j]).abs() / on_orbit.rms[j];
        assert!(rel <= 1e-6, "stage {j}: marching from static {rel:e}");
    }
}

/// ratio1 at Omega 0.8 marches to a period-doubled response (Poincare period 2). The period-1
/// orbit is still there, unstable through -1; the period-2 orbit is stable and is what marching
/// records; the period-1 orbit seen over two periods has the squared multipliers (M_2 = M_1^2).
#[test]
fn period_doubled_ratio1_at_omega_0_8() {
    let model = ratio1();
    let op = OperatingPoint::new(0.8, 0.0);
    let start = marched_start(&model, op);
    let (one, _) = orbit_at(&model, op.omega, 1, start);
    assert!(one.residual <= 1e-10, "{}", one.residual);
    assert!(!one.floquet.stable);
    assert_eq!(one.floquet.critical, Critical::PeriodDoubling);
    let m = one.floquet.multipliers[0];
    assert!(m.re < -1.0 && m.im == 0.0, "{m}");

    let (two, mut map2) = orbit_at(&model, op.omega, 2, start);
    assert!(two.residual <= 1e-10, "{}", two.residual);
    assert_eq!(two.period_cycles, 4);
    assert!(two.floquet.stable, "{:?}", two.floquet);
    // a genuine period-2 orbit: one system period does not close it
    let mut map1 = PeriodMap::new(&model, op, 1, &SolveSettings::default()).unwrap();
    let half = map1.map(two.state).unwrap();
    assert!(scaled_residual(&two.state, &half) > 1e-3);
    let marched = steady_state(&model, op, &SolveSettings::default())
        .unwrap()
        .state;
    let rec = measure(&mut map2, two.state).unwrap();
    for j in 0..2 {
        let rel = (marched.rms[j] - rec.rms[j]).abs() / rec.rms[j];
        assert!(rel <= 1e-8, "stage {j}: {rel:e}");
    }

    // the period-1 orbit as a period-2 orbit
    let (doubled, _) = orbit_at(&model, op.omega, 2, one.state);
    assert!(scaled_residual(&one.state, &doubled.state) <= 1e-9);
    let squared = sorted_eigenvalues(&(one.monodromy * one.monodromy));
    for (got, want) in doubled.floquet.multipliers.iter().zip(&squared) {
        assert!(
            (got - want).norm() <= 1e-8 * want.norm().max(1.0),
            "{got} vs {want}"
        );
    }
    assert_eq!(doubled.floquet.critical, Critical::Fold);
}

/// Every crossing counts as grazing below an absurd threshold: the converged orbit is refused
/// with the stage and the crossing speed, not differentiated silently.
#[test]
fn grazing_is_reported_with_its_place() {
    let model = ratio1();
    let op = OperatingPoint::new(0.5, 0.0);
    let mut map = PeriodMap::new(&model, op, 1, &SolveSettings::default()).unwrap();
    let settings = OrbitSettings {
        grazing_velocity: 1e3,
        ..OrbitSettings::default()
    };
    match map.shoot(model.static_state().fixed::<6>(), &settings) {
        Err(OrbitError::Grazing {
            stage,
            cycles,
            relative_velocity,
            ..
        }) => {
            assert_eq!(stage, gearphase::stage::Stage::I);
            assert!((0.0..2.0).contains(&cycles));
            assert!(relative_velocity.abs() < 1e3 && relative_velocity != 0.0);
        }
        other => panic!("expected grazing, got {other:?}"),
    }
}

/// A period multiple of zero and a non-finite start are refused by name.
#[test]
fn bad_settings_are_refused() {
    let model = ratio1();
    let op = OperatingPoint::new(0.8, 0.0);
    let zero = PeriodMap::new(&model, op, 0, &SolveSettings::default());
    assert!(zero.err().unwrap().to_string().contains("period_multiple"));
    let mut map = PeriodMap::new(&model, op, 1, &SolveSettings::default()).unwrap();
    let err = map
        .shoot([f64::NAN; 6], &OrbitSettings::default())
        .unwrap_err();
    assert!(err.to_string().contains("orbit start state"), "{err}");
}

fn gearphase(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn refused(args: &[&str], needle: &str) {
    let out = gearphase(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{args:?}: {err}");
    assert!(errors[0].contains(needle), "{args:?}: no '{needle}': {err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn cli_orbit_json_has_the_documented_fields() {
    let out = gearphase(&[
        "orbit", "--preset", "ratio1", "--omega", "0.8", "--phase", "0", "--json",
    ]);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["converged"], true);
    assert!(v["residual"].as_f64().unwrap() <= 1e-10);
    assert!(v["newton_iterations"].as_u64().is_some());
    assert_eq!(v["state"].as_array().unwrap().len(), 6);
    assert_eq!(v["period_mesh_cycles"], 2);
    assert!(v["rms_u1_dot"].as_f64().unwrap() > 0.0);
    assert!(v["rms_u3_dot"].as_f64().unwrap() > 0.0);
    assert_eq!(
        v["impact"],
        serde_json::json!(["single-sided", "single-sided"])
    );
    let ms = v["multipliers"].as_array().unwrap();
    assert_eq!(ms.len(), 6);
    let modulus = |m: &serde_json::Value| m[0].as_f64().unwrap().hypot(m[1].as_f64().unwrap());
    assert!((modulus(&ms[0]) - v["max_multiplier"].as_f64().unwrap()).abs() < 1e-12);
    assert!(ms.windows(2).all(|w| modulus(&w[0]) >= modulus(&w[1])));
    assert_eq!(v["stable"], false);
    assert_eq!(v["critical"], "period-doubling");
    assert!(v["marched_rms_u1_dot"].as_f64().unwrap() > 0.0);
}

#[test]
fn cli_orbit_refuses_bad_input_by_name() {
    refused(
        &["orbit", "--omega", "0.8", "--period-multiple", "0"],
        "period_multiple",
    );
    refused(&["orbit", "--omega", "0.8", "--from", "nowhere"], "--from");
    let diverging = "9.99e5,-9.99e5,9.99e5,9.99e5,-9.99e5,9.99e5";
    let args = [
        "orbit",
        "--omega",
        "0.8",
        "--from",
        "static",
        "--initial-state",
        diverging,
    ];
    refused(&args, "--initial-state");
    refused(&args, "diverged");
    // where the teeth separate Newton from the static state finds no descent: said so
    let args = ["orbit", "--omega", "0.8", "--from", "static"];
    refused(&args, "did not converge");
    refused(&args, "--from static");
}

/// ratio1 loses contact (stage I) below Omega ~1.2281: bisecting on Omega between a point with
/// crossings (1.2) and one without (1.25) closes in on the grazing orbit, which is refused with
/// its stage; the largest multiplier is continuous through it (the map is C1 there).
#[test]
fn the_onset_of_contact_loss_is_a_reported_graze() {
    let model = ratio1();
    let (mut lo, mut hi) = (1.2, 1.25);
    let mut moduli = (0.0, 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let op = OperatingPoint::new(mid, 0.0);
        let mut map = PeriodMap::new(&model, op, 1, &SolveSettings::default()).unwrap();
        match map.shoot(marched_start(&model, op), &OrbitSettings::default()) {
            Ok(o) if o.slowest_crossing.is_some() => {
                (lo, moduli.0) = (mid, o.floquet.max_modulus())
            }
            Ok(o) => (hi, moduli.1) = (mid, o.floquet.max_modulus()),
            Err(OrbitError::Grazing {
                stage,
                relative_velocity,
                ..
            }) => {
                assert_eq!(stage, gearphase::stage::Stage::I);
                assert!(relative_velocity.abs() < 1e-6);
                assert!((moduli.0 - moduli.1).abs() < 1e-6, "{moduli:?}");
                return;
            }
            Err(e) => panic!("Omega {mid}: {e}"),
        }
    }
    panic!("no graze met between {lo} and {hi}");
}

/// The period-2 orbit from the command line is stable, closes after 4 mesh cycles and has
/// the marched RMS; the readable summary names the period-1 orbit's instability.
#[test]
fn cli_orbit_period_two_and_text() {
    let out = gearphase(&[
        "orbit",
        "--omega",
        "0.8",
        "--period-multiple",
        "2",
        "--json",
    ]);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["period_mesh_cycles"], 4);
    assert_eq!(v["stable"], true);
    assert_eq!(v["critical"], "none");
    let (rms, marched) = (
        v["rms_u1_dot"].as_f64().unwrap(),
        v["marched_rms_u1_dot"].as_f64().unwrap(),
    );
    assert!(
        (rms - marched).abs() <= 1e-8 * marched,
        "{rms} vs {marched}"
    );
    let out = gearphase(&["orbit", "--omega", "0.8"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.contains("UNSTABLE: period-doubling"), "{text}");
    assert!(text.contains("Floquet multipliers"), "{text}");
}

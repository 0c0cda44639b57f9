//! The exact engine against its controls: the Runge-Kutta reference (checked converged by
//! halving its step), the independent oracle, its own exact RMS integrals, and grazing.

use gearphase::measure::Impact;
use gearphase::solve::exact::system::WITH_TE;
use gearphase::solve::{Engine, ExactEngine, Propagator, RmsMethod, SimState, Simulation};
use gearphase::stage::{PerStage, Stage};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};
use serde::Deserialize;

fn model(preset: &str, edit: impl FnOnce(&mut GearTrainParams)) -> Model {
    let mut p = GearTrainParams::load(preset).unwrap();
    edit(&mut p);
    Model::new(&p).unwrap()
}

fn settings(engine: Engine, steps: u32) -> SolveSettings {
    SolveSettings {
        engine,
        steps_per_cycle: steps,
        ..SolveSettings::default().marching()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

/// Both stages' RMS `a` within `tol` (relative) of `b`.
fn assert_close(a: &PerStage<f64>, b: &PerStage<f64>, tol: f64, what: &str) {
    for j in 0..a.len() {
        assert!(
            rel(a[j], b[j]) < tol,
            "{what}, stage {}: {} vs {}",
            j + 1,
            a[j],
            b[j]
        );
    }
}

/// Name, model, Omega, phase, expected impact regime (when pinned).
type Case = (&'static str, Model, f64, f64, Option<[Impact; 2]>);

/// Exact vs RK on points with no impact, single-sided and double-sided (back-side) impact, and
/// with a static transmission error. RK counts as converged where halving its step changes the
/// RMS by less than 1e-6; there the engines must agree to 1e-4 (they agree far better).
#[test]
fn exact_matches_converged_rk_across_impact_regimes() {
    let cases: Vec<Case> = vec![
        (
            "ratio2 light damping, no impact",
            model("ratio2", |p| p.zeta_m = 0.02.into()),
            1.6,
            0.0,
            Some([Impact::None, Impact::None]),
        ),
        (
            "ratio1 default, single-sided",
            model("ratio1", |_| {}),
            0.8,
            0.0,
            Some([Impact::SingleSided, Impact::SingleSided]),
        ),
        (
            "ratio1 zeta 0.03, Omega 1.6",
            model("ratio1", |p| p.zeta_m = 0.03.into()),
            1.6,
            0.1,
            None,
        ),
        (
            "ratio1 2000 N m, double-sided",
            model("ratio1", |p| p.torque_out_nm = 2000.0),
            0.8,
            0.0,
            Some([Impact::DoubleSided, Impact::DoubleSided]),
        ),
        (
            "ratio1 transmission error 5 um",
            model("ratio1", |p| p.te_amplitude_mm = [0.005, 0.003].into()),
            0.8,
            0.2,
            None,
        ),
    ];
    let mut seen = Vec::new();
    for (name, m, omega, phase, impact) in cases {
        let op = OperatingPoint::new(omega, phase);
        let rk = steady_state(&m, op, &settings(Engine::Rk, 256))
            .unwrap()
            .state;
        let rk2 = steady_state(&m, op, &settings(Engine::Rk, 512))
            .unwrap()
            .state;
        let ex = steady_state(&m, op, &settings(Engine::Exact, 512))
            .unwrap()
            .state;
        for j in 0..2 {
            let conv = rel(rk.rms[j], rk2.rms[j]);
            let diff = rel(ex.rms[j], rk2.rms[j]);
            eprintln!(
                "{name} stage {}: rk256 {:.10} rk512 {:.10} exact {:.10} (rk halving {conv:.1e}, exact-rk {diff:.1e})",
                j + 1,
                rk.rms[j],
                rk2.rms[j],
                ex.rms[j]
            );
            assert!(conv < 1e-6, "{name}: RK not converged ({conv:.1e})");
            assert!(diff < 1e-4, "{name}: exact vs RK {diff:.1e}");
            // RK's error shrinks 16x per halving: the exact engine sits at its limit
            assert!(diff < 4.0 * conv + 1e-9, "{name}: exact off the RK limit");
        }
        assert_eq!(ex.impact, rk2.impact, "{name}");
        if let Some(expected) = impact {
            assert_eq!(ex.impact, expected, "{name}");
        }
        assert!(ex.periodic, "{name}");
        seen.extend(ex.impact);
    }
    for regime in [Impact::None, Impact::SingleSided, Impact::DoubleSided] {
        assert!(seen.contains(&regime), "the grid lacks {regime}");
    }
}

#[derive(Deserialize)]
struct Oracle {
    sets: Vec<OracleSet>,
}
#[derive(Deserialize)]
struct OracleSet {
    teeth: Vec<u32>,
    points: Vec<OraclePoint>,
}
#[derive(Deserialize)]
struct OraclePoint {
    omega: f64,
    phase: f64,
    rms_u1_dot: f64,
    rms_u3_dot: f64,
    impact: [Impact; 2],
}

/// Against the independent oracle (an exact propagator cross-checked against DOP853; its own
/// numerical error is 1e-11 to 7e-11): 1e-9 relative at every point, far inside the 1e-4 of
/// docs/model.md section 9.
#[test]
fn exact_engine_matches_independent_oracle_to_1e9() {
    let oracle: Oracle = serde_json::from_str(include_str!("../data/oracle-points.json")).unwrap();
    let mut worst: f64 = 0.0;
    for set in oracle.sets {
        let params = GearTrainParams {
            teeth: PerStage::from_gears(set.teeth.clone()).unwrap(),
            ..GearTrainParams::default()
        };
        let m = Model::new(&params).unwrap();
        for p in set.points {
            let op = OperatingPoint::new(p.omega, p.phase);
            let s = steady_state(&m, op, &SolveSettings::default().marching())
                .unwrap()
                .state;
            let e = rel(s.rms[0], p.rms_u1_dot).max(rel(s.rms[1], p.rms_u3_dot));
            assert_eq!(
                s.impact, p.impact,
                "{:?} {} {}",
                set.teeth, p.omega, p.phase
            );
            assert!(
                e < 1e-9,
                "{:?} Omega {} phi {}: {e:.2e}",
                set.teeth,
                p.omega,
                p.phase
            );
            worst = worst.max(e);
        }
    }
    eprintln!("exact engine vs oracle: worst relative difference {worst:.2e}");
}

/// A round-off change of the initial state moves the steady state by round-off only: at
/// 17/41/19/37, Omega 0.5, phi 1/82 (an oracle point with a single-sided impact in each stage) a
/// 1e-15 relative change of `u1(0)` once moved the RMS by 3.3e-6. The crossing root could return
/// the stale far end of its bracket (Newton converging from one side, the closing probe still
/// on that side), placing a crossing late by up to a tenth of a step, and round-off decided when
/// that happened (`crossing::tests` has the polynomial). Now the change is below 1e-12.
#[test]
fn round_off_in_the_initial_state_stays_round_off() {
    let m = Model::new(&GearTrainParams {
        teeth: gearphase::stage::PerStage::from_gears(vec![17, 41, 19, 37]).unwrap(),
        ..GearTrainParams::default()
    })
    .unwrap();
    let op = OperatingPoint::new(0.5, 1.0 / 82.0);
    let base = steady_state(&m, op, &SolveSettings::default().marching())
        .unwrap()
        .state;
    for eps in [1e-15, 1e-13, 1e-11] {
        let mut y = m.static_state();
        y[0] *= 1.0 + eps;
        let settings = SolveSettings {
            initial: Some(y),
            ..SolveSettings::default().marching()
        };
        let s = steady_state(&m, op, &settings).unwrap().state;
        let d = rel(s.rms[0], base.rms[0]).max(rel(s.rms[1], base.rms[1]));
        assert!(d < 1e-12, "nudge {eps:e}: {d:.1e}");
    }
}

/// The closed-form (Van Loan) RMS equals the 512-per-cycle sampled one to ~1e-5 relative, on
/// smooth (no impact) and impacting responses, with and without transmission error.
#[test]
fn exact_rms_integrals_agree_with_uniform_samples() {
    let cases = [
        (model("ratio1", |_| {}), 0.8),
        (model("ratio1", |p| p.torque_out_nm = 2000.0), 0.8),
        (model("ratio2", |p| p.zeta_m = 0.02.into()), 1.6),
        (
            model("ratio1", |p| p.te_amplitude_mm = [0.005, 0.0].into()),
            0.5,
        ),
    ];
    for (m, omega) in cases {
        let op = OperatingPoint::new(omega, 0.0);
        let sampled = steady_state(&m, op, &SolveSettings::default().marching())
            .unwrap()
            .state;
        let exact = steady_state(
            &m,
            op,
            &SolveSettings {
                rms: RmsMethod::Exact,
                ..SolveSettings::default().marching()
            },
        )
        .unwrap()
        .state;
        let fine = steady_state(
            &m,
            op,
            &SolveSettings {
                samples_per_cycle: 2048,
                ..SolveSettings::default().marching()
            },
        )
        .unwrap()
        .state;
        for j in 0..2 {
            let d = rel(exact.rms[j], sampled.rms[j]);
            let d_fine = rel(exact.rms[j], fine.rms[j]);
            eprintln!(
                "{:?} omega {omega} stage {}: exact {:.10} sampled {:.10} ({d:.1e}; at 2048/cycle {d_fine:.1e})",
                m.teeth,
                j + 1,
                exact.rms[j],
                sampled.rms[j]
            );
            assert!(d < 1e-5, "{d:.1e}");
            // the sampling error is O(1/n^2) (kinks of u' at impacts and stiffness jumps):
            // 4x more samples, >= 8x closer to the exact integral
            assert!(d_fine < d / 8.0 + 1e-9, "{d_fine:.1e} vs {d:.1e}");
        }
        assert_eq!(exact.impact, sampled.impact);
        assert_eq!(exact.poincare.len(), sampled.poincare.len());
        assert!(exact.periodic);
    }
}

/// A periodic orbit that just grazes the backlash boundary: at Omega 0.7 stage I of ratio1
/// keeps contact without transmission error and loses it with a large one; bisecting the
/// stage-I error amplitude finds the orbit that just touches the boundary once per mesh cycle. The engine must
/// neither chatter (a bounded number of events per cycle) nor lose accuracy against RK there.
#[test]
fn grazing_contact_does_not_chatter() {
    let omega = 0.7;
    let at = |te_mm: f64| model("ratio1", |p| p.te_amplitude_mm = [te_mm, 0.0].into());
    let impact_at = |torque: f64| {
        let s = steady_state(&at(torque), OperatingPoint::new(omega, 0.0), &short())
            .unwrap()
            .state;
        s.impact[0]
    };
    let (mut lo, mut hi) = (1e-6, 0.05);
    assert_eq!(impact_at(lo), Impact::None);
    assert_ne!(impact_at(hi), Impact::None);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if impact_at(mid) == Impact::None {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    for torque in [lo, hi] {
        let m = at(torque);
        let st = short();
        let mut sim = Simulation::new(&m, OperatingPoint::new(omega, 0.0), &st).unwrap();
        let mut eng = ExactEngine::<WITH_TE>::new(&m, omega, 0.0, &st);
        let cycles = 200.0;
        eng.run(&mut sim.state, cycles, None).unwrap();
        let per_cycle = eng.stats.crossings as f64 / cycles;
        eprintln!(
            "stage-I error {torque:.9} mm: {per_cycle:.3} crossings and {:.3} exact checks per cycle",
            eng.stats.checks as f64 / cycles
        );
        assert!(
            per_cycle <= 4.0,
            "chattering: {per_cycle} crossings per cycle"
        );
        let ex = steady_state(&m, OperatingPoint::new(omega, 0.0), &st)
            .unwrap()
            .state;
        eprintln!(
            "  exact {:?} {:?} periodic {} ({:.1e})",
            ex.rms, ex.impact, ex.periodic, ex.halves_difference
        );
        assert!(ex.periodic);
        let rk = steady_state(
            &m,
            OperatingPoint::new(omega, 0.0),
            &SolveSettings {
                engine: Engine::Rk,
                ..st.clone()
            },
        )
        .unwrap()
        .state;
        assert_close(&ex.rms, &rk.rms, 1e-6, "exact vs RK");
    }
}

fn short() -> SolveSettings {
    SolveSettings {
        transient_cycles: 150,
        record_cycles: 20,
        ..SolveSettings::default().marching()
    }
}

/// Streaming in arbitrary chunks (as the dashboard does) gives the same state as one run.
#[test]
fn running_in_chunks_equals_one_run() {
    let m = model("ratio2", |_| {});
    let st = SolveSettings::default().marching();
    let op = OperatingPoint::new(0.8, 0.013);
    let mut one = Simulation::new(&m, op, &st).unwrap();
    one.advance_to(60.0, None).unwrap();
    let mut chunks = Simulation::new(&m, op, &st).unwrap();
    let mut c: f64 = 0.0;
    let mut k = 0;
    while c < 60.0 {
        // uneven chunks, ending anywhere (mid-substep, near piece ends, after round-off sums)
        c = (c + [0.37, 0.1, 0.1, 0.5][k % 4]).min(60.0);
        chunks.advance_to(c, None).unwrap();
        k += 1;
    }
    let s: SimState = chunks.state;
    let diff = (0..6)
        .map(|i| (s.y[i] - one.state.y[i]).abs())
        .fold(0.0, f64::max);
    eprintln!("chunks vs one run: {diff:.2e} {:?} {:?}", s.y, one.state.y);
    assert!(diff < 1e-9, "{diff:.2e}");
    assert_eq!(s.contact, one.state.contact);
}

/// The sampled RMS summed in closed form per segment (what the recorder uses with the exact
/// engine) equals the RMS taken here sample by sample from the dense output (the kept series),
/// on smooth and impacting responses, with and without transmission error.
#[test]
fn closed_form_sample_sums_equal_sample_by_sample() {
    // 40 cycles; and 120, enough system periods of ratio1 (2 cycles) for the engine to defer
    // the sums of recurring segments and resolve them from their moments
    let cases = [
        (model("ratio1", |_| {}), 0.8, 40),
        (model("ratio1", |_| {}), 0.8, 120),
        (model("ratio2", |_| {}), 1.3, 40),
        (model("ratio1", |p| p.torque_out_nm = 2000.0), 0.5, 40),
        (model("ratio1", |p| p.torque_out_nm = 2000.0), 0.5, 120),
        (
            model("ratio3", |p| p.te_amplitude_mm = [0.005, 0.003].into()),
            0.7,
            40,
        ),
    ];
    for (m, omega, record) in &cases {
        let op = OperatingPoint::new(*omega, 0.1);
        let settings = SolveSettings {
            transient_cycles: 60,
            record_cycles: *record,
            keep_series: true,
            ..SolveSettings::default().marching()
        };
        let s = steady_state(m, op, &settings).unwrap().state;
        let samples = &s.series.as_ref().unwrap().samples;
        assert_eq!(
            samples.len() as u64,
            s.record_cycles * settings.samples_per_cycle as u64
        );
        for (j, col) in [3, 5].into_iter().enumerate() {
            let n = samples.len() as f64;
            let mean = samples.iter().map(|x| x.y[col]).sum::<f64>() / n;
            let var = samples
                .iter()
                .map(|x| (x.y[col] - mean).powi(2))
                .sum::<f64>()
                / n;
            let e = rel(s.rms[j], var.sqrt());
            assert!(e < 1e-11, "Omega {omega} stage {j}: {e:.1e}");
            // the halves: whole system periods from each end
            let per = (s.system_period_cycles * settings.samples_per_cycle) as usize;
            let half = samples.len() / per / 2 * per;
            for (h, part) in [&samples[..half], &samples[samples.len() - half..]]
                .into_iter()
                .enumerate()
            {
                let n = part.len() as f64;
                let mean = part.iter().map(|x| x.y[col]).sum::<f64>() / n;
                let var = part.iter().map(|x| (x.y[col] - mean).powi(2)).sum::<f64>() / n;
                assert!(rel(s.rms_halves[h][j], var.sqrt()) < 1e-11, "half {h}");
            }
        }
    }
}

/// The grid runner shares the exact engine's Omega-only parts (systems, sample tables) between
/// the points of one Omega; each point's result is still the one of its own run, to the bit.
#[test]
fn shared_omega_parts_leave_every_point_as_it_was() {
    use gearphase::solve::Cancel;
    use gearphase::sweep::{GridCell, run_grid};
    for m in [
        model("ratio2", |_| {}),
        model("ratio3", |p| p.te_amplitude_mm = [0.005, 0.003].into()),
    ] {
        // marching in both: the grid against `steady_state` alone
        let settings = SolveSettings {
            transient_cycles: 60,
            record_cycles: 40,
            steady: gearphase::solve::Steady::March,
            ..SolveSettings::default().marching()
        };
        let points: Vec<OperatingPoint> = [0.7, 1.1]
            .into_iter()
            .flat_map(|omega| {
                m.phasing
                    .grid(5)
                    .into_iter()
                    .map(move |p| OperatingPoint::new(omega, p))
            })
            .collect();
        let none = |_: &GridCell, _: usize, _: usize| {};
        let cells = run_grid(&m, &points, &settings, &Cancel::new(), &none).unwrap();
        for (cell, op) in cells.iter().zip(&points) {
            let alone = steady_state(&m, *op, &settings).unwrap().state;
            assert_eq!(cell.rms, alone.rms, "{op:?}");
        }
    }
}

/// The drift solution the sample sums are centred on (`system::drift`) is a solution: the
/// matrix exponential carries it into itself in contact, and along `z_a + t [v, 0, 0]` with a
/// stage separated (the velocity rows constant). Without damping a separated gear accelerates
/// and there is none.
#[test]
fn drift_solution_is_carried_by_the_exponential() {
    use gearphase::model::Contact;
    use gearphase::solve::exact::expm::expm;
    use gearphase::solve::exact::system::{Lti, PLAIN, drift, level_index, state_index};
    let m = model("ratio1", |_| {});
    let lti = Lti::<PLAIN>::new(&m, 0.8);
    let h = 0.7;
    let mut separated = 0;
    for l in [[0, 0], [1, 0], [0, 1], [1, 1]] {
        for c0 in Contact::ALL {
            for c1 in Contact::ALL {
                let a = lti.a[state_index(level_index(l, 2), [c0, c1])];
                let za = drift(&a).expect("a drift solution with damping");
                let mut want = za;
                for j in 0..3 {
                    want[j] += h * za[3 + j];
                }
                let got = expm(&a, h) * za;
                let err = (got - want).amax();
                assert!(err < 1e-13 * za.amax(), "{l:?} {c0:?} {c1:?}: {err:e}");
                let open = [c0, c1].map(|c| c == Contact::Separated);
                assert_eq!(za[3] != 0.0, open[0], "{l:?} {c0:?} {c1:?}: v1 = {}", za[3]);
                assert_eq!(za[5] != 0.0, open[1], "{l:?} {c0:?} {c1:?}: v3 = {}", za[5]);
                separated += usize::from(open[0] || open[1]);
            }
        }
    }
    assert_eq!(separated, 4 * 5);
    let undamped = model("ratio1", |p| {
        p.zeta_m = 0.0.into();
        p.zeta_s = 0.0.into();
    });
    let lti = Lti::<PLAIN>::new(&undamped, 0.8);
    let s = state_index(0, [Contact::Separated, Contact::Drive]);
    assert!(drift(&lti.a[s]).is_none());
    let s = state_index(0, [Contact::Drive, Contact::Drive]);
    assert!(drift(&lti.a[s]).is_some());
}

/// A vibration a billion times smaller than the half clearance (torque 1e-6 N m) keeps its
/// digits. Before the sums were centred on the drift solution, the closed-form sums of squares
/// of `u'` (quadratic forms of a state holding displacements near 1 and the constant 1) lost
/// them: u1' came out 7.48e-9, u3' 0, and the record "NOT periodic". The check is against the
/// engine's own sample series (chained sample by sample, a different computation) and
/// against RK.
#[test]
fn a_tiny_vibration_keeps_its_rms_digits() {
    let m = model("ratio1", |p| p.torque_out_nm = 1e-6);
    let op = OperatingPoint::new(0.8, 0.0);
    let exact = SolveSettings {
        keep_series: true,
        ..settings(Engine::Exact, 512)
    };
    let s = steady_state(&m, op, &exact).unwrap().state;
    let series = s.series.as_ref().unwrap();
    for (j, stage) in [Stage::I, Stage::II].into_iter().enumerate() {
        let v = series.mesh_velocity(stage);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
        assert!(sd > 1e-10 && sd < 1e-8, "stage {j}: {sd:e}");
        assert!(rel(s.rms[j], sd) < 1e-6, "stage {j}: {} vs {sd}", s.rms[j]);
    }
    assert!(s.periodic, "halves differ by {:e}", s.halves_difference);
    let rk = steady_state(&m, op, &settings(Engine::Rk, 512))
        .unwrap()
        .state;
    let closed = steady_state(
        &m,
        op,
        &SolveSettings {
            rms: RmsMethod::Exact,
            ..settings(Engine::Exact, 512)
        },
    )
    .unwrap()
    .state;
    assert_close(&s.rms, &rk.rms, 1e-5, "sampled vs RK");
    assert_close(&closed.rms, &s.rms, 1e-4, "integrated vs sampled");
}

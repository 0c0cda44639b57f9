//! The solver against closed forms, conservation laws and its own convergence rate.

use gearphase::model::Contact;
use gearphase::solve::{Engine, Observer, Segment, Simulation};
use gearphase::stage::Stage;
use gearphase::stiffness::{RectangularWave, Staircase};
use gearphase::{Error, GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};
use nalgebra::{Complex, Matrix3, Vector3};

/// Replace both rectangular waves by constant stiffness with the same mean (eps = 2 exactly:
/// always two pairs, `k/kbar = 1`).
fn constant_stiffness(mut m: Model) -> Model {
    let kbar = m.mean_stiffness();
    m.waves = kbar.map(|&k| RectangularWave::new(2.0, k / 2.0));
    m.stairs = m.waves.map(Staircase::rect);
    m
}

/// Runge-Kutta reference settings with `spc` steps per stage-I cycle.
fn settings(spc: u32) -> SolveSettings {
    SolveSettings {
        engine: Engine::Rk,
        steps_per_cycle: spc,
        ..SolveSettings::default().marching()
    }
}

/// Both engines, for the checks that hold for any correct engine.
const ENGINES: [Engine; 2] = [Engine::Rk, Engine::Exact];

/// Records which contact regions were visited.
#[derive(Default)]
struct Regions(Vec<[Contact; 2]>);
impl Observer for Regions {
    fn segment(&mut self, seg: &dyn Segment) {
        self.0.push(seg.contact().fixed::<2>());
    }
}

#[test]
fn constant_stiffness_te_response_matches_closed_form() {
    // SI equations: x'' + G Cx x' + G Kx x = G Kx e + const, e = [a1 sin(w1 t), 0, a2 sin(w2 t + 2 pi phi)]
    let params = GearTrainParams {
        teeth: gearphase::stage::PerStage::from_gears(vec![17, 41, 19, 37]).unwrap(),
        te_amplitude_mm: [0.001, 0.0007].into(),
        ..Default::default()
    };
    let model = constant_stiffness(Model::new(&params).unwrap());
    let (omega, phi) = (0.6, 0.01);
    for engine in ENGINES {
        let settings = SolveSettings {
            engine,
            ..SolveSettings::default().marching()
        };
        let s = steady_state(&model, OperatingPoint::new(omega, phi), &settings)
            .unwrap()
            .state;
        check_closed_form(&model, omega, &s);
    }
}

fn check_closed_form(model: &Model, omega: f64, s: &gearphase::measure::SteadyState) {
    assert_eq!(
        s.impact,
        [gearphase::measure::Impact::None; 2],
        "the closed form needs contact kept"
    );

    let kbar = model.mean_stiffness();
    let g = Matrix3::from_fn(|i, j| Complex::new(model.g[i][j], 0.0));
    let kx = Matrix3::from_diagonal(
        &Vector3::new(
            kbar[0],
            model.shafts[gearphase::stage::Shaft::FIRST].stiffness,
            kbar[1],
        )
        .map(|v| Complex::new(v, 0.0)),
    );
    let cx = Matrix3::from_diagonal(
        &Vector3::new(
            model.c_mesh[0],
            model.shafts[gearphase::stage::Shaft::FIRST].damping,
            model.c_mesh[1],
        )
        .map(|v| Complex::new(v, 0.0)),
    );
    let w1 = omega * model.wn;
    let r = 19.0 / 41.0;
    let b1 = 0.05e-3;
    let mut var = [0.0f64; 2];
    for (w, e) in [
        (w1, Vector3::new(1e-6, 0.0, 0.0)),
        (r * w1, Vector3::new(0.0, 0.0, 0.7e-6)),
    ] {
        let iw = Complex::new(0.0, w);
        let a =
            Matrix3::identity().map(|v: f64| Complex::new(-w * w * v, 0.0)) + g * cx * iw + g * kx;
        let rhs = g * kx * e.map(|v| Complex::new(v, 0.0));
        let x = a.lu().solve(&rhs).unwrap();
        // dimensionless velocity amplitude |i w X| / (b1 wn); a sinusoid's RMS is amplitude / sqrt 2
        var[0] += (x[0] * iw).norm_sqr() / (b1 * model.wn).powi(2) / 2.0;
        var[1] += (x[2] * iw).norm_sqr() / (b1 * model.wn).powi(2) / 2.0;
    }
    for (j, v) in var.iter().enumerate() {
        let exact = v.sqrt();
        let rel = (s.rms[j] - exact).abs() / exact;
        assert!(
            rel < 5e-3,
            "stage {}: {} vs closed form {exact} ({rel:.2e})",
            j + 1,
            s.rms[j]
        );
        // it actually converges much tighter than the 0.5 % the issue asks for
        assert!(rel < 1e-4, "stage {}: {rel:.2e}", j + 1);
    }
}

fn final_state(
    model: &Model,
    op: OperatingPoint,
    spc: u32,
    cycles: f64,
) -> ([f64; 6], Vec<[Contact; 2]>) {
    let mut sim = Simulation::new(model, op, &settings(spc)).unwrap();
    let mut regions = Regions::default();
    sim.advance_to(cycles, Some(&mut regions)).unwrap();
    (sim.state.y.fixed::<6>(), regions.0)
}

fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn rk_error_falls_sixteenfold_when_the_step_halves() {
    // smooth case: rectangular waves (step edges on every switch) at an Omega where contact is never lost
    let params = GearTrainParams {
        teeth: gearphase::stage::PerStage::from_gears(vec![17, 41, 19, 37]).unwrap(),
        ..Default::default()
    };
    let model = Model::new(&params).unwrap();
    let op = OperatingPoint::new(1.5, 0.005);
    let (reference, regions) = final_state(&model, op, 2048, 10.0);
    assert!(
        regions.iter().all(|r| *r == [Contact::Drive; 2]),
        "the smooth case must keep contact"
    );
    let errors: Vec<f64> = [8, 16, 32]
        .iter()
        .map(|&n| distance(&final_state(&model, op, n, 10.0).0, &reference))
        .collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (12.0..21.0).contains(&ratio),
            "error ratio {ratio} (errors {errors:?})"
        );
    }
}

#[test]
fn halving_the_step_on_a_backlash_case_changes_rms_little() {
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let op = OperatingPoint::new(0.8, 0.1);
    let a = steady_state(&model, op, &settings(128)).unwrap().state;
    let b = steady_state(&model, op, &settings(256)).unwrap().state;
    assert_ne!(
        a.impact[0],
        gearphase::measure::Impact::None,
        "a backlash case loses contact"
    );
    for j in 0..2 {
        let rel = (a.rms[j] - b.rms[j]).abs() / b.rms[j];
        assert!(rel < 5e-3, "stage {}: {rel:.2e}", j + 1);
    }
}

#[test]
fn static_state_stays_static_under_constant_stiffness() {
    let model =
        constant_stiffness(Model::new(&GearTrainParams::preset("ratio2").unwrap()).unwrap());
    let y0 = model.static_state();
    for engine in ENGINES {
        let s = SolveSettings {
            engine,
            steps_per_cycle: 64,
            ..SolveSettings::default().marching()
        };
        let mut sim = Simulation::new(&model, OperatingPoint::new(0.9, 0.01), &s).unwrap();
        let mut regions = Regions::default();
        sim.advance_to(50.0, Some(&mut regions)).unwrap();
        assert!(regions.0.iter().all(|r| *r == [Contact::Drive; 2]));
        let drift = distance(&sim.state.y.fixed::<6>(), &y0.fixed::<6>());
        assert!(
            drift < 1e-10 * distance(&y0.fixed::<6>(), &[0.0; 6]),
            "{engine:?}: drift {drift}"
        );
    }
}

#[test]
fn undamped_unforced_linear_system_keeps_its_energy() {
    // zero damping, constant stiffness; deviations from the static state obey the unforced
    // linear equations, whose energy 1/2 x'^T G^-1 x' + 1/2 sum k_i (x_i - xs_i)^2 is conserved.
    let params = GearTrainParams {
        zeta_m: 0.0.into(),
        zeta_s: 0.0.into(),
        ..GearTrainParams::preset("ratio1").unwrap()
    };
    let model = constant_stiffness(Model::new(&params).unwrap());
    let ys = model.static_state();
    let mut y0 = ys;
    y0[0] += 0.05;
    y0[5] -= 0.03;
    let b1 = 0.05e-3;
    let rb2 = model.gears[gearphase::stage::Stage::I].driven.base_radius;
    let to_x = |y: &[f64; 6]| {
        let d = [y[0] - ys[0], y[1] - ys[1], y[2] - ys[2]];
        let scale = [b1, b1 / rb2, b1];
        let x = Vector3::from_fn(|i, _| d[i] * scale[i]);
        let v = Vector3::from_fn(|i, _| y[i + 3] * scale[i] * model.wn);
        (x, v)
    };
    let kbar = model.mean_stiffness();
    let kx = Matrix3::from_diagonal(&Vector3::new(
        kbar[0],
        model.shafts[gearphase::stage::Shaft::FIRST].stiffness,
        kbar[1],
    ));
    let ginv = Matrix3::from_fn(|i, j| model.g[i][j])
        .try_inverse()
        .unwrap();
    let energy = |y: &[f64; 6]| {
        let (x, v) = to_x(y);
        0.5 * (v.transpose() * ginv * v)[0] + 0.5 * (x.transpose() * kx * x)[0]
    };
    for engine in ENGINES {
        let s = SolveSettings {
            engine,
            initial: Some(y0),
            steps_per_cycle: 256,
            ..SolveSettings::default().marching()
        };
        let mut sim = Simulation::new(&model, OperatingPoint::new(1.3, 0.0), &s).unwrap();
        let mut regions = Regions::default();
        sim.advance_to(100.0, Some(&mut regions)).unwrap();
        assert!(
            regions.0.iter().all(|r| *r == [Contact::Drive; 2]),
            "the linear case keeps contact"
        );
        let (e0, e1) = (energy(&y0.fixed::<6>()), energy(&sim.state.y.fixed::<6>()));
        assert!(e0 > 0.0);
        let drift = (e1 - e0).abs() / e0;
        assert!(drift < 1e-7, "{engine:?}: energy drift {drift:.2e}");
    }
}

#[test]
fn a_blow_up_is_reported_with_its_place_not_printed() {
    let mut model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    model.k[0][0] = -3.0; // an unstable system: exponential growth
    let e = steady_state(
        &model,
        OperatingPoint::new(0.8, 0.0),
        &SolveSettings::default().marching(),
    )
    .unwrap_err();
    match &e {
        Error::Diverged { tau, place, .. } => {
            assert!(tau.is_finite() && *tau > 0.0);
            assert!(place.contains("stage") || place.contains("shaft"));
        }
        other => panic!("expected a divergence error, got {other}"),
    }
    assert!(e.to_string().contains("tau ="));
}

#[test]
fn phases_a_range_apart_give_the_same_steady_state() {
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let a = steady_state(
        &model,
        OperatingPoint::new(1.2, 0.1),
        &SolveSettings::default().marching(),
    )
    .unwrap()
    .state;
    let b = steady_state(
        &model,
        OperatingPoint::new(1.2, 0.6),
        &SolveSettings::default().marching(),
    )
    .unwrap()
    .state;
    assert_eq!(a.rms, b.rms);
    assert!((b.phase_canonical - 0.1).abs() < 1e-12);
}

#[test]
fn sampled_series_is_consistent_with_rms() {
    let model = Model::new(&GearTrainParams::preset("ratio3").unwrap()).unwrap();
    let s = SolveSettings {
        keep_series: true,
        ..SolveSettings::default().marching()
    };
    let r = steady_state(&model, OperatingPoint::new(0.5, 0.0), &s)
        .unwrap()
        .state;
    let series = r.series.as_ref().unwrap();
    assert_eq!(series.samples.len() as u64, r.record_cycles * 512);
    let rms = gearphase::measure::rms_about_mean(&series.mesh_velocity(gearphase::stage::Stage::I));
    assert!((rms - r.rms[0]).abs() < 1e-12 * rms.max(1.0));
    // samples are uniform from the window start
    assert_eq!(series.samples[0].cycles, r.transient_cycles as f64);
    assert_eq!(
        r.poincare.len() as u64,
        r.record_cycles / r.system_period_cycles as u64
    );
}

/// `Model::fastest_rate` (the 6x6 state matrices' eigenvalues) against the undamped 3x3
/// problem: with no damping the fastest rate is the largest natural frequency at both stages'
/// higher stiffness level, `sqrt(max eig(K diag(kappa_1, 1, kappa_2)))`.
#[test]
fn fastest_rate_is_the_highest_natural_frequency_when_undamped() {
    for preset in ["ratio1", "ratio2", "ratio3"] {
        let params = GearTrainParams {
            zeta_m: 0.0.into(),
            zeta_s: 0.0.into(),
            ..GearTrainParams::preset(preset).unwrap()
        };
        let m = Model::new(&params).unwrap();
        let kappa = m.waves.map(|w| w.relative(w.min_pairs() + 1));
        let d = [kappa[0], 1.0, kappa[1]];
        let kd = Matrix3::from_fn(|i, j| m.k[i][j] * d[j]);
        let w2 = kd
            .complex_eigenvalues()
            .iter()
            .map(|l: &Complex<f64>| l.re)
            .fold(0.0, f64::max);
        let rate = m.fastest_rate();
        assert!(
            (rate - w2.sqrt()).abs() < 1e-9 * rate,
            "{preset}: {rate} against {}",
            w2.sqrt()
        );
    }
}

/// RK4's stability function `R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24` keeps `|R| <= 1` on the
/// left half-disc of radius `RK4_STABILITY_RADIUS`, and the radius is tight: at 120 degrees
/// `|R| > 1` just beyond it.
#[test]
fn rk4_stability_radius_lies_inside_its_stability_region() {
    use gearphase::solve::rk::RK4_STABILITY_RADIUS;
    let r =
        |z: Complex<f64>| (1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0).norm();
    for k in 0..=1800 {
        let th = (90.0 + 0.1 * k as f64).to_radians();
        for s in [0.25, 0.5, 0.75, 1.0] {
            let z = Complex::from_polar(s * RK4_STABILITY_RADIUS, th);
            assert!(r(z) <= 1.0 + 1e-12, "|R| = {} at {z}", r(z));
        }
    }
    let beyond = Complex::from_polar(RK4_STABILITY_RADIUS + 0.05, 120f64.to_radians());
    assert!(r(beyond) > 1.0);
}

/// A Runge-Kutta step outside RK4's stability region is refused with the parameter named and
/// the steps it needs (small Omega: a cycle is `2 pi / Omega` time units). Those steps run, and
/// at the steps for `|lambda| h <= 0.5` the RMS matches the exact engine (independent of RK).
#[test]
fn rk_refuses_unstable_steps_and_the_steps_it_names_converge() {
    use gearphase::solve::rk::{RK4_RESOLVED, RK4_STABILITY_RADIUS, steps_for};
    let m = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let rk = |steps: u32| SolveSettings {
        engine: Engine::Rk,
        steps_per_cycle: steps,
        transient_cycles: 100,
        record_cycles: 20,
        ..SolveSettings::default().marching()
    };
    let op = OperatingPoint::new(0.003, 0.0);
    match Simulation::new(&m, op, &rk(512)) {
        Err(Error::InvalidParameter { param, hints, .. }) => {
            assert_eq!(param, "steps_per_cycle");
            let need = steps_for(&m, 0.003, RK4_STABILITY_RADIUS);
            // the hint names the steps the stability region needs and those for an accurate RMS
            assert!(
                hints.iter().any(|h| matches!(
                    h,
                    gearphase::error::Hint::StepsPerCycle { min, .. } if *min == need
                )),
                "{hints:?}"
            );
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("an unstable step was accepted"),
    }
    let need = steps_for(&m, 0.003, RK4_STABILITY_RADIUS) as u32;
    assert!(Simulation::new(&m, op, &rk(need)).is_ok());
    assert!(Simulation::new(&m, op, &rk(need - 1)).is_err());
    // the grid runner refuses before any work
    let cancel = gearphase::solve::Cancel::new();
    let r = gearphase::sweep::run_grid(
        &m,
        &[OperatingPoint::new(0.8, 0.0), op],
        &rk(512),
        &cancel,
        &|_: &gearphase::sweep::GridCell, _: usize, _: usize| {},
    );
    assert!(matches!(r, Err(Error::InvalidParameter { .. })));
    // resolved steps at Omega 0.01 agree with the exact engine
    let op = OperatingPoint::new(0.01, 0.0);
    let steps = steps_for(&m, 0.01, RK4_RESOLVED) as u32;
    let a = steady_state(&m, op, &rk(steps)).unwrap().state;
    let b = steady_state(
        &m,
        op,
        &SolveSettings {
            engine: Engine::Exact,
            ..rk(steps)
        },
    )
    .unwrap()
    .state;
    for j in 0..2 {
        let rel = (a.rms[j] - b.rms[j]).abs() / b.rms[j];
        assert!(rel < 1e-3, "stage {}: {rel:.2e} at {steps} steps", j + 1);
    }
}

/// The steady mesh velocities `[u1', u3']` at dimensionless time `tau` of the constant-stiffness
/// model in permanent contact, driven by its harmonic transmission errors: in SI,
/// `x'' + G Cx x' + G Kx x = G Kx e + const` with `e = [a1 sin(w1 t), 0, a2 sin(w2 t + 2 pi phi)]`,
/// each harmonic `Im(X e^{iwt})` with `(-w^2 + iw G Cx + G Kx) X = G Kx E`.
fn closed_form_velocities(model: &Model, omega: f64, phase: f64) -> impl Fn(f64) -> [f64; 2] {
    let c = |v: f64| Complex::new(v, 0.0);
    let shaft = model.shafts[gearphase::stage::Shaft::FIRST];
    let kbar = model.mean_stiffness();
    let g = Matrix3::from_fn(|i, j| c(model.g[i][j]));
    let kx = Matrix3::from_diagonal(&Vector3::new(kbar[0], shaft.stiffness, kbar[1]).map(c));
    let cx = Matrix3::from_diagonal(
        &Vector3::new(model.c_mesh[0], shaft.damping, model.c_mesh[1]).map(c),
    );
    let w1 = omega * model.wn;
    let w2 = model.phasing.mesh_ratio() * w1;
    let b1 = model.params.backlash_mm[0] * 1e-3;
    let a = model.params.te_amplitude_mm.map(|&v| v * 1e-3);
    let rotate = Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * phase);
    let harmonics = [
        (w1, Vector3::new(c(a[0]), c(0.0), c(0.0))),
        (w2, Vector3::new(c(0.0), c(0.0), rotate * a[1])),
    ]
    .map(|(w, e)| {
        let iw = Complex::new(0.0, w);
        let lhs = Matrix3::identity().map(|v: f64| c(-w * w * v)) + g * cx * iw + g * kx;
        let x = lhs.lu().solve(&(g * kx * e)).unwrap();
        (w, x * iw / c(b1 * model.wn))
    });
    move |tau: f64| {
        let t = tau / model.wn;
        let at = |row: usize| {
            harmonics
                .iter()
                .map(|(w, v)| (v[row] * Complex::from_polar(1.0, w * t)).im)
                .sum::<f64>()
        };
        [at(0), at(2)]
    }
}

#[test]
fn linear_contact_law_matches_the_closed_form_where_backlash_loses_contact() {
    // TE amplitudes of twice the half backlash: the backlash model separates, the linear
    // time-varying model (here with constant stiffness) is a forced linear oscillator
    let params = GearTrainParams {
        teeth: gearphase::stage::PerStage::from_gears(vec![17, 41, 19, 37]).unwrap(),
        te_amplitude_mm: [0.1, 0.07].into(),
        ..Default::default()
    };
    let (omega, phi) = (0.6, 0.01);
    let linear = GearTrainParams {
        contact: gearphase::params::ContactLaw::Linear,
        ..params.clone()
    };
    for engine in ENGINES {
        let settings = SolveSettings {
            engine,
            keep_series: true,
            // the slowest mode decays by ~1e-5 over the default 300 cycles: five times that
            transient_cycles: 1500,
            ..SolveSettings::default().marching()
        };
        let op = OperatingPoint::new(omega, phi);
        let backlash = constant_stiffness(Model::new(&params).unwrap());
        let s = steady_state(&backlash, op, &settings).unwrap().state;
        assert_ne!(s.impact[0], gearphase::measure::Impact::None, "{engine}");

        let model = constant_stiffness(Model::new(&linear).unwrap());
        let s = steady_state(&model, op, &settings).unwrap().state;
        let exact = closed_form_velocities(&model, omega, s.phase_canonical);
        let series = s.series.as_ref().unwrap();
        let peak = series
            .samples
            .iter()
            .map(|p| exact(p.tau)[0].abs().max(exact(p.tau)[1].abs()))
            .fold(0.0, f64::max);
        // RK4 at its default step is accurate to ~1e-6, the exact engine to round-off
        let tol = if engine == Engine::Rk { 1e-5 } else { 1e-9 };
        assert!(peak > 1.0, "a response larger than the clearance: {peak}");
        for p in &series.samples {
            let want = exact(p.tau);
            for (j, stage) in [Stage::I, Stage::II].into_iter().enumerate() {
                let got = p.mesh_velocity(stage);
                assert!(
                    (got - want[j]).abs() < tol * peak,
                    "{engine} stage {stage} at tau {}: {got} vs closed form {}",
                    p.tau,
                    want[j]
                );
            }
        }
    }
}

#[test]
fn contact_law_reads_from_toml_and_is_written_only_when_linear() {
    use gearphase::params::ContactLaw;
    let path = std::path::Path::new("linear.toml");
    let p = GearTrainParams::from_toml("contact = \"linear\"\n", path).unwrap();
    assert_eq!(p.contact, ContactLaw::Linear);
    assert!(
        toml::to_string(&p)
            .unwrap()
            .contains("contact = \"linear\"")
    );
    let text = toml::to_string(&GearTrainParams::default()).unwrap();
    assert!(!text.contains("contact ="), "{text}");
    let err = GearTrainParams::from_toml("contact = \"rigid\"\n", path).unwrap_err();
    assert!(err.to_string().contains("backlash, linear"), "{err}");
}

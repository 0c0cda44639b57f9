//! Trains of 1 to 4 stages (issue 26): the model's physics checked against independent
//! solutions written here, and the refusals of bad input.

use gearphase::solve::{OperatingPoint, Phases};
use gearphase::stage::{Pair, PerStage, Stage};
use gearphase::{GearTrainParams, Model, SolveSettings, steady_state};
use nalgebra::{DMatrix, SymmetricEigen};

fn preset(name: &str) -> Model {
    Model::new(&GearTrainParams::preset(name).unwrap()).unwrap()
}

/// The undamped train in physical angles `th_1..th_2n`: mass matrix `diag(I)` and the stiffness
/// matrix of the meshes' springs `k_i (rb_{2i-1} th_{2i-1} - rb_{2i} th_{2i})^2 / 2` and the
/// shafts' `ks (th_{2i} - th_{2i+1})^2 / 2` (mean mesh stiffness, contact closed). Its
/// `2n - 1` non-zero natural frequencies [rad/s], ascending (one rigid-body mode dropped).
fn physical_frequencies(m: &Model) -> Vec<f64> {
    let n = m.stages();
    let gears = 2 * n;
    let rb: Vec<f64> = m.gears.gears().map(|g| g.base_radius).collect();
    let inertia: Vec<f64> = m.inertia.gears().copied().collect();
    let kbar = m.mean_stiffness();
    let mut k = DMatrix::<f64>::zeros(gears, gears);
    let mut spring = |a: usize, b: usize, ca: f64, cb: f64, stiffness: f64| {
        // energy stiffness (ca th_a - cb th_b)^2 / 2
        k[(a, a)] += stiffness * ca * ca;
        k[(b, b)] += stiffness * cb * cb;
        k[(a, b)] -= stiffness * ca * cb;
        k[(b, a)] -= stiffness * ca * cb;
    };
    for s in 0..n {
        spring(2 * s, 2 * s + 1, rb[2 * s], rb[2 * s + 1], kbar[s]);
    }
    for (i, shaft) in m.shafts.iter().enumerate() {
        spring(2 * i + 1, 2 * i + 2, 1.0, 1.0, shaft.stiffness);
    }
    let scale = DMatrix::from_fn(gears, gears, |i, j| {
        if i == j { 1.0 / inertia[i].sqrt() } else { 0.0 }
    });
    let sym = &scale * k * &scale;
    let mut w2: Vec<f64> = SymmetricEigen::new(sym)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    w2.sort_by(f64::total_cmp);
    // the rigid-body mode: a zero eigenvalue up to round-off
    assert!(w2[0].abs() < 1e-9 * w2[gears - 1], "rigid mode {}", w2[0]);
    w2[1..].iter().map(|v| v.sqrt()).collect()
}

/// The model's linear natural frequencies (from `G` in mesh and twist coordinates) equal the
/// physical-angle eigen-solution's for every stage count.
#[test]
fn natural_frequencies_match_an_eigen_solution_in_physical_angles() {
    for name in [
        "single",
        "ratio2",
        "reducer3",
        "reducer3-coprime",
        "reducer4",
    ] {
        let m = preset(name);
        let ours = m.linear_modes().natural_frequencies;
        let truth = physical_frequencies(&m);
        assert_eq!(ours.len(), 2 * m.stages() - 1, "{name}");
        for (a, b) in ours.iter().zip(&truth) {
            let b = b / m.wn;
            assert!((a - b).abs() <= 1e-9 * b, "{name}: {a} vs {b}");
        }
    }
}

/// `G` is the inverse mass matrix `J M^-1 J^T` of the coordinate map `x = J th` (docs/model.md
/// section 4), symmetric positive definite.
#[test]
fn inverse_mass_matrix_is_j_minv_jt() {
    for name in ["single", "reducer3", "reducer4"] {
        let m = preset(name);
        let n = m.stages();
        let rb: Vec<f64> = m.gears.gears().map(|g| g.base_radius).collect();
        let inertia: Vec<f64> = m.inertia.gears().copied().collect();
        let dof = 2 * n - 1;
        let mut j = DMatrix::<f64>::zeros(dof, 2 * n);
        for s in 0..n {
            j[(2 * s, 2 * s)] = rb[2 * s];
            j[(2 * s, 2 * s + 1)] = -rb[2 * s + 1];
            if s + 1 < n {
                j[(2 * s + 1, 2 * s + 1)] = 1.0;
                j[(2 * s + 1, 2 * s + 2)] = -1.0;
            }
        }
        let minv = DMatrix::from_fn(
            2 * n,
            2 * n,
            |a, b| {
                if a == b { 1.0 / inertia[a] } else { 0.0 }
            },
        );
        let truth = &j * minv * j.transpose();
        let g = m.g.to_dmatrix();
        assert!((&g - &truth).norm() <= 1e-12 * truth.norm(), "{name}");
        assert!(
            g.clone().cholesky().is_some(),
            "{name}: G positive definite"
        );
        assert_eq!(g.clone(), g.transpose(), "{name}: G symmetric");
    }
}

/// Static balance `T_in = T_out prod(z_driver) / prod(z_driven)`, and the static state carries
/// it: every mesh force `kbar_j (x_j - b_j)` equals the driver torque over its base radius,
/// every shaft twist the torque it passes on.
#[test]
fn static_state_balances_the_torque_through_every_stage() {
    for name in ["single", "reducer3", "reducer3-coprime", "reducer4"] {
        let m = preset(name);
        let p = &m.params;
        let (num, den) = p.teeth.iter().fold((1.0, 1.0), |(a, b), t| {
            (a * t.driver as f64, b * t.driven as f64)
        });
        let t_in = p.torque_out_nm * num / den;
        assert!((m.torque_in - t_in).abs() <= 1e-12 * t_in, "{name}");
        let u = m.static_displacement();
        let b1 = p.backlash_mm[Stage::I] * 1e-3;
        let kbar = m.mean_stiffness();
        for stage in m.teeth.stages() {
            let i = 2 * stage.index();
            let force = kbar[stage] * (u[i] - m.beta[stage]) * b1;
            let rb = m.gears[stage].driver.base_radius;
            let want = m.driver_torque(stage) / rb;
            assert!(
                (force - want).abs() <= 1e-9 * want,
                "{name} {stage}: {force} vs {want}"
            );
            if let Some(shaft) = stage.shaft_after(m.stages()) {
                // u_s = rb_2i x_s / b1; the shaft passes the driven gear's torque on
                let rb_driven = m.gears[stage].driven.base_radius;
                let twist = u[i + 1] * b1 / rb_driven;
                let torque = m.shafts[shaft].stiffness * twist;
                let want = m.driver_torque(Stage::at(stage.index() + 1));
                assert!(
                    (torque - want).abs() <= 1e-9 * want,
                    "{name} shaft: {torque} vs {want}"
                );
            }
        }
    }
}

/// The system period is the phase torus's group order: `lcm` of the reduced denominators of
/// the mesh-frequency ratios (171, 2021 and 540 cycles for the shipped presets, by hand).
#[test]
fn system_periods_of_the_presets() {
    assert_eq!(preset("single").system_period_cycles(), 1);
    assert_eq!(preset("ratio2").system_period_cycles(), 25);
    assert_eq!(preset("reducer3").system_period_cycles(), 171);
    assert_eq!(preset("reducer3-coprime").system_period_cycles(), 2021);
    assert_eq!(preset("reducer4").system_period_cycles(), 540);
    let r = preset("reducer3").mesh_frequency_ratios();
    assert_eq!(r.as_slice(), &[1.0, 18.0 / 57.0, 360.0 / 3078.0]);
}

fn refusal(text: &str) -> String {
    GearTrainParams::from_toml(text, std::path::Path::new("t.toml"))
        .unwrap_err()
        .to_string()
}

/// Bad stage counts and per-stage lists: one message naming the key and what is allowed.
#[test]
fn bad_stage_counts_are_refused_by_name() {
    let odd = refusal("teeth = [12, 24, 12]");
    assert!(odd.contains("teeth") && odd.contains("even count"), "{odd}");
    let five = refusal("teeth = [20, 40, 20, 40, 20, 40, 20, 40, 20, 40]");
    assert!(five.contains("teeth") && five.contains("2 to 8"), "{five}");
    let list = refusal("teeth = [18, 54, 16, 48, 15, 45]\nbacklash_mm = [0.05, 0.04]");
    assert!(
        list.contains("backlash_mm") && list.contains("one value per stage"),
        "{list}"
    );
    // a per-stage key left out takes its default for every stage
    let p =
        GearTrainParams::from_toml("teeth = [18, 54, 16, 48, 15, 45]", "t.toml".as_ref()).unwrap();
    assert_eq!(p.backlash_mm.as_slice(), &[0.05; 3]);
    let mut q = GearTrainParams::default();
    q.set_teeth(PerStage::from([Pair::new(21, 37)]));
    assert_eq!(q.backlash_mm.as_slice(), &[0.05]);
    Model::new(&q).unwrap();
}

/// A wrong number of phases, and a train the exact engine does not run yet, are refused by name.
#[test]
fn phases_must_match_the_shafts() {
    let m = preset("reducer3");
    let settings = SolveSettings::default();
    let one = steady_state(&m, OperatingPoint::new(0.8, 0.0), &settings).unwrap_err();
    assert!(one.to_string().contains("phase") && one.to_string().contains("2 for a train of 3"));
    let two = OperatingPoint::with_phases(0.8, Phases::from_slice(&[0.0, 0.1]).unwrap());
    let err = steady_state(&m, two, &settings).unwrap_err().to_string();
    assert!(
        err.contains("engine") && err.contains("exact engine simulates two-stage trains"),
        "{err}"
    );
    assert!(Phases::from_slice(&[0.0; 4]).is_err());
}

/// One stage-I cycle later the train is the same system with every phase advanced by its
/// stage's mesh-frequency ratio (`phi_i -> phi_i + r_{i+1} mod 1`, docs/model.md 2.1): the
/// group's generator. Its multiples map every phase set onto one canonical point, inside the
/// fundamental box.
#[test]
fn canonical_phases_are_invariant_under_the_group() {
    for name in ["reducer3", "reducer3-coprime", "reducer4"] {
        let m = preset(name);
        let r = m.mesh_frequency_ratios();
        let sides = m.torus.fundamental_sides();
        for start in [[0.0, 0.3, 0.7], [0.123, 0.456, 0.789], [0.9, 0.01, 0.5]] {
            let phi = Phases::from_slice(&start[..m.stages() - 1]).unwrap();
            let canon = OperatingPoint::with_phases(1.0, phi).canonical(&m).phases;
            for (c, side) in canon.as_slice().iter().zip(&sides) {
                assert!(
                    *c >= 0.0 && *c < *side + 1e-12,
                    "{name}: {c} outside [0, {side})"
                );
            }
            for k in [1.0, 2.0, 7.0, 40.0] {
                let shifted: Vec<f64> = phi
                    .as_slice()
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (p + k * r[i + 1]).rem_euclid(1.0))
                    .collect();
                let again = OperatingPoint::with_phases(1.0, Phases::from_slice(&shifted).unwrap())
                    .canonical(&m)
                    .phases;
                for (a, b) in again.as_slice().iter().zip(canon.as_slice()) {
                    // equal on the circle (a representative near a cell edge may wrap)
                    let d = (a - b).rem_euclid(1.0);
                    assert!(
                        d.min(1.0 - d) < 1e-9,
                        "{name} k={k}: {again:?} vs {canon:?}"
                    );
                }
            }
        }
    }
}

//! Geometry, stiffness and model quantities against the paper's tables and hand calculations.

use gearphase::gear::{Gear, MeshGeometry};
use gearphase::model::WarningKind;
use gearphase::stiffness::iso6336_single_stiffness;
use gearphase::{GearTrainParams, Model};

fn model(preset: &str) -> Model {
    Model::new(&GearTrainParams::preset(preset).unwrap()).unwrap()
}

/// Hand calculation of the paper's contact-ratio formula with plain trigonometry.
fn eps_by_hand(za: f64, zb: f64) -> f64 {
    let a0 = 20f64.to_radians();
    let inv = |z: f64| {
        let (r, ra) = (1.5 * z, 1.5 * z + 3.0); // m = 3 mm
        let aa = (r * a0.cos() / ra).acos();
        z * (aa.tan() - a0.tan())
    };
    (inv(za) + inv(zb)) / (2.0 * std::f64::consts::PI)
}

#[test]
fn contact_ratios_reproduce_the_papers_tables_2_and_3() {
    // Table 2: ratio1 1.5111, 1.5111; ratio2 1.5160, 1.5222. Table 3: ratio3 1.4990, 1.5060.
    for (preset, expected) in [
        ("ratio1", [1.5111, 1.5111]),
        ("ratio2", [1.5160, 1.5222]),
        ("ratio3", [1.4990, 1.5060]),
    ] {
        let m = model(preset);
        for (j, e) in expected.iter().enumerate() {
            assert!(
                (m.contact_ratio_paper[j] - e).abs() < 6e-5,
                "{preset} stage {}: {} vs paper {}",
                j + 1,
                m.contact_ratio_paper[j],
                e
            );
        }
    }
}

#[test]
fn contact_ratio_matches_hand_calculation_for_standard_pairs() {
    let m = 3e-3;
    let a0 = 20f64.to_radians();
    for (za, zb) in [(12, 24), (17, 41), (20, 20), (25, 60), (30, 90), (18, 35)] {
        let mesh = MeshGeometry::new(
            Gear::new(za, m, a0, 1.0, 0.25),
            Gear::new(zb, m, a0, 1.0, 0.25),
            m,
            a0,
        );
        let hand = eps_by_hand(za as f64, zb as f64);
        assert!((mesh.contact_ratio() - hand).abs() < 1e-12, "{za}/{zb}");
    }
    // Calculator value for 20/20 at 20 deg, full depth: eps = 1.55684 (textbooks quote 1.557)
    let mesh = MeshGeometry::new(
        Gear::new(20, m, a0, 1.0, 0.25),
        Gear::new(20, m, a0, 1.0, 0.25),
        m,
        a0,
    );
    assert!(
        (mesh.contact_ratio() - 1.55684).abs() < 1e-5,
        "{}",
        mesh.contact_ratio()
    );
}

#[test]
fn presets_interfere_by_the_amounts_the_spec_states() {
    for preset in ["ratio1", "ratio2", "ratio3"] {
        let m = model(preset);
        let over: Vec<f64> = m.warnings.iter().filter_map(|w| w.overshoot_mm).collect();
        assert!(!over.is_empty(), "{preset} has interference warnings");
        for o in over {
            assert!((0.4..=1.5).contains(&o), "{preset}: overshoot {o} mm");
        }
        // capped contact ratio is smaller but still > 1
        for j in 0..2 {
            assert!(m.contact_ratio_capped[j] < m.contact_ratio_paper[j]);
            assert!(m.contact_ratio_capped[j] > 1.0);
        }
    }
}

#[test]
fn interference_overshoot_by_hand_for_12_24() {
    // sqrt(39^2 - (36 cos 20)^2) - 54 sin 20 [mm]
    let a0 = 20f64.to_radians();
    let hand = (39f64.powi(2) - (36.0 * a0.cos()).powi(2)).sqrt() - 54.0 * a0.sin();
    let m = model("ratio1");
    let w = m
        .warnings
        .iter()
        .find(|w| {
            w.kind == WarningKind::Interference && w.stage == Some(gearphase::stage::Stage::I)
        })
        .unwrap();
    assert!(
        (w.overshoot_mm.unwrap() - hand).abs() < 1e-9,
        "{:?} vs {hand}",
        w.overshoot_mm
    );
}

#[test]
fn no_interference_or_undercut_warning_for_large_gears() {
    let p = GearTrainParams {
        teeth: gearphase::stage::PerStage::from_gears(vec![30, 60, 30, 60]).unwrap(),
        ..GearTrainParams::default()
    };
    let m = Model::new(&p).unwrap();
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
}

#[test]
fn iso6336_stiffness_by_hand() {
    // q' = 0.04723 + 0.15551/12 + 0.25791/24; c' = 0.8 * 0.975 / q'; k_t = c' * 20 mm * 1e6
    let q = 0.04723 + 0.15551 / 12.0 + 0.25791 / 24.0;
    let hand = 0.78 / q * 20.0 * 1e6;
    let k = iso6336_single_stiffness(12, 24, 0.020, 20f64.to_radians());
    assert!((k - hand).abs() / hand < 1e-12, "{k} vs {hand}");
    // order of magnitude: ~14 N/(mm um) theoretical single stiffness for steel spur gears
    assert!((2.0e8..2.4e8).contains(&k));
}

#[test]
fn inertia_shaft_and_reference_frequency_by_hand() {
    let m = model("ratio1");
    let r1: f64 = 0.018;
    let i1 = 7850.0 * std::f64::consts::PI * 0.02 * r1.powi(4) / 2.0;
    assert!((m.inertia[0].driver - i1).abs() / i1 < 1e-12);
    // ks = G pi d^4 / (32 L), G = E / 2(1 + nu)
    let ks = 206e9 / 2.6 * std::f64::consts::PI * 0.04f64.powi(4) / (32.0 * 0.1);
    assert!((m.shafts[gearphase::stage::Shaft::FIRST].stiffness - ks).abs() / ks < 1e-12);
    assert!((1.9e5..2.1e5).contains(&m.shafts[gearphase::stage::Shaft::FIRST].stiffness));
    // static balance Tin = Tout z1 z3 / (z2 z4)
    assert!((m.torque_in - 100.0).abs() < 1e-9);
    // wn^2 = kbar1 (rb1^2/I1 + rb2^2/I2)
    let (rb, inertia) = (m.gears[0].map(|g| g.base_radius), m.inertia[0]);
    let wn2 = m.mean_stiffness()[0]
        * (rb.driver.powi(2) / inertia.driver + rb.driven.powi(2) / inertia.driven);
    assert!((m.wn * m.wn - wn2).abs() / wn2 < 1e-12);
}

#[test]
fn natural_frequencies_are_eigenvalues_of_g_times_stiffness() {
    let m = model("ratio2");
    let modes = m.linear_modes();
    let kd = [
        m.mean_stiffness()[0],
        m.shafts[gearphase::stage::Shaft::FIRST].stiffness,
        m.mean_stiffness()[1],
    ];
    // det(G K - w^2 wn^2 I) = 0 for each natural frequency
    for w in &modes.natural_frequencies {
        let lam = w * w * m.wn * m.wn;
        let a =
            nalgebra::Matrix3::from_fn(|i, j| m.g[i][j] * kd[j] - if i == j { lam } else { 0.0 });
        let scale = nalgebra::Matrix3::from_fn(|i, j| m.g[i][j] * kd[j])
            .determinant()
            .abs();
        assert!(a.determinant().abs() / scale < 1e-9, "w = {w}");
    }
    assert!(modes.natural_frequencies.windows(2).all(|p| p[0] <= p[1]));
    // resonance positions follow Omega = w / (h r_j)
    let r2 = 13.0 / 25.0;
    let res = modes
        .resonances
        .iter()
        .find(|r| r.mode == 2 && r.stage == gearphase::stage::Stage::II && r.harmonic == 3)
        .unwrap();
    assert!((res.omega - modes.natural_frequencies[1] / (3.0 * r2)).abs() < 1e-12);
}

#[test]
fn rejects_a_pair_with_contact_ratio_at_most_one() {
    // a tiny addendum makes the contact ratio fall below one
    let p = GearTrainParams {
        addendum_coeff: 0.3,
        ..GearTrainParams::default()
    };
    let e = Model::new(&p).unwrap_err().to_string();
    assert!(e.contains("contact ratio") && e.contains("<= 1"), "{e}");
}

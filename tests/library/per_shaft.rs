//! Per-stage mesh damping and per-shaft shaft values (issue 26): a list equal to the single
//! value builds the same model to the bit, each shaft's stiffness is its own hand-calculated
//! `G pi d^4 / (32 L)`, and lists of the wrong length are refused by name.

use std::path::Path;

use gearphase::params::Spread;
use gearphase::{GearTrainParams, Model};
use nalgebra::{DMatrix, SymmetricEigen};

/// `preset` with the keys of the TOML `extra` set (added, or replacing the preset's), read as a
/// preset file is.
fn with(preset: &str, extra: &str) -> gearphase::Result<GearTrainParams> {
    let base = toml::to_string(&GearTrainParams::preset(preset).unwrap()).unwrap();
    let mut table: toml::Table = base.parse().unwrap();
    let more: toml::Table = extra.parse().unwrap();
    table.extend(more);
    GearTrainParams::from_toml(&table.to_string(), Path::new("test.toml"))
}

/// Every number the dynamics reads from the model, as bits.
fn bits(m: &Model) -> Vec<u64> {
    let mut v: Vec<f64> = Vec::new();
    for a in [&m.k, &m.c, &m.g] {
        v.extend(a.iter().flatten());
    }
    v.extend(m.p.iter());
    v.extend(m.c_mesh.iter());
    v.extend(m.shafts.iter().flat_map(|s| [s.stiffness, s.damping]));
    v.push(m.wn);
    v.into_iter().map(f64::to_bits).collect()
}

/// A list of equal values is the single value: the same parameters, and the same model to the
/// bit, for two, three and four stages.
#[test]
fn a_list_equal_to_the_single_value_builds_the_same_model_bit_for_bit() {
    for (preset, n) in [("ratio1", 2), ("reducer3", 3), ("reducer4", 4)] {
        let shafts = n - 1;
        let list = |v: &str, k: usize| format!("[{}]", vec![v; k].join(", "));
        let extra = format!(
            "zeta_m = {}\nzeta_s = {}\nshaft_diameter_mm = {}\nshaft_length_mm = {}\n",
            list("0.05", n),
            list("0.02", shafts),
            list("40.0", shafts),
            list("100.0", shafts)
        );
        let listed = with(preset, &extra).unwrap();
        let single = GearTrainParams::preset(preset).unwrap();
        assert_eq!(listed, single, "{preset}");
        assert_eq!(
            bits(&Model::new(&listed).unwrap()),
            bits(&Model::new(&single).unwrap()),
            "{preset}"
        );
        // and it is written back as the single value
        let text = toml::to_string(&listed).unwrap();
        assert!(text.contains("zeta_m = 0.05\n"), "{text}");
    }
}

/// G = E / (2 (1 + nu)) with the presets' steel, E = 206 GPa, nu = 0.3.
const SHEAR_MODULUS: f64 = 206e9 / 2.6;

/// Two shafts of different diameter and length each get their own stiffness, by hand:
/// shaft 1, d = 40 mm, L = 100 mm: k = G pi 0.04^4 / (32 0.1) = 1.99129e5 N m/rad; shaft 2,
/// d = 50 mm, L = 80 mm: k = G pi 0.05^4 / (32 0.08) = 6.07692e5 N m/rad. Their dampings
/// follow their own zeta_s, the meshes' their own zeta_m, and the linear natural frequencies
/// are those of the physical-angle eigen-problem built here with the hand-calculated values.
#[test]
fn each_shaft_has_its_own_hand_calculated_stiffness() {
    let extra = "zeta_m = [0.05, 0.03, 0.07]\nzeta_s = [0.02, 0.04]\n\
                 shaft_diameter_mm = [40.0, 50.0]\nshaft_length_mm = [100.0, 80.0]\n";
    let m = Model::new(&with("reducer3", extra).unwrap()).unwrap();
    let pi = std::f64::consts::PI;
    let hand = [
        SHEAR_MODULUS * pi * 0.04f64.powi(4) / (32.0 * 0.1),
        SHEAR_MODULUS * pi * 0.05f64.powi(4) / (32.0 * 0.08),
    ];
    assert!((hand[0] - 1.99129e5).abs() < 1.0 && (hand[1] - 6.07692e5).abs() < 1.0);
    let shafts: Vec<_> = m.shafts.iter().collect();
    for (i, (s, k)) in shafts.iter().zip(hand).enumerate() {
        assert!((s.stiffness - k).abs() <= 1e-12 * k, "shaft {}", i + 1);
    }
    // c_s = 2 zeta_s sqrt(k_s I_in I_out / (I_in + I_out)) with gears 2,3 and 4,5
    let inertia: Vec<f64> = m.inertia.gears().copied().collect();
    for (i, zeta) in [0.02, 0.04].into_iter().enumerate() {
        let (a, b) = (inertia[2 * i + 1], inertia[2 * i + 2]);
        let c = 2.0 * zeta * (hand[i] * a * b / (a + b)).sqrt();
        assert!(
            (shafts[i].damping - c).abs() <= 1e-12 * c,
            "shaft {}",
            i + 1
        );
    }
    // c_m = 2 zeta_m sqrt(kbar m_e) per stage
    let kbar = m.mean_stiffness();
    for (i, zeta) in [0.05, 0.03, 0.07].into_iter().enumerate() {
        let c = 2.0 * zeta * (kbar[i] * m.m_e[i]).sqrt();
        assert!((m.c_mesh[i] - c).abs() <= 1e-12 * c, "stage {}", i + 1);
    }
    let ours = m.linear_modes().natural_frequencies;
    let truth = physical_frequencies(&m, &hand);
    for (a, b) in ours.iter().zip(&truth) {
        let b = b / m.wn;
        assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
    }
}

/// The undamped train in physical angles: `diag(I)` and the meshes' springs
/// `kbar_i (rb_{2i-1} th_{2i-1} - rb_{2i} th_{2i})^2 / 2` and the shafts'
/// `ks_i (th_{2i} - th_{2i+1})^2 / 2`; its non-zero natural frequencies [rad/s], ascending.
fn physical_frequencies(m: &Model, ks: &[f64]) -> Vec<f64> {
    let gears = 2 * m.stages();
    let rb: Vec<f64> = m.gears.gears().map(|g| g.base_radius).collect();
    let inertia: Vec<f64> = m.inertia.gears().copied().collect();
    let kbar = m.mean_stiffness();
    let mut k = DMatrix::<f64>::zeros(gears, gears);
    let mut spring = |a: usize, b: usize, ca: f64, cb: f64, stiffness: f64| {
        k[(a, a)] += stiffness * ca * ca;
        k[(b, b)] += stiffness * cb * cb;
        k[(a, b)] -= stiffness * ca * cb;
        k[(b, a)] -= stiffness * ca * cb;
    };
    for s in 0..m.stages() {
        spring(2 * s, 2 * s + 1, rb[2 * s], rb[2 * s + 1], kbar[s]);
    }
    for (i, &stiffness) in ks.iter().enumerate() {
        spring(2 * i + 1, 2 * i + 2, 1.0, 1.0, stiffness);
    }
    let scale = DMatrix::from_fn(gears, gears, |i, j| {
        if i == j { 1.0 / inertia[i].sqrt() } else { 0.0 }
    });
    let mut w2: Vec<f64> = SymmetricEigen::new(&scale * k * &scale)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    w2.sort_by(f64::total_cmp);
    w2[1..].iter().map(|v| v.sqrt()).collect()
}

/// A list of the wrong length names the key and the count expected; a list of values one by
/// one names the stage or shaft of a value out of range.
#[test]
fn lists_of_the_wrong_length_are_refused_by_name() {
    let cases = [
        (
            "reducer3",
            "zeta_m = [0.05, 0.03]",
            "zeta_m",
            "3 for 3 stages",
        ),
        (
            "reducer3",
            "zeta_s = [0.02, 0.02, 0.03]",
            "zeta_s",
            "2 for 3 stages",
        ),
        (
            "reducer4",
            "shaft_length_mm = [90.0, 100.0]",
            "shaft_length_mm",
            "3 for 4 stages",
        ),
        (
            "ratio1",
            "shaft_stiffness = [1e5, 2e5]",
            "shaft_stiffness",
            "1 for 2 stages",
        ),
        (
            "single",
            "shaft_diameter_mm = [40.0, 50.0]",
            "shaft_diameter_mm",
            "no intermediate shaft",
        ),
        (
            "reducer3",
            "shaft_diameter_mm = [40.0, -5.0]",
            "shaft_diameter_mm (shaft 2)",
            "[0.01",
        ),
        (
            "reducer3",
            "zeta_m = [0.05, 0.03, 1.5]",
            "zeta_m (stage III)",
            "[0, 1)",
        ),
        ("reducer3", "zeta_m = []", "zeta_m", "empty list"),
    ];
    for (preset, extra, key, want) in cases {
        let e = with(preset, extra).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(want), "{extra}: {e}");
    }
    // a single value holds for every stage or shaft, whatever their number
    let mut p = GearTrainParams::preset("reducer4").unwrap();
    p.zeta_s = Spread::all(0.03);
    p.validate().unwrap();
}

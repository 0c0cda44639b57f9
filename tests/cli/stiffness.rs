//! Mesh stiffness methods (issue 17): ISO 6336 unchanged, the geometric methods' scale,
//! linearity, the mesh curve's steps, each flexibility term against an independent
//! calculation, the energy method against an independent implementation, and bad input.

use crate::cli_support::assert_ok;

use std::f64::consts::PI;
use std::process::Command;

use gearphase::stiffness::ishikawa::{EquivalentTooth, tooth_flexibility};
use gearphase::stiffness::tooth::Tooth;
use gearphase::stiffness::{
    PairSpec, StiffnessCurve, StiffnessMethod, energy, iso6336_single_stiffness,
};
use gearphase::{GearTrainParams, Model};

const E: f64 = 206e9;
const NU: f64 = 0.3;

fn pair(za: u32, zb: u32, m_mm: f64, b_mm: f64, bore_mm: [f64; 2]) -> PairSpec {
    let mut spec = PairSpec {
        teeth: [za, zb],
        module: m_mm * 1e-3,
        alpha0: 20f64.to_radians(),
        addendum_coeff: 1.0,
        clearance_coeff: 0.25,
        face_width: b_mm * 1e-3,
        youngs_modulus: E,
        poisson: NU,
        bore_diameter: bore_mm.map(|d| d * 1e-3),
        contact_ratio: 0.0,
    };
    spec.contact_ratio = spec.mesh().capped_contact_ratio();
    spec
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// ISO 6336-1 method B by hand for 12/24, b = 20 mm, 20 deg: q' = 0.04723 + 0.15551/12 +
/// 0.25791/24, c' = 0.8 * 0.975 / q' N/(mm um), k_t = c' * 20 * 1e6.
#[test]
fn iso6336_is_unchanged_in_the_model() {
    let q = 0.04723 + 0.15551 / 12.0 + 0.25791 / 24.0;
    let hand = 0.8 * 0.975 / q * 20.0 * 1e6;
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    for w in model.waves.iter() {
        assert!(rel(w.k_t, hand) < 1e-12, "{} vs {hand}", w.k_t);
        assert_eq!(
            w.k_t,
            iso6336_single_stiffness(12, 24, 0.02, 20f64.to_radians())
        );
    }
    let spec = model.pair_spec(gearphase::stage::Stage::I);
    assert_eq!(
        StiffnessMethod::Iso6336.single_pair_stiffness(&spec),
        model.waves[0].k_t
    );
}

#[test]
fn geometric_means_lie_within_a_factor_of_iso() {
    for (za, zb) in [(17, 40), (19, 48), (25, 25), (30, 60), (20, 100), (40, 42)] {
        let spec = pair(za, zb, 3.0, 20.0, [0.0; 2]);
        let spec = PairSpec {
            bore_diameter: spec
                .gears()
                .map(|g| gearphase::stiffness::default_bore_diameter(g.root_radius)),
            ..spec
        };
        let iso = iso6336_single_stiffness(za, zb, spec.face_width, spec.alpha0);
        for m in [StiffnessMethod::Ishikawa, StiffnessMethod::Energy] {
            let k = m.single_pair_stiffness(&spec);
            let r = k / iso;
            assert!((0.4..=2.5).contains(&r), "{m} {za}/{zb}: {r}");
        }
    }
}

#[test]
fn stiffness_is_linear_in_face_width_and_modulus() {
    let base = pair(19, 48, 3.2, 16.0, [20.0, 20.0]);
    for m in StiffnessMethod::ALL {
        let k = m.single_pair_stiffness(&base);
        let wide = PairSpec {
            face_width: 2.0 * base.face_width,
            ..base
        };
        let stiff = PairSpec {
            youngs_modulus: 3.0 * base.youngs_modulus,
            ..base
        };
        assert!(rel(m.single_pair_stiffness(&wide), 2.0 * k) < 1e-12, "{m}");
        if *m != StiffnessMethod::Iso6336 {
            assert!(rel(m.single_pair_stiffness(&stiff), 3.0 * k) < 1e-12, "{m}");
        }
    }
}

/// Double contact on `[0, eps - 1)`, one pair after: the step at `s = eps - 1` drops by the
/// stiffness of the pair leaving at `u = eps`, and the cycle starts with pairs of ages 0, 1.
#[test]
fn mesh_curve_steps_where_the_contact_ratio_puts_them() {
    let spec = pair(19, 48, 3.2, 16.0, [20.0, 20.0]);
    let eps = spec.contact_ratio;
    for m in [StiffnessMethod::Ishikawa, StiffnessMethod::Energy] {
        let c = StiffnessCurve::new(m, &spec);
        let at_switch: Vec<&[f64; 2]> = c.curve.iter().filter(|p| p[0] == eps - 1.0).collect();
        assert_eq!(at_switch.len(), 2, "{m}: one step at eps - 1");
        let leaving = c.single.last().unwrap()[1];
        assert!(
            rel(at_switch[0][1] - at_switch[1][1], leaving) < 1e-12,
            "{m}"
        );
        let entering = c.single[0][1];
        let one_pitch = pair_at_age(m, &spec, 1.0);
        assert!(rel(c.curve[0][1], entering + one_pitch) < 1e-12, "{m}");
        let double = c
            .curve
            .iter()
            .filter(|p| p[0] < eps - 1.0)
            .all(|p| p[1] > c.k_single_mean * 1.5);
        let single = c
            .curve
            .iter()
            .filter(|p| p[0] > eps - 1.0)
            .all(|p| p[1] < c.k_single_mean * 1.5);
        assert!(double && single, "{m}");
        assert!(rel(c.k_mesh_mean, eps * c.k_single_mean) < 1e-15);
        assert!(c.k_mesh_min < c.k_mesh_mean && c.k_mesh_mean < c.k_mesh_max);
    }
}

/// A pair's stiffness at age `u`, read from a curve of a one-base-pitch-shorter path.
fn pair_at_age(m: StiffnessMethod, spec: &PairSpec, u: f64) -> f64 {
    let shorter = PairSpec {
        contact_ratio: spec.contact_ratio - u,
        ..*spec
    };
    // the path ends at a's tip, so age 0 of the shorter path is age u of the full one
    StiffnessCurve::new(m, &shorter).single[0][1]
}

fn tooth(z: u32, m_mm: f64, bore_mm: f64) -> Tooth {
    let spec = pair(z, 48, m_mm, 16.0, [bore_mm, 20.0]);
    spec.teeth_geometry()[0]
}

/// The equivalent tooth of z = 19, m = 3.2 mm by hand (all in m): rb = 30.4 cos 20 =
/// 28.5664 mm, alpha2 = pi/38 + inv 20 = 0.097577, S_f = 2 rb sin(alpha2) = 5.56610 mm,
/// y_f = sqrt(rf^2 - (S_f/2)^2) with rf = 26.4 mm, h_r = rb cos(alpha2) - y_f = 2.17787 mm;
/// tip at ra = 33.6 mm: S_k = 2.20302 mm, h = 7.32904 mm (about 2.25 m = 7.2 mm radially);
/// h_i = (h S_f - h_r S_k)/(S_f - S_k) = 10.70337 mm.
#[test]
fn ishikawa_tooth_dimensions_match_a_hand_construction() {
    let eq = EquivalentTooth::new(&tooth(19, 3.2, 20.0));
    for (got, hand) in [
        (eq.h_r, 2.1778683e-3),
        (eq.h, 7.3290423e-3),
        (eq.s_f, 5.5661044e-3),
        (eq.s_k, 2.2030205e-3),
        (eq.h_i, 10.7033685e-3),
    ] {
        assert!(rel(got, hand) < 1e-7, "{got} vs {hand}");
    }
}

/// Each Ishikawa term's closed form against a midpoint-rule integration of the cantilever
/// over the equivalent tooth's width `w(y)`: bending `int 12 (h_x - y)^2 c^2 / (E w^3)`,
/// shear `int 1.2 c^2 / (G w)`; base tilt and contact by hand.
#[test]
fn ishikawa_terms_match_numerical_integration() {
    let t = tooth(19, 3.2, 20.0);
    let eq = EquivalentTooth::new(&t);
    let r = 31.0e-3;
    let f = tooth_flexibility(&t, r, E, NU);
    let h_x = t.flank_point(r).1 - t.root_y();
    let c2 = t.load_angle(r).cos().powi(2);
    let g = E / (2.0 * (1.0 + NU));
    let integrate = |lo: f64, hi: f64, f: &dyn Fn(f64) -> f64| {
        let n = 200_000;
        let h = (hi - lo) / n as f64;
        (0..n).map(|i| f(lo + (i as f64 + 0.5) * h)).sum::<f64>() * h
    };
    let bend = |y: f64| 12.0 * (h_x - y).powi(2) * c2 / (E * eq.width(y).powi(3));
    let shear = |y: f64| 1.2 * c2 / (g * eq.width(y));
    assert!(rel(f.bending_rect, integrate(0.0, eq.h_r, &bend)) < 1e-8);
    assert!(rel(f.bending_trap, integrate(eq.h_r, h_x, &bend)) < 1e-8);
    assert!(rel(f.shear, integrate(0.0, h_x, &shear)) < 1e-8);
    let tilt = 24.0 * h_x * h_x * c2 / (PI * E * eq.s_f * eq.s_f);
    assert!(rel(f.base_tilt, tilt) < 1e-14);
    // 4 (1 - 0.09) / (pi 206e9) = 5.62450e-12 m^2/N
    let contact = gearphase::stiffness::ishikawa::contact_flexibility(E, NU);
    assert!(rel(contact, 5.6245048e-12) < 1e-7);
}

// ---- an independent energy method: pressure-angle variable, Simpson's rule, the load line
// ---- from vectors, Sainsot's table typed again -------------------------------------------

struct PeerTooth {
    rb: f64,
    rf: f64,
    a2: f64,
    bore_r: f64,
}

fn inv(a: f64) -> f64 {
    a.tan() - a
}

impl PeerTooth {
    fn new(z: u32, m: f64, bore_d: f64) -> Self {
        let r = m * z as f64 / 2.0;
        PeerTooth {
            rb: r * 20f64.to_radians().cos(),
            rf: r - 1.25 * m,
            a2: PI / (2.0 * z as f64) + inv(20f64.to_radians()),
            bore_r: bore_d / 2.0,
        }
    }
    /// Flank point at pressure angle `a` (radius rb / cos a).
    fn point(&self, a: f64) -> (f64, f64) {
        let r = self.rb / a.cos();
        let psi = self.a2 - inv(a);
        (r * psi.sin(), r * psi.cos())
    }
}

fn simpson(n: usize, lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let h = (hi - lo) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(lo) + f(hi) + inner) * h / 3.0
}

/// `[bending, shear, axial, fillet]` compliances per unit width for contact at radius `rc`.
fn peer_compliance(t: &PeerTooth, rc: f64) -> [f64; 4] {
    let g = E / (2.0 * (1.0 + NU));
    let ac = (t.rb / rc).acos();
    let (xc, yc) = t.point(ac);
    // the line of action is tangent to the base circle at polar angle phi = psi_c - a_c from
    // the centre line: its slope there, and where it crosses the centre line
    let phi = t.a2 - inv(ac) - ac;
    let d = (phi.cos(), -phi.sin());
    let slope = d.1 / d.0;
    let a1 = slope.atan();
    let y_m = yc - xc * slope;
    let (c, s) = (a1.cos(), a1.sin());
    let section = |x: f64, y: f64| {
        [
            12.0 * (c * (y_m - y)).powi(2) / (E * 8.0 * x.powi(3)),
            1.2 * c * c / (g * 2.0 * x),
            s * s / (E * 2.0 * x),
        ]
    };
    let a_start = if t.rf < t.rb {
        0.0
    } else {
        (t.rb / t.rf).acos()
    };
    let mut out = [0.0; 4];
    for (k, o) in out.iter_mut().enumerate().take(3) {
        // dy/da by a central difference of the flank point
        *o = simpson(4000, a_start, ac, |a| {
            let (x, y) = t.point(a);
            let da = 1e-7;
            let dy =
                (t.point(a + da).1 - t.point((a - da).max(0.0)).1) / (a + da - (a - da).max(0.0));
            section(x, y)[k] * dy
        });
    }
    let x_root = if t.rf < t.rb {
        t.rb * t.a2.sin()
    } else {
        t.point(a_start).0
    };
    if t.rf < t.rb {
        let (y_f, y_b) = ((t.rf * t.rf - x_root * x_root).sqrt(), t.rb * t.a2.cos());
        for (k, o) in out.iter_mut().enumerate().take(3) {
            *o += simpson(200, y_f, y_b, |y| section(x_root, y)[k]);
        }
    }
    // Sainsot et al. 2004, Table 1 (rows L, M, P, Q; columns A..F)
    let table = [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
        [60.111e-5, 28.100e-3, -83.431e-5, -9.9256e-3, 0.1624, 0.9086],
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
        [
            -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
        ],
    ];
    let hf = t.rf / t.bore_r;
    let th = (x_root / t.rf).asin();
    let x: Vec<f64> = table
        .iter()
        .map(|r| r[0] / th.powi(2) + r[1] * hf * hf + r[2] * hf / th + r[3] / th + r[4] * hf + r[5])
        .collect();
    let u = (y_m - t.rf) / (2.0 * x_root);
    out[3] = c * c / E * (x[0] * u * u + x[1] * u + x[2] * (1.0 + x[3] * a1.tan().powi(2)));
    out
}

#[test]
fn energy_terms_match_an_independent_quadrature() {
    for (z, bore, rc) in [
        (19, 20.0, 31.0e-3),
        (48, 20.0, 76.0e-3),
        (12, 14.0, 17.5e-3),
    ] {
        let m = if z == 12 { 3.0 } else { 3.2 };
        let lib = energy::tooth_compliance(&tooth(z, m, bore), rc, E, NU);
        let peer = peer_compliance(&PeerTooth::new(z, m * 1e-3, bore * 1e-3), rc);
        for (name, got, want) in [
            ("bending", lib.bending, peer[0]),
            ("shear", lib.shear, peer[1]),
            ("axial", lib.axial, peer[2]),
            ("fillet", lib.fillet, peer[3]),
        ] {
            assert!(rel(got, want) < 1e-6, "z {z} {name}: {got} vs {want}");
        }
    }
    // 4 (1 - 0.09) / (pi 206e9)
    assert!(rel(energy::hertz_compliance(E, NU), 5.6245048e-12) < 1e-7);
}

/// The single-pair mean over the path of contact by the independent formulation: contact
/// radii from the line of action, Simpson over the roll distance.
fn peer_single_pair_mean(za: u32, zb: u32, m: f64, b: f64, bore: f64) -> f64 {
    let ta = PeerTooth::new(za, m, bore);
    let tb = PeerTooth::new(zb, m, bore);
    let ra = [m * za as f64 / 2.0 + m, m * zb as f64 / 2.0 + m];
    let l = (ta.rb + tb.rb) * 20f64.to_radians().tan();
    let tip = [
        (ra[0].powi(2) - ta.rb.powi(2)).sqrt(),
        (ra[1].powi(2) - tb.rb.powi(2)).sqrt(),
    ];
    let start = |t: &PeerTooth| (t.rb.max(t.rf).powi(2) - t.rb.powi(2)).sqrt();
    let lo = (l - tip[1]).max(start(&ta));
    let hi = tip[0].min(l - start(&tb));
    let k = |rho: f64| {
        let rc_a = (ta.rb.powi(2) + rho * rho).sqrt();
        let rc_b = (tb.rb.powi(2) + (l - rho).powi(2)).sqrt();
        let sum: f64 = peer_compliance(&ta, rc_a).iter().sum::<f64>()
            + peer_compliance(&tb, rc_b).iter().sum::<f64>()
            + 4.0 * (1.0 - NU * NU) / (PI * E);
        b / sum
    };
    simpson(60, lo, hi, k) / (hi - lo)
}

/// The energy method against the independent implementation above for the literature's
/// 19/48 pair (m 3.2 mm, b 16 mm, bores 20 mm) and the paper's 12/24 (m 3 mm, b 20 mm,
/// bores 14 mm), on the capped path (no interference) so both integrate the same involute.
#[test]
fn energy_method_agrees_with_an_independent_implementation() {
    for (za, zb, m, b, bore) in [(19, 48, 3.2, 16.0, 20.0), (12, 24, 3.0, 20.0, 14.0)] {
        let spec = pair(za, zb, m, b, [bore, bore]);
        let lib = StiffnessMethod::Energy.single_pair_stiffness(&spec);
        let peer = peer_single_pair_mean(za, zb, m * 1e-3, b * 1e-3, bore * 1e-3);
        eprintln!("{za}/{zb}: energy {lib:.6e} N/m, independent {peer:.6e} N/m");
        assert!(rel(lib, peer) < 1e-5, "{za}/{zb}: {lib} vs {peer}");
    }
}

fn gearphase(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(args)
        .output()
        .expect("run gearphase")
}

#[test]
fn bad_stiffness_input_is_refused_with_its_name() {
    for (args, needle) in [
        (
            &[
                "stiffness",
                "--pair",
                "19,48",
                "--module-mm",
                "3.2",
                "--bore-mm",
                "60",
            ][..],
            "bore_mm (gear 1)",
        ),
        (&["theory", "--bore-mm", "40"][..], "bore_mm (gear 1)"),
        (&["theory", "--face-width-mm", "-16"][..], "face_width_mm"),
        (
            &["theory", "--stiffness", "fem"][..],
            "unknown stiffness method 'fem'",
        ),
        (
            &["stiffness", "--method", "fem"][..],
            "unknown stiffness method 'fem'",
        ),
        (&["theory", "--bore-mm", "10,10"][..], "--bore-mm"),
    ] {
        let out = gearphase(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn stiffness_json_has_the_issue_keys() {
    let out = gearphase(&[
        "stiffness",
        "--pair",
        "19,48",
        "--module-mm",
        "3.2",
        "--face-width-mm",
        "16",
        "--bore-mm",
        "20",
        "--method",
        "energy",
        "--json",
    ]);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let keys = |o: &serde_json::Value| {
        let mut k: Vec<String> = o.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&v), ["method", "stages"]);
    assert_eq!(v["method"], "energy");
    let stage = &v["stages"][0];
    assert_eq!(
        keys(stage),
        [
            "contact_ratio",
            "curve",
            "k_mesh_max",
            "k_mesh_mean",
            "k_mesh_min",
            "k_single_mean",
            "rect_levels",
            "teeth"
        ]
    );
    assert_eq!(stage["teeth"], serde_json::json!([19, 48]));
    assert_eq!(stage["curve"][0].as_array().unwrap().len(), 2);
}

#[test]
fn a_stiffness_value_sets_k_t_for_both_stages() {
    let out = gearphase(&["theory", "--stiffness", "3e8", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["k_t"], serde_json::json!([3e8, 3e8]));
}

/// ISO 6336-1 method B by hand for ratio1 (eps = 1.5111, no deviations, no tip relief, so
/// B_p = B_f = 0, B_k = 1, and F_t/b > 100 N/mm, so N_S = 0.85): subcritical
/// `1 + N C_v3` with C_v3 = 0.23, main resonance `1 + C_v4` = 1.9, supercritical
/// `C_v7 = 0.125 sin(pi (eps - 2)) + 0.875`, the intermediate range linear between.
#[test]
fn dynamic_factor_matches_iso_6336_by_hand() {
    use gearphase::model::dynamic_factor::dynamic_factors;
    use gearphase::stiffness::dynamic_factor::{SpeedRange, method_b};
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let eps = model.waves[0].contact_ratio;
    let cv7 = 0.125 * (PI * (eps - 2.0)).sin() + 0.875;
    for (omega, range, k_v) in [
        (0.5, SpeedRange::Subcritical, 1.0 + 0.5 * 0.23),
        (1.0, SpeedRange::MainResonance, 1.9),
        (1.325, SpeedRange::Intermediate, (1.9 + cv7) / 2.0),
        (2.0, SpeedRange::Supercritical, cv7),
    ] {
        let kv = dynamic_factors(&model, omega)[0];
        assert_eq!(kv.range, range, "Omega {omega}");
        assert!(
            (kv.k_v - k_v).abs() < 1e-12,
            "Omega {omega}: {} vs {k_v}",
            kv.k_v
        );
        assert_eq!(kv.resonance_ratio, omega);
    }
    // a light load moves N_S down: 0.5 + 0.35 sqrt(50/100)
    let input = gearphase::stiffness::dynamic_factor::MethodBInput {
        contact_ratio: 1.6,
        c_single: 14.0,
        c_mesh: 20.0,
        load_per_width: 50.0,
        f_pb_eff: 10.0,
        f_f_eff: 5.0,
        tip_relief: 0.0,
    };
    let kv = method_b(0.5, &input);
    assert!((kv.n_s - (0.5 + 0.35 * 0.5f64.sqrt())).abs() < 1e-15);
    // B_p = 14 * 10 / 50 = 2.8, B_f = 1.4: 1 + 0.5 (0.32 * 2.8 + 0.34 * 1.4 + 0.23)
    assert!((kv.k_v - (1.0 + 0.5 * (0.32 * 2.8 + 0.34 * 1.4 + 0.23))).abs() < 1e-12);
}

#[test]
fn stiffness_csv_has_units_in_its_header_and_both_curves() {
    let out = gearphase(&["stiffness", "--preset", "ratio2", "--stage", "2", "--csv"]);
    assert_ok(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("pair,curve,position_cycles,k_n_per_m"));
    let rows: Vec<&str> = lines.collect();
    assert!(
        rows.iter().all(|r| r.starts_with("13/24,")),
        "stage II of ratio2 is 13/24"
    );
    assert!(
        rows.iter().any(|r| r.contains(",mesh,")) && rows.iter().any(|r| r.contains(",single,"))
    );
}

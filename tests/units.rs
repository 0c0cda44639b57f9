//! Physical units: Omega <-> stage-I mesh Hz <-> input rpm, and the DTE velocity scale.

use std::f64::consts::PI;
mod cli_support;
use cli_support::{gearphase, json};

use gearphase::units::{Speed, Units};
use gearphase::{GearTrainParams, Model};

fn ratio1() -> Model {
    Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap()
}

#[test]
fn rpm_and_mesh_hz_round_trip_to_omega() {
    let u = Units::of(&ratio1());
    for omega in [1e-3, 0.1, 0.8, 0.81, 2.0, 2.5, 17.0] {
        let hz = u.mesh_hz(omega);
        let rpm = u.input_rpm(omega);
        assert!((u.omega_of_mesh_hz(hz) - omega).abs() <= 1e-12 * omega);
        assert!((u.omega_of_rpm(rpm) - omega).abs() <= 1e-12 * omega);
        assert!((u.omega(Speed::rpm(rpm)) - omega).abs() <= 1e-12 * omega);
        assert!((u.omega(Speed::mesh_hz(hz)) - omega).abs() <= 1e-12 * omega);
        assert_eq!(u.omega(Speed::omega(omega)), omega);
    }
    for rpm in [100.0, 3000.0, 43_000.0] {
        assert!((u.input_rpm(u.omega_of_rpm(rpm)) - rpm).abs() <= 1e-12 * rpm);
    }
    for hz in [50.0, 8600.0] {
        assert!((u.mesh_hz(u.omega_of_mesh_hz(hz)) - hz).abs() <= 1e-12 * hz);
    }
}

/// Hand calculation for ratio1 (Table 1: m = 3 mm, z = 12/24, B = 20 mm, alpha0 = 20 deg,
/// steel 7850 kg/m^3, b1 = 0.05 mm), docs/units.md:
/// - pitch radii r = m z / 2 = 18 mm, 36 mm; base radii rb = r cos 20 deg = 16.914 mm, 33.829 mm;
/// - solid-disc inertias I = rho pi r^4 B / 2 = 2.58887e-5, 4.14219e-4 kg m^2;
/// - m_e1 = 1 / (rb1^2/I1 + rb2^2/I2) = 0.0723907 kg;
/// - kbar1 = 3.3232e8 N/m (the mean stiffness `theory` prints, k_t eps = 2.1992e8 x 1.5111);
/// - wn = sqrt(kbar1 / m_e1) = 67754.3 rad/s;
/// - Omega 0.8: f_m1 = 0.8 wn / (2 pi) = 8626.7 Hz, input n = 60 f_m1 / 12 = 43134 rpm
///   (the "about 8.6 kHz, about 43,000 rpm");
/// - u' = 1 is b1 wn = 3.3877 m/s.
#[test]
fn ratio1_matches_the_hand_calculation() {
    let model = ratio1();
    let u = Units::of(&model);
    // the hand calculation's inputs are rounded to 5 digits: agree to 1e-4
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-4 * b;
    let (r1, r2) = (0.018f64, 0.036f64);
    let cos = 20f64.to_radians().cos();
    let disc = |r: f64| 7850.0 * PI * r.powi(4) * 0.020 / 2.0;
    let m_e1 = 1.0 / ((r1 * cos).powi(2) / disc(r1) + (r2 * cos).powi(2) / disc(r2));
    assert!(close(m_e1, 0.0723907), "{m_e1}");
    let wn_hand = (3.3232e8 / m_e1).sqrt();
    assert!(close(u.wn, wn_hand), "{} vs {wn_hand}", u.wn);
    assert!(close(u.mesh_hz(0.8), 8626.7), "{}", u.mesh_hz(0.8));
    assert!(close(u.input_rpm(0.8), 43134.0), "{}", u.input_rpm(0.8));
    assert!(close(u.velocity_m_per_s(1.0), 3.3877));
}

#[test]
fn simulate_takes_rpm_and_mesh_hz_for_omega() {
    let by_rpm = json(&[
        "simulate",
        "--rpm",
        "43134",
        "--json",
        "--record-cycles",
        "20",
    ]);
    let by_hz = json(&[
        "simulate",
        "--mesh-hz",
        "8626.7",
        "--json",
        "--record-cycles",
        "20",
    ]);
    for v in [&by_rpm, &by_hz] {
        let omega = v["omega"].as_f64().unwrap();
        assert!((omega - 0.8).abs() < 1e-4, "{omega}");
        let scale = v["rms_u1_dot_m_per_s"].as_f64().unwrap() / v["rms_u1_dot"].as_f64().unwrap();
        assert!((scale - 3.3877).abs() < 1e-3, "{scale}");
    }
    assert!((by_rpm["input_rpm"].as_f64().unwrap() - 43134.0).abs() < 1e-6);
}

#[test]
fn speed_options_exclude_each_other() {
    for args in [
        &["simulate", "--omega", "0.8", "--rpm", "43000"][..],
        &["sweep", "--rpm", "1000:2000:3", "--mesh-hz", "100"][..],
    ] {
        let out = gearphase(args);
        assert!(!out.status.success());
        assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be used with"));
    }
}

#[test]
fn quiet_leaves_the_geometry_warnings_out() {
    let run = |args: &[&str]| {
        let out = gearphase(args);
        assert!(out.status.success());
        String::from_utf8(out.stderr).unwrap()
    };
    let base = ["theory", "--preset", "ratio1"];
    assert_eq!(run(&base).matches("warning:").count(), 4);
    assert_eq!(
        run(&[&base[..], &["--quiet"]].concat())
            .matches("warning:")
            .count(),
        0
    );
    assert_eq!(
        run(&[&["-q"][..], &base[..]].concat())
            .matches("warning:")
            .count(),
        0
    );
}

//! Physical units: Omega <-> stage-I mesh Hz <-> input rpm, and the DTE velocity scale.

use crate::cli_support::{gearphase, json};
use std::f64::consts::PI;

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

/// The subcommands `gearphase --help` lists (without `help`).
fn subcommands() -> Vec<String> {
    let out = gearphase(&["--help"]);
    let text = String::from_utf8(out.stdout).unwrap();
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_string)
        .collect()
}

/// Whether `--help` of `command` lists the option `name`.
fn takes(help: &str, name: &str) -> bool {
    help.lines()
        .any(|l| l.split([' ', ',', '=']).any(|w| w == name))
}

#[test]
fn every_command_that_takes_omega_takes_rpm_and_mesh_hz() {
    let commands = subcommands();
    assert!(commands.len() >= 10, "{commands:?}");
    let mut with_omega = Vec::new();
    for c in &commands {
        let out = gearphase(&[c, "--help"]);
        assert!(out.status.success(), "{c} --help");
        let help = String::from_utf8(out.stdout).unwrap();
        if takes(&help, "--omega") {
            with_omega.push(c.as_str());
            for unit in ["--rpm", "--mesh-hz"] {
                assert!(takes(&help, unit), "`{c}` takes --omega but not {unit}");
            }
        }
    }
    for c in [
        "simulate",
        "phase-sweep",
        "sweep",
        "optimal",
        "compare",
        "branch",
        "orbit",
    ] {
        assert!(with_omega.contains(&c), "{c} missing from {with_omega:?}");
    }
}

#[test]
fn a_non_positive_rpm_is_one_clear_error() {
    let out_dir = std::env::temp_dir().join(format!("gearphase-units-rpm-{}", std::process::id()));
    let out = out_dir.to_str().unwrap();
    let cases: [&[&str]; 10] = [
        &["simulate", "--rpm", "0"],
        &["simulate", "--rpm", "-3000"],
        &["phase-sweep", "--rpm", "-1"],
        &["orbit", "--rpm", "0"],
        &["response", "--rpm", "-5", "--out", out],
        &["sweep", "--rpm", "0:3000:3"],
        &["optimal", "--rpm", "-100:3000:4"],
        &[
            "compare", "--preset", "ratio1", "--rpm", "0:10:2", "--out", out,
        ],
        &["branch", "--rpm", "-100:2000"],
        &["sweep", "--mesh-hz", "-600"],
    ];
    for args in cases {
        let o = gearphase(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error")).collect();
        assert_eq!(errors.len(), 1, "{args:?}: {err}");
        let unit = if args.contains(&"--mesh-hz") {
            "mesh-hz"
        } else {
            "rpm"
        };
        assert!(
            errors[0].contains(unit) && errors[0].contains("> 0"),
            "{args:?}: {}",
            errors[0]
        );
    }
    let _ = std::fs::remove_dir_all(&out_dir);
}

/// Omega of `rpm` on ratio1 by hand (docs/model.md section 4.6, docs/units.md): the input gear
/// meets z1 = 12 teeth a revolution, so f_m1 = rpm 12 / 60 and Omega = 2 pi f_m1 / wn with
/// wn = sqrt(kbar1 / m_e1) = 67754.3 rad/s (the hand calculation above).
fn ratio1_omega_of_rpm(rpm: f64) -> f64 {
    2.0 * PI * (rpm * 12.0 / 60.0) / 67754.3
}

/// A small grid over two input speeds (3000 and 6000 rpm), four phases, short runs.
const RPM_GRID: [&str; 9] = [
    "--rpm",
    "3000:6000:2",
    "--phase",
    "full:4",
    "--transient-cycles",
    "50",
    "--record-cycles",
    "10",
    "--quiet",
];

#[test]
fn optimal_over_an_rpm_axis_answers_in_rpm_beside_omega() {
    let v = json(&[&["optimal", "--json"][..], &RPM_GRID].concat());
    let per = v["per_omega"].as_array().unwrap();
    let rpm = v["input_rpm"].as_array().unwrap();
    for (k, want) in [3000.0, 6000.0].into_iter().enumerate() {
        let omega = per[k]["omega"].as_f64().unwrap();
        let hand = ratio1_omega_of_rpm(want);
        assert!((omega - hand).abs() <= 1e-4 * hand, "{omega} vs {hand}");
        assert!((rpm[k].as_f64().unwrap() - want).abs() <= 1e-9 * want);
    }
    let text = gearphase(&[&["optimal"][..], &RPM_GRID].concat());
    let text = String::from_utf8(text.stdout).unwrap();
    let critical = text.lines().find(|l| l.starts_with("critical")).unwrap();
    // six significant digits, in all three units
    assert!(
        critical.contains("rpm input") && critical.contains("Hz mesh"),
        "{critical}"
    );
    assert!(
        critical
            .split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .all(|n| n.replace('.', "").trim_start_matches('0').len() <= 6),
        "{critical}"
    );
}

#[test]
fn compare_puts_the_sets_at_the_input_speeds_they_share() {
    let dir = std::env::temp_dir().join(format!("gearphase-units-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = gearphase(&[
        "compare",
        "--preset",
        "ratio1",
        "--preset",
        "ratio3",
        "--rpm",
        "3000:6000:2",
        "--phase",
        "full:4",
        "--transient-cycles",
        "50",
        "--record-cycles",
        "10",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut omegas = Vec::new();
    for set in ["ratio1", "ratio3"] {
        let text = std::fs::read_to_string(dir.join(format!("map_{set}.csv"))).unwrap();
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let (w, r) = (col("omega_nd"), col("input_rpm"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                vec![f[w].parse().unwrap(), f[r].parse().unwrap()]
            })
            .collect();
        assert_eq!(rows.len(), 8);
        for row in &rows {
            let nearest = if row[1] < 4500.0 { 3000.0 } else { 6000.0 };
            assert!((row[1] - nearest).abs() <= 1e-9 * nearest, "{set}: {row:?}");
        }
        omegas.push(rows[0][0]);
    }
    // ratio1 by hand; ratio3 (z1 = 11, another natural frequency) at another Omega for the same speed
    let hand = ratio1_omega_of_rpm(3000.0);
    assert!((omegas[0] - hand).abs() <= 1e-4 * hand, "{omegas:?}");
    assert!(
        (omegas[1] - omegas[0]).abs() > 1e-3 * omegas[0],
        "{omegas:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

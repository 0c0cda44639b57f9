//! `--tvms`: the rectangular wave unchanged, and the mesh curve in both engines (the exact
//! engine's staircase against the Runge-Kutta reference, which integrates the curve itself).

use std::process::Command;

fn gearphase(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(args)
        .output()
        .expect("run gearphase")
}

/// `[rms u1', rms u3']` of `simulate --json` with `args`.
fn rms(args: &[&str]) -> [f64; 2] {
    // the numbers from before were marched
    let mut all = vec!["simulate", "--json", "--steady", "march"];
    all.extend_from_slice(args);
    let out = gearphase(&all);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // read the decimals as printed (serde_json's default float parsing can miss by an ulp)
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    ["rms_u1_dot", "rms_u3_dot"].map(|k| {
        let key = format!("\"{k}\": ");
        let at = text.find(&key).expect(k) + key.len();
        let end = at + text[at..].find([',', '\n']).expect("end of number");
        text[at..end].parse().expect("a number")
    })
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The RMS values the code printed before `--tvms` existed (the rectangular wave only), for
/// both engines, both RMS methods, the transmission error and another stiffness method:
/// `--tvms rect` and the default reproduce them bit for bit (JSON prints the shortest
/// round-trip decimal, so equal decimals are equal doubles). Taken again when the engines came
/// to step in time from the period start (docs/engine.md, "The same answer at any run
/// length"), which moved them by 1.5e-13 relative at most.
#[test]
fn rect_reproduces_the_numbers_from_before_bit_for_bit() {
    let cases: [(&[&str], [f64; 2]); 5] = [
        (
            &["--preset", "ratio1"],
            [0.5248851261702031, 0.2957116989606357],
        ),
        (
            &["--preset", "ratio2", "--phase", "0.013", "--omega", "1.3"],
            [0.17530730197960984, 0.12563259208744515],
        ),
        (
            &["--preset", "ratio3", "--omega", "0.55", "--rms", "exact"],
            [0.17303773429669345, 0.1892656583171292],
        ),
        (
            &[
                "--preset",
                "ratio2",
                "--omega",
                "0.9",
                "--te-amplitude-mm",
                "0.01",
            ],
            [0.1709444845520607, 0.37044103273136847],
        ),
        (
            &["--preset", "ratio1", "--engine", "rk"],
            [0.5248851264968192, 0.29571169765627053],
        ),
    ];
    for (args, want) in cases {
        assert_eq!(rms(args), want, "{args:?}");
        let mut explicit = args.to_vec();
        explicit.extend_from_slice(&["--tvms", "rect"]);
        if !args.contains(&"--stiffness") {
            explicit.extend_from_slice(&["--stiffness", "iso6336"]);
        }
        assert_eq!(rms(&explicit), want, "{explicit:?}");
    }
}

/// A geometric method's rectangular wave takes its levels from the mesh curve: the means of
/// its single- and double-contact zones, checked here against a trapezoid average of the
/// curve `gearphase stiffness` samples; the wave keeps the curve's mean. The dynamics under
/// `rect` is then the two-level staircase of the curve.
#[test]
fn a_geometric_methods_wave_has_the_curves_zone_means() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args([
            "stiffness",
            "--preset",
            "ratio1",
            "--method",
            "energy",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let stage = &v["stages"][0];
    let eps = stage["contact_ratio"].as_f64().unwrap();
    let switch = eps - eps.floor();
    let pts: Vec<[f64; 2]> = stage["curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    // trapezoid mean of the sampled curve over [a, b] (the samples repeat s at the step)
    let mean = |a: f64, b: f64| {
        let (mut area, mut len) = (0.0, 0.0);
        for w in pts.windows(2) {
            let (s0, s1) = (w[0][0].max(a), w[1][0].min(b));
            if s1 > s0 && w[1][0] > w[0][0] {
                area += 0.5 * (w[0][1] + w[1][1]) * (s1 - s0);
                len += s1 - s0;
            }
        }
        area / len
    };
    let (double, single) = (mean(0.0, switch), mean(switch, 1.0));
    let levels = &stage["rect_levels"];
    let (lo, hi) = (levels[0].as_f64().unwrap(), levels[1].as_f64().unwrap());
    assert!((lo / single - 1.0).abs() < 2e-3, "{lo} against {single}");
    assert!((hi / double - 1.0).abs() < 2e-3, "{hi} against {double}");
    // not the constant-pair wave n k_t, (n + 1) k_t: the curve is stiffer mid-path
    let k_t = stage["k_single_mean"].as_f64().unwrap();
    assert!(lo > 1.01 * k_t && hi < 0.99 * 2.0 * k_t, "{lo} {hi} {k_t}");
    let wave_mean = lo * (1.0 - switch) + hi * switch;
    let k_mean = stage["k_mesh_mean"].as_f64().unwrap();
    // (to the staircase's reading of the curve from a 2000-node table, against k_t's
    // quadrature: 1.7e-5 here)
    assert!(
        (wave_mean / k_mean - 1.0).abs() < 1e-4,
        "{wave_mean} {k_mean}"
    );
    let rect = rms(&[
        "--preset",
        "ratio2",
        "--stiffness",
        "energy",
        "--omega",
        "1.1",
    ]);
    let two = rms(&[
        "--preset",
        "ratio2",
        "--stiffness",
        "energy",
        "--omega",
        "1.1",
        "--tvms",
        "curve",
        "--tvms-levels",
        "2",
    ]);
    assert_eq!(rect, two);
}

/// ISO 6336's single stiffness is constant along the path, so its curve is the rectangular
/// wave and a staircase of two levels (one per contact zone) is that wave again: the same
/// RMS to round-off.
#[test]
fn two_level_staircase_of_a_constant_pair_is_the_wave() {
    let wave = rms(&["--preset", "ratio2", "--omega", "1.3"]);
    let stairs = rms(&[
        "--preset",
        "ratio2",
        "--omega",
        "1.3",
        "--tvms",
        "curve",
        "--tvms-levels",
        "2",
    ]);
    for j in 0..2 {
        assert!(rel(stairs[j], wave[j]) < 1e-10, "{stairs:?} vs {wave:?}");
    }
}

/// The energy method's curve on ratio1 at Omega = 0.8: the exact engine's staircase approaches
/// the Runge-Kutta integration of the curve as the levels grow (the table in
/// docs/stiffness.md), within 1e-3 relative at 64 levels.
#[test]
fn staircase_converges_to_the_curve_and_agrees_with_rk_at_64_levels() {
    let base = [
        "--preset",
        "ratio1",
        "--stiffness",
        "energy",
        "--omega",
        "0.8",
        "--tvms",
        "curve",
    ];
    let with = |extra: &[&str]| rms(&[&base[..], extra].concat());
    let rk = with(&["--engine", "rk", "--steps-per-cycle", "1024"]);
    let errors: Vec<[f64; 2]> = ["16", "32", "64"]
        .iter()
        .map(|n| {
            let s = with(&["--tvms-levels", n]);
            [rel(s[0], rk[0]), rel(s[1], rk[1])]
        })
        .collect();
    eprintln!("relative RMS differences at 16, 32, 64 levels: {errors:?}");
    for j in 0..2 {
        assert!(errors[2][j] < 1e-3, "64 levels: {errors:?}");
        assert!(
            errors[2][j] < errors[1][j] && errors[1][j] < errors[0][j],
            "not converging: {errors:?}"
        );
    }
}

#[test]
fn too_many_levels_are_refused_with_the_parameter_named() {
    for n in ["1", "65"] {
        let out = gearphase(&["simulate", "--tvms", "curve", "--tvms-levels", n]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("tvms_levels") && err.contains("64"), "{err}");
    }
    let out = gearphase(&["simulate", "--tvms", "wavy"]);
    assert!(!out.status.success());
}

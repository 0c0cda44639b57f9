//! Coexisting responses over phase and robust optimal phases, as a user runs them: ratio2 at
//! Omega 0.7 (two responses at every phase) against several starts, the refinement against its
//! bracketing samples, the assembly error against dense sampling, the band optimum against a
//! brute-force pass over the sweep's own grid, the assembly angle by hand, and bad input.

use crate::cli_support::{gearphase, json};

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn ratio2_07() -> serde_json::Value {
    json(&[
        "phase-sweep",
        "--preset",
        "ratio2",
        "--omega",
        "0.7",
        "--json",
    ])
}

/// Two responses at every phase, as 8 spread starts at phi 0 find them (0.248 and 0.664);
/// each worth < 10 % where the samples jump by 62.7 %.
#[test]
fn ratio2_at_omega_07_has_two_responses_each_worth_little() {
    let v = ratio2_07();
    assert_eq!(v["coexisting"], true);
    let rs = v["responses"].as_array().unwrap();
    assert_eq!(rs.len(), 2, "{:#}", v["responses"]);
    assert!(v["reduction_percent"].as_f64().unwrap() > 60.0);
    let starts = json(&[
        "sweep",
        "--preset",
        "ratio2",
        "--omega",
        "0.7",
        "--phase",
        "0",
        "--initial-states",
        "8",
        "--json",
    ]);
    let mut found: Vec<f64> = starts["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["rms_u1_dot"].as_f64().unwrap())
        .collect();
    found.sort_by(f64::total_cmp);
    assert_eq!(found.len(), 2, "several starts: {found:?}");
    let mut at_zero: Vec<f64> = rs
        .iter()
        .map(|r| {
            assert_eq!(r["full_range"], true);
            assert_eq!(floats(&r["phase"])[0], 0.0);
            floats(&r["rms_u1_dot"])[0]
        })
        .collect();
    at_zero.sort_by(f64::total_cmp);
    for (a, b) in at_zero.iter().zip(&found) {
        assert!(
            (a - b).abs() < 1e-3 * b,
            "continued {a} against started {b}"
        );
    }
    for r in rs {
        let w = r["worth_u1"]["reduction_percent"].as_f64().unwrap();
        assert!(w < 10.0, "per-response worth {w} %");
    }
}

/// No refined optimum lies below the samples that bracket it by more than the tolerance, on
/// the samples' curve or on a response's own.
#[test]
fn refined_minima_stay_within_their_bracket() {
    let v = ratio2_07();
    let tol = v["tolerance"].as_f64().unwrap();
    let check = |phase: &[f64], rms: &[f64], optimal: &serde_json::Value, closed: bool| {
        let mean = rms.iter().sum::<f64>() / rms.len() as f64;
        for o in optimal.as_array().unwrap() {
            let p = o["phase"].as_f64().unwrap();
            let k = phase
                .iter()
                .position(|&x| (x - p).abs() < 1e-12)
                .unwrap_or_else(|| {
                    phase
                        .iter()
                        .enumerate()
                        .min_by(|a, b| (a.1 - p).abs().total_cmp(&(b.1 - p).abs()))
                        .unwrap()
                        .0
                });
            let n = rms.len();
            let mut bracket = vec![rms[k]];
            if closed || k > 0 {
                bracket.push(rms[(k + n - 1) % n]);
            }
            if closed || k + 1 < n {
                bracket.push(rms[(k + 1) % n]);
            }
            let low = bracket.iter().copied().fold(f64::INFINITY, f64::min);
            let value = o["rms"].as_f64().unwrap();
            assert!(
                value >= low - tol * mean * (1.0 + 1e-9),
                "optimum {p} RMS {value} below its bracket {low}"
            );
        }
    };
    check(
        &floats(&v["phase"]),
        &floats(&v["rms_u1_dot"]),
        &v["optimal"],
        true,
    );
    for r in v["responses"].as_array().unwrap() {
        let closed = r["full_range"] == true;
        check(
            &floats(&r["phase"]),
            &floats(&r["rms_u1_dot"]),
            &r["optimal_u1"],
            closed,
        );
    }
    // the 0.1968 below every sample (lowest 0.248) is gone
    let lowest = floats(&v["rms_u1_dot"])
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    for o in v["optimal"].as_array().unwrap() {
        assert!(o["rms"].as_f64().unwrap() >= lowest - tol * lowest);
    }
}

/// The worst RMS within the assembly error equals a dense sampling of the response's curve
/// (linear between grid phases), and the angle is `360 phi / z3` by hand (z3 = 13).
#[test]
fn robust_optimum_matches_dense_sampling_and_the_angle_is_by_hand() {
    let v = ratio2_07();
    let range = v["phase_range"].as_f64().unwrap();
    let d = v["phase_tol_cycles"].as_f64().unwrap();
    assert!((d - 0.02 * range).abs() < 1e-15, "default 2 % of the range");
    let mut checked = 0;
    for r in v["responses"].as_array().unwrap() {
        let (phase, rms) = (floats(&r["phase"]), floats(&r["rms_u1_dot"]));
        let n = rms.len();
        let step = range / n as f64;
        let at = |x: f64| {
            let t = (x - phase[0]).rem_euclid(range) / step;
            let k = t.floor() as usize;
            let f = t - k as f64;
            rms[k % n] * (1.0 - f) + rms[(k + 1) % n] * f
        };
        for o in r["robust_u1"].as_array().unwrap() {
            let p = o["phase"].as_f64().unwrap();
            let dense = (0..=4000)
                .map(|i| at(p - d + 2.0 * d * i as f64 / 4000.0))
                .fold(f64::NEG_INFINITY, f64::max);
            let worst = o["worst_rms"].as_f64().unwrap();
            assert!(
                worst >= dense - 1e-12 && worst - dense < 1e-6,
                "{worst} vs {dense}"
            );
            let max = r["worth_u1"]["rms_max"].as_f64().unwrap();
            let kept = o["surviving_reduction_percent"].as_f64().unwrap();
            assert!((kept - 100.0 * (max - worst) / max).abs() < 1e-9);
            let deg = o["assembly"]["gear3_degrees"].as_f64().unwrap();
            assert!(
                (deg - 360.0 * p / 13.0).abs() < 1e-12,
                "{deg} deg for phi {p}"
            );
            assert_eq!(o["assembly"]["gear3_teeth"].as_f64().unwrap(), p);
            checked += 1;
        }
    }
    assert!(checked >= 2);
}

/// The band's single best phase equals a brute-force pass over the same grid from `sweep`:
/// the max over Omega at every phase, its smallest, and the per-Omega optima's max.
#[test]
fn band_optimum_matches_a_brute_force_pass_over_the_grid() {
    let grid = [
        "--preset",
        "ratio1",
        "--omega",
        "0.6:0.9:4",
        "--phase",
        "full:12",
        "--transient-cycles",
        "60",
        "--record-cycles",
        "20",
    ];
    for objective in ["max", "mean"] {
        let args: Vec<&str> = ["optimal"]
            .iter()
            .chain(&grid)
            .chain(&["--objective", objective, "--json"])
            .copied()
            .collect();
        let v = json(&args);
        let args: Vec<&str> = ["sweep"]
            .iter()
            .chain(&grid)
            .chain(&["--json"])
            .copied()
            .collect();
        let s = json(&args);
        let mut table: std::collections::BTreeMap<u64, Vec<f64>> = Default::default();
        for p in s["points"].as_array().unwrap() {
            let phi = p["phi"].as_f64().unwrap();
            table
                .entry(phi.to_bits())
                .or_default()
                .push(p["rms_u1_dot"].as_f64().unwrap());
        }
        let reduce = |v: &[f64]| match objective {
            "max" => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            _ => v.iter().sum::<f64>() / v.len() as f64,
        };
        let (mut best_phi, mut best) = (0.0, f64::INFINITY);
        for (bits, col) in &table {
            let phi = f64::from_bits(*bits);
            let o = reduce(col);
            if o < best || (o == best && phi < best_phi) {
                (best_phi, best) = (phi, o);
            }
        }
        let band = &v["band"];
        assert_eq!(band["best_value"].as_f64().unwrap(), best, "{objective}");
        assert!((band["best_phase"].as_f64().unwrap() - best_phi).abs() < 1e-12);
        let omegas = table.values().next().unwrap().len();
        let optima: Vec<f64> = (0..omegas)
            .map(|io| table.values().map(|c| c[io]).fold(f64::INFINITY, f64::min))
            .collect();
        let ideal = reduce(&optima);
        assert!((band["per_omega_optima_value"].as_f64().unwrap() - ideal).abs() < 1e-12);
        assert!(best >= ideal);
        // ratio1's 24-tooth gear 3: by hand 360 phi / 12 deg
        let deg = v["band_assembly"]["gear3_degrees"].as_f64().unwrap();
        assert!((deg - 30.0 * best_phi).abs() < 1e-12);
    }
}

fn refused(args: &[&str], needle: &str) {
    let out = gearphase(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(err.contains(needle), "{args:?}: no '{needle}' in: {err}");
    assert_eq!(err.matches("error").count(), 1, "one message: {err}");
}

#[test]
fn bad_phase_tolerances_and_empty_bands_are_refused() {
    for cmd in ["phase-sweep", "optimal"] {
        for tol in ["-1%", "-0.001", "51%", "0.3", "40deg"] {
            let mut args = vec![cmd, "--preset", "ratio1", "--omega", "0.8"];
            if cmd == "optimal" {
                args.extend(["--phase", "full:6"]);
            }
            let flag = format!("--phase-tol={tol}");
            args.push(&flag);
            refused(&args, "phase-tol");
        }
    }
    for band in ["0.9:0.6:4", "0.6:0.9:0", "0.6:0.6:3"] {
        refused(
            &[
                "optimal", "--preset", "ratio1", "--omega", band, "--phase", "full:6",
            ],
            "omega",
        );
    }
}

//! The worth of an optimal phase (worst phase, max, min, reduction) in `phase-sweep --json`,
//! checked against a brute-force pass over the sweep's own rows.

use crate::cli_support::json;

fn phase_sweep(args: &[&str]) -> serde_json::Value {
    let short = [
        "--json",
        "--transient-cycles",
        "60",
        "--record-cycles",
        "20",
    ];
    let args: Vec<&str> = ["phase-sweep"]
        .iter()
        .chain(args)
        .chain(&short)
        .copied()
        .collect();
    json(&args)
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn phase_sweep_worth_matches_a_brute_force_pass_over_its_rows() {
    for args in [
        &["--teeth", "14,28,21,42", "--omega", "0.81", "--points", "9"][..],
        &["--preset", "ratio1", "--rpm", "30000", "--points", "7"][..],
    ] {
        let v = phase_sweep(args);
        let phase = floats(&v["phase"]);
        for (rms_key, suffix) in [("rms_u1_dot", ""), ("rms_u3_dot", "_u3")] {
            let rms = floats(&v[rms_key]);
            let (mut lo, mut hi) = (0, 0);
            for i in 0..rms.len() {
                if rms[i] < rms[lo] {
                    lo = i;
                }
                if rms[i] > rms[hi] {
                    hi = i;
                }
            }
            let field = |k: &str| v[format!("{k}{suffix}")].as_f64().unwrap();
            assert_eq!(field("rms_max"), rms[hi], "{args:?} {suffix}");
            assert_eq!(field("rms_min"), rms[lo]);
            assert_eq!(field("worst_phase"), phase[hi]);
            assert_eq!(field("best_phase"), phase[lo]);
            let reduction = 100.0 * (rms[hi] - rms[lo]) / rms[hi];
            assert!((field("reduction_percent") - reduction).abs() < 1e-12);
            assert!(field("reduction_percent") >= 0.0);
        }
    }
}

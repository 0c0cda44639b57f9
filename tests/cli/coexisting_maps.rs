//! Coexisting responses on maps as a user runs them: `sweep --initial-states 8` and `optimal`
//! on ratio2 around Omega 0.7 (two responses at every phase; several starts find both), and a
//! row without coexistence (Omega 0.5) that reports none.

use crate::cli_support::json;

fn sweep(omega: &str) -> serde_json::Value {
    json(&[
        "sweep",
        "--preset",
        "ratio2",
        "--omega",
        omega,
        "--phase",
        "full:26",
        "--initial-states",
        "8",
        "--json",
    ])
}

/// Every cell at Omega 0.7 is flagged coexisting; the default start's state and the other
/// start's distinct state lie on different responses at every phase.
#[test]
fn sweep_flags_every_cell_of_ratio2_at_07_and_none_at_05() {
    let v = sweep("0.7");
    assert_eq!(v["coexisting"], true);
    let points = v["points"].as_array().unwrap();
    let mut by_phase: std::collections::BTreeMap<u64, Vec<(f64, u64)>> = Default::default();
    for p in points {
        assert_eq!(p["coexisting"], true, "{p}");
        by_phase
            .entry(p["phi"].as_f64().unwrap().to_bits())
            .or_default()
            .push((
                p["rms_u1_dot"].as_f64().unwrap(),
                p["response"].as_u64().unwrap(),
            ));
    }
    assert_eq!(by_phase.len(), 26);
    let mut both = 0;
    for states in by_phase.values() {
        // the lower state (about 0.25) and the upper one (about 0.66) on different responses
        let lo = states.iter().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
        let hi = states.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
        if hi.0 > 2.0 * lo.0 {
            assert_ne!(lo.1, hi.1, "{states:?}");
            both += 1;
        }
    }
    // 8 starts find both at 12 of the 26 phases; continuation finds both at all 26
    assert!(both >= 10, "several starts found both at {both} phases");
    let rows = v["responses"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    for r in rows[0]["responses"].as_array().unwrap() {
        assert!(r["worth_u1"]["reduction_percent"].as_f64().unwrap() < 10.0);
    }

    let v = sweep("0.5");
    assert_eq!(v["coexisting"], false);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 26, "8 starts find one state at every phase");
    assert!(points.iter().all(|p| p["coexisting"] == false));
}

/// `optimal` over a band through Omega 0.7: the curve's reduction there is the jump (> 60 %),
/// the phase's effect on each response is below 10 %, and the CSV says so per Omega.
#[test]
fn optimal_takes_the_worth_per_response_not_the_jump() {
    let dir = crate::edges_support::scratch("coexisting-optimal");
    let csv = dir.join("optimal.csv");
    let v = json(&[
        "optimal",
        "--preset",
        "ratio2",
        "--omega",
        "0.5:0.7:2",
        "--phase",
        "full:26",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["coexisting"], true);
    let at07 = &v["per_omega"][1];
    assert!(at07["reduction"].as_f64().unwrap() > 0.6);
    assert_eq!(at07["responses"], 2);
    assert_eq!(at07["coexisting_points"], 26);
    assert!(at07["phase_effect"].as_f64().unwrap() < 0.1);
    let at05 = &v["per_omega"][0];
    assert!(at05.get("responses").is_none(), "{at05}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows[1][col("responses_checked")], "true");
    assert_eq!(rows[1][col("responses")], "2");
    assert_eq!(rows[1][col("coexisting_points")], "26");
    let effect: f64 = rows[1][col("phase_effect_percent")].parse().unwrap();
    assert!(effect < 10.0);
    assert_eq!(rows[0][col("responses_checked")], "false");
    assert_eq!(rows[0][col("undetermined_points")], "0");
}

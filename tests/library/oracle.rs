//! External check: steady-state RMS and impact regimes from an independent implementation of
//! the model (docs/model.md section 9; an exact propagator cross-checked to ~1e-9), kept in
//! `tests/data/oracle-points.json` as the project received it.

use gearphase::measure::Impact;
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};
use serde::Deserialize;

#[derive(Deserialize)]
struct Oracle {
    sets: Vec<Set>,
}
#[derive(Deserialize)]
struct Set {
    teeth: Vec<u32>,
    points: Vec<Point>,
}
#[derive(Deserialize)]
struct Point {
    omega: f64,
    phase: f64,
    rms_u1_dot: f64,
    rms_u3_dot: f64,
    impact: [Impact; 2],
}

fn oracle() -> Oracle {
    let text = include_str!("../data/oracle-points.json");
    serde_json::from_str(text).expect("oracle file parses")
}

#[test]
fn rk_reference_matches_independent_oracle() {
    let mut worst: f64 = 0.0;
    for set in oracle().sets {
        let params = GearTrainParams {
            teeth: gearphase::stage::PerStage::from_gears(set.teeth.clone()).unwrap(),
            ..GearTrainParams::default()
        };
        let model = Model::new(&params).unwrap();
        for p in set.points {
            let s = steady_state(
                &model,
                OperatingPoint::new(p.omega, p.phase),
                &SolveSettings {
                    engine: gearphase::solve::Engine::Rk,
                    ..SolveSettings::default().marching()
                },
            )
            .unwrap()
            .state;
            let e1 = (s.rms[0] - p.rms_u1_dot).abs() / p.rms_u1_dot;
            let e3 = (s.rms[1] - p.rms_u3_dot).abs() / p.rms_u3_dot;
            eprintln!(
                "{:?} omega {} phase {:.4}: u1' {:.8} vs {:.8} ({e1:.1e}), u3' {:.8} vs {:.8} ({e3:.1e}) {:?}",
                set.teeth,
                p.omega,
                p.phase,
                s.rms[0],
                p.rms_u1_dot,
                s.rms[1],
                p.rms_u3_dot,
                s.impact
            );
            assert_eq!(
                s.impact, p.impact,
                "impact regime at {:?} omega {} phase {}",
                set.teeth, p.omega, p.phase
            );
            worst = worst.max(e1).max(e3);
        }
    }
    eprintln!("worst relative difference {worst:.2e}");
    assert!(worst < 1e-5, "worst relative difference {worst:.2e}");
}

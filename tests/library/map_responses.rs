//! Coexisting responses along the Omega rows of a map, against several starts at every cell:
//! ratio2 at Omega 0.7 (two responses at every phase) and at Omega 0.5 (one).

use gearphase::solve::Cancel;
use gearphase::sweep::{
    Distinctness, Mode, SweepPlan, distinct_states, map_responses, run_sweep,
    spread_initial_states, sweep_responses,
};
use gearphase::{Batch, GearTrainParams, Model, OperatingPoint, SolveSettings};

fn ratio2() -> Model {
    Model::new(&GearTrainParams::preset("ratio2").unwrap()).unwrap()
}

/// The distinct steady states 8 spread starts reach at `(omega, phase)`, by RMS of `u1'`.
fn started(model: &Model, omega: f64, phase: f64) -> Vec<f64> {
    let batch = Batch::new(model);
    let settings = SolveSettings::default();
    let states: Vec<_> = spread_initial_states(model, model.static_state().fixed::<6>(), omega, 8)
        .into_iter()
        .map(|y0| {
            let s = SolveSettings {
                initial: Some(y0.into()),
                ..settings.clone()
            };
            batch
                .steady_state(OperatingPoint::new(omega, phase), &s)
                .unwrap()
                .state
        })
        .collect();
    let mut rms: Vec<f64> = distinct_states(&states, &Distinctness::default())
        .into_iter()
        .map(|(k, _)| states[k].rms[gearphase::stage::Stage::I])
        .collect();
    rms.sort_by(f64::total_cmp);
    rms
}

#[test]
fn a_row_with_one_response_reports_none_even_when_forced() {
    let model = ratio2();
    let phases = model.phasing.grid(12);
    // the analysis forced on the row: one response over the whole range
    let m = map_responses(
        &model,
        &[0.5],
        &phases,
        &[true],
        &[],
        1,
        &SolveSettings::default(),
        0.01,
        &Cancel::default(),
    )
    .unwrap();
    let rs = &m.rows[0].responses;
    assert!(!rs.coexisting);
    assert_eq!(rs.responses.len(), 1);
    assert!(rs.responses[0].full_range);
    assert_eq!(m.coexisting_cells(), 0);
    // several starts agree: one state at every fourth phase
    for &p in phases.iter().step_by(4) {
        assert_eq!(started(&model, 0.5, p).len(), 1, "phi {p}");
    }
}

#[test]
fn ratio2_at_07_has_two_responses_at_every_cell_as_several_starts_find() {
    let model = ratio2();
    let settings = SolveSettings::default();
    let plan = SweepPlan {
        omegas: vec![0.7],
        phases: model.phasing.grid(12),
        mode: Mode::Independent,
    };
    let rows = run_sweep(
        &model,
        &plan,
        &settings,
        Vec::new(),
        &Cancel::default(),
        &|_: &[_], _, _| {},
    )
    .unwrap();
    let m = sweep_responses(
        &model,
        &rows,
        &plan.omegas,
        &plan.phases,
        1,
        &settings,
        0.01,
        &Cancel::default(),
    )
    .unwrap();
    assert_eq!(m.coexisting_rows(), 1, "the jump in the row is screened");
    let rs = &m.rows[0].responses;
    assert_eq!(rs.responses.len(), 2);
    assert_eq!(m.coexisting_cells(), plan.phases.len());
    // 8 starts find both states at some phases, one at others: each state they find is one
    // of the two continued there
    let mut both = 0;
    for (k, &p) in plan.phases.iter().enumerate() {
        let found = started(&model, 0.7, p);
        both += usize::from(found.len() == 2);
        let mut continued: Vec<f64> = rs
            .responses
            .iter()
            .map(|r| {
                let at = r.index.iter().position(|&i| i == k).unwrap();
                r.rms_mesh_dot[0][at]
            })
            .collect();
        continued.sort_by(f64::total_cmp);
        for b in &found {
            assert!(
                continued.iter().any(|a| (a - b).abs() < 1e-3 * b),
                "phi {p}: started {b} against continued {continued:?}"
            );
        }
    }
    assert!(both >= 3, "both states found by starts at {both} phases");
    for r in &rs.responses {
        assert!(r.worth(0).reduction_percent < 10.0);
    }
}

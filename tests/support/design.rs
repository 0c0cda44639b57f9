//! What the design tests share: the small search they run and the output files they compare.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;

/// A small search: 13 sets of ratio 1.5 +- 0.5 %, teeth 17-24, 5 band points x 8 phases.
pub const SEARCH: [&str; 16] = [
    "design",
    "--ratio",
    "1.5",
    "--ratio-tol",
    "0.005",
    "--teeth-min",
    "17",
    "--teeth-max",
    "24",
    "--omega",
    "0.6:1.0:5",
    "--phase-points",
    "8",
    "--top",
    "5",
    "-q",
];

/// Every output file in `dir` by name: no hidden files, part files, journals or job logs.
pub fn outputs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?.to_string();
            let skip = name.starts_with('.')
                || name.starts_with("part-")
                || name.ends_with(".partial")
                || name.ends_with(".out");
            (!skip).then(|| (name, std::fs::read(&p).unwrap()))
        })
        .collect()
}

/// Assert that `a` and `b` hold the same output files, byte for byte, a table, a report and
/// figures among them.
pub fn assert_same_outputs(a: &Path, b: &Path) {
    let (x, y) = (outputs(a), outputs(b));
    assert_eq!(
        x.keys().collect::<Vec<_>>(),
        y.keys().collect::<Vec<_>>(),
        "{} vs {}",
        a.display(),
        b.display()
    );
    for (name, bytes) in &x {
        assert!(
            bytes == &y[name],
            "{name} differs: {} vs {}",
            a.display(),
            b.display()
        );
    }
    assert!(x.contains_key("designs.csv") && x.contains_key("report.md"));
    assert!(x.keys().any(|k| k.ends_with(".png")) && x.keys().any(|k| k.ends_with(".svg")));
}

/// The library's form of a tiny search: ratio 1.5 +- 0.5 %, teeth 17-24 (13 sets), 3 band
/// points x 4 phases, one start; run whole, its enumeration and outcomes.
pub fn tiny_search() -> (
    gearphase::design::Search,
    gearphase::design::Enumeration,
    Vec<gearphase::design::SetOutcome>,
) {
    use gearphase::design::objective::{DEFAULT_PHASE_TOLERANCE, Objective};
    use gearphase::design::{Band, BandUnit, DesignSpec, SetOutcome, TOOL, run_search};
    let params = gearphase::GearTrainParams::preset("ratio1").unwrap();
    let search = DesignSpec {
        tool: TOOL.into(),
        ratio: "1.5".into(),
        ratio_tol: "0.005".into(),
        teeth_min: 17,
        teeth_max: 24,
        stage_ratio: None,
        max_centre_distance_mm: None,
        gear_set: DesignSpec::gear_set_toml(&params).unwrap(),
        settings: gearphase::SolveSettings {
            steady: gearphase::solve::Steady::Auto,
            ..gearphase::SolveSettings::default()
        },
        band: Band {
            unit: BandUnit::Omega,
            axis: "0.7:0.9:3".into(),
        },
        phase_points: 4,
        objective: Objective::Max,
        stage: 1,
        phase_tol: DEFAULT_PHASE_TOLERANCE,
        initial_states: 1,
        top: 5,
        screen: false,
    }
    .resolve()
    .unwrap();
    let enumeration = search.enumerate().unwrap();
    let todo: Vec<usize> = (0..enumeration.candidates.len()).collect();
    let outcomes = run_search(
        &search,
        &enumeration.candidates,
        &todo,
        &[],
        &gearphase::solve::Cancel::new(),
        &|_: &SetOutcome| {},
    )
    .unwrap();
    (search, enumeration, outcomes)
}

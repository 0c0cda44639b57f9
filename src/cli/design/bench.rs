//! A whole design search timed for `gearphase bench`.

use gearphase::design::objective::{DEFAULT_PHASE_TOLERANCE, Objective};
use gearphase::design::{Band, BandUnit, DesignSpec, SetOutcome, TOOL, run_search};

/// A design search timed for `gearphase bench`.
#[derive(Debug, serde::Serialize)]
pub struct DesignBench {
    pub task: String,
    pub sets: usize,
    pub wall_seconds: f64,
    pub cpu_seconds: Option<f64>,
    pub sets_per_second: f64,
    pub sets_per_cpu_second: Option<f64>,
}

/// Time a whole search (no output written): with `quick` the 13 sets of ratio 1.5 +- 0.5 %,
/// teeth 17-24, 5 band points x 8 phases; else the 118 sets of ratio 4 +- 1 %, teeth 17-40,
/// Omega 0.3-1.5 x 25, 24 phases (docs/design-explorer.md, "Cost and figures").
pub fn bench_search(quick: bool) -> anyhow::Result<DesignBench> {
    let (ratio, tol, teeth, axis, phases) = if quick {
        ("1.5", "0.005", [17, 24], "0.6:1.0:5", 8)
    } else {
        ("4", "0.01", [17, 40], "0.3:1.5:25", 24)
    };
    let params = gearphase::GearTrainParams::preset("ratio1")?;
    let search = DesignSpec {
        tool: TOOL.into(),
        ratio: ratio.into(),
        ratio_tol: tol.into(),
        teeth_min: teeth[0],
        teeth_max: teeth[1],
        stage_ratio: None,
        max_centre_distance_mm: None,
        gear_set: DesignSpec::gear_set_toml(&params)?,
        settings: gearphase::SolveSettings {
            steady: gearphase::solve::Steady::Auto,
            ..gearphase::SolveSettings::default()
        },
        band: Band {
            unit: BandUnit::Omega,
            axis: axis.into(),
        },
        phase_points: phases,
        objective: Objective::Max,
        stage: 1,
        phase_tol: DEFAULT_PHASE_TOLERANCE,
        initial_states: 4,
        top: 20,
        screen: false,
    }
    .resolve()?;
    let enumeration = search.enumerate()?;
    let todo: Vec<usize> = (0..enumeration.candidates.len()).collect();
    let cancel = gearphase::solve::Cancel::new();
    let (wall, cpu, run) = super::super::bench_cpu::timed_process(|| {
        run_search(
            &search,
            &enumeration.candidates,
            &todo,
            &[],
            &cancel,
            &|_: &SetOutcome| {},
        )
    });
    let sets = run?.len();
    Ok(DesignBench {
        task: format!(
            "design search, ratio {ratio} +- {tol}, teeth {}-{}, Omega {axis} x {phases} phases",
            teeth[0], teeth[1]
        ),
        sets,
        wall_seconds: wall,
        cpu_seconds: cpu,
        sets_per_second: sets as f64 / wall,
        sets_per_cpu_second: cpu.map(|c| sets as f64 / c),
    })
}

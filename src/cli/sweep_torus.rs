//! `gearphase sweep` on a train of three or more stages: the phase grid is a grid on the
//! fundamental domain of the phase torus (or a slice along one shaft's phase), every point
//! independent from the static equilibrium.

use serde::Serialize;

use gearphase::provenance::Provenance;
use gearphase::stage::{Pair, PerStage, gear_order};
use gearphase::sweep::{Axis, SweepPlan, TorusRow, torus_phase_sets, torus_sweep, write_torus_csv};
use gearphase::{GearTrainParams, Model, SolveSettings};

use super::grid::{check_budget, interrupt_flag, progress_bar};
use super::print_json;
use super::sweep::SweepArgs;

#[derive(Serialize)]
struct Output<'a> {
    gear_set: &'a str,
    #[serde(with = "gear_order")]
    teeth: PerStage<Pair<u32>>,
    /// Sides of the fundamental box, shaft by shaft [that stage's mesh cycles].
    fundamental_sides: Vec<f64>,
    group_order: u64,
    /// The shaft swept alone (1-based), or none for a grid over every shaft.
    #[serde(skip_serializing_if = "Option::is_none")]
    phase_axis: Option<usize>,
    engine: String,
    points: Vec<TorusPoint<'a>>,
    run: Provenance,
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct TorusPoint<'a> {
    #[serde(flatten)]
    row: &'a TorusRow,
    input_rpm: f64,
    mesh_hz: f64,
}

/// The phase axes `--phase` gives a train with `shafts` phases: one for all, or one per shaft;
/// with `--phase-axis i`, shaft `i`'s axis and single values for the others.
fn phase_axes(text: &str, shafts: usize, axis: Option<usize>) -> anyhow::Result<Vec<Axis>> {
    let items: Vec<&str> = text.split(',').collect();
    let parsed = items
        .iter()
        .map(|t| Axis::parse_phase(t))
        .collect::<gearphase::Result<Vec<Axis>>>()?;
    let single = |a: &Axis| matches!(a, Axis::Linear { points: 1, .. });
    let Some(i) = axis else {
        return Ok(match parsed.as_slice() {
            [one] => vec![*one; shafts],
            _ if parsed.len() == shafts => parsed,
            _ => anyhow::bail!(
                "invalid --phase: give one axis for every shaft or {shafts} (one per intermediate \
                 shaft, comma-separated, e.g. full:21,full:21), got {}",
                parsed.len()
            ),
        });
    };
    if !(1..=shafts).contains(&i) {
        anyhow::bail!("invalid --phase-axis {i}: the train has shafts 1 to {shafts}");
    }
    if parsed.len() != shafts
        || parsed
            .iter()
            .enumerate()
            .any(|(j, a)| j + 1 != i && !single(a))
    {
        anyhow::bail!(
            "invalid --phase with --phase-axis {i}: give {shafts} comma-separated items, shaft \
             {i}'s axis (full:N, START:END:N) and a single phase for every other shaft, e.g. {}",
            (1..=shafts)
                .map(|j| if j == i { "full:21" } else { "0" })
                .collect::<Vec<_>>()
                .join(",")
        );
    }
    Ok(parsed)
}

pub fn run(
    a: &SweepArgs,
    params: &GearTrainParams,
    model: &Model,
    settings: &SolveSettings,
) -> anyhow::Result<()> {
    if a.continuation.is_some() || a.initial_states.is_some() || a.resume {
        anyhow::bail!(
            "invalid options: a sweep of {} stages runs every point from the static equilibrium \
             (allowed: no --continuation, --initial-states or --resume yet for three or more \
             stages)",
            model.stages()
        );
    }
    let shafts = model.stages() - 1;
    let axes = phase_axes(&a.grid.phase, shafts, a.phase_axis)?;
    let sets = torus_phase_sets(&model.torus, &axes)?;
    // the Omega axis as for two stages; the phase axis of the plan only counts the sets
    let mut grid = a.grid.clone();
    grid.phase = "0".into();
    let mut plan: SweepPlan = grid.plan(model, gearphase::sweep::Mode::Independent)?;
    plan.phases = (0..sets.len()).map(|k| k as f64).collect();
    let budget = check_budget(&[(model, &plan)], settings, a.grid.force)?;
    super::print_warnings(&model.warnings);
    errln!(
        "sweep: {} steady states ({}), {} phase sets on the fundamental domain",
        budget.solves,
        budget.describe(),
        sets.len()
    );
    let cancel = interrupt_flag();
    let bar = progress_bar(plan.solves(), &format!("sweep {}", params.name));
    let progress = |_: &gearphase::sweep::GridCell, _: usize, _: usize| bar.inc(1);
    let rows = torus_sweep(model, &plan.omegas, &sets, settings, &cancel, &progress).map_err(
        |e| match e {
            gearphase::Error::Cancelled => anyhow::anyhow!("interrupted"),
            e => e.into(),
        },
    )?;
    bar.finish_and_clear();
    let units = gearphase::units::Units::of(model);
    let run = Provenance::new(params, settings);
    if let Some(csv) = &a.csv {
        gearphase::io::write_atomic(csv, |w| write_torus_csv(w, &rows, &units, &run))?;
        errln!("wrote {} rows to {}", rows.len(), csv.display());
    }
    if a.json {
        return print_json(&Output {
            gear_set: &params.name,
            teeth: model.teeth.clone(),
            fundamental_sides: model.torus.fundamental_sides(),
            group_order: model.torus.group_order(),
            phase_axis: a.phase_axis,
            engine: settings.engine.to_string(),
            points: rows
                .iter()
                .map(|row| TorusPoint {
                    row,
                    input_rpm: units.input_rpm(row.omega),
                    mesh_hz: units.mesh_hz(row.omega),
                })
                .collect(),
            run,
            warnings: model.warnings.iter().map(super::warning_text).collect(),
        });
    }
    if a.csv.is_none() {
        super::out::with_stdout(|w| write_torus_csv(w, &rows, &units, &run));
    }
    Ok(())
}

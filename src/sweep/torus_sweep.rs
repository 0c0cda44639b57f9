//! A sweep of a train of three or more stages: every Omega against phase sets on the phase
//! torus's fundamental domain (a grid, or a slice along one shaft's phase), each point started
//! from the static equilibrium (docs/commands.md, "sweep on n stages").

use serde::Serialize;

use super::grid::{GridCell, Progress, run_grid};
use super::range::Axis;
use super::torus::MAX_TORUS_NODES;
use crate::error::{Error, Result};
use crate::measure::{Impact, Verdict};
use crate::model::Model;
use crate::phase::MultiStagePhasing;
use crate::provenance::Provenance;
use crate::solve::{Cancel, OperatingPoint, Phases, SolveSettings};
use crate::stage::{Keyed, PerStage};
use crate::steady::SteadyPath;
use crate::units::Units;

/// The phase sets of one axis per intermediate shaft (their product, row-major with the last
/// shaft fastest): `full:N` on shaft `j` spans side `j` of the fundamental box
/// ([`MultiStagePhasing::fundamental_sides`]), so `full:N` on every shaft is the
/// [`super::TorusGrid`] of `N` points per side, each phase set once; a value or `START:END:N`
/// is taken as given (the torus is periodic, so any phase is some system).
pub fn torus_phase_sets(phasing: &MultiStagePhasing, axes: &[Axis]) -> Result<Vec<Vec<f64>>> {
    let sides = phasing.fundamental_sides();
    if axes.len() != sides.len() {
        return Err(Error::invalid(
            "phase",
            format!("{} axes", axes.len()),
            &format!(
                "need one axis for every intermediate shaft ({}), or one for all",
                sides.len()
            ),
        ));
    }
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.len()))
        .filter(|&n| n <= MAX_TORUS_NODES);
    if total.is_none() {
        return Err(Error::invalid(
            "phase",
            "the grid",
            &format!("at most {MAX_TORUS_NODES} phase sets in all (the product of the axes)"),
        ));
    }
    let values: Vec<Vec<f64>> = axes.iter().zip(&sides).map(|(a, &s)| a.values(s)).collect();
    let mut sets: Vec<Vec<f64>> = vec![Vec::new()];
    for axis in &values {
        sets = sets
            .iter()
            .flat_map(|head| {
                axis.iter().map(move |&v| {
                    let mut set = head.clone();
                    set.push(v);
                    set
                })
            })
            .collect();
    }
    Ok(sets)
}

/// One point of a torus sweep. JSON keys: `omega`, `phases` (the phase set, shafts in order),
/// `rms_mesh_dot` (every stage's RMS mesh velocity, stage order), `rms_u1_dot`, `rms_u3_dot`, ...
/// (the same by stage), `impact`, `periodic`, `steady`, `verdict`, `period_mesh_cycles`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TorusRow {
    pub omega: f64,
    pub phases: Vec<f64>,
    pub rms_mesh_dot: PerStage<f64>,
    #[serde(flatten, serialize_with = "rms_keys")]
    pub rms: PerStage<f64>,
    pub impact: PerStage<Impact>,
    pub periodic: bool,
    pub steady: SteadyPath,
    pub verdict: Verdict,
    pub period_mesh_cycles: Option<u32>,
}

fn rms_keys<S: serde::Serializer>(
    rms: &PerStage<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    Keyed::new(rms, |stage| stage.mesh_key("rms_", "_dot")).serialize(s)
}

/// Every Omega against every phase set, independent points from the usual start, in parallel;
/// rows Omega-major in the order of `phase_sets`.
pub fn torus_sweep(
    model: &Model,
    omegas: &[f64],
    phase_sets: &[Vec<f64>],
    settings: &SolveSettings,
    cancel: &Cancel,
    progress: &dyn Progress,
) -> Result<Vec<TorusRow>> {
    let mut ops = Vec::with_capacity(omegas.len() * phase_sets.len());
    for &omega in omegas {
        for set in phase_sets {
            ops.push(OperatingPoint::with_phases(omega, Phases::from_slice(set)?));
        }
    }
    let cells = run_grid(model, &ops, settings, cancel, progress)?;
    Ok(cells
        .iter()
        .map(|c: &GridCell| TorusRow {
            omega: omegas[c.index / phase_sets.len()],
            phases: phase_sets[c.index % phase_sets.len()].clone(),
            rms_mesh_dot: c.rms.clone(),
            rms: c.rms.clone(),
            impact: c.impact.clone(),
            periodic: c.periodic,
            steady: c.steady,
            verdict: c.verdict,
            period_mesh_cycles: c.period_mesh_cycles,
        })
        .collect())
}

/// The rows as a result CSV: the run record in `#` lines, then `omega_nd`, `phi_2_cycles`..
/// `phi_n_cycles` (each in its stage's mesh cycles), `rms_u1_dot_nd`, `rms_u3_dot_nd`, ... (one
/// column per stage, named by its mesh coordinate), `periodic`, `steady`, `verdict`,
/// `period_mesh_cycles` (empty when not periodic), `input_rpm`, `mesh_hz`.
pub fn write_torus_csv(
    w: &mut dyn std::io::Write,
    rows: &[TorusRow],
    units: &Units,
    run: &Provenance,
) -> std::io::Result<()> {
    run.write_csv_comment(w)?;
    let Some(first) = rows.first() else {
        return Ok(());
    };
    let mut head = vec!["omega_nd".to_string()];
    head.extend((0..first.phases.len()).map(|j| format!("phi_{}_cycles", j + 2)));
    head.extend(first.rms.stages().map(|s| s.mesh_key("rms_", "_dot_nd")));
    head.extend(
        [
            "periodic",
            "steady",
            "verdict",
            "period_mesh_cycles",
            "input_rpm",
            "mesh_hz",
        ]
        .map(String::from),
    );
    writeln!(w, "{}", head.join(","))?;
    for r in rows {
        let mut f: Vec<String> = vec![r.omega.to_string()];
        f.extend(r.phases.iter().map(f64::to_string));
        f.extend(r.rms.iter().map(f64::to_string));
        f.push(r.periodic.to_string());
        f.push(r.steady.to_string());
        f.push(r.verdict.to_string());
        f.push(
            r.period_mesh_cycles
                .map_or(String::new(), |p| p.to_string()),
        );
        f.push(units.input_rpm(r.omega).to_string());
        f.push(units.mesh_hz(r.omega).to_string());
        writeln!(w, "{}", f.join(","))?;
    }
    Ok(())
}

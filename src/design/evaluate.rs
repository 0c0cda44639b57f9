//! One tooth set over the band: the RMS at every (Omega, phi) of the band x phase grid through the
//! grid runner, the best assembly phase for the band, the objective there and at the worst phase,
//! what survives an assembly error, and whether the best phase reaches other responses from
//! other starts.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::objective::{
    BandOptimum, BandTable, Objective, PhaseTolerance, band_optimum, objective_by_phase,
    worst_within,
};
use crate::error::{Error, Result};
use crate::measure::{SteadyState, Verdict};
use crate::model::Model;
use crate::solve::{Cancel, OperatingPoint, SolveSettings};
use crate::stage::Stage;
use crate::steady::steady_state;
use crate::sweep::{Distinctness, GridCell, distinct_states, run_grid, spread_initial_states};

/// How every set of a search is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalRules {
    pub objective: Objective,
    /// The stage whose response is judged: stage I's `u1'` (the paper's) or stage II's `u3'`.
    pub stage: Stage,
    /// Phases over the complete phasing range `[0, g/z2)`.
    pub phase_points: usize,
    pub phase_tolerance: PhaseTolerance,
    /// Starts tried at the best phase for coexisting responses (1: not assessed).
    pub initial_states: usize,
    pub settings: SolveSettings,
}

/// Whether the objective at the best phase depends on which response is reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Coexisting {
    /// No other start was tried (`--initial-states 1`): nothing is known either way.
    NotAssessed,
    /// `starts` spread starts at every band point of the best phase all reached one response
    /// per point: none found, which does not prove there is none.
    NotFound { starts: usize },
    /// At `omegas` band points of the best phase the starts reached several distinct responses;
    /// `objective` is the band objective over the worst of them at each point.
    Found {
        starts: usize,
        omegas: usize,
        objective: f64,
    },
    /// A start at band point `omega` of the best phase diverged (the library's "unbounded for
    /// these parameters"): the worse response is unbounded and the set ranks last.
    Unbounded { starts: usize, omega: f64 },
}

/// The max and min over phi and the value at the best phase of both responses at one band point
/// (from the static equilibrium), and the judged response's worst over the responses the spread
/// starts reached at the best phase (the value at the best phase when not assessed or unbounded).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandPoint {
    pub max: [f64; 2],
    pub min: [f64; 2],
    pub at_best: [f64; 2],
    pub worse_at_best: f64,
}

/// What one set does over the band (dimensionless RMS; `wn` gives the physical scales).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetEvaluation {
    /// The band in Omega for this set.
    pub omegas: Vec<f64>,
    /// Its reference frequency `wn` [rad/s] (Omega to rpm and Hz, RMS to m/s).
    pub wn: f64,
    /// The band objective of the judged response at each grid phase `i (g/z2) / n`.
    pub objective_by_phase: Vec<f64>,
    /// Best and worst grid phase (responses from the static equilibrium, as `sweep` finds them).
    pub optimum: BandOptimum,
    pub coexisting: Coexisting,
    /// The assembly error in stage-II mesh cycles, and the worst objective within it (from the
    /// static equilibrium, the RMS linear in phi between grid phases).
    pub tolerance_cycles: f64,
    pub objective_within_tolerance: f64,
    pub band: Vec<BandPoint>,
    /// Grid points whose verdict is not settled / not periodic, over the grid and at the best phase.
    pub not_settled: usize,
    pub not_periodic: usize,
    pub not_settled_at_best: usize,
    pub not_periodic_at_best: usize,
}

impl SetEvaluation {
    /// The objective at the best phase that the ranking uses: over the worse response where
    /// several coexist (infinite when one is unbounded), else the grid's.
    pub fn objective(&self) -> f64 {
        match self.coexisting {
            Coexisting::Found { objective, .. } => objective.max(self.optimum.best_value),
            Coexisting::Unbounded { .. } => f64::INFINITY,
            _ => self.optimum.best_value,
        }
    }

    /// What the phase is worth, like for like (every phase's responses from the static
    /// equilibrium, as the grid has them): `(worst - best) / worst`.
    pub fn reduction(&self) -> f64 {
        self.optimum.reduction()
    }

    /// The share of the worst phase's objective an assembly within the tolerance keeps for
    /// sure (responses from the static equilibrium).
    pub fn reduction_within_tolerance(&self) -> f64 {
        super::objective::reduction(self.optimum.worst_value, self.objective_within_tolerance)
    }
}

/// The grid points of a band x phase grid, band-major.
pub fn grid_points(omegas: &[f64], phases: &[f64]) -> Vec<OperatingPoint> {
    omegas
        .iter()
        .flat_map(|&w| phases.iter().map(move |&p| OperatingPoint::new(w, p)))
        .collect()
}

/// Evaluate `model` over `omegas` (its band in Omega) with `rules`: every grid point on the grid
/// runner (stopping with [`crate::Error::Cancelled`] once `cancel` is set), then the best phase's
/// band from spread starts.
pub fn evaluate(
    model: &Model,
    omegas: &[f64],
    rules: &EvalRules,
    cancel: &Cancel,
) -> Result<SetEvaluation> {
    let phases = model.phasing.grid(rules.phase_points);
    let cells = run_grid(
        model,
        &grid_points(omegas, &phases),
        &rules.settings,
        cancel,
        &|_: &GridCell, _: usize, _: usize| {},
    )?;
    evaluate_cells(model, omegas, rules, &cells, cancel)
}

/// [`evaluate`] from the grid's finished cells (band-major, every point).
pub fn evaluate_cells(
    model: &Model,
    omegas: &[f64],
    rules: &EvalRules,
    cells: &[GridCell],
    cancel: &Cancel,
) -> Result<SetEvaluation> {
    let np = rules.phase_points;
    let rms: [Vec<f64>; 2] = [0, 1].map(|j| cells.iter().map(|c| c.rms[j]).collect());
    let table = |j: usize| BandTable {
        values: &rms[j],
        phases: np,
    };
    let judged = table(rules.stage.index());
    let by_phase = objective_by_phase(rules.objective, judged);
    let optimum = band_optimum(&by_phase);
    let range = model.phasing.phase_range();
    let best_phase = model.phasing.grid(np)[optimum.best];
    let (coexisting, worse) = coexisting_at(
        model,
        omegas,
        best_phase,
        judged,
        optimum.best,
        rules,
        cancel,
    )?;
    let tolerance_cycles = rules.phase_tolerance.cycles(&model.phasing);
    let within = worst_within(rules.objective, judged, range, best_phase, tolerance_cycles);
    let band = (0..omegas.len())
        .map(|io| {
            let row = |j: usize| &rms[j][io * np..(io + 1) * np];
            let fold =
                |j: usize, f: fn(f64, f64) -> f64, init| row(j).iter().copied().fold(init, f);
            BandPoint {
                max: [0, 1].map(|j| fold(j, f64::max, f64::NEG_INFINITY)),
                min: [0, 1].map(|j| fold(j, f64::min, f64::INFINITY)),
                at_best: [0, 1].map(|j| row(j)[optimum.best]),
                worse_at_best: worse
                    .as_ref()
                    .map_or(row(rules.stage.index())[optimum.best], |w| w[io]),
            }
        })
        .collect();
    let count = |v: Verdict, best_only: bool| {
        cells
            .iter()
            .enumerate()
            .filter(|(i, c)| c.verdict == v && (!best_only || i % np == optimum.best))
            .count()
    };
    Ok(SetEvaluation {
        omegas: omegas.to_vec(),
        wn: model.wn,
        objective_by_phase: by_phase,
        optimum,
        coexisting,
        tolerance_cycles,
        objective_within_tolerance: within,
        band,
        not_settled: count(Verdict::NotSettled, false),
        not_periodic: count(Verdict::NotPeriodic, false),
        not_settled_at_best: count(Verdict::NotSettled, true),
        not_periodic_at_best: count(Verdict::NotPeriodic, true),
    })
}

/// Several starts at every band point of the best phase, spread as the sweep's multi-start
/// spreads them (the first being the grid's own start), each to its steady state, grouped into
/// distinct responses: the objective over the worst response at each point when some point
/// reaches more than one; unbounded when a start diverges. With it, the judged response's worst
/// over the responses at each point.
fn coexisting_at(
    model: &Model,
    omegas: &[f64],
    phase: f64,
    judged: BandTable,
    best: usize,
    rules: &EvalRules,
    cancel: &Cancel,
) -> Result<(Coexisting, Option<Vec<f64>>)> {
    let starts = rules.initial_states;
    if starts <= 1 {
        return Ok((Coexisting::NotAssessed, None));
    }
    let base = rules
        .settings
        .initial
        .unwrap_or_else(|| model.static_state());
    let runs: Vec<(usize, [f64; 6])> = omegas
        .iter()
        .enumerate()
        .flat_map(|(io, &w)| {
            spread_initial_states(model, base.fixed::<6>(), w, starts)
                .into_iter()
                .map(move |y0| (io, y0))
        })
        .collect();
    let states: Vec<Result<SteadyState>> = runs
        .par_iter()
        .map(|&(io, y0)| {
            if cancel.is_cancelled() {
                return Err(Error::Cancelled);
            }
            let settings = SolveSettings {
                initial: Some(y0.into()),
                ..rules.settings.clone()
            };
            let op = OperatingPoint::new(omegas[io], phase);
            cancel
                .watch(|| steady_state(model, op, &settings))
                .map(|o| o.state)
        })
        .collect();
    let mut per_point: Vec<Vec<SteadyState>> = vec![Vec::new(); omegas.len()];
    for (&(io, _), s) in runs.iter().zip(states) {
        match s {
            Ok(s) => per_point[io].push(s),
            Err(Error::Diverged { .. }) => {
                let unbounded = Coexisting::Unbounded {
                    starts,
                    omega: omegas[io],
                };
                return Ok((unbounded, None));
            }
            Err(e) => return Err(e),
        }
    }
    let mut worst: Vec<f64> = (0..omegas.len()).map(|io| judged.at(io, best)).collect();
    let mut several = 0;
    for (io, states) in per_point.iter().enumerate() {
        let distinct = distinct_states(states, &Distinctness::default());
        several += usize::from(distinct.len() > 1);
        for (first, _) in distinct {
            worst[io] = worst[io].max(states[first].rms[rules.stage]);
        }
    }
    let found = if several == 0 {
        Coexisting::NotFound { starts }
    } else {
        Coexisting::Found {
            starts,
            omegas: several,
            objective: rules.objective.of(&worst),
        }
    };
    Ok((found, Some(worst)))
}

/// A set evaluated, or left out because it cannot enter the top of the ranking.
#[derive(Debug, Clone, PartialEq)]
pub enum Screening {
    Evaluated(SetEvaluation),
    /// After `rows` band points the objective's lower bound already exceeds the threshold.
    Screened {
        lower_bound: f64,
        rows: usize,
    },
}

/// The first band point of [`screening_order`], evaluated at every phase: where screening
/// starts.
#[derive(Debug, Clone)]
pub struct FirstRow {
    pub band_point: usize,
    pub cells: Vec<GridCell>,
}

impl FirstRow {
    /// Evaluate the first band point of `model`'s screening order.
    pub fn of(
        model: &Model,
        omegas: &[f64],
        rules: &EvalRules,
        cancel: &Cancel,
    ) -> Result<FirstRow> {
        let band_point = screening_order(model, omegas)[0];
        let cells = band_row(model, omegas, band_point, rules, cancel)?;
        Ok(FirstRow { band_point, cells })
    }

    /// The lower bound of the set's objective from this row alone (dimensionless).
    pub fn lower_bound(&self, rules: &EvalRules, band_points: usize) -> f64 {
        self.cells
            .iter()
            .map(|c| {
                rules
                    .objective
                    .lower_bound(&[c.rms[rules.stage]], band_points)
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// Every phase at band point `io`, on the grid runner.
fn band_row(
    model: &Model,
    omegas: &[f64],
    io: usize,
    rules: &EvalRules,
    cancel: &Cancel,
) -> Result<Vec<GridCell>> {
    let phases = model.phasing.grid(rules.phase_points);
    run_grid(
        model,
        &grid_points(&omegas[io..=io], &phases),
        &rules.settings,
        cancel,
        &|_: &GridCell, _: usize, _: usize| {},
    )
}

/// [`evaluate`] one band point at a time, nearest a predicted resonance first
/// ([`screening_order`]; `first`, when given, is that first point already evaluated), stopping
/// as soon as the lower bound of the best phase's objective ([`Objective::lower_bound`] at
/// every phase, the least of them), in the ranking's units (`ranked`, increasing), exceeds
/// `threshold`. A set left out has an objective above the threshold whatever the rest of its
/// grid holds (the worse response where several coexist only raises it).
pub fn evaluate_screened(
    model: &Model,
    omegas: &[f64],
    rules: &EvalRules,
    ranked: &dyn Fn(f64) -> f64,
    threshold: f64,
    first: Option<FirstRow>,
    cancel: &Cancel,
) -> Result<Screening> {
    let np = rules.phase_points;
    let mut rows: Vec<Option<Vec<GridCell>>> = vec![None; omegas.len()];
    let mut first = first;
    for (k, io) in screening_order(model, omegas).into_iter().enumerate() {
        let cells = match first.take() {
            Some(f) if f.band_point == io => f.cells,
            _ => band_row(model, omegas, io, rules, cancel)?,
        };
        rows[io] = Some(cells);
        let known = |ip: usize| -> Vec<f64> {
            rows.iter()
                .flatten()
                .map(|row| row[ip].rms[rules.stage])
                .collect()
        };
        let bound = (0..np)
            .map(|ip| rules.objective.lower_bound(&known(ip), omegas.len()))
            .fold(f64::INFINITY, f64::min);
        if ranked(bound) > threshold {
            return Ok(Screening::Screened {
                lower_bound: bound,
                rows: k + 1,
            });
        }
    }
    let cells: Vec<GridCell> = rows.into_iter().flatten().flatten().collect();
    evaluate_cells(model, omegas, rules, &cells, cancel).map(Screening::Evaluated)
}

/// The band points by their distance (in Omega) to the nearest linear resonance prediction
/// ([`crate::model::LinearModes`]), nearest first, ties in band order: where the RMS peaks, so
/// the lower bound rises fastest.
pub fn screening_order(model: &Model, omegas: &[f64]) -> Vec<usize> {
    let peaks: Vec<f64> = model
        .linear_modes()
        .resonances
        .iter()
        .map(|r| r.omega)
        .collect();
    let distance = |w: f64| {
        peaks
            .iter()
            .map(|p| (p - w).abs())
            .fold(f64::INFINITY, f64::min)
    };
    let mut order: Vec<usize> = (0..omegas.len()).collect();
    order.sort_by(|&a, &b| {
        distance(omegas[a])
            .total_cmp(&distance(omegas[b]))
            .then(a.cmp(&b))
    });
    order
}

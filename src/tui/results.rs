//! What the workers sent for the current study, with the views derived from it when it
//! arrives (scales, ridges, the orbit at this Omega), never when it is drawn.
//!
//! Each worker's input has a generation counter; a change of the study bumps it and clears
//! the old results, and a message of another generation is dropped, so results for old
//! parameters are never shown as current.

use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::measure::{Verdict, find_optimal_phases};
use crate::orbit::continuation::Branch;
use crate::sweep::{GridCell, PhaseMap, PhaseSweep};

use super::panes::phasing::PhasingWaves;
use super::response::{Response, response};
use super::stage::{STAGES, sweep_curves};
use super::worker::point::Settled;
use super::worker::sim::LiveFrame;
use super::worker::stiffness::{StiffnessKey, StiffnessSamples};

/// Points of the phase sweep's passes: a quick coarse curve, then the full one.
pub const SWEEP_PASSES: [usize; 2] = [12, 48];
/// Optimal-phase depth tolerance, fraction of the mean RMS: the library's default.
pub const SWEEP_TOLERANCE: f64 = crate::sweep::DEFAULT_TOLERANCE_FRACTION;

/// Generation counters of the workers' inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Generations {
    pub sim: u64,
    pub point: u64,
    pub sweep: u64,
    pub map: u64,
    pub branch: u64,
    pub torus: u64,
}

/// The library's steady state at the operating point, as the status bar shows it.
#[derive(Debug, Clone, Default)]
pub enum PointView {
    /// Not known yet: the verdict reads `settling...`.
    #[default]
    Settling,
    Settled(Arc<Settled>),
    Failed(String),
}

/// The phase sweep at the current Omega as it fills in.
#[derive(Debug, Clone, Default)]
pub struct SweepView {
    /// Cells of the pass in progress.
    pub partial: Vec<GridCell>,
    /// Pass in progress and its points.
    pub pass: usize,
    pub points: usize,
    /// The last finished pass.
    pub result: Option<Arc<PhaseSweep>>,
    pub complete: bool,
    pub error: Option<String>,
    /// Each stage's drawing scale over every point so far (see [`own_range`]).
    pub scales: Vec<[f64; 2]>,
    /// When the sweep was asked for, and how long it took to complete.
    pub started: Option<Instant>,
    pub took: Option<Duration>,
}

impl SweepView {
    /// The scales of the curves drawn: each stage's own range over the finished curve and the
    /// pass running, at least the optimal-phase tolerance tall, so a curve the phase does not
    /// change stays flat instead of blowing its numerical noise up to the pane's height.
    fn rescale(&mut self) {
        self.scales = (0..STAGES)
            .map(|j| {
                let mut values: Vec<f64> = self.partial.iter().map(|c| c.rms[j]).collect();
                if let Some(r) = &self.result {
                    values.extend_from_slice(sweep_curves(r)[j].rms);
                }
                let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
                own_range(values.into_iter(), SWEEP_TOLERANCE * mean.abs())
            })
            .collect();
    }

    pub fn add_cell(&mut self, pass: usize, points: usize, cell: GridCell) {
        if pass != self.pass || points != self.points {
            self.pass = pass;
            self.points = points;
            self.partial.clear();
        }
        self.partial.push(cell);
        self.rescale();
    }

    pub fn finish_pass(&mut self, pass: usize, last: bool, sweep: Arc<PhaseSweep>) {
        self.result = Some(sweep);
        self.partial.clear();
        self.pass = pass + 1;
        self.complete = last;
        if last {
            self.took = self.started.map(|t| t.elapsed());
        }
        self.rescale();
    }
}

/// The phase map of three or four stages at the current Omega (the library's
/// `sweep::phase_map`) as it is computed.
#[derive(Debug, Clone, Default)]
pub struct TorusView {
    pub map: Option<Arc<PhaseMap>>,
    /// Grid nodes solved and their number, while it runs.
    pub done: usize,
    pub total: usize,
    pub error: Option<String>,
    /// When it was asked for, and how long it took.
    pub started: Option<Instant>,
    pub took: Option<Duration>,
}

impl TorusView {
    /// Whether the map is done (or refused).
    pub fn complete(&self) -> bool {
        self.map.is_some() || self.error.is_some()
    }
}

/// Smallest and largest finite value, widened about its middle to at least `min_span`;
/// `[0, 1]` when there is none.
pub fn own_range(values: impl Iterator<Item = f64>, min_span: f64) -> [f64; 2] {
    let Some([lo, hi]) = super::panes::finite_bounds(values) else {
        return [0.0, 1.0];
    };
    let grow = 0.5 * (min_span - (hi - lo)).max(0.0);
    [lo - grow, hi + grow]
}

/// One stage's layer of the map.
#[derive(Debug, Clone, Default)]
pub struct MapLayer {
    /// Cells at an optimal phase of the stage's RMS in their Omega column (the library's rule,
    /// known once the column is complete): the optimal-phase ridge.
    pub ridge: Vec<bool>,
    /// Smallest and largest RMS of the cells so far (the colour scale).
    pub range: Option<[f64; 2]>,
}

/// The (Omega, phi) map as it fills in.
#[derive(Debug, Clone, Default)]
pub struct MapView {
    pub omegas: Vec<f64>,
    pub phases: Vec<f64>,
    /// The phasing range the phases cover.
    pub phase_range: f64,
    /// RMS of each stage's quantity per cell, Omega-major.
    pub cells: Vec<Option<[f64; STAGES]>>,
    /// Per stage: the ridge and the colour scale.
    pub layers: Vec<MapLayer>,
    /// Cells whose steady-state verdict (the library's, docs/verdict.md) is not `periodic`:
    /// not settled or not periodic, so their RMS is a window average.
    pub unsteady: Vec<bool>,
    /// Cells where two or more responses coexist (the map worker's analysis, once the map is
    /// complete; empty before).
    pub coexisting: Vec<bool>,
    pub done: usize,
    pub started: bool,
    pub complete: bool,
    pub error: Option<String>,
}

impl MapView {
    /// An empty map over `omegas` x `phases` (a grid of the phasing range `phase_range`).
    pub fn new(omegas: Vec<f64>, phases: Vec<f64>, phase_range: f64) -> Self {
        let n = omegas.len() * phases.len();
        MapView {
            omegas,
            phases,
            phase_range,
            cells: vec![None; n],
            layers: vec![
                MapLayer {
                    ridge: vec![false; n],
                    range: None,
                };
                STAGES
            ],
            unsteady: vec![false; n],
            ..MapView::default()
        }
    }

    /// Store a finished cell (once); when its Omega column is complete, mark the column's
    /// optimal phases of every stage on its ridge.
    pub fn insert(&mut self, cell: &GridCell) {
        let index = cell.index;
        match self.cells.get_mut(index) {
            Some(slot @ None) => *slot = Some(std::array::from_fn(|j| cell.rms[j])),
            _ => return,
        }
        self.unsteady[index] = cell.verdict != Verdict::Periodic;
        self.done += 1;
        let np = self.phases.len();
        let first = index / np * np;
        for (j, layer) in self.layers.iter_mut().enumerate() {
            let v = cell.rms[j];
            let [lo, hi] = layer.range.unwrap_or([v; 2]);
            layer.range = Some([lo.min(v), hi.max(v)]);
            let column: Option<Vec<f64>> = self.cells[first..first + np]
                .iter()
                .map(|c| c.map(|c| c[j]))
                .collect();
            if let Some(column) = column {
                let verdict = find_optimal_phases(&column, self.phase_range, SWEEP_TOLERANCE);
                for o in verdict.optimal {
                    layer.ridge[first + o.index] = true;
                }
            }
        }
    }
}

/// The branch of periodic orbits over Omega at the current phase, as its parts arrive.
#[derive(Debug, Clone, Default)]
pub struct BranchView {
    /// Omega from `range[0]` (the marched start) to `range[1]`, at phase `phase`.
    pub range: [f64; 2],
    pub phase: f64,
    /// The main branch first, then the period-2 branches switched to.
    pub branches: Vec<Arc<Branch>>,
    pub started: bool,
    pub complete: bool,
    pub error: Option<String>,
    /// The orbit at the current Omega (once every branch has arrived).
    pub response: Response,
    /// The plot's RMS range (see [`BranchView::rescale`]).
    pub rms_bounds: [f64; 2],
}

impl BranchView {
    /// The plot's RMS range: that of the branches, but no higher than twice the map's largest
    /// marched RMS `map_high` when the map has any (a branch climbing towards an instability
    /// would flatten the rest). Worked out when a branch or a map cell arrives.
    pub fn rescale(&mut self, map_high: Option<f64>) {
        let cap = match map_high {
            Some(hi) if hi > 0.0 => 2.0 * hi,
            _ => f64::INFINITY,
        };
        let rms = self
            .branches
            .iter()
            .flat_map(|b| b.points.iter().map(|p| p.rms[0]));
        let [lo, hi] = super::panes::padded_range(rms.map(|v| v.min(cap)));
        self.rms_bounds = [lo.max(0.0), hi];
    }

    /// The orbit at `omega` read off the branches, `rms` (the settled RMS of stage I, if
    /// known) picking among several stable ones. Nothing is said until every branch has
    /// arrived: a switched branch arriving later may hold the stable orbit.
    pub fn locate(&mut self, omega: f64, rms: Option<f64>) {
        self.response = if self.error.is_some() {
            Response::NotFound
        } else if !self.complete {
            Response::Computing
        } else {
            response(&self.branches, omega, rms, true)
        };
    }
}

/// A running export or snapshot, for the notice.
#[derive(Debug, Clone, Copy)]
pub struct Exporting {
    pub started: Instant,
}

#[derive(Debug, Clone, Default)]
pub struct Results {
    pub generation: Generations,
    pub live: Option<LiveFrame>,
    pub point: PointView,
    pub sweep: SweepView,
    /// The phase map that takes the sweep's place for three or four stages.
    pub torus: TorusView,
    pub map: MapView,
    pub branch: BranchView,
    /// The phasing diagram's waves over its window at the current phase.
    pub phasing: Option<Arc<PhasingWaves>>,
    /// The stiffness view's samples, and the key last asked of the stiffness worker.
    pub stiffness: Option<Arc<StiffnessSamples>>,
    pub stiffness_asked: Option<StiffnessKey>,
    pub exporting: Option<Exporting>,
    pub snapshotting: Option<Exporting>,
}

impl Results {
    /// The branch view's scale again (after a branch or a map cell arrived).
    pub fn rescale_branch(&mut self) {
        let map_high = self.map.layers.first().and_then(|l| l.range).map(|r| r[1]);
        self.branch.rescale(map_high);
    }

    /// The settled RMS of stage I at the operating point, once known.
    pub fn settled_rms(&self) -> Option<f64> {
        match &self.point {
            PointView::Settled(s) => Some(*s.outcome.state.rms.first()),
            _ => None,
        }
    }
}

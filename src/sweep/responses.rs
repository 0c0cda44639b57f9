//! Coexisting responses over phase (docs/model.md section 7.2): every steady state a phase sweep
//! finds is continued one grid step each way in phi (the next phase started from its final
//! state) until no new state appears; two neighbouring states are one response when the
//! continuation from each reaches the other. A step that continuation crosses from one side
//! only, or from neither, is a jump between responses.

use rayon::prelude::*;
use serde::Serialize;

use super::multistart::same_steady_state;
use super::plan::Distinctness;
use crate::error::Result;
use crate::measure::objective::{BandTable, Objective, reduction, worst_within};
use crate::measure::{OptimalPhase, PhaseWorth, SteadyState, optimal_with_tolerance};
use crate::solve::{Batch, Cancel, OperatingPoint, SolveSettings};
use crate::stage::{Keyed, PerStage};

/// At most this many distinct states per grid phase are continued: a bound on the work where a
/// sweep finds ever more states (each costs two solves).
pub const MAX_STATES_PER_PHASE: usize = 4;

/// One response: a steady state continued in phi over the grid phases where it exists.
/// Serialized with one key per stage for each per-stage list (`rms_u1_dot`, `rms_u3_dot`,
/// `worth_u1`, ..., `optimal_u1`, ...), the keys of [`Stage::mesh_key`].
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Grid phases of the response in order along its arc (rising, wrapping past the range's
    /// end back to 0), its first and last phase, and whether it covers every grid phase.
    pub phase: Vec<f64>,
    pub phi_from: f64,
    pub phi_to: f64,
    pub full_range: bool,
    /// Grid indices of `phase`.
    pub index: Vec<usize>,
    /// Each stage's RMS mesh velocity at the response's phases.
    pub rms_mesh_dot: PerStage<Vec<f64>>,
    /// What the phase is worth on this response alone (grid values), per stage.
    pub worth: PerStage<PhaseWorth>,
    /// Optimal phases on this response (the rule of docs/model.md section 7, refined only
    /// within the response), per stage.
    pub optimal: PerStage<Vec<OptimalPhase>>,
}

impl Serialize for Response {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Out<'a> {
            phase: &'a [f64],
            phi_from: f64,
            phi_to: f64,
            full_range: bool,
            #[serde(flatten)]
            rms: Keyed<'a, Vec<f64>>,
            #[serde(flatten)]
            worth: Keyed<'a, PhaseWorth>,
            #[serde(flatten)]
            optimal: Keyed<'a, Vec<OptimalPhase>>,
        }
        Out {
            phase: &self.phase,
            phi_from: self.phi_from,
            phi_to: self.phi_to,
            full_range: self.full_range,
            rms: Keyed::new(&self.rms_mesh_dot, |st| st.mesh_key("rms_", "_dot")),
            worth: Keyed::new(&self.worth, |st| st.mesh_key("worth_", "")),
            optimal: Keyed::new(&self.optimal, |st| st.mesh_key("optimal_", "")),
        }
        .serialize(s)
    }
}

/// An optimal phase under an assembly error of `+- half_width` (docs/model.md section 7.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RobustOptimum {
    pub phase: f64,
    pub rms: f64,
    /// The assembly error [stage-II mesh cycles].
    pub half_width: f64,
    /// The largest RMS within `phase +- half_width`, linear between grid phases, on this
    /// response; where the window passes the response's end, the sweep's own samples there.
    pub worst_rms: f64,
    /// `100 (max - worst_rms) / max` [%], `max` the response's largest RMS: the share of the
    /// worst phase's RMS that an assembly within the error still removes (negative when the
    /// window reaches higher than the response's own worst).
    pub surviving_reduction_percent: f64,
    /// Whether the window reaches past the response's end (onto another response).
    pub leaves_response: bool,
}

impl Response {
    /// What the phase is worth on this response for `stage` (0-based position).
    pub fn worth(&self, stage: usize) -> &PhaseWorth {
        &self.worth[stage]
    }

    /// Each optimal phase of `stage` (0-based position) under an assembly error of
    /// `+- half_width`; `samples` is the sweep's curve of that stage (the values taken where the
    /// window leaves the response) and `range` the phasing range.
    pub fn robust(
        &self,
        stage: usize,
        samples: &[f64],
        half_width: f64,
        range: f64,
    ) -> Vec<RobustOptimum> {
        let n = samples.len();
        let (own, optimal, worth) = (
            &self.rms_mesh_dot[stage],
            &self.optimal[stage],
            &self.worth[stage],
        );
        let mut values = samples.to_vec();
        let mut present = vec![false; n];
        for (k, &i) in self.index.iter().enumerate() {
            values[i] = own[k];
            present[i] = true;
        }
        let table = BandTable {
            values: &values,
            phases: n,
        };
        let step = range / n as f64;
        optimal
            .iter()
            .map(|o| {
                let worst = worst_within(Objective::Max, table, range, o.phase, half_width);
                // grid phases whose values the window's linear pieces use
                let (lo, hi) = (
                    ((o.phase - half_width) / step).floor() as i64,
                    ((o.phase + half_width) / step).ceil() as i64,
                );
                let leaves = (lo..=hi).any(|k| !present[k.rem_euclid(n as i64) as usize]);
                RobustOptimum {
                    phase: o.phase,
                    rms: o.rms,
                    half_width,
                    worst_rms: worst,
                    surviving_reduction_percent: 100.0 * reduction(worth.rms_max, worst),
                    leaves_response: leaves,
                }
            })
            .collect()
    }
}

/// The responses of a phase sweep and how its samples sit on them (the default: none found).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Responses {
    /// True when two or more responses exist at some grid phase.
    pub coexisting: bool,
    pub responses: Vec<Response>,
    /// Closed intervals `[a, b]` of grid phases (along the rising circle) where two or more
    /// responses exist.
    pub coexisting_between: Vec<[f64; 2]>,
    /// Which response each sample of the sweep (the independent start) lies on.
    pub sample_response: Vec<usize>,
    /// `joined[i]`: samples `i` and `i + 1` (mod n) lie on one response.
    pub joined: Vec<bool>,
    /// True when some phase had more than [`MAX_STATES_PER_PHASE`] states and the search
    /// stopped continuing new ones.
    pub capped: bool,
    /// Steady-state solves the continuation took (besides the sweep's own).
    pub continuation_solves: usize,
    /// Which response each seed (a state another start reached, [`find_responses_seeded`])
    /// lies on, in the seeds' order (`None` past [`MAX_STATES_PER_PHASE`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub seed_response: Vec<Option<usize>>,
}

struct Graph {
    n: usize,
    states: Vec<SteadyState>,
    at: Vec<usize>,
    by_phase: Vec<Vec<usize>>,
    /// `step[node][0]`: the state reached from `node` one phase up, `[1]` one phase down.
    step: Vec<[Option<usize>; 2]>,
    capped: bool,
}

impl Graph {
    /// The node of `state` at grid phase `i`: an existing one it equals, or a new one (`None`
    /// when the phase already holds [`MAX_STATES_PER_PHASE`] states).
    fn insert(&mut self, i: usize, state: SteadyState, tol: &Distinctness) -> Option<usize> {
        if let Some(&k) = self.by_phase[i]
            .iter()
            .find(|&&k| same_steady_state(&self.states[k], &state, tol))
        {
            return Some(k);
        }
        if self.by_phase[i].len() >= MAX_STATES_PER_PHASE {
            self.capped = true;
            return None;
        }
        let k = self.states.len();
        self.states.push(state);
        self.at.push(i);
        self.by_phase[i].push(k);
        self.step.push([None, None]);
        Some(k)
    }

    fn neighbour(&self, i: usize, dir: usize) -> usize {
        if dir == 0 {
            (i + 1) % self.n
        } else {
            (i + self.n - 1) % self.n
        }
    }

    /// Nodes `a`, `b` at neighbouring phases are one response: each continues to the other.
    fn linked(&self, a: usize, b: usize) -> bool {
        let up = self.neighbour(self.at[a], 0) == self.at[b];
        let (ab, ba) = if up { (0, 1) } else { (1, 0) };
        self.step[a][ab] == Some(b) && self.step[b][ba] == Some(a)
    }
}

/// Continue the `samples` (steady states at the grid phases `phases[i]`, found from one start)
/// in phi both ways and group every state found into responses.
#[allow(clippy::too_many_arguments)]
pub fn find_responses(
    batch: &Batch,
    omega: f64,
    phases: &[f64],
    samples: Vec<SteadyState>,
    settings: &SolveSettings,
    tolerance_fraction: f64,
    cancel: &Cancel,
) -> Result<Responses> {
    find_responses_seeded(
        batch,
        omega,
        phases,
        samples,
        Vec::new(),
        settings,
        tolerance_fraction,
        cancel,
    )
}

/// [`find_responses`] with `seeds` besides the samples: states that other starts reached at
/// grid phase `seeds[k].0`, each continued as the samples are (a map row swept from several
/// starts, [`map_responses`](super::map_responses)).
#[allow(clippy::too_many_arguments)]
pub fn find_responses_seeded(
    batch: &Batch,
    omega: f64,
    phases: &[f64],
    samples: Vec<SteadyState>,
    seeds: Vec<(usize, SteadyState)>,
    settings: &SolveSettings,
    tolerance_fraction: f64,
    cancel: &Cancel,
) -> Result<Responses> {
    let n = phases.len();
    let tol = Distinctness::default();
    let mut g = Graph {
        n,
        states: Vec::new(),
        at: Vec::new(),
        by_phase: vec![Vec::new(); n],
        step: Vec::new(),
        capped: false,
    };
    let mut sample_node = Vec::with_capacity(n);
    for (i, s) in samples.into_iter().enumerate() {
        sample_node.push(g.insert(i, s, &tol).expect("first state at its phase"));
    }
    let seed_node: Vec<Option<usize>> = seeds
        .into_iter()
        .map(|(i, s)| g.insert(i, s, &tol))
        .collect();
    let mut solves = 0;
    loop {
        let todo: Vec<(usize, usize)> = (0..g.states.len())
            .flat_map(|k| (0..2).map(move |d| (k, d)))
            .filter(|&(k, d)| g.step[k][d].is_none())
            .collect();
        if todo.is_empty() {
            break;
        }
        let solved: Vec<SteadyState> = todo
            .par_iter()
            .map(|&(k, d)| {
                cancel.check()?;
                let mut s = settings.clone();
                s.initial = Some(g.states[k].final_state);
                let op = OperatingPoint::new(omega, phases[g.neighbour(g.at[k], d)]);
                cancel.watch(|| batch.steady_state(op, &s)).map(|o| o.state)
            })
            .collect::<Result<_>>()?;
        solves += todo.len();
        for ((k, d), state) in todo.into_iter().zip(solved) {
            let j = g.neighbour(g.at[k], d);
            // a state past the cap is not followed: mark the step as taken to nowhere
            g.step[k][d] = Some(g.insert(j, state, &tol).unwrap_or(usize::MAX));
        }
    }
    Ok(assemble(
        &g,
        phases,
        (&sample_node, &seed_node),
        tolerance_fraction,
        solves,
    ))
}

/// Responses as the connected groups of linked nodes.
fn assemble(
    g: &Graph,
    phases: &[f64],
    (sample_node, seed_node): (&[usize], &[Option<usize>]),
    tolerance_fraction: f64,
    solves: usize,
) -> Responses {
    let n = g.n;
    let m = g.states.len();
    let mut group: Vec<usize> = (0..m).collect();
    fn root(group: &mut [usize], mut k: usize) -> usize {
        while group[k] != k {
            group[k] = group[group[k]];
            k = group[k];
        }
        k
    }
    for a in 0..m {
        if let Some(b) = g.step[a][0].filter(|&b| b < m && g.linked(a, b)) {
            let (ra, rb) = (root(&mut group, a), root(&mut group, b));
            group[ra.max(rb)] = ra.min(rb);
        }
    }
    // groups in order of their first node (the samples come first)
    let mut ids: Vec<usize> = Vec::new();
    let of_node: Vec<usize> = (0..m)
        .map(|k| {
            let r = root(&mut group, k);
            ids.iter().position(|&x| x == r).unwrap_or_else(|| {
                ids.push(r);
                ids.len() - 1
            })
        })
        .collect();
    let responses: Vec<Response> = (0..ids.len())
        .map(|id| {
            let nodes: Vec<usize> = (0..m).filter(|&k| of_node[k] == id).collect();
            response(g, phases, &nodes, tolerance_fraction)
        })
        .collect();
    let mut coexisting_between = Vec::new();
    let several: Vec<bool> = (0..n)
        .map(|i| responses.iter().filter(|r| r.index.contains(&i)).count() > 1)
        .collect();
    for (a, b) in circular_runs(&several) {
        coexisting_between.push([phases[a], phases[b]]);
    }
    let sample_response: Vec<usize> = sample_node.iter().map(|&k| of_node[k]).collect();
    let joined = (0..n)
        .map(|i| {
            let (a, b) = (sample_node[i], sample_node[(i + 1) % n]);
            n > 1 && g.linked(a, b)
        })
        .collect();
    Responses {
        coexisting: several.iter().any(|&s| s),
        responses,
        coexisting_between,
        sample_response,
        joined,
        capped: g.capped,
        continuation_solves: solves,
        seed_response: seed_node.iter().map(|k| k.map(|k| of_node[k])).collect(),
    }
}

/// The response through `nodes` (one group), in order along its arc.
fn response(g: &Graph, phases: &[f64], nodes: &[usize], tolerance_fraction: f64) -> Response {
    let n = g.n;
    // one node per phase: the first where a group folds over itself (docs/model.md 7.2)
    let mut node_at: Vec<Option<usize>> = vec![None; n];
    for &k in nodes {
        node_at[g.at[k]].get_or_insert(k);
    }
    let present: Vec<bool> = node_at.iter().map(Option::is_some).collect();
    let full_range = present.iter().all(|&p| p);
    let start = if full_range {
        0
    } else {
        (0..n)
            .find(|&i| present[i] && !present[(i + n - 1) % n])
            .expect("a partial arc has a start")
    };
    let index: Vec<usize> = (0..n)
        .map(|o| (start + o) % n)
        .take_while(|&i| present[i])
        .collect();
    let stages = g.states.first().map_or(1, |s| s.rms.len());
    let rms_mesh_dot = PerStage::from_fn(stages, |j| {
        index
            .iter()
            .map(|&i| g.states[node_at[i].expect("present")].rms[j])
            .collect::<Vec<f64>>()
    });
    let phase: Vec<f64> = index.iter().map(|&i| phases[i]).collect();
    let step = if n > 1 { phases[1] - phases[0] } else { 0.0 };
    let range = step * n as f64;
    let optimal = |y: &[f64]| {
        optimal_on_arc(y, full_range, step, tolerance_fraction)
            .into_iter()
            .map(|o| OptimalPhase {
                phase: (phase[0] + o.phase).rem_euclid(range),
                index: index[o.index],
                ..o
            })
            .collect::<Vec<_>>()
    };
    // the grid values on this response; its optimal phases are the arc's own
    let worth = |y: &[f64]| PhaseWorth {
        optimal: optimal(y),
        ..PhaseWorth::of_curve(&phase, y, range, tolerance_fraction)
    };
    Response {
        phi_from: phase[0],
        phi_to: phase[phase.len() - 1],
        full_range,
        worth: rms_mesh_dot.map(|y| worth(y)),
        optimal: rms_mesh_dot.map(|y| optimal(y)),
        phase,
        index,
        rms_mesh_dot,
    }
}

/// Optimal phases of one response's curve `y` along its arc (positions from the arc's start):
/// the periodic rule on a full circle; on a partial arc the same rule with a wall (a sample at
/// the curve's maximum) past its end, so no minimum is measured or refined across the gap.
fn optimal_on_arc(
    y: &[f64],
    closed: bool,
    step: f64,
    tolerance_fraction: f64,
) -> Vec<OptimalPhase> {
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let tolerance = tolerance_fraction * mean;
    if closed {
        return optimal_with_tolerance(y, step, tolerance, &vec![true; y.len()]).1;
    }
    let wall = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut padded = y.to_vec();
    padded.push(wall);
    let mut joined = vec![true; padded.len()];
    let last = padded.len() - 1;
    joined[last - 1] = false;
    joined[last] = false;
    optimal_with_tolerance(&padded, step, tolerance, &joined)
        .1
        .into_iter()
        .filter(|o| o.index < y.len())
        .collect()
}

/// Maximal circular runs of `true` as `(first, last)` indices; one run `(0, n - 1)` when all.
fn circular_runs(flag: &[bool]) -> Vec<(usize, usize)> {
    let n = flag.len();
    if flag.iter().all(|&f| f) {
        return vec![(0, n - 1)];
    }
    let mut out = Vec::new();
    for i in 0..n {
        if flag[i] && !flag[(i + n - 1) % n] {
            let mut j = i;
            while flag[(j + 1) % n] {
                j = (j + 1) % n;
            }
            out.push((i, j));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::circular_runs;

    #[test]
    fn runs_wrap_round_the_circle() {
        let f = [true, false, false, true, true];
        assert_eq!(circular_runs(&f), vec![(3, 0)]);
        assert_eq!(circular_runs(&[true; 3]), vec![(0, 2)]);
        assert!(circular_runs(&[false; 3]).is_empty());
    }
}

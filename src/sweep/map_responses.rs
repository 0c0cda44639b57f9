//! Coexisting responses on a map over (Omega, phi) (docs/model.md section 7.2, along each Omega
//! row): the rows whose own samples show a sign of several responses are screened from the
//! map's cells, and only those rows are continued in phi with the phase sweep's analysis
//! ([`find_responses`]), so the work is bounded by the rows screened and priced before it
//! starts ([`responses_budget`]).

use rayon::prelude::*;
use serde::Serialize;

use super::budget::Budget;
use super::multistart::spread_initial_states;
use super::plan::SweepRow;
use super::responses::{MAX_STATES_PER_PHASE, Responses, find_responses_seeded};
use crate::error::Result;
use crate::measure::SteadyState;
use crate::model::Model;
use crate::solve::{Batch, Cancel, OperatingPoint, SolveSettings};
use crate::stage::PerStage;

/// A step between neighbouring phases of one Omega row is a jump when the RMS (any stage)
/// changes by more than this fraction of the larger value ...
pub const JUMP_STEP: f64 = 0.1;
/// ... and by more than this many times each neighbouring step: a smooth curve over a grid
/// phase changes its steps gradually, a jump between responses stands out of them.
pub const JUMP_RATIO: f64 = 3.0;

/// The Omega rows of a map that may hold several responses (`rows[io]`), from the map's own
/// cells (Omega-major, `np` phases a row): a jump between neighbouring phases (circularly,
/// [`JUMP_STEP`] and [`JUMP_RATIO`]), a change of period between two periodic neighbours, or
/// another start reaching a distinct state at some phase (`several[io]`).
pub fn screen_rows(
    rms: &[PerStage<f64>],
    periods: &[Option<u32>],
    np: usize,
    several: &[bool],
) -> Vec<bool> {
    let no = several.len();
    (0..no)
        .map(|io| {
            let cells = &rms[io * np..(io + 1) * np];
            let per = &periods[io * np..(io + 1) * np];
            several[io] || jumps(cells).iter().any(|&j| j) || period_changes(per)
        })
        .collect()
}

/// `jump[i]`: the step from phase `i` to `i + 1` (mod n) is a jump.
fn jumps(cells: &[PerStage<f64>]) -> Vec<bool> {
    let n = cells.len();
    if n < 3 {
        return vec![false; n];
    }
    let stages = cells[0].len();
    let step = |i: usize| -> f64 {
        let (a, b) = (&cells[i % n], &cells[(i + 1) % n]);
        (0..stages)
            .map(|k| {
                let (x, y) = (a.as_slice()[k], b.as_slice()[k]);
                (x - y).abs() / x.abs().max(y.abs()).max(1e-300)
            })
            .fold(0.0, f64::max)
    };
    let d: Vec<f64> = (0..n).map(step).collect();
    (0..n)
        .map(|i| {
            let around = d[(i + n - 1) % n].max(d[(i + 1) % n]);
            d[i] > JUMP_STEP && d[i] > JUMP_RATIO * around
        })
        .collect()
}

/// Two neighbouring periodic cells of different periods.
fn period_changes(periods: &[Option<u32>]) -> bool {
    let n = periods.len();
    (0..n).any(|i| match (periods[i], periods[(i + 1) % n]) {
        (Some(a), Some(b)) => n > 1 && a != b,
        _ => false,
    })
}

/// The responses of one Omega row of a map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowResponses {
    pub omega: f64,
    #[serde(skip)]
    pub i_omega: usize,
    #[serde(flatten)]
    pub responses: Responses,
    /// `(i_phi, start)` of each seed, as `responses.seed_response` lists them.
    #[serde(skip)]
    pub seeds: Vec<(usize, usize)>,
}

impl RowResponses {
    /// The response the state that start `start` reached at phase `ip` lies on (a seed).
    pub fn seed_response(&self, ip: usize, start: usize) -> Option<usize> {
        let k = self.seeds.iter().position(|&s| s == (ip, start))?;
        self.responses.seed_response.get(k).copied().flatten()
    }
}

/// Coexisting responses over a map: the rows screened and their responses.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct MapResponses {
    /// Omega rows of the map, and the rows analysed (a sign of several responses); the others
    /// show none in their own cells and are taken as one response each.
    pub rows_total: usize,
    pub rows: Vec<RowResponses>,
    /// Steady-state solves the analysis took (its rows' samples solved again, the other
    /// starts' states and the continuation in phi).
    pub solves: usize,
}

/// Where a map cell sits among the responses of its row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct CellResponse {
    /// The row was analysed.
    pub checked: bool,
    /// Which response the cell's sample (the usual start) lies on (0 when not checked).
    pub response: usize,
    /// Two or more responses exist at the cell's phase.
    pub coexisting: bool,
}

impl MapResponses {
    /// The analysis of Omega row `io`, when it was analysed.
    pub fn row(&self, io: usize) -> Option<&RowResponses> {
        self.rows.iter().find(|r| r.i_omega == io)
    }

    /// Where cell `(io, ip)` sits (a phase index past the periodic grid wraps: the closed
    /// grid's last phase is its first).
    pub fn cell(&self, io: usize, ip: usize) -> CellResponse {
        match self.row(io) {
            None => CellResponse::default(),
            Some(r) => {
                let rs = &r.responses;
                let ip = ip % rs.sample_response.len().max(1);
                CellResponse {
                    checked: true,
                    response: rs.sample_response.get(ip).copied().unwrap_or(0),
                    coexisting: several_at(rs, ip),
                }
            }
        }
    }

    /// Rows where two or more responses coexist at some phase.
    pub fn coexisting_rows(&self) -> usize {
        self.rows.iter().filter(|r| r.responses.coexisting).count()
    }

    /// Cells where two or more responses coexist.
    pub fn coexisting_cells(&self) -> usize {
        self.rows
            .iter()
            .map(|r| {
                (0..r.responses.sample_response.len())
                    .filter(|&ip| several_at(&r.responses, ip))
                    .count()
            })
            .sum()
    }
}

/// Two or more responses of `rs` hold grid phase `ip`.
pub fn several_at(rs: &Responses, ip: usize) -> bool {
    rs.responses
        .iter()
        .filter(|r| r.index.contains(&ip))
        .count()
        > 1
}

/// The price of analysing `rows` Omega rows of `np` phases at `omegas` (the rows screened):
/// each row's samples solved again and two responses continued both ways over every phase
/// (`5 np` solves a row; [`MAX_STATES_PER_PHASE`] bounds a row at `(1 + 2 x 4) np`).
pub fn responses_budget(
    model: &Model,
    omegas: &[f64],
    np: usize,
    settings: &SolveSettings,
    threads: usize,
) -> Budget {
    const PRICED_RESPONSES: usize = 2;
    const { assert!(PRICED_RESPONSES <= MAX_STATES_PER_PHASE) };
    let per_row = (1 + 2 * PRICED_RESPONSES) * np;
    Budget::of_points(
        omegas,
        per_row as f64,
        model,
        settings,
        threads,
        model.fastest_rate(),
    )
}

/// Screen a sweep's rows ([`screen_rows`]; `rows` of any one direction, `start` 0 the usual
/// start, further starts' distinct states flag their phase) into the Omega rows to analyse.
pub fn screen_sweep_rows(rows: &[SweepRow], no: usize, np: usize) -> Vec<bool> {
    let Some(first) = rows.first() else {
        return vec![false; no];
    };
    let stages = first.rms.len();
    let mut rms = vec![PerStage::splat(stages, 0.0); no * np];
    let mut periods = vec![None; no * np];
    let mut several = vec![false; no];
    for r in rows.iter().filter(|r| r.direction == first.direction) {
        if r.start == 0 {
            rms[r.i_omega * np + r.i_phi] = r.rms.clone();
            periods[r.i_omega * np + r.i_phi] = r.period_mesh_cycles;
        } else {
            several[r.i_omega] = true;
        }
    }
    screen_rows(&rms, &periods, np, &several)
}

/// The responses of every Omega row of `omegas x phases` flagged in `check`: the row's samples
/// solved again from the usual start (the map's own cells, to rounding), the states that
/// further starts reached (`seeds`: `(i_omega, i_phi, start)` of [`spread_initial_states`]
/// over `starts`) added at their phases, and every state continued in phi
/// ([`find_responses_seeded`]). `phases` must be the periodic grid of the complete range.
#[allow(clippy::too_many_arguments)]
pub fn map_responses(
    model: &Model,
    omegas: &[f64],
    phases: &[f64],
    check: &[bool],
    seeds: &[(usize, usize, usize)],
    starts: usize,
    settings: &SolveSettings,
    tolerance_fraction: f64,
    cancel: &Cancel,
) -> Result<MapResponses> {
    let batch = Batch::new(model);
    let mut settings = settings.clone();
    settings.keep_series = false;
    let base = settings.initial.unwrap_or_else(|| model.static_state());
    let mut out = MapResponses {
        rows_total: omegas.len(),
        ..MapResponses::default()
    };
    for (io, &omega) in omegas.iter().enumerate().filter(|(io, _)| check[*io]) {
        let solve =
            |phase: f64, initial: Option<crate::solve::StateVector>| -> Result<SteadyState> {
                cancel.check()?;
                let mut s = settings.clone();
                if initial.is_some() {
                    s.initial = initial;
                }
                let op = OperatingPoint::new(omega, phase);
                cancel.watch(|| batch.steady_state(op, &s)).map(|o| o.state)
            };
        let samples: Vec<SteadyState> = phases
            .par_iter()
            .map(|&p| solve(p, None))
            .collect::<Result<_>>()?;
        let spread = spread_initial_states(model, base.fixed::<6>(), omega, starts.max(1));
        let mine: Vec<(usize, usize)> = seeds
            .iter()
            .filter(|s| s.0 == io && s.2 > 0 && s.2 < spread.len() && s.1 < phases.len())
            .map(|&(_, ip, k)| (ip, k))
            .collect();
        let extra: Vec<(usize, SteadyState)> = mine
            .par_iter()
            .map(|&(ip, k)| solve(phases[ip], Some(spread[k].into())).map(|s| (ip, s)))
            .collect::<Result<_>>()?;
        out.solves += phases.len() + extra.len();
        let responses = find_responses_seeded(
            &batch,
            omega,
            phases,
            samples,
            extra,
            &settings,
            tolerance_fraction,
            cancel,
        )?;
        out.solves += responses.continuation_solves;
        out.rows.push(RowResponses {
            omega,
            i_omega: io,
            responses,
            seeds: mine,
        });
    }
    Ok(out)
}

/// [`map_responses`] for a sweep's rows on the periodic phase grid `phases` (the `grid`
/// indices of [`periodic_phase_grid`](super::periodic_phase_grid)): screened by
/// [`screen_sweep_rows`], further starts' states as seeds.
#[allow(clippy::too_many_arguments)]
pub fn sweep_responses(
    model: &Model,
    rows: &[SweepRow],
    omegas: &[f64],
    phases: &[f64],
    starts: usize,
    settings: &SolveSettings,
    tolerance_fraction: f64,
    cancel: &Cancel,
) -> Result<MapResponses> {
    let check = screen_sweep_rows(rows, omegas.len(), phases.len());
    let seeds: Vec<(usize, usize, usize)> = rows
        .iter()
        .filter(|r| r.start > 0)
        .map(|r| (r.i_omega, r.i_phi, r.start))
        .collect();
    map_responses(
        model,
        omegas,
        phases,
        &check,
        &seeds,
        starts,
        settings,
        tolerance_fraction,
        cancel,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(v: &[f64]) -> Vec<PerStage<f64>> {
        v.iter().map(|&x| PerStage::splat(2, x)).collect()
    }

    #[test]
    fn a_step_standing_out_of_its_neighbours_is_a_jump() {
        // a smooth sine-like curve: no jump; the same with one step up by 2.5x: a jump
        let smooth: Vec<f64> = (0..12)
            .map(|i| 1.0 + 0.3 * (i as f64 * std::f64::consts::TAU / 12.0).sin())
            .collect();
        assert!(!jumps(&row(&smooth)).iter().any(|&j| j));
        let mut jumped = vec![0.25; 12];
        for v in jumped.iter_mut().skip(6) {
            *v = 0.65;
        }
        let j = jumps(&row(&jumped));
        assert!(j[5] && j[11], "{j:?}");
        assert_eq!(j.iter().filter(|&&x| x).count(), 2);
    }

    #[test]
    fn period_changes_between_periodic_neighbours_only() {
        assert!(period_changes(&[Some(2), Some(2), Some(4)]));
        assert!(!period_changes(&[Some(2), None, Some(2)]));
        assert!(!period_changes(&[Some(2), None, Some(4), None]));
    }
}

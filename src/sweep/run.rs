//! Running a [`SweepPlan`]: independent points on the grid runner, continuation chains
//! (sequential along Omega, parallel across phase), or several starts per point; resumable from
//! the rows an interrupted run finished.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::grid::{GridCell, run_grid};
use super::multistart::{distinct_states, spread_initial_states};
use super::plan::{Direction, Distinctness, Mode, SweepPlan, SweepRow};
use crate::error::{Error, Hint, Result};
use crate::measure::{SteadyState, steady_verdict};
use crate::model::Model;
use crate::solve::{Batch, Cancel, OperatingPoint, SolveSettings};
use crate::steady::SteadyPath;

/// Receives the rows of each finished grid point (from worker threads), with the steady-state
/// solves done so far and in all.
pub trait RowSink: Sync {
    fn rows_done(&self, rows: &[SweepRow], solves_done: u64, solves_total: u64);
}

impl<F: Fn(&[SweepRow], u64, u64) + Sync> RowSink for F {
    fn rows_done(&self, rows: &[SweepRow], solves_done: u64, solves_total: u64) {
        self(rows, solves_done, solves_total)
    }
}

/// Run `plan`. `resume` holds rows of an earlier, interrupted run of the same plan: their points
/// are not computed again (continuation chains go on from their last final state), so the result
/// equals an uninterrupted run. Returns every row in canonical order (direction, Omega, phase,
/// start), or [`Error::Cancelled`] once `cancel` is cancelled; `sink` has then seen every row
/// finished. The points share one [`Batch`] of engine parts.
pub fn run_sweep(
    model: &Model,
    plan: &SweepPlan,
    settings: &SolveSettings,
    resume: Vec<SweepRow>,
    cancel: &Cancel,
    sink: &dyn RowSink,
) -> Result<Vec<SweepRow>> {
    plan.validate()?;
    settings.validate()?;
    let mut settings = settings.clone();
    settings.keep_series = false;
    let resume = index_rows(plan, resume)?;
    let ctx = Ctx {
        model,
        batch: Batch::new(model),
        plan,
        settings: &settings,
        cancel,
        sink,
        done: AtomicU64::new(0),
        total: plan.solves(),
    };
    let new_rows = match plan.mode {
        Mode::Independent => ctx.independent(&resume)?,
        Mode::Continuation(_) => ctx.continuation(&resume)?,
        Mode::MultiStart { starts, distinct } => ctx.multistart(&resume, starts, &distinct)?,
    };
    let mut rows = resume;
    rows.extend(new_rows);
    rows.sort_by_key(SweepRow::sort_key);
    Ok(rows)
}

/// Give resumed rows their grid indices; refuse rows that are not on this plan's grid.
fn index_rows(plan: &SweepPlan, mut rows: Vec<SweepRow>) -> Result<Vec<SweepRow>> {
    let lookup = |v: &[f64]| -> HashMap<u64, usize> {
        v.iter()
            .enumerate()
            .map(|(i, x)| (x.to_bits(), i))
            .collect()
    };
    let (om, ph) = (lookup(&plan.omegas), lookup(&plan.phases));
    let dirs = plan.directions();
    let mismatch = |what: String| {
        Error::invalid(
            "resume",
            what,
            "the partial results were written for a different grid or mode",
        )
        .hinted([Hint::StartAfresh])
    };
    for r in &mut rows {
        r.i_omega = *om
            .get(&r.omega.to_bits())
            .ok_or_else(|| mismatch(format!("omega {}", r.omega)))?;
        r.i_phi = *ph
            .get(&r.phi.to_bits())
            .ok_or_else(|| mismatch(format!("phi {}", r.phi)))?;
        if !dirs.contains(&r.direction) {
            return Err(mismatch(format!("direction {}", r.direction)));
        }
    }
    Ok(rows)
}

struct Ctx<'a> {
    model: &'a Model,
    batch: Batch<'a>,
    plan: &'a SweepPlan,
    settings: &'a SolveSettings,
    cancel: &'a Cancel,
    sink: &'a dyn RowSink,
    done: AtomicU64,
    total: u64,
}

impl Ctx<'_> {
    fn report(&self, rows: &[SweepRow], solves: u64) {
        let d = self.done.fetch_add(solves, Ordering::Relaxed) + solves;
        self.sink.rows_done(rows, d, self.total);
    }

    fn row(
        &self,
        s: &SteadyState,
        steady: SteadyPath,
        dir: Direction,
        io: usize,
        ip: usize,
    ) -> SweepRow {
        let verdict = steady_verdict(s);
        SweepRow {
            omega: self.plan.omegas[io],
            phi: self.plan.phases[ip],
            rms: s.rms.clone(),
            impact: s.impact.clone(),
            direction: dir,
            start: 0,
            found_by: 1,
            periodic: s.periodic,
            steady,
            verdict: verdict.verdict,
            period_mesh_cycles: verdict.period_mesh_cycles,
            final_state: Some(s.final_state),
            i_omega: io,
            i_phi: ip,
        }
    }

    /// Every remaining point from the same start, on the shared grid runner.
    fn independent(&self, resume: &[SweepRow]) -> Result<Vec<SweepRow>> {
        let np = self.plan.phases.len();
        self.done.store(resume.len() as u64, Ordering::Relaxed);
        let mut todo = vec![true; self.plan.omegas.len() * np];
        for r in resume {
            todo[r.i_omega * np + r.i_phi] = false;
        }
        let idx: Vec<(usize, usize)> = (0..todo.len())
            .filter(|&k| todo[k])
            .map(|k| (k / np, k % np))
            .collect();
        let ops: Vec<OperatingPoint> = idx
            .iter()
            .map(|&(io, ip)| OperatingPoint::new(self.plan.omegas[io], self.plan.phases[ip]))
            .collect();
        let to_row = |c: &GridCell| {
            let (io, ip) = idx[c.index];
            SweepRow {
                omega: self.plan.omegas[io],
                phi: self.plan.phases[ip],
                rms: c.rms.clone(),
                impact: c.impact.clone(),
                direction: Direction::Independent,
                start: 0,
                found_by: 1,
                periodic: c.periodic,
                steady: c.steady,
                verdict: c.verdict,
                period_mesh_cycles: c.period_mesh_cycles,
                final_state: None,
                i_omega: io,
                i_phi: ip,
            }
        };
        let progress = |c: &GridCell, _: usize, _: usize| self.report(&[to_row(c)], 1);
        let cells = run_grid(self.model, &ops, self.settings, self.cancel, &progress)?;
        Ok(cells.iter().map(to_row).collect())
    }

    /// One chain per (direction, phase), sequential along Omega, chains in parallel.
    fn continuation(&self, resume: &[SweepRow]) -> Result<Vec<SweepRow>> {
        let no = self.plan.omegas.len();
        self.done.store(resume.len() as u64, Ordering::Relaxed);
        let mut chains: Vec<(Direction, usize, Vec<&SweepRow>)> = Vec::new();
        for &dir in self.plan.directions() {
            for ip in 0..self.plan.phases.len() {
                chains.push((dir, ip, Vec::new()));
            }
        }
        let np = self.plan.phases.len();
        for r in resume {
            let d = self
                .plan
                .directions()
                .iter()
                .position(|&d| d == r.direction)
                .expect("checked in index_rows");
            chains[d * np + r.i_phi].2.push(r);
        }
        let per_chain: Vec<Result<Vec<SweepRow>>> = chains
            .par_iter()
            .map(|(dir, ip, done)| {
                let order: Vec<usize> = match dir {
                    Direction::Down => (0..no).rev().collect(),
                    _ => (0..no).collect(),
                };
                // resumed rows must be the first ones of the chain
                let mut done: Vec<&SweepRow> = done.clone();
                done.sort_by_key(|r| order.iter().position(|&i| i == r.i_omega));
                for (k, r) in done.iter().enumerate() {
                    if r.i_omega != order[k] || r.final_state.is_none() {
                        return Err(Error::invalid(
                            "resume",
                            format!("{} chain at phi {}", dir, self.plan.phases[*ip]),
                            "a continuation chain must resume from its first rows with their final states",
                        ));
                    }
                }
                let mut initial = match done.last() {
                    Some(r) => r.final_state,
                    None => self.settings.initial,
                };
                let mut rows = Vec::new();
                for &io in &order[done.len()..] {
                    self.cancel.check()?;
                    let mut s = self.settings.clone();
                    s.initial = initial;
                    let op = OperatingPoint::new(self.plan.omegas[io], self.plan.phases[*ip]);
                    let st = self.cancel.watch(|| self.batch.steady_state(op, &s))?;
                    let row = self.row(&st.state, st.path, *dir, io, *ip);
                    self.report(std::slice::from_ref(&row), 1);
                    initial = Some(st.state.final_state);
                    rows.push(row);
                }
                Ok(rows)
            })
            .collect();
        let mut rows = Vec::new();
        let mut first_err = None;
        for r in per_chain {
            match r {
                Ok(v) => rows.extend(v),
                // a simulation error wins over the cancellation it may have raced with
                Err(Error::Cancelled) => {
                    first_err.get_or_insert(Error::Cancelled);
                }
                Err(e) => {
                    if matches!(first_err, None | Some(Error::Cancelled)) {
                        first_err = Some(e);
                    }
                }
            }
        }
        match first_err {
            Some(e) => Err(e),
            None => Ok(rows),
        }
    }

    /// `starts` spread initial states at every remaining point; one row per distinct state.
    fn multistart(
        &self,
        resume: &[SweepRow],
        starts: usize,
        tol: &Distinctness,
    ) -> Result<Vec<SweepRow>> {
        let np = self.plan.phases.len();
        let mut todo = vec![true; self.plan.omegas.len() * np];
        for r in resume {
            todo[r.i_omega * np + r.i_phi] = false;
        }
        let finished = todo.iter().filter(|t| !**t).count() as u64;
        self.done.store(finished * starts as u64, Ordering::Relaxed);
        let base = self
            .settings
            .initial
            .unwrap_or_else(|| self.model.static_state());
        let points: Vec<(usize, usize)> = (0..todo.len())
            .filter(|&k| todo[k])
            .map(|k| (k / np, k % np))
            .collect();
        let per_point: Vec<Vec<SweepRow>> = points
            .par_iter()
            .map(|&(io, ip)| {
                self.cancel.check()?;
                let op = OperatingPoint::new(self.plan.omegas[io], self.plan.phases[ip]);
                let (states, paths): (Vec<SteadyState>, Vec<SteadyPath>) =
                    spread_initial_states(self.model, base.fixed::<6>(), op.omega, starts)
                        .into_iter()
                        .map(|y0| {
                            let mut s = self.settings.clone();
                            s.initial = Some(y0.into());
                            self.cancel
                                .watch(|| self.batch.steady_state(op, &s))
                                .map(|o| (o.state, o.path))
                        })
                        .collect::<Result<Vec<_>>>()?
                        .into_iter()
                        .unzip();
                let rows: Vec<SweepRow> = distinct_states(&states, tol)
                    .into_iter()
                    .map(|(first, count)| SweepRow {
                        start: first,
                        found_by: count,
                        ..self.row(&states[first], paths[first], Direction::Independent, io, ip)
                    })
                    .collect();
                self.report(&rows, starts as u64);
                Ok(rows)
            })
            .collect::<Result<_>>()?;
        Ok(per_point.into_iter().flatten().collect())
    }
}

//! Running a [`SweepPlan`]: independent points on the grid runner, continuation chains
//! (sequential along Omega, parallel across phase), or several starts per point; resumable from
//! the rows an interrupted run finished.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::multistart::{distinct_states, spread_initial_states};
use super::plan::{Direction, Distinctness, Mode, SweepPlan, SweepRow};
use crate::error::{Error, Hint, Result};
use crate::measure::{SteadyState, Verdict, steady_verdict};
use crate::model::Model;
use crate::solve::{Batch, Cancel, Engine, OperatingPoint, SolveSettings, rk};
use crate::stage::PerStage;
use crate::steady::{SteadyOutcome, SteadyPath};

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

    fn row(&self, o: &SteadyOutcome, dir: Direction, io: usize, ip: usize) -> SweepRow {
        let (s, steady) = (&o.state, o.path);
        let verdict = steady_verdict(s);
        // the orbit behind `auto-march` was rejected: the row is the marched state
        let orbit = o.orbit.as_ref().filter(|_| steady.shot());
        SweepRow {
            omega: self.plan.omegas[io],
            phi: self.plan.phases[ip],
            rms: s.rms.clone(),
            impact: s.impact.map_stages(|_, &i| Some(i)),
            direction: dir,
            start: 0,
            found_by: 1,
            periodic: s.periodic,
            steady,
            verdict: verdict.verdict,
            period_mesh_cycles: verdict.period_mesh_cycles,
            stable: orbit.map(|o| o.stable),
            max_multiplier: orbit.map(|o| o.max_multiplier),
            final_state: Some(s.final_state),
            i_omega: io,
            i_phi: ip,
        }
    }

    /// Solve at `op` from `initial` (the settings' start when `None`): `Ok(None)` when the
    /// start diverged (a verdict of its row, not an error of the run).
    fn solve(
        &self,
        op: OperatingPoint,
        initial: Option<crate::solve::StateVector>,
    ) -> Result<Option<SteadyOutcome>> {
        let mut s = self.settings.clone();
        if initial.is_some() {
            s.initial = initial;
        }
        match self.cancel.watch(|| self.batch.steady_state(op, &s)) {
            Ok(o) => Ok(Some(o)),
            Err(Error::Diverged { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// The row of a start that diverged: no RMS (NaN, empty in the CSV, null in JSON), no
    /// final state.
    fn diverged_row(&self, dir: Direction, io: usize, ip: usize) -> SweepRow {
        let stages = self.model.stages();
        SweepRow {
            omega: self.plan.omegas[io],
            phi: self.plan.phases[ip],
            rms: PerStage::splat(stages, f64::NAN),
            impact: PerStage::splat(stages, None),
            direction: dir,
            start: 0,
            found_by: 1,
            periodic: false,
            steady: SteadyPath::March,
            verdict: Verdict::Diverged,
            period_mesh_cycles: None,
            stable: None,
            max_multiplier: None,
            final_state: None,
            i_omega: io,
            i_phi: ip,
        }
    }

    /// Every remaining point from the same start, in parallel.
    fn independent(&self, resume: &[SweepRow]) -> Result<Vec<SweepRow>> {
        let np = self.plan.phases.len();
        self.done.store(resume.len() as u64, Ordering::Relaxed);
        if self.settings.engine == Engine::Rk
            && let Some(&slowest) = self.plan.omegas.iter().min_by(|a, b| a.total_cmp(b))
        {
            // refused before any work (each solve would refuse it too)
            rk::check_step(self.model, slowest, self.settings.steps_per_cycle)?;
        }
        let mut todo = vec![true; self.plan.omegas.len() * np];
        for r in resume {
            todo[r.i_omega * np + r.i_phi] = false;
        }
        let idx: Vec<(usize, usize)> = (0..todo.len())
            .filter(|&k| todo[k])
            .map(|k| (k / np, k % np))
            .collect();
        idx.par_iter()
            .map(|&(io, ip)| {
                self.cancel.check()?;
                let op = OperatingPoint::new(self.plan.omegas[io], self.plan.phases[ip]);
                let dir = Direction::Independent;
                let row = match self.solve(op, None)? {
                    Some(o) => SweepRow {
                        final_state: None,
                        ..self.row(&o, dir, io, ip)
                    },
                    None => self.diverged_row(dir, io, ip),
                };
                self.report(std::slice::from_ref(&row), 1);
                Ok(row)
            })
            .collect()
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
                    let diverged = r.verdict == Verdict::Diverged;
                    if r.i_omega != order[k] || r.final_state.is_none() != diverged {
                        return Err(Error::invalid(
                            "resume",
                            format!("{} chain at phi {}", dir, self.plan.phases[*ip]),
                            "a continuation chain must resume from its first rows with their final states",
                        ));
                    }
                }
                // a diverged point has no final state: the chain goes on from the last one
                let mut initial = done
                    .iter()
                    .rev()
                    .find_map(|r| r.final_state)
                    .or(self.settings.initial);
                let mut rows = Vec::new();
                for &io in &order[done.len()..] {
                    self.cancel.check()?;
                    let op = OperatingPoint::new(self.plan.omegas[io], self.plan.phases[*ip]);
                    let row = match self.solve(op, initial)? {
                        Some(st) => {
                            initial = Some(st.state.final_state);
                            self.row(&st, *dir, io, *ip)
                        }
                        None => self.diverged_row(*dir, io, *ip),
                    };
                    self.report(std::slice::from_ref(&row), 1);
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
                let mut states: Vec<SteadyState> = Vec::new();
                let mut outcomes: Vec<SteadyOutcome> = Vec::new();
                let mut firsts: Vec<usize> = Vec::new();
                let mut diverged: Vec<usize> = Vec::new();
                let spread = spread_initial_states(self.model, base.fixed::<6>(), op.omega, starts);
                for (k, y0) in spread.into_iter().enumerate() {
                    match self.solve(op, Some(y0.into()))? {
                        Some(o) => {
                            states.push(o.state.clone());
                            outcomes.push(o);
                            firsts.push(k);
                        }
                        None => diverged.push(k),
                    }
                }
                let mut rows: Vec<SweepRow> = distinct_states(&states, tol)
                    .into_iter()
                    .map(|(first, count)| SweepRow {
                        start: firsts[first],
                        found_by: count,
                        ..self.row(&outcomes[first], Direction::Independent, io, ip)
                    })
                    .collect();
                // the starts that diverged: one row, at the first of them
                if let Some(&first) = diverged.first() {
                    rows.push(SweepRow {
                        start: first,
                        found_by: diverged.len(),
                        ..self.diverged_row(Direction::Independent, io, ip)
                    });
                }
                self.report(&rows, starts as u64);
                Ok(rows)
            })
            .collect::<Result<_>>()?;
        Ok(per_point.into_iter().flatten().collect())
    }
}

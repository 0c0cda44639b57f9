//! Covering a range with branches: where a branch stops short of its range's end (a grazing
//! point it cannot pass, a retrace, an amplitude growing without bound, ...), a new branch
//! starts from the orbit marching reaches a little beyond the furthest point covered, and so
//! on to the range's end. Each later branch is another branch (marching may reach another
//! orbit than the stopped branch's continuation), named by where it restarted.

use super::{Branch, BranchEnd, Progress, Task, continue_branch_watched};
use crate::measure::{POINCARE_TOLERANCE, march, poincare_period};
use crate::orbit::{OrbitError, OrbitSettings};
use crate::solve::{Batch, cancel};

/// A restart lies this fraction of the range's width beyond the furthest point covered,
/// doubled (up to [`RESTART_TRIES`] times) while marching there reaches no periodic orbit
/// or no orbit is shot.
const RESTART_GAP: f64 = 0.005;
const RESTART_TRIES: u32 = 6;
/// Longest period a restart shoots, in system periods (marching's period-1, -2, -4 orbits).
const MAX_PERIOD_MULTIPLE: usize = 4;

/// Branches over a range, and why they stop short of its end if they do.
#[derive(Debug, Clone, PartialEq)]
pub struct Covering {
    pub branches: Vec<Branch>,
    /// Why no branch followed the last one (none when it reached the range's end, ended at a
    /// rejoin, or was cancelled).
    pub short: Option<Short>,
}

/// Why a covering stops short of its range's end, beyond parameter `from` (the furthest
/// point covered).
#[derive(Debug, Clone, PartialEq)]
pub enum Short {
    /// [`BranchSettings::max_restarts`](super::BranchSettings) branches restarted already.
    Restarts { from: f64 },
    /// [`BranchSettings::max_covering_points`](super::BranchSettings) spent.
    Points { from: f64 },
    /// Marching reached no orbit that could be shot and continued at any restart tried, up
    /// to `to`.
    NoOrbit { from: f64, to: f64 },
}

/// The branch from `start` over `task.range` and, wherever the last one stops short of the
/// range's end, a branch from the marched orbit beyond (`Branch::restarted_at`). A start that
/// fails is an error; a restart that fails ends the covering, saying so.
pub fn cover_range(
    task: &Task,
    start: [f64; 6],
    watch: &mut dyn FnMut(&Progress),
) -> Result<Covering, OrbitError> {
    let s = task.settings;
    let mut branches = vec![continue_branch_watched(task, start, watch)?];
    let short = loop {
        let last = branches.last().expect("the first branch");
        if !restartable(&last.end) || cancel::requested() {
            break None;
        }
        let from = furthest(task, &branches);
        if branches.len() > s.max_restarts {
            break Some(Short::Restarts { from });
        }
        let spent: usize = branches.iter().map(|b| b.points.len()).sum();
        if spent >= s.max_covering_points {
            break Some(Short::Points { from });
        }
        let sub = super::BranchSettings {
            max_points: s.max_points.min(s.max_covering_points - spent).max(2),
            ..s.clone()
        };
        match restart(
            &Task {
                settings: &sub,
                ..*task
            },
            from,
            watch,
        ) {
            Ok(next) => branches.push(next),
            Err(to) => break Some(Short::NoOrbit { from, to }),
        }
    };
    Ok(Covering { branches, short })
}

/// Ends after which the range is covered on from marching: all but its end and an interrupt
/// (a branch that spent its point budget in a tangle of folds is restarted past it too).
fn restartable(end: &BranchEnd) -> bool {
    !matches!(
        end,
        BranchEnd::RangeEnd | BranchEnd::Cancelled { .. } | BranchEnd::Rejoined { .. }
    )
}

/// The parameter of the point nearest the range's far end among all branches.
fn furthest(task: &Task, branches: &[Branch]) -> f64 {
    let [a, b] = task.range;
    let dir = (b - a).signum();
    branches
        .iter()
        .flat_map(|br| br.points.iter().map(|p| p.parameter))
        .fold(a, |m, p| if (p - m) * dir > 0.0 { p } else { m })
}

/// The branch from the marched orbit a gap beyond `from` towards the range's end, shot from
/// marching's last section point with the record's period when it has one (1, 2 or 4 system
/// periods), else with 1, 2 and 4 in turn (marching may not have settled, docs/verdict.md);
/// else the furthest restart tried.
fn restart(task: &Task, from: f64, watch: &mut dyn FnMut(&Progress)) -> Result<Branch, f64> {
    let [a, b] = task.range;
    let mut tried = from;
    (0..RESTART_TRIES)
        .find_map(|j| {
            let q = from + (b - a) * RESTART_GAP * 2f64.powi(j as i32);
            if (q - b) * (b - a).signum() >= 0.0 || cancel::requested() {
                return None;
            }
            tried = q;
            let op = task.parameter.point(task.base, q);
            let marched = march(&Batch::new(task.model), op, task.solve).ok()?;
            let periods = match poincare_period(&marched.poincare, POINCARE_TOLERANCE) {
                Some(k) if k <= MAX_PERIOD_MULTIPLE => vec![k as u32],
                _ => vec![1, 2, 4],
            };
            let start = marched.poincare.last()?.fixed::<6>();
            periods.into_iter().find_map(|k| {
                let settings = super::BranchSettings {
                    orbit: OrbitSettings {
                        period_multiple: k.max(task.settings.orbit.period_multiple),
                        ..task.settings.orbit.clone()
                    },
                    ..task.settings.clone()
                };
                let sub = Task {
                    base: op,
                    range: [q, b],
                    settings: &settings,
                    ..*task
                };
                let mut branch = continue_branch_watched(&sub, start, watch).ok()?;
                branch.restarted_at = Some(q);
                Some(branch)
            })
        })
        .ok_or(tried)
}

//! The branch of periodic orbits at phi = 0 for each gear set of `compare`: continued over the
//! compare grid's Omega range as `gearphase branch --phase 0 --no-switch` does, its folds for
//! the report and its figure `branch_SET.png`. Recomputed on every run (a second or a few),
//! so it is not journalled; a progress bar shows once it takes longer than a second, and the
//! interrupt flag ends it (`cancelled`, with the points so far).

use gearphase::orbit::continuation::{
    Branch, BranchSettings, Covering, Parameter, Task, cover_range, step_failure,
};
use gearphase::solve::{Cancel, OperatingPoint};
use gearphase::units::Units;
use gearphase::{Model, SolveSettings, steady_state};

use super::bench_orbit::folds_omega;

pub const PHASE: f64 = 0.0;

/// Points per branch at most: enough for the paper's sets to cross the grid's range (about
/// 1100 from Omega 0.1), and a budget on the tangles of folds of ratio2 and coprime sets.
const MAX_POINTS: usize = 1500;
/// Points of all the branches covering the range at most (a few seconds for ratio2).
const MAX_COVERING_POINTS: usize = 3000;

/// The phi = 0 branches over `[lo, hi]` (the one from the marched start, then those from
/// marching past where one stopped short), or why there is none (in words, for the report).
pub struct Phi0Branch {
    pub range: [f64; 2],
    pub branch: Result<Covering, String>,
}

impl Phi0Branch {
    /// Omega of the folds of every branch (empty without one).
    pub fn folds(&self) -> Vec<f64> {
        self.branch
            .as_ref()
            .map(|c| c.branches.iter().flat_map(folds_omega).collect())
            .unwrap_or_default()
    }

    /// The points of every branch, and where and why each ended (`; `-separated, a restart
    /// named by where it started), for the report.
    pub fn points_and_ends(&self) -> (usize, String) {
        let Ok(c) = &self.branch else {
            return (0, String::new());
        };
        let points = c.branches.iter().map(|b| b.points.len()).sum();
        let mut ends: Vec<String> = c
            .branches
            .iter()
            .map(|b| {
                let end = super::branch::end_text(&b.end);
                match b.restarted_at {
                    Some(q) => format!("restarted from marching at {q:.4}: {end}"),
                    None => end,
                }
            })
            .collect();
        ends.extend(c.short.as_ref().map(super::branch::short_text));
        (points, ends.join("; "))
    }

    /// "Omega 0.71234, 1.2" / "none" / "no branch: why", for the report.
    pub fn folds_text(&self) -> String {
        match &self.branch {
            Err(why) => format!("no branch: {why}"),
            Ok(_) => {
                let f = self.folds();
                if f.is_empty() {
                    "none".into()
                } else {
                    f.iter()
                        .map(|w| format!("{w:.4}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            }
        }
    }
}

/// The branch from the orbit marching reaches at the lowest Omega of `omegas`, continued to
/// the highest; `interrupt` ends it early.
pub fn phi0_branch(
    model: &Model,
    solve: &SolveSettings,
    omegas: &[f64],
    interrupt: &Cancel,
) -> Phi0Branch {
    let lo = omegas.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = omegas.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let range = [lo, hi];
    let branch = if lo < hi {
        interrupt.watch(|| continued(model, solve, range))
    } else {
        Err("the compare grid has one value of Omega".into())
    };
    Phi0Branch { range, branch }
}

fn continued(model: &Model, solve: &SolveSettings, range: [f64; 2]) -> Result<Covering, String> {
    let start = OperatingPoint::new(range[0], PHASE);
    let marched = steady_state(model, start, &solve.marching())
        .map(|m| m.state)
        .map_err(|e| {
            format!(
                "marching to the start orbit at Omega {}: {}",
                range[0],
                super::error_text(&e)
            )
        })?;
    let settings = BranchSettings {
        max_points: MAX_POINTS,
        max_covering_points: MAX_COVERING_POINTS,
        ..BranchSettings::default()
    };
    let task = Task {
        model,
        base: start,
        parameter: Parameter::Omega,
        range,
        settings: &settings,
        solve,
    };
    let label = format!("branch {}", model.params.name);
    let mut bar = super::branch::BranchBar::new(&label, Parameter::Omega, range, Units::of(model));
    cover_range(&task, marched.poincare[0].fixed::<6>(), &mut |p| {
        bar.watch(p)
    })
    .map_err(|e| {
        format!(
            "no periodic orbit at the start Omega {}: {}",
            range[0],
            step_failure(&e)
        )
    })
}

/// `branch_SET.png`: the branch over marching sweeps up and down at the grid's Omega values.
#[cfg(feature = "plot")]
pub fn draw(
    out: &std::path::Path,
    name: &str,
    model: &Model,
    solve: &SolveSettings,
    b: &Phi0Branch,
    sweep_points: usize,
) -> anyhow::Result<Option<std::path::PathBuf>> {
    let Ok(covering) = &b.branch else {
        return Ok(None);
    };
    let path = out.join(format!("branch_{name}.png"));
    let req = super::branch_plot::PlotRequest {
        path: &path,
        parameter: Parameter::Omega,
        base: OperatingPoint::new(b.range[0], PHASE),
        range: b.range,
        sweep_points,
        interrupt: &Cancel::new(),
    };
    let branches: Vec<&Branch> = covering.branches.iter().collect();
    super::branch_plot::draw(&req, model, solve, &branches)?;
    Ok(Some(path))
}

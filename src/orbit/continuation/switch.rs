//! Branch switching at a period doubling: at the multiplier -1 of the period-k map the
//! period-2k map has a pitchfork whose new branch leaves along the -1 eigenvector `v` at
//! constant parameter, so the first point is corrected on the hyperplane normal to `(v, 0)`
//! a step away from the doubling point (Seydel, "Practical Bifurcation and Stability
//! Analysis", 3rd ed., section 7.6).

use nalgebra::{Matrix6, Vector6};

use super::locate::on_branch;
use super::system::{join, state};
use super::trace::{period_k_distance, trace};
use super::{Bifurcation, BifurcationKind, Branch, BranchSettings, Parameter, Progress, Task};
use crate::error::Error;
use crate::model::Model;
use crate::orbit::OrbitError;
use crate::solve::{OperatingPoint, SolveSettings};

/// The period-2k branch born at the period doubling `pd` of a period-k branch, continued
/// over `range` (in `parameter`, the branch's) until it closes back onto a k-orbit or leaves the range.
pub fn switch_at_period_doubling(
    model: &Model,
    base: OperatingPoint,
    parameter: Parameter,
    range: [f64; 2],
    pd: &Bifurcation,
    settings: &BranchSettings,
    solve: &SolveSettings,
) -> Result<Branch, OrbitError> {
    let task = Task::new(model, base, parameter, range, settings, solve);
    switch_at_period_doubling_watched(&task, pd, &mut |_| {})
}

/// [`switch_at_period_doubling`] with `watch` called after every point.
pub fn switch_at_period_doubling_watched(
    task: &Task,
    pd: &Bifurcation,
    watch: &mut dyn FnMut(&Progress),
) -> Result<Branch, OrbitError> {
    let settings = task.settings;
    if pd.kind != BifurcationKind::PeriodDoubling {
        return Err(Error::invalid(
            "bifurcation",
            pd.kind.name(),
            "branch switching starts at a period-doubling",
        )
        .into());
    }
    let k = pd.point.orbit.period_multiple;
    let mut doubled = settings.clone();
    doubled.orbit.period_multiple = 2 * k;
    doubled.validate()?;
    let sys = task.system(2 * k);
    let v = eigenvector(&pd.point.orbit.monodromy, pd.multiplier.re);
    let v: [f64; 6] = std::array::from_fn(|i| v[i]);
    let t0 = join(&v, 0.0);
    let x0 = join(&pd.point.orbit.state, pd.point.parameter);
    let predicted = x0 + t0 * settings.initial_step;
    let z = sys.shot_through(state(&predicted), predicted[6])?;
    let first = on_branch(&sys, &z, &t0, &sys.widen(&t0), &doubled)?;
    let split = period_k_distance(&sys, k, &first);
    if split < 0.1 * settings.initial_step {
        return Err(OrbitError::NotConverged {
            iterations: first.point.orbit.newton_iterations,
            residual: split,
            tolerance: 0.1 * settings.initial_step,
            reason: "it fell back onto the period-k orbit (scaled |P_k(y) - y| given as the \
                     residual): no period-2k branch leaves this period doubling"
                .to_string(),
            state: first.point.orbit.state,
        });
    }
    Ok(trace(&sys, first, task.range, &doubled, Some(k), watch))
}

/// The unit eigenvector of `m` for the real eigenvalue `lambda`: the right singular vector of
/// `m - lambda I` with the smallest singular value.
fn eigenvector(m: &Matrix6<f64>, lambda: f64) -> Vector6<f64> {
    let a = m - Matrix6::identity() * lambda;
    let svd = a.svd(false, true);
    let v_t = svd.v_t.expect("asked for V^T");
    let i = svd.singular_values.imin();
    v_t.row(i).transpose().normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvector_of_a_known_eigenvalue() {
        let mut m = Matrix6::identity() * 0.3;
        m[(2, 2)] = -1.0;
        m[(0, 2)] = 0.5;
        let v = eigenvector(&m, -1.0);
        assert!((m * v + v).norm() < 1e-12, "{v}");
    }
}

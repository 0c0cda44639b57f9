//! Damped Newton on `P(y0) - y0 = 0` with the exact monodromy as Jacobian.

use nalgebra::{Matrix6, Vector6};

use super::error::OrbitError;
use super::period_map::{MapImage, PeriodMap};
use crate::error::Error;

/// Sufficient decrease of the Armijo backtracking: accept `lambda` when the scaled residual
/// falls below `(1 - ARMIJO lambda)` times the current one.
const ARMIJO: f64 = 1e-4;
/// Step halvings tried before the line search gives up.
const MAX_HALVINGS: u32 = 30;

/// The residual norm Newton drives to its tolerance: `|P(y) - y|_inf / max(1, |y|_inf)`. The
/// state is dimensionless (displacements in half clearances `b1`, velocities per `tau`), so
/// both kinds of component are of order one; the scale keeps the test relative for a heavily
/// loaded train whose static deflection is many clearances.
pub fn scaled_residual(y: &[f64; 6], py: &[f64; 6]) -> f64 {
    let r = y
        .iter()
        .zip(py)
        .map(|(a, b)| (b - a).abs())
        .fold(0.0, f64::max);
    let scale = y.iter().map(|v| v.abs()).fold(1.0, f64::max);
    r / scale
}

/// A converged Newton solve: the fixed point, its image with the monodromy, the steps taken.
pub struct Converged {
    pub state: [f64; 6],
    pub image: MapImage,
    pub residual: f64,
    pub iterations: u32,
}

/// Newton from `start` until the scaled residual is at most `tolerance`.
pub fn solve(
    map: &mut PeriodMap,
    start: [f64; 6],
    tolerance: f64,
    max_iterations: u32,
) -> Result<Converged, OrbitError> {
    let diverged = |iteration, source: Error| match source {
        Error::Diverged { .. } => OrbitError::Diverged { iteration, source },
        e => OrbitError::Invalid(e),
    };
    let mut y = start;
    let mut image = map.with_monodromy(y).map_err(|e| diverged(0, e))?;
    let mut residual = scaled_residual(&y, &image.y);
    let mut iterations = 0;
    let not_converged = |iterations, residual, y, reason: &str| OrbitError::NotConverged {
        iterations,
        residual,
        tolerance,
        reason: reason.to_string(),
        state: y,
    };
    while residual > tolerance {
        if iterations == max_iterations {
            return Err(not_converged(
                iterations,
                residual,
                y,
                "iteration limit reached",
            ));
        }
        let m = image.monodromy.expect("Newton maps with the monodromy");
        let Some(step) = newton_step(&m, &y, &image.y) else {
            return Err(not_converged(
                iterations,
                residual,
                y,
                "M - I is singular (a Floquet multiplier at +1: a fold of the orbit)",
            ));
        };
        iterations += 1;
        let Some((yt, it, rt)) = backtrack(map, &y, &step, residual) else {
            return Err(not_converged(
                iterations,
                residual,
                y,
                "the line search found no step that lowers the residual",
            ));
        };
        (y, image, residual) = (yt, it, rt);
    }
    Ok(Converged {
        state: y,
        image,
        residual,
        iterations,
    })
}

/// The Newton step `dy = -(M - I)^-1 (P(y) - y)`, `None` when `M - I` is singular.
fn newton_step(m: &Matrix6<f64>, y: &[f64; 6], py: &[f64; 6]) -> Option<Vector6<f64>> {
    let r = Vector6::from_fn(|i, _| py[i] - y[i]);
    let j = m - Matrix6::identity();
    let dy = j.lu().solve(&(-r))?;
    dy.iter().all(|v| v.is_finite()).then_some(dy)
}

/// Halve the step from 1 until the scaled residual decreases enough; a trial whose propagation
/// diverges counts as too long a step. The full step, mostly taken, is mapped with the
/// monodromy; the halvings without it (a map costs about 0.6 of one with the monodromy), and
/// the one accepted is mapped again with it.
fn backtrack(
    map: &mut PeriodMap,
    y: &[f64; 6],
    step: &Vector6<f64>,
    residual: f64,
) -> Option<([f64; 6], MapImage, f64)> {
    let mut lambda = 1.0;
    for halving in 0..=MAX_HALVINGS {
        let yt: [f64; 6] = std::array::from_fn(|i| y[i] + lambda * step[i]);
        let image = if halving == 0 {
            map.with_monodromy(yt)
        } else {
            map.map(yt).map(|py| MapImage {
                y: py,
                monodromy: None,
                omega_derivative: None,
                slowest_crossing: None,
            })
        };
        if let Ok(image) = image {
            let rt = scaled_residual(&yt, &image.y);
            if rt <= (1.0 - ARMIJO * lambda) * residual {
                if image.monodromy.is_some() {
                    return Some((yt, image, rt));
                }
                let image = map.with_monodromy(yt).ok()?;
                let rt = scaled_residual(&yt, &image.y);
                return Some((yt, image, rt));
            }
        }
        lambda *= 0.5;
    }
    None
}

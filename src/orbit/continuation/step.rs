//! One continuation step: the tangent of the branch, and Newton's corrector on the extended
//! system `[P(y, p) - y; t . (x - x_pred)] = 0`, which stays regular through a fold.

use nalgebra::{SMatrix, SVector};

use super::system::{Jacobian, Linearised, System, Vector7, state};
use crate::orbit::OrbitError;

type Matrix7 = SMatrix<f64, 7, 7>;

/// The bordered matrix `[J; t^T]`.
fn bordered(j: &Jacobian, t: &Vector7) -> Matrix7 {
    Matrix7::from_fn(|i, k| if i < 6 { j[(i, k)] } else { t[k] })
}

/// The unit tangent of the branch where the Jacobian is `j`: the null vector of `J`, oriented
/// like `previous` (`[J; previous^T] t = [0; 1]`, then normalised). `None` when the bordered
/// matrix is singular (`previous` orthogonal to the branch).
pub fn tangent(j: &Jacobian, previous: &Vector7) -> Option<Vector7> {
    let mut rhs = Vector7::zeros();
    rhs[6] = 1.0;
    let t = bordered(j, previous).lu().solve(&rhs)?;
    let n = t.norm();
    (n.is_finite() && n > 0.0).then(|| t / n)
}

/// A corrected point and the Newton iterations it took.
pub struct Corrected<'m> {
    pub lin: Linearised<'m>,
    pub iterations: u32,
}

/// Newton on the extended system from `predicted`, on the hyperplane through it normal to
/// `t`, until the scaled residual is at most `tolerance`. A propagation that blows up, a
/// residual that grows twice running, or `max_iterations` without convergence fail.
pub fn correct<'m>(
    sys: &System<'m>,
    predicted: &Vector7,
    t: &Vector7,
    tolerance: f64,
    max_iterations: u32,
) -> Result<Corrected<'m>, OrbitError> {
    let mut x = *predicted;
    let mut growing = 0;
    let mut last = f64::INFINITY;
    for iteration in 0..=max_iterations {
        let lin = sys
            .linearise(&x)
            .map_err(|source| OrbitError::Diverged { iteration, source })?;
        let arc = t.dot(&(x - predicted));
        let scale = x.amax().max(1.0);
        if lin.residual <= tolerance && arc.abs() <= tolerance * scale {
            return Ok(Corrected {
                lin,
                iterations: iteration,
            });
        }
        growing = if lin.residual > last { growing + 1 } else { 0 };
        let fail = |reason: &str| OrbitError::NotConverged {
            iterations: iteration,
            residual: lin.residual,
            tolerance,
            reason: reason.to_string(),
            state: state(&x),
        };
        if growing == 2 {
            return Err(fail("the corrector's residual grew twice running"));
        }
        if iteration == max_iterations {
            return Err(fail("corrector iteration limit reached"));
        }
        last = lin.residual;
        let d = lin.defect();
        let rhs = SVector::<f64, 7>::from_fn(|i, _| if i < 6 { -d[i] } else { -arc });
        let Some(dx) = bordered(&lin.jacobian, t).lu().solve(&rhs) else {
            return Err(fail("the extended Jacobian is singular"));
        };
        if !dx.iter().all(|v| v.is_finite()) {
            return Err(fail("the corrector step is not finite"));
        }
        x += dx;
    }
    unreachable!("the loop returns at max_iterations")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a linear "branch" `J x = 0` with a known null vector, the tangent is that vector,
    /// oriented like the hint.
    #[test]
    fn tangent_is_the_oriented_null_vector() {
        let mut j = Jacobian::zeros();
        for i in 0..6 {
            j[(i, i)] = 1.0 + i as f64;
            j[(i, 6)] = -(1.0 + i as f64) * 0.5; // x_i = 0.5 p on the branch
        }
        let mut hint = Vector7::zeros();
        hint[6] = -1.0;
        let t = tangent(&j, &hint).unwrap();
        let expect = Vector7::from_fn(|i, _| if i < 6 { 0.5 } else { 1.0 }).normalize();
        assert!((t + expect).norm() < 1e-14, "{t}");
        assert!((j * t).norm() < 1e-14);
    }
}

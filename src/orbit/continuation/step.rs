//! One continuation step: the tangent of the branch, and Newton's corrector on the extended
//! system `[residual(z); n . (x - x_pred)] = 0`, which stays regular through a fold. The
//! hyperplane's normal `n` lies in the branch's geometry `x = (y_0, p)` (the legs' other
//! starts follow it).

use nalgebra::{DMatrix, DVector};

use super::system::{Linearised, System, Vector7};
use crate::orbit::OrbitError;

/// The bordered matrix `[J; row^T]`.
fn bordered(j: &DMatrix<f64>, row: &DVector<f64>) -> DMatrix<f64> {
    let n = j.ncols();
    DMatrix::from_fn(n, n, |i, k| if i < n - 1 { j[(i, k)] } else { row[k] })
}

/// The tangent of the branch where the Jacobian is `j`: the null vector of `J`, oriented
/// like `previous` (`[J; previous^T] t = [0; 1]`), scaled so its part in `(y_0, p)` has unit
/// length. `None` when the bordered matrix is singular (`previous` orthogonal to the branch).
pub fn tangent(sys: &System, j: &DMatrix<f64>, previous: &DVector<f64>) -> Option<DVector<f64>> {
    let n = j.ncols();
    let mut rhs = DVector::zeros(n);
    rhs[n - 1] = 1.0;
    let t = bordered(j, previous).lu().solve(&rhs)?;
    let len = sys.project(&t).norm();
    (len.is_finite() && len > 0.0).then(|| t / len)
}

/// A corrected point and the Newton iterations it took.
pub struct Corrected<'m> {
    pub lin: Linearised<'m>,
    pub iterations: u32,
}

/// Newton on the extended system from `predicted`, on the hyperplane through it normal to
/// `normal` (in `(y_0, p)`), until the scaled residual is at most `tolerance`. A propagation
/// that blows up, a residual that grows twice running, or `max_iterations` without
/// convergence fail.
pub fn correct<'m>(
    sys: &System<'m>,
    predicted: &DVector<f64>,
    normal: &Vector7,
    tolerance: f64,
    max_iterations: u32,
) -> Result<Corrected<'m>, OrbitError> {
    let row = sys.widen(normal);
    let n = sys.dim();
    let mut z = predicted.clone();
    let mut growing = 0;
    let mut last = f64::INFINITY;
    for iteration in 0..=max_iterations {
        let lin = sys
            .linearise(&z)
            .map_err(|source| OrbitError::Diverged { iteration, source })?;
        let arc = row.dot(&(&z - predicted));
        let scale = z.amax().max(1.0);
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
            state: sys.leg_state(&z, 0),
        };
        if growing == 2 {
            return Err(fail("the corrector's residual grew twice running"));
        }
        if iteration == max_iterations {
            return Err(fail("corrector iteration limit reached"));
        }
        last = lin.residual;
        let d = lin.defect(sys);
        let rhs = DVector::from_fn(n, |i, _| if i < n - 1 { -d[i] } else { -arc });
        let Some(dz) = bordered(&lin.jacobian, &row).lu().solve(&rhs) else {
            return Err(fail("the extended Jacobian is singular"));
        };
        if !dz.iter().all(|v| v.is_finite()) {
            return Err(fail("the corrector step is not finite"));
        }
        z += dz;
    }
    unreachable!("the loop returns at max_iterations")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::orbit::continuation::Parameter;
    use crate::solve::{OperatingPoint, SolveSettings};

    /// On a linear "branch" `J x = 0` with a known null vector, the tangent is that vector,
    /// oriented like the hint, with unit length in `(y_0, p)`.
    #[test]
    fn tangent_is_the_oriented_null_vector() {
        let model = Model::new(&crate::GearTrainParams::load("ratio1").unwrap()).unwrap();
        let op = OperatingPoint::new(1.0, 0.0);
        let sys = System::new(&model, op, Parameter::Omega, 1, &SolveSettings::default());
        assert_eq!(sys.legs(), 1);
        let mut j = DMatrix::zeros(6, 7);
        for i in 0..6 {
            j[(i, i)] = 1.0 + i as f64;
            j[(i, 6)] = -(1.0 + i as f64) * 0.5; // x_i = 0.5 p on the branch
        }
        let mut hint = DVector::zeros(7);
        hint[6] = -1.0;
        let t = tangent(&sys, &j, &hint).unwrap();
        let expect = Vector7::from_fn(|i, _| if i < 6 { 0.5 } else { 1.0 }).normalize();
        assert!((sys.project(&t) + expect).norm() < 1e-14, "{t}");
        assert!((&j * &t).norm() < 1e-14);
    }
}

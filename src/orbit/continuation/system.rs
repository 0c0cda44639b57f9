//! The extended system of pseudo-arclength continuation in `x = (y, p)`: the period map's
//! residual `P(y, p) - y` and its 6 x 7 Jacobian `[M - I | dP/dp]`.
//!
//! `M = dP/dy` is the exact monodromy ([`PeriodMap::with_monodromy`]); so is `dP/dOmega`
//! without static transmission error (`MapImage::omega_derivative`). Otherwise (`dP/dphi`, and
//! `dP/dOmega` with transmission error) `dP/dp` is a forward finite difference in the
//! parameter (step [`fd_step`]): the difference's error, about `1e-6` relative, only slows
//! Newton's convergence from quadratic to a rate near `1e-6` per iteration, and the converged
//! point does not depend on it (see docs/branches.md).

use nalgebra::{SMatrix, SVector, Vector6};

use super::Parameter;
use crate::error::Result;
use crate::model::Model;
use crate::orbit::{MapImage, PeriodMap, scaled_residual};
use crate::solve::{OperatingPoint, SolveSettings};

pub type Vector7 = SVector<f64, 7>;
pub type Jacobian = SMatrix<f64, 6, 7>;

/// Step of the difference `dP/dp`: near the square root of machine epsilon times the
/// parameter's scale, balancing truncation (`d`) against rounding (`eps / d`).
pub fn fd_step(p: f64) -> f64 {
    1e-7 * p.abs().max(1.0)
}

/// The orbits of one model over one parameter: period `k` system periods, all else fixed.
pub struct System<'m> {
    pub model: &'m Model,
    /// The operating point whose other coordinate stays fixed.
    pub base: OperatingPoint,
    pub parameter: Parameter,
    pub period_multiple: u32,
    pub solve: SolveSettings,
}

/// The extended system linearised at `x`: the map built there, its image and Jacobian.
pub struct Linearised<'m> {
    pub x: Vector7,
    pub map: PeriodMap<'m>,
    pub image: MapImage,
    pub jacobian: Jacobian,
    /// `scaled_residual(y, P(y))`.
    pub residual: f64,
}

/// `(y, p)` as one vector.
pub fn join(y: &[f64; 6], p: f64) -> Vector7 {
    Vector7::from_fn(|i, _| if i < 6 { y[i] } else { p })
}

/// The state part of `x`.
pub fn state(x: &Vector7) -> [f64; 6] {
    std::array::from_fn(|i| x[i])
}

impl<'m> System<'m> {
    pub fn point(&self, p: f64) -> OperatingPoint {
        self.parameter.point(self.base, p)
    }

    /// The period map at parameter `p`.
    pub fn map_at(&self, p: f64) -> Result<PeriodMap<'m>> {
        PeriodMap::new(self.model, self.point(p), self.period_multiple, &self.solve)
    }

    /// `P(y, p) - y` and `[M - I | dP/dp]` at `x = (y, p)`.
    pub fn linearise(&self, x: &Vector7) -> Result<Linearised<'m>> {
        let (y, p) = (state(x), x[6]);
        let mut map = self.map_at(p)?;
        let image = map.with_monodromy(y)?;
        let dp = match (self.parameter, image.omega_derivative) {
            (Parameter::Omega, Some(d)) => d,
            _ => self.parameter_derivative(&y, p, &image.y)?,
        };
        let m = image.monodromy.expect("mapped with the monodromy");
        let mut jacobian = Jacobian::zeros();
        for i in 0..6 {
            for j in 0..6 {
                jacobian[(i, j)] = m[(i, j)] - if i == j { 1.0 } else { 0.0 };
            }
            jacobian[(i, 6)] = dp[i];
        }
        let residual = scaled_residual(&y, &image.y);
        Ok(Linearised {
            x: *x,
            map,
            image,
            jacobian,
            residual,
        })
    }
}

impl System<'_> {
    /// `dP/dp` at `(y, p)`, `py = P(y, p)`: a forward difference (one map more than the
    /// point's own), backward where the forward neighbour would leave the phase's canonical
    /// cell `[0, g/z2)` (the schedule reduces the phase there, which shifts its frame: the
    /// map is not continuous across).
    fn parameter_derivative(&self, y: &[f64; 6], p: f64, py: &[f64; 6]) -> Result<[f64; 6]> {
        let mut d = fd_step(p);
        if self.parameter == Parameter::Phase {
            let cell = |q: f64| self.model.phasing.canonical(q);
            if cell(p + d) < cell(p) {
                d = -d;
            }
        }
        let near = self.map_at(p + d)?.map(*y)?;
        Ok(std::array::from_fn(|i| (near[i] - py[i]) / d))
    }
}

impl Linearised<'_> {
    /// `P(y) - y`.
    pub fn defect(&self) -> Vector6<f64> {
        Vector6::from_fn(|i, _| self.image.y[i] - self.x[i])
    }
}

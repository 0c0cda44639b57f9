//! The extended system of pseudo-arclength continuation, by multiple shooting: the orbit's
//! period split into legs at whole stage-I cycles `0 = c_0 < c_1 < ... < c_m`, the unknowns
//! `z = (y_0, ..., y_{m-1}, p)` (the state at each leg's start, and the parameter), the
//! residual `Phi_i(y_i, p) - y_{i+1}` (with `y_m = y_0`) and its `6m x (6m + 1)` Jacobian:
//! `M_i` on `y_i`, `-I` on `y_{i+1}`, `dPhi_i/dp` on `p`.
//!
//! A long period of a very unstable orbit (largest multiplier `10^4 .. 10^8` on the middle
//! branch of a fold) would make the single map `P = Phi_{m-1} ... Phi_0` too ill-conditioned
//! for Newton: its round-off, amplified by the multiplier, exceeds the tolerance. Each leg
//! spans at most [`LEG_CYCLES`] cycles, so its own growth stays moderate (Seydel, "Practical
//! Bifurcation and Stability Analysis", 3rd ed., section 7.3.2). With one leg this is single
//! shooting, `[M - I | dP/dp]`.
//!
//! `M_i = dPhi_i/dy` is the exact monodromy of the leg ([`PeriodMap::leg`]); so is
//! `dPhi_i/dOmega` without static transmission error (`MapImage::omega_derivative`). Otherwise
//! (`dP/dphi`, and `dP/dOmega` with transmission error) `dPhi_i/dp` is a forward finite
//! difference in the parameter (step [`fd_step`]): the difference's error, about `1e-7`
//! relative, only slows Newton's convergence from quadratic to a rate of that order per
//! iteration, and the converged point does not depend on it (see docs/branches.md).

use nalgebra::{DMatrix, DVector, Matrix6, SVector};

use super::Parameter;
use crate::error::Result;
use crate::model::Model;
use crate::orbit::{Graze, MapImage, PeriodMap, scaled_residual};
use crate::solve::{OperatingPoint, SolveSettings};

/// `(y_0, p)`: the state at the start of the period and the parameter, the branch's geometry.
pub type Vector7 = SVector<f64, 7>;

/// Stage-I cycles per leg at most: a leg of an orbit with largest multiplier `10^8` over 48
/// cycles grows by about `10^(8/6)` (docs/branches.md).
pub const LEG_CYCLES: u32 = 8;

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
    /// The legs' bounds `c_0 = 0, ..., c_m` in stage-I cycles.
    pub bounds: Vec<f64>,
}

/// The extended system linearised at `z`: the map built there, each leg's image, the
/// Jacobian.
pub struct Linearised<'m> {
    pub z: DVector<f64>,
    pub map: PeriodMap<'m>,
    pub images: Vec<MapImage>,
    pub jacobian: DMatrix<f64>,
    /// The largest leg's `scaled_residual(y_{i+1}, Phi_i(y_i))`.
    pub residual: f64,
}

/// The bounds of `m` legs over `cycles` stage-I cycles, each at most [`LEG_CYCLES`] long,
/// at whole cycles.
pub fn leg_bounds(cycles: u32) -> Vec<f64> {
    let m = cycles.div_ceil(LEG_CYCLES).max(1);
    (0..=m)
        .map(|i| ((i as f64 * cycles as f64) / m as f64).round())
        .collect()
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
    /// The system of `k`-period orbits, with legs for the period's length.
    pub fn new(
        model: &'m Model,
        base: OperatingPoint,
        parameter: Parameter,
        period_multiple: u32,
        solve: &SolveSettings,
    ) -> Self {
        let cycles = model.phasing.system_period_cycles() * period_multiple;
        System {
            model,
            base,
            parameter,
            period_multiple,
            solve: solve.clone(),
            bounds: leg_bounds(cycles),
        }
    }

    pub fn point(&self, p: f64) -> OperatingPoint {
        self.parameter.point(self.base, p)
    }

    /// Legs `m`.
    pub fn legs(&self) -> usize {
        self.bounds.len() - 1
    }

    /// Unknowns `6m + 1`.
    pub fn dim(&self) -> usize {
        6 * self.legs() + 1
    }

    /// The period map at parameter `p`.
    pub fn map_at(&self, p: f64) -> Result<PeriodMap<'m>> {
        PeriodMap::new(self.model, self.point(p), self.period_multiple, &self.solve)
    }

    /// The leg start `i` of `z`.
    pub fn leg_state(&self, z: &DVector<f64>, i: usize) -> [f64; 6] {
        let i = i % self.legs();
        std::array::from_fn(|k| z[6 * i + k])
    }

    /// `(y_0, p)` of `z`.
    pub fn project(&self, z: &DVector<f64>) -> Vector7 {
        Vector7::from_fn(|i, _| if i < 6 { z[i] } else { z[self.dim() - 1] })
    }

    /// `v` in the unknowns `z`: `(v_y, 0, ..., 0, v_p)`.
    pub fn widen(&self, v: &Vector7) -> DVector<f64> {
        let n = self.dim();
        DVector::from_fn(n, |i, _| match i {
            i if i < 6 => v[i],
            i if i == n - 1 => v[6],
            _ => 0.0,
        })
    }

    /// The full unknowns of the orbit through `y0` at `p`: each leg's start marched from `y0`.
    pub fn shot_through(&self, y0: [f64; 6], p: f64) -> Result<DVector<f64>> {
        let mut map = self.map_at(p)?;
        let mut z = DVector::zeros(self.dim());
        let mut y = y0;
        for i in 0..self.legs() {
            z.rows_mut(6 * i, 6).copy_from_slice(&y);
            if i + 1 < self.legs() {
                y = map.leg(self.bounds[i], self.bounds[i + 1], y, false)?.y;
            }
        }
        z[self.dim() - 1] = p;
        Ok(z)
    }

    /// The residuals `Phi_i(y_i, p) - y_{i+1}` and the Jacobian at `z`.
    pub fn linearise(&self, z: &DVector<f64>) -> Result<Linearised<'m>> {
        let (m, n) = (self.legs(), self.dim());
        let p = z[n - 1];
        let mut map = self.map_at(p)?;
        let mut images = Vec::with_capacity(m);
        for i in 0..m {
            let y = self.leg_state(z, i);
            images.push(map.leg(self.bounds[i], self.bounds[i + 1], y, true)?);
        }
        let mut jacobian = DMatrix::zeros(6 * m, n);
        let mut residual: f64 = 0.0;
        for (i, image) in images.iter().enumerate() {
            let mi = image.monodromy.expect("mapped with the monodromy");
            let next = (i + 1) % m;
            for r in 0..6 {
                for c in 0..6 {
                    jacobian[(6 * i + r, 6 * i + c)] += mi[(r, c)];
                }
                jacobian[(6 * i + r, 6 * next + r)] -= 1.0;
            }
            let dp = match (self.parameter, image.omega_derivative) {
                (Parameter::Omega, Some(d)) => d,
                _ => self.parameter_derivative(i, &self.leg_state(z, i), p, &image.y)?,
            };
            for r in 0..6 {
                jacobian[(6 * i + r, n - 1)] = dp[r];
            }
            residual = residual.max(scaled_residual(&self.leg_state(z, next), &image.y));
        }
        Ok(Linearised {
            z: z.clone(),
            map,
            images,
            jacobian,
            residual,
        })
    }

    /// `dPhi_i/dp` at `(y, p)`, `py = Phi_i(y, p)`: a forward difference (one leg more than
    /// the point's own), backward where the forward neighbour would leave the phase's
    /// canonical cell `[0, g/z2)` (the schedule reduces the phase there, which shifts its
    /// frame: the map is not continuous across).
    fn parameter_derivative(
        &self,
        i: usize,
        y: &[f64; 6],
        p: f64,
        py: &[f64; 6],
    ) -> Result<[f64; 6]> {
        let mut d = fd_step(p);
        if self.parameter == Parameter::Phase {
            let cell = |q: f64| self.model.phasing.canonical(q);
            if cell(p + d) < cell(p) {
                d = -d;
            }
        }
        let near = self
            .map_at(p + d)?
            .leg(self.bounds[i], self.bounds[i + 1], *y, false)?
            .y;
        Ok(std::array::from_fn(|k| (near[k] - py[k]) / d))
    }
}

impl Linearised<'_> {
    /// `Phi_i(y_i) - y_{i+1}`, all legs.
    pub fn defect(&self, sys: &System) -> DVector<f64> {
        let m = self.images.len();
        DVector::from_fn(6 * m, |r, _| {
            let (i, k) = (r / 6, r % 6);
            self.images[i].y[k] - sys.leg_state(&self.z, i + 1)[k]
        })
    }

    /// The orbit's monodromy `M_{m-1} ... M_0`.
    pub fn monodromy(&self) -> Matrix6<f64> {
        self.images.iter().fold(Matrix6::identity(), |acc, im| {
            im.monodromy.expect("mapped with the monodromy") * acc
        })
    }

    /// The slowest boundary crossing over all legs.
    pub fn slowest_crossing(&self) -> Option<Graze> {
        self.images
            .iter()
            .filter_map(|im| im.slowest_crossing)
            .min_by(|a, b| {
                a.relative_velocity
                    .abs()
                    .total_cmp(&b.relative_velocity.abs())
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legs_cover_the_period_in_whole_cycles_of_at_most_leg_cycles() {
        assert_eq!(leg_bounds(2), vec![0.0, 2.0]);
        assert_eq!(leg_bounds(LEG_CYCLES), vec![0.0, LEG_CYCLES as f64]);
        for cycles in [9, 25, 48, 96] {
            let b = leg_bounds(cycles);
            assert_eq!(*b.last().unwrap(), cycles as f64);
            for w in b.windows(2) {
                let len = w[1] - w[0];
                assert!(len >= 1.0 && len <= LEG_CYCLES as f64, "{cycles}: {b:?}");
                assert_eq!(len.fract(), 0.0);
            }
        }
    }
}

//! Whether a Poincare section is a linear approach to a fixed point of the `p`-period map: the
//! evidence of settling that a short section can give (docs/verdict.md, "A linear approach").
//!
//! Near a fixed point `x*` of the map `P_p`, `x_(i+p) - x* = M (x_i - x*)` with `M` its
//! monodromy, so the differences `e_i = x_(i+p) - x_i` obey `e_(i+p) = M e_i`. Once the
//! faster modes have died out the slowest real multiplier or complex pair governs, and then
//! `e_(i+2p) = a0 e_i + a1 e_(i+p)` with the same two numbers for every coordinate (a
//! minimal-polynomial fit, as in minimal polynomial extrapolation): the roots of
//! `z^2 - a1 z - a0` are the governing multipliers. A quasi-periodic or chaotic section is
//! either not fitted by such a recurrence or has a root on or outside the unit circle.

use crate::solve::StateVector;

/// Largest relative residual of the recurrence fit for the section to count as a linear approach.
pub const FIT_TOLERANCE: f64 = 0.05;
/// Largest governing multiplier modulus counted as an approach: closer to 1 a slow approach and
/// an invariant circle are not told apart by a short section.
pub const MAX_APPROACH_MODULUS: f64 = 0.995;
/// Fewest equations (vector recurrences) the fit needs, so that six coordinates per equation
/// overdetermine the two coefficients several times.
pub const MIN_FIT_EQUATIONS: usize = 4;

/// A section fitted as a linear approach: the governing multiplier's modulus per `p` system
/// periods and the fit's relative residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    pub period: usize,
    pub modulus: f64,
    pub residual: f64,
}

/// The linear approach of `points` to a fixed point of the `p`-period map, when the section is
/// one: fitted with [`MIN_FIT_EQUATIONS`] or more, residual at most [`FIT_TOLERANCE`], governing
/// modulus at most [`MAX_APPROACH_MODULUS`].
pub fn linear_approach(points: &[StateVector], p: usize) -> Option<Approach> {
    let e: Vec<StateVector> = (0..points.len().checked_sub(p)?)
        .map(|i| StateVector::from_fn(points[i].dof(), |k| points[i + p][k] - points[i][k]))
        .collect();
    let equations = e.len().checked_sub(2 * p)?;
    if p == 0 || equations < MIN_FIT_EQUATIONS {
        return None;
    }
    let fit = fit_one(&e, p).filter(|f| f.residual <= FIT_TOLERANCE);
    let fit = fit.or_else(|| fit_two(&e, p))?;
    (fit.residual <= FIT_TOLERANCE && fit.modulus <= MAX_APPROACH_MODULUS).then_some(fit)
}

fn dot(a: &StateVector, b: &StateVector) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `e_(i+p) = mu e_i`: one real multiplier.
fn fit_one(e: &[StateVector], p: usize) -> Option<Approach> {
    let pairs = || (0..e.len() - p).map(|i| (&e[i], &e[i + p]));
    let (num, den) = pairs().fold((0.0, 0.0), |(n, d), (a, b)| (n + dot(a, b), d + dot(a, a)));
    if den <= 0.0 {
        return None;
    }
    let mu = num / den;
    let (res, norm) = pairs().fold((0.0, 0.0), |(r, n), (a, b)| {
        let miss = StateVector::from_fn(a.dof(), |k| b[k] - mu * a[k]);
        (r + dot(&miss, &miss), n + dot(b, b))
    });
    relative(res, norm).map(|residual| Approach {
        period: p,
        modulus: mu.abs(),
        residual,
    })
}

/// `e_(i+2p) = a0 e_i + a1 e_(i+p)`: a complex pair or two real multipliers.
fn fit_two(e: &[StateVector], p: usize) -> Option<Approach> {
    let triples = || (0..e.len() - 2 * p).map(|i| (&e[i], &e[i + p], &e[i + 2 * p]));
    let (mut g, mut b) = ([[0.0; 2]; 2], [0.0; 2]);
    for (x0, x1, x2) in triples() {
        g[0][0] += dot(x0, x0);
        g[0][1] += dot(x0, x1);
        g[1][1] += dot(x1, x1);
        b[0] += dot(x0, x2);
        b[1] += dot(x1, x2);
    }
    let det = g[0][0] * g[1][1] - g[0][1] * g[0][1];
    // collinear differences: one mode, which `fit_one` judges
    if det.is_nan() || det <= 1e-12 * (g[0][0] + g[1][1]).powi(2) {
        return None;
    }
    let a0 = (b[0] * g[1][1] - b[1] * g[0][1]) / det;
    let a1 = (g[0][0] * b[1] - g[0][1] * b[0]) / det;
    let (res, norm) = triples().fold((0.0, 0.0), |(r, n), (x0, x1, x2)| {
        let miss = StateVector::from_fn(x0.dof(), |k| x2[k] - a0 * x0[k] - a1 * x1[k]);
        (r + dot(&miss, &miss), n + dot(x2, x2))
    });
    let disc = a1 * a1 + 4.0 * a0;
    let modulus = if disc < 0.0 {
        (-a0).sqrt()
    } else {
        0.5 * (a1.abs() + disc.sqrt())
    };
    relative(res, norm).map(|residual| Approach {
        period: p,
        modulus,
        residual,
    })
}

fn relative(res: f64, norm: f64) -> Option<f64> {
    (norm > 0.0).then(|| (res / norm).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x_i = x* + r^i (cos(i t) v + sin(i t) w)`: a complex pair of modulus `r`.
    fn spiral(r: f64, t: f64, n: usize) -> Vec<StateVector> {
        (0..n)
            .map(|i| {
                let (c, s) = ((i as f64 * t).cos(), (i as f64 * t).sin());
                let a = r.powi(i as i32) * 1e-3;
                [
                    1.0 + a * c,
                    0.5 + a * s,
                    2.0 + a * (c + s),
                    0.0,
                    a * c,
                    -a * s,
                ]
                .into()
            })
            .collect()
    }

    #[test]
    fn a_spiral_in_is_an_approach_with_its_modulus() {
        let f = linear_approach(&spiral(0.95, 0.35, 16), 1).expect("an approach");
        assert!((f.modulus - 0.95).abs() < 1e-9, "{f:?}");
        assert!(f.residual < 1e-9, "{f:?}");
    }

    #[test]
    fn a_circle_is_not_an_approach() {
        assert_eq!(linear_approach(&spiral(1.0, 0.35, 16), 1), None);
    }

    #[test]
    fn a_real_decay_is_an_approach_through_one_multiplier() {
        let pts: Vec<StateVector> = (0..10)
            .map(|i| [1.0 + 1e-3 * (-0.8f64).powi(i), 0.0, 1.0, 0.0, 0.0, 0.0].into())
            .collect();
        let f = linear_approach(&pts, 1).expect("an approach");
        assert!((f.modulus - 0.8).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn a_chaotic_sequence_is_not_an_approach() {
        // the logistic map at r = 4 in the first coordinate, its square in the second
        let mut x = 0.3;
        let pts: Vec<StateVector> = (0..40)
            .map(|_| {
                x = 4.0 * x * (1.0 - x);
                [x, x * x, 0.0, 0.0, 0.0, 0.0].into()
            })
            .collect();
        assert_eq!(linear_approach(&pts, 1), None);
        assert_eq!(linear_approach(&pts, 2), None);
    }

    #[test]
    fn too_few_points_give_no_verdict_of_approach() {
        assert_eq!(linear_approach(&spiral(0.9, 0.35, 6), 1), None);
    }
}

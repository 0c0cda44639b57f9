//! The Poincare section (the state once per system period) as a periodicity diagnostic.

use crate::solve::StateVector;

/// Default tolerance of [`poincare_period`] (relative to the section's spread).
pub const POINCARE_TOLERANCE: f64 = 1e-5;

/// Smallest `p >= 1` such that the section repeats with period `p` (every point within `tol`
/// of the point `p` periods later, in the max norm relative to the section's spread), or `None`
/// when no period up to half the section length fits: quasi-periodic or chaotic, or not settled.
/// `Some(1)` is a response with the system period, `Some(2)` a period-doubled one, and so on.
pub fn poincare_period(points: &[StateVector], tol: f64) -> Option<usize> {
    if points.len() < 2 {
        return None;
    }
    let limit = tol * section_scale(points);
    // stops at the first point that does not repeat, so a long section costs little per p
    (1..=points.len() / 2)
        .find(|&p| (0..points.len() - p).all(|i| distance(&points[i], &points[i + p]) <= limit))
}

/// Max-norm distance of two states.
fn distance(a: &StateVector, b: &StateVector) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The mismatch `|x_(i+p) - x_i|` of each section point with the point `p` periods later, in the
/// max norm relative to the section's spread (each coordinate's range, or its largest
/// magnitude when that is larger); empty when `p` is not shorter than the section.
pub fn section_mismatch(points: &[StateVector], p: usize) -> Vec<f64> {
    if p == 0 || p >= points.len() {
        return Vec::new();
    }
    let scale = section_scale(points);
    (0..points.len() - p)
        .map(|i| distance(&points[i], &points[i + p]) / scale)
        .collect()
}

/// The scale of [`section_mismatch`].
fn section_scale(points: &[StateVector]) -> f64 {
    let values = points.first().map_or(0, |p| p.len());
    (0..values)
        .map(|k| {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p[k]), hi.max(p[k]))
                });
            (hi - lo).max(points.iter().map(|p| p[k].abs()).fold(0.0, f64::max))
        })
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64) -> StateVector {
        [x, 0.0, 1.0, 0.0, 0.0, 0.0].into()
    }

    #[test]
    fn detects_period_one_two_and_none() {
        assert_eq!(poincare_period(&[pt(1.0); 6], 1e-6), Some(1));
        let two: Vec<_> = (0..8)
            .map(|i| pt(if i % 2 == 0 { 1.0 } else { 2.0 }))
            .collect();
        assert_eq!(poincare_period(&two, 1e-6), Some(2));
        // an irrational rotation never repeats
        let quasi: Vec<_> = (0..20)
            .map(|i| pt((i as f64 * 2f64.sqrt()).fract()))
            .collect();
        assert_eq!(poincare_period(&quasi, 1e-6), None);
    }
}

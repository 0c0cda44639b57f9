//! Spectrum and the optimal-phase rule on signals whose answer is known.

use gearphase::measure::{SpectrumAnalyzer, find_optimal_phases};

#[test]
fn spectrum_of_a_sinusoid_has_its_order_and_amplitude() {
    let spc = 64.0;
    let cycles = 50.0;
    let n = (spc * cycles) as usize;
    let signal: Vec<f64> = (0..n)
        .map(|i| {
            let c = i as f64 / spc;
            0.3 + 1.7 * (2.0 * std::f64::consts::PI * 3.0 * c + 0.4).sin()
                + 0.25 * (2.0 * std::f64::consts::PI * 0.5 * c).cos()
        })
        .collect();
    let s = SpectrumAnalyzer::new(n).analyze(&signal, spc);
    let (order, amp) = s.peak().unwrap();
    assert!((order - 3.0).abs() < 1e-12, "peak at order {order}");
    assert!((amp - 1.7).abs() < 1e-9, "amplitude {amp}");
    let half = s
        .order
        .iter()
        .position(|o| (*o - 0.5).abs() < 1e-12)
        .unwrap();
    assert!((s.amplitude[half] - 0.25).abs() < 1e-9);
    // the mean is removed: nothing at DC
    assert!(s.amplitude[0] < 1e-9);
    assert_eq!(s.order.len(), n / 2 + 1);
}

fn curve(n: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
    (0..n).map(|i| f(i as f64 / n as f64)).collect()
}

const TAU: f64 = 2.0 * std::f64::consts::PI;

#[test]
fn single_minimum_is_found_and_refined_between_grid_points() {
    // minimum of 1 - 0.2 cos(2 pi (x - 0.3)/range) at phase 0.3 range, off the grid
    let range = 0.5;
    let y = curve(41, |x| 1.0 - 0.2 * (TAU * (x - 0.3)).cos());
    let v = find_optimal_phases(&y, range, 0.01);
    assert!(!v.no_effect);
    assert_eq!(v.optimal.len(), 1);
    let p = v.optimal[0].phase;
    assert!(
        (p - 0.3 * range).abs() < 0.1 * range / 41.0,
        "refined phase {p}"
    );
    assert!((v.optimal[0].rms - 0.8).abs() < 1e-3);
}

#[test]
fn several_minima_are_all_reported() {
    let y = curve(60, |x| 2.0 + (3.0 * TAU * x).cos());
    let v = find_optimal_phases(&y, 1.0, 0.01);
    let phases: Vec<f64> = v.optimal.iter().map(|o| o.phase).collect();
    assert_eq!(phases.len(), 3, "{phases:?}");
    for (p, e) in phases.iter().zip([1.0 / 6.0, 0.5, 5.0 / 6.0]) {
        assert!((p - e).abs() < 1e-3, "{p} vs {e}");
    }
}

#[test]
fn flat_curve_has_no_effect_and_no_optimal_phase() {
    let y = curve(41, |x| 1.0 + 0.004 * (TAU * x).sin());
    let v = find_optimal_phases(&y, 0.04, 0.01);
    assert!(v.no_effect);
    assert!(v.optimal.is_empty());
}

#[test]
fn minimum_at_the_wrap_around_is_found() {
    // minimum exactly at phase 0 and one just before the end of the range
    let y = curve(40, |x| 1.0 - 0.3 * (TAU * x).cos());
    let v = find_optimal_phases(&y, 0.25, 0.01);
    assert_eq!(v.optimal.len(), 1);
    assert!(v.optimal[0].phase.abs() < 1e-9 || (0.25 - v.optimal[0].phase) < 1e-9);
    let y = curve(40, |x| 1.0 - 0.3 * (TAU * (x - 0.99)).cos());
    let v = find_optimal_phases(&y, 0.25, 0.01);
    assert_eq!(v.optimal.len(), 1);
    assert!(
        (v.optimal[0].phase - 0.99 * 0.25).abs() < 0.25 / 400.0,
        "{}",
        v.optimal[0].phase
    );
}

#[test]
fn shallow_minimum_below_tolerance_is_not_optimal() {
    // deep minimum at 0.25, a 0.2 % dip at 0.75 on a curve of mean ~1
    let y = curve(80, |x| {
        1.0 - 0.2 * (-((x - 0.25) / 0.05).powi(2)).exp()
            - 0.002 * (-((x - 0.75) / 0.02).powi(2)).exp()
    });
    let v = find_optimal_phases(&y, 1.0, 0.01);
    assert_eq!(v.optimal.len(), 1, "{:?}", v.optimal);
    assert!((v.optimal[0].phase - 0.25).abs() < 0.01);
}

#[test]
fn a_small_wiggle_beside_a_deep_minimum_does_not_hide_it() {
    // a 0.3 % bump near the deep minimum: the spec's nearest-maximum depth would be tiny, but
    // sub-tolerance wiggles are merged first
    let y = curve(100, |x| {
        1.0 - 0.3 * (TAU * (x - 0.5)).cos() + 0.003 * (-((x - 0.44) / 0.01).powi(2)).exp()
    });
    let v = find_optimal_phases(&y, 1.0, 0.01);
    assert_eq!(v.optimal.len(), 1, "{:?}", v.optimal);
    assert!((v.optimal[0].phase - 0.5).abs() < 0.02);
}

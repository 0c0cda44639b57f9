//! Several initial states per point ("search the initial conditions map", docs/model.md section 8):
//! spread starts and the test for distinct steady states.

use crate::measure::SteadyState;
use crate::model::Model;

use super::plan::Distinctness;

/// First six primes: the bases of the Halton sequence that spreads the starts.
const HALTON_BASES: [u32; 6] = [2, 3, 5, 7, 11, 13];

/// Radical inverse of `k` in `base` (the Halton sequence), in `[0, 1)`.
fn radical_inverse(mut k: u64, base: u32) -> f64 {
    let b = base as f64;
    let (mut inv, mut f) = (0.0, 1.0 / b);
    while k > 0 {
        inv += (k % base as u64) as f64 * f;
        k /= base as u64;
        f /= b;
    }
    inv
}

/// `count` deterministic initial states at `omega`: start 0 is `base` itself; start `k >= 1` is
/// `base + (2 h_k - 1) * scale` with `h_k` the `k`-th point of the 6-D Halton sequence and
/// `scale = [D, D, D, D Omega, D Omega, D Omega]`, `D = 2 max(1, |u1_static|)`: displacements
/// spread over a few backlash widths around `base` (through separation and back-side contact),
/// velocities of an oscillation of that size at the mesh frequency.
pub fn spread_initial_states(
    model: &Model,
    base: [f64; 6],
    omega: f64,
    count: usize,
) -> Vec<[f64; 6]> {
    let d = 2.0 * model.static_state()[0].abs().max(1.0);
    let scale = [d, d, d, d * omega, d * omega, d * omega];
    (0..count)
        .map(|k| {
            if k == 0 {
                return base;
            }
            let mut y = base;
            for i in 0..6 {
                let h = radical_inverse(k as u64, HALTON_BASES[i]);
                y[i] += (2.0 * h - 1.0) * scale[i];
            }
            y
        })
        .collect()
}

/// True when `a` and `b` are the same steady state under `tol` (see [`Distinctness`]).
pub fn same_steady_state(a: &SteadyState, b: &SteadyState, tol: &Distinctness) -> bool {
    let rms_tol = if a.periodic && b.periodic {
        tol.rms_relative
    } else {
        tol.rms_relative
            .max(2.0 * a.halves_difference.max(b.halves_difference))
    };
    for (&x, &y) in a.rms.iter().zip(&b.rms) {
        let scale = x.abs().max(y.abs()).max(1e-12);
        if (x - y).abs() / scale > rms_tol {
            return false;
        }
    }
    if a.periodic && b.periodic {
        return poincare_distance(a, b) <= tol.poincare;
    }
    true
}

/// Max-norm distance from the last Poincare point of `a` to the nearest Poincare point of `b`
/// (infinite when either has none).
pub fn poincare_distance(a: &SteadyState, b: &SteadyState) -> f64 {
    let Some(pa) = a.poincare.last() else {
        return f64::INFINITY;
    };
    b.poincare
        .iter()
        .map(|pb| {
            pa.iter()
                .zip(pb)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Group steady states (in start order) into distinct ones: `(index of the first start that
/// reached it, how many starts reached it)`.
pub fn distinct_states(states: &[SteadyState], tol: &Distinctness) -> Vec<(usize, usize)> {
    let mut groups: Vec<(usize, usize)> = Vec::new();
    for (k, s) in states.iter().enumerate() {
        match groups
            .iter_mut()
            .find(|(first, _)| same_steady_state(&states[*first], s, tol))
        {
            Some(g) => g.1 += 1,
            None => groups.push((k, 1)),
        }
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_radical_inverse_matches_hand_values() {
        assert_eq!(radical_inverse(1, 2), 0.5);
        assert_eq!(radical_inverse(2, 2), 0.25);
        assert_eq!(radical_inverse(3, 2), 0.75);
        assert!((radical_inverse(1, 3) - 1.0 / 3.0).abs() < 1e-15);
        assert!((radical_inverse(4, 3) - (1.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
    }
}

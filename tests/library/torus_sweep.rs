//! The phase sets of a sweep on three or more stages (issue 26) against a brute force over the
//! phase torus's group, written here from the tooth counts: shifting the time origin by `k`
//! stage-I mesh cycles adds `k r_j` to phase `j` (`r_j` the mesh-frequency ratio of stage `j`
//! to stage I), so two phase sets are one system when some shift maps one onto the other.

use gearphase::GearTrainParams;
use gearphase::phase::MultiStagePhasing;
use gearphase::sweep::{Axis, TorusGrid, torus_phase_sets};

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// `r_j = z3 z5 ... z_(2j-1) / (z2 z4 ... z_(2j-2))` as reduced `(num, den)`, j = 2..n.
fn ratios(teeth: &[u32]) -> Vec<(u64, u64)> {
    let (mut num, mut den) = (1u64, 1u64);
    let mut out = Vec::new();
    for k in (1..teeth.len() - 1).step_by(2) {
        num *= teeth[k + 1] as u64;
        den *= teeth[k] as u64;
        let g = gcd(num, den);
        (num, den) = (num / g, den / g);
        out.push((num, den));
    }
    out
}

/// The group's order: the shifts until every phase is back, `lcm` of the denominators.
fn order(r: &[(u64, u64)]) -> u64 {
    r.iter().fold(1, |acc, &(_, d)| acc / gcd(acc, d) * d)
}

/// `phi` shifted by `k` stage-I cycles, each phase modulo 1 (exact fractions of the shift).
fn shifted(phi: &[f64], r: &[(u64, u64)], k: u64) -> Vec<f64> {
    phi.iter()
        .zip(r)
        .map(|(p, &(n, d))| {
            (p + ((k as u128 * n as u128) % d as u128) as f64 / d as f64).rem_euclid(1.0)
        })
        .collect()
}

/// Distance of two phase sets on the torus (each coordinate modulo 1), max-norm.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(1.0);
            d.min(1.0 - d)
        })
        .fold(0.0, f64::max)
}

fn teeth(preset: &str) -> Vec<u32> {
    let p = GearTrainParams::preset(preset).unwrap();
    p.teeth.gears().copied().collect()
}

/// `full:N` on every shaft: the grid lies in the fundamental box, no two of its phase sets
/// are one system (no shift maps one onto another), and it is the phase map's grid.
#[test]
fn a_full_grid_holds_each_system_once() {
    for preset in ["reducer3", "reducer3-coprime", "reducer4"] {
        let z = teeth(preset);
        let r = ratios(&z);
        let torus = MultiStagePhasing::new(&z);
        let sides = torus.fundamental_sides();
        let n = 4;
        let sets = torus_phase_sets(&torus, &vec![Axis::Full { points: n }; r.len()]).unwrap();
        assert_eq!(sets.len(), n.pow(r.len() as u32), "{preset}");
        for set in &sets {
            assert!(
                set.iter().zip(&sides).all(|(p, s)| (0.0..*s).contains(p)),
                "{preset}"
            );
        }
        let g = order(&r);
        assert_eq!(g, torus.group_order(), "{preset}");
        for (i, a) in sets.iter().enumerate() {
            for k in 1..g {
                let image = shifted(a, &r, k);
                for (j, b) in sets.iter().enumerate() {
                    assert!(
                        distance(&image, b) > 1e-9,
                        "{preset}: set {i} shifted by {k} cycles is set {j}"
                    );
                }
            }
        }
        let grid = TorusGrid::new(&torus, n).unwrap();
        assert_eq!(sets, grid.phases(), "{preset}");
    }
}

/// The fundamental box covers the torus once: of the `N` images of a random phase set under
/// the group, exactly one lies in the box (seeded points; the box's faces have measure zero).
#[test]
fn the_fundamental_box_holds_one_image_of_every_phase_set() {
    let mut seed = 0x2545F4914F6CDD1Du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for preset in ["reducer3", "reducer3-coprime", "reducer4"] {
        let z = teeth(preset);
        let r = ratios(&z);
        let sides = MultiStagePhasing::new(&z).fundamental_sides();
        let g = order(&r);
        for _ in 0..50 {
            let phi: Vec<f64> = r.iter().map(|_| next()).collect();
            let inside = (0..g)
                .filter(|&k| {
                    shifted(&phi, &r, k)
                        .iter()
                        .zip(&sides)
                        .all(|(p, s)| *p < *s)
                })
                .count();
            assert_eq!(inside, 1, "{preset}: {phi:?}");
        }
    }
}

/// A slice (`--phase-axis 2 --phase 0.01,full:5`): shaft 1 held at 0.01, shaft 2 over its side
/// of the box; a wrong number of axes is refused.
#[test]
fn a_slice_holds_the_other_phases_fixed() {
    let torus = MultiStagePhasing::new(&teeth("reducer3"));
    let side = torus.fundamental_sides()[1];
    let axes = [
        Axis::Linear {
            start: 0.01,
            end: 0.01,
            points: 1,
        },
        Axis::Full { points: 5 },
    ];
    let sets = torus_phase_sets(&torus, &axes).unwrap();
    let want: Vec<Vec<f64>> = (0..5).map(|i| vec![0.01, side * i as f64 / 5.0]).collect();
    assert_eq!(sets, want);
    assert!(torus_phase_sets(&torus, &axes[..1]).is_err());
}

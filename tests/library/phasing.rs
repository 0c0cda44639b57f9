//! Phase-configuration theory: hand values, invariance of the stiffness schedule, n-stage group order.

use gearphase::phase::{MultiStagePhasing, TwoStagePhasing, gcd};
use gearphase::solve::MeshSchedule;
use gearphase::stiffness::RectangularWave;
use gearphase::{GearTrainParams, Model};
use proptest::prelude::*;

#[test]
fn phasing_range_and_period_by_hand() {
    // (teeth, g, g/z2, system period in stage-I cycles z2/g)
    for (t, g, range, period) in [
        ([12, 24, 12, 24], 12, 0.5, 2),
        ([12, 25, 13, 24], 1, 0.04, 25),
        ([11, 24, 12, 23], 12, 0.5, 2),
        ([17, 41, 19, 37], 1, 1.0 / 41.0, 41),
        ([14, 28, 21, 42], 7, 0.25, 4),
        ([20, 36, 24, 40], 12, 1.0 / 3.0, 3),
    ] {
        let p = TwoStagePhasing::new(t);
        assert_eq!(p.gcd(), g, "{t:?}");
        assert!((p.phase_range() - range).abs() < 1e-15, "{t:?}");
        assert_eq!(p.system_period_cycles(), period, "{t:?}");
        assert_eq!(p.coprime(), g == 1);
        // shaft angle 2 pi / lcm(z2, z3) is the same range expressed in gear-3 rotation
        assert!(
            (p.phase_of_shaft_angle(p.shaft_angle_range()) - range).abs() < 1e-12,
            "{t:?}"
        );
    }
}

#[test]
fn canonical_phase_reduces_into_the_range() {
    let p = TwoStagePhasing::new([12, 24, 12, 24]);
    assert!((p.canonical(0.6) - 0.1).abs() < 1e-12);
    assert!((p.canonical(-0.1) - 0.4).abs() < 1e-12);
    assert_eq!(p.canonical(0.5), 0.0);
}

/// Pair counts of both stages at stage-I time `c` straight from docs/model.md section 2.1:
/// `s1 = frac(c)`, `s2 = frac((z3/z2) c + phi)`.
fn pairs(waves: &[RectangularWave], z2: u32, z3: u32, phi: f64, c: f64) -> [u32; 2] {
    [
        waves[0].pairs(c),
        waves[1].pairs(z3 as f64 / z2 as f64 * c + phi),
    ]
}

/// Does the schedule at `phi + delta` equal the one at `phi` shifted by `k` stage-I cycles, at the
/// sample times (chosen off the switching instants)?
fn same_schedule(
    waves: &[RectangularWave; 2],
    z2: u32,
    z3: u32,
    phi: f64,
    delta: f64,
    k: u32,
    period: u32,
) -> bool {
    let n = 997 * period; // a prime count of samples per period avoids landing on switches
    (0..n).all(|i| {
        let c = (i as f64 + 0.37) / 997.0;
        pairs(waves, z2, z3, phi + delta, c) == pairs(waves, z2, z3, phi, c + k as f64)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn phase_shift_by_range_leaves_schedule_invariant(z2 in 18u32..48, z3 in 12u32..30, phi in 0.0f64..1.0, frac in 0.05f64..0.95) {
        let waves = [RectangularWave::new(1.55, 1.0), RectangularWave::new(1.62, 1.0)];
        let th = TwoStagePhasing::new([12, z2, z3, 30]);
        let range = th.phase_range();
        let period = th.system_period_cycles();
        // phi + g/z2 is phi shifted by a whole number of stage-I cycles
        let k = (0..period).find(|&k| same_schedule(&waves, z2, z3, phi, range, k, period));
        prop_assert!(k.is_some(), "no integer shift reproduces phi + g/z2");
        // a smaller positive shift is not
        let small = frac * range;
        let any = (0..period).any(|k| same_schedule(&waves, z2, z3, phi, small, k, period));
        prop_assert!(!any, "shift {small} < range {range} reproduced the schedule");
    }

    #[test]
    fn multistage_group_order_matches_brute_force(t in proptest::collection::vec(5u32..40, 6)) {
        let th = MultiStagePhasing::new(&t);
        // brute force: smallest c >= 1 with c r_j integer for every stage j (exact integers)
        let (mut num, mut den) = (vec![], vec![]);
        let (mut n, mut d) = (1u64, 1u64);
        for k in (1..t.len() - 1).step_by(2) {
            n *= t[k + 1] as u64;
            d *= t[k] as u64;
            let g = gcd(n, d);
            n /= g;
            d /= g;
            num.push(n);
            den.push(d);
        }
        let brute = (1u64..).find(|c| num.iter().zip(&den).all(|(n, d)| (c * n) % d == 0)).unwrap();
        prop_assert_eq!(th.group_order(), brute);
        let vol: f64 = th.fundamental_sides().iter().product();
        prop_assert!((vol * brute as f64 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn multistage_canonical_is_constant_on_orbits(t in proptest::collection::vec(5u32..30, 6), p2 in 0.0f64..1.0, p3 in 0.0f64..1.0, shift in 0u64..500) {
        let th = MultiStagePhasing::new(&t);
        let base = th.canonical(&[p2, p3]);
        let moved: Vec<f64> = th.ratios.iter().zip([p2, p3]).map(|(r, p)| p + shift as f64 * r.value()).collect();
        let canon = th.canonical(&moved);
        let sides = th.fundamental_sides();
        for j in 0..2 {
            prop_assert!(canon[j] >= 0.0 && canon[j] < sides[j] + 1e-9);
            let d = (canon[j] - base[j]).abs();
            prop_assert!(d < 1e-7 || (1.0 - d) < 1e-7, "coordinate {}: {} vs {}", j, canon[j], base[j]);
        }
    }
}

#[test]
fn two_stage_is_the_n_stage_special_case() {
    for t in [
        [12u32, 24, 12, 24],
        [12, 25, 13, 24],
        [17, 41, 19, 37],
        [14, 28, 21, 42],
    ] {
        let two = TwoStagePhasing::new(t);
        let n = MultiStagePhasing::new(&t);
        assert_eq!(n.group_order(), two.system_period_cycles() as u64);
        assert!((n.fundamental_sides()[0] - two.phase_range()).abs() < 1e-15);
        assert!((n.canonical(&[0.77])[0] - two.canonical(0.77)).abs() < 1e-12);
    }
}

#[test]
fn mesh_schedule_agrees_with_the_rectangular_waves() {
    for (preset, phi) in [("ratio1", 0.13), ("ratio2", 0.021), ("ratio3", 0.4)] {
        let model = Model::new(&GearTrainParams::preset(preset).unwrap()).unwrap();
        let s = MeshSchedule::new(&model, phi);
        let z: Vec<u32> = model.teeth.gears().copied().collect();
        assert_eq!(s.period, model.phasing.system_period_cycles() as f64);
        assert_eq!(s.pieces.first().unwrap().start, 0.0);
        assert_eq!(s.pieces.last().unwrap().end, s.period);
        for p in &s.pieces {
            assert!(p.end > p.start);
            let c = 0.5 * (p.start + p.end);
            assert_eq!(
                p.pairs,
                pairs(model.waves.as_slice(), z[1], z[2], phi, c).into(),
                "{preset} at c = {c}"
            );
        }
        // every switch of either wave is a piece edge: pairs differ across each edge
        for w in s.pieces.windows(2) {
            assert_ne!(
                w[0].pairs, w[1].pairs,
                "{preset}: spurious edge at {}",
                w[0].end
            );
        }
    }
}

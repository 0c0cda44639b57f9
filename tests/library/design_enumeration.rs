//! The design explorer's enumeration against brute force written here: every z1..z4 in the teeth
//! range tried, the ratio tested in integers, interference and the contact ratio from their
//! formulas (docs/model.md sections 1.2 and 1.3) computed here, not by the library's geometry.

use gearphase::GearTrainParams;
use gearphase::design::exact::Exact;
use gearphase::design::{SearchSpace, enumerate};

/// `|z2 z4 / (z1 z3) - R| <= tol R` for `R = p/q`, `tol = s/t`, in integers.
fn within(z: [u32; 4], (p, q): (i128, i128), (s, t): (i128, i128)) -> bool {
    let (n, d) = ((z[1] * z[3]) as i128, (z[0] * z[2]) as i128);
    t * (q * n - p * d).abs() <= s * p * d
}

/// Every set in `lo..=hi` within the ratio, in lexicographic order.
fn brute_force(lo: u32, hi: u32, ratio: (i128, i128), tol: (i128, i128)) -> Vec<[u32; 4]> {
    let mut out = Vec::new();
    for z1 in lo..=hi {
        for z2 in lo..=hi {
            for z3 in lo..=hi {
                for z4 in lo..=hi {
                    if within([z1, z2, z3, z4], ratio, tol) {
                        out.push([z1, z2, z3, z4]);
                    }
                }
            }
        }
    }
    out
}

/// Standard involute pair of module `m` [mm], pressure angle 20 deg, addendum `ha`:
/// (interferes, contact ratio by the paper's formula). Interference: the mate's tip reaches past
/// the tangent point of the line of action on this gear's base circle, `sqrt(ra'^2 - rb'^2) >
/// a sin(alpha)`; contact ratio `[za (tan aa_a - tan a) + zb (tan aa_b - tan a)] / (2 pi)`.
fn pair(za: u32, zb: u32, m: f64, ha: f64) -> (bool, f64) {
    let a0 = 20f64.to_radians();
    let radii = |z: u32| {
        let r = m * z as f64 / 2.0;
        (r * a0.cos(), r + ha * m)
    };
    let ((rba, raa), (rbb, rab)) = (radii(za), radii(zb));
    let line = m * (za + zb) as f64 / 2.0 * a0.sin();
    let reach = |rb: f64, ra: f64| (ra * ra - rb * rb).sqrt();
    let interferes = reach(rba, raa) > line || reach(rbb, rab) > line;
    let tip = |rb: f64, ra: f64| (rb / ra).acos().tan() - a0.tan();
    let eps =
        (za as f64 * tip(rba, raa) + zb as f64 * tip(rbb, rab)) / (2.0 * std::f64::consts::PI);
    (interferes, eps)
}

fn space(lo: u32, hi: u32) -> SearchSpace {
    SearchSpace {
        ratio: Exact::new(4, 1),
        tolerance: Exact::new(1, 100),
        teeth: [lo, hi],
        stage_ratio: None,
        max_centre_distance_mm: None,
    }
}

/// Ratio 4 +- 1 %, teeth 17-40: 118 sets by brute force, and every geometric check passes (no
/// interference from 17 teeth on, contact ratios above 1.5): each check removes none.
#[test]
fn ratio_4_teeth_17_to_40_has_118_sets_and_no_refusal() {
    let want = brute_force(17, 40, (4, 1), (1, 100));
    assert_eq!(want.len(), 118);
    let e = enumerate(&space(17, 40), &GearTrainParams::default()).unwrap();
    assert_eq!(e.within_ratio, 118);
    assert_eq!(e.refused.total(), 0);
    let got: Vec<[u32; 4]> = e.candidates.iter().map(|c| c.teeth).collect();
    assert_eq!(got, want);
    for c in &e.candidates {
        assert_eq!(
            c.ratio.value(),
            (c.teeth[1] * c.teeth[3]) as f64 / (c.teeth[0] * c.teeth[2]) as f64
        );
    }
}

/// A set exactly on the edge of the tolerance is inside it: 20/33/20/48 has ratio 3.96 = 4 x 0.99
/// exactly (in floating point 1584/400 and 4 - 0.04 need not compare equal).
#[test]
fn the_tolerance_includes_its_edges() {
    let e = enumerate(&space(20, 48), &GearTrainParams::default()).unwrap();
    assert!(e.candidates.iter().any(|c| c.teeth == [20, 33, 20, 48]));
    let tight = SearchSpace {
        tolerance: Exact::new(0, 1),
        ..space(20, 48)
    };
    let exact = enumerate(&tight, &GearTrainParams::default()).unwrap();
    assert!(exact.candidates.iter().all(|c| c.ratio == Exact::new(4, 1)));
    assert_eq!(
        exact.within_ratio,
        brute_force(20, 48, (4, 1), (0, 1)).len()
    );
}

/// Teeth 14-60: 12,017 sets within the ratio by brute force; interference removes those with a
/// small pinion against a large wheel (counted here by the formula, stage I first), the contact
/// ratio none; the rest are the candidates.
#[test]
fn ratio_4_teeth_14_to_60_interference_counted_per_stage() {
    let all = brute_force(14, 60, (4, 1), (1, 100));
    assert_eq!(all.len(), 12_017);
    let (mut stage1, mut stage2) = (0, 0);
    let mut pass = Vec::new();
    for z in &all {
        if pair(z[0], z[1], 3.0, 1.0).0 {
            stage1 += 1;
        } else if pair(z[2], z[3], 3.0, 1.0).0 {
            stage2 += 1;
        } else {
            pass.push(*z);
        }
    }
    let e = enumerate(&space(14, 60), &GearTrainParams::default()).unwrap();
    assert_eq!(e.within_ratio, 12_017);
    assert_eq!(e.refused.interference, [stage1, stage2]);
    assert_eq!(e.refused.contact_ratio, [0, 0]);
    assert_eq!(e.refused.total(), stage1 + stage2);
    let got: Vec<[u32; 4]> = e.candidates.iter().map(|c| c.teeth).collect();
    assert_eq!(got, pass);
    println!(
        "teeth 14-60: {} within the ratio, interference removes {stage1} (stage I) + {stage2} (stage II), {} remain",
        all.len(),
        pass.len()
    );
}

/// A short addendum (ha* = 0.58) brings the contact ratio of some pairs to 1 or below: those sets
/// are refused by stage, the rest pass, as the formula says.
#[test]
fn a_contact_ratio_not_above_one_is_refused() {
    let params = GearTrainParams {
        addendum_coeff: 0.58,
        ..GearTrainParams::default()
    };
    let all = brute_force(17, 40, (4, 1), (1, 100));
    let (mut stage1, mut stage2) = (0, 0);
    for z in &all {
        if pair(z[0], z[1], 3.0, 0.58).1 <= 1.0 {
            stage1 += 1;
        } else if pair(z[2], z[3], 3.0, 0.58).1 <= 1.0 {
            stage2 += 1;
        }
    }
    assert!(stage1 > 0 && stage2 > 0 && stage1 + stage2 < all.len());
    let e = enumerate(&space(17, 40), &params).unwrap();
    assert_eq!(e.refused.contact_ratio, [stage1, stage2]);
    assert_eq!(e.candidates.len(), all.len() - stage1 - stage2);
    assert!(
        e.candidates
            .iter()
            .all(|c| c.contact_ratio.iter().all(|&x| x > 1.0))
    );
}

/// `--stage-ratio 2:2.1` keeps the sets with 2 <= z2/z1 <= 2.1 (edges included), refusing the
/// rest under their own reason.
#[test]
fn the_stage_ratio_limits_are_refusals() {
    let limits = SearchSpace {
        stage_ratio: Some([Exact::new(2, 1), Exact::new(21, 10)]),
        ..space(17, 40)
    };
    let e = enumerate(&limits, &GearTrainParams::default()).unwrap();
    let all = brute_force(17, 40, (4, 1), (1, 100));
    let keep = all
        .iter()
        .filter(|z| 10 * z[1] >= 20 * z[0] && 10 * z[1] <= 21 * z[0])
        .count();
    assert!(keep > 0 && keep < all.len());
    assert_eq!(e.candidates.len(), keep);
    assert_eq!(e.refused.stage_ratio, all.len() - keep);
    assert!(e.candidates.iter().any(|c| c.teeth[1] == 2 * c.teeth[0]));
}

/// A centre distance limit of 80 mm at module 3 keeps `3 (za + zb) / 2 <= 80`, i.e. `za + zb <=
/// 53` on both stages; stage I is judged first.
#[test]
fn the_centre_distance_limit_is_a_refusal_by_stage() {
    let limited = SearchSpace {
        max_centre_distance_mm: Some(80.0),
        ..space(17, 40)
    };
    let e = enumerate(&limited, &GearTrainParams::default()).unwrap();
    let all = brute_force(17, 40, (4, 1), (1, 100));
    let stage1 = all.iter().filter(|z| z[0] + z[1] > 53).count();
    let stage2 = all
        .iter()
        .filter(|z| z[0] + z[1] <= 53 && z[2] + z[3] > 53)
        .count();
    assert_eq!(e.refused.centre_distance, [stage1, stage2]);
    assert_eq!(e.candidates.len(), all.len() - stage1 - stage2);
    assert!(
        e.candidates
            .iter()
            .all(|c| c.centre_distance_mm.iter().all(|&a| a <= 80.0))
    );
}

#[test]
fn an_impossible_ratio_or_range_is_refused_by_name() {
    let far = SearchSpace {
        ratio: Exact::new(100, 1),
        ..space(14, 60)
    };
    let e = enumerate(&far, &GearTrainParams::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("invalid ratio = 100") && e.contains("between"),
        "{e}"
    );
    let backwards = space(40, 17);
    let e = enumerate(&backwards, &GearTrainParams::default())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("invalid teeth-min = 40"), "{e}");
}

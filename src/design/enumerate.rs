//! The two-stage tooth sets of a search: every `z1/z2/z3/z4` in the teeth range whose total ratio
//! `z2 z4 / (z1 z3)` lies within the tolerance (tested in integers, edges included), checked
//! against the optional stage-ratio and centre-distance limits and the geometry the model would
//! simulate: no interference (docs/model.md section 1.3) and a contact ratio above one (section
//! 1.2, in the contact-ratio mode of the parameters). Each refused set is counted under the first
//! check it fails, in that order, stage I before stage II.

use serde::{Deserialize, Serialize};

use super::exact::Exact;
use crate::error::{Error, Result};
use crate::gear::{Gear, MeshGeometry};
use crate::params::{ContactRatioMode, GearTrainParams};
use crate::stage::{Pair, PerStage, Stage};

/// Stages of the sets the enumeration walks (the search is two-stage for now).
pub const STAGES: usize = 2;

/// Most `(z1, z2, z3)` triples the enumeration walks (a teeth range about 460 wide).
pub const MAX_TRIPLES: u64 = 100_000_000;
/// Most tooth sets a search may hold.
pub const MAX_SETS: usize = 10_000_000;

/// What the tooth sets must satisfy.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSpace {
    /// Total ratio `z2 z4 / (z1 z3)` and its relative tolerance.
    pub ratio: Exact,
    pub tolerance: Exact,
    /// Teeth of every gear, both ends included.
    pub teeth: [u32; 2],
    /// Stage-I ratio `z2 / z1` limits, both included.
    pub stage_ratio: Option<[Exact; 2]>,
    /// Largest centre distance of either stage \[mm\].
    pub max_centre_distance_mm: Option<f64>,
}

/// Why a set is not evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    StageRatio,
    CentreDistance(Stage),
    Interference(Stage),
    ContactRatio(Stage),
}

/// Refused sets by reason, the geometric ones per stage.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Refusals {
    pub stage_ratio: usize,
    pub centre_distance: PerStage<usize>,
    pub interference: PerStage<usize>,
    pub contact_ratio: PerStage<usize>,
}

impl Refusals {
    /// None refused yet, in a train of `stages`.
    pub fn none(stages: usize) -> Self {
        Refusals {
            stage_ratio: 0,
            centre_distance: PerStage::splat(stages, 0),
            interference: PerStage::splat(stages, 0),
            contact_ratio: PerStage::splat(stages, 0),
        }
    }

    fn count(&mut self, r: Refusal) {
        match r {
            Refusal::StageRatio => self.stage_ratio += 1,
            Refusal::CentreDistance(j) => self.centre_distance[j] += 1,
            Refusal::Interference(j) => self.interference[j] += 1,
            Refusal::ContactRatio(j) => self.contact_ratio[j] += 1,
        }
    }

    pub fn total(&self) -> usize {
        self.stage_ratio
            + self.centre_distance.iter().sum::<usize>()
            + self.interference.iter().sum::<usize>()
            + self.contact_ratio.iter().sum::<usize>()
    }
}

/// A tooth set that passes every check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    #[serde(with = "crate::stage::gear_order")]
    pub teeth: PerStage<Pair<u32>>,
    /// `z2 z4 / (z1 z3)` in lowest terms.
    pub ratio: Exact,
    /// Per stage: centre distance \[mm\] and the contact ratio the model uses.
    pub centre_distance_mm: PerStage<f64>,
    pub contact_ratio: PerStage<f64>,
}

/// The sets of a search, in lexicographic order of the teeth in gear order.
#[derive(Debug, Clone, PartialEq)]
pub struct Enumeration {
    /// Sets whose ratio is within the tolerance, refused or not.
    pub within_ratio: usize,
    pub refused: Refusals,
    pub candidates: Vec<Candidate>,
}

/// The geometry of one meshing pair that the checks need.
#[derive(Debug, Clone, Copy)]
struct PairCheck {
    centre_distance_mm: f64,
    interferes: bool,
    contact_ratio: f64,
}

fn pair_check(params: &GearTrainParams, za: u32, zb: u32) -> PairCheck {
    let m = params.module_mm * 1e-3;
    let alpha0 = params.pressure_angle_deg.to_radians();
    let gear = |z| Gear::new(z, m, alpha0, params.addendum_coeff, params.clearance_coeff);
    let mesh = MeshGeometry::new(gear(za), gear(zb), m, alpha0);
    PairCheck {
        centre_distance_mm: mesh.centre_distance * 1e3,
        interferes: mesh.interference_overshoot().iter().any(|&o| o > 0.0),
        contact_ratio: match params.contact_ratio {
            ContactRatioMode::Paper => mesh.contact_ratio(),
            ContactRatioMode::Capped => mesh.capped_contact_ratio(),
        },
    }
}

impl SearchSpace {
    /// Refuse a space that cannot be searched: teeth outside 5..=10000 or min > max, a range
    /// too wide to walk, limits that are not finite and positive.
    pub fn validate(&self) -> Result<()> {
        let [lo, hi] = self.teeth;
        for (name, z) in [("teeth-min", lo), ("teeth-max", hi)] {
            if !(5..=10_000).contains(&z) {
                return Err(Error::invalid(
                    name,
                    z,
                    "must be a whole number of teeth from 5 to 10000",
                ));
            }
        }
        if lo > hi {
            return Err(Error::invalid(
                "teeth-min",
                lo,
                &format!("must not exceed --teeth-max ({hi})"),
            ));
        }
        let width = (hi - lo + 1) as u64;
        if width.pow(3) > MAX_TRIPLES {
            return Err(Error::invalid(
                "teeth-max",
                hi,
                &format!(
                    "the range {lo}-{hi} has {} sets of z1, z2, z3 to walk (allowed: at most {}, a range about 460 teeth wide)",
                    width.pow(3),
                    MAX_TRIPLES
                ),
            ));
        }
        if let Some([a, b]) = self.stage_ratio
            && (a.num as u128 * b.den as u128 > b.num as u128 * a.den as u128)
        {
            return Err(Error::invalid(
                "stage-ratio",
                format!("{a}:{b}"),
                "the lower limit must not exceed the upper (A:B with A <= B)",
            ));
        }
        if let Some(c) = self.max_centre_distance_mm
            && !(c.is_finite() && c > 0.0)
        {
            return Err(Error::invalid(
                "max-centre-distance-mm",
                c,
                "must be a finite number of mm > 0",
            ));
        }
        Ok(())
    }

    /// The `z4` range that puts `z1 z2 z3` within the ratio: `p z1 z3 (t - s) <= t q z2 z4 <=
    /// p z1 z3 (t + s)` for ratio `p/q` and tolerance `s/t`, clipped to the teeth range.
    fn z4_range(&self, z1: u32, z2: u32, z3: u32) -> Option<(u32, u32)> {
        let (p, q) = (self.ratio.num as i128, self.ratio.den as i128);
        let (s, t) = (self.tolerance.num as i128, self.tolerance.den as i128);
        let base = p * (z1 as i128) * (z3 as i128);
        let scale = t * q * z2 as i128;
        let low = base * (t - s);
        let high = base * (t + s);
        let lo = if low <= 0 {
            0
        } else {
            (low + scale - 1) / scale
        };
        let hi = high / scale;
        let lo = lo.max(self.teeth[0] as i128);
        let hi = hi.min(self.teeth[1] as i128);
        (lo <= hi).then_some((lo as u32, hi as u32))
    }

    /// Whether `z2/z1` is within the stage-ratio limits.
    fn stage_ratio_ok(&self, z1: u32, z2: u32) -> bool {
        let Some([a, b]) = self.stage_ratio else {
            return true;
        };
        let (z1, z2) = (z1 as u128, z2 as u128);
        z2 * a.den as u128 >= a.num as u128 * z1 && z2 * b.den as u128 <= b.num as u128 * z1
    }
}

/// Every set of `space` for the gear geometry of `params` (module, pressure angle, addendum,
/// clearance, contact-ratio mode). An empty result is an error that says which ratios the teeth
/// range can reach.
pub fn enumerate(space: &SearchSpace, params: &GearTrainParams) -> Result<Enumeration> {
    space.validate()?;
    let [lo, hi] = space.teeth;
    let width = (hi - lo + 1) as usize;
    let pairs: Vec<PairCheck> = (lo..=hi)
        .flat_map(|za| (lo..=hi).map(move |zb| (za, zb)))
        .map(|(za, zb)| pair_check(params, za, zb))
        .collect();
    let pair = |za: u32, zb: u32| pairs[(za - lo) as usize * width + (zb - lo) as usize];
    let mut out = Enumeration {
        within_ratio: 0,
        refused: Refusals::none(STAGES),
        candidates: Vec::new(),
    };
    for z1 in lo..=hi {
        for z2 in lo..=hi {
            for z3 in lo..=hi {
                let Some((a, b)) = space.z4_range(z1, z2, z3) else {
                    continue;
                };
                for z4 in a..=b {
                    out.within_ratio += 1;
                    let teeth = PerStage::from([Pair::new(z1, z2), Pair::new(z3, z4)]);
                    let stages = teeth.map(|p| pair(p.driver, p.driven));
                    match check(space, &teeth, &stages) {
                        Some(r) => out.refused.count(r),
                        None => out.candidates.push(Candidate {
                            ratio: total_ratio(&teeth),
                            centre_distance_mm: stages.map(|s| s.centre_distance_mm),
                            contact_ratio: stages.map(|s| s.contact_ratio),
                            teeth,
                        }),
                    }
                    if out.within_ratio > MAX_SETS {
                        return Err(Error::invalid(
                            "ratio-tol",
                            space.tolerance,
                            &format!(
                                "the search would hold more than {MAX_SETS} sets: use a smaller tolerance or teeth range"
                            ),
                        ));
                    }
                }
            }
        }
    }
    if out.within_ratio == 0 {
        let (lo, hi) = (lo as f64, hi as f64);
        return Err(Error::invalid(
            "ratio",
            crate::numfmt::num(space.ratio.value()),
            &format!(
                "no tooth set with teeth {}-{} has a total ratio within {} % of it (the reachable \
                 ratios lie between {} and {}); change --ratio, --ratio-tol or the teeth range",
                space.teeth[0],
                space.teeth[1],
                crate::numfmt::num(100.0 * space.tolerance.value()),
                crate::numfmt::num((lo / hi).powi(2)),
                crate::numfmt::num((hi / lo).powi(2))
            ),
        ));
    }
    Ok(out)
}

/// A set's teeth in gear order as messages name it: `[17, 32, 17, 36]`.
pub(super) fn gear_list(teeth: &PerStage<Pair<u32>>) -> String {
    format!("{:?}", teeth.gears().collect::<Vec<_>>())
}

/// The total ratio, driven teeth over driver teeth: `z2 z4 / (z1 z3)` for two stages.
fn total_ratio(teeth: &PerStage<Pair<u32>>) -> Exact {
    let product = |f: fn(&Pair<u32>) -> u32| teeth.iter().map(|p| f(p) as u64).product();
    Exact::new(product(|p| p.driven), product(|p| p.driver))
}

/// The first check `teeth` fails, if any (`stages` their pairs' geometry).
fn check(
    space: &SearchSpace,
    teeth: &PerStage<Pair<u32>>,
    stages: &PerStage<PairCheck>,
) -> Option<Refusal> {
    let first = teeth[Stage::I];
    if !space.stage_ratio_ok(first.driver, first.driven) {
        return Some(Refusal::StageRatio);
    }
    let failing =
        |f: &dyn Fn(&PairCheck) -> bool| stages.enumerate().find(|(_, c)| f(c)).map(|(s, _)| s);
    if let Some(limit) = space.max_centre_distance_mm
        && let Some(s) = failing(&|c| c.centre_distance_mm > limit)
    {
        return Some(Refusal::CentreDistance(s));
    }
    if let Some(s) = failing(&|c| c.interferes) {
        return Some(Refusal::Interference(s));
    }
    // the model's rule (Model::new): a contact ratio that is not above one cannot mesh
    failing(&|c| c.contact_ratio.is_nan() || c.contact_ratio <= 1.0).map(Refusal::ContactRatio)
}

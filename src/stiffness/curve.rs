//! The single-pair stiffness along the path of contact and the mesh stiffness curve `k(s)`
//! over one mesh cycle (the sum over the pairs in contact).

use serde::Serialize;

use super::quadrature::gauss_legendre;
use super::staircase::{MeshCurve, Staircase};
use super::tooth::{PairSpec, contact_point};
use super::wave::RectangularWave;
use super::{StiffnessMethod, energy, ishikawa};

/// Samples of the single-pair curve over its contact and of the mesh curve over one cycle.
const SAMPLES: usize = 200;
/// Composite Gauss-Legendre panels and nodes for the single-pair mean.
const MEAN_PANELS: usize = 40;
const MEAN_NODES: usize = 4;

/// Stiffness of the pair in contact at age `u` (base pitches since it entered, `0..eps`)
/// [N/m]; ISO 6336's single stiffness does not vary along the path.
pub(crate) fn pair_at(method: StiffnessMethod, spec: &PairSpec, u: f64) -> f64 {
    let radius = || contact_point(spec, u).radius;
    match method {
        StiffnessMethod::Iso6336 => super::iso6336_single_stiffness(
            spec.teeth[0],
            spec.teeth[1],
            spec.face_width,
            spec.alpha0,
        ),
        StiffnessMethod::Ishikawa => ishikawa::pair_stiffness(spec, radius()),
        StiffnessMethod::Energy => energy::pair_stiffness(spec, radius()),
    }
}

/// Mean single-pair stiffness over the whole contact `(1/eps) int_0^eps k(u) du` [N/m]:
/// the `k_t` whose rectangular wave `n k_t, (n+1) k_t` has the mesh curve's mean.
pub fn single_pair_mean(method: StiffnessMethod, spec: &PairSpec) -> f64 {
    if method == StiffnessMethod::Iso6336 {
        return pair_at(method, spec, 0.0);
    }
    let eps = spec.contact_ratio;
    let h = eps / MEAN_PANELS as f64;
    let sum: f64 = (0..MEAN_PANELS)
        .flat_map(|i| gauss_legendre(MEAN_NODES, i as f64 * h, (i + 1) as f64 * h))
        .map(|(u, w)| w * pair_at(method, spec, u))
        .sum();
    sum / eps
}

/// One stage's stiffness read-out: the single-pair curve, the mesh curve over a cycle and
/// their summary numbers (all stiffnesses in N/m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StiffnessCurve {
    pub teeth: [u32; 2],
    pub contact_ratio: f64,
    /// Mean single-pair stiffness over its contact.
    pub k_single_mean: f64,
    pub k_mesh_max: f64,
    pub k_mesh_min: f64,
    pub k_mesh_mean: f64,
    /// The rectangular wave's levels `[n k_t, (n+1) k_t]`, `n = floor(eps)`,
    /// `k_t = k_single_mean`.
    pub rect_levels: [f64; 2],
    /// `[s, k]` over one mesh cycle `s in [0, 1]`; the steps appear as two points at the
    /// same `s`.
    pub curve: Vec<[f64; 2]>,
    /// `[u, k]` of one pair over its contact `u in [0, eps]` (base pitches).
    #[serde(skip)]
    pub single: Vec<[f64; 2]>,
    /// Whether part of the nominal path lay off the valid involute (held at its end).
    #[serde(skip)]
    pub clamped: bool,
}

/// The rectangular wave's levels of a geometric method, `[n-pair, (n + 1)-pair]` [N/m]: the
/// mesh curve's means over its single- and double-contact zones, as the model's wave takes
/// them (a two-level staircase of the curve), so the wave keeps the curve's mean.
fn zone_means(eps: f64, k_t: f64, pair: impl Fn(f64) -> f64) -> [f64; 2] {
    let wave = RectangularWave::new(eps, k_t);
    if wave.switch_point() == 0.0 {
        return [wave.mean(), wave.mean()];
    }
    let st = Staircase::of_curve(&MeshCurve::new(wave, pair), 2);
    // of_curve puts the double-contact zone first
    [st.kappa[1] * wave.mean(), st.kappa[0] * wave.mean()]
}

impl StiffnessCurve {
    /// The curves of `method` for the pair.
    pub fn new(method: StiffnessMethod, spec: &PairSpec) -> Self {
        let k_t = single_pair_mean(method, spec);
        let mut c = Self::from_pair(spec, k_t, |u| pair_at(method, spec, u));
        if method != StiffnessMethod::Iso6336 {
            c.rect_levels = zone_means(spec.contact_ratio, k_t, |u| pair_at(method, spec, u));
        }
        c
    }

    /// The curves of a pair whose single-pair stiffness is given, constant along the path.
    pub fn given(k_t: f64, spec: &PairSpec) -> Self {
        Self::from_pair(spec, k_t, |_| k_t)
    }

    fn from_pair(spec: &PairSpec, k_single_mean: f64, pair: impl Fn(f64) -> f64) -> Self {
        let eps = spec.contact_ratio;
        let n = eps.floor();
        let single: Vec<[f64; 2]> = (0..=SAMPLES)
            .map(|i| {
                let u = eps * i as f64 / SAMPLES as f64;
                [u, pair(u)]
            })
            .collect();
        // pairs of ages s, s + 1, ... still in contact; `closed` counts the one leaving at s
        let mesh_at = |s: f64, closed: bool| -> f64 {
            (0..)
                .map(|k| s + k as f64)
                .take_while(|&u| u < eps || (closed && u <= eps))
                .map(&pair)
                .sum()
        };
        let switch = eps - n;
        let mut curve = Vec::with_capacity(SAMPLES + 3);
        for i in 0..=SAMPLES {
            let s = i as f64 / SAMPLES as f64;
            if curve.last().is_some_and(|p: &[f64; 2]| p[0] < switch) && s > switch {
                curve.push([switch, mesh_at(switch, true)]);
                curve.push([switch, mesh_at(switch, false)]);
            }
            curve.push([s, mesh_at(s, false)]);
        }
        let ks = curve.iter().map(|p| p[1]);
        let k_mesh_max = ks.clone().fold(f64::MIN, f64::max);
        let k_mesh_min = ks.fold(f64::MAX, f64::min);
        let clamped =
            (0..=SAMPLES).any(|i| contact_point(spec, eps * i as f64 / SAMPLES as f64).clamped);
        StiffnessCurve {
            teeth: spec.teeth,
            contact_ratio: eps,
            k_single_mean,
            k_mesh_max,
            k_mesh_min,
            k_mesh_mean: eps * k_single_mean,
            rect_levels: [n * k_single_mean, (n + 1.0) * k_single_mean],
            curve,
            single,
            clamped,
        }
    }
}

//! Linearised modes (contact closed, mean stiffnesses) and resonance predictions.

use serde::Serialize;

use super::Model;
use super::matrix::with_dof;
use crate::stage::Stage;

/// One predicted resonance: mode `k` excited by the `harmonic`-th mesh harmonic of `stage`
/// at `Omega = (w_k / wn) / (harmonic r_j)` (`r_1 = 1`, `r_2 = z3/z2`). A linear prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Resonance {
    /// Mode number, 1 = lowest.
    pub mode: usize,
    /// The stage whose mesh harmonic it is (serialized by its number, 1 = stage I).
    pub stage: Stage,
    pub harmonic: u32,
    pub omega: f64,
}

/// Natural frequencies `w_k / wn` (ascending) from the eigenvalues of
/// `G diag(kbar_1, ks_1, kbar_2, ..., kbar_n)`,
/// computed through the symmetric form `D^1/2 G D^1/2` which has the same eigenvalues.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearModes {
    pub natural_frequencies: Vec<f64>,
    /// Mode shapes in `(x_m1, x_s1, x_m2, ...)` coordinates, normalised to unit max component,
    /// per mode.
    pub shapes: Vec<Vec<f64>>,
    pub resonances: Vec<Resonance>,
}

impl LinearModes {
    pub fn new(model: &Model) -> Self {
        let (natural_frequencies, shapes) = modes_of(model);
        let ratios = model.mesh_frequency_ratios();
        let mut resonances = Vec::new();
        for (k, w) in natural_frequencies.iter().enumerate() {
            for (stage, r) in ratios.enumerate() {
                for h in 1..=3u32 {
                    resonances.push(Resonance {
                        mode: k + 1,
                        stage,
                        harmonic: h,
                        omega: w / (h as f64 * r),
                    });
                }
            }
        }
        resonances.sort_by(|a, b| a.omega.total_cmp(&b.omega));
        LinearModes {
            natural_frequencies,
            shapes,
            resonances,
        }
    }
}

/// Natural frequencies `w_k / wn` and displacement-form mode shapes of the `D` coordinates, from
/// the symmetric form `D^1/2 G D^1/2` (the same eigenvalues as `G diag(kd)`).
fn modes_of(model: &Model) -> (Vec<f64>, Vec<Vec<f64>>) {
    with_dof!(model.dof(), D => {
    let kd = model.coordinate_stiffness();
    let sq: [f64; D] = std::array::from_fn(|i| kd[i].sqrt());
    let sym = nalgebra::SMatrix::<f64, D, D>::from_fn(|i, j| sq[i] * model.g[i][j] * sq[j]);
    let eig = nalgebra::SymmetricEigen::new(sym);
    let mut order: Vec<usize> = (0..D).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let wn2 = model.wn * model.wn;
    let natural_frequencies = order
        .iter()
        .map(|&i| (eig.eigenvalues[i].max(0.0) / wn2).sqrt())
        .collect();
    let shapes = order
        .iter()
        .map(|&i| {
            // x = D^-1/2 q is the eigenvector of G diag(kd) in displacement form
            let x: [f64; D] = std::array::from_fn(|r| eig.eigenvectors[(r, i)] / sq[r]);
            let scale = x
                .iter()
                .fold(0.0f64, |m, v| if v.abs() > m.abs() { *v } else { m });
            x.iter().map(|v| v / scale).collect()
        })
        .collect();
    (natural_frequencies, shapes)
    })
}

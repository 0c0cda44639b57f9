//! Linearised modes (contact closed, mean stiffnesses) and resonance predictions.

use serde::Serialize;

use super::Model;
use crate::stage::{Shaft, Stage};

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

/// Natural frequencies `w_k / wn` (ascending) from the eigenvalues of `G diag(kbar1, ks, kbar2)`,
/// computed through the symmetric form `D^1/2 G D^1/2` which has the same eigenvalues.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearModes {
    pub natural_frequencies: Vec<f64>,
    /// Mode shapes in `(x1, x2, x3)` coordinates, normalised to unit max component, per mode.
    pub shapes: Vec<[f64; 3]>,
    pub resonances: Vec<Resonance>,
}

impl LinearModes {
    pub fn new(model: &Model) -> Self {
        let kbar = model.mean_stiffness();
        let kd = [kbar[0], model.shafts[Shaft::FIRST].stiffness, kbar[1]];
        let sq = kd.map(f64::sqrt);
        let sym = nalgebra::Matrix3::from_fn(|i, j| sq[i] * model.g[i][j] * sq[j]);
        let eig = nalgebra::SymmetricEigen::new(sym);
        let mut order: Vec<usize> = (0..3).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let wn2 = model.wn * model.wn;
        let natural_frequencies: Vec<f64> = order
            .iter()
            .map(|&i| (eig.eigenvalues[i].max(0.0) / wn2).sqrt())
            .collect();
        let shapes = order
            .iter()
            .map(|&i| {
                // x = D^-1/2 q is the eigenvector of G diag(kd) in displacement form
                let x = [0, 1, 2].map(|r| eig.eigenvectors[(r, i)] / sq[r]);
                let scale = x
                    .iter()
                    .fold(0.0f64, |m, v| if v.abs() > m.abs() { *v } else { m });
                x.map(|v| v / scale)
            })
            .collect();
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

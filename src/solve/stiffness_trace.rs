//! The two rectangular stiffness waves over one system period, sampled for views such as the
//! dashboard's phasing diagram (docs/model.md sections 2 and 3).

use super::schedule::MeshSchedule;
use crate::model::Model;
use crate::model::Staged;
use crate::stiffness::Staircase;

/// Mesh stiffness of both stages at one instant of the system period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSample {
    /// Stage-I mesh cycles from the period start.
    pub cycles: f64,
    /// Tooth pairs in contact per stage.
    pub pairs: Staged<u32>,
    /// `k_j / kbar_j` per stage.
    pub kappa: Staged<f64>,
}

impl MeshSchedule {
    /// The waves at `n` uniform instants `c_i = (i + 1/2) N / n` over the system period of
    /// `N` stage-I cycles (cell centres, so a sample never sits on a switching instant
    /// unless a switch falls exactly there).
    pub fn sample_waves(&self, n: usize) -> Vec<StiffnessSample> {
        self.sample_waves_over(self.period, n)
    }

    /// The waves at `n` cell centres `c_i = (i + 1/2) span / n` of the first `span` stage-I
    /// cycles (`span` at most the system period: a zoomed view of a long period).
    pub fn sample_waves_over(&self, span: f64, n: usize) -> Vec<StiffnessSample> {
        let span = span.min(self.period);
        (0..n)
            .map(|i| {
                let c = (i as f64 + 0.5) * span / n as f64;
                let p = &self.pieces[self.piece_index(c)];
                StiffnessSample {
                    cycles: c,
                    pairs: p.pairs,
                    kappa: p.kappa,
                }
            })
            .collect()
    }
}

/// Mesh stiffness of both stages in N/m at one instant: the method's curve `k(s)` and the
/// rectangular wave of the same mean (docs/stiffness.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshStiffnessSample {
    /// Stage-I mesh cycles from the period start.
    pub cycles: f64,
    /// The mesh curve `k_j(s_j)` [N/m] per stage.
    pub curve: [f64; 2],
    /// The rectangular wave `pairs k_t` [N/m] per stage.
    pub rect: [f64; 2],
}

impl MeshSchedule {
    /// The mesh curves and rectangular waves of `model` (the model this schedule was built
    /// from) at `n` uniform instants `c_i = i span / (n - 1)` of the first `span` stage-I
    /// cycles, both ends included.
    pub fn sample_stiffness_over(
        &self,
        model: &Model,
        span: f64,
        n: usize,
    ) -> Vec<MeshStiffnessSample> {
        let span = span.min(self.period);
        let last = n.saturating_sub(1).max(1) as f64;
        let specs = model.teeth.map_stages(|stage, _| model.pair_spec(stage));
        // the wave the dynamics uses under rect: the model's two-level staircase (under curve,
        // the same two levels taken from the curve)
        let rect = [0, 1].map(|j| match &model.curve {
            Some(curve) => Staircase::of_curve(&curve[j], 2),
            None => model.stairs[j].clone(),
        });
        (0..n)
            .map(|i| {
                let c = i as f64 * span / last;
                let s = self.mesh_states(c);
                let stage = |j: usize| {
                    let wave = &model.waves[j];
                    let pairs = wave.pairs(s[j]);
                    let curve = match &model.params.kt {
                        Some(kt) => pairs as f64 * kt[j],
                        None => (0..pairs)
                            .map(|k| model.params.stiffness.pair_at(&specs[j], s[j] + k as f64))
                            .sum(),
                    };
                    let rect = rect[j].kappa[rect[j].level_at(s[j].rem_euclid(1.0))] * wave.mean();
                    (curve, rect)
                };
                let (a, b) = (stage(0), stage(1));
                MeshStiffnessSample {
                    cycles: c,
                    curve: [a.0, b.0],
                    rect: [a.1, b.1],
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::{GearTrainParams, Model};

    use super::*;

    /// Over a system period the double-contact share of stage j is `eps_j - 1`, so the mean of
    /// `k_j / kbar_j` is exactly 1 (the rectangular wave's mean is `eps k_t`); sampled at 4000
    /// cell centres the error is at most one cell per switch.
    #[test]
    fn sampled_waves_have_unit_mean_and_the_contact_ratio_as_double_share() {
        for preset in ["ratio1", "ratio2", "ratio3"] {
            let model = Model::new(&GearTrainParams::preset(preset).unwrap()).unwrap();
            let sched = MeshSchedule::new(&model, 0.3 * model.phasing.phase_range());
            let n = 4000;
            let s = sched.sample_waves(n);
            let switches = [2.0 * sched.period, 2.0 * sched.period * sched.ratio];
            for (j, &switch_count) in switches.iter().enumerate() {
                let mean = s.iter().map(|x| x.kappa[j]).sum::<f64>() / n as f64;
                let eps = model.waves[j].contact_ratio;
                let double = s.iter().filter(|x| x.pairs[j] == 2).count() as f64 / n as f64;
                let tol = switch_count / n as f64;
                assert!((mean - 1.0).abs() < tol, "{preset} stage {j}: mean {mean}");
                assert!(
                    (double - (eps - 1.0)).abs() < tol,
                    "{preset} stage {j}: {double}"
                );
            }
        }
    }

    /// Shifting the phase by a whole phasing range g/z2 leaves the sampled waves unchanged.
    #[test]
    fn phase_shift_by_range_leaves_sampled_waves_unchanged() {
        let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
        let r = model.phasing.phase_range();
        let a = MeshSchedule::new(&model, 0.1).sample_waves(97);
        let b = MeshSchedule::new(&model, 0.1 + r).sample_waves(97);
        assert_eq!(
            a.iter().map(|x| x.pairs).collect::<Vec<_>>(),
            b.iter().map(|x| x.pairs).collect::<Vec<_>>()
        );
    }

    /// The energy method's curve and the wave share the mean `eps k_t` (docs/stiffness.md), so
    /// over a system period sampled finely their means agree; the wave is the library's own.
    #[test]
    fn sampled_mesh_curve_has_the_wave_mean() {
        let mut params = GearTrainParams::preset("ratio1").unwrap();
        params.stiffness = crate::stiffness::StiffnessMethod::Energy;
        let model = Model::new(&params).unwrap();
        let sched = MeshSchedule::new(&model, 0.0);
        let s = sched.sample_stiffness_over(&model, sched.period, 4001);
        for j in 0..2 {
            let mean = |f: &dyn Fn(&MeshStiffnessSample) -> f64| {
                s.iter().map(f).sum::<f64>() / s.len() as f64
            };
            let curve = mean(&|x| x.curve[j]);
            let rect = mean(&|x| x.rect[j]);
            let kbar = model.waves[j].mean();
            assert!(
                (rect / kbar - 1.0).abs() < 2e-3,
                "stage {j}: wave {rect} vs {kbar}"
            );
            assert!(
                (curve / kbar - 1.0).abs() < 2e-3,
                "stage {j}: curve {curve} vs {kbar}"
            );
            assert!(
                s.iter()
                    .any(|x| (x.curve[j] - x.rect[j]).abs() > 1e-3 * kbar)
            );
        }
    }
}

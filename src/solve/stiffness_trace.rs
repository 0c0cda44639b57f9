//! The two rectangular stiffness waves over one system period, sampled for views such as the
//! dashboard's phasing diagram (docs/model.md sections 2 and 3).

use super::schedule::MeshSchedule;

/// Mesh stiffness of both stages at one instant of the system period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSample {
    /// Stage-I mesh cycles from the period start.
    pub cycles: f64,
    /// Tooth pairs in contact per stage.
    pub pairs: [u32; 2],
    /// `k_j / kbar_j` per stage.
    pub kappa: [f64; 2],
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
}

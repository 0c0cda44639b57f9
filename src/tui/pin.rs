//! The A/B comparison (key `a`): the operating point's steady state, live record and phase
//! sweep pinned as A while the user moves to B; the time, spectrum and RMS panes draw A dimmed
//! (dotted without colour) and the status bar gives B against A in percent. Both are the
//! library's `steady_state` at their points, as `gearphase simulate` reports them.

use std::sync::Arc;

use super::worker::point::Settled;
use super::worker::sim::Measured;
use crate::OperatingPoint;
use crate::params::ContactLaw;
use crate::sweep::PhaseSweep;

#[derive(Debug, Clone)]
pub struct Pinned {
    pub op: OperatingPoint,
    pub contact: ContactLaw,
    pub settled: Arc<Settled>,
    pub measured: Option<Arc<Measured>>,
    pub sweep: Option<Arc<PhaseSweep>>,
}

/// B against A in percent, `100 (b - a) / a`.
pub fn percent(a: f64, b: f64) -> f64 {
    100.0 * (b - a) / a
}

impl Pinned {
    /// `A: Omega 0.800 phi 0.0000 backlash`.
    pub fn label(&self) -> String {
        format!(
            "A: Omega {:.3} phi {:.4} {}",
            self.op.omega,
            self.op.phase(),
            self.contact
        )
    }

    /// Each stage's RMS at B against A's, in percent.
    pub fn against(&self, b: &Settled) -> Vec<f64> {
        let a = &self.settled.outcome.state.rms;
        a.iter()
            .zip(b.outcome.state.rms.iter())
            .map(|(a, b)| percent(*a, *b))
            .collect()
    }

    /// `u1' -12.3 % u3' +4.1 %`: the status bar's words for [`Pinned::against`].
    pub fn against_text(&self, b: &Settled) -> String {
        self.against(b)
            .iter()
            .enumerate()
            .map(|(j, p)| format!("{} {p:+.1} %", super::stage::quantity(j)))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// A's recorded velocities of stage `j` over the last `cycles` stage-I cycles of its record,
    /// moved by whole stage-I cycles to end at `end` (so the mesh phase lines up with B's).
    pub fn time_points(&self, j: usize, end: f64, cycles: f64) -> Vec<(f64, f64)> {
        let Some(m) = &self.measured else {
            return Vec::new();
        };
        let Some(last) = m.series.samples.last() else {
            return Vec::new();
        };
        let shift = (end - last.cycles).round();
        let stage = crate::stage::Stage::at(j);
        m.series
            .samples
            .iter()
            .filter(|p| p.cycles + shift >= end - cycles)
            .map(|p| (p.cycles + shift, p.mesh_velocity(stage)))
            .collect()
    }
}

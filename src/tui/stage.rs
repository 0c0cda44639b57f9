//! Stages as the dashboard names and walks them: stage `j` (0-based) meshes gears `2j+1` and
//! `2j+2`, its mesh coordinate is `u_{2j+1}` and its quantity the DTE velocity `u_{2j+1}'`.
//! Everything per stage in the dashboard's state is a container indexed by stage, read through
//! the functions here, so a train of n stages needs no new branch.

use crate::measure::PhaseWorth;
use crate::stage::Stage;
use crate::sweep::{PhaseSweep, Response};

/// Stages of the trains the engines simulate today: the size of the dashboard's per-stage
/// arrays in data that streams (live samples), where a `Vec` per sample would cost.
pub const STAGES: usize = 2;

/// The stage at 0-based `j`, if a train can have one.
fn at(j: usize) -> Option<Stage> {
    Stage::numbered(j + 1)
}

/// `I`, `II`, ...: how the screen names stage `j`.
pub fn roman(j: usize) -> &'static str {
    at(j).map_or("?", Stage::roman)
}

/// `u1'`, `u3'`, ...: the quantity of stage `j`.
pub fn quantity(j: usize) -> String {
    format!("{}'", displacement(j))
}

/// `u1`, `u3`, ...: the mesh displacement of stage `j`.
pub fn displacement(j: usize) -> String {
    Stage::at(j).mesh_key("", "")
}

/// `u1_dot`, `u3_dot`, ...: the quantity of stage `j` as a CSV column (the library's keys).
pub fn column(j: usize) -> String {
    Stage::at(j).mesh_key("", "_dot")
}

/// Index of the mesh displacement of stage `j` in the state `[u1, u2, u3, u1', u2', u3']`
/// (meshes and shafts alternate), and of its velocity after the displacements.
pub fn state_index(j: usize, dof: usize) -> (usize, usize) {
    let k = Stage::at(j).mesh_coordinate() - 1;
    (k, dof + k)
}

/// One stage's curve of a phase sweep: the RMS over phi and what the phase is worth (the
/// optimal phases among it).
#[derive(Debug, Clone, Copy)]
pub struct SweepCurve<'a> {
    pub rms: &'a [f64],
    pub worth: &'a PhaseWorth,
    /// The responses the sweep found (several where they coexist or meet at jumps).
    pub responses: &'a [Response],
}

impl SweepCurve<'_> {
    /// Each response's own reduction [%] for stage `j` (what the phase is worth on it).
    pub fn response_worths(&self, j: usize) -> Vec<f64> {
        self.responses
            .iter()
            .map(|r| r.worth(j).reduction_percent)
            .collect()
    }
}

/// The curves of a phase sweep in stage order.
pub fn sweep_curves(s: &PhaseSweep) -> Vec<SweepCurve<'_>> {
    s.rms
        .iter()
        .zip(&s.worth)
        .map(|(rms, worth)| SweepCurve {
            rms,
            worth,
            responses: &s.responses.responses,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stage j (0-based) meshes gears 2j+1 and 2j+2: its quantity is u_{2j+1}' (docs/model.md
    /// section 4), in the state after the displacements of its mesh and the shafts before it.
    #[test]
    fn stage_names_follow_the_model_numbering() {
        assert_eq!((roman(0), roman(1), roman(4)), ("I", "II", "?"));
        assert_eq!((quantity(0), quantity(1)), ("u1'".into(), "u3'".into()));
        assert_eq!(displacement(1), "u3");
        assert_eq!(column(1), "u3_dot");
        assert_eq!(state_index(1, 3), (2, 5));
    }
}

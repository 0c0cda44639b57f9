//! Stages as the dashboard names and walks them: stage `j` (0-based) meshes gears `2j+1` and
//! `2j+2`, its mesh coordinate is `u_{2j+1}` and its quantity the DTE velocity `u_{2j+1}'`.
//! Everything per stage in the dashboard's state is a container indexed by stage, read through
//! the functions here, so a train of n stages needs no new branch.

use crate::measure::PhaseWorth;
use crate::sweep::PhaseSweep;

/// Stages of the trains the engines simulate today: the size of the dashboard's per-stage
/// arrays in data that streams (live samples), where a `Vec` per sample would cost.
pub const STAGES: usize = 2;

/// Roman numerals of the stages the dashboard can name.
const ROMAN: [&str; 4] = ["I", "II", "III", "IV"];

/// `I`, `II`, ...: how the screen names stage `j`.
pub fn roman(j: usize) -> &'static str {
    ROMAN.get(j).copied().unwrap_or("?")
}

/// `u1'`, `u3'`, ...: the quantity of stage `j`.
pub fn quantity(j: usize) -> String {
    format!("u{}'", 2 * j + 1)
}

/// `u1`, `u3`, ...: the mesh displacement of stage `j`.
pub fn displacement(j: usize) -> String {
    format!("u{}", 2 * j + 1)
}

/// `u1_dot`, `u3_dot`, ...: the quantity of stage `j` as a CSV column (the library's keys).
pub fn column(j: usize) -> String {
    format!("u{}_dot", 2 * j + 1)
}

/// Index of the mesh displacement of stage `j` in the state `[u1, u2, u3, u1', u2', u3']`
/// (meshes and shafts alternate: `2j`), and of its velocity after the displacements.
pub fn state_index(j: usize, dof: usize) -> (usize, usize) {
    (2 * j, dof + 2 * j)
}

/// One stage's curve of a phase sweep: the RMS over phi and what the phase is worth (the
/// optimal phases among it).
#[derive(Debug, Clone, Copy)]
pub struct SweepCurve<'a> {
    pub rms: &'a [f64],
    pub worth: &'a PhaseWorth,
}

/// The curves of a phase sweep in stage order.
pub fn sweep_curves(s: &PhaseSweep) -> Vec<SweepCurve<'_>> {
    s.rms
        .iter()
        .zip(&s.worth)
        .map(|(rms, worth)| SweepCurve { rms, worth })
        .collect()
}

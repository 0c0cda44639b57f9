//! The mesh-stiffness schedule over one system period: the switching instants of both stages,
//! known in advance, and the stiffness levels between them.

use super::point::Phases;
use crate::model::Model;
use crate::model::Staged;
use crate::phase::wrap;

/// Each stage's clock: its mesh frequency relative to stage I's and its mesh state at `c = 0`
/// (the canonical phase of the shaft before it). Two stages: `z3/z2` and the first shaft's
/// phase reduced to `[0, g/z2)`, as always.
fn stage_clocks(model: &Model, phases: &Phases) -> (Staged<f64>, Staged<f64>) {
    let stages = model.stages();
    let canonical: Vec<f64> = match stages {
        1 => Vec::new(),
        2 => vec![model.phasing.canonical(phases.first())],
        _ => model.torus.canonical(phases.as_slice()),
    };
    let ratios = Staged::from_fn(stages, |j| {
        if j == 0 {
            1.0
        } else if stages == 2 {
            model.phasing.mesh_ratio()
        } else {
            model.torus.ratios[j - 1].value()
        }
    });
    let offsets = Staged::from_fn(stages, |j| if j == 0 { 0.0 } else { canonical[j - 1] });
    (ratios, offsets)
}

/// A piece of the system period with constant pair counts in every stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Start and end in stage-I mesh cycles from the period start.
    pub start: f64,
    pub end: f64,
    pub pairs: Staged<u32>,
    /// Stiffness level per stage (of `Model::stairs`).
    pub levels: Staged<usize>,
    /// `k_j / kbar_j` on this piece.
    pub kappa: Staged<f64>,
}

/// Switching instants of every stage's stiffness staircase over one system period of `N`
/// stage-I cycles (the group order of the phase torus, `z2/g` for two stages). Stage I switches
/// at `c in Z + starts_1`; stage `j` where `r_j c + phi_(j-1) in Z + starts_j`, `r_j` its mesh
/// frequency relative to stage I's and `phi_(j-1)` the phase of the shaft before it (for the
/// rectangular wave `starts = {0, eps - n}`).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSchedule {
    /// System period in stage-I mesh cycles.
    pub period: f64,
    /// Canonical phase of the first shaft (stage-II mesh cycles; 0 for a single pair).
    pub phase: f64,
    /// Stage II's mesh frequency relative to stage I's (1 for a single pair).
    pub ratio: f64,
    /// Per stage: the mesh frequency relative to stage I's, `r_j`, and the mesh state at
    /// `c = 0`, the canonical phase of the shaft before it (stage I: 1 and 0).
    pub ratios: Staged<f64>,
    pub phases: Staged<f64>,
    pub pieces: Vec<Piece>,
}

/// Breakpoints closer than this (in stage-I cycles) are merged.
const MERGE_TOL: f64 = 1e-10;

impl MeshSchedule {
    /// Schedule of `model` with the first shaft at phase `phase` and any other shafts at 0
    /// (reduced to their canonical values).
    pub fn new(model: &Model, phase: f64) -> Self {
        let shafts = model.stages() - 1;
        let phases = Phases::splat(shafts, 0.0);
        let phases = if shafts == 0 {
            phases
        } else {
            phases.with_first(phase)
        };
        Self::of(model, &phases)
    }

    /// Schedule of `model` at the shafts' `phases` (one per shaft, reduced to their canonical
    /// representative on the torus).
    pub fn of(model: &Model, phases: &Phases) -> Self {
        let stages = model.stages();
        let (ratios, phases) = stage_clocks(model, phases);
        let n = model.system_period_cycles() as i64;
        let mut total = 0usize;
        for j in 0..stages {
            total += 2 * (n as f64 * ratios[j]).round() as usize + 4;
        }
        let mut cuts: Vec<f64> = Vec::with_capacity(total);
        for k in 0..n {
            for &b in &model.stairs[0].starts {
                cuts.push(k as f64 + b);
            }
        }
        for j in 1..stages {
            // stage j's cycles in the period (a whole number), one more either side
            let m = (n as f64 * ratios[j]).round() as i64;
            let (ratio, phase) = (ratios[j], phases[j]);
            for m in -1..=m {
                for &off in &model.stairs[j].starts {
                    let c = (m as f64 + off - phase) / ratio;
                    if c > 0.0 && c < n as f64 {
                        cuts.push(c);
                    }
                }
            }
        }
        cuts.push(n as f64);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|b, a| (*b - *a).abs() < MERGE_TOL);
        if let Some(last) = cuts.last_mut() {
            *last = n as f64;
        }
        let pieces = cuts
            .windows(2)
            .map(|w| {
                let mid = 0.5 * (w[0] + w[1]);
                let s = |j: usize| {
                    if j == 0 {
                        wrap(mid, 1.0)
                    } else {
                        wrap(ratios[j] * mid + phases[j], 1.0)
                    }
                };
                let levels = Staged::from_fn(stages, |j| model.stairs[j].level_at(s(j)));
                Piece {
                    start: w[0],
                    end: w[1],
                    pairs: Staged::from_fn(stages, |j| model.waves[j].pairs(s(j))),
                    levels,
                    kappa: Staged::from_fn(stages, |j| model.stairs[j].kappa[levels[j]]),
                }
            })
            .collect();
        MeshSchedule {
            period: n as f64,
            phase: if stages > 1 { phases[1] } else { 0.0 },
            ratio: if stages > 1 { ratios[1] } else { 1.0 },
            ratios,
            phases,
            pieces,
        }
    }

    /// Number of stages.
    pub fn stages(&self) -> usize {
        self.ratios.len()
    }

    /// Mesh state of stage `j` at absolute time `c` (stage-I cycles).
    #[inline]
    pub fn mesh_state(&self, j: usize, c: f64) -> f64 {
        if j == 0 {
            wrap(c, 1.0)
        } else {
            wrap(self.ratios[j] * c + self.phases[j], 1.0)
        }
    }

    /// Mesh states of the `S` stages at absolute time `c`.
    #[inline]
    pub fn mesh_states_of<const S: usize>(&self, c: f64) -> [f64; S] {
        std::array::from_fn(|j| self.mesh_state(j, c))
    }

    /// Mesh states `[s1, s2]` of the first two stages at absolute time `c` (stage-I cycles;
    /// a single pair's second is its first shifted by nothing).
    #[inline]
    pub fn mesh_states(&self, c: f64) -> [f64; 2] {
        [wrap(c, 1.0), wrap(self.ratio * c + self.phase, 1.0)]
    }

    /// Index of the piece containing local time `local` in `[0, period)`.
    pub fn piece_index(&self, local: f64) -> usize {
        let i = self.pieces.partition_point(|p| p.end <= local);
        i.min(self.pieces.len() - 1)
    }
}

/// One stretch of a run: the part of piece `index` (of the period starting at `period_start`)
/// that the run crosses, from `local_start` to `local_end` in cycles from the period start (exact:
/// a piece's own bounds, or the run's start or end less the period start), ending at `end`
/// (absolute stage-I cycles); `last` on the run's end.
///
/// The local times keep every system period on the same arithmetic: in absolute cycles a time
/// carries the round-off of its magnitude (2e-9 cycles at 1e7), and an engine stepping on
/// absolute times drifts as a run grows (docs/engine.md, "The same answer at any run length").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    pub index: usize,
    pub piece: Piece,
    pub period_start: f64,
    pub local_start: f64,
    pub local_end: f64,
    pub end: f64,
    pub last: bool,
}

/// Walks the schedule piece by piece from a start time to `c_end`, cutting the last piece at
/// `c_end` (ends within 1e-12 cycles of `c_end` snap to it). It holds no borrow, so an engine
/// can mutate itself between steps: call [`PieceCursor::next`] with the schedule.
#[derive(Debug, Clone, Copy)]
pub struct PieceCursor {
    /// The current period's index (a whole number, exact in `f64`).
    period_index: f64,
    index: usize,
    /// Where the next stretch starts, in cycles from its period's start.
    local_start: f64,
    c_end: f64,
    done: bool,
}

impl MeshSchedule {
    /// A cursor over the pieces between `c_start` and `c_end` (empty when `c_start >= c_end`).
    pub fn cursor(&self, c_start: f64, c_end: f64) -> PieceCursor {
        let (p, local) = self.split(c_start);
        PieceCursor {
            period_index: p,
            index: self.piece_index(local),
            local_start: local,
            c_end,
            done: c_start >= c_end,
        }
    }

    /// `c` (stage-I cycles) as a whole number of periods `p` and the time into the
    /// period, `c - p N` in `[0, N)`. The difference is exact (`c` and `p N` are within a
    /// period of each other), so the time into the period is `c`'s own, however long the run.
    pub fn split(&self, c: f64) -> (f64, f64) {
        let mut p = (c / self.period).floor();
        // the quotient's rounding can put `c` a hair outside the period it names
        if c - p * self.period < 0.0 {
            p -= 1.0;
        } else if c - p * self.period >= self.period {
            p += 1.0;
        }
        (p, c - p * self.period)
    }
}

impl PieceCursor {
    /// The next stretch, or `None` after the one ending at `c_end`.
    pub fn next(&mut self, sched: &MeshSchedule) -> Option<Stretch> {
        if self.done {
            return None;
        }
        let piece = sched.pieces[self.index];
        let period_start = self.period_index * sched.period;
        // exact (`c_end` lies in or after this period)
        let local_c_end = self.c_end - period_start;
        let last = piece.end >= local_c_end - 1e-12;
        let stretch = Stretch {
            index: self.index,
            piece,
            period_start,
            local_start: self.local_start,
            local_end: if last { local_c_end } else { piece.end },
            end: if last {
                self.c_end
            } else {
                period_start + piece.end
            },
            last,
        };
        self.done = last;
        self.index += 1;
        self.local_start = piece.end;
        if self.index == sched.pieces.len() {
            self.index = 0;
            self.local_start = 0.0;
            self.period_index += 1.0;
        }
        Some(stretch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GearTrainParams;

    #[test]
    fn cursor_tiles_the_run_with_consecutive_pieces() {
        let model = Model::new(&GearTrainParams::preset("ratio2").unwrap()).unwrap();
        let s = MeshSchedule::new(&model, 0.013);
        let (c0, c1) = (3.3, 61.7); // crosses two period boundaries (period 25)
        let mut cursor = s.cursor(c0, c1);
        let mut at = c0;
        let mut count = 0;
        while let Some(st) = cursor.next(&s) {
            let piece_start = st.period_start + st.piece.start;
            assert!(
                piece_start <= at + 1e-12 && at < st.end,
                "gap or overlap at {at}"
            );
            assert!(st.end <= st.period_start + st.piece.end + 1e-12);
            at = st.end;
            count += 1;
            assert_eq!(st.last, at == c1);
        }
        assert_eq!(at, c1);
        assert!(count > 2 * s.pieces.len());
        assert!(s.cursor(5.0, 5.0).next(&s).is_none());
    }

    /// Each stretch's times from its period start are exact: the run's own start and end less
    /// the period start, else the piece's bounds, whatever the period's index.
    #[test]
    fn stretches_carry_their_times_from_the_period_start_exactly() {
        let model = Model::new(&GearTrainParams::preset("ratio2").unwrap()).unwrap();
        let s = MeshSchedule::new(&model, 0.013);
        let n = s.period;
        for base in [0.0, 1e7 * n, 2f64.powi(40) * n] {
            let (c0, c1) = (base + 3.3, base + 61.7);
            let mut cursor = s.cursor(c0, c1);
            let mut first = true;
            while let Some(st) = cursor.next(&s) {
                let want_start = if first {
                    c0 - st.period_start
                } else {
                    st.piece.start
                };
                assert_eq!(st.local_start, want_start);
                if st.last {
                    assert_eq!(st.local_end, c1 - st.period_start);
                    assert_eq!(st.end, c1);
                } else {
                    assert_eq!(st.local_end, st.piece.end);
                }
                assert_eq!(st.period_start % n, 0.0);
                first = false;
            }
        }
    }

    /// `split` names the period a time is in, even a hair before a period boundary where the
    /// quotient rounds up, and the time into it is exact.
    #[test]
    fn split_puts_a_time_in_its_period_exactly() {
        let model = Model::new(&GearTrainParams::preset("ratio2").unwrap()).unwrap();
        let s = MeshSchedule::new(&model, 0.0);
        let n = s.period;
        for k in [1.0, 3.0, 1e7, 123_456_789.0] {
            let boundary = k * n;
            for c in [
                boundary,
                boundary.next_down(),
                boundary.next_up(),
                boundary + 0.5,
            ] {
                let (p, local) = s.split(c);
                assert!((0.0..n).contains(&local), "{c}: {p} {local}");
                assert_eq!(p * n + local, c);
                assert_eq!(p.fract(), 0.0);
            }
        }
    }
}

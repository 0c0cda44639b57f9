//! The physical state of a train of any stage count and the per-stage values an engine hands
//! on, in fixed capacity (a train has at most [`MAX_STAGES`] stages), so that the layers above
//! the engines stay `Copy` and free of the dimension.

use std::ops::{Index, IndexMut};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::matrix::MAX_DOF;
use crate::stage::{MAX_STAGES, Shaft, Stage};

/// The most values a state has: `2 MAX_DOF`.
pub const MAX_STATE: usize = 2 * MAX_DOF;

/// The state `y = [u, u']` of a train of `dof = 2n - 1` coordinates `(u_m1, u_s1, u_m2, ...,
/// u_mn)`: the displacements, then their velocities (per tau). For two stages
/// `[u1, u2, u3, u1', u2', u3']`, as the engines have always held it. Serialized as the list of
/// its `2 dof` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateVector {
    dof: u8,
    v: [f64; MAX_STATE],
}

impl StateVector {
    /// The zero state of `dof` coordinates (`1..=MAX_DOF`).
    pub fn zeros(dof: usize) -> Self {
        assert!(
            (1..=MAX_DOF).contains(&dof),
            "a train has 1 to MAX_DOF coordinates"
        );
        StateVector {
            dof: dof as u8,
            v: [0.0; MAX_STATE],
        }
    }

    /// `f(i)` at each of the `2 dof` values.
    #[inline]
    pub fn from_fn(dof: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        let mut y = Self::zeros(dof);
        for i in 0..2 * dof {
            y.v[i] = f(i);
        }
        y
    }

    /// The state of the values `v` (`2 dof` of them), or `None` for an odd or wrong count.
    pub fn from_slice(v: &[f64]) -> Option<Self> {
        if !v.len().is_multiple_of(2) || !(1..=MAX_DOF).contains(&(v.len() / 2)) {
            return None;
        }
        Some(Self::from_fn(v.len() / 2, |i| v[i]))
    }

    /// Number of coordinates.
    #[inline]
    pub fn dof(&self) -> usize {
        self.dof as usize
    }

    /// Number of values, `2 dof`.
    #[inline]
    pub fn len(&self) -> usize {
        2 * self.dof()
    }

    /// Never: a state has at least one coordinate.
    pub fn is_empty(&self) -> bool {
        false
    }

    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.v[..self.len()]
    }

    #[inline]
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        let n = self.len();
        &mut self.v[..n]
    }

    pub fn iter(&self) -> std::slice::Iter<'_, f64> {
        self.as_slice().iter()
    }

    /// Displacement of coordinate `i` (0-based, coordinate order).
    #[inline]
    pub fn displacement(&self, i: usize) -> f64 {
        self.as_slice()[i]
    }

    /// Velocity of coordinate `i`.
    #[inline]
    pub fn velocity(&self, i: usize) -> f64 {
        self.as_slice()[self.dof() + i]
    }

    /// The mesh displacement of `stage` (half clearances of stage I).
    pub fn mesh_displacement(&self, stage: Stage) -> f64 {
        self.displacement(stage.mesh_coordinate() - 1)
    }

    /// The mesh velocity of `stage` (per tau).
    pub fn mesh_velocity(&self, stage: Stage) -> f64 {
        self.velocity(stage.mesh_coordinate() - 1)
    }

    /// The twist of `shaft`.
    pub fn shaft_twist(&self, shaft: Shaft) -> f64 {
        self.displacement(shaft.twist_coordinate() - 1)
    }

    /// The twist rate of `shaft`.
    pub fn shaft_twist_rate(&self, shaft: Shaft) -> f64 {
        self.velocity(shaft.twist_coordinate() - 1)
    }

    /// The state as a fixed-size array, for code written for one size (`D = 2 dof`).
    ///
    /// # Panics
    /// If the state has another size (a caller's invariant: it refused other trains).
    pub fn fixed<const D: usize>(&self) -> [f64; D] {
        assert_eq!(self.len(), D, "a {}-value state read as {D}", self.len());
        std::array::from_fn(|i| self.v[i])
    }
}

impl From<[f64; 6]> for StateVector {
    /// A two-stage state `[u1, u2, u3, u1', u2', u3']`.
    fn from(y: [f64; 6]) -> Self {
        StateVector::from_fn(3, |i| y[i])
    }
}

impl Index<usize> for StateVector {
    type Output = f64;
    #[inline]
    fn index(&self, i: usize) -> &f64 {
        &self.as_slice()[i]
    }
}

impl IndexMut<usize> for StateVector {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        &mut self.as_mut_slice()[i]
    }
}

impl Serialize for StateVector {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for StateVector {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        StateVector::from_slice(&v).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "a state has 2 (2n - 1) values for n = 1 to {MAX_STAGES} stages, not {}",
                v.len()
            ))
        })
    }
}

/// One value per stage, in stage order, in fixed capacity (`Copy` when `T` is).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Staged<T> {
    len: u8,
    v: [T; MAX_STAGES],
}

impl<T: Copy> Staged<T> {
    /// `f(j)` for stages `j = 0..stages` (`1..=MAX_STAGES`).
    #[inline]
    pub fn from_fn(stages: usize, mut f: impl FnMut(usize) -> T) -> Self {
        assert!(
            (1..=MAX_STAGES).contains(&stages),
            "a train has 1 to MAX_STAGES stages"
        );
        let first = f(0);
        let mut v = [first; MAX_STAGES];
        for (j, x) in v.iter_mut().enumerate().take(stages).skip(1) {
            *x = f(j);
        }
        Staged {
            len: stages as u8,
            v,
        }
    }

    /// The values of `v` (one per stage).
    pub fn from_slice(v: &[T]) -> Self {
        Self::from_fn(v.len(), |j| v[j])
    }

    /// Number of stages.
    #[inline]
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Never: a train has at least one stage.
    pub fn is_empty(&self) -> bool {
        false
    }

    #[inline]
    pub fn as_slice(&self) -> &[T] {
        &self.v[..self.len()]
    }

    #[inline]
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        let n = self.len();
        &mut self.v[..n]
    }

    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.as_slice().iter()
    }

    pub fn map<U: Copy>(&self, mut f: impl FnMut(T) -> U) -> Staged<U> {
        Staged::from_fn(self.len(), |j| f(self.v[j]))
    }

    /// The first `S` values (`S` at most the stage count), without a check of the count in
    /// release builds: for an engine's hot loop, written for `S` stages.
    #[inline(always)]
    pub fn head<const S: usize>(&self) -> [T; S] {
        debug_assert!(S <= self.len());
        std::array::from_fn(|j| self.v[j])
    }

    /// The values as a fixed-size array, for code written for `S` stages.
    ///
    /// # Panics
    /// If there are not `S` stages (a caller's invariant).
    #[inline]
    pub fn fixed<const S: usize>(&self) -> [T; S] {
        assert_eq!(self.len(), S, "{} stages read as {S}", self.len());
        std::array::from_fn(|j| self.v[j])
    }
}

impl<T: Copy, const S: usize> From<[T; S]> for Staged<T> {
    fn from(v: [T; S]) -> Self {
        Staged::from_slice(&v)
    }
}

impl<T: Copy> Index<usize> for Staged<T> {
    type Output = T;
    #[inline]
    fn index(&self, j: usize) -> &T {
        &self.as_slice()[j]
    }
}

impl<T: Copy> IndexMut<usize> for Staged<T> {
    #[inline]
    fn index_mut(&mut self, j: usize) -> &mut T {
        &mut self.as_mut_slice()[j]
    }
}

impl<T: Copy> Index<Stage> for Staged<T> {
    type Output = T;
    fn index(&self, stage: Stage) -> &T {
        &self[stage.index()]
    }
}

impl<'a, T: Copy> IntoIterator for &'a Staged<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl<'a> IntoIterator for &'a StateVector {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl<T: Copy + Serialize> Serialize for Staged<T> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

/// Run `$body` with `$s` the stage count `$stages` (1 to 4) as a constant, `$d = 2 $s - 1` its
/// coordinates and `$m = 2 $d` its state values, so that an engine written for fixed sizes is
/// compiled once per stage count.
macro_rules! with_stages {
    ($stages:expr, $s:ident, $d:ident, $m:ident => $body:expr) => {
        match $stages {
            1 => {
                const $s: usize = 1;
                const $d: usize = 1;
                const $m: usize = 2;
                $body
            }
            2 => {
                const $s: usize = 2;
                const $d: usize = 3;
                const $m: usize = 6;
                $body
            }
            3 => {
                const $s: usize = 3;
                const $d: usize = 5;
                const $m: usize = 10;
                $body
            }
            _ => {
                const $s: usize = 4;
                const $d: usize = 7;
                const $m: usize = 14;
                $body
            }
        }
    };
}
pub(crate) use with_stages;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_two_stage_state_reads_as_before() {
        let y = StateVector::from([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(y.dof(), 3);
        assert_eq!(y.mesh_velocity(Stage::II), 6.0);
        assert_eq!(y.shaft_twist(Shaft::FIRST), 2.0);
        assert_eq!(y.fixed::<6>(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let json = serde_json::to_string(&y).unwrap();
        assert_eq!(
            json,
            serde_json::to_string(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap()
        );
        assert_eq!(serde_json::from_str::<StateVector>(&json).unwrap(), y);
        assert!(serde_json::from_str::<StateVector>("[1.0, 2.0, 3.0]").is_err());
    }
}

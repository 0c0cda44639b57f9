//! Fixed-capacity vectors and square matrices over the train's coordinates
//! `(x_{m,1}, x_{s,1}, x_{m,2}, ..., x_{m,n})`: `2n - 1` of them, at most [`MAX_DOF`].

use std::ops::{Index, IndexMut};

use crate::stage::MAX_STAGES;

/// The most coordinates a train has: `2 MAX_STAGES - 1`.
pub const MAX_DOF: usize = 2 * MAX_STAGES - 1;

/// A square matrix over the coordinates, indexed `a[i][j]` (row `i` a slice of `dof` values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofMatrix {
    dof: usize,
    a: [[f64; MAX_DOF]; MAX_DOF],
}

impl DofMatrix {
    /// The `dof x dof` zero matrix.
    pub fn zeros(dof: usize) -> Self {
        assert!(
            (1..=MAX_DOF).contains(&dof),
            "a train has 1 to MAX_DOF coordinates"
        );
        DofMatrix {
            dof,
            a: [[0.0; MAX_DOF]; MAX_DOF],
        }
    }

    /// `f(i, j)` at every entry.
    pub fn from_fn(dof: usize, mut f: impl FnMut(usize, usize) -> f64) -> Self {
        let mut m = Self::zeros(dof);
        for i in 0..dof {
            for j in 0..dof {
                m.a[i][j] = f(i, j);
            }
        }
        m
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The rows, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.a[..self.dof].iter().map(|r| &r[..self.dof])
    }

    /// Entry `(i, j)` (below [`MAX_DOF`]; entries past `dof` are 0), for a hot loop of fixed
    /// length.
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i][j]
    }

    /// The matrix as a fixed-size array, for an engine written for `D` coordinates.
    pub fn fixed<const D: usize>(&self) -> [[f64; D]; D] {
        assert_eq!(
            self.dof, D,
            "a {D}-coordinate engine on a {}-coordinate train",
            self.dof
        );
        std::array::from_fn(|i| std::array::from_fn(|j| self.a[i][j]))
    }

    /// The matrix in nalgebra's form (for eigenvalues and solves).
    pub fn to_dmatrix(&self) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(self.dof, self.dof, |i, j| self.a[i][j])
    }
}

impl Index<usize> for DofMatrix {
    type Output = [f64];
    fn index(&self, i: usize) -> &[f64] {
        &self.a[..self.dof][i][..self.dof]
    }
}

impl IndexMut<usize> for DofMatrix {
    fn index_mut(&mut self, i: usize) -> &mut [f64] {
        let dof = self.dof;
        &mut self.a[..dof][i][..dof]
    }
}

/// A vector over the coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofVector {
    dof: usize,
    v: [f64; MAX_DOF],
}

impl DofVector {
    /// The zero vector of `dof` coordinates.
    pub fn zeros(dof: usize) -> Self {
        assert!(
            (1..=MAX_DOF).contains(&dof),
            "a train has 1 to MAX_DOF coordinates"
        );
        DofVector {
            dof,
            v: [0.0; MAX_DOF],
        }
    }

    /// `f(i)` at every coordinate.
    pub fn from_fn(dof: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        let mut x = Self::zeros(dof);
        for i in 0..dof {
            x.v[i] = f(i);
        }
        x
    }

    pub fn dof(&self) -> usize {
        self.dof
    }

    pub fn as_slice(&self) -> &[f64] {
        &self.v[..self.dof]
    }

    pub fn iter(&self) -> std::slice::Iter<'_, f64> {
        self.as_slice().iter()
    }

    /// The vector as a fixed-size array, for an engine written for `D` coordinates.
    pub fn fixed<const D: usize>(&self) -> [f64; D] {
        assert_eq!(
            self.dof, D,
            "a {D}-coordinate engine on a {}-coordinate train",
            self.dof
        );
        std::array::from_fn(|i| self.v[i])
    }
}

impl Index<usize> for DofVector {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        &self.as_slice()[i]
    }
}

impl IndexMut<usize> for DofVector {
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        let dof = self.dof;
        &mut self.v[..dof][i]
    }
}

/// Run `$body` with `$d` a constant equal to `$dof`, one of 1, 3, 5, 7 (the coordinates of 1 to
/// 4 stages), so that fixed-size nalgebra types of that size can be used: each arm is compiled
/// for its own size.
macro_rules! with_dof {
    ($dof:expr, $d:ident => $body:expr) => {
        match $dof {
            1 => {
                const $d: usize = 1;
                $body
            }
            3 => {
                const $d: usize = 3;
                $body
            }
            5 => {
                const $d: usize = 5;
                $body
            }
            _ => {
                const $d: usize = 7;
                $body
            }
        }
    };
}
pub(crate) use with_dof;

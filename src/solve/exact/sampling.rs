//! Sums over the recorder's uniform samples in closed form, for the sampled RMS.
//!
//! On a segment with `z(t) = e^{A t} z0`, the samples `d` apart from `z_0` are `z_k = E^k z_0`
//! with `E = e^{A d}`, so for a measured row `r` and `n` samples
//! `sum_k z_k[r] = L_n . z_0` and `sum_k z_k[r]^2 = z_0^T S_n z_0` with
//! `L_n = sum_{k<n} q_k`, `S_n = sum_{k<n} q_k q_k^T` and `q_k = (E^T)^k e_r`. The tables hold
//! `L`, `S` and `E^n` for `n = 2^i`, `i < LEVELS`, built by doubling
//! (`S_2n = S_n + (E^n)^T S_n E^n`); a run of `n` samples is taken as blocks of its binary
//! digits, `z_0` advanced by `E^(2^i)` between blocks. The sums are the sample-by-sample ones
//! regrouped (to round-off); a table is about 9 KB per state.

use super::expm::{Mat, Vector, expm};

/// Block sizes `1, 2, 4, ..., 2^(LEVELS-1)`.
const LEVELS: usize = 7;

/// One block size `2^i`.
#[derive(Clone, Copy)]
struct Block<const N: usize> {
    lin: [Vector<N>; 2],
    quad: [Mat<N>; 2],
    /// `E^(2^i)`.
    pow: Mat<N>,
}

/// `E` and the block sums of one state.
pub struct SampleTable<const N: usize> {
    /// `E = e^{A d}`, one sample spacing.
    pub step: Mat<N>,
    blocks: Option<Box<[Block<N>; LEVELS]>>,
}

impl<const N: usize> SampleTable<N> {
    /// Only `E`, for dense output (no sums).
    pub fn step_only(a: &Mat<N>, d: f64) -> Self {
        SampleTable {
            step: expm(a, d),
            blocks: None,
        }
    }

    /// Whether the block sums are built.
    pub fn has_sums(&self) -> bool {
        self.blocks.is_some()
    }

    /// Tables for `a` with sample spacing `d` (tau) and measured `rows`.
    pub fn new(a: &Mat<N>, d: f64, rows: [usize; 2]) -> Self {
        let step = expm(a, d);
        let lin = rows.map(|r| {
            let mut e = Vector::<N>::zeros();
            e[r] = 1.0;
            e
        });
        let quad = lin.map(|e| e * e.transpose());
        let mut b = Block {
            lin,
            quad,
            pow: step,
        };
        let blocks = Box::new(std::array::from_fn(|i| {
            if i > 0 {
                let p = b.pow;
                for m in 0..2 {
                    b.lin[m] += p.tr_mul(&b.lin[m]);
                    b.quad[m] += p.tr_mul(&(b.quad[m] * p));
                }
                b.pow = p * p;
            }
            b
        }));
        SampleTable {
            step,
            blocks: Some(blocks),
        }
    }

    /// `[sum z_k[r], sum z_k[r]^2]` per row over `n` samples from `z0` (needs the sums built).
    pub fn sums(&self, z0: &Vector<N>, n: u64) -> [[f64; 2]; 2] {
        let blocks = self.blocks.as_ref().expect("sample sums built");
        let mut z = *z0;
        let mut left = n;
        let mut acc = [[0.0; 2]; 2];
        while left > 0 {
            let i = (63 - left.leading_zeros() as usize).min(LEVELS - 1);
            let b = &blocks[i];
            for (m, a) in acc.iter_mut().enumerate() {
                a[0] += b.lin[m].dot(&z);
                a[1] += z.dot(&(b.quad[m] * z));
            }
            left -= 1 << i;
            if left > 0 {
                z = b.pow * z;
            }
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_sums_equal_sample_by_sample_sums() {
        // a damped oscillator with a constant force, augmented
        let a = Mat::<3>::new(0.0, 1.0, 0.0, -2.9, -0.1, 0.8, 0.0, 0.0, 0.0);
        let d = 0.013;
        let t = SampleTable::new(&a, d, [0, 1]);
        let z0 = Vector::<3>::new(0.4, -0.3, 1.0);
        for n in [1u64, 2, 3, 63, 64, 65, 127, 128, 200, 1000] {
            let mut want = [[0.0; 2]; 2];
            let mut z = z0;
            for _ in 0..n {
                for (r, w) in want.iter_mut().enumerate() {
                    w[0] += z[r];
                    w[1] += z[r] * z[r];
                }
                z = t.step * z;
            }
            let got = t.sums(&z0, n);
            for r in 0..2 {
                for q in 0..2 {
                    let err = (got[r][q] - want[r][q]).abs();
                    assert!(err <= 1e-13 * want[r][q].abs().max(1.0), "n {n}: {err:e}");
                }
            }
        }
    }
}

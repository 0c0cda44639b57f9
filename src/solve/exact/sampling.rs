//! Sums over the recorder's uniform samples in closed form, for the sampled RMS.
//!
//! On a segment with `z(t) = e^{A t} z0`, the samples `d` apart from `z_0` are `z_k = E^k z_0`
//! with `E = e^{A d}`, so for a measured row `r` and `n` samples
//! `sum_k z_k[r] = L_n . z_0` and `sum_k z_k[r]^2 = z_0^T S_n z_0` with
//! `L_n = sum_{k<n} q_k`, `S_n = sum_{k<n} q_k q_k^T` and `q_k = (E^T)^k e_r`. The tables hold
//! `L`, `S` and `E^n` for `n = 8 2^i`, `i < LEVELS`: the first from the measured rows of
//! `E^k`, `k < 8` (`S_8 = sum q_k q_k^T`), the others by doubling
//! (`S_2n = S_n + (E^n)^T S_n E^n`). A run of `n` samples is taken as blocks of the binary
//! digits of `n - n mod 8`, `z_0` advanced by `E^(8 2^i)` between blocks, and its last
//! `n mod 8` samples one by one from those rows. The sums are the sample-by-sample ones
//! regrouped (to round-off); a table is about 7 KB per state. Centred on the drift solution
//! (no transmission error), the constant coordinate of `z - z_a` is zero and stays zero, so the
//! tables are formed on the six physical coordinates alone ([`Tables::Physical`]).
//!
//! A periodic response repeats its segments exactly: the same state and the same number of
//! samples, period after period. [`SumLedger`] therefore defers the repeats of a key
//! `(state, n, half)` after its first [`DEFER_AFTER`]: their sums are
//! `sum z0^T S_n z0 = tr(S_n M)` and `L_n . v` with `M = sum z0 z0^T` and `v = sum z0`, so one
//! walk of the blocks on `(M, v)` (with `M` carried by the congruence `P M P^T`,
//! [`SampleTable::sums_of_moments`]) does for all of them.
//!
//! All of it is formed on `z - z_a`, with `z_a + t [v, 0, 0]` the state's solution of constant
//! velocity (`system::drift`, kept per state in `Lti::drift`), and `v_r` added back: the sums of squares are quadratic forms,
//! and on `z` itself (displacements near the half clearance, the constant 1) their round-off
//! swamped a vibration below about 1e-5 of them.

use super::expm::{Mat, Vector, expm};
use super::system::PLAIN;
use crate::solve::observer::Half;

/// Block sizes `TAIL 2^i`, `i < LEVELS`: 8 to 64.
const LEVELS: usize = 4;
/// A run's last `n mod TAIL` samples are summed one by one, from the measured rows of `E^k`,
/// `k < TAIL`: two dots a sample, where blocks of 1, 2 and 4 would take two quadratic forms
/// and a mat-vec each. The same rows give the first block, `S_8 = sum q_k q_k^T`, by rank-one
/// updates: three doublings (15 matrix products) fewer per table.
const TAIL: usize = 8;

/// One block size `TAIL 2^i`, on states of dimension `M`.
#[derive(Clone, Copy)]
struct Block<const M: usize> {
    lin: [Vector<M>; 2],
    quad: [Mat<M>; 2],
    /// `E^(2^i)`.
    pow: Mat<M>,
}

/// The block sums and tail rows of one state, on states of dimension `M`.
struct Sums<const M: usize> {
    /// `LEVELS` blocks.
    blocks: Box<[Block<M>]>,
    /// Rows `rows[m]` of `E^k` for `k < TAIL`, as columns: `tail[k][m] . z = (E^k z)[rows[m]]`.
    tail: Box<[[Vector<M>; 2]; TAIL]>,
}

/// The sums on the whole augmented state, or, centred on the drift solution without
/// transmission error, on its first six coordinates: `z - z_a` has a zero constant coordinate,
/// which `E = [[E_6, f], [0, 1]]` keeps zero, so only `E_6` acts on it (products of 6 x 6
/// matrices instead of 7 x 7 in the tables and the walks).
enum Tables<const N: usize> {
    Whole(Sums<N>),
    Physical(Sums<6>),
}

/// `E` and the block sums of one state.
pub struct SampleTable<const N: usize> {
    /// `E = e^{A d}`, one sample spacing.
    pub step: Mat<N>,
    sums: Option<Tables<N>>,
    /// The solution with constant velocities `z_a + t [v, 0, 0]` ([`drift`]) and its measured
    /// rows `v_r`: the sums are formed on `z - z_a` (as small as the vibration) and `v_r` added
    /// back, so they keep their digits however small the vibration is against the
    /// displacements and the constant in `z`.
    center: Option<(Vector<N>, [f64; 2])>,
}

impl<const N: usize> SampleTable<N> {
    /// Only `E`, for dense output (no sums).
    pub fn step_only(a: &Mat<N>, d: f64) -> Self {
        SampleTable {
            step: expm(a, d),
            sums: None,
            center: None,
        }
    }

    /// Whether the block sums are built.
    pub fn has_sums(&self) -> bool {
        self.sums.is_some()
    }

    /// Tables for `a` with sample spacing `d` (tau) and measured `rows`, the sums centred on
    /// `drift` (the state's solution of constant velocity, [`super::system::drift`]) when given.
    pub fn new(a: &Mat<N>, d: f64, rows: [usize; 2], drift: Option<Vector<N>>) -> Self {
        let step = expm(a, d);
        // rows of constant value along the drift: velocities (3..6) only
        let center = drift
            .filter(|_| rows.iter().all(|r| (3..6).contains(r)))
            .map(|za| (za, rows.map(|r| za[r])));
        let sums = if center.is_some() && N == PLAIN {
            Tables::Physical(Sums::new(&step.fixed_view::<6, 6>(0, 0).into_owned(), rows))
        } else {
            Tables::Whole(Sums::new(&step, rows))
        };
        SampleTable {
            step,
            sums: Some(sums),
            center,
        }
    }

    /// `z - z_a`, the state the sums are formed on (`z` itself without a drift solution).
    #[inline]
    pub fn center(&self, z: &Vector<N>) -> Vector<N> {
        match &self.center {
            Some((za, _)) => z - za,
            None => *z,
        }
    }

    /// Sums of `samples` samples of `v_r + d_k` from the sums of `d_k`:
    /// `sum = samples v_r + sum d`, `sum sq = samples v_r^2 + 2 v_r sum d + sum d^2`.
    #[inline]
    fn uncenter(&self, mut raw: [[f64; 2]; 2], samples: u64) -> [[f64; 2]; 2] {
        if let Some((_, v)) = &self.center {
            let n = samples as f64;
            for (a, &v) in raw.iter_mut().zip(v) {
                a[1] += v * (n * v + 2.0 * a[0]);
                a[0] += n * v;
            }
        }
        raw
    }

    fn tables(&self) -> &Tables<N> {
        self.sums.as_ref().expect("sample sums built")
    }

    /// `[sum z_k[r], sum z_k[r]^2]` per row over `n` samples from `z0` (needs the sums built).
    pub fn sums(&self, z0: &Vector<N>, n: u64) -> [[f64; 2]; 2] {
        self.sums_centered(&self.center(z0), n)
    }

    /// [`SampleTable::sums`] from `d = center(z0)`: blocks of 8 or more, then the last
    /// `n mod 8` samples one by one, on `d`; then the drift's rows added back.
    pub fn sums_centered(&self, d: &Vector<N>, n: u64) -> [[f64; 2]; 2] {
        let raw = match self.tables() {
            Tables::Whole(t) => t.sums(d, n),
            Tables::Physical(t) => t.sums(&physical_part(d), n),
        };
        self.uncenter(raw, n)
    }

    /// [`SampleTable::sums`] summed over `runs` runs of `n` samples from their first states,
    /// given only `m = sum d d^T` and `v = sum d` over the runs of their centred states
    /// `d = center(z0)`.
    pub fn sums_of_moments(&self, m: &Mat<N>, v: &Vector<N>, n: u64, runs: u64) -> [[f64; 2]; 2] {
        let raw = match self.tables() {
            Tables::Whole(t) => t.sums_of_moments(m, v, n),
            Tables::Physical(t) => {
                let m6 = m.fixed_view::<6, 6>(0, 0).into_owned();
                t.sums_of_moments(&m6, &physical_part(v), n)
            }
        };
        self.uncenter(raw, runs * n)
    }
}

/// The first six coordinates of an augmented state.
#[inline]
fn physical_part<const N: usize>(z: &Vector<N>) -> Vector<6> {
    Vector::<6>::from_fn(|i, _| z[i])
}

impl<const M: usize> Sums<M> {
    /// The blocks and tail rows of `step` (`E`) for the measured `rows`.
    fn new(step: &Mat<M>, rows: [usize; 2]) -> Self {
        let lin = rows.map(|r| {
            let mut e = Vector::<M>::zeros();
            e[r] = 1.0;
            e
        });
        let mut tail = Box::new([lin; TAIL]);
        for k in 1..TAIL {
            tail[k] = tail[k - 1].map(|q| step.tr_mul(&q));
        }
        // the first block from the rows: L_8 = sum q_k, S_8 = sum q_k q_k^T, E^8 by squaring
        let mut first = Block {
            lin: [Vector::<M>::zeros(); 2],
            quad: [Mat::<M>::zeros(); 2],
            pow: *step,
        };
        for rows in tail.iter() {
            for ((lin, quad), q) in first.lin.iter_mut().zip(&mut first.quad).zip(rows) {
                *lin += q;
                quad.ger(1.0, q, q, 1.0);
            }
        }
        for _ in 0..TAIL.trailing_zeros() {
            first.pow = first.pow * first.pow;
        }
        // built in place on the heap (a block is 1-2 KB, costly to move)
        let mut blocks = vec![first; LEVELS].into_boxed_slice();
        for i in 1..LEVELS {
            let (done, rest) = blocks.split_at_mut(i);
            let (prev, cur) = (&done[i - 1], &mut rest[0]);
            let p = prev.pow;
            for m in 0..2 {
                cur.lin[m] = prev.lin[m] + p.tr_mul(&prev.lin[m]);
                cur.quad[m] = prev.quad[m] + p.tr_mul(&(prev.quad[m] * p));
            }
            cur.pow = p * p;
        }
        Sums { blocks, tail }
    }

    /// The blocks a run of `n` samples (a multiple of `TAIL`) is taken as (the binary digits of
    /// `n / TAIL` from the largest, the largest block repeated past it), each with whether more
    /// follow.
    fn walk(&self, n: u64) -> impl Iterator<Item = (&Block<M>, bool)> {
        debug_assert_eq!(n % TAIL as u64, 0);
        let blocks = &self.blocks;
        let mut left = n / TAIL as u64;
        std::iter::from_fn(move || {
            (left > 0).then(|| {
                let i = (63 - left.leading_zeros() as usize).min(LEVELS - 1);
                left -= 1 << i;
                (&blocks[i], left > 0)
            })
        })
    }

    /// The raw sums over `n` samples from `d`: blocks of 8 or more, then the last `n mod 8`
    /// samples one by one.
    fn sums(&self, d: &Vector<M>, n: u64) -> [[f64; 2]; 2] {
        let last = (n % TAIL as u64) as usize;
        let mut z = *d;
        let mut acc = [[0.0; 2]; 2];
        for (b, more) in self.walk(n - last as u64) {
            for (m, a) in acc.iter_mut().enumerate() {
                a[0] += b.lin[m].dot(&z);
                a[1] += z.dot(&(b.quad[m] * z));
            }
            if more || last > 0 {
                z = b.pow * z;
            }
        }
        for rows in &self.tail[..last] {
            for (m, a) in acc.iter_mut().enumerate() {
                let v = rows[m].dot(&z);
                a[0] += v;
                a[1] += v * v;
            }
        }
        acc
    }

    /// The raw sums over runs of `n` samples from their moments `m = sum d d^T`, `v = sum d`.
    fn sums_of_moments(&self, m: &Mat<M>, v: &Vector<M>, n: u64) -> [[f64; 2]; 2] {
        let last = (n % TAIL as u64) as usize;
        let (mut m, mut v) = (*m, *v);
        let mut acc = [[0.0; 2]; 2];
        for (b, more) in self.walk(n - last as u64) {
            for (r, a) in acc.iter_mut().enumerate() {
                a[0] += b.lin[r].dot(&v);
                // tr(Q M) for symmetric Q and M
                a[1] += b.quad[r].dot(&m);
            }
            if more || last > 0 {
                v = b.pow * v;
                m = b.pow * m * b.pow.transpose();
            }
        }
        for rows in &self.tail[..last] {
            for (r, a) in acc.iter_mut().enumerate() {
                a[0] += rows[r].dot(&v);
                // sum over the runs of (q . z0)^2 = q^T M q
                a[1] += rows[r].dot(&(m * rows[r]));
            }
        }
        acc
    }
}

/// Occurrences of a key summed one by one before later ones are deferred: a deferred key costs
/// one walk of the blocks with matrix products (several runs' worth) when it is resolved, and
/// keys recur many times in the runs that defer, so an early start pays (the value measured
/// best: `docs/engine-perf.md`, numbers behind the constants).
pub const DEFER_AFTER: u32 = 2;
/// Keys tracked per state, and keys deferring at once, at most (beyond them, sums are immediate).
const KEYS_PER_STATE: usize = 12;
const BUCKETS: usize = 64;

#[derive(Clone, Copy)]
struct Entry {
    n: u64,
    half: Half,
    seen: u32,
    /// Index of its bucket, once it defers.
    bucket: Option<u16>,
}

struct Bucket<const N: usize> {
    state: usize,
    n: u64,
    half: Half,
    runs: u64,
    m: Mat<N>,
    v: Vector<N>,
}

/// Sample sums owed to the observer: `samples` samples of `half`, and their
/// `[sum v, sum v^2]` per measured row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DueSums {
    pub half: Half,
    pub samples: u64,
    pub sums: [[f64; 2]; 2],
}

/// What [`SumLedger::offer`] did with a run of samples.
pub enum Offer {
    /// Sum it now.
    Now,
    /// Taken into a bucket, summed at [`SumLedger::drain`].
    Deferred,
}

/// The deferred sample sums of one engine (see the module notes). Its memory is taken on first
/// use and never grows after.
#[derive(Default)]
pub struct SumLedger<const N: usize> {
    keys: Vec<([Entry; KEYS_PER_STATE], usize)>,
    buckets: Vec<Bucket<N>>,
}

impl<const N: usize> SumLedger<N> {
    /// Offer the run of `n` samples from `z0` in `state`, in `half` of the record.
    pub fn offer(&mut self, state: usize, n: u64, half: Half, z0: &Vector<N>) -> Offer {
        if self.keys.is_empty() {
            self.buckets = Vec::with_capacity(BUCKETS);
        }
        if state >= self.keys.len() {
            let empty = Entry {
                n: 0,
                half: Half::First,
                seen: 0,
                bucket: None,
            };
            self.keys.resize(state + 1, ([empty; KEYS_PER_STATE], 0));
        }
        let (entries, used) = &mut self.keys[state];
        let mut found = None;
        for (i, e) in entries[..*used].iter().enumerate() {
            if e.n == n && e.half == half {
                found = Some(i);
                break;
            }
        }
        let Some(i) = found else {
            if *used < KEYS_PER_STATE {
                entries[*used] = Entry {
                    n,
                    half,
                    seen: 1,
                    bucket: None,
                };
                *used += 1;
            }
            return Offer::Now;
        };
        let e = &mut entries[i];
        e.seen = e.seen.saturating_add(1);
        if e.seen <= DEFER_AFTER {
            return Offer::Now;
        }
        let b = match e.bucket {
            Some(b) => b as usize,
            None if self.buckets.len() < BUCKETS => {
                e.bucket = Some(self.buckets.len() as u16);
                self.buckets.push(Bucket {
                    state,
                    n,
                    half,
                    runs: 0,
                    m: Mat::<N>::zeros(),
                    v: Vector::<N>::zeros(),
                });
                self.buckets.len() - 1
            }
            None => return Offer::Now,
        };
        let bucket = &mut self.buckets[b];
        bucket.runs += 1;
        bucket.m.ger(1.0, z0, z0, 1.0);
        bucket.v += z0;
        Offer::Deferred
    }

    /// Hand every bucket's sums to `out`, from the tables per state, and empty the buckets
    /// (the keys and their counts stay).
    pub fn drain<'t>(
        &mut self,
        tables: impl Fn(usize) -> Option<&'t SampleTable<N>>,
        mut out: impl FnMut(DueSums),
    ) {
        for b in self.buckets.iter_mut().filter(|b| b.runs > 0) {
            let table = tables(b.state).expect("table of a deferred state");
            out(DueSums {
                half: b.half,
                samples: b.runs * b.n,
                sums: table.sums_of_moments(&b.m, &b.v, b.n, b.runs),
            });
            b.runs = 0;
            b.m.fill(0.0);
            b.v.fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sums of several runs from their moments equal the runs' sums one by one.
    #[test]
    fn sums_of_moments_equal_the_runs_summed() {
        let a = Mat::<3>::new(0.0, 1.0, 0.0, -2.9, -0.1, 0.8, 0.0, 0.0, 0.0);
        let t = SampleTable::new(&a, 0.013, [0, 1], None);
        let starts = [
            Vector::<3>::new(0.4, -0.3, 1.0),
            Vector::<3>::new(-0.1, 0.7, 1.0),
            Vector::<3>::new(0.25, 0.05, 1.0),
        ];
        for n in [1u64, 3, 64, 77, 200] {
            let mut want = [[0.0; 2]; 2];
            let (mut m, mut v) = (Mat::<3>::zeros(), Vector::<3>::zeros());
            for z in &starts {
                let s = t.sums(z, n);
                for r in 0..2 {
                    want[r][0] += s[r][0];
                    want[r][1] += s[r][1];
                }
                m += z * z.transpose();
                v += z;
            }
            let got = t.sums_of_moments(&m, &v, n, starts.len() as u64);
            for r in 0..2 {
                for q in 0..2 {
                    let err = (got[r][q] - want[r][q]).abs();
                    assert!(err <= 1e-12 * want[r][q].abs().max(1.0), "n {n}: {err:e}");
                }
            }
        }
    }

    /// A key is summed now for its first `DEFER_AFTER` runs, then deferred; draining gives the
    /// deferred runs' sums, under their half and sample count.
    #[test]
    fn ledger_defers_repeats_and_drains_them() {
        let a = Mat::<3>::new(0.0, 1.0, 0.0, -2.9, -0.1, 0.8, 0.0, 0.0, 0.0);
        let mut tables: Vec<Option<SampleTable<3>>> = (0..36).map(|_| None).collect();
        tables[5] = Some(SampleTable::new(&a, 0.013, [0, 1], None));
        let mut ledger = SumLedger::<3>::default();
        let z = Vector::<3>::new(0.4, -0.3, 1.0);
        let mut deferred = 0;
        for _ in 0..12 {
            if let Offer::Deferred = ledger.offer(5, 40, Half::Last, &z) {
                deferred += 1;
            }
        }
        assert_eq!(deferred, 12 - DEFER_AFTER as u64);
        let one = tables[5].as_ref().unwrap().sums(&z, 40);
        let mut got = Vec::new();
        ledger.drain(|s| tables[s].as_ref(), |due| got.push(due));
        assert_eq!(got.len(), 1);
        let DueSums {
            half,
            samples,
            sums,
        } = got[0];
        assert_eq!((half, samples), (Half::Last, 40 * deferred));
        for r in 0..2 {
            for q in 0..2 {
                let want = one[r][q] * deferred as f64;
                assert!((sums[r][q] - want).abs() <= 1e-12 * want.abs().max(1.0));
            }
        }
        // drained: nothing more to hand out
        ledger.drain(|s| tables[s].as_ref(), |_| panic!("drained twice"));
    }

    /// Centred on the drift solution, a state of the exact engine's systems is summed on its
    /// six physical coordinates: the sums, single and from moments, equal those of the whole
    /// 7 x 7 tables and those of the samples chained one by one with `E` (about the drift
    /// too), to 1e-13 of their scale.
    #[test]
    fn physical_tables_equal_the_whole_state_ones() {
        use super::super::shared::RMS_ROWS;
        use super::super::system::Lti;
        let model = crate::Model::new(&crate::GearTrainParams::load("ratio1").unwrap()).unwrap();
        let lti = Lti::<PLAIN>::new(&model, 0.0);
        let d = 2.0 * std::f64::consts::PI / 0.9 / 512.0;
        let mut checked = 0;
        for s in [0, 4, 13, 35] {
            let Some(za) = lti.drift[s] else { continue };
            let t = SampleTable::new(&lti.a[s], d, RMS_ROWS, Some(za));
            assert!(matches!(t.tables(), Tables::Physical(_)));
            let whole = Sums::<PLAIN>::new(&t.step, RMS_ROWS);
            let mut z0 = za;
            z0[0] += 0.03;
            z0[3] -= 0.02;
            z0[5] += 0.01;
            let z1 = t.step * t.step * z0;
            let (c0, c1) = (t.center(&z0), t.center(&z1));
            let m = c0 * c0.transpose() + c1 * c1.transpose();
            for n in [1u64, 7, 8, 64, 65, 200, 513] {
                let mut chained = [[0.0; 2]; 2];
                // chained about the drift too (its velocity rows are constant along it)
                for start in [c0, c1] {
                    let mut d = start;
                    for _ in 0..n {
                        for (w, &r) in chained.iter_mut().zip(&RMS_ROWS) {
                            let v = za[r] + d[r];
                            w[0] += v;
                            w[1] += v * v;
                        }
                        d = t.step * d;
                    }
                }
                let pair = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
                    [0, 1].map(|r| [0, 1].map(|q| a[r][q] + b[r][q]))
                };
                let one = pair(t.sums(&z0, n), t.sums(&z1, n));
                let moments = t.sums_of_moments(&m, &(c0 + c1), n, 2);
                let reference = pair(
                    t.uncenter(whole.sums(&c0, n), n),
                    t.uncenter(whole.sums(&c1, n), n),
                );
                for r in 0..2 {
                    // a sum's scale: sum |v| <= sqrt(samples sum v^2), and sum v^2 itself
                    let sq = reference[r][1];
                    let scale = [(2.0 * n as f64 * sq).sqrt(), sq];
                    for q in 0..2 {
                        let (want, tol) = (reference[r][q], scale[q]);
                        assert!((one[r][q] - want).abs() <= 1e-13 * tol, "s {s} n {n}");
                        assert!((moments[r][q] - want).abs() <= 1e-13 * tol, "s {s} n {n}");
                        assert!((chained[r][q] - want).abs() <= 1e-13 * tol, "s {s} n {n}");
                    }
                }
            }
            checked += 1;
        }
        assert!(checked >= 3, "states with a drift solution: {checked}");
    }

    #[test]
    fn table_sums_equal_sample_by_sample_sums() {
        // a damped oscillator with a constant force, augmented
        let a = Mat::<3>::new(0.0, 1.0, 0.0, -2.9, -0.1, 0.8, 0.0, 0.0, 0.0);
        let d = 0.013;
        let t = SampleTable::new(&a, d, [0, 1], None);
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

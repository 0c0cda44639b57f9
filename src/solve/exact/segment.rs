//! Dense output of the exact engine: `z(c) = e^{A (c - c0)} z0` on one segment.
//!
//! The segment keeps its times from the start of its system period (`base`), as the engine
//! steps: an absolute time is taken there exactly (`c - base`, two numbers within a period of
//! each other), so the offset of a sample from the segment start has the round-off of a time
//! within one period, however far into the run the period is.

use std::cell::{Cell, RefCell};

use nalgebra::Matrix6;

use super::expm::{Mat, Operator, Series, Vector};
use super::sampling::{DueSums, Offer, SampleTable, SumLedger};
use super::shared::Shared;
use super::system::Structured;
use super::system::physical;
use crate::model::Contact;
use crate::solve::observer::{Half, Segment, SegmentIntegrals};
use crate::solve::round;
use crate::solve::{Staged, StateVector};

/// A segment with constant stiffness and contact. Uniform samples (the recorder's grid) are
/// chained with the cached one-sample exponential `E_d = e^{A d}`, or summed in closed form
/// (`SampleTable`); an offset off that grid is bridged by the power series (exact to
/// round-off, `|A t| <= 1`).
pub struct ExactSegment<'a, const N: usize> {
    /// The start of the system period, absolute stage-I cycles (a whole number of periods).
    pub base: f64,
    /// Start and end in cycles from `base`.
    pub c0: f64,
    pub c1: f64,
    pub z0: Vector<N>,
    /// When the segment is its whole piece taken in the piece's `m` whole substeps: the
    /// substep exponential `e^{A h}` and `m` (the segment's flow is its power).
    pub substeps: Option<(&'a Mat<N>, u32)>,
    pub contact: Staged<Contact>,
    pub kappa: Staged<f64>,
    /// `A` of the segment's state, applied through its structure (for the series).
    pub a: &'a Structured<N>,
    /// The Omega's parts, whose sample table of this state (`e^{A d}` with `d = sample_dt`,
    /// and the sample sums) is built only when the observer samples: the monodromy's observer
    /// never does.
    pub shared: &'a Shared<N>,
    /// Whether this segment built that table (for the engine's count of exponentials).
    pub built: Cell<bool>,
    /// The state's index, and the engine's ledger of deferred sample sums (when it defers).
    pub state: usize,
    pub ledger: Option<&'a RefCell<SumLedger<N>>>,
    /// The sample sums summed at once, for the engine to hand to the observer after the
    /// segment (one request a segment: the recorder's never straddle a period).
    pub due: Cell<Option<DueSums>>,
    pub sample_dt: f64,
    /// `1 / sample_dt`.
    pub per_sample: f64,
    pub dtau_dc: f64,
    pub integrals: Option<SegmentIntegrals>,
    /// Last point evaluated (from `base`), to chain the next sample from it.
    pub memo: Cell<(f64, Vector<N>)>,
}

impl<const N: usize> ExactSegment<'_, N> {
    /// Coordinates of the train.
    fn dof(&self) -> usize {
        2 * self.contact.len() - 1
    }

    fn sample(&self) -> &SampleTable<N> {
        let (table, built) = self.shared.sample(self.state);
        if built {
            self.built.set(true);
        }
        table
    }

    /// The state at absolute time `c`.
    fn z_at(&self, c: f64) -> Vector<N> {
        let c = (c - self.base).clamp(self.c0, self.c1);
        let (cm, zm) = self.memo.get();
        let (cb, mut z) = if cm <= c {
            (cm, zm)
        } else {
            (self.c0, self.z0)
        };
        let dt = (c - cb) * self.dtau_dc;
        // floor (dt >= 0)
        let m = round::trunc((dt * self.per_sample + 1e-9).max(0.0));
        if m > 0.0 {
            let step = self.sample().step;
            for _ in 0..m as i64 {
                z = step * z;
            }
        }
        let r = dt - m * self.sample_dt;
        // below 1e-12 of a sample the offset is the round-off of the sample times themselves
        if r.abs() > 1e-12 * self.sample_dt {
            // r < d: one series step unless rho d > 1 (a very coarse sample grid), then split
            // so that each stays within one radian of the fastest mode
            let pieces = round::ceil(self.a.bound().0 * r.abs()).max(1.0);
            let h = r / pieces;
            for _ in 0..pieces as i64 {
                z = Series::advance(self.a, &z, h);
            }
        }
        self.memo.set((c, z));
        z
    }
}

impl<const N: usize> Segment for ExactSegment<'_, N> {
    fn start(&self) -> f64 {
        self.base + self.c0
    }
    fn end(&self) -> f64 {
        self.base + self.c1
    }
    fn contact(&self) -> Staged<Contact> {
        self.contact
    }
    fn kappa(&self) -> Staged<f64> {
        self.kappa
    }
    fn state_at(&self, c: f64) -> StateVector {
        physical(&self.z_at(c), self.dof())
    }
    fn integrals(&self) -> Option<SegmentIntegrals> {
        self.integrals
    }
    /// `(e^{A h})^m` restricted to the physical state: `A` is block upper triangular (the
    /// oscillators and the constant do not depend on `y`), so that block of the power is the
    /// power of the block. The same products as the engine's state took, so it is the
    /// derivative of the flow as computed.
    fn flow_into(&self, out: &mut [f64]) -> bool {
        let Some((e, m)) = self.substeps else {
            return false;
        };
        let block: Matrix6<f64> = e.fixed_view::<6, 6>(0, 0).into_owned();
        out[..36].copy_from_slice(power(block, m).as_slice());
        true
    }

    /// Summed at once, or deferred to the end of the run when the ledger takes them. A second
    /// request on the segment is declined (the caller then samples).
    fn request_sample_sums(&self, c_first: f64, n: u64, half: Half) -> bool {
        let sample = self.sample();
        if !sample.has_sums() || self.due.get().is_some() {
            return false;
        }
        // centred on the state's drift solution: the ledger's moments too
        let d = sample.center(&self.z_at(c_first));
        let offer = match self.ledger {
            Some(l) => l.borrow_mut().offer(self.state, n, half, &d),
            None => Offer::Now,
        };
        if let Offer::Now = offer {
            self.due.set(Some(DueSums {
                half,
                samples: n,
                sums: sample.sums_centered(&d, n),
            }));
        }
        true
    }
}

/// `b^m` by repeated squaring (the first factor taken as it is, not multiplied into `I`).
fn power(mut b: Matrix6<f64>, mut m: u32) -> Matrix6<f64> {
    let mut out: Option<Matrix6<f64>> = None;
    while m > 0 {
        if m & 1 == 1 {
            out = Some(out.map_or(b, |o| o * b));
        }
        m >>= 1;
        if m > 0 {
            b = b * b;
        }
    }
    out.unwrap_or_else(Matrix6::identity)
}

//! Dense output of the exact engine: `z(c) = e^{A (c - c0)} z0` on one segment.

use std::cell::{Cell, RefCell};

use super::expm::{Operator, Series, Vector};
use super::sampling::{Offer, SampleTable, SumLedger};
use super::system::Structured;
use super::system::physical;
use crate::model::Contact;
use crate::solve::observer::{SampleSums, Segment, SegmentIntegrals};
use crate::solve::round;

/// A segment with constant stiffness and contact. Uniform samples (the recorder's grid) are
/// chained with the cached one-sample exponential `E_d = e^{A d}`, or summed in closed form
/// ([`SampleTable`]); an offset off that grid is bridged by the power series (exact to
/// round-off, `|A t| <= 1`).
pub struct ExactSegment<'a, const N: usize> {
    pub c0: f64,
    pub c1: f64,
    pub z0: Vector<N>,
    pub contact: [Contact; 2],
    pub kappa: [f64; 2],
    /// `A` of the segment's state, applied through its structure (for the series).
    pub a: &'a Structured<N>,
    /// `e^{A d}` with `d = sample_dt` (tau), and the sample sums.
    pub sample: &'a SampleTable<N>,
    /// The state's index, and the engine's ledger of deferred sample sums (when it defers).
    pub state: usize,
    pub ledger: Option<&'a RefCell<SumLedger<N>>>,
    pub sample_dt: f64,
    /// `1 / sample_dt`.
    pub per_sample: f64,
    pub dtau_dc: f64,
    pub integrals: Option<SegmentIntegrals>,
    /// Last point evaluated, to chain the next sample from it.
    pub memo: Cell<(f64, Vector<N>)>,
}

impl<const N: usize> ExactSegment<'_, N> {
    fn z_at(&self, c: f64) -> Vector<N> {
        let c = c.clamp(self.c0, self.c1);
        let (cm, zm) = self.memo.get();
        let (cb, mut z) = if cm <= c {
            (cm, zm)
        } else {
            (self.c0, self.z0)
        };
        let dt = (c - cb) * self.dtau_dc;
        // floor (dt >= 0)
        let m = round::trunc((dt * self.per_sample + 1e-9).max(0.0));
        for _ in 0..m as i64 {
            z = self.sample.step * z;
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
        self.c0
    }
    fn end(&self) -> f64 {
        self.c1
    }
    fn contact(&self) -> [Contact; 2] {
        self.contact
    }
    fn kappa(&self) -> [f64; 2] {
        self.kappa
    }
    fn state_at(&self, c: f64) -> [f64; 6] {
        physical(&self.z_at(c))
    }
    fn integrals(&self) -> Option<SegmentIntegrals> {
        self.integrals
    }
    fn sample_sums(&self, c_first: f64, n: u64, tag: u8) -> Option<SampleSums> {
        if !self.sample.has_sums() {
            return None;
        }
        // centred on the state's drift solution: the ledger's moments too
        let d = self.sample.center(&self.z_at(c_first));
        let offer = match self.ledger {
            Some(l) => l.borrow_mut().offer(self.state, n, tag, &d),
            None => Offer::Now,
        };
        Some(match offer {
            Offer::Now => SampleSums::Now(self.sample.sums_centered(&d, n)),
            Offer::Deferred => SampleSums::Deferred,
        })
    }
}

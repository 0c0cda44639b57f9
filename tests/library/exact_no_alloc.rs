//! No heap allocation inside the exact engine's propagation loop once its caches are warm:
//! a counting global allocator around a steady-state stretch, with and without an observer.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use gearphase::solve::exact::system::{PLAIN, WITH_TE};
use gearphase::solve::{ExactEngine, Half, Observer, Propagator, RmsMethod, Segment, Simulation};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count only this thread's allocations while measuring (the test harness's own threads
    /// allocate at times of their own).
    static MEASURING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if MEASURING.with(|m| m.get()) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Samples every segment densely and sums its integrals, or its uniform samples in closed form
/// (512 per cycle, as the recorder does), without allocating.
#[derive(Default)]
struct Probe {
    segments: usize,
    sampled: usize,
    sum: f64,
}

impl Observer for Probe {
    fn segment(&mut self, seg: &dyn Segment) {
        self.segments += 1;
        let (a, b) = (seg.start(), seg.end());
        for k in 0..8 {
            self.sum += seg.state_at(a + (b - a) * k as f64 / 8.0)[3];
        }
        if let Some(i) = seg.integrals() {
            self.sum += i.sumsq[0];
        }
        let n = ((b - a) * 512.0).floor() as u64;
        if n > 0 && seg.request_sample_sums(a, n, Half::First) {
            self.sampled += 1;
        }
    }

    fn sample_sums(&mut self, _half: Half, _samples: u64, sums: &[[f64; 2]]) {
        self.sum += sums[0][1];
    }
}

fn check<const N: usize>(params: GearTrainParams, omega: f64, rms: RmsMethod) {
    let model = Model::new(&params).unwrap();
    let settings = SolveSettings {
        rms,
        ..SolveSettings::default()
    };
    let op = OperatingPoint::new(omega, 0.01);
    let mut sim = Simulation::new(&model, op, &settings).unwrap();
    let mut engine = ExactEngine::<N>::new(&model, omega, op.phase(), &settings);
    let period = engine.schedule().period;
    // warm up: transient and one observed pass fill every cache the steady state uses; the pass
    // spans enough system periods for the engine to defer recurring sample sums, as the measured
    // one does (its ledger takes its memory on first use)
    let mut probe = Probe::default();
    engine.run(&mut sim.state, 300.0, None).unwrap();
    let warm = 300.0 + 45.0 * period;
    engine.run(&mut sim.state, warm, Some(&mut probe)).unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    MEASURING.with(|m| m.set(true));
    engine.run(&mut sim.state, warm + 100.0, None).unwrap();
    engine
        .run(&mut sim.state, warm + 200.0, Some(&mut probe))
        .unwrap();
    MEASURING.with(|m| m.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(probe.segments > 100 && probe.sum.is_finite());
    // the closed-form sample sums are what the sampled RMS uses
    assert_eq!(probe.sampled > 0, rms == RmsMethod::Sampled);
    assert_eq!(
        after - before,
        0,
        "{} allocations in 200 steady-state cycles ({:?}, Omega {omega})",
        after - before,
        model.teeth
    );
}

#[test]
fn steady_state_propagation_does_not_allocate() {
    for rms in [RmsMethod::Exact, RmsMethod::Sampled] {
        check::<PLAIN>(GearTrainParams::load("ratio1").unwrap(), 0.8, rms);
        check::<PLAIN>(GearTrainParams::load("ratio2").unwrap(), 0.8, rms);
        let mut te = GearTrainParams::load("ratio1").unwrap();
        te.te_amplitude_mm = [0.005, 0.003].into();
        check::<WITH_TE>(te, 0.8, rms);
    }
}

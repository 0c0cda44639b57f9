//! Hann-windowed one-sided amplitude spectrum, frequency axis in stage-I mesh orders.

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use serde::Serialize;

use crate::stage::PerStage;

/// One-sided amplitude spectrum. `amplitude[k]` is the amplitude of a sinusoid at `order[k]`
/// (stage-I mesh orders): `A_k = 2 |X_k| / sum(w)` (`|X_0| / sum(w)` at DC), with the Hann
/// window `w_n = 0.5 (1 - cos(2 pi n / N))` (periodic form) so a sinusoid on a bin reads its amplitude.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Spectrum {
    pub order: Vec<f64>,
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Largest amplitude above DC and its order.
    pub fn peak(&self) -> Option<(f64, f64)> {
        self.order
            .iter()
            .zip(&self.amplitude)
            .skip(1)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(o, a)| (*o, *a))
    }
}

/// A reusable FFT plan and window for one signal length (plan once, reuse per frame).
pub struct SpectrumAnalyzer {
    len: usize,
    fft: Arc<dyn Fft<f64>>,
    window: Vec<f64>,
    window_sum: f64,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl SpectrumAnalyzer {
    pub fn new(len: usize) -> Self {
        let mut planner = FftPlanner::new();
        let fft = planner.plan_fft_forward(len.max(1));
        let window: Vec<f64> = (0..len)
            .map(|n| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * n as f64 / len as f64).cos()))
            .collect();
        let window_sum = window.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        let scratch = vec![Complex::default(); fft.get_inplace_scratch_len()];
        SpectrumAnalyzer {
            len,
            fft,
            window,
            window_sum,
            buffer: vec![Complex::default(); len],
            scratch,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Spectrum of `signal` (length `len`, mean removed first) sampled at `samples_per_cycle`
    /// per stage-I mesh cycle.
    pub fn analyze(&mut self, signal: &[f64], samples_per_cycle: f64) -> Spectrum {
        assert_eq!(signal.len(), self.len, "signal length must match the plan");
        if self.len < 2 {
            return Spectrum::default();
        }
        let mean = signal.iter().sum::<f64>() / self.len as f64;
        for ((b, x), w) in self.buffer.iter_mut().zip(signal).zip(&self.window) {
            *b = Complex::new((x - mean) * w, 0.0);
        }
        self.fft
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        let bins = self.len / 2 + 1;
        let record_cycles = self.len as f64 / samples_per_cycle;
        let order = (0..bins).map(|k| k as f64 / record_cycles).collect();
        let amplitude = (0..bins)
            .map(|k| {
                let scale = if k == 0 || (self.len.is_multiple_of(2) && k == self.len / 2) {
                    1.0
                } else {
                    2.0
                };
                scale * self.buffer[k].norm() / self.window_sum
            })
            .collect();
        Spectrum { order, amplitude }
    }
}

/// Orders of the first `count` mesh harmonics of each stage, `h r_j` for the stages' mesh
/// frequencies relative to stage I's `r_j` ([`crate::Model::mesh_frequency_ratios`]: stage I at
/// `h`, stage II at `h z3/z2`).
pub fn mesh_harmonics(ratios: &PerStage<f64>, count: u32) -> PerStage<Vec<f64>> {
    ratios.map(|&r| (1..=count).map(|h| h as f64 * r).collect())
}

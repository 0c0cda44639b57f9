//! The recorder: samples the steady-state window uniformly and accumulates what is measured.

use serde::Serialize;

use crate::model::{Contact, Model};
use crate::solve::round;
use crate::solve::{
    Half, Observer, OperatingPoint, Sample, Segment, SimState, SolveSettings, StateVector,
};
use crate::stage::{PerStage, Stage};

crate::spelling::spelled! {
    /// Impact regime of one stage over the record (docs/model.md section 6.4).
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    #[strum(serialize_all = "kebab-case")]
    pub enum Impact for "impact" {
        /// Always in drive-side contact.
        None,
        /// Contact lost (`|x - e| <= b` reached), never back-side.
        SingleSided,
        /// Back-side contact (`x - e < -b`) reached.
        DoubleSided,
    }
}

impl Impact {
    /// Human wording: "no impact", "single-sided impact", "double-sided impact".
    pub fn describe(self) -> &'static str {
        match self {
            Impact::None => "no impact",
            Impact::SingleSided => "single-sided impact",
            Impact::DoubleSided => "double-sided impact",
        }
    }
}

/// The sampled steady-state window.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TimeSeries {
    pub samples_per_cycle: u32,
    pub samples: Vec<Sample>,
}

impl TimeSeries {
    /// The mesh velocity of `stage` at every sample.
    pub fn mesh_velocity(&self, stage: Stage) -> Vec<f64> {
        self.samples
            .iter()
            .map(|s| s.mesh_velocity(stage))
            .collect()
    }

    /// The mesh displacement of `stage` at every sample.
    pub fn mesh_displacement(&self, stage: Stage) -> Vec<f64> {
        self.samples
            .iter()
            .map(|s| s.mesh_displacement(stage))
            .collect()
    }

    /// The CSV header of [`TimeSeries::write_csv`]: `tau_nd`, each coordinate and its velocity
    /// (`u1_nd,u1_dot_nd,u2_nd,...`: `_nd` dimensionless as in docs/model.md section 4.6),
    /// each stage's stiffness relative to its mean (`k1_rel,...`).
    pub fn csv_header(stages: usize) -> String {
        let mut columns = vec!["tau_nd".to_string()];
        for k in 1..=2 * stages - 1 {
            columns.push(format!("u{k}_nd"));
            columns.push(format!("u{k}_dot_nd"));
        }
        columns.extend((1..=stages).map(|j| format!("k{j}_rel")));
        columns.join(",")
    }

    /// The series as CSV (header and one row per sample), numbers in shortest round-trip form.
    pub fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let stages = self.samples.first().map_or(2, |s| s.kappa.len());
        writeln!(w, "{}", Self::csv_header(stages))?;
        for s in &self.samples {
            write!(w, "{}", s.tau)?;
            for k in 0..s.y.dof() {
                write!(w, ",{},{}", s.y.displacement(k), s.y.velocity(k))?;
            }
            for kappa in &s.kappa {
                write!(w, ",{kappa}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    }
}

/// Running sums for an RMS about the mean.
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    n: f64,
    sum: f64,
    sumsq: f64,
}

impl Moments {
    /// Add `n` samples by their sums.
    fn add_sums(&mut self, n: u64, sum: f64, sumsq: f64) {
        self.n += n as f64;
        self.sum += sum;
        self.sumsq += sumsq;
    }
    /// Add a continuous stretch: its length, `int x` and `int x^2` over it.
    fn add_integral(&mut self, len: f64, sum: f64, sumsq: f64) {
        self.n += len;
        self.sum += sum;
        self.sumsq += sumsq;
    }
    fn rms(self) -> f64 {
        if self.n == 0.0 {
            return 0.0;
        }
        let mean = self.sum / self.n;
        (self.sumsq / self.n - mean * mean).max(0.0).sqrt()
    }
}

/// Relative difference of the two halves' RMS above which the response is not periodic.
pub const PERIODICITY_TOLERANCE: f64 = 1e-3;

/// Everything measured on one steady-state window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyState {
    pub omega: f64,
    /// The phase asked for and its canonical value in `[0, g/z2)`.
    pub phase: f64,
    pub phase_canonical: f64,
    /// RMS about the mean of each stage's mesh velocity (`u1'`, `u3'`, ...) over the record.
    pub rms: PerStage<f64>,
    /// RMS of the first and last halves (whole system periods each): `[half][stage]`.
    pub rms_halves: [PerStage<f64>; 2],
    /// Largest relative difference between the halves.
    pub halves_difference: f64,
    /// True when the halves agree within `PERIODICITY_TOLERANCE`.
    pub periodic: bool,
    pub impact: PerStage<Impact>,
    /// Transient and record lengths in stage-I cycles; system period.
    pub transient_cycles: u64,
    pub record_cycles: u64,
    pub system_period_cycles: u32,
    /// State at the start of each system period of the record (Poincare section).
    pub poincare: Vec<StateVector>,
    pub final_state: StateVector,
    #[serde(skip)]
    pub series: Option<TimeSeries>,
}

/// Samples the record window uniformly (`samples_per_cycle` from the window start) with the
/// engine's dense output, and tracks the contact regions visited. With `RmsMethod::Exact` and
/// an engine that integrates its segments, the RMS comes from the exact integrals and the
/// dense output is only evaluated where needed (Poincare section, kept series).
pub struct Recorder {
    start: f64,
    exact_rms: bool,
    spc: u32,
    /// `1 / spc`: a sample's time is a product, not a division (latency).
    cycles_per_sample: f64,
    total: u64,
    per_period: u64,
    periods: u64,
    next: u64,
    /// The period of sample `next` and its first sample, kept as `next` moves on (no integer
    /// division per segment).
    period_index: u64,
    period_first: u64,
    dtau_dc: f64,
    /// Each stage's mesh-velocity moments over the first and last half, and over the record.
    halves: [PerStage<Moments>; 2],
    all: PerStage<Moments>,
    /// The contact regions each stage visited.
    visited: PerStage<[bool; 3]>,
    /// Each stage's mesh velocity in the state.
    velocity: PerStage<usize>,
    poincare: Vec<StateVector>,
    series: Option<TimeSeries>,
    omega: f64,
    phase: f64,
    phase_canonical: f64,
    period: u32,
}

impl Recorder {
    /// A recorder of `record` cycles from `start`, system period `period` cycles.
    pub fn new(
        model: &Model,
        op: OperatingPoint,
        start: f64,
        record: u64,
        period: u32,
        settings: &SolveSettings,
    ) -> Self {
        let spc = settings.samples_per_cycle;
        let total = record * spc as u64;
        let stages = model.stages();
        Recorder {
            start,
            exact_rms: settings.rms == crate::solve::RmsMethod::Exact,
            spc,
            cycles_per_sample: 1.0 / spc as f64,
            total,
            per_period: period as u64 * spc as u64,
            periods: record / period.max(1) as u64,
            next: 0,
            period_index: 0,
            period_first: 0,
            dtau_dc: 2.0 * std::f64::consts::PI / op.omega,
            halves: [(); 2].map(|_| PerStage::splat(stages, Moments::default())),
            all: PerStage::splat(stages, Moments::default()),
            visited: PerStage::splat(stages, [false; 3]),
            velocity: PerStage::from_fn(stages, |s| model.dof() + s.mesh_coordinate() - 1),
            poincare: Vec::new(),
            series: settings.keep_series.then(|| TimeSeries {
                samples_per_cycle: spc,
                samples: Vec::with_capacity(total as usize),
            }),
            omega: op.omega,
            phase: op.phase(),
            phase_canonical: model.phasing.canonical(op.phase()),
            period,
        }
    }

    fn sample_time(&self, k: u64) -> f64 {
        // through i64: the one-instruction conversion (u64 -> f64 is a branchy sequence on
        // baseline x86-64), exact for any sample index (< 2^53)
        self.start + k as i64 as f64 * self.cycles_per_sample
    }

    /// The first sample index in `k..=stop` whose time is not before `end` (or `stop`).
    fn samples_before(&self, end: f64, k: u64, stop: u64) -> u64 {
        let guess = round::ceil((end - self.start) * self.spc as f64);
        let mut i = (guess.max(k as f64) as u64).min(stop);
        while i > k && self.sample_time(i - 1) >= end {
            i -= 1;
        }
        while i < stop && self.sample_time(i) < end {
            i += 1;
        }
        i
    }

    /// Which half of the record a period belongs to (the middle one of an odd count: neither).
    fn half_of(&self, period_index: u64) -> Half {
        let half = self.periods / 2;
        if period_index < half {
            Half::First
        } else if period_index >= self.periods - half {
            Half::Last
        } else {
            Half::Middle
        }
    }

    /// Add `n` samples of `half` by their sums `[sum v, sum v^2]` per stage (by position).
    fn add_sums(&mut self, half: Half, n: u64, sums: impl IntoIterator<Item = [f64; 2]>) {
        for (j, [s, ss]) in sums.into_iter().enumerate() {
            self.all[j].add_sums(n, s, ss);
            if let Some(h) = slot(half) {
                self.halves[h][j].add_sums(n, s, ss);
            }
        }
    }

    /// Add the mesh velocities of the state `y` as one sample of `half`.
    fn add_sample(&mut self, half: Half, y: &StateVector) {
        let h = slot(half);
        for (j, (all, &row)) in self.all.iter_mut().zip(self.velocity.iter()).enumerate() {
            let v = y[row];
            all.add_sums(1, v, v * v);
            if let Some(h) = h {
                self.halves[h][j].add_sums(1, v, v * v);
            }
        }
    }

    /// Close the record: RMS, halves test, impact regime.
    pub fn finish(self, last: SimState, transient: u64) -> SteadyState {
        let rms = self.all.map(|m| m.rms());
        let h = self.halves.each_ref().map(|half| half.map(|m| m.rms()));
        let diff = h[0]
            .zip_with(&h[1], |a, b| (a - b).abs() / a.max(*b).max(1e-12))
            .iter()
            .copied()
            .fold(0.0, f64::max);
        let impact = self.visited.map(|v| {
            if v[Contact::Back.index()] {
                Impact::DoubleSided
            } else if v[Contact::Separated.index()] {
                Impact::SingleSided
            } else {
                Impact::None
            }
        });
        SteadyState {
            omega: self.omega,
            phase: self.phase,
            phase_canonical: self.phase_canonical,
            rms,
            rms_halves: h,
            halves_difference: diff,
            periodic: diff <= PERIODICITY_TOLERANCE,
            impact,
            transient_cycles: transient,
            record_cycles: self.total / self.spc as u64,
            system_period_cycles: self.period,
            poincare: self.poincare,
            final_state: last.y,
            series: self.series,
        }
    }
}

/// The index of `half` in `Recorder::halves` (the middle period has none).
fn slot(half: Half) -> Option<usize> {
    match half {
        Half::First => Some(0),
        Half::Last => Some(1),
        Half::Middle => None,
    }
}

impl Observer for Recorder {
    fn sample_sums(&mut self, half: Half, samples: u64, sums: &[[f64; 2]]) {
        self.add_sums(half, samples, sums.iter().copied());
    }

    fn segment(&mut self, seg: &dyn Segment) {
        let contact = seg.contact();
        for (j, c) in contact.iter().enumerate() {
            self.visited[j][c.index()] = true;
        }
        let end = seg.end();
        let integrals = if self.exact_rms {
            seg.integrals()
        } else {
            None
        };
        if let Some(ints) = integrals {
            // segments never straddle a period boundary (the schedule restarts there)
            let mid = 0.5 * (seg.start() + end) - self.start;
            let period_index = (mid / self.period.max(1) as f64).floor().max(0.0) as u64;
            if period_index < self.periods {
                let half = slot(self.half_of(period_index));
                for j in 0..self.all.len() {
                    let (len, s, ss) = (ints.duration, ints.sum[j], ints.sumsq[j]);
                    self.all[j].add_integral(len, s, ss);
                    if let Some(h) = half {
                        self.halves[h][j].add_integral(len, s, ss);
                    }
                }
            }
        }
        let keep = self.series.is_some();
        while self.next < self.total {
            let k = self.next;
            let c = self.sample_time(k);
            if c >= end {
                break;
            }
            while k >= self.period_first + self.per_period {
                self.period_first += self.per_period;
                self.period_index += 1;
            }
            let period_index = self.period_index;
            let period_end = (self.period_first + self.per_period).min(self.total);
            let period_start = k == self.period_first;
            if integrals.is_some() && !keep {
                // only the Poincare samples are needed: skip to the next period start
                if period_start {
                    self.poincare.push(seg.state_at(c));
                }
                self.next = period_end;
                continue;
            }
            // this period's samples inside the segment, k..stop; their RMS sums from the engine
            // in closed form when it has them (handed to `sample_sums`), so the RMS does not
            // depend on what else is kept
            let stop = self.samples_before(end, k, period_end);
            let half = self.half_of(period_index);
            let summed = integrals.is_none() && seg.request_sample_sums(c, stop - k, half);
            let per_sample = integrals.is_none() && !summed;
            if !keep && !per_sample {
                if period_start {
                    self.poincare.push(seg.state_at(c));
                }
                self.next = stop;
                continue;
            }
            for i in k..stop {
                let ci = self.sample_time(i);
                let y = seg.state_at(ci);
                if i == self.period_first {
                    self.poincare.push(y);
                }
                if per_sample {
                    self.add_sample(half, &y);
                }
                if let Some(s) = self.series.as_mut() {
                    s.samples.push(Sample {
                        cycles: ci,
                        tau: ci * self.dtau_dc,
                        y,
                        kappa: seg.kappa(),
                    });
                }
            }
            self.next = stop;
        }
    }
}

//! The live simulation worker: streams the time response of the current operating point and
//! measures its steady state with the library's own recorder and spectrum analyser.
//!
//! A job starts from the static equilibrium (as `steady_state` does). The transient and the
//! first record window (`SolveSettings::window`, whole system periods) run at full speed in
//! chunks of whole mesh cycles, so the first measurement is the one the marching
//! `steady_state` returns for the same settings. After that the response is played back at
//! [`PLAYBACK_RATE`] cycles per second, re-measured each record window (the spectrum), and a
//! paused worker blocks on its command channel (no CPU). The status bar's verdict is not this
//! worker's: it is the library's steady state ([`super::point`]).

use std::collections::VecDeque;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, RecvTimeoutError, Sender, TryRecvError, TrySendError};

use super::{Cancel, Report, spawn_named, spawn_worker};
use crate::error::Error;
use crate::measure::{Recorder, Spectrum, SpectrumAnalyzer, SteadyState, TimeSeries};
use crate::solve::{Half, Observer, Segment, Simulation};
use crate::tui::stage::{self, STAGES};
use crate::tui::text::error_text;
use crate::{Model, OperatingPoint, SolveSettings};

/// Samples per stage-I cycle kept for the time-response view.
pub const LIVE_SAMPLES_PER_CYCLE: u32 = 64;
/// Cycles of history kept for the time-response view (the view shows up to this many).
pub const HISTORY_CYCLES: u32 = 64;
/// Stage-I mesh cycles per second once the steady state is reached.
pub const PLAYBACK_RATE: f64 = 10.0;
/// Minimum time between frames (about 30 per second).
pub const FRAME_INTERVAL: Duration = Duration::from_millis(33);
/// Whole cycles advanced per step while running at full speed.
const CHUNK_CYCLES: f64 = 4.0;

/// What the UI asks of the simulation worker.
#[derive(Debug, Clone)]
pub enum SimCommand {
    /// Simulate this operating point from the static equilibrium (replaces any running job).
    Start(Box<SimJob>),
    /// Stop the running job (its inputs changed and the next job waits for a model).
    Stop,
    Pause,
    Resume,
    Quit,
}

/// One live simulation.
#[derive(Debug, Clone)]
pub struct SimJob {
    pub generation: u64,
    pub model: Arc<Model>,
    pub op: OperatingPoint,
    pub settings: SolveSettings,
}

/// One sample of the streamed response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveSample {
    /// Stage-I mesh cycles since the start.
    pub cycles: f64,
    /// Mesh displacement `u_{2j+1}` and velocity `u_{2j+1}'` of each stage `j`.
    pub displacement: [f64; STAGES],
    pub velocity: [f64; STAGES],
}

/// The steady state measured over one record window.
#[derive(Debug, Clone)]
pub struct Measured {
    pub state: SteadyState,
    /// Spectrum of each stage's mesh velocity, in stage order.
    pub spectrum: Vec<Spectrum>,
    /// The sampled record (for export).
    pub series: TimeSeries,
    /// Start of the window [stage-I cycles].
    pub window_start: u64,
}

/// A frame streamed to the UI.
#[derive(Debug, Clone)]
pub struct LiveFrame {
    pub generation: u64,
    /// Stage-I cycles simulated so far.
    pub cycles: f64,
    pub transient: u64,
    pub record: u64,
    /// The last [`HISTORY_CYCLES`] cycles at [`LIVE_SAMPLES_PER_CYCLE`].
    pub history: Arc<Vec<LiveSample>>,
    /// The latest complete measurement, if the first record window has finished.
    pub measured: Option<Arc<Measured>>,
    /// Engine speed: simulated stage-I cycles per second of computing.
    pub cycles_per_second: f64,
    /// Running at full speed (transient or first record) rather than playing back.
    pub computing: bool,
    pub error: Option<String>,
}

impl LiveFrame {
    /// No live run: the library refused it with `error` (the time pane says so).
    pub fn refused(generation: u64, error: String) -> Self {
        LiveFrame {
            generation,
            cycles: 0.0,
            transient: 0,
            record: 0,
            history: Arc::new(Vec::new()),
            measured: None,
            cycles_per_second: 0.0,
            computing: false,
            error: Some(error),
        }
    }
}

/// Start the worker thread (and the relay that interrupts it, see [`relay`]); the handle is
/// the worker's.
pub fn spawn(cmds: Receiver<SimCommand>, frames: Sender<Report>) -> JoinHandle<()> {
    let (tx, rx) = crossbeam_channel::unbounded();
    spawn_named("sim-relay", move || relay(cmds, tx));
    spawn_worker("simulation", frames.clone(), move || worker(rx, frames))
}

/// A command as the worker gets it: a job comes with its own cancellation token.
enum Command {
    Start(Box<SimJob>, Cancel),
    Pause,
    Resume,
    Quit,
}

/// Hand the UI's commands on to the worker, cancelling the job in progress when a new one
/// starts, on quit and when the UI has gone: the worker may be deep in one chunk (at a small
/// Omega a mesh cycle takes minutes) and sees a command only between chunks, while the engine
/// looks at the job's token every few thousand substeps (`solve::cancel`). Pause and resume
/// wait for the chunk's end (a chunk cut short cannot be continued).
fn relay(cmds: Receiver<SimCommand>, to: Sender<Command>) {
    let mut current = Cancel::new();
    for cmd in cmds.iter() {
        let cmd = match cmd {
            SimCommand::Start(job) => {
                current.cancel();
                current = Cancel::new();
                Command::Start(job, current.clone())
            }
            SimCommand::Stop => {
                current.cancel();
                current = Cancel::new();
                continue;
            }
            SimCommand::Pause => Command::Pause,
            SimCommand::Resume => Command::Resume,
            SimCommand::Quit => {
                current.cancel();
                let _ = to.send(Command::Quit);
                return;
            }
        };
        if to.send(cmd).is_err() {
            break;
        }
    }
    current.cancel();
}

/// What the commands received mean for the job in progress.
enum Next {
    /// Start this job (it replaces the one in progress).
    Job(Box<SimJob>, Cancel),
    /// Go on with the job in progress (or keep waiting for one).
    Continue,
    Quit,
}

fn worker(cmds: Receiver<Command>, frames: Sender<Report>) {
    let mut paused = false;
    let mut next = Next::Continue;
    loop {
        next = match next {
            Next::Job(job, cancel) => run(&job, &cancel, &cmds, &frames, &mut paused),
            Next::Continue => receive(&cmds, None, &mut paused),
            Next::Quit => return,
        };
    }
}

/// Wait up to `wait` (`None`: until one arrives) for a command, take every command queued
/// behind it, and say what they mean for the job in progress: only the newest start counts
/// (the older ones are stale work), pause and resume set `paused`, and a quit or a closed
/// channel (the UI has gone) ends the worker.
fn receive(cmds: &Receiver<Command>, wait: Option<Duration>, paused: &mut bool) -> Next {
    let first = match wait {
        None => cmds.recv().ok(),
        Some(d) if d.is_zero() => match cmds.try_recv() {
            Err(TryRecvError::Empty) => return Next::Continue,
            got => got.ok(),
        },
        Some(d) => match cmds.recv_timeout(d) {
            Err(RecvTimeoutError::Timeout) => return Next::Continue,
            got => got.ok(),
        },
    };
    let Some(mut cmd) = first else {
        return Next::Quit;
    };
    let mut next = Next::Continue;
    loop {
        match cmd {
            Command::Start(job, cancel) => next = Next::Job(job, cancel),
            Command::Pause => *paused = true,
            Command::Resume => *paused = false,
            Command::Quit => return Next::Quit,
        }
        cmd = match cmds.try_recv() {
            Ok(cmd) => cmd,
            Err(TryRecvError::Empty) => return next,
            Err(TryRecvError::Disconnected) => return Next::Quit,
        };
    }
}

/// Keeps the last [`HISTORY_CYCLES`] cycles, sampled uniformly through the segments' dense output.
struct LiveSampler {
    next: u64,
    history: VecDeque<LiveSample>,
}

impl LiveSampler {
    fn new() -> Self {
        LiveSampler {
            next: 0,
            history: VecDeque::with_capacity(
                (HISTORY_CYCLES * LIVE_SAMPLES_PER_CYCLE) as usize + 1,
            ),
        }
    }
}

impl Observer for LiveSampler {
    fn segment(&mut self, seg: &dyn Segment) {
        let spc = LIVE_SAMPLES_PER_CYCLE as f64;
        let cap = (HISTORY_CYCLES * LIVE_SAMPLES_PER_CYCLE) as usize;
        loop {
            let c = self.next as f64 / spc;
            if c >= seg.end() {
                break;
            }
            if c >= seg.start() {
                let y = seg.state_at(c);
                if self.history.len() == cap {
                    self.history.pop_front();
                }
                let dof = y.len() / 2;
                let at = |j: usize| stage::state_index(j, dof);
                self.history.push_back(LiveSample {
                    cycles: c,
                    displacement: std::array::from_fn(|j| y[at(j).0]),
                    velocity: std::array::from_fn(|j| y[at(j).1]),
                });
            }
            self.next += 1;
        }
    }
}

/// Hands every segment, and the sample sums asked for on them, to two observers.
struct Tee<'a>(&'a mut dyn Observer, &'a mut dyn Observer);

impl Observer for Tee<'_> {
    fn segment(&mut self, seg: &dyn Segment) {
        self.0.segment(seg);
        self.1.segment(seg);
    }
    fn sample_sums(&mut self, half: Half, samples: u64, sums: &[[f64; 2]]) {
        self.0.sample_sums(half, samples, sums);
        self.1.sample_sums(half, samples, sums);
    }
}

fn run(
    job: &SimJob,
    cancel: &Cancel,
    cmds: &Receiver<Command>,
    frames: &Sender<Report>,
    paused: &mut bool,
) -> Next {
    let model: &Model = &job.model;
    let mut frame = LiveFrame {
        generation: job.generation,
        cycles: 0.0,
        transient: 0,
        record: 0,
        history: Arc::new(Vec::new()),
        measured: None,
        cycles_per_second: 0.0,
        computing: true,
        error: None,
    };
    let mut sim = match Simulation::new(model, job.op, &job.settings) {
        Ok(s) => s,
        Err(e) => return fail(frame, error_text(&e), frames),
    };
    let period = sim.period();
    let (transient, record) = job.settings.window(period);
    frame.transient = transient;
    frame.record = record;
    let mut rec_settings = job.settings.clone();
    rec_settings.keep_series = true;
    let mut sampler = LiveSampler::new();
    let mut recorder: Option<(u64, Recorder)> = None;
    let mut analyzer: Option<SpectrumAnalyzer> = None;
    let (mut busy, mut simulated) = (Duration::ZERO, 0.0);
    let mut last_frame: Option<Instant> = None;
    loop {
        let computing = frame.measured.is_none();
        // paused: block until a command comes; computing: only look; playing back: wait one
        // frame interval, then advance
        let wait = match (*paused, computing) {
            (true, _) => None,
            (false, true) => Some(Duration::ZERO),
            (false, false) => Some(FRAME_INTERVAL),
        };
        match receive(cmds, wait, paused) {
            Next::Continue if *paused => continue,
            Next::Continue => {}
            next => return next,
        }
        let c = sim.state.c;
        let target = if computing {
            // whole cycles, stopping on the record boundaries
            let next_boundary = if c < transient as f64 {
                transient as f64
            } else {
                (transient + record) as f64
            };
            (c.floor() + CHUNK_CYCLES).min(next_boundary)
        } else {
            c + PLAYBACK_RATE * FRAME_INTERVAL.as_secs_f64()
        };
        // a record window runs from every boundary transient + k record
        if recorder.is_none() && c >= transient as f64 {
            let k = (c as u64 - transient) / record;
            let start = transient + k * record;
            if (start as f64 - c).abs() < 1e-9 {
                recorder = Some((
                    start,
                    Recorder::new(model, job.op, start as f64, record, period, &rec_settings),
                ));
            }
        }
        let target = match &recorder {
            Some((start, _)) => target.min((start + record) as f64),
            None if c < transient as f64 => target,
            // between windows (only in playback): stop on the next boundary
            None => {
                let k = (c as u64 - transient) / record + 1;
                target.min((transient + k * record) as f64)
            }
        };
        let t0 = Instant::now();
        let result = cancel.watch(|| match recorder.as_mut() {
            Some((_, rec)) => sim.advance_to(target, Some(&mut Tee(&mut sampler, rec))),
            None => sim.advance_to(target, Some(&mut sampler)),
        });
        busy += t0.elapsed();
        simulated += target - c;
        if let Err(Error::Cancelled) = result {
            // a newer job or a quit cancelled this one, and the relay sends it right after
            return receive(cmds, None, paused);
        }
        if let Err(e) = result {
            frame.cycles = sim.state.c;
            frame.history = Arc::new(sampler.history.iter().copied().collect());
            return fail(frame, error_text(&e), frames);
        }
        if let Some((start, _)) = &recorder
            && sim.state.c >= (start + record) as f64 - 1e-9
        {
            let (start, rec) = recorder.take().expect("recorder present");
            let mut state = rec.finish(sim.state, start);
            let series = state.series.take().unwrap_or_default();
            let spectrum = spectra(&series, &mut analyzer);
            frame.measured = Some(Arc::new(Measured {
                state,
                spectrum,
                series,
                window_start: start,
            }));
        }
        frame.cycles = sim.state.c;
        frame.computing = frame.measured.is_none();
        frame.cycles_per_second = if busy.is_zero() {
            0.0
        } else {
            simulated / busy.as_secs_f64()
        };
        let due = last_frame.is_none_or(|t| t.elapsed() >= FRAME_INTERVAL);
        if due || !computing || frame.computing != computing {
            frame.history = Arc::new(sampler.history.iter().copied().collect());
            match frames.try_send(Report::Frame(frame.clone())) {
                // a full channel means the UI is behind: drop this frame, a newer one follows
                Ok(()) | Err(TrySendError::Full(_)) => {}
                Err(TrySendError::Disconnected(_)) => return Next::Quit,
            }
            last_frame = Some(Instant::now());
        }
    }
}

/// Spectra of each stage's mesh velocity over the record; the plan is made once per record
/// length.
fn spectra(series: &TimeSeries, analyzer: &mut Option<SpectrumAnalyzer>) -> Vec<Spectrum> {
    let len = series.samples.len();
    if analyzer.as_ref().is_none_or(|a| a.len() != len) {
        *analyzer = Some(SpectrumAnalyzer::new(len));
    }
    let a = analyzer.as_mut().expect("analyzer planned");
    let spc = series.samples_per_cycle as f64;
    (0..STAGES)
        .map(|j| a.analyze(&series.mesh_velocity(crate::stage::Stage::at(j)), spc))
        .collect()
}

/// Report an error (e.g. the simulation diverged); the worker then waits for the next job.
fn fail(mut frame: LiveFrame, message: String, frames: &Sender<Report>) -> Next {
    frame.error = Some(message);
    frame.computing = false;
    let _ = frames.send_timeout(Report::Frame(frame), Duration::from_millis(200));
    Next::Continue
}

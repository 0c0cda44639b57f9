//! The workers as the UI thread drives them: [`Workers::dispatch`] turns an update's
//! [`Effects`] into jobs built from the state, posts them (never blocking) and cancels every
//! running job whose inputs have changed since it started.

use std::thread::JoinHandle;
use std::time::{Duration, SystemTime};

use crossbeam_channel::{Sender, bounded};

use super::export::ExportJob;
use super::snapshot::SnapshotJob;
use super::state::State;
use super::update::Effects;
use super::worker::branch::{self, BranchJob};
use super::worker::design::{self, DesignJob};
use super::worker::export;
use super::worker::map::{self, MapJob};
use super::worker::model::{self, ModelJob};
use super::worker::point::{self, PointJob};
use super::worker::sim::{self, SimCommand};
use super::worker::snapshot;
use super::worker::stiffness::{self, StiffnessKey};
use super::worker::sweep::{self, SweepJob};
use super::worker::torus::{self, TorusJob};
use super::worker::{Cancel, Latest, Report, SweepBusy, join_within};

/// Longest wait for the simulation worker on quit: it stops within a few thousand substeps
/// of its job's cancellation (`solve::cancel`); past this the process ends without it.
const QUIT_WAIT: Duration = Duration::from_millis(500);

/// A job that can be cancelled, and the generation it was made for.
#[derive(Default)]
struct Running {
    generation: Option<u64>,
    cancel: Cancel,
}

impl Running {
    /// Cancel the job unless it is of `generation`.
    fn keep_only(&mut self, generation: u64) {
        if self.generation.is_some_and(|g| g != generation) {
            self.cancel.cancel();
            self.generation = None;
        }
    }

    /// A new job of `generation`: the old one is cancelled; returns the new job's flag.
    fn replace(&mut self, generation: u64) -> Cancel {
        self.cancel.cancel();
        self.cancel = Cancel::new();
        self.generation = Some(generation);
        self.cancel.clone()
    }
}

/// Every worker's mailbox, and the jobs running.
pub struct Workers {
    models: Latest<ModelJob>,
    sim: Sender<SimCommand>,
    sim_thread: Option<JoinHandle<()>>,
    sim_generation: Option<u64>,
    points: Latest<PointJob>,
    sweeps: Latest<SweepJob>,
    tori: Latest<TorusJob>,
    maps: Latest<MapJob>,
    branches: Latest<BranchJob>,
    stiffness: Latest<StiffnessKey>,
    exports: Latest<ExportJob>,
    snapshots: Latest<SnapshotJob>,
    designs: Latest<DesignJob>,
    point: Running,
    sweep: Running,
    torus: Running,
    map: Running,
    branch: Running,
}

impl Workers {
    /// Start every worker; all answer on `reports`.
    pub fn spawn(reports: Sender<Report>) -> Self {
        let (sim_tx, sim_rx) = bounded::<SimCommand>(16);
        let sim_thread = sim::spawn(sim_rx, reports.clone());
        let w = Workers {
            models: Latest::default(),
            sim: sim_tx,
            sim_thread: Some(sim_thread),
            sim_generation: None,
            points: Latest::default(),
            sweeps: Latest::default(),
            tori: Latest::default(),
            maps: Latest::default(),
            branches: Latest::default(),
            stiffness: Latest::default(),
            exports: Latest::default(),
            snapshots: Latest::default(),
            designs: Latest::default(),
            point: Running::default(),
            sweep: Running::default(),
            torus: Running::default(),
            map: Running::default(),
            branch: Running::default(),
        };
        let busy = SweepBusy::default();
        model::spawn(&w.models, reports.clone());
        point::spawn(&w.points, reports.clone());
        sweep::spawn(&w.sweeps, reports.clone(), busy.clone());
        map::spawn(&w.maps, reports.clone(), busy);
        torus::spawn(&w.tori, reports.clone());
        branch::spawn(&w.branches, reports.clone());
        stiffness::spawn(&w.stiffness, reports.clone());
        design::spawn(&w.designs, reports.clone());
        snapshot::spawn(&w.snapshots, reports.clone());
        export::spawn(&w.exports, reports);
        w
    }

    /// Cancel what the state no longer wants, then post the jobs `fx` asks for.
    pub fn dispatch(&mut self, s: &State, fx: Effects) {
        let g = s.results.generation;
        self.point.keep_only(g.point);
        self.sweep.keep_only(g.sweep);
        self.torus.keep_only(g.torus);
        self.map.keep_only(g.map);
        self.branch.keep_only(g.branch);
        if let Some(paused) = fx.pause {
            let _ = self.sim.send(if paused {
                SimCommand::Pause
            } else {
                SimCommand::Resume
            });
        }
        if fx.model
            && let Some(job) = s.model_job()
        {
            self.models.post(job);
        }
        if fx.sim {
            self.sim_generation = Some(g.sim);
            let _ = self.sim.send(SimCommand::Start(Box::new(s.sim_job())));
        } else if self.sim_generation.is_some_and(|running| running != g.sim) {
            self.sim_generation = None;
            let _ = self.sim.send(SimCommand::Stop);
        }
        if fx.point {
            let cancel = self.point.replace(g.point);
            self.points.post(s.point_job(cancel));
        }
        if fx.sweep {
            let cancel = self.sweep.replace(g.sweep);
            self.sweeps.post(s.sweep_job(cancel));
        }
        if fx.torus {
            let cancel = self.torus.replace(g.torus);
            self.tori.post(s.torus_job(cancel));
        }
        if fx.map {
            let cancel = self.map.replace(g.map);
            self.maps.post(s.map_job(cancel));
        }
        if fx.branch {
            let cancel = self.branch.replace(g.branch);
            self.branches.post(s.branch_job(cancel));
        }
        if fx.stiffness
            && let Some(key) = s.results.stiffness_asked.clone()
        {
            self.stiffness.post(key);
        }
        if fx.design
            && let Some(job) = s.design_job()
        {
            self.designs.post(job);
        }
        if fx.export {
            self.exports.post(s.export_job(SystemTime::now()));
        }
    }

    /// Write `job` (the screen the runtime last drew, for an update whose effects ask for a
    /// snapshot) on the snapshot worker.
    pub fn snapshot(&self, job: SnapshotJob) {
        self.snapshots.post(job);
    }

    /// Stop every job and the simulation worker (waiting for it a moment).
    pub fn stop(mut self) {
        for r in [
            &self.point,
            &self.sweep,
            &self.torus,
            &self.map,
            &self.branch,
        ] {
            r.cancel.cancel();
        }
        let _ = self.sim.send(SimCommand::Quit);
        if let Some(t) = self.sim_thread.take() {
            join_within(t, QUIT_WAIT);
        }
    }
}

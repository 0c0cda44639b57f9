//! The dashboard's state in three parts that change for different reasons: the [`Study`] (the
//! gear set and operating point explored), the [`Results`] the workers sent for it, and the
//! [`View`] (what is shown and how). [`update`](super::update::update) changes it;
//! [`draw`](super::ui::draw) only reads it; the workers' jobs are built from it here.

use std::path::PathBuf;
use std::time::SystemTime;

use super::design::DesignView;
use super::export::ExportJob;
use super::fields::{self, Field};
use super::keymap::Mode;
use super::pin::Pinned;
use super::results::{MapView, Results, SWEEP_PASSES, SWEEP_TOLERANCE};
use super::study::Study;
use super::view::View;
use super::worker::Cancel;
use super::worker::branch::BranchJob;
use super::worker::design::DesignJob;
use super::worker::map::MapJob;
use super::worker::model::{Built, ModelJob};
use super::worker::point::PointJob;
use super::worker::sim::SimJob;
use super::worker::stiffness::StiffnessKey;
use super::worker::sweep::SweepJob;
use super::worker::torus::{self, TorusJob};
use crate::{OperatingPoint, SolveSettings};

#[derive(Debug, Clone)]
pub struct State {
    pub study: Study,
    pub results: Results,
    pub view: View,
    /// Where `e` writes its files.
    pub export_dir: PathBuf,
    /// The design view (`d`) and the search it lists.
    pub design: DesignView,
    /// The operating point pinned as A (`a`), compared with the current one, B.
    pub pinned: Option<Pinned>,
}

impl State {
    /// The dashboard on a built model at `op`: refused (with the library's message) where the
    /// command line would refuse to run it.
    pub fn new(built: Built, op: OperatingPoint, settings: SolveSettings) -> crate::Result<Self> {
        settings.validate()?;
        built.check_point(op, &settings)?;
        let study = Study::new(built, op, settings);
        let mut results = Results {
            map: MapView::new(
                study.map_range.omegas(),
                study.map_phases(),
                study.model.phasing.phase_range(),
            ),
            ..Results::default()
        };
        results.branch.range = study.branch_range();
        results.branch.phase = study.op.phase();
        Ok(State {
            study,
            results,
            view: View::default(),
            export_dir: PathBuf::from("."),
            design: DesignView::default(),
            pinned: None,
        })
    }

    /// What keys mean now.
    pub fn mode(&self) -> Mode {
        if self.view.confirm_quit {
            Mode::Question
        } else if self.view.edit.is_some() {
            Mode::Editing
        } else if self.view.help.is_some() {
            Mode::Help
        } else if self.design.open {
            Mode::Design
        } else {
            Mode::Normal
        }
    }

    /// The rows of the Parameters pane.
    pub fn rows(&self) -> Vec<Field> {
        fields::rows(self.study.params.stages())
    }

    /// The selected row.
    pub fn field(&self) -> Field {
        let rows = self.rows();
        rows[self.view.selected.min(rows.len() - 1)]
    }

    /// The number of stages of the train shown.
    pub fn stages(&self) -> usize {
        self.study.model.teeth.len()
    }

    pub fn model_job(&self) -> Option<ModelJob> {
        let b = self.study.building.as_ref()?;
        Some(ModelJob {
            id: b.id,
            params: self.study.params.clone(),
        })
    }

    pub fn sim_job(&self) -> SimJob {
        SimJob {
            generation: self.results.generation.sim,
            model: self.study.model.clone(),
            op: self.study.op,
            settings: self.study.settings.clone(),
        }
    }

    pub fn point_job(&self, cancel: Cancel) -> PointJob {
        PointJob {
            generation: self.results.generation.point,
            model: self.study.model.clone(),
            op: self.study.op,
            settings: self.study.settings.clone(),
            cancel,
        }
    }

    pub fn sweep_job(&self, cancel: Cancel) -> SweepJob {
        SweepJob {
            generation: self.results.generation.sweep,
            model: self.study.model.clone(),
            omega: self.study.op.omega,
            settings: self.study.settings.clone(),
            tolerance: SWEEP_TOLERANCE,
            passes: SWEEP_PASSES.to_vec(),
            cancel,
        }
    }

    pub fn torus_job(&self, cancel: Cancel) -> TorusJob {
        TorusJob {
            generation: self.results.generation.torus,
            model: self.study.model.clone(),
            omega: self.study.op.omega,
            points: torus::points_for(self.stages()),
            settings: self.study.settings.clone(),
            tolerance: SWEEP_TOLERANCE,
            cancel,
        }
    }

    pub fn map_job(&self, cancel: Cancel) -> MapJob {
        MapJob {
            generation: self.results.generation.map,
            model: self.study.model.clone(),
            omegas: self.results.map.omegas.clone(),
            phases: self.results.map.phases.clone(),
            settings: self.study.settings.clone(),
            cancel,
        }
    }

    pub fn branch_job(&self, cancel: Cancel) -> BranchJob {
        BranchJob {
            generation: self.results.generation.branch,
            model: self.study.model.clone(),
            phase: self.results.branch.phase,
            range: self.results.branch.range,
            settings: self.study.settings.clone(),
            switch: true,
            cancel,
        }
    }

    /// The samples the stiffness view needs now, if it is shown (its width follows the
    /// layout of the terminal's size).
    pub fn stiffness_wanted(&self) -> Option<StiffnessKey> {
        // the library samples the mesh curves of two-stage schedules (MeshSchedule)
        if !self.view.stiffness_shown || self.study.building.is_some() || self.stages() != 2 {
            return None;
        }
        let area = super::ui::pane_area(self, super::view::Pane::Phasing)?;
        let n = super::panes::stiffness::samples_for(area)?;
        let period = self.study.period();
        Some(StiffnessKey {
            model: self.study.model.clone(),
            phase: self.study.op.phase(),
            span: (self.view.phasing_cycles as f64).min(period),
            n,
        })
    }

    /// The design search to read, if one was given.
    pub fn design_job(&self) -> Option<DesignJob> {
        Some(DesignJob {
            generation: self.design.generation,
            source: self.design.source.clone()?,
        })
    }

    pub fn export_job(&self, time: SystemTime) -> ExportJob {
        ExportJob {
            dir: self.export_dir.clone(),
            params: self.study.params.clone(),
            op: self.study.op,
            settings: self.study.settings.clone(),
            measured: self.results.live.as_ref().and_then(|l| l.measured.clone()),
            sweep: self.results.sweep.result.clone(),
            time,
        }
    }
}

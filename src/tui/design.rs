//! The design view (key `d`): the ranked tooth sets of a design search (`gearphase design ...
//! --out DIR`, read by the design worker with the library's reader) over the live panes; Enter
//! opens the selected set at its best phase in the live study (its teeth and phase; the rest of
//! the gear set and the operating point stay the study's). The transitions here are pure: a
//! load is the design worker's job, a new gear set the model worker's.

use std::path::PathBuf;

use super::state::State;
use super::study::Building;
use super::update::Effects;
use crate::OperatingPoint;
use crate::design::output::{DesignRow, Designs};

/// What the design view lists.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum DesignList {
    /// No search was given (`gearphase tui --design DIR` gives one).
    #[default]
    NoSource,
    /// The design worker is reading it.
    Loading,
    Loaded(Designs),
    /// The reader's refusal.
    Failed(String),
}

/// The design view's state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DesignView {
    /// Whether the view is shown over the panes.
    pub open: bool,
    /// The search's output directory (or its `designs.csv`).
    pub source: Option<PathBuf>,
    pub list: DesignList,
    /// The selected row of the list.
    pub selected: usize,
    /// Of the load asked for last: an older answer is dropped.
    pub generation: u64,
}

impl DesignView {
    /// The rows listed (none until loaded).
    pub fn rows(&self) -> &[DesignRow] {
        match &self.list {
            DesignList::Loaded(d) => &d.rows,
            _ => &[],
        }
    }

    /// The selected row, if any.
    pub fn selected_row(&self) -> Option<&DesignRow> {
        self.rows().get(self.selected)
    }
}

/// Ask the design worker to read `dir` (the view lists it once read).
pub fn load(s: &mut State, dir: PathBuf) -> Effects {
    let d = &mut s.design;
    d.source = Some(dir);
    d.generation += 1;
    d.list = DesignList::Loading;
    d.selected = 0;
    Effects {
        design: true,
        ..Effects::default()
    }
}

/// The design worker's answer for load `generation`.
pub fn loaded(s: &mut State, generation: u64, result: Result<Designs, String>) {
    let d = &mut s.design;
    if generation != d.generation {
        return; // an older load: a newer one was asked for
    }
    d.selected = 0;
    d.list = match result {
        Ok(designs) => DesignList::Loaded(designs),
        Err(e) => DesignList::Failed(e),
    };
}

pub fn open(s: &mut State) {
    s.design.open = true;
    s.view.message = None;
}

pub fn close(s: &mut State) {
    s.design.open = false;
}

/// Move the selection by `delta` rows, wrapping at the ends.
pub fn select(s: &mut State, delta: i32) {
    let n = s.design.rows().len() as i32;
    if n > 0 {
        s.design.selected = (s.design.selected as i32 + delta).rem_euclid(n) as usize;
    }
}

pub use crate::design::output::teeth_text;

/// Open the selected set in the live study at its best phase: its teeth into the gear set (the
/// model worker builds it; the phase is set when it arrives) or, with the same teeth, the phase
/// at once. The view closes; a failed set or a gear set the library refuses stays, with why.
pub fn open_set(s: &mut State) -> Effects {
    let Some(row) = s.design.selected_row().cloned() else {
        s.view.refuse("no design set to open: the list is empty");
        return Effects::default();
    };
    let name = teeth_text(&row.teeth);
    let Some(ranked) = row.ranked else {
        s.view
            .refuse(format!("set {name} has no best phase: {}", row.status));
        return Effects::default();
    };
    if s.study.params.teeth.len() != 2 {
        s.view.refuse(format!(
            "set {name} is a two-stage set; this gear set has {} stages: load a two-stage one (1/2/3)",
            s.study.params.teeth.len()
        ));
        return Effects::default();
    }
    let phi = ranked.best_phase_cycles;
    let note = format!(
        "set {name} (rank {}) at its best phase for the search's band, phi {} (gear 3 {} deg \
         forward); the rest of the gear set and Omega are this study's",
        row.rank.unwrap_or(0),
        crate::numfmt::num(phi),
        crate::numfmt::num(ranked.gear3_angle_deg),
    );
    let mut params = s.study.params.clone();
    params.teeth = row.teeth;
    if let Err(e) = params.validate() {
        s.view
            .refuse(format!("set {name}: {}", super::text::error_text(&e)));
        return Effects::default();
    }
    s.design.open = false;
    if params == s.study.params && s.study.building.is_none() {
        let fx = super::update::pick(s, OperatingPoint::new(s.study.op.omega, phi));
        if !s.view.message.as_ref().is_some_and(|m| m.error) {
            s.view.info(note);
        }
        return fx;
    }
    let building = Building {
        id: 0,
        field: None,
        typed: None,
        note: Some(note),
        phase: Some(phi),
    };
    s.view.info(format!("building set {name}..."));
    super::update::rebuild(s, params, building)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::output::RankedSet;
    use crate::params::GearTrainParams;
    use crate::stage::{Pair, PerStage};
    use crate::tui::action::{Action, DesignAction};
    use crate::tui::keymap::{Mode, key_action};
    use crate::tui::update::update;
    use crate::tui::worker::Report;
    use crate::tui::worker::design::DesignMsg;
    use crate::tui::worker::model::{Built, ModelMsg};
    use crate::{OperatingPoint, SolveSettings};
    use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

    fn state() -> State {
        let built = Built::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
        State::new(
            built,
            OperatingPoint::new(0.8, 0.0),
            SolveSettings::default(),
        )
        .unwrap()
    }

    fn ranked(gears: [u32; 4], rank: usize, phi: f64) -> DesignRow {
        DesignRow {
            rank: Some(rank),
            teeth: teeth(gears),
            ratio: 4.0,
            gcd: 12,
            phase_range_cycles: 0.5,
            ranked: Some(RankedSet {
                best_phase_cycles: phi,
                gear3_angle_deg: 360.0 * phi / gears[2] as f64,
                objective_m_per_s: 0.5,
                objective_from_rest_m_per_s: 0.5,
                objective_worst_m_per_s: 0.7,
                reduction_percent: 28.6,
                reduction_within_tol_percent: 20.0,
                coexisting: "not-assessed".into(),
                not_settled_at_best: 0,
                not_periodic_at_best: 0,
            }),
            status: "evaluated".into(),
        }
    }

    fn failed(teeth: [u32; 4]) -> DesignRow {
        DesignRow {
            rank: None,
            ranked: None,
            status: "failed: unbounded for these parameters".into(),
            ..ranked(teeth, 0, 0.0)
        }
    }

    /// A state listing `rows`, loaded as the design worker answers.
    fn listing(rows: Vec<DesignRow>) -> State {
        let mut s = state();
        let fx = load(&mut s, "search".into());
        assert!(fx.design);
        let designs = Designs {
            path: "search/designs.csv".into(),
            rows,
        };
        let g = s.design.generation;
        update(
            &mut s,
            Action::Report(Report::Design(DesignMsg {
                generation: g,
                result: Ok(designs),
            })),
        );
        update(&mut s, Action::Design(DesignAction::Open));
        s
    }

    fn key(s: &State, code: KeyCode) -> Option<Action> {
        key_action(s.mode(), &KeyEvent::new(code, KeyModifiers::NONE))
    }

    fn teeth(gears: [u32; 4]) -> PerStage<Pair<u32>> {
        PerStage::from_gears(gears.to_vec()).unwrap()
    }

    #[test]
    fn d_opens_the_view_whose_keys_select_open_and_go_back() {
        let mut s = state();
        let a = key(&s, KeyCode::Char('d')).unwrap();
        assert!(matches!(a, Action::Design(DesignAction::Open)));
        update(&mut s, a);
        assert_eq!(s.mode(), Mode::Design);
        assert!(matches!(
            key(&s, KeyCode::Char('j')),
            Some(Action::Design(DesignAction::Select(1)))
        ));
        assert!(matches!(
            key(&s, KeyCode::Enter),
            Some(Action::Design(DesignAction::OpenSet))
        ));
        let esc = key(&s, KeyCode::Esc).unwrap();
        update(&mut s, esc);
        assert_eq!(s.mode(), Mode::Normal);
    }

    #[test]
    fn a_load_asks_the_worker_and_an_older_answer_is_dropped() {
        let mut s = state();
        load(&mut s, "a".into());
        let old = s.design.generation;
        load(&mut s, "b".into());
        assert_eq!(s.design.list, DesignList::Loading);
        loaded(&mut s, old, Err("stale".into()));
        assert_eq!(
            s.design.list,
            DesignList::Loading,
            "an older load is dropped"
        );
        let g = s.design.generation;
        loaded(&mut s, g, Err("refused: no designs.csv".into()));
        assert_eq!(
            s.design.list,
            DesignList::Failed("refused: no designs.csv".into())
        );
        assert_eq!(s.design_job().unwrap().source, PathBuf::from("b"));
    }

    #[test]
    fn the_selection_wraps_at_both_ends() {
        let mut s = listing(vec![
            ranked([12, 24, 12, 24], 1, 0.1),
            ranked([13, 24, 12, 24], 2, 0.2),
            failed([14, 24, 12, 24]),
        ]);
        update(&mut s, Action::Design(DesignAction::Select(-1)));
        assert_eq!(s.design.selected, 2);
        update(&mut s, Action::Design(DesignAction::Select(1)));
        assert_eq!(s.design.selected, 0);
    }

    #[test]
    fn the_same_teeth_take_the_best_phase_at_once() {
        let mut s = listing(vec![ranked([12, 24, 12, 24], 1, 0.125)]);
        let g = s.results.generation;
        let fx = update(&mut s, Action::Design(DesignAction::OpenSet));
        assert!(!s.design.open, "the view closes on the live panes");
        assert!(!fx.model && fx.sim && fx.point, "{fx:?}");
        assert_eq!(s.study.op, OperatingPoint::new(0.8, 0.125));
        assert!(s.results.generation.sim > g.sim);
        let m = s.view.message.clone().unwrap();
        assert!(!m.error && m.text.contains("12/24/12/24 (rank 1)"), "{m:?}");
    }

    #[test]
    fn other_teeth_are_built_then_set_at_the_best_phase() {
        let mut s = listing(vec![
            ranked([12, 24, 12, 24], 1, 0.1),
            ranked([13, 24, 12, 24], 2, 0.03),
        ]);
        update(&mut s, Action::Design(DesignAction::Select(1)));
        let fx = update(&mut s, Action::Design(DesignAction::OpenSet));
        assert!(fx.model && !fx.sim, "the jobs wait for the model: {fx:?}");
        assert_eq!(s.study.params.teeth, teeth([13, 24, 12, 24]));
        let job = s.model_job().unwrap();
        let built = Built::new(&job.params).map_err(|e| e.to_string());
        let fx = update(
            &mut s,
            Action::Report(Report::Model(ModelMsg {
                id: job.id,
                result: built,
            })),
        );
        assert!(fx.sim && fx.point && fx.sweep, "{fx:?}");
        assert_eq!(s.study.model.teeth, teeth([13, 24, 12, 24]));
        assert_eq!(s.study.op, OperatingPoint::new(0.8, 0.03));
        let m = s.view.message.clone().unwrap();
        assert!(m.text.contains("13/24/12/24 (rank 2)"), "{m:?}");
    }

    #[test]
    fn a_failed_set_is_refused_with_its_message_and_the_view_stays() {
        let mut s = listing(vec![failed([14, 24, 12, 24])]);
        let fx = update(&mut s, Action::Design(DesignAction::OpenSet));
        assert_eq!(fx, Effects::default());
        assert!(s.design.open);
        let m = s.view.message.clone().unwrap();
        assert!(
            m.error && m.text.contains("unbounded for these parameters"),
            "{m:?}"
        );
        assert_eq!(s.study.params.teeth, teeth([12, 24, 12, 24]));
    }
}

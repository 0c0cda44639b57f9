//! The dashboard's status bar on ratatui's `TestBackend` when it is full (paused, a finished
//! sweep with the phase's worth, the map running, the orbit, double-sided impacts, the RMS):
//! the steady-state verdict stays whole at 80 and 120 columns, standing first, with a
//! not-settled record's advice at 120, while less important parts go short or are left out.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, finish_sweep, quick, turn};

use std::sync::Arc;
use std::time::Duration;

use gearphase::measure::{Impact, SteadyVerdict, Verdict};
use gearphase::steady_state;
use gearphase::tui::action::Action;
use gearphase::tui::results::PointView;
use gearphase::tui::worker::Report;
use gearphase::tui::worker::point::{PointMsg, Settled};

/// The library's steady state at the dashboard's point, with impacts on both flanks of both
/// stages (the impact words at their longest), delivered as the steady-state worker does.
fn settle(a: &mut Dash) {
    let mut outcome = steady_state(&a.s.study.model, a.s.study.op, &a.s.study.settings).unwrap();
    outcome.state.impact = [Impact::DoubleSided; 2].into();
    let verdict = gearphase::measure::steady_verdict(&outcome.state);
    let generation = a.s.results.generation.point;
    a.report(Report::Point(PointMsg {
        generation,
        result: Ok(Arc::new(Settled { outcome, verdict })),
    }));
}

/// A finished sweep over the phasing range where the phase is worth 30 % of `u1'`.
fn sweep_done(a: &mut Dash) {
    let n = 12;
    let u1: Vec<f64> = (0..n).map(|i| 0.40 + 0.07 * turn(i, n).cos()).collect();
    finish_sweep(a, u1.clone(), u1);
    a.s.results.sweep.took = Some(Duration::from_secs_f64(12.3));
}

/// A paused dashboard with every part of the status bar at its longest.
fn full_status_app() -> Dash {
    let mut a = Dash::preset("ratio1", 0.8, quick());
    settle(&mut a);
    sweep_done(&mut a);
    a.s.results.branch.error = Some("no orbit converged".into());
    a.act(Action::TogglePause);
    a
}

fn verdict(verdict: Verdict, period: Option<u32>, transient: Option<u64>) -> SteadyVerdict {
    SteadyVerdict {
        verdict,
        period_mesh_cycles: period,
        mismatch: 0.1,
        suggested_transient_cycles: transient,
    }
}

/// The status bar's first line at `w` x `h`.
fn status(a: &mut Dash, w: u16, h: u16) -> String {
    let s = a.screen(w, h);
    let rows = gearphase::tui::panes::status::rows(&a.s, w) as usize;
    s.lines()
        .nth(h as usize - rows)
        .unwrap()
        .trim_end()
        .to_string()
}

/// Replace the settled verdict (the rest of the steady state stays).
fn set_verdict(a: &mut Dash, v: SteadyVerdict) {
    let PointView::Settled(settled) = &a.s.results.point else {
        panic!("not settled");
    };
    let mut s = (**settled).clone();
    s.verdict = v;
    a.s.results.point = PointView::Settled(Arc::new(s));
}

#[test]
fn a_full_status_bar_keeps_the_steady_state_verdict_first_and_whole() {
    let mut a = full_status_app();
    let period = a.s.study.model.phasing.system_period_cycles();
    let cases = [
        (
            verdict(Verdict::NotSettled, None, Some(900)),
            "NOT SETTLED (settles in ~900 cyc)",
            "NOT SETTLED",
        ),
        (
            verdict(Verdict::NotPeriodic, None, None),
            "NOT PERIODIC (quasi-periodic/chaotic)",
            "NOT PERIODIC",
        ),
        (
            verdict(Verdict::Periodic, Some(2 * period), None),
            &*format!("period-2 ({} cyc)", 2 * period),
            "period-2",
        ),
    ];
    for (v, long, short) in cases {
        set_verdict(&mut a, v);
        for (w, h, want) in [(120, 40, long), (80, 24, short)] {
            let line = status(&mut a, w, h);
            let first = line.split(" · ").nth(1).unwrap_or_default();
            assert!(
                line.starts_with(" PAUSED · ") && first.starts_with(want),
                "{w}x{h}: verdict {want:?} not first:\n{line}"
            );
            assert!(line.chars().count() <= w as usize, "{w}x{h}: {line}");
            assert!(!line.ends_with('·'), "{w}x{h}: {line}");
            assert!(
                !line.contains("cyc/s") && !line.contains("map 0/"),
                "{line}"
            );
            assert!(line.contains("impact I double"), "{w}x{h}: {line}");
        }
        let line = status(&mut a, 120, 40);
        assert!(line.contains("RMS ") && line.contains("u1' -"), "{line}");
    }
}

/// While the steady state at a new operating point is not known the verdict reads
/// `settling...`, whole and first, at both widths.
#[test]
fn a_new_operating_point_says_settling_until_its_steady_state_arrives() {
    let mut a = full_status_app();
    a.select("Omega");
    a.press(ratatui::crossterm::event::KeyCode::Right);
    for (w, h) in [(120, 40), (80, 24)] {
        let line = status(&mut a, w, h);
        assert!(line.starts_with(" PAUSED · settling..."), "{w}x{h}: {line}");
        assert!(!line.contains("RMS"), "no RMS before it is known: {line}");
    }
    settle(&mut a);
    assert!(!status(&mut a, 120, 40).contains("settling"));
}

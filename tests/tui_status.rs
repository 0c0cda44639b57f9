//! The dashboard's status bar on ratatui's `TestBackend` when it is full (paused, a finished
//! sweep with the phase's worth, the map running, the orbit, double-sided impacts, the RMS):
//! the live record's steady-state verdict stays whole at 80 and 120 columns, standing first,
//! with a not-settled record's advice at 120, while less important parts go short or are
//! left out.
#![cfg(feature = "tui")]

mod tui_support;
use tui_support::{quick, screen};

use std::sync::Arc;
use std::time::Duration;

use gearphase::OperatingPoint;
use gearphase::measure::{Impact, PhaseWorth, SteadyVerdict, Verdict};
use gearphase::params::GearTrainParams;
use gearphase::stage::PerStage;
use gearphase::sweep::PhaseSweep;
use gearphase::tui::App;
use gearphase::tui::app::SWEEP_TOLERANCE;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::worker::sim::{self, LiveFrame, SimCommand};
use gearphase::tui::worker::sweep::SweepMsg;

/// The simulation worker's first measured frame for `a`, with impacts on both flanks of both
/// stages (the impact words at their longest).
fn measured_frame(a: &App) -> LiveFrame {
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    let handle = sim::spawn(rx, ftx);
    tx.send(SimCommand::Start(a.sim_job())).unwrap();
    let mut f = loop {
        let f = frx
            .recv_timeout(Duration::from_secs(60))
            .expect("the simulation worker answers");
        assert!(f.error.is_none(), "{:?}", f.error);
        if f.measured.is_some() {
            break f;
        }
    };
    tx.send(SimCommand::Quit).unwrap();
    handle.join().unwrap();
    let mut m = (*f.measured.take().unwrap()).clone();
    m.state.impact = [Impact::DoubleSided; 2].into();
    f.measured = Some(Arc::new(m));
    f
}

/// A finished sweep over the phasing range where the phase is worth 30 % of `u1'`.
fn sweep_done(a: &mut App) {
    let n = 12;
    let range = a.model.phasing.phase_range();
    let phase: Vec<f64> = (0..n).map(|i| range * i as f64 / n as f64).collect();
    let t = |i: usize| std::f64::consts::TAU * i as f64 / n as f64;
    let u1: Vec<f64> = (0..n).map(|i| 0.40 + 0.07 * t(i).cos()).collect();
    let u3 = u1.clone();
    let rms = PerStage::from([u1, u3]);
    let sweep = PhaseSweep {
        omega: a.op.omega,
        phase_range: range,
        worth: rms.map(|curve| PhaseWorth::of_curve(&phase, curve, range, SWEEP_TOLERANCE)),
        phase,
        rms,
        periodic: vec![true; n],
        cells: Vec::new(),
    };
    let generation = a.generation.sweep;
    assert!(a.on_sweep(SweepMsg::Done {
        generation,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep),
    }));
    a.sweep_took = Some(Duration::from_secs_f64(12.3));
}

/// A paused dashboard with every part of the status bar at its longest.
fn full_status_app() -> App {
    let mut a = App::new(
        GearTrainParams::preset("ratio1").unwrap(),
        OperatingPoint::new(0.8, 0.0),
        quick(),
    )
    .unwrap();
    a.theme = Theme::new(ColorMode::Mono);
    a.take_requests();
    let frame = measured_frame(&a);
    assert!(a.on_frame(frame));
    sweep_done(&mut a);
    a.map_job(gearphase::tui::worker::Cancel::new());
    a.branch.error = Some("no orbit converged".into());
    a.paused = true;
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
fn status(a: &mut App, w: u16, h: u16) -> String {
    let s = screen(a, w, h);
    s.lines()
        .nth(h as usize - 2)
        .unwrap()
        .trim_end()
        .to_string()
}

#[test]
fn a_full_status_bar_keeps_the_steady_state_verdict_first_and_whole() {
    let mut a = full_status_app();
    let period = a.model.phasing.system_period_cycles();
    let cases = [
        (
            verdict(Verdict::NotSettled, None, Some(900)),
            "NOT SETTLED: raise --transient-cycles to ~900",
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
        a.verdict = Some(v);
        for (w, h, want) in [(120, 40, long), (80, 24, short)] {
            let line = status(&mut a, w, h);
            // right after the lead, whole: nothing cut at the edge or left dangling
            let first = line.split(" · ").nth(1).unwrap_or_default();
            assert!(
                line.starts_with(" PAUSED · ") && first.starts_with(want),
                "{w}x{h}: verdict {want:?} not first:\n{line}"
            );
            assert!(line.chars().count() <= w as usize, "{w}x{h}: {line}");
            assert!(!line.ends_with('·'), "{w}x{h}: {line}");
            // less important parts made room: the speed and the map's count are gone
            assert!(
                !line.contains("cyc/s") && !line.contains("map 0/"),
                "{line}"
            );
            // the impact regime stays beside the verdict, at least in its short words
            assert!(line.contains("impact I double"), "{w}x{h}: {line}");
        }
        // 120 columns also hold the RMS and the phase's worth
        let line = status(&mut a, 120, 40);
        assert!(line.contains("RMS ") && line.contains("u1' -"), "{line}");
    }
}

//! The dashboard for 1 to 4 stages (issue 26) on ratatui's `TestBackend`: the rows per stage and
//! shaft follow the preset or the `stages` row, the phasing diagram draws every stage's wave and
//! its coupled-state strip as the rectangular waves give them by hand, a single pair has no
//! phase parts, and for three stages the phase map stands in the RMS pane's place with its
//! optimal sets marked and the operating point's phases as a cursor the arrow keys move (a
//! four-stage train: the slice through the operating point). A train the engines do not
//! simulate shows the library's refusal in the panes.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, quick};

use std::sync::Arc;

use gearphase::measure::{Impact, Verdict};
use gearphase::params::GearTrainParams;
use gearphase::stage::PerStage;
use gearphase::steady::SteadyPath;
use gearphase::sweep::{GridCell, PhaseMap, TorusGrid, torus_optima};
use gearphase::tui::fields::Field;
use gearphase::tui::results::SWEEP_TOLERANCE;
use gearphase::tui::view::Pane;
use gearphase::tui::worker::Report;
use gearphase::tui::worker::torus::{TorusMsg, points_for};
use ratatui::crossterm::event::KeyCode;

fn app(preset: &str) -> Dash {
    let mut a = Dash::preset(preset, 0.8, quick());
    a.take_effects();
    a
}

/// The lines of the pane `pane` drawn at 120x40 (inside its border).
fn pane_lines(a: &mut Dash, pane: Pane) -> Vec<String> {
    let buf = a.buffer(120, 40);
    let (_, r) = *a.hits.panes.iter().find(|(p, _)| *p == pane).unwrap();
    (r.y + 1..r.y + r.height - 1)
        .map(|y| {
            (r.x + 1..r.x + r.width - 1)
                .map(|x| buf[(x, y)].symbol())
                .collect()
        })
        .collect()
}

/// The tooth counts of a preset as its TOML file writes them.
fn preset_teeth(name: &str) -> Vec<u32> {
    let path = format!("{}/assets/presets/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let line = text.lines().find(|l| l.starts_with("teeth")).unwrap();
    let list = line.split_once('[').unwrap().1.split_once(']').unwrap().0;
    list.split(',').map(|z| z.trim().parse().unwrap()).collect()
}

#[test]
fn the_rows_follow_the_stage_count_of_the_preset() {
    for (preset, stages) in [
        ("single", 1),
        ("ratio1", 2),
        ("reducer3", 3),
        ("reducer4", 4),
    ] {
        let mut a = app(preset);
        let rows = a.s.rows();
        let teeth = preset_teeth(preset);
        assert_eq!(teeth.len(), 2 * stages, "{preset}");
        let count = |f: fn(&Field) -> bool| rows.iter().filter(|r| f(r)).count();
        assert_eq!(
            count(|r| matches!(r, Field::Teeth(_))),
            2 * stages,
            "{preset}"
        );
        assert_eq!(
            count(|r| matches!(r, Field::Phase(..))),
            stages - 1,
            "{preset}"
        );
        a.select("stages");
        assert_eq!(a.field().show(&a.s.study), stages.to_string());
        for (i, z) in teeth.iter().enumerate() {
            a.select(&format!("z{}", i + 1));
            assert_eq!(
                a.field().show(&a.s.study),
                z.to_string(),
                "{preset} z{}",
                i + 1
            );
        }
        let screen = a.screen(120, 40);
        for i in 1..stages {
            let label = if stages == 2 {
                "phase phi".to_string()
            } else {
                format!("phase phi{i}")
            };
            a.select(&label);
            assert!(screen.contains(&label) || stages > 2, "{preset}: {screen}");
        }
        // a single pair has no phase row at all
        if stages == 1 {
            assert!(!screen.contains("phase phi"), "{screen}");
        }
    }
}

/// The `stages` row adds a stage repeating the last one's teeth (and backlash), or drops the
/// last; the model is built on the model worker, then the phase rows follow.
#[test]
fn the_stages_row_adds_and_drops_a_stage() {
    let mut a = app("reducer3");
    a.select("stages");
    a.press(KeyCode::Right);
    assert!(
        a.s.study.building.is_some(),
        "the model is built on the worker"
    );
    assert_eq!(
        a.s.study.model.stages(),
        3,
        "the old model stays until then"
    );
    a.build_model();
    let teeth: Vec<u32> = a.s.study.params.teeth.gears().copied().collect();
    assert_eq!(teeth, [19, 57, 18, 54, 20, 60, 20, 60]);
    assert_eq!(a.s.study.params.backlash_mm.len(), 4);
    assert_eq!(a.s.study.op.phases.len(), 3);
    a.press_built(KeyCode::Left);
    a.press_built(KeyCode::Left);
    a.press_built(KeyCode::Left);
    assert_eq!(a.s.study.params.teeth.gears().count(), 2);
    assert!(a.s.study.op.phases.is_empty());
    a.press(KeyCode::Left);
    assert!(a.message().contains("1 to 4 stages"), "{}", a.message());
}

/// Backlash typed as a list is per stage; a list of the wrong length is refused by name.
#[test]
fn backlash_is_typed_per_stage() {
    let mut a = app("reducer3");
    a.select("backlash b");
    a.type_value("0.05,0.04,0.03");
    assert_eq!(a.s.study.params.backlash_mm, [0.05, 0.04, 0.03]);
    assert_eq!(a.field().show(&a.s.study), "0.050/0.040/0.030");
    a.press(KeyCode::Esc);
    a.type_value("0.05,0.04");
    assert!(
        a.message().contains("2 values for 3 stages"),
        "{}",
        a.message()
    );
}

/// Each stage's row of the coupled-state strip, worked out by hand from the teeth: stage j
/// has mesh state `frac(r_j c + phi)` with `r_2 = z3/z2`, `r_3 = z3 z5 / (z2 z4)`, and the
/// higher pair count while it is below `eps_j - floor(eps_j)`.
#[test]
fn the_phasing_strip_has_every_stage_as_its_rectangular_wave_gives_it() {
    for preset in ["reducer3", "reducer4"] {
        let mut a = app(preset);
        let z: Vec<f64> = preset_teeth(preset).iter().map(|&z| z as f64).collect();
        let n = z.len() / 2;
        let lines = pane_lines(&mut a, Pane::Phasing);
        for j in 0..n {
            assert!(
                lines.iter().any(|l| l.contains(&format!("k{}", j + 1))),
                "{lines:?}"
            );
        }
        let model = a.s.study.model.clone();
        let span = a.s.view.phasing_cycles as f64;
        let numerals = ["I  ", "II ", "III", "IV "];
        for (j, numeral) in numerals.iter().enumerate().take(n) {
            let row = lines
                .iter()
                .find(|l| l.starts_with(numeral))
                .unwrap_or_else(|| panic!("no strip row of stage {j}: {lines:?}"));
            let cells: Vec<char> = row.chars().skip(3).collect();
            let r: f64 = (1..=j).map(|k| z[2 * k] / z[2 * k - 1]).product();
            let eps = model.waves[j].contact_ratio;
            let mut wrong = 0;
            for (i, &ch) in cells.iter().enumerate() {
                let c = (i as f64 + 0.5) / cells.len() as f64 * span;
                let s = (r * c).rem_euclid(1.0);
                let high = s < eps - eps.floor();
                // a cell whose centre lies within a sample of a switch may go either way
                let near =
                    (s - (eps - eps.floor())).abs() < 1e-3 || !(1e-3..=1.0 - 1e-3).contains(&s);
                if (ch == '█') != high && !near {
                    wrong += 1;
                }
            }
            assert_eq!(wrong, 0, "{preset} stage {j}: {row}");
        }
    }
}

#[test]
fn a_single_pair_hides_the_phase_parts() {
    let mut a = app("single");
    let screen = a.screen(120, 40);
    assert!(!screen.contains("phase phi"), "{screen}");
    assert!(screen.contains("a single pair: no phase"), "{screen}");
    assert!(screen.contains("No phase"), "{screen}");
    assert!(!screen.contains("RMS vs phase"), "{screen}");
    let lines = pane_lines(&mut a, Pane::Phasing);
    assert!(lines.iter().any(|l| l.starts_with("I  ")), "{lines:?}");
    assert!(!lines.iter().any(|l| l.starts_with("II ")), "{lines:?}");
    // the compact layout too
    let small = a.screen(80, 24);
    assert!(!small.contains("phase phi"), "{small}");
}

/// A phase map of a known shape on the model's own torus grid: `u1'` of
/// `1 + 0.1 cos(2 pi phi1/L1) + 0.05 cos(4 pi phi2/L2)` (and `phi3` for four stages, a gentle
/// tilt), its optimal sets by the library's rule, delivered as the phase-map worker's answer.
fn give_a_map(a: &mut Dash) -> PhaseMap {
    let model = a.s.study.model.clone();
    let points = points_for(model.stages());
    let grid = TorusGrid::new(&model.torus, points).unwrap();
    let sides = grid.sides().to_vec();
    let phases = grid.phases();
    let f = |p: &[f64]| {
        let t = |d: usize| std::f64::consts::TAU * p[d] / sides[d];
        let tilt = if p.len() > 2 { 0.02 * t(2).cos() } else { 0.0 };
        1.0 + 0.1 * t(0).cos() + 0.05 * (2.0 * t(1)).cos() + tilt
    };
    let u1: Vec<f64> = phases.iter().map(|p| f(p)).collect();
    let stages = model.stages();
    let cells = u1
        .iter()
        .enumerate()
        .map(|(index, &v)| GridCell {
            index,
            omega: 0.8,
            phase: phases[index][0],
            rms: PerStage::splat(stages, v),
            impact: PerStage::splat(stages, Impact::None),
            periodic: true,
            settled: true,
            verdict: Verdict::Periodic,
            period_mesh_cycles: Some(1),
            steady: SteadyPath::March,
        })
        .collect();
    let worth = torus_optima(&grid, &u1, SWEEP_TOLERANCE, &|_, _| true);
    let map = PhaseMap {
        omega: 0.8,
        points,
        sides,
        phases,
        rms: PerStage::splat(stages, u1),
        cells,
        worth,
        jumps: Vec::new(),
        extra_solves: 0,
    };
    let generation = a.s.results.generation.torus;
    a.report(Report::Torus(TorusMsg::Done {
        generation,
        map: Arc::new(map.clone()),
    }));
    map
}

/// The column and row in the heat map's body (inside the phi2 labels) of the digit `mark`.
fn find_mark(lines: &[String], mark: char) -> Vec<(usize, usize)> {
    let mut at = Vec::new();
    for (y, l) in lines.iter().enumerate() {
        for (x, c) in l.chars().enumerate().skip(7) {
            if c == mark {
                at.push((x - 7, y));
            }
        }
    }
    at
}

#[test]
fn three_stages_show_the_phase_map_with_its_optima_and_the_cursor() {
    let mut a = app("reducer3");
    let map = give_a_map(&mut a);
    let n = map.points;
    // by hand: minima where cos(2 pi phi1/L1) = -1 (node n/2) and cos(4 pi phi2/L2) = -1
    // (nodes n/4 and 3n/4): two optimal sets of equal depth
    let want: Vec<Vec<usize>> = vec![vec![n / 2, n / 4], vec![n / 2, 3 * n / 4]];
    let mut got: Vec<Vec<usize>> = map
        .worth
        .optimal
        .iter()
        .map(|o| gearphase::tui::panes::torus::node_of(&map.phases[o.index], &map.sides, n))
        .collect();
    got.sort();
    assert_eq!(got, want);
    let lines = pane_lines(&mut a, Pane::Rms);
    let heat_h = lines.len() - 2;
    let heat_w = lines[0].chars().count() - 7;
    // a mark lies in the cell under its node's centre (the pane has fewer rows than nodes)
    let cell = |i1: usize, i2: usize| {
        let at = |k: usize, cells: usize| ((k as f64 + 0.5) * cells as f64 / n as f64) as usize;
        (at(i1, heat_w), at(n - 1 - i2, heat_h))
    };
    let mut marked: Vec<(usize, usize)> = ['1', '2']
        .iter()
        .map(|&mark| {
            let at = find_mark(&lines[..heat_h], mark);
            assert_eq!(at.len(), 1, "{mark}: {lines:#?}");
            at[0]
        })
        .collect();
    marked.sort();
    let mut expected: Vec<(usize, usize)> = want.iter().map(|w| cell(w[0], w[1])).collect();
    expected.sort();
    assert_eq!(marked, expected, "{lines:#?}");
    assert!(lines[heat_h + 1].contains("-"), "{lines:#?}");
    // the cursor is the operating point's pair (0, 0): the foot of the first column
    let cursor = |lines: &[String]| {
        let at = find_mark(&lines[..heat_h], 'X');
        assert_eq!(at.len(), 1, "{lines:#?}");
        at[0]
    };
    assert_eq!(cursor(&lines), cell(0, 0));
    // arrows move it one node while the pane has the focus: Right phi1, Up phi2
    a.act(gearphase::tui::action::Action::Focus(Pane::Rms));
    a.take_effects();
    a.press(KeyCode::Right);
    a.press(KeyCode::Right);
    a.press(KeyCode::Up);
    let fx = a.take_effects();
    assert!(fx.point && fx.sim || a.s.results.live.is_some(), "{fx:?}");
    assert!(
        !fx.model && !fx.torus,
        "a phase move builds nothing: {fx:?}"
    );
    let sides = &map.sides;
    let p = a.s.study.op.phases.as_slice().to_vec();
    assert!((p[0] - 2.0 * sides[0] / n as f64).abs() < 1e-12, "{p:?}");
    assert!((p[1] - sides[1] / n as f64).abs() < 1e-12, "{p:?}");
    let lines = pane_lines(&mut a, Pane::Rms);
    assert_eq!(cursor(&lines), cell(2, 1), "{lines:#?}");
    let legend = &lines[heat_h + 1];
    assert!(
        legend.starts_with(&format!("X ({:.4}, {:.4})", p[0], p[1])),
        "{legend}"
    );
    // the Parameters pane shows the same pair (the arrows select rows there again)
    a.act(gearphase::tui::action::Action::Focus(Pane::Params));
    for (i, &want) in p.iter().enumerate() {
        a.select(&format!("phase phi{}", i + 1));
        let shown: f64 = a.field().show(&a.s.study).parse().unwrap();
        assert!(
            (shown - want).abs() <= 5e-3 * want.abs(),
            "{shown} vs {want}"
        );
    }
}

/// Four stages: the pane shows the slice of the map through the operating point's phi3, its
/// cells the ramp of the map's values there (the test computes them from the map).
#[test]
fn four_stages_show_the_slice_through_the_operating_point() {
    let mut a = app("reducer4");
    let map = give_a_map(&mut a);
    let n = map.points;
    a.select("phase phi3");
    let step = map.sides[2] / n as f64;
    a.type_value(&format!("{}", 3.0 * step));
    let k3 =
        gearphase::tui::panes::torus::node_of(a.s.study.op.phases.as_slice(), &map.sides, n)[2];
    assert_eq!(k3, 3);
    let lines = pane_lines(&mut a, Pane::Rms);
    let screen = a.screen(120, 40);
    assert!(screen.contains("phi3"), "{screen}");
    let heat_h = lines.len() - 2;
    let heat_w = lines[0].chars().count() - 7;
    let u1 = map.rms.first();
    let (lo, hi) = (map.worth.rms_min, map.worth.rms_max);
    let mut checked = 0;
    for (y, l) in lines[..heat_h].iter().enumerate() {
        for (x, c) in l.chars().skip(7).enumerate() {
            if !" .:-=+*#@".contains(c) {
                continue; // a mark
            }
            // the node at the cell's centre
            let i1 = (((x as f64 + 0.5) * n as f64 / heat_w as f64) as usize).min(n - 1);
            let i2 = n - 1 - (((y as f64 + 0.5) * n as f64 / heat_h as f64) as usize).min(n - 1);
            let v = u1[(i1 * n + i2) * n + k3];
            let t = (v - lo) / (hi - lo);
            let ramp: Vec<char> = " .:-=+*#@".chars().collect();
            let want = ramp[((t * 9.0) as usize).min(8)];
            assert_eq!(c, want, "({i1}, {i2}, {k3})");
            checked += 1;
        }
    }
    assert!(checked > heat_w * heat_h / 2, "{checked}");
}

/// Until the engines simulate a train of 1, 3 or 4 stages, its panes show the library's
/// refusal (`solve::require_simulated`) and no job is posted: no crash, no wait forever.
#[test]
fn a_train_the_engines_do_not_simulate_says_so_in_its_panes() {
    for preset in ["single", "reducer3", "reducer4"] {
        let params = GearTrainParams::preset(preset).unwrap();
        let model = gearphase::Model::new(&params).unwrap();
        let Err(e) = gearphase::tui::study::require_simulated(&model) else {
            continue; // simulated: the other tests see its panes
        };
        let mut a = Dash::preset(preset, 0.8, quick());
        let fx = a.take_effects();
        assert!(
            !(fx.sim || fx.point || fx.sweep || fx.torus || fx.map),
            "{fx:?}"
        );
        let words = e.to_string();
        let tail = words.split(':').next_back().unwrap().trim();
        let first = tail
            .split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ");
        let time = pane_lines(&mut a, Pane::Time).join(" ");
        assert!(time.contains(&first), "{preset}: {time}");
        if preset != "single" {
            let rms = pane_lines(&mut a, Pane::Rms).join(" ");
            assert!(rms.contains(&first), "{preset}: {rms}");
        }
    }
}

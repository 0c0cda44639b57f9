//! The design view on ratatui's `TestBackend`: a search's `designs.csv`, written by a library
//! search on a tiny case and read by the design worker's own function, listed at 120x40 and
//! 80x24 as the file has it (columns that do not fit left out, rank, teeth, best phase and
//! objective always shown); Enter opens the selected set at its best phase.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, quick};

use crate::design_support::tiny_search;

use gearphase::design::output::{read_designs, write_designs_csv};
use gearphase::numfmt::num;
use gearphase::tui::design::teeth_text;
use gearphase::tui::worker::Report;
use gearphase::tui::worker::design::read;
use ratatui::crossterm::event::KeyCode;

/// `designs.csv` of the tiny search (13 sets) in a fresh directory.
fn search_dir(name: &str) -> std::path::PathBuf {
    let (search, enumeration, outcomes) = tiny_search();
    let dir = std::env::temp_dir().join(format!(
        "gearphase-tui-design-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let mut f = std::fs::File::create(dir.join("designs.csv")).unwrap();
    write_designs_csv(&mut f, &search, &enumeration, &outcomes).unwrap();
    dir
}

/// The dashboard on ratio1 with the design view open on `dir`, read as the worker reads it.
fn viewing(dir: &std::path::Path) -> Dash {
    let mut a = Dash::preset("ratio1", 0.8, quick());
    let fx = gearphase::tui::design::load(&mut a.s, dir.to_path_buf());
    assert!(fx.design);
    gearphase::tui::design::open(&mut a.s);
    let job = a.s.design_job().unwrap();
    a.report(Report::Design(read(&job)));
    a
}

#[test]
fn the_view_lists_the_file_best_first_at_both_sizes() {
    let dir = search_dir("list");
    let rows = read_designs(&dir).unwrap().rows;
    let mut a = viewing(&dir);
    let wide = a.screen(120, 40);
    for h in [
        "rank",
        "z1/z2/z3/z4",
        "range",
        "best phi",
        "gear3 deg",
        "obj m/s",
        "kept %",
    ] {
        assert!(wide.contains(h), "{h}:\n{wide}");
    }
    assert!(wide.contains("(1/13)"), "{wide}");
    let narrow = a.screen(80, 24);
    assert!(
        !narrow.contains("gear3 deg") && !narrow.contains("range"),
        "{narrow}"
    );
    for (k, r) in rows.iter().enumerate() {
        let x = r.ranked.as_ref().unwrap();
        let mark = if k == 0 { ">" } else { " " };
        let lead = format!("{mark}{:>5} {:<12}", k + 1, teeth_text(r.teeth));
        // 80x24 holds the first 12 rows; the list scrolls to the selection (below)
        let screens = if k < 12 {
            vec![&wide, &narrow]
        } else {
            vec![&wide]
        };
        for screen in screens {
            let line = screen
                .lines()
                .find(|l| l.contains(&lead))
                .unwrap_or_else(|| panic!("no row {lead}:\n{screen}"));
            assert!(line.contains(&num(x.best_phase_cycles)), "{line}");
            assert!(line.contains(&num(x.objective_m_per_s)), "{line}");
        }
    }
    assert!(narrow.contains("Enter opens at best phase"), "{narrow}");
    assert!(narrow.contains("marks: c coexisting"), "{narrow}");
    // the selected set's assembly instruction under the list
    let first = rows[0].ranked.as_ref().unwrap();
    let flat = narrow
        .replace('║', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        flat.contains(&format!(
            "gear 3 turned {} deg forward",
            num(first.gear3_angle_deg)
        )),
        "{narrow}"
    );
    a.press(KeyCode::Up);
    let last = a.screen(80, 24);
    let lead = format!(">   13 {}", teeth_text(rows[12].teeth));
    assert!(last.contains(&lead) && last.contains("(13/13)"), "{last}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn enter_opens_the_selected_set_at_its_best_phase_in_the_live_panes() {
    let dir = search_dir("open");
    let rows = read_designs(&dir).unwrap().rows;
    let mut a = viewing(&dir);
    a.press(KeyCode::Down);
    a.press(KeyCode::Enter);
    a.build_model();
    let want = &rows[1];
    let phi = want.ranked.as_ref().unwrap().best_phase_cycles;
    let got: Vec<u32> = a.s.study.model.teeth.gears().copied().collect();
    assert_eq!(got, want.teeth.to_vec());
    assert_eq!(a.s.study.op.phase(), phi);
    let s = a.screen(120, 40);
    assert!(!s.contains("Design:"), "the live panes are back:\n{s}");
    assert!(s.contains(&teeth_text(want.teeth)), "{s}");
    assert!(
        a.message().contains("(rank 2) at its best phase"),
        "{}",
        a.message()
    );
    a.press(KeyCode::Char('d'));
    assert!(a.screen(80, 24).contains("(2/13)"));
    a.press(KeyCode::Esc);
    assert!(!a.s.design.open);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_foreign_file_is_refused_in_the_view() {
    let dir = std::env::temp_dir().join(format!("gearphase-tui-design-{}-bad", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("designs.csv"), "omega,phi\n").unwrap();
    let mut a = viewing(&dir);
    let s = a.screen(80, 24);
    let flat = s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        flat.contains("refused:") && flat.contains("no column") && flat.contains("'rank'"),
        "{s}"
    );
    a.press(KeyCode::Enter);
    assert!(a.message().contains("the list is empty"), "{}", a.message());
    std::fs::remove_dir_all(&dir).unwrap();
}

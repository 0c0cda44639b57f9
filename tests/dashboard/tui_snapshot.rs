//! The snapshot key (issue 28, "for slides"): the SVG of the screen read back as XML holds
//! the screen's text cell for cell, in colour and without; the PNG of the focused pane is a
//! PNG of the figure's size; the key goes through the snapshot worker with a notice, then a
//! message naming the files, and never overwrites.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, app_in, finish_sweep, turn};

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use gearphase::tui::snapshot::chart::{ChartData, write_png};
use gearphase::tui::snapshot::svg::{CELL_HEIGHT, CELL_WIDTH, svg};
use gearphase::tui::snapshot::{self, SnapshotJob};
use gearphase::tui::theme::ColorMode;
use gearphase::tui::view::Pane;
use gearphase::tui::worker::Latest;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::KeyCode;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};

fn app(mode: ColorMode) -> Dash {
    app_in("ratio1", mode)
}

/// A finished sweep of 12 phases (values of a known shape, not a simulation's: the test is of
/// the files, not of the physics).
fn give_a_sweep(a: &mut Dash) {
    let n = 12;
    let u1 = (0..n).map(|i| 0.42 + 0.03 * turn(i, n).cos()).collect();
    let u3 = (0..n)
        .map(|i| 0.30 + 0.045 * (2.0 * turn(i, n)).cos())
        .collect();
    finish_sweep(a, u1, u3);
}

/// The screen of `a` at `w` x `h` as a buffer.
fn buffer(a: &mut Dash, w: u16, h: u16) -> Buffer {
    a.buffer(w, h)
}

fn rows_of(buf: &Buffer) -> Vec<String> {
    let a = buf.area;
    (0..a.height)
        .map(|y| (0..a.width).map(|x| buf[(x, y)].symbol()).collect())
        .collect()
}

/// The SVG's text read back row by row: every `<text>` placed at the column and row its
/// position names, the cells between runs blank.
fn read_back(svg_text: &str, w: u16, h: u16) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg_text).expect("the snapshot is well-formed XML");
    let mut rows: Vec<Vec<char>> = vec![vec![' '; w as usize]; h as usize];
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let x: u32 = t.attribute("x").unwrap().parse().unwrap();
        let y: u32 = t.attribute("y").unwrap().parse().unwrap();
        let (col, row) = ((x / CELL_WIDTH) as usize, (y / CELL_HEIGHT) as usize);
        let text = t.text().unwrap_or("");
        let cells: Vec<char> = text.chars().collect();
        let length: u32 = t.attribute("textLength").unwrap().parse().unwrap();
        assert_eq!(
            length,
            cells.len() as u32 * CELL_WIDTH,
            "{text:?} fills its cells"
        );
        rows[row][col..col + cells.len()].copy_from_slice(&cells);
    }
    rows.into_iter().map(|r| r.into_iter().collect()).collect()
}

const COLOUR_ATTRIBUTES: [&str; 4] = ["fill", "stroke", "color", "opacity"];

#[test]
fn the_svg_holds_the_screen_text_in_colour_and_without() {
    for (w, h) in [(80, 24), (120, 40)] {
        for mode in [ColorMode::Ansi16, ColorMode::Mono] {
            let mut a = app(mode);
            give_a_sweep(&mut a);
            a.s.view.focus_pane(Pane::Rms);
            let buf = buffer(&mut a, w, h);
            let colour = a.s.view.theme.colored();
            let text = svg(&buf, colour);
            let case = format!("{w}x{h} {mode:?}");
            assert_eq!(read_back(&text, w, h), rows_of(&buf), "{case}");
            let doc = roxmltree::Document::parse(&text).unwrap();
            let coloured: Vec<String> = doc
                .descendants()
                .flat_map(|n| n.attributes())
                .filter(|at| COLOUR_ATTRIBUTES.contains(&at.name()))
                .map(|at| at.value().to_string())
                .collect();
            if colour {
                // the focused pane's light cyan border, xterm's #00ffff
                assert!(
                    coloured.iter().any(|c| c == "#00ffff"),
                    "{case}: {coloured:?}"
                );
            } else {
                assert!(
                    coloured.is_empty(),
                    "{case}: no colour at all, got {coloured:?}"
                );
            }
        }
    }
}

#[test]
fn the_svg_escapes_markup_and_keeps_braille_and_truecolour() {
    let mut buf = Buffer::empty(Rect::new(0, 0, 12, 2));
    buf.set_string(0, 0, "a<b&c\"d'e>", Style::new().fg(Color::Rgb(1, 2, 3)));
    buf.set_string(0, 1, "⠁⣿ x", Style::new().bg(Color::Indexed(196)));
    let text = svg(&buf, true);
    assert_eq!(read_back(&text, 12, 2), rows_of(&buf));
    assert!(text.contains("fill=\"#010203\""), "{text}");
    assert!(text.contains("fill=\"#ff0000\""), "{text}");
}

/// Width and height from a PNG's header: the 8-byte signature, then the IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let word = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (word(16), word(20))
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearphase-snapshot-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_focused_rms_curve_is_a_png_of_the_figure_size() {
    let mut a = app(ColorMode::Ansi16);
    give_a_sweep(&mut a);
    a.s.view.focus_pane(Pane::Rms);
    let dir = temp_dir("png");
    let path = dir.join("rms.png");
    write_png(&ChartData::of(&a.s), "ratio1", &path).unwrap();
    assert_eq!(png_size(&path), gearphase::plot::FIGURE_SIZE);
    // a pane with nothing to chart says so, and writes nothing
    a.s.view.focus_pane(Pane::Theory);
    let none = write_png(&ChartData::of(&a.s), "ratio1", &dir.join("theory.png"));
    assert!(none.unwrap_err().0.contains("no chart data"));
    assert!(!dir.join("theory.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_snapshot_key_writes_on_the_worker_with_a_notice_then_the_files() {
    let mut a = app(ColorMode::Ansi16);
    give_a_sweep(&mut a);
    a.s.view.focus_pane(Pane::Rms);
    let dir = temp_dir("key");
    a.s.export_dir = dir.clone();
    let mailbox = Latest::default();
    let (tx, rx) = crossbeam_channel::bounded(4);
    gearphase::tui::worker::snapshot::spawn(&mailbox, tx);
    let snap = |a: &mut Dash| {
        let screen = buffer(a, 120, 40);
        a.press(KeyCode::Char('c'));
        assert!(a.take_effects().snapshot);
        assert!(
            a.message().contains("writing the snapshot"),
            "{}",
            a.message()
        );
        assert!(a.screen(120, 40).contains("writing the snapshot"));
        // a second press while it is written is refused
        a.press(KeyCode::Char('c'));
        assert!(!a.take_effects().snapshot);
        assert!(
            a.message().contains("still being written"),
            "{}",
            a.message()
        );
        mailbox.post(SnapshotJob::of(&a.s, screen, SystemTime::now()));
        let r = rx.recv_timeout(Duration::from_secs(60)).unwrap();
        a.report(r);
        assert!(a.s.results.snapshotting.is_none());
        a.message()
    };
    let first = snap(&mut a);
    let second = snap(&mut a);
    assert!(first.starts_with("snapshot ratio1-"), "{first}");
    assert!(a.screen(120, 40).contains("snapshot ratio1-"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names.len(),
        4,
        "two snapshots, four files: {names:?}\n{first}\n{second}"
    );
    for n in &names {
        assert!(
            first.contains(n.as_str()) || second.contains(n.as_str()),
            "{n} named"
        );
        let path = dir.join(n);
        if n.ends_with(".png") {
            assert_eq!(png_size(&path), gearphase::plot::FIGURE_SIZE);
        } else {
            assert!(n.ends_with(".svg"), "{n}");
            let text = std::fs::read_to_string(&path).unwrap();
            let rows = read_back(&text, 120, 40);
            assert!(rows.iter().any(|r| r.contains("RMS")), "{n}");
            // the screen before the key: no notice on it
            assert!(
                !rows.iter().any(|r| r.contains("writing the snapshot")),
                "{n}"
            );
        }
    }
    // focus on a pane without a chart: the SVG alone, and the message says why
    a.s.view.focus_pane(Pane::Params);
    let third = snap(&mut a);
    assert!(
        third.contains("no PNG: the focused pane has no chart data"),
        "{third}"
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 5);
    let stem = snapshot::file_stem("ratio 1", SystemTime::UNIX_EPOCH);
    assert_eq!(stem, "ratio_1-19700101T000000Z");
    std::fs::remove_dir_all(&dir).unwrap();
}

//! Plot files are valid PNG and SVG of the stated size with data drawn in them.
#![cfg(feature = "plot")]

use std::path::PathBuf;

use gearphase::plot::{
    FIGURE_SIZE, HeatMap, LinePlot, Series, SeriesStyle, UNSTEADY_LEGEND, UNSTEADY_MARK, save,
};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearphase-plots-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Width, height and the number of distinct colours of a PNG.
fn png_facts(path: &std::path::Path) -> (u32, u32, usize) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
    colours.sort();
    colours.dedup();
    (info.width, info.height, colours.len())
}

fn svg_size(text: &str) -> (u32, u32) {
    let num = |key: &str| -> u32 {
        let i = text.find(key).unwrap() + key.len();
        text[i..]
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect::<String>()
            .parse()
            .unwrap()
    };
    (num("width=\""), num("height=\""))
}

#[test]
fn heat_map_is_a_png_and_svg_of_the_figure_size_with_one_cell_per_point() {
    let d = dir("heat");
    let x: Vec<f64> = (0..12).map(|i| 0.2 + 0.1 * i as f64).collect();
    let y: Vec<f64> = (0..5).map(|i| 0.1 * i as f64).collect();
    let z: Vec<f64> = (0..60).map(|k| (k as f64 * 0.37).sin().abs()).collect();
    let files = save(
        &d.join("map"),
        &HeatMap {
            title: "test map".into(),
            x_label: "Omega".into(),
            y_label: "phi".into(),
            z_label: "RMS".into(),
            x: &x,
            y: &y,
            z: &z,
            unsteady: &[],
            marks: &[],
            marks_legend: "",
        },
    )
    .unwrap();
    assert_eq!(files.len(), 2);
    let (w, h, colours) = png_facts(&d.join("map.png"));
    assert_eq!((w, h), FIGURE_SIZE);
    assert!(colours > 60, "only {colours} colours: no data drawn?");
    let svg = std::fs::read_to_string(d.join("map.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    assert_eq!(svg_size(&svg), FIGURE_SIZE);
    assert!(
        svg.matches("<rect").count() >= 60,
        "cells missing from the SVG"
    );
    assert!(svg.contains("Omega") && svg.contains("test map"));
    // nothing but the two figures is left in the directory (no temporaries)
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["map.png", "map.svg"]);
}

/// Width, height and RGB pixels (row-major) of a PNG.
fn png_rgb(path: &std::path::Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    assert!(px >= 3, "not an RGB image");
    let rgb = buf[..info.buffer_size()]
        .chunks(px)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, rgb)
}

/// Bounding box `[x0, y0, x1, y1]` of the pixels left of the colour bar that match `keep`.
fn bbox(w: u32, rgb: &[[u8; 3]], keep: impl Fn([u8; 3]) -> bool) -> Option<[u32; 4]> {
    let mut b: Option<[u32; 4]> = None;
    for (k, &c) in rgb.iter().enumerate() {
        let (x, y) = (k as u32 % w, k as u32 / w);
        if x >= w - 140 || !keep(c) {
            continue;
        }
        let r = b.get_or_insert([x, y, x, y]);
        *r = [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)];
    }
    b
}

/// A cell whose steady state is not periodic carries the red mark inside it (found by
/// decoding the PNG: the one bright cell of the map holds the red pixels), the figure says
/// what the mark means, and a map without such cells has no red pixel.
#[test]
fn heat_map_marks_a_cell_whose_steady_state_is_not_periodic() {
    let d = dir("unsteady");
    let x: Vec<f64> = (0..6).map(|i| 0.5 + 0.1 * i as f64).collect();
    let y: Vec<f64> = (0..4).map(|i| 0.1 * i as f64).collect();
    // one cell at the top of the scale (yellow), the rest at the bottom (dark)
    let target = 3 * y.len() + 2;
    let z: Vec<f64> = (0..24)
        .map(|k| if k == target { 1.0 } else { 0.0 })
        .collect();
    let mut unsteady = vec![false; z.len()];
    unsteady[target] = true;
    let map = |name: &str, unsteady: &[bool]| {
        save(
            &d.join(name),
            &HeatMap {
                title: "marks".into(),
                x_label: "Omega".into(),
                y_label: "phi".into(),
                z_label: "RMS".into(),
                x: &x,
                y: &y,
                z: &z,
                unsteady,
                marks: &[],
                marks_legend: "",
            },
        )
        .unwrap();
    };
    map("marked", &unsteady);
    map("plain", &[]);
    let red = |c: [u8; 3]| c == [UNSTEADY_MARK.0, UNSTEADY_MARK.1, UNSTEADY_MARK.2];
    let (w, _, rgb) = png_rgb(&d.join("marked.png"));
    // the bright cell: viridis' top is yellow (red and green high, blue low)
    let cell = bbox(w, &rgb, |c| c[0] > 200 && c[1] > 200 && c[2] < 80).expect("bright cell");
    let legend_row = cell[3] + 60;
    let dot = bbox(w, &rgb, red).expect("a red mark");
    // the mark is in that cell (the legend's dot lies below the map: left out)
    let in_cell = bbox(w, &rgb[..(legend_row * w) as usize], red).expect("mark in the map");
    assert!(
        in_cell[0] > cell[0]
            && in_cell[2] < cell[2]
            && in_cell[1] > cell[1]
            && in_cell[3] < cell[3],
        "mark {in_cell:?} outside the cell {cell:?}"
    );
    assert!(dot[3] > in_cell[3], "no legend dot below the map");
    let svg = std::fs::read_to_string(d.join("marked.svg")).unwrap();
    assert!(svg.contains(UNSTEADY_LEGEND), "legend missing from the SVG");
    let (w, _, rgb) = png_rgb(&d.join("plain.png"));
    assert!(
        bbox(w, &rgb, red).is_none(),
        "a red mark on a map with none"
    );
    let svg = std::fs::read_to_string(d.join("plain.svg")).unwrap();
    assert!(!svg.contains(UNSTEADY_LEGEND));
}

#[test]
fn line_plot_has_legend_labels_and_curves() {
    let d = dir("lines");
    let series = (0..2)
        .map(|k| Series {
            name: format!("set{k}"),
            points: (0..50)
                .map(|i| (i as f64 * 0.05, (i as f64 * 0.2 + k as f64).sin()))
                .collect(),
            style: if k == 0 {
                SeriesStyle::Line
            } else {
                SeriesStyle::Dashed
            },
            colour: k,
        })
        .collect();
    save(
        &d.join("curves"),
        &LinePlot {
            title: "curves".into(),
            x_label: "Omega".into(),
            y_label: "RMS u1'".into(),
            series,
            markers: vec![(1.0, "I".into())],
            y_range: None,
        },
    )
    .unwrap();
    let (w, h, colours) = png_facts(&d.join("curves.png"));
    assert_eq!((w, h), FIGURE_SIZE);
    assert!(colours > 10);
    let svg = std::fs::read_to_string(d.join("curves.svg")).unwrap();
    assert_eq!(svg_size(&svg), FIGURE_SIZE);
    assert!(svg.contains("set0") && svg.contains("set1") && svg.contains("RMS u1"));
    assert!(svg.matches("<polyline").count() + svg.matches("<path").count() >= 2);
}

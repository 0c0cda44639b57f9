//! Plot files are valid PNG and SVG of the stated size with data drawn in them.
#![cfg(feature = "plot")]

use std::path::PathBuf;

use gearphase::plot::{FIGURE_SIZE, HeatMap, LinePlot, Series, SeriesStyle, save};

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

//! What the design tests share: the small search they run and the output files they compare.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;

/// A small search: 13 sets of ratio 1.5 +- 0.5 %, teeth 17-24, 5 band points x 8 phases.
pub const SEARCH: [&str; 16] = [
    "design",
    "--ratio",
    "1.5",
    "--ratio-tol",
    "0.005",
    "--teeth-min",
    "17",
    "--teeth-max",
    "24",
    "--omega",
    "0.6:1.0:5",
    "--phase-points",
    "8",
    "--top",
    "5",
    "-q",
];

/// Every output file in `dir` by name: no hidden files, part files, journals or job logs.
pub fn outputs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?.to_string();
            let skip = name.starts_with('.')
                || name.starts_with("part-")
                || name.ends_with(".partial")
                || name.ends_with(".out");
            (!skip).then(|| (name, std::fs::read(&p).unwrap()))
        })
        .collect()
}

/// Assert that `a` and `b` hold the same output files, byte for byte, a table, a report and
/// figures among them.
pub fn assert_same_outputs(a: &Path, b: &Path) {
    let (x, y) = (outputs(a), outputs(b));
    assert_eq!(
        x.keys().collect::<Vec<_>>(),
        y.keys().collect::<Vec<_>>(),
        "{} vs {}",
        a.display(),
        b.display()
    );
    for (name, bytes) in &x {
        assert!(
            bytes == &y[name],
            "{name} differs: {} vs {}",
            a.display(),
            b.display()
        );
    }
    assert!(x.contains_key("designs.csv") && x.contains_key("report.md"));
    assert!(x.keys().any(|k| k.ends_with(".png")) && x.keys().any(|k| k.ends_with(".svg")));
}

//! The library's layers as its sources draw them: every `crate::` path in a top-level module's
//! code (its file and its folder, tests left out) is an edge of the module graph, which must
//! have no cycle (docs/design.md, "Layers").

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Names the crate root re-exports, and the module each comes from.
const ROOT_REEXPORTS: [(&str, &str); 8] = [
    ("Error", "error"),
    ("Result", "error"),
    ("Model", "model"),
    ("GearTrainParams", "params"),
    ("OperatingPoint", "solve"),
    ("SolveSettings", "solve"),
    ("Batch", "solve"),
    ("steady_state", "steady"),
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The library's top-level modules: `src/NAME.rs` or `src/NAME/`, the binary's `cli` apart.
fn modules() -> BTreeSet<String> {
    std::fs::read_dir(src())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let stem = p.file_stem()?.to_str()?.to_string();
            let module = p.is_dir() || p.extension().is_some_and(|x| x == "rs");
            (module && !["lib", "main", "cli"].contains(&stem.as_str())).then_some(stem)
        })
        .collect()
}

/// The `.rs` files of module `m`.
fn files(m: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let file = src().join(format!("{m}.rs"));
    if file.exists() {
        out.push(file);
    }
    let mut dirs = vec![src().join(m)];
    while let Some(d) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out
}

/// The modules `code` names through `crate::` (`crate::a::b`, `crate::{a, b::c}`,
/// `$crate::a`), root re-exports mapped to their module.
fn named(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            group[..end].split(',').collect()
        } else {
            vec![rest]
        };
        for n in names {
            let first: String = n
                .trim()
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let module = ROOT_REEXPORTS
                .iter()
                .find(|(name, _)| *name == first)
                .map_or(first.clone(), |(_, m)| m.to_string());
            out.push(module);
        }
    }
    out
}

/// Module -> the modules its code (not its tests, not its comments) uses.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mods = modules();
    mods.iter()
        .map(|m| {
            let mut deps = BTreeSet::new();
            for f in files(m) {
                let text = std::fs::read_to_string(&f).unwrap();
                for line in text.lines() {
                    if line.trim_start().starts_with("#[cfg(test)]") {
                        break;
                    }
                    let code = line.split("//").next().unwrap_or("");
                    deps.extend(
                        named(code)
                            .into_iter()
                            .filter(|d| mods.contains(d) && d != m),
                    );
                }
            }
            (m.clone(), deps)
        })
        .collect()
}

/// A cycle of `g` as the path `a -> b -> ... -> a`, if there is one (depth-first search).
fn cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        Open,
        Done,
    }
    fn visit(
        v: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        marks: &mut BTreeMap<String, Mark>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match marks.get(v) {
            Some(Mark::Done) => return None,
            Some(Mark::Open) => {
                let at = path.iter().position(|p| p == v).unwrap();
                let mut c = path[at..].to_vec();
                c.push(v.to_string());
                return Some(c);
            }
            None => {}
        }
        marks.insert(v.to_string(), Mark::Open);
        path.push(v.to_string());
        for w in &g[v] {
            if let Some(c) = visit(w, g, marks, path) {
                return Some(c);
            }
        }
        path.pop();
        marks.insert(v.to_string(), Mark::Done);
        None
    }
    let mut marks = BTreeMap::new();
    g.keys()
        .find_map(|v| visit(v, g, &mut marks, &mut Vec::new()))
}

#[test]
fn the_top_level_modules_import_each_other_without_a_cycle() {
    let g = graph();
    assert!(g.len() > 10, "modules found: {:?}", g.keys());
    if let Some(c) = cycle(&g) {
        let edges: Vec<String> = g
            .iter()
            .map(|(m, d)| format!("{m} -> {}", d.iter().cloned().collect::<Vec<_>>().join(" ")))
            .collect();
        panic!("import cycle {}\n{}", c.join(" -> "), edges.join("\n"));
    }
}

/// The layers the design names, in the order data flows: nothing below imports what is above.
#[test]
fn the_documented_layers_hold() {
    let g = graph();
    let below = |m: &str, others: &[&str]| {
        for o in others {
            assert!(!g[m].contains(*o), "{m} imports {o}: {:?}", g[m]);
        }
    };
    below("model", &["solve", "measure", "orbit", "steady", "sweep"]);
    below(
        "stiffness",
        &["model", "solve", "measure", "steady", "sweep"],
    );
    below("solve", &["measure", "orbit", "steady", "sweep"]);
    below("measure", &["orbit", "steady", "sweep"]);
    below("orbit", &["steady", "sweep", "design"]);
    below("steady", &["sweep", "design"]);
    below("sweep", &["design"]);
    below("io", &["measure", "model", "solve", "sweep"]);
}

/// The reader itself: a cycle planted in a hand-made graph is found, and the paths in grouped
/// imports and root re-exports are read.
#[test]
fn the_reader_finds_cycles_and_grouped_paths() {
    assert_eq!(
        named("use crate::{error::Error, Model, solve::x};"),
        ["error", "model", "solve"]
    );
    assert_eq!(named("$crate::spelling::spelled!"), ["spelling"]);
    let g: BTreeMap<String, BTreeSet<String>> = [("a", "b"), ("b", "c"), ("c", "a"), ("d", "a")]
        .iter()
        .map(|(m, d)| (m.to_string(), [d.to_string()].into()))
        .collect();
    let c = cycle(&g).unwrap();
    assert_eq!(c.first(), c.last());
    assert_eq!(c.len(), 4);
    let mut acyclic = g.clone();
    acyclic.get_mut("c").unwrap().clear();
    assert!(cycle(&acyclic).is_none());
}

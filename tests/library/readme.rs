//! The README and the hand-written docs cite only what a clone has: every relative link and
//! every repository path they name exists, none names the project's private specification or
//! a machine's absolute path, and the README stays short enough to read first.

use std::fs;
use std::path::{Path, PathBuf};

/// The README's size limit (issue 15: "at most about 12 KB").
const README_MAX_BYTES: usize = 12 * 1024;

/// Top-level folders whose paths the docs cite; a word starting with one is checked.
const REPO_DIRS: [&str; 8] = [
    "docs/",
    "src/",
    "tests/",
    "scripts/",
    "assets/",
    "benches/",
    "examples/",
    ".ci/",
];

/// Written by `gearphase compare` (docs/paper-compare/README.md says which of their links are
/// not kept); kept current by tests/docs_figures.rs instead.
const GENERATED: [&str; 2] = [
    "docs/paper-compare/report.md",
    "docs/paper-compare/phase_table.md",
];

/// Strings a clone cannot resolve: the private specification, its folder, machine paths.
const FORBIDDEN: [&str; 7] = [
    "MODEL.md", "shared/", "/work/", "/home/", "/root/", "/Users/", "C:\\",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every hand-written .md under docs/, as paths relative to the root.
fn documents() -> Vec<String> {
    let mut docs = vec!["README.md".to_string()];
    let mut stack = vec![root().join("docs")];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(&dir).expect("docs/ is readable") {
            let path = entry.expect("a docs/ entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "md") {
                let rel = path
                    .strip_prefix(root())
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                if !GENERATED.contains(&rel.as_str()) {
                    docs.push(rel);
                }
            }
        }
    }
    docs.sort();
    docs
}

/// Targets of inline links and images `[text](target)`, without their `#anchor`, skipping
/// web addresses and links to an anchor of the same page.
fn link_targets(text: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("](") {
        rest = &rest[at + 2..];
        let end = rest.find(')').unwrap_or(rest.len());
        let target = rest[..end].split_whitespace().next().unwrap_or("");
        let target = target.trim_start_matches('<').trim_end_matches('>');
        let path = target.split('#').next().unwrap_or("");
        let external = path.contains("://") || path.starts_with("mailto:");
        if !path.is_empty() && !external {
            targets.push(path.to_string());
        }
    }
    targets
}

/// Words that name a repository path (`src/...`, `docs/x.md`, ...), in code or in prose,
/// trimmed of the punctuation around them. Placeholders (`SET`, `*`, `...`, `<`) are skipped.
fn repo_paths(text: &str) -> Vec<String> {
    let edge = |c: char| "`'\"()[]{},;:.!?*".contains(c);
    text.split(|c: char| c.is_whitespace() || c == '`' || c == '(' || c == '[')
        .filter(|word| !word.contains("...") && !word.contains(['*', '<', '>', '{', '|']))
        .map(|word| word.split('#').next().unwrap_or(""))
        .map(|word| word.trim_end_matches("'s").trim_matches(edge))
        .filter(|word| REPO_DIRS.iter().any(|dir| word.starts_with(dir)))
        .filter(|word| !word.contains("SET") && !word.contains("NAME"))
        .map(str::to_string)
        .collect()
}

fn read(rel: &str) -> String {
    fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn every_cited_file_exists() {
    let mut missing = Vec::new();
    for doc in documents() {
        let text = read(&doc);
        let dir = Path::new(&doc).parent().unwrap_or(Path::new(""));
        for target in link_targets(&text) {
            if !root().join(dir).join(&target).exists() {
                missing.push(format!("{doc}: link ({target})"));
            }
        }
        for path in repo_paths(&text) {
            if !root().join(&path).exists() {
                missing.push(format!("{doc}: path {path}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "cited but not in the repository:\n{}",
        missing.join("\n")
    );
}

#[test]
fn no_doc_cites_what_a_clone_lacks() {
    let mut found = Vec::new();
    for doc in documents() {
        for (n, line) in read(&doc).lines().enumerate() {
            for bad in FORBIDDEN.iter().filter(|bad| line.contains(*bad)) {
                found.push(format!("{doc}:{}: {bad}", n + 1));
            }
        }
    }
    assert!(found.is_empty(), "not in a clone:\n{}", found.join("\n"));
}

#[test]
fn the_readme_is_short() {
    let size = read("README.md").len();
    assert!(
        size <= README_MAX_BYTES,
        "README.md is {size} bytes, more than {README_MAX_BYTES}: move the depth to docs/"
    );
}

#[test]
fn the_checker_sees_links_and_paths() {
    let text = "See [the model](docs/model.md#units), ![map](map.png), [web](https://x.org),\n\
                `tests/oracle.rs`, (src/solve/exact/) and `map_SET.csv`, `src/...`.";
    assert_eq!(link_targets(text), ["docs/model.md", "map.png"]);
    assert_eq!(
        repo_paths(text),
        ["docs/model.md", "tests/oracle.rs", "src/solve/exact/"]
    );
}

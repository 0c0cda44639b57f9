//! `compare --out DIR` and `design --out DIR` write many files into DIR: an input that lies
//! there is refused, naming both, before anything is written (issue 25: a preset named
//! `report.md` in DIR was replaced by the report).

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

#[test]
fn an_input_in_the_output_directory_is_refused_and_left_as_it_was() {
    let dir = std::env::temp_dir().join(format!("gearphase-outdir-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sets")).unwrap();
    let preset = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets/ratio1.toml"),
    )
    .unwrap();
    let inside = dir.join("report.md");
    std::fs::write(&inside, &preset).unwrap();
    let (d, p) = (dir.to_str().unwrap(), inside.to_str().unwrap());
    let grid = ["--omega", "0.6:0.8:3", "--phase", "full:4"];
    for args in [
        vec![
            "compare",
            "--preset",
            p,
            "--preset",
            "ratio3",
            "--out",
            d,
            "--omega",
            "0.6:0.8:3",
        ],
        vec![
            "design",
            "--ratio",
            "4",
            "--preset",
            p,
            "--out",
            d,
            "--omega",
            "0.6:0.8:3",
        ],
    ] {
        let o = Command::new(BIN).args(&args).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(
            e.contains("invalid --preset") && e.contains("it lies in --out"),
            "{e}"
        );
        assert_eq!(
            std::fs::read_to_string(&inside).unwrap(),
            preset,
            "{args:?}"
        );
    }
    // the same preset in a folder of its own is an input like any other
    let apart = dir.join("sets").join("mine.toml");
    std::fs::write(&apart, &preset).unwrap();
    let o = Command::new(BIN)
        .args([
            "compare",
            "--preset",
            apart.to_str().unwrap(),
            "--preset",
            "ratio3",
        ])
        .args(["--out", dir.join("out").to_str().unwrap()])
        .args(grid)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

//! The input edges of issue 16, through the binary: extreme but finite values, memory a run
//! would need, numbers in messages, and preset files. Every run has a deadline, so a hang fails
//! the test instead of stalling the suite.

use crate::edges_support::{run, scratch};

/// Extreme but finite gear-set values are refused by name instead of hanging, panicking or
/// printing NaN; so are combinations of in-range values whose derived model is ill conditioned.
#[test]
fn extreme_finite_inputs_are_refused_by_name() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["simulate", "--module-mm", "1e300"],
            &["module_mm", "1e300"],
        ),
        (&["theory", "--module-mm", "1e300"], &["module_mm"]),
        (&["theory", "--module-mm", "1e-300"], &["module_mm"]),
        (
            &["simulate", "--face-width-mm", "1e300"],
            &["face_width_mm"],
        ),
        (&["simulate", "--density", "1e-300"], &["density"]),
        (
            &["simulate", "--shaft-length-mm", "1e-10"],
            &["shaft_length_mm"],
        ),
        (
            &["simulate", "--shaft-diameter-mm", "1e-80"],
            &["shaft_diameter_mm"],
        ),
        (&["theory", "--kt", "1e-300"], &["kt"]),
        (
            &["simulate", "--inertia", "1e300,1e300,1e300,1e300"],
            &["inertia"],
        ),
        (
            &["simulate", "--youngs-modulus-pa", "1e300"],
            &["youngs_modulus_pa"],
        ),
        (
            &["simulate", "--te-amplitude-mm", "1e300"],
            &["te_amplitude_mm"],
        ),
        (
            &["simulate", "--omega", "1e-300"],
            &["omega", "larger Omega"],
        ),
        (&["simulate", "--omega", "1e300"], &["omega"]),
        (&["orbit", "--omega", "1e-300"], &["omega"]),
        // each in range, together a shaft a million times stiffer than the meshes
        (
            &["simulate", "--ks", "1e12"],
            &["natural frequency", "shaft", "too stiff"],
        ),
        (
            &["simulate", "--inertia", "1e-3,1e-3,1e-3,1e-20"],
            &["natural frequency", "stage-II mesh"],
        ),
        // a load that deflects the teeth by 1e5 half backlashes
        (
            &["simulate", "--kt", "1e3"],
            &["static deflection", "--backlash-mm"],
        ),
    ];
    for (args, needles) in cases {
        let r = run(args);
        r.assert_refused(needles);
        assert!(r.non_finite_output().is_none(), "{args:?}: {}", r.stdout);
    }
}

/// Options that size memory are priced before anything is allocated, and refused above the
/// limit with the option that raises it.
#[test]
fn memory_a_run_would_need_is_refused_up_front() {
    // over the memory limit, which --force does not lift (the run would abort on allocation)
    let r = run(&["phase-sweep", "--omega", "0.8", "--points", "100000000"]);
    r.assert_refused(&["too large", "GiB", "GEARPHASE_MEMORY_LIMIT_GIB"]);
    let r = run(&["phase-sweep", "--omega", "0.8", "--points", "4000000000"]);
    r.assert_refused(&["too large", "GEARPHASE_MEMORY_LIMIT_GIB"]);
    assert!(!r.stderr.contains("--force"), "{}", r.stderr);
    let r = run(&["simulate", "--record-cycles", "100000"]);
    r.assert_refused(&["GiB", "--record-cycles", "GEARPHASE_MEMORY_LIMIT_GIB"]);
    let r = run(&["simulate", "--record-cycles", "1000000000"]);
    r.assert_refused(&["--record-cycles"]);
    let d = scratch("sized");
    let out = d.to_str().unwrap();
    let r = run(&["response", "--record-cycles", "1000000000", "--out", out]);
    r.assert_refused(&["--record-cycles"]);
    // options that sized a table or a loop without bound
    let r = run(&["spectrum", "--max-order", "4000000000", "--out", out]);
    r.assert_refused(&["--max-order", "Nyquist"]);
    let r = run(&["orbit", "--period-multiple", "100000"]);
    r.assert_refused(&["period_multiple", "1024"]);
    let plot = d.join("b.png");
    let r = run(&[
        "branch",
        "--omega",
        "0.8:0.9",
        "--sweep-points",
        "4000000000",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    r.assert_refused(&["--sweep-points"]);
    let _ = std::fs::remove_dir_all(&d);
    for r in [
        run(&["phase-sweep", "--omega", "0.8", "--points", "4000000000"]),
        run(&["simulate", "--record-cycles", "1000000000"]),
    ] {
        assert!(
            r.elapsed.as_secs() < 10,
            "{:?} took {:?}",
            r.args,
            r.elapsed
        );
    }
}

/// Numbers in messages are in exponent form when large or small, and no estimate of an
/// unbounded time comes before a refusal.
#[test]
fn numbers_in_messages_are_short() {
    for args in [
        // refused before the fix too, with 300 digits
        &["sweep", "--omega", "0.1:1e-300:3", "--phase", "0"][..],
        &["branch", "--omega", "0.8:0.9", "--max-step", "1e-300"],
        &["sweep", "--omega", "1e-300", "--phase", "0"],
        &["simulate", "--module-mm", "1e300"],
        &["simulate", "--module-mm", "1e-300"],
        &["simulate", "--omega", "1e-300"],
        &["simulate", "--ks", "1e12"],
    ] {
        let r = run(args);
        assert_eq!(r.code, Some(1), "{args:?}: {}", r.stderr);
        let longest = r
            .stderr
            .split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .map(str::len)
            .max()
            .unwrap_or(0);
        assert!(
            longest <= 20,
            "{args:?}: a number of {longest} characters: {}",
            r.stderr
        );
        assert!(!r.stderr.contains("inf days"), "{args:?}: {}", r.stderr);
        assert!(!r.stderr.contains("note:"), "{args:?}: {}", r.stderr);
    }
}

/// A preset file says exactly what it means: arrays of one item per stage or gear, at least one
/// key, and a regular file (a FIFO is refused at once, not read).
#[test]
fn preset_files_are_strict() {
    let d = scratch("presets");
    let write = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let cases = [
        (
            write("long.toml", "backlash_mm = [0.05, 0.05, 0.05]\n"),
            "backlash_mm",
        ),
        (
            write("string.toml", "backlash_mm = [0.05, 0.05, \"x\"]\n"),
            "backlash_mm",
        ),
        (
            write("te.toml", "te_amplitude_mm = [0.0]\n"),
            "te_amplitude_mm",
        ),
        (write("kt.toml", "kt = [2e8, 2e8, 2e8]\n"), "kt"),
        (
            write("inertia.toml", "inertia = [1e-4, 1e-4, 1e-4, 1e-4, 1e-4]\n"),
            "inertia",
        ),
        (write("empty.toml", ""), "no settings"),
        (write("comments.toml", "# nothing here\n\n"), "no settings"),
        ("/dev/null".to_string(), "regular"),
        (d.to_str().unwrap().to_string() + "/", "directory"),
    ];
    for (path, needle) in &cases {
        run(&["theory", "--preset", path]).assert_refused(&[needle]);
    }
    let fifo = d.join("fifo.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.map(|s| s.success()).unwrap_or(false) {
        let r = run(&["theory", "--preset", fifo.to_str().unwrap()]);
        r.assert_refused(&["regular"]);
        assert!(
            r.elapsed.as_secs() < 10,
            "the FIFO blocked for {:?}",
            r.elapsed
        );
    }
    // a strict file that says what it means still loads
    let good = write(
        "good.toml",
        "teeth = [12, 24, 12, 24]\nbacklash_mm = [0.05, 0.04]\ninertia = [2.6e-5, 4.1e-4, 2.6e-5, 4.1e-4]\n",
    );
    let r = run(&["theory", "--preset", &good]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let _ = std::fs::remove_dir_all(&d);
}

/// The smaller edges of issue 25: a bounded `--repeat`, a memory limit that is a number, both
/// ends of the tooth range as usage errors, plot extensions in any case, a help that cannot be
/// written.
#[test]
fn the_smaller_edges_are_refused_or_accepted_by_rule() {
    for r in ["0", "100000000"] {
        run(&["bench", "--repeat", r]).assert_refused(&["--repeat", "from 1 to 100"]);
    }
    for bad in ["0", "nan", "-1", "lots"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearphase"))
            .args(["-q", "simulate", "--omega", "0.8"])
            .env("GEARPHASE_MEMORY_LIMIT_GIB", bad)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{bad}: {err}");
        assert!(
            err.contains("GEARPHASE_MEMORY_LIMIT_GIB") && err.contains("> 0"),
            "{err}"
        );
    }
    for teeth in ["4,24,12,24", "10001,24,12,24"] {
        let r = run(&["simulate", "--teeth", teeth]);
        assert_eq!(
            r.code,
            Some(2),
            "{teeth}: both ends are usage errors: {}",
            r.stderr
        );
        assert!(r.stderr.contains("from 5 to 10000"), "{}", r.stderr);
    }
    let dir = scratch("plot-case");
    let png = dir.join("k.PNG");
    let r = run(&["-q", "stiffness", "--plot", png.to_str().unwrap()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG", "a PNG by its upper-case extension");
    std::fs::remove_dir_all(&dir).unwrap();
    let full = std::fs::File::create("/dev/full").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .arg("--help")
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "a help lost to a full disk is an error"
    );
}

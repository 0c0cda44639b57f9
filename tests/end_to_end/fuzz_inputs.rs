//! Fuzzing the inputs (issue 16): the command line's numeric options through the binary, and
//! the preset loader in process. Whatever comes in, nothing panics, nothing outlives its
//! deadline, and nothing non-finite is printed or accepted. Fixed seeds and bounded case counts
//! keep the whole file well under a minute in release.

use std::path::Path;
use std::time::Duration;

use gearphase::report::Theory;
use gearphase::{GearTrainParams, Model};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

use crate::edges_support::run_with;

/// Options of the gear set (every subcommand but `compare` takes them) and the values they take.
const PARAM_OPTIONS: &[&str] = &[
    "--module-mm",
    "--face-width-mm",
    "--pressure-angle-deg",
    "--addendum-coeff",
    "--clearance-coeff",
    "--torque",
    "--backlash-mm",
    "--zeta-m",
    "--zeta-s",
    "--shaft-diameter-mm",
    "--shaft-length-mm",
    "--ks",
    "--kt",
    "--te-amplitude-mm",
    "--youngs-modulus-pa",
    "--poisson",
    "--density",
    "--inertia",
];

/// Values a careful or hostile user types: the edges, and any magnitude in between.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "0",
            "-1",
            "1e-300",
            "1e300",
            "nan",
            "inf",
            "-inf",
            "1e-80",
            "1e10",
            "4e9",
            "-0",
            "5e-324",
            "1.7976931348623157e308",
        ])
        .prop_map(str::to_string),
        (any::<bool>(), -320.0f64..320.0).prop_map(|(neg, e)| {
            let v = 10f64.powf(e);
            format!("{}{v:e}", if neg { "-" } else { "" })
        }),
        (0.0f64..1000.0).prop_map(|v| format!("{v}")),
    ]
}

/// One option's value, or a list of them where the option takes one.
fn option_value(option: &str, v: &str) -> String {
    match option {
        "--inertia" => format!("2.6e-5,4.1e-4,2.6e-5,{v}"),
        "--backlash-mm" | "--kt" | "--te-amplitude-mm" => format!("{v},{v}"),
        _ => v.to_string(),
    }
}

/// A short solve so that every accepted value runs to the end in well under a second.
const QUICK: &[&str] = &[
    "--transient-cycles",
    "4",
    "--record-cycles",
    "2",
    "--samples-per-cycle",
    "64",
];

fn check_run(args: &[&str]) -> Result<(), TestCaseError> {
    let r = run_with(args, Duration::from_secs(20));
    prop_assert!(!r.hung(), "{args:?} ran past 20 s");
    prop_assert!(!r.panicked(), "{args:?} panicked: {}", r.stderr);
    prop_assert!(
        matches!(r.code, Some(0) | Some(1) | Some(2)),
        "{args:?} exited {:?}: {}",
        r.code,
        r.stderr
    );
    prop_assert!(
        r.non_finite_output().is_none(),
        "{args:?} printed {:?} (exit {:?}): {}",
        r.non_finite_output(),
        r.code,
        r.stdout
    );
    if r.code == Some(1) {
        prop_assert_eq!(r.errors().len(), 1, "{:?}: {}", args, r.stderr);
    }
    Ok(())
}

fn runner(cases: u32, seed: u64) -> TestRunner {
    TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        // a failing case may be a hang of 20 s: shrink a little, not for an hour
        max_shrink_iters: 8,
        ..Config::default()
    })
}

/// Gear-set options through `theory` and a short `simulate`.
#[test]
fn numeric_gear_set_options_never_panic_hang_or_print_non_finite() {
    let strategy = (prop::sample::select(PARAM_OPTIONS), value(), any::<bool>());
    runner(300, 16)
        .run(&strategy, |(option, v, simulate)| {
            let v = option_value(option, &v);
            let mut args = vec![if simulate { "simulate" } else { "theory" }, option, &v];
            if simulate {
                args.extend_from_slice(QUICK);
            }
            check_run(&args)
        })
        .unwrap();
}

/// The operating point and the solver's and sweeps' own numeric options.
#[test]
fn numeric_run_options_never_panic_hang_or_print_non_finite() {
    let cases: &[(&[&str], &str)] = &[
        (&["simulate"], "--omega"),
        (&["simulate"], "--phase"),
        (&["simulate"], "--record-cycles"),
        (&["simulate"], "--transient-cycles"),
        (&["simulate"], "--samples-per-cycle"),
        (&["simulate", "--engine", "rk"], "--steps-per-cycle"),
        (&["phase-sweep", "--omega", "0.8"], "--points"),
        (
            &["phase-sweep", "--omega", "0.8", "--points", "3"],
            "--tolerance",
        ),
        (&["orbit"], "--omega"),
        (&["orbit"], "--period-multiple"),
        (&["sweep", "--phase", "0"], "--omega"),
        (&["sweep", "--omega", "0.8"], "--phase"),
        (
            &[
                "sweep",
                "--omega",
                "0.8",
                "--phase",
                "0",
                "--initial-states",
                "2",
            ],
            "--distinct-rms",
        ),
        (&["branch", "--omega", "0.8:0.9"], "--max-step"),
        (&["branch", "--omega", "0.8:0.9"], "--max-points"),
    ];
    let strategy = (prop::sample::select(cases), value());
    runner(300, 61)
        .run(&strategy, |((head, option), v)| {
            // Omega small enough to be allowed but slow is not what this checks: the refusal
            // of the too small ones is (edges_input.rs covers the bound itself)
            if option == "--omega"
                && let Ok(w) = v.parse::<f64>()
            {
                prop_assume!(!(1e-7..1e-2).contains(&w));
            }
            let mut args: Vec<&str> = head.to_vec();
            args.push(option);
            args.push(&v);
            args.extend_from_slice(QUICK);
            check_run(&args)
        })
        .unwrap();
}

/// Preset text: keys from defaults.toml with values of any type, magnitude and length. A
/// preset that loads and builds a model has only finite derived quantities.
#[test]
fn preset_loader_never_panics_nor_accepts_non_finite() {
    let keys = vec![
        "name",
        "teeth",
        "module_mm",
        "pressure_angle_deg",
        "face_width_mm",
        "addendum_coeff",
        "clearance_coeff",
        "youngs_modulus_pa",
        "poisson",
        "density",
        "torque_out_nm",
        "backlash_mm",
        "shaft_diameter_mm",
        "shaft_length_mm",
        "shaft_stiffness",
        "zeta_m",
        "zeta_s",
        "stiffness",
        "kt",
        "inertia",
        "te_amplitude_mm",
        "contact_ratio",
        "bogus",
    ];
    let scalar = prop_oneof![
        value(),
        (5u32..200).prop_map(|z| z.to_string()),
        Just("\"x\"".to_string()),
        Just("true".to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
    ];
    let item = prop_oneof![
        scalar.clone(),
        prop::collection::vec(scalar, 0..6).prop_map(|v| format!("[{}]", v.join(", "))),
    ];
    let file = prop::collection::vec((prop::sample::select(keys), item), 0..6);
    runner(5000, 4)
        .run(&file, |entries| {
            let text: String = entries
                .iter()
                .map(|(k, v)| format!("{k} = {v}\n"))
                .collect();
            let Ok(params) = GearTrainParams::from_toml(&text, Path::new("fuzz.toml")) else {
                return Ok(());
            };
            prop_assert!(!text.trim().is_empty(), "an empty preset loaded");
            let Ok(model) = Model::new(&params) else {
                return Ok(());
            };
            let t = serde_json::to_value(Theory::new(&model)).unwrap();
            prop_assert!(all_finite(&t), "{text}: {t}");
            prop_assert!(model.static_state().iter().all(|v| v.is_finite()), "{text}");
            prop_assert!(model.fastest_rate().is_finite(), "{text}");
            Ok(())
        })
        .unwrap();
}

/// Every number in `v` finite: serde_json writes NaN and infinities as null, and the theory
/// report has no optional field that would be null.
fn all_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => false,
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_finite),
        serde_json::Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

//! What `gearphase branch` writes: the readable summary, the JSON and the CSV, each point and
//! bifurcation with Omega, the input speed and the mesh frequency.

use serde::Serialize;

use gearphase::provenance::Provenance;

use gearphase::Model;
use gearphase::measure::Impact;
use gearphase::orbit::continuation::{
    Bifurcation, Branch, BranchEnd, BranchPoint, BranchSettings, Parameter, Short,
};
use gearphase::units::Units;

use super::Found;
use crate::cli::sig;

#[derive(Serialize)]
struct PointOut {
    omega: f64,
    input_rpm: f64,
    mesh_hz: f64,
    phase: f64,
    state: [f64; 6],
    rms_u1_dot: f64,
    rms_u3_dot: f64,
    stable: bool,
    max_multiplier: f64,
    impact: [Impact; 2],
    period_mesh_cycles: u32,
    residual: f64,
}

#[derive(Serialize)]
struct BifurcationOut {
    kind: &'static str,
    omega: f64,
    input_rpm: f64,
    mesh_hz: f64,
    phase: f64,
    rms_u1_dot: f64,
    state: [f64; 6],
    /// `[re, im]` of the multiplier nearest the unit circle (of a fold: nearest +1).
    multiplier: [f64; 2],
    parameter_turns: bool,
    stepped_over: bool,
}

#[derive(Serialize)]
struct BranchOut {
    parameter: Parameter,
    period_multiple: u32,
    /// Where a restarted branch started from marching (absent for the others).
    #[serde(skip_serializing_if = "Option::is_none")]
    restarted_at: Option<f64>,
    /// Where and why it stopped, in words.
    end: String,
    /// The cause alone: `reached end`, `retraced`, `grazing not passable`, ...
    end_cause: &'static str,
    /// The parameter where it stopped short of the range's end (absent at the end).
    #[serde(skip_serializing_if = "Option::is_none")]
    end_at: Option<f64>,
    points: Vec<PointOut>,
    bifurcations: Vec<BifurcationOut>,
}

#[derive(Serialize)]
struct Output {
    #[serde(flatten)]
    main: BranchOut,
    /// The branches from marching past where the one before stopped short of the range's end.
    restarted: Vec<BranchOut>,
    /// Why no further branch covers the rest of the range, when the last stops short of it.
    #[serde(skip_serializing_if = "Option::is_none")]
    uncovered: Option<String>,
    switched: Vec<BranchOut>,
    /// The scales of the physical units (docs/units.md).
    units: Units,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: Provenance,
    warnings: Vec<String>,
}

fn point_out(p: &BranchPoint, u: &Units) -> PointOut {
    PointOut {
        omega: p.point.omega,
        input_rpm: u.input_rpm(p.point.omega),
        mesh_hz: u.mesh_hz(p.point.omega),
        phase: p.point.phase(),
        state: p.orbit.state,
        rms_u1_dot: p.rms[0],
        rms_u3_dot: p.rms[1],
        stable: p.stable(),
        max_multiplier: p.max_multiplier(),
        impact: p.impact.to_array().expect("two stages"),
        period_mesh_cycles: p.orbit.period_cycles,
        residual: p.orbit.residual,
    }
}

fn bifurcation_out(b: &Bifurcation, u: &Units) -> BifurcationOut {
    let omega = b.point.point.omega;
    BifurcationOut {
        kind: b.kind.name(),
        omega,
        input_rpm: u.input_rpm(omega),
        mesh_hz: u.mesh_hz(omega),
        phase: b.point.point.phase(),
        rms_u1_dot: b.point.rms[0],
        state: b.point.orbit.state,
        multiplier: [b.multiplier.re, b.multiplier.im],
        parameter_turns: b.parameter_turns,
        stepped_over: b.stepped_over,
    }
}

fn branch_out(b: &Branch, u: &Units) -> BranchOut {
    BranchOut {
        parameter: b.parameter,
        period_multiple: b.period_multiple,
        restarted_at: b.restarted_at,
        end: end_text(&b.end),
        end_cause: b.end.cause(),
        end_at: b.end.at(),
        points: b.points.iter().map(|p| point_out(p, u)).collect(),
        bifurcations: b
            .bifurcations
            .iter()
            .map(|f| bifurcation_out(f, u))
            .collect(),
    }
}

pub fn print_json(model: &Model, found: &Found, run: Provenance) -> anyhow::Result<()> {
    let u = Units::of(model);
    let (main, restarted) = found.covering.split_first().expect("the first branch");
    crate::cli::print_json(&Output {
        main: branch_out(main, &u),
        restarted: restarted.iter().map(|b| branch_out(b, &u)).collect(),
        uncovered: found.short.as_ref().map(short_text),
        switched: found.switched.iter().map(|b| branch_out(b, &u)).collect(),
        units: u,
        run,
        warnings: model.warnings.iter().map(|w| w.message.clone()).collect(),
    })
}

/// Why the covering of a range stops short of its end, e.g. `not covered beyond 2.08: 8
/// branches restarted already`.
pub fn short_text(s: &Short) -> String {
    match s {
        Short::Restarts { from } => format!(
            "not covered beyond {}: {} branches restarted from marching already",
            sig(*from),
            BranchSettings::default().max_restarts
        ),
        Short::Points { from } => format!(
            "not covered beyond {}: the branches' point budget is spent",
            sig(*from)
        ),
        Short::NoOrbit { from, to } => format!(
            "not covered beyond {}: marching reaches no orbit that shooting and continuation \
             take up from there to {}",
            sig(*from),
            sig(*to)
        ),
    }
}

/// Where and why a branch stopped, e.g. `step below minimum at 0.0939: the corrector ...`.
pub fn end_text(e: &BranchEnd) -> String {
    let cause = e.cause();
    let Some(at) = e.at() else {
        return cause.to_string();
    };
    let detail = match e {
        BranchEnd::Retraced { onto, .. } => format!(" (onto its stretch at {})", sig(*onto)),
        BranchEnd::GrazingNotPassable { why, .. } | BranchEnd::StepTooSmall { why, .. } => {
            format!(": {why}")
        }
        BranchEnd::PointLimit { .. } => " (--max-points)".into(),
        BranchEnd::StateLimit { .. } => " (the amplitude grew 100-fold)".into(),
        BranchEnd::Rejoined { .. } => " (the period-k branch)".into(),
        _ => String::new(),
    };
    format!("{cause} at {}{detail}", sig(at))
}

/// How a branch of `found` came: `start` (the marched start), `restart` (from marching past
/// where the one before stopped), `switch` (at a period doubling).
fn origin(found: &Found, i: usize) -> &'static str {
    match i {
        0 => "start",
        i if i < found.covering.len() => "restart",
        _ => "switch",
    }
}

/// Every point of every branch (`branch` 0 the main one, then the restarted ones, then the
/// switched ones, as `origin` says), each located bifurcation as a row of its own after the
/// point it follows, named in `event`.
pub fn csv(model: &Model, found: &Found) -> String {
    let u = Units::of(model);
    let mut text = String::from(
        "branch,origin,period_multiple,event,stepped_over,omega,input_rpm,mesh_hz,phase,\
         rms_u1_dot,rms_u3_dot,stable,max_multiplier,impact_1,impact_2,period_mesh_cycles\n",
    );
    let row =
        |text: &mut String, i: usize, b: &Branch, event: &str, over: bool, p: &BranchPoint| {
            let w = p.point.omega;
            text.push_str(&format!(
                "{i},{},{},{event},{over},{w},{},{},{},{},{},{},{},{},{},{}\n",
                origin(found, i),
                b.period_multiple,
                u.input_rpm(w),
                u.mesh_hz(w),
                p.point.phase(),
                p.rms[0],
                p.rms[1],
                p.stable(),
                p.max_multiplier(),
                p.impact[0],
                p.impact[1],
                p.orbit.period_cycles
            ));
        };
    for (i, b) in found.all().into_iter().enumerate() {
        for (k, p) in b.points.iter().enumerate() {
            row(&mut text, i, b, "", false, p);
            for f in b.bifurcations.iter().filter(|f| f.after == k) {
                row(&mut text, i, b, f.kind.name(), f.stepped_over, &f.point);
            }
        }
    }
    text
}

/// Rows of the readable table at most (every n-th point, and every bifurcation).
const TABLE_ROWS: usize = 25;

pub fn print_summary(model: &Model, found: &Found, seconds: f64) {
    let u = Units::of(model);
    outln!(
        "gear set {} : z = {}",
        model.params.name,
        super::super::teeth_text(&model.teeth)
    );
    for (i, b) in found.all().into_iter().enumerate() {
        outln!();
        let what = match (origin(found, i), b.restarted_at) {
            ("restart", Some(q)) => format!("branch from marching at {}", at(b.parameter, q, &u)),
            ("switch", _) => "switched branch".to_string(),
            _ => "branch".to_string(),
        };
        outln!(
            "{what}: period {} system period{} in {}, {} points, ended: {}",
            b.period_multiple,
            if b.period_multiple == 1 { "" } else { "s" },
            b.parameter.name(),
            b.points.len(),
            ended(b, &u)
        );
        print_table(b, &u);
        print_bifurcations(b, &u);
    }
    if let Some(short) = &found.short {
        outln!();
        outln!("range {}", short_text(short));
    }
    outln!();
    outln!("computed in {seconds:.2} s");
}

/// The end, with the input speed and mesh frequency where an Omega branch stopped short.
fn ended(b: &Branch, u: &Units) -> String {
    let text = end_text(&b.end);
    match (b.parameter, b.end.at()) {
        (Parameter::Omega, Some(w)) => format!("{text} [Omega {}]", speeds(w, u)),
        _ => text,
    }
}

/// `Omega 0.8 = 43134 rpm, 8626.7 Hz mesh` or `phi 0.1`.
fn at(parameter: Parameter, p: f64, u: &Units) -> String {
    match parameter {
        Parameter::Omega => format!("Omega {}", speeds(p, u)),
        Parameter::Phase => format!("phi {}", sig(p)),
    }
}

/// `0.8 = 43134 rpm, 8626.7 Hz mesh`.
fn speeds(omega: f64, u: &Units) -> String {
    format!(
        "{} = {} rpm, {} Hz mesh",
        sig(omega),
        sig(u.input_rpm(omega)),
        sig(u.mesh_hz(omega))
    )
}

fn print_table(b: &Branch, u: &Units) {
    outln!(
        "  {:>10} {:>10} {:>11} {:>9} {:>11} {:>11} {:>6} {:>10}  impact I / II",
        "omega",
        "input rpm",
        "mesh Hz",
        "phase",
        "RMS u1'",
        "RMS u3'",
        "stable",
        "max |m|"
    );
    let every = b.points.len().div_ceil(TABLE_ROWS).max(1);
    let last = b.points.len().saturating_sub(1);
    for (i, p) in b.points.iter().enumerate() {
        if i % every != 0 && i != last {
            continue;
        }
        let w = p.point.omega;
        outln!(
            "  {:>10} {:>10} {:>11} {:>9} {:>11} {:>11} {:>6} {:>10}  {} / {}",
            sig(w),
            sig(u.input_rpm(w)),
            sig(u.mesh_hz(w)),
            sig(p.point.phase()),
            sig(p.rms[0]),
            sig(p.rms[1]),
            if p.stable() { "yes" } else { "no" },
            sig(p.max_multiplier()),
            p.impact[0],
            p.impact[1]
        );
    }
}

fn print_bifurcations(b: &Branch, u: &Units) {
    if b.bifurcations.is_empty() {
        outln!("  no bifurcations");
        return;
    }
    outln!("  bifurcations:");
    for f in &b.bifurcations {
        let m = f.multiplier;
        let notes = [
            (f.parameter_turns, "turns"),
            (f.stepped_over, "stepped over"),
        ]
        .iter()
        .filter(|(on, _)| *on)
        .map(|(_, w)| *w)
        .collect::<Vec<_>>()
        .join(", ");
        outln!(
            "  {:<16} omega {:>10} = {:>10} rpm {:>11} Hz  phase {:>9}  RMS u1' {:>10}  \
             multiplier {} {:+}i{}",
            f.kind.name(),
            sig(f.point.point.omega),
            sig(u.input_rpm(f.point.point.omega)),
            sig(u.mesh_hz(f.point.point.omega)),
            sig(f.point.point.phase()),
            sig(f.point.rms[0]),
            sig(m.re),
            sig(m.im),
            if notes.is_empty() {
                String::new()
            } else {
                format!("  ({notes})")
            }
        );
    }
}

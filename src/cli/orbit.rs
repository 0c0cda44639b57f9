//! `gearphase orbit`: the periodic orbit at one operating point by shooting, with its Floquet
//! multipliers and stability.

use anyhow::Context;
use clap::{Args, ValueEnum};
use serde::{Serialize, Serializer};

use gearphase::measure::Impact;
use gearphase::orbit::{OrbitSettings, PeriodMap, measure};
use gearphase::stage::{Keyed, PerStage, Stage};
use gearphase::{Model, steady_state};

use super::{ParamArgs, PointArgs, SolveArgs, note_long_run, print_json, print_warnings, sig};

/// `rms_u1_dot`, `rms_u3_dot`, ...
fn rms_keys<S: Serializer>(v: &PerStage<f64>, s: S) -> Result<S::Ok, S::Error> {
    Keyed::new(v, |stage| stage.mesh_key("rms_", "_dot")).serialize(s)
}

/// Where Newton starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Start {
    /// The state `simulate` reaches after its transient (at the start of its record)
    March,
    /// The static equilibrium (or --initial-state)
    Static,
}

#[derive(Args, Debug)]
// orbit shoots from its own start (`--from`): of the steady-state modes only marching's
// settings apply to it, so its `--steady` is march, the one value it accepts
#[command(mut_arg("steady", |a| a.default_value("march")))]
pub struct OrbitArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub point: PointArgs,
    /// System periods per orbit: 1, or 2, 4, ... for period-doubled orbits
    #[arg(long, value_name = "K", default_value_t = 1, help_heading = "Orbit")]
    pub period_multiple: u32,
    /// Start Newton from the marched state or from the static state
    #[arg(long, value_enum, default_value = "march", help_heading = "Orbit")]
    pub from: Start,
    /// Print JSON instead of the readable summary
    #[arg(long, help_heading = "Output")]
    pub json: bool,
}

#[derive(Serialize)]
struct OrbitOutput {
    omega: f64,
    phase_canonical: f64,
    period_multiple: u32,
    from: &'static str,
    converged: bool,
    residual: f64,
    newton_iterations: u32,
    state: [f64; 6],
    period_mesh_cycles: u32,
    #[serde(flatten, serialize_with = "rms_keys")]
    rms: PerStage<f64>,
    impact: PerStage<Impact>,
    /// `[re, im]`, largest modulus first.
    multipliers: Vec<[f64; 2]>,
    max_multiplier: f64,
    stable: bool,
    critical: &'static str,
    /// RMS of u1' of `simulate`'s marched record (null if marching diverged from --from static).
    marched_rms_u1_dot: Option<f64>,
    /// The slowest backlash-boundary crossing speed on the orbit (null without crossings).
    slowest_crossing_velocity: Option<f64>,
    /// Stage-I mesh frequency [Hz] and input-shaft speed [rpm] of Omega (docs/units.md).
    mesh_hz: f64,
    input_rpm: f64,
    warnings: Vec<String>,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: gearphase::provenance::Provenance,
}

pub fn run(a: OrbitArgs) -> anyhow::Result<()> {
    let model = Model::new(&a.params.params()?)?;
    let solve = a.solve.settings()?;
    if !solve.steady.is_march() {
        anyhow::bail!(
            "invalid --steady {}: orbit always shoots, from the marched state (allowed: march)",
            solve.steady
        );
    }
    let op = a.point.point(&model)?;
    let settings = OrbitSettings {
        period_multiple: a.period_multiple,
        ..OrbitSettings::default()
    };
    settings.validate()?;
    note_long_run(&model, &solve, op.omega, 1);
    let marched = steady_state(&model, op, &solve).map(|m| m.state);
    let start = match a.from {
        Start::Static => solve.initial.unwrap_or_else(|| model.static_state()),
        Start::March => {
            let s = marched
                .as_ref()
                .map_err(|e| anyhow::anyhow!(super::error_text(e)))
                .context("marching to the start state (--from march)")?;
            s.poincare[0]
        }
    };
    let from = match a.from {
        Start::March => "march",
        Start::Static => "static",
    };
    let origin = match (a.from, solve.initial) {
        (Start::Static, Some(_)) => "the given --initial-state".to_string(),
        _ => format!("the {from} state (--from {from})"),
    };
    let mut map = PeriodMap::new(&model, op, a.period_multiple, &solve)?;
    let orbit = map
        .shoot(start.fixed::<6>(), &settings)
        .with_context(|| format!("shooting from {origin}"))?;
    let record = measure(&mut map, orbit.state)?;
    let f = &orbit.floquet;
    let out = OrbitOutput {
        omega: op.omega,
        phase_canonical: record.phase_canonical,
        period_multiple: orbit.period_multiple,
        from,
        converged: true,
        residual: orbit.residual,
        newton_iterations: orbit.newton_iterations,
        state: orbit.state,
        period_mesh_cycles: orbit.period_cycles,
        rms: record.rms.clone(),
        impact: record.impact.clone(),
        multipliers: f.multipliers.iter().map(|m| [m.re, m.im]).collect(),
        max_multiplier: f.max_modulus(),
        stable: f.stable,
        critical: f.critical.into(),
        marched_rms_u1_dot: marched.as_ref().ok().map(|s| s.rms[Stage::I]),
        slowest_crossing_velocity: orbit.slowest_crossing.map(|g| g.relative_velocity),
        mesh_hz: gearphase::units::Units::of(&model).mesh_hz(op.omega),
        input_rpm: gearphase::units::Units::of(&model).input_rpm(op.omega),
        warnings: model.warnings.iter().map(|w| w.message.clone()).collect(),
        run: gearphase::provenance::Provenance::new(&model.params, &solve),
    };
    if a.json {
        return print_json(&out);
    }
    print_warnings(&model.warnings);
    print_summary(&model, &out, &solve);
    Ok(())
}

fn print_summary(model: &Model, out: &OrbitOutput, solve: &gearphase::SolveSettings) {
    outln!(
        "gear set {} : z = {}",
        model.params.name,
        super::teeth_text(&model.teeth)
    );
    outln!(
        "operating point   {}   phi = {:.6}",
        gearphase::units::Units::of(model).speed_text(out.omega),
        out.phase_canonical
    );
    outln!(
        "orbit             period {} stage-I mesh cycles ({} system period{}), Newton from the {} state",
        out.period_mesh_cycles,
        out.period_multiple,
        if out.period_multiple == 1 { "" } else { "s" },
        out.from
    );
    outln!(
        "Newton            converged in {} iterations, scaled residual {:.2e}",
        out.newton_iterations,
        out.residual
    );
    let s = out.state.map(sig);
    outln!(
        "state             u = [{}, {}, {}]   u' = [{}, {}, {}]",
        s[0],
        s[1],
        s[2],
        s[3],
        s[4],
        s[5]
    );
    for stage in out.rms.stages() {
        let label = format!("RMS u{}' (stage {stage})", stage.mesh_coordinate());
        outln!(
            "{label:<18} {}   impact: {}",
            sig(out.rms[stage]),
            out.impact[stage].describe()
        );
    }
    if let Some(m) = out.marched_rms_u1_dot {
        outln!(
            "marching          RMS u1' {} (transient {} + record {} cycles, as simulate)",
            sig(m),
            solve.transient_cycles,
            solve.record_cycles
        );
    }
    outln!("Floquet multipliers (largest modulus first):");
    for [re, im] in &out.multipliers {
        outln!(
            "  {:>14} {:>+14}i   |m| = {}",
            sig(*re),
            sig(*im),
            sig(re.hypot(*im))
        );
    }
    if out.stable {
        outln!(
            "stability         stable (largest |m| = {})",
            sig(out.max_multiplier)
        );
    } else {
        outln!(
            "stability         UNSTABLE: {} (largest |m| = {})",
            out.critical,
            sig(out.max_multiplier)
        );
    }
}

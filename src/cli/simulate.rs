//! `gearphase simulate`: the steady-state response at one operating point.

use std::path::PathBuf;

use clap::Args;
use serde::{Serialize, Serializer};

use gearphase::Model;
use gearphase::measure::mesh_force_ratio;
use gearphase::measure::{
    Impact, POINCARE_TOLERANCE, SpectrumAnalyzer, SteadyVerdict, Verdict, poincare_period,
    steady_verdict,
};
use gearphase::model::dynamic_factor::dynamic_factors;
use gearphase::numfmt::num;
use gearphase::params::ContactLaw;
use gearphase::provenance::Provenance;
use gearphase::stage::{Keyed, Pair, PerStage, Stage, gear_order};
use gearphase::steady::{ShotOrbit, SteadyPath, steady_state};
use gearphase::stiffness::dynamic_factor::DynamicFactor;
use gearphase::units::Units;

use super::{
    ParamArgs, PointArgs, SolveArgs, note_long_run, print_json, print_warnings, sig, warn_coarse_rk,
};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub point: PointArgs,
    /// Keep the teeth in contact (the linear time-varying model, no backlash): the baseline
    /// that shows what contact loss adds
    #[arg(long, help_heading = "Model")]
    pub linear: bool,
    /// Print JSON instead of the readable summary
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Write the steady-state time series (tau, u1, u1', u2, u2', u3, u3', k1, k2) to this CSV file
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub csv: Option<PathBuf>,
}

impl SimulateArgs {
    /// `gearphase` with no subcommand: the ratio1 summary at the defaults (without the dashboard).
    #[cfg_attr(feature = "tui", allow(dead_code))]
    pub fn default_summary() -> Self {
        use clap::Parser;
        #[derive(Parser)]
        struct Wrap {
            #[command(flatten)]
            a: SimulateArgs,
        }
        Wrap::parse_from(["gearphase"]).a
    }
}

#[derive(Serialize)]
struct SimulateOutput {
    #[serde(with = "gear_order")]
    teeth: PerStage<Pair<u32>>,
    omega: f64,
    /// Stage-I mesh frequency [Hz] and input-shaft speed [rpm] of Omega (docs/units.md).
    mesh_hz: f64,
    input_rpm: f64,
    phase: f64,
    phase_canonical: f64,
    phase_reduced: bool,
    phase_range: f64,
    /// Each stage's RMS mesh velocity (`rms_u1_dot`, `rms_u3_dot`, ...).
    #[serde(flatten, serialize_with = "rms_keys")]
    rms: PerStage<f64>,
    /// The same, as a list in stage order (any stage count).
    rms_mesh_dot: Vec<f64>,
    /// The RMS as DTE velocities `b1 wn u'` [m/s] (`rms_u1_dot_m_per_s`, ...).
    #[serde(flatten, serialize_with = "rms_m_per_s_keys")]
    rms_m_per_s: PerStage<f64>,
    impact: PerStage<Impact>,
    /// The contact law (left out for the default, backlash).
    #[serde(skip_serializing_if = "ContactLaw::is_backlash")]
    contact: ContactLaw,
    /// The steady-state verdict (docs/verdict.md): periodic, not-settled or not-periodic.
    verdict: Verdict,
    /// The response's period in stage-I mesh cycles; null unless periodic.
    period_mesh_cycles: Option<u32>,
    /// What fixes a verdict other than periodic (null when periodic).
    verdict_hint: Option<String>,
    /// The Poincare mismatch the verdict rests on, and the transient it suggests.
    poincare_mismatch: f64,
    suggested_transient_cycles: Option<u64>,
    /// Same as `verdict == "periodic"`.
    periodic: bool,
    /// Largest relative difference of the record halves' RMS (a diagnostic).
    halves_difference: f64,
    transient_cycles: u64,
    record_cycles: u64,
    system_period_mesh_cycles: u32,
    dominant_order_u1_dot: Option<f64>,
    /// Period of the Poincare section in system periods (1 = periodic with the system period),
    /// null when none fits (quasi-periodic, chaotic or not settled).
    poincare_period: Option<usize>,
    poincare_points: usize,
    engine: String,
    /// How the steady state was found: march, shoot, auto-shoot or auto-march.
    steady: SteadyPath,
    /// The shot orbit (period in mesh cycles, largest multiplier); also the orbit `auto`
    /// rejected; null when marching or when shooting found none.
    orbit: Option<ShotOrbit>,
    /// Why `auto` marched instead (null otherwise).
    fallback: Option<String>,
    /// Largest simulated mesh force over the static one, per stage.
    mesh_force_ratio: PerStage<f64>,
    /// ISO 6336-1 method B `K_v` per stage at this Omega, for comparison.
    dynamic_factor: PerStage<DynamicFactor>,
    warnings: Vec<String>,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: Provenance,
}

fn rms_keys<S: Serializer>(v: &PerStage<f64>, s: S) -> Result<S::Ok, S::Error> {
    Keyed::new(v, |stage| stage.mesh_key("rms_", "_dot")).serialize(s)
}

fn rms_m_per_s_keys<S: Serializer>(v: &PerStage<f64>, s: S) -> Result<S::Ok, S::Error> {
    Keyed::new(v, |stage| stage.mesh_key("rms_", "_dot_m_per_s")).serialize(s)
}

pub fn run(a: SimulateArgs) -> anyhow::Result<()> {
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--csv", &a.csv)]),
    )?;
    let mut params = a.params.params()?;
    if a.linear {
        params.contact = ContactLaw::Linear;
    }
    let model = Model::new(&params)?;
    let mut settings = a.solve.settings()?;
    settings.keep_series = true;
    let op = a.point.point(&model)?;
    warn_coarse_rk(&model, &settings, op.omega);
    note_long_run(&model, &settings, op.omega, 1);
    let found = steady_state(&model, op, &settings)?;
    let s = &found.state;
    let series = s.series.as_ref().expect("series kept");
    if let Some(path) = &a.csv {
        let run = Provenance::new(&params, &settings);
        gearphase::io::write_atomic(path, |w| {
            run.write_csv_comment(w)?;
            series.write_csv(w)
        })?;
        errln!(
            "wrote {} samples to {}",
            series.samples.len(),
            path.display()
        );
    }
    let units = Units::of(&model);
    let verdict = steady_verdict(s);
    let u1dot = series.mesh_velocity(Stage::I);
    let spectrum =
        SpectrumAnalyzer::new(u1dot.len()).analyze(&u1dot, settings.samples_per_cycle as f64);
    let out = SimulateOutput {
        teeth: model.teeth.clone(),
        omega: s.omega,
        mesh_hz: units.mesh_hz(s.omega),
        input_rpm: units.input_rpm(s.omega),
        phase: s.phase,
        phase_canonical: s.phase_canonical,
        phase_reduced: (s.phase - s.phase_canonical).abs() > 1e-12,
        phase_range: model.phasing.phase_range(),
        rms: s.rms.clone(),
        rms_mesh_dot: s.rms.as_slice().to_vec(),
        rms_m_per_s: s.rms.map(|&v| units.velocity_m_per_s(v)),
        impact: s.impact.clone(),
        contact: params.contact,
        verdict: verdict.verdict,
        period_mesh_cycles: verdict.period_mesh_cycles,
        verdict_hint: super::verdict_hint(&verdict),
        poincare_mismatch: verdict.mismatch,
        suggested_transient_cycles: verdict.suggested_transient_cycles,
        periodic: verdict.is_periodic(),
        halves_difference: s.halves_difference,
        transient_cycles: s.transient_cycles,
        record_cycles: s.record_cycles,
        system_period_mesh_cycles: s.system_period_cycles,
        dominant_order_u1_dot: spectrum.peak().map(|p| p.0),
        poincare_period: poincare_period(&s.poincare, POINCARE_TOLERANCE),
        poincare_points: s.poincare.len(),
        engine: settings.engine.to_string(),
        steady: found.path,
        orbit: found.orbit.clone(),
        fallback: found.fallback.clone(),
        mesh_force_ratio: mesh_force_ratio(&model, series, &op.phases),
        dynamic_factor: dynamic_factors(&model, s.omega),
        warnings: model.warnings.iter().map(super::warning_text).collect(),
        run: Provenance::new(&params, &settings),
    };
    if a.json {
        return print_json(&out);
    }
    print_warnings(&model.warnings);
    outln!(
        "gear set {} : z = {}   engine {}",
        model.params.name,
        super::teeth_text(&out.teeth),
        out.engine
    );
    outln!(
        "operating point   Omega = {}   phi = {:.6}",
        num(out.omega),
        out.phase_canonical
    );
    outln!(
        "                  stage-I mesh {} Hz, input shaft {} rpm",
        num(out.mesh_hz),
        num(out.input_rpm)
    );
    if out.phase_reduced {
        outln!(
            "                  (phi = {} reduced to its canonical value in [0, {:.6}): the same system)",
            out.phase,
            out.phase_range
        );
    }
    outln!(
        "window            transient {} + record {} stage-I mesh cycles (system period {})",
        out.transient_cycles,
        out.record_cycles,
        out.system_period_mesh_cycles
    );
    if !out.contact.is_backlash() {
        outln!("model             linear time-varying: teeth always in contact, no backlash");
    }
    for stage in out.rms.stages() {
        let label = format!("RMS u{}' (stage {stage})", stage.mesh_coordinate());
        let impact = if out.contact.is_backlash() {
            out.impact[stage].describe()
        } else {
            "not modelled (linear)"
        };
        outln!(
            "{label:<18} {} ({} m/s DTE velocity)   impact: {impact}",
            sig(out.rms[stage]),
            sig(out.rms_m_per_s[stage]),
        );
    }
    for stage in out.rms.stages() {
        let kv = out.dynamic_factor[stage];
        outln!(
            "mesh force {:<3}    max/static {}   ISO 6336-1 K_v {} (method B, N = {:.4}, {})",
            stage.roman(),
            sig(out.mesh_force_ratio[stage]),
            sig(kv.k_v),
            kv.resonance_ratio,
            kv.range
        );
    }
    print_steady(&out);
    print_verdict(&out, &verdict);
    if let Some(o) = out.dominant_order_u1_dot {
        outln!("spectrum of u1'   dominant order {o:.3} of the stage-I mesh frequency");
    }
    Ok(())
}

/// The one steady-state verdict, what it rests on, and its hint.
fn print_verdict(out: &SimulateOutput, v: &SteadyVerdict) {
    let period = match v.period_mesh_cycles {
        Some(c) => format!(
            "; {} system period{}",
            c / out.system_period_mesh_cycles,
            if c == out.system_period_mesh_cycles {
                ""
            } else {
                "s"
            }
        ),
        None => String::new(),
    };
    outln!(
        "steady state      {}  (Poincare section of {} points, mismatch {:.1e}{period}; record \
         halves differ by {:.1e})",
        v.describe(),
        out.poincare_points,
        v.mismatch,
        out.halves_difference
    );
    if let Some(h) = super::verdict_hint(v) {
        outln!("hint              {h}");
    }
}

/// How the steady state was found (`--steady`).
fn print_steady(out: &SimulateOutput) {
    let orbit = |o: &ShotOrbit| {
        format!(
            "period {} mesh cycles ({} system period{}), largest multiplier {} ({})",
            o.period_cycles,
            o.period_multiple,
            if o.period_multiple == 1 { "" } else { "s" },
            sig(o.max_multiplier),
            if o.stable { "stable" } else { "UNSTABLE" }
        )
    };
    match (out.steady, &out.orbit) {
        (SteadyPath::March, _) => {}
        (path, Some(o)) if path.shot() => outln!(
            "steady state      {path}: periodic orbit by shooting, {}",
            orbit(o)
        ),
        (path, o) => {
            outln!(
                "steady state      {path}: marched ({})",
                out.fallback.as_deref().unwrap_or("")
            );
            if let Some(o) = o {
                outln!("rejected orbit    {}", orbit(o));
            }
        }
    }
}

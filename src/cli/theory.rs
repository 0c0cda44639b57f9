//! `gearphase theory`: the theory read-out of a gear set.

use clap::Args;

use serde::Serialize;

use gearphase::Model;
use gearphase::model::dynamic_factor::{method_b_input, resonance_ratio};
use gearphase::phase::PhasingTheory;
use gearphase::report::Theory;
use gearphase::stage::{PerStage, Stage};
use gearphase::stiffness::dynamic_factor::method_b;
use gearphase::units::Units;

use super::{ParamArgs, print_json, print_warnings};

#[derive(Args, Debug)]
pub struct TheoryArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Print JSON instead of the readable summary
    #[arg(long)]
    pub json: bool,
}

/// The theory with its speeds in physical units.
#[derive(Serialize)]
struct TheoryOutput<'a> {
    #[serde(flatten)]
    theory: &'a Theory,
    /// The scales: `wn` [rad/s], `z1`, `b1` [m] (docs/units.md).
    units: Units,
    /// The expected resonances (same order as `resonances`) in mesh Hz and input rpm.
    resonances_physical: Vec<PhysicalSpeed>,
    /// ISO 6336-1 method B per stage (docs/stiffness.md).
    dynamic_factor: PerStage<DynamicFactorTheory>,
}

#[derive(Serialize)]
struct PhysicalSpeed {
    omega: f64,
    mesh_hz: f64,
    input_rpm: f64,
}

pub fn run(a: TheoryArgs) -> anyhow::Result<()> {
    let model = Model::new(&a.params.params()?)?;
    let t = Theory::new(&model);
    let units = Units::of(&model);
    let kv = DynamicFactorTheory::new(&model);
    if a.json {
        // the warnings as the command line says them (their hints as flags)
        let mut shown = t.clone();
        for w in &mut shown.warnings {
            w.message = super::warning_text(w);
        }
        return print_json(&TheoryOutput {
            theory: &shown,
            units,
            resonances_physical: t
                .resonances
                .iter()
                .map(|r| PhysicalSpeed {
                    omega: r.omega,
                    mesh_hz: units.mesh_hz(r.omega),
                    input_rpm: units.input_rpm(r.omega),
                })
                .collect(),
            dynamic_factor: kv,
        });
    }
    print_warnings(&t.warnings);
    out!("{}", render(&t, &units));
    out!("{}", render_kv(&kv));
    Ok(())
}

/// ISO 6336-1 method B for one stage: where its resonance lies and `K_v` in each range.
#[derive(Debug, Clone, Copy, Serialize)]
struct DynamicFactorTheory {
    /// Omega at which the stage's resonance ratio N is 1.
    omega_resonance: f64,
    /// Speed of the stage's driving gear at N = 1 [rpm].
    resonance_rpm: f64,
    n_s: f64,
    k_v_at_n_s: f64,
    k_v_main_resonance: f64,
    k_v_supercritical: f64,
    /// Effective pitch and profile deviation used [um] (peak-to-peak static TE).
    deviation_um: f64,
}

impl DynamicFactorTheory {
    fn new(model: &Model) -> PerStage<Self> {
        model.teeth.map_stages(|stage, teeth| {
            let input = method_b_input(model, stage);
            let omega_resonance = 1.0 / resonance_ratio(model, stage, 1.0);
            let at = |n: f64| method_b(n, &input);
            let n_s = at(0.0).n_s;
            let w_e = (model.mean_stiffness()[stage] / model.m_e[stage]).sqrt();
            DynamicFactorTheory {
                omega_resonance,
                resonance_rpm: 60.0 * w_e / (2.0 * std::f64::consts::PI * teeth.driver as f64),
                n_s,
                k_v_at_n_s: at(n_s).k_v,
                k_v_main_resonance: at(1.0).k_v,
                k_v_supercritical: at(1.5).k_v,
                deviation_um: input.f_pb_eff,
            }
        })
    }
}

/// The dynamic-factor lines of the summary.
fn render_kv(kv: &PerStage<DynamicFactorTheory>) -> String {
    use std::fmt::Write;
    let mut s = String::from(
        "\ndynamic factor K_v (ISO 6336-1 method B, K_A = 1, f_pb,eff = f_f,eff = 2 e_a, no tip relief)\n",
    );
    for (stage, k) in kv.enumerate() {
        let _ = writeln!(
            s,
            "  stage {:<3}  N = 1 at Omega {:.4} (gear {} at {:.0} rpm), deviation {:.1} um: \
             K_v {:.3} at N_S = {:.3}, {:.3} in the main resonance, {:.3} supercritical",
            stage.roman(),
            k.omega_resonance,
            stage.gears().driver,
            k.resonance_rpm,
            k.deviation_um,
            k.k_v_at_n_s,
            k.n_s,
            k.k_v_main_resonance,
            k.k_v_supercritical
        );
    }
    s
}

/// The phase lines of a two-stage train: its one shaft is the whole torus.
fn render_two_stage_phasing(s: &mut String, t: &Theory) {
    use std::fmt::Write;
    let _ = writeln!(
        s,
        "  gcd(z2, z3)            {}  ({})",
        t.gcd,
        if t.coprime {
            "coprime: phase matters little"
        } else {
            "not coprime: phase matters"
        }
    );
    let _ = writeln!(
        s,
        "  mesh frequency ratio   f_m2/f_m1 = z3/z2 = {:.6}",
        t.mesh_ratio
    );
    let _ = writeln!(
        s,
        "  phasing range g/z2     {:.6} stage-II mesh cycles ({:.4} deg of gear 3 against gear 2)",
        t.phase_range, t.phase_range_shaft_deg
    );
    let _ = writeln!(
        s,
        "  system period          {} stage-I = {} stage-II mesh cycles",
        t.system_period_mesh_cycles, t.system_period_stage2_cycles
    );
}

/// The phase lines of three or more stages: each shaft as if its two stages were alone, then
/// the torus of all the phases (docs/model.md section 2.3).
fn render_torus(s: &mut String, p: &PhasingTheory) {
    use std::fmt::Write;
    for sh in &p.shafts {
        let (a, b) = (2 * sh.shaft, 2 * sh.shaft + 1);
        let next = Stage::at(sh.shaft).roman();
        let _ = writeln!(
            s,
            "  shaft {} (gears {a}, {b})  gcd(z{a}, z{b}) = {} ({}), f_m{}/f_m{} = {:.6}, range \
             g/z{a} = {:.6} stage-{next} mesh cycles ({:.4} deg of gear {b} against gear {a})",
            sh.shaft,
            sh.gcd,
            if sh.coprime { "coprime" } else { "not coprime" },
            sh.shaft + 1,
            sh.shaft,
            sh.mesh_ratio,
            sh.phase_range,
            sh.phase_range_shaft_deg
        );
    }
    let box_sides: Vec<String> = p
        .torus
        .fundamental_sides
        .iter()
        .map(|x| format!("[0, {x:.6})"))
        .collect();
    let names: Vec<String> = (2..=p.shafts.len() + 1)
        .map(|j| format!("phi_{j}"))
        .collect();
    let _ = writeln!(
        s,
        "  phase torus            {} phases ({}) modulo a group of order {}: fundamental \
         domain {}",
        p.torus.dimension,
        names.join(", "),
        p.torus.group_order,
        box_sides.join(" x ")
    );
    let periods: Vec<String> = p
        .torus
        .system_period_mesh_cycles
        .iter()
        .enumerate()
        .map(|(i, c)| format!("{c} stage-{}", Stage::at(i).roman()))
        .collect();
    let _ = writeln!(
        s,
        "  system period          {} mesh cycles",
        periods.join(" = ")
    );
}

/// The readable summary.
pub fn render(t: &Theory, units: &Units) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "gear set {} : z = {}",
        t.name,
        super::teeth_text(&t.teeth)
    );
    let _ = writeln!(s, "\nphase configuration");
    match t.phasing.shafts.len() {
        0 => {
            let _ = writeln!(
                s,
                "  a single gear pair: no intermediate shaft, no phase; period 1 mesh cycle"
            );
        }
        1 => render_two_stage_phasing(&mut s, t),
        _ => render_torus(&mut s, &t.phasing),
    }
    let _ = writeln!(s, "\nmesh stiffness ({})", t.stiffness_method);
    for stage in t.k_t.stages() {
        let _ = writeln!(
            s,
            "  stage {:<3}  contact ratio {:.4} (paper) {:.4} (capped)   k_t {:.4e} N/m   k_mean {:.4e} N/m",
            stage.roman(),
            t.contact_ratio_paper[stage],
            t.contact_ratio_capped[stage],
            t.k_t[stage],
            t.k_mean[stage]
        );
    }
    for c in &t.shafts {
        let label = if t.shafts.len() == 1 {
            "shaft    ".to_string()
        } else {
            format!("shaft {:<3}", c.shaft.number())
        };
        let _ = writeln!(
            s,
            "  {label} k_s {:.4e} N m/rad (coupling ratio {:.3})",
            c.k_shaft, c.coupling_ratio
        );
    }
    let _ = writeln!(s, "\nloads and inertias");
    let _ = writeln!(
        s,
        "  T_in {:.3} N m, T_out {:.3} N m",
        t.torque_in_nm, t.torque_out_nm
    );
    let inertia: Vec<String> = t.inertia.gears().map(|i| format!("{i:.4e}")).collect();
    let _ = writeln!(s, "  I = {} kg m^2", inertia.join(", "));
    let _ = writeln!(s, "\nlinear modes (contact closed, mean stiffness)");
    let _ = writeln!(s, "  omega_n = sqrt(kbar1/m_e1) = {:.1} rad/s", t.omega_n);
    let _ = writeln!(
        s,
        "  units: Omega 1 = {:.1} Hz stage-I mesh = {:.0} rpm input; u' 1 = {} m/s (b1 omega_n)",
        units.mesh_hz(1.0),
        units.input_rpm(1.0),
        super::sig(units.velocity_m_per_s(1.0))
    );
    let nf: Vec<String> = t
        .natural_frequencies
        .iter()
        .map(|w| format!("{w:.4}"))
        .collect();
    let _ = writeln!(s, "  natural frequencies w_k/omega_n: {}", nf.join(", "));
    let _ = writeln!(
        s,
        "  expected resonances in Omega (linear prediction; contact loss bends peaks lower):"
    );
    for r in t.resonances.iter().filter(|r| r.omega <= 3.0) {
        let _ = writeln!(
            s,
            "    Omega {:7.4}  {:8.1} Hz mesh  {:7.0} rpm input  mode {} by stage {} harmonic {}",
            r.omega,
            units.mesh_hz(r.omega),
            units.input_rpm(r.omega),
            r.mode,
            r.stage,
            r.harmonic
        );
    }
    s
}

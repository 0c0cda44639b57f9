//! `gearphase phase-sweep`: RMS versus phase at one Omega and the optimal phases.

use std::path::PathBuf;

use super::grid::progress_bar;
use clap::Args;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use gearphase::design::objective::{DEFAULT_PHASE_TOLERANCE, PhaseTolerance};
use gearphase::design::{Assembly, assembly};
use gearphase::measure::{Verdict, VerdictCounts};
use gearphase::provenance::Provenance;
use gearphase::stage::Stage;
use gearphase::sweep::RobustOptimum;
use gearphase::sweep::{Budget, DEFAULT_TOLERANCE_FRACTION, GridCell, PhaseSweep, phase_sweep};
use gearphase::units::{SPEED_COLUMNS, Units};
use gearphase::{Model, OperatingPoint};

use super::args::SpeedArgs;
use super::{ParamArgs, SolveArgs, print_json, print_warnings, sig, warn_coarse_rk};

#[derive(Args, Debug)]
pub struct PhaseSweepArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Phases over the complete range [0, g/z2), endpoint excluded
    #[arg(long, default_value_t = 41)]
    pub points: usize,
    /// Depth an optimal phase must exceed, as a fraction of the mean RMS ("calculation error")
    #[arg(long, default_value_t = DEFAULT_TOLERANCE_FRACTION)]
    pub tolerance: f64,
    /// Assembly error for the optimal phases' robustness: a share of the phasing range (2%),
    /// stage-II mesh cycles (0.001) or an angle of gear 3 on the shaft (0.5deg)
    #[arg(long, value_name = "D", default_value_t = DEFAULT_PHASE_TOLERANCE)]
    pub phase_tol: PhaseTolerance,
    /// Print JSON instead of the readable table
    #[arg(long)]
    pub json: bool,
    /// Also write the curve to this CSV file
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Run even when the estimated time or memory exceeds the limits (12 h, 2 GiB)
    #[arg(long)]
    pub force: bool,
}

/// The JSON output: the gear set, the curve per stage (`rms_u1_dot`, `rms_u3_dot`), each
/// point's verdict, period and steady-state path, then per stage what the phase is worth (grid
/// values: `worst_phase`, `best_phase`, `rms_max`, `rms_min`, `reduction_percent`; stage II's
/// keys end in `_u3`), the extremes in m/s, and the optimal phases.
struct Output<'a> {
    model: &'a Model,
    units: Units,
    tolerance: f64,
    sweep: &'a PhaseSweep,
    warnings: Vec<String>,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: Provenance,
    /// The assembly error [stage-II mesh cycles] the `robust` entries use.
    phase_tol_cycles: f64,
    responses: Vec<ResponseOut<'a>>,
}

/// One response with its optimal phases' assembly instructions and robustness.
#[derive(Serialize)]
struct ResponseOut<'a> {
    #[serde(flatten)]
    response: &'a gearphase::sweep::Response,
    robust_u1: Vec<Robust>,
    robust_u3: Vec<Robust>,
}

#[derive(Serialize)]
struct Robust {
    #[serde(flatten)]
    robust: RobustOptimum,
    /// The optimal phase as the angle of gear 3 against gear 2 (docs/assembly.md).
    assembly: Assembly,
}

/// The key suffix of `stage`'s worth: none for stage I, `_u3` for stage II (`_u{k}`).
fn suffix(stage: Stage) -> String {
    if stage == Stage::I {
        String::new()
    } else {
        stage.mesh_key("_", "")
    }
}

impl Serialize for Output<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (sweep, units) = (self.sweep, self.units);
        let omega = sweep.omega;
        let mut m = s.serialize_map(None)?;
        let teeth: Vec<u32> = self.model.teeth.gears().copied().collect();
        m.serialize_entry("teeth", &teeth)?;
        m.serialize_entry("omega", &omega)?;
        m.serialize_entry("mesh_hz", &units.mesh_hz(omega))?;
        m.serialize_entry("input_rpm", &units.input_rpm(omega))?;
        m.serialize_entry("velocity_scale_m_per_s", &units.velocity_m_per_s(1.0))?;
        m.serialize_entry("phase_range", &sweep.phase_range)?;
        m.serialize_entry("tolerance", &self.tolerance)?;
        m.serialize_entry("phase", &sweep.phase)?;
        for (stage, curve) in sweep.rms.enumerate() {
            m.serialize_entry(&stage.mesh_key("rms_", "_dot"), curve)?;
        }
        m.serialize_entry("periodic", &sweep.periodic)?;
        let cells = &sweep.cells;
        m.serialize_entry(
            "verdict",
            &cells.iter().map(|c| c.verdict).collect::<Vec<_>>(),
        )?;
        let periods: Vec<Option<u32>> = cells.iter().map(|c| c.period_mesh_cycles).collect();
        m.serialize_entry("period_mesh_cycles", &periods)?;
        m.serialize_entry(
            "steady",
            &cells.iter().map(|c| c.steady).collect::<Vec<_>>(),
        )?;
        for (stage, w) in sweep.worth.enumerate() {
            let x = suffix(stage);
            m.serialize_entry(&format!("worst_phase{x}"), &w.worst_phase)?;
            m.serialize_entry(&format!("best_phase{x}"), &w.best_phase)?;
            m.serialize_entry(&format!("rms_max{x}"), &w.rms_max)?;
            m.serialize_entry(&format!("rms_min{x}"), &w.rms_min)?;
            m.serialize_entry(&format!("reduction_percent{x}"), &w.reduction_percent)?;
        }
        for (stage, w) in sweep.worth.enumerate() {
            let x = suffix(stage);
            let max = units.velocity_m_per_s(w.rms_max);
            m.serialize_entry(&format!("rms_max{x}_m_per_s"), &max)?;
            let min = units.velocity_m_per_s(w.rms_min);
            m.serialize_entry(&format!("rms_min{x}_m_per_s"), &min)?;
        }
        for (stage, w) in sweep.worth.enumerate() {
            let x = suffix(stage);
            let phases: Vec<f64> = w.optimal.iter().map(|o| o.phase).collect();
            m.serialize_entry(&format!("no_effect{x}"), &w.no_effect)?;
            m.serialize_entry(&format!("optimal_phases{x}"), &phases)?;
            m.serialize_entry(&format!("optimal{x}"), &w.optimal)?;
        }
        // True when two or more responses exist at some phase; the grid phases where they do;
        // which response each sample lies on (an index into `responses`).
        let rs = &sweep.responses;
        m.serialize_entry("coexisting", &rs.coexisting)?;
        m.serialize_entry("coexisting_between", &rs.coexisting_between)?;
        m.serialize_entry("sample_response", &rs.sample_response)?;
        m.serialize_entry("phase_tol_cycles", &self.phase_tol_cycles)?;
        m.serialize_entry("responses", &self.responses)?;
        m.serialize_entry("warnings", &self.warnings)?;
        m.serialize_entry("run", &self.run)?;
        m.end()
    }
}

pub fn run(a: PhaseSweepArgs) -> anyhow::Result<()> {
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--csv", &a.csv)]),
    )?;
    let params = a.params.params()?;
    let model = Model::new(&params)?;
    let settings = a.solve.settings()?;
    let run = Provenance::new(&params, &settings);
    let omega = a.speed.omega(&model, None)?;
    let half_width = a.phase_tol.checked_cycles(&model.phasing)?;
    let units = Units::of(&model);
    warn_coarse_rk(&model, &settings, omega);
    let one = OperatingPoint::new(omega, 0.0);
    one.validate()?;
    gearphase::solve::cost::check_run(&model, one, &settings)?;
    Budget::of_points(
        &[omega],
        a.points as f64,
        &model,
        &settings,
        rayon::current_num_threads(),
        model.fastest_rate(),
    )
    .check(a.force)?;
    let bar = progress_bar(
        a.points as u64,
        &format!("phase sweep at Omega {}", gearphase::numfmt::num(omega)),
    );
    let progress = |_: &GridCell, done: usize, _: usize| bar.set_position(done as u64);
    let sweep = phase_sweep(
        &model,
        omega,
        a.points,
        a.tolerance,
        &settings,
        &super::grid::interrupt_flag(),
        &progress,
    )
    .map_err(|e| match e {
        // the signal's graceful end: nothing was written
        gearphase::Error::Cancelled => anyhow::anyhow!("interrupted: nothing written"),
        e => e.into(),
    })?;
    bar.finish_and_clear();
    if let Some(path) = &a.csv {
        gearphase::io::write_atomic(path, |w| write_curve(w, &sweep, &units, &run))?;
        errln!("wrote {}", path.display());
    }
    if a.json {
        return print_json(&Output {
            model: &model,
            units,
            tolerance: a.tolerance,
            sweep: &sweep,
            phase_tol_cycles: half_width,
            responses: sweep
                .responses
                .responses
                .iter()
                .map(|r| ResponseOut {
                    response: r,
                    robust_u1: robust(&model, &sweep, r, 0, half_width),
                    robust_u3: robust(&model, &sweep, r, 1, half_width),
                })
                .collect(),
            warnings: model.warnings.iter().map(super::warning_text).collect(),
            run,
        });
    }
    print_warnings(&model.warnings);
    outln!(
        "phase sweep  z = {}  Omega = {}  {} phases over [0, {:.6})",
        super::teeth_text(&model.teeth),
        gearphase::numfmt::num(omega),
        a.points,
        sweep.phase_range
    );
    outln!(
        "             stage-I mesh {} Hz, input shaft {} rpm; RMS 1 = {} m/s DTE velocity",
        gearphase::numfmt::num(units.mesh_hz(omega)),
        gearphase::numfmt::num(units.input_rpm(omega)),
        sig(units.velocity_m_per_s(1.0))
    );
    let stages = sweep.worth.stages();
    let names: Vec<String> = stages
        .map(|s| format!("RMS u{}'", s.mesh_coordinate()))
        .collect();
    let romans: Vec<&str> = sweep.worth.stages().map(Stage::roman).collect();
    let mut head = format!("{:>10}", "phi");
    for n in &names {
        head += &format!(" {n:>12}");
    }
    outln!("{head}  impact {}", romans.join(" / "));
    for c in &sweep.cells {
        let mut line = format!("{:>10.6}", c.phase);
        for v in &c.rms {
            line += &format!(" {v:>12.6}");
        }
        let impacts: Vec<String> = c.impact.iter().map(|i| i.to_string()).collect();
        outln!(
            "{line}  {}{}",
            impacts.join(" / "),
            match c.verdict {
                Verdict::Periodic => "",
                Verdict::NotSettled => "  (not settled)",
                Verdict::NotPeriodic => "  (not periodic)",
                Verdict::Undetermined => "  (undetermined: record too short)",
                Verdict::Diverged => "  (diverged)",
            }
        );
    }
    for (stage, w) in sweep.worth.enumerate() {
        let name = &format!("u{}'", stage.mesh_coordinate());
        let j = stage.index();
        outln!(
            "{name}: best phase {:.6} (RMS {}, {} m/s), worst {:.6} (RMS {}, {} m/s): the best phase \
             lowers the RMS by {:.1} %",
            w.best_phase,
            sig(w.rms_min),
            sig(units.velocity_m_per_s(w.rms_min)),
            w.worst_phase,
            sig(w.rms_max),
            sig(units.velocity_m_per_s(w.rms_max)),
            w.reduction_percent
        );
        if sweep.responses.responses.len() > 1 {
            coexisting_lines(
                name,
                j,
                &sweep,
                w.reduction_percent,
                &model,
                half_width,
                a.phase_tol,
            );
        } else if w.no_effect {
            outln!(
                "{name}: phase has no effect (max - min = {:.2e} < tolerance {:.2e})",
                w.rms_max - w.rms_min,
                w.tolerance
            );
        } else if w.optimal.is_empty() {
            outln!(
                "{name}: no minimum deeper than the tolerance {:.2e}",
                w.tolerance
            );
        } else {
            let list: Vec<String> = w
                .optimal
                .iter()
                .map(|o| format!("{:.6} (RMS {})", o.phase, sig(o.rms)))
                .collect();
            outln!("{name}: optimal phases {}", list.join(", "));
            if let Some(r) = sweep.responses.responses.first() {
                robust_lines(name, &robust(&model, &sweep, r, j, half_width), a.phase_tol);
            }
        }
    }
    if let Some(line) =
        super::verdict_counts_text(&VerdictCounts::of(sweep.cells.iter().map(|c| c.verdict)))
    {
        outln!("verdict {line}");
    }
    Ok(())
}

/// The robustness and assembly instruction of response `r`'s optimal phases of stage `j`.
fn robust(
    model: &Model,
    sweep: &PhaseSweep,
    r: &gearphase::sweep::Response,
    j: usize,
    half_width: f64,
) -> Vec<Robust> {
    let samples = &sweep.rms[j];
    r.robust(j, samples, half_width, sweep.phase_range)
        .into_iter()
        .map(|robust| Robust {
            assembly: assembly(&model.phasing, robust.phase),
            robust,
        })
        .collect()
}

/// One line per optimal phase: its assembly instruction and what survives the assembly error.
fn robust_lines(name: &str, list: &[Robust], tol: PhaseTolerance) {
    for r in list {
        let (o, asm) = (&r.robust, &r.assembly);
        outln!(
            "{name}:   phi {:.6}: turn gear 3 {} deg against gear 2 ({} teeth of gear 3); within \
             +-{tol} ({} cycles) the RMS reaches {}, the reduction that survives is {:.1} %{}",
            o.phase,
            sig(asm.gear3_degrees),
            sig(asm.gear3_teeth),
            sig(o.half_width),
            sig(o.worst_rms),
            o.surviving_reduction_percent,
            if o.leaves_response {
                " (the error reaches past this response)"
            } else {
                ""
            }
        );
    }
}

/// Where several responses coexist: the jump said as such, then each response's worth.
fn coexisting_lines(
    name: &str,
    j: usize,
    sweep: &PhaseSweep,
    overall: f64,
    model: &Model,
    half_width: f64,
    tol: PhaseTolerance,
) {
    let rs = &sweep.responses;
    let between: Vec<String> = rs
        .coexisting_between
        .iter()
        .map(|[a, b]| {
            if rs.coexisting_between.len() == 1 && rs.responses.iter().all(|r| r.full_range) {
                "at every phase".to_string()
            } else {
                format!("between phi {a:.6} and {b:.6}")
            }
        })
        .collect();
    let each: Vec<String> = rs
        .responses
        .iter()
        .map(|r| format!("{:.1} %", r.worth(j).reduction_percent))
        .collect();
    if between.is_empty() {
        outln!(
            "{name}: {} responses meeting at jumps (none coexists with another at a grid phase); \
             the {overall:.1} % includes the jumps, the phase effect on each is {}",
            rs.responses.len(),
            each.join(" and ")
        );
    } else {
        outln!(
            "{name}: {} coexisting responses {}; the {overall:.1} % is the jump between them, the \
             phase effect on each is {}",
            rs.responses.len(),
            between.join(", "),
            each.join(" and ")
        );
    }
    for (k, r) in rs.responses.iter().enumerate() {
        let w = r.worth(j);
        let arc = if r.full_range {
            "every phase".to_string()
        } else {
            format!("phi {:.6} to {:.6}", r.phi_from, r.phi_to)
        };
        let optimal = &r.optimal[j];
        let list: Vec<String> = optimal
            .iter()
            .map(|o| format!("{:.6} (RMS {})", o.phase, sig(o.rms)))
            .collect();
        outln!(
            "{name}: response {} ({arc}): RMS {} to {}, best phase {:.6} lowers it by {:.1} %; \
             optimal phases {}",
            k + 1,
            sig(w.rms_min),
            sig(w.rms_max),
            w.best_phase,
            w.reduction_percent,
            if list.is_empty() {
                "none".to_string()
            } else {
                list.join(", ")
            }
        );
        robust_lines(name, &robust(model, sweep, r, j, half_width), tol);
    }
}

/// The curve as CSV after the run record: `omega_nd`, `input_rpm`, `mesh_hz`, `phi_cycles`,
/// each stage's `rms_u{k}_dot_nd` and `impact_stage{i}`, `periodic`, `steady`, `verdict`,
/// `period_mesh_cycles`.
fn write_curve(
    w: &mut dyn std::io::Write,
    sweep: &PhaseSweep,
    units: &Units,
    run: &Provenance,
) -> std::io::Result<()> {
    run.write_csv_comment(w)?;
    let stages: Vec<Stage> = sweep.worth.stages().collect();
    let mut header = vec![format!("omega_nd,{SPEED_COLUMNS},phi_cycles")];
    header.extend(stages.iter().map(|s| s.mesh_key("rms_", "_dot_nd")));
    header.extend(stages.iter().map(|s| format!("impact_stage{}", s.number())));
    header.extend(["periodic", "steady", "verdict", "period_mesh_cycles"].map(String::from));
    writeln!(w, "{}", header.join(","))?;
    let speed = format!("{},{}", sweep.omega, units.speed_columns(sweep.omega));
    for c in &sweep.cells {
        write!(w, "{speed},{}", c.phase)?;
        for v in &c.rms {
            write!(w, ",{v}")?;
        }
        for i in &c.impact {
            write!(w, ",{i}")?;
        }
        writeln!(
            w,
            ",{},{},{},{}",
            c.periodic,
            c.steady,
            c.verdict,
            c.period_mesh_cycles
                .map_or(String::new(), |p| p.to_string())
        )?;
    }
    Ok(())
}

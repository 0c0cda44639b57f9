//! Command-line arguments shared by the subcommands: gear-set parameters and solver settings.

use std::ffi::OsStr;
use std::marker::PhantomData;
use std::path::Path;
use std::str::FromStr;

use clap::builder::{PossibleValue, StringValueParser, TypedValueParser};
use clap::{Arg, Args, Command};
use strum::VariantArray;

use gearphase::Model;
use gearphase::params::{ContactRatioMode, Each, GearTrainParams, Spread};
use gearphase::phase::MAX_PHASE_MAGNITUDE;
use gearphase::solve::{Engine, OperatingPoint, Phases, RmsMethod, SolveSettings, Steady};
use gearphase::stage::{MAX_STAGES, Pair, PerStage};
use gearphase::stiffness::{StiffnessMethod, Tvms};
use gearphase::units::{Speed, Units};

/// Parses a value of one of the library's enums by its one spelling (the library's `FromStr`,
/// whose error names the allowed values) and lists the spellings in --help.
#[derive(Clone)]
pub struct Choice<T>(PhantomData<T>);

impl<T> Choice<T> {
    pub fn new() -> Self {
        Choice(PhantomData)
    }
}

impl<T> TypedValueParser for Choice<T>
where
    T: VariantArray + Copy + Into<&'static str> + FromStr<Err = String> + Send + Sync + 'static,
{
    type Value = T;

    fn parse_ref(&self, cmd: &Command, arg: Option<&Arg>, value: &OsStr) -> Result<T, clap::Error> {
        StringValueParser::new()
            .try_map(|s| s.parse::<T>())
            .parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            T::VARIANTS.iter().map(|&v| PossibleValue::new(v.into())),
        ))
    }
}

/// Tooth counts as given on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Teeth(pub Vec<u32>);

/// A comma-separated list of numbers as given on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct List(pub Vec<f64>);

/// The one rule for a number on the command line, whatever the option: written as Rust reads
/// it, with no spaces around it (clap's own numeric options refuse `' 1'` too).
pub fn parse_number(t: &str) -> Result<f64, String> {
    t.parse::<f64>()
        .map_err(|_| format!("'{t}' is not a number (write numbers without spaces, as 0.05)"))
}

/// Parse `Z1,Z2,...,Z2n` as whole tooth counts: one driver and one driven gear per stage, 1 to
/// [`MAX_STAGES`] stages.
pub fn parse_teeth(s: &str) -> Result<Teeth, String> {
    let teeth: Result<Vec<u32>, String> = s
        .split(',')
        .map(|t| {
            t.parse::<u32>()
                .map_err(|_| format!("'{t}' is not a whole number of teeth (allowed: whole numbers from 5 to 10000, written without spaces, as Z1,Z2,Z3,Z4)"))
        })
        .collect();
    let teeth = teeth?;
    let n = teeth.len();
    if n % 2 == 1 {
        return Err(format!(
            "need an even number of tooth counts, one driver and one driven gear per stage \
             (Z1,Z2 for a single pair up to Z1,...,Z{} for {MAX_STAGES} stages), got {n}",
            2 * MAX_STAGES
        ));
    }
    if n > 2 * MAX_STAGES {
        return Err(format!(
            "{n} tooth counts are {} stages; a train has at most {MAX_STAGES} stages ({} tooth \
             counts)",
            n / 2,
            2 * MAX_STAGES
        ));
    }
    // the same bounds as the library's (params.rs), so that both ends are usage errors
    if let Some(z) = teeth.iter().find(|&&z| !(5..=10_000).contains(&z)) {
        let what = if *z < 5 { "too few" } else { "too many" };
        return Err(format!(
            "{z} teeth is {what} (allowed: whole numbers from 5 to 10000)"
        ));
    }
    Ok(Teeth(teeth))
}

/// Parse a comma-separated list of numbers ([`parse_number`] each).
pub fn parse_list(s: &str) -> Result<List, String> {
    s.split(',')
        .map(parse_number)
        .collect::<Result<Vec<f64>, String>>()
        .map(List)
}

/// Parse `--phase`: a comma-separated list of phases, each finite and small enough to keep its
/// fraction ([`check_phase`]).
pub fn parse_phases(s: &str) -> Result<List, String> {
    let list = parse_list(s)?;
    for &p in &list.0 {
        check_phase(p).map_err(|e| e.to_string())?;
    }
    Ok(list)
}

/// A phase the command line accepts: finite, of magnitude at most [`MAX_PHASE_MAGNITUDE`].
pub fn check_phase(p: f64) -> anyhow::Result<f64> {
    if !(p.is_finite() && p.abs() <= MAX_PHASE_MAGNITUDE) {
        anyhow::bail!(
            "the phase {} is not a finite number of magnitude at most {} mesh cycles (a larger \
             one loses its fraction in double precision; phases are periodic, so give the \
             phase within one cycle)",
            gearphase::numfmt::num(p),
            gearphase::numfmt::num(MAX_PHASE_MAGNITUDE)
        );
    }
    Ok(p)
}

/// `--stiffness`: a method by its one spelling, or a single-pair stiffness in N/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StiffnessArg {
    Method(StiffnessMethod),
    Value(f64),
}

/// Parse `--stiffness`: a method name, else a positive number of N/m.
pub fn parse_stiffness(s: &str) -> Result<StiffnessArg, String> {
    match s.parse::<StiffnessMethod>() {
        Ok(m) => Ok(StiffnessArg::Method(m)),
        Err(e) => match s.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(StiffnessArg::Value(v)),
            Ok(v) => Err(format!("{v} N/m is not a positive stiffness")),
            Err(_) => Err(format!("{e}, or a positive stiffness in N/m")),
        },
    }
}

/// `n` in words, as the messages count values.
fn count_word(n: usize) -> String {
    match n {
        1 => "one".into(),
        2 => "two".into(),
        3 => "three".into(),
        4 => "four".into(),
        n => n.to_string(),
    }
}

/// One value for every gear, or one per gear in gear order, of a train of `stages`.
fn per_gear(name: &str, v: &[f64], stages: usize) -> anyhow::Result<PerStage<Pair<f64>>> {
    let gears = 2 * stages;
    let all = match v {
        [a] => vec![*a; gears],
        v if v.len() == gears => v.to_vec(),
        _ => {
            let list: Vec<String> = (1..=gears).map(|i| format!("D{i}")).collect();
            anyhow::bail!(
                "invalid --{name}: give one value for all gears or {} ({})",
                count_word(gears),
                list.join(",")
            )
        }
    };
    Ok(PerStage::from_gears(all)?)
}

/// One value for every stage, or one per stage, of a train of `stages`.
fn per_stage(name: &str, v: &[f64], stages: usize) -> anyhow::Result<PerStage<f64>> {
    match v {
        [a] => Ok(PerStage::splat(stages, *a)),
        v if v.len() == stages => Ok(PerStage::try_from(v.to_vec())?),
        _ => {
            let all = if stages == 2 {
                "both stages".to_string()
            } else {
                format!("all {stages} stages")
            };
            let list: Vec<String> = PerStage::splat(stages, ())
                .stages()
                .map(|s| format!("stage {s}"))
                .collect();
            anyhow::bail!(
                "invalid --{name}: give one value for {all} or {} values ({})",
                count_word(stages),
                list.join(",")
            )
        }
    }
}

/// One value for every stage (or shaft), or one each, of a train of `stages`.
fn spread(name: &str, v: &[f64], each: Each, stages: usize) -> anyhow::Result<Spread> {
    let count = each.count(stages);
    if v.len() != 1 && v.len() != count {
        let what = match each {
            Each::Stage => "stage",
            Each::Shaft => "intermediate shaft",
        };
        if count == 0 {
            anyhow::bail!(
                "invalid --{name}: a single gear pair has no intermediate shaft; give one value"
            );
        }
        let list: Vec<String> = (0..count).map(|i| each.name(i)).collect();
        anyhow::bail!(
            "invalid --{name}: give one value for every {what} or {} values ({}) for {stages} \
             stages, got {}",
            count_word(count),
            list.join(","),
            v.len()
        );
    }
    Ok(Spread::each(v.to_vec()).expect("a parsed list is never empty"))
}

/// The gear set: a preset (by name or TOML path) and overrides.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Gear set")]
pub struct ParamArgs {
    /// Preset name (ratio1, ratio2, ratio3, defaults) or path to a TOML file
    #[arg(long, value_name = "NAME|PATH", default_value = "ratio1")]
    pub preset: String,
    /// Teeth of gears 1 to 2n in gear order, 1 to 4 stages: stage i meshes gears 2i-1 and 2i,
    /// intermediate shaft i carries gears 2i and 2i+1 (Z1,Z2 is a single pair)
    #[arg(long, value_name = "Z1,Z2,..", value_parser = parse_teeth)]
    pub teeth: Option<Teeth>,
    /// Module [mm]
    #[arg(long, value_name = "MM")]
    pub module_mm: Option<f64>,
    /// Face width [mm]
    #[arg(long, value_name = "MM")]
    pub face_width_mm: Option<f64>,
    /// Pressure angle [deg]
    #[arg(long, value_name = "DEG")]
    pub pressure_angle_deg: Option<f64>,
    /// Addendum coefficient ha*
    #[arg(long, value_name = "COEFF")]
    pub addendum_coeff: Option<f64>,
    /// Clearance coefficient c*
    #[arg(long, value_name = "COEFF")]
    pub clearance_coeff: Option<f64>,
    /// Load torque on gear 4 [N m] (the input torque follows from static balance)
    #[arg(long, value_name = "NM")]
    pub torque: Option<f64>,
    /// Half backlash b [mm], one value for every stage or B1,B2,.. (one per stage)
    #[arg(long, value_name = "MM[,MM..]", value_parser = parse_list, allow_hyphen_values = true)]
    pub backlash_mm: Option<List>,
    /// Mesh damping ratio, one value for every stage or one per stage
    #[arg(long, value_name = "RATIO[,RATIO..]", value_parser = parse_list, allow_hyphen_values = true)]
    pub zeta_m: Option<List>,
    /// Shaft damping ratio, one value for every intermediate shaft or one per shaft
    #[arg(long, value_name = "RATIO[,RATIO..]", value_parser = parse_list, allow_hyphen_values = true)]
    pub zeta_s: Option<List>,
    /// Intermediate shaft diameter [mm], one value for every shaft or one per shaft
    #[arg(long, value_name = "MM[,MM..]", value_parser = parse_list, allow_hyphen_values = true)]
    pub shaft_diameter_mm: Option<List>,
    /// Intermediate shaft length [mm], one value for every shaft or one per shaft
    #[arg(long, value_name = "MM[,MM..]", value_parser = parse_list, allow_hyphen_values = true)]
    pub shaft_length_mm: Option<List>,
    /// Shaft torsional stiffness [N m/rad], one value for every shaft or one per shaft
    /// (overrides diameter and length)
    #[arg(long, value_name = "NM_PER_RAD[,..]", value_parser = parse_list, allow_hyphen_values = true)]
    pub ks: Option<List>,
    /// Single-pair mesh stiffness [N/m], one value or KT1,KT2 (overrides --stiffness)
    #[arg(long, value_name = "N_PER_M[,N_PER_M]", value_parser = parse_list, allow_hyphen_values = true)]
    pub kt: Option<List>,
    /// Single-pair stiffness: a method (iso6336, ishikawa, energy) or a value in N/m for both
    /// stages
    #[arg(long, value_name = "METHOD|N_PER_M", value_parser = parse_stiffness)]
    pub stiffness: Option<StiffnessArg>,
    /// Hub bore diameter [mm] for the energy method's fillet foundation: one value for all
    /// gears or D1,D2,D3,D4 (default: half the root diameter)
    #[arg(long, value_name = "MM[,MM,MM,MM]", value_parser = parse_list)]
    pub bore_mm: Option<List>,
    /// Gear inertias [kg m^2] (default: solid discs at the pitch radius)
    #[arg(long, value_name = "I1,I2,I3,I4", value_parser = parse_list, allow_hyphen_values = true)]
    pub inertia: Option<List>,
    /// Static transmission error amplitude e_a sin(2 pi s) [mm], one value or E1,E2
    #[arg(long, value_name = "MM[,MM]", value_parser = parse_list, allow_hyphen_values = true)]
    pub te_amplitude_mm: Option<List>,
    /// Stiffness in the dynamics: the rectangular wave (rect, the paper's) or the method's mesh
    /// curve (curve: a staircase of --tvms-levels levels per cycle in the exact engine)
    #[arg(long, value_parser = Choice::<Tvms>::new())]
    pub tvms: Option<Tvms>,
    /// Staircase levels per mesh cycle for --tvms curve in the exact engine (2 to 64)
    #[arg(long, value_name = "N")]
    pub tvms_levels: Option<u32>,
    /// Contact ratio used for the stiffness wave: the paper's formula or capped at interference
    #[arg(long, value_parser = Choice::<ContactRatioMode>::new())]
    pub contact_ratio: Option<ContactRatioMode>,
    /// Young's modulus [Pa]
    #[arg(long, value_name = "PA")]
    pub youngs_modulus_pa: Option<f64>,
    /// Poisson's ratio
    #[arg(long)]
    pub poisson: Option<f64>,
    /// Density [kg/m^3]
    #[arg(long, value_name = "KG_PER_M3")]
    pub density: Option<f64>,
}

impl ParamArgs {
    /// The preset's file, when `--preset` names one (not a built-in preset).
    pub fn preset_file(&self) -> Vec<(&'static str, &Path)> {
        let p = Path::new(&self.preset);
        if p.is_file() {
            vec![("--preset", p)]
        } else {
            Vec::new()
        }
    }

    /// The preset with every given flag applied, validated.
    pub fn params(&self) -> anyhow::Result<GearTrainParams> {
        let mut p = GearTrainParams::load(&self.preset)?;
        if let Some(t) = &self.teeth {
            p.set_teeth(PerStage::from_gears(t.0.clone())?);
            p.name = "custom".into();
        }
        let stages = p.stages();
        macro_rules! set {
            ($field:ident, $target:ident) => {
                if let Some(v) = self.$field {
                    p.$target = v;
                }
            };
        }
        set!(module_mm, module_mm);
        set!(face_width_mm, face_width_mm);
        set!(pressure_angle_deg, pressure_angle_deg);
        set!(torque, torque_out_nm);
        set!(addendum_coeff, addendum_coeff);
        set!(clearance_coeff, clearance_coeff);
        set!(contact_ratio, contact_ratio);
        set!(tvms, tvms);
        set!(tvms_levels, tvms_levels);
        set!(youngs_modulus_pa, youngs_modulus_pa);
        set!(poisson, poisson);
        set!(density, density);
        let stage = Each::Stage;
        if let Some(z) = &self.zeta_m {
            p.zeta_m = spread("zeta-m", &z.0, stage, stages)?;
        }
        let shaft = Each::Shaft;
        if let Some(z) = &self.zeta_s {
            p.zeta_s = spread("zeta-s", &z.0, shaft, stages)?;
        }
        if let Some(d) = &self.shaft_diameter_mm {
            p.shaft_diameter_mm = spread("shaft-diameter-mm", &d.0, shaft, stages)?;
        }
        if let Some(l) = &self.shaft_length_mm {
            p.shaft_length_mm = spread("shaft-length-mm", &l.0, shaft, stages)?;
        }
        if let Some(ks) = &self.ks {
            p.shaft_stiffness = Some(spread("ks", &ks.0, shaft, stages)?);
        }
        if let Some(b) = &self.backlash_mm {
            p.backlash_mm = per_stage("backlash-mm", &b.0, stages)?;
        }
        match self.stiffness {
            Some(StiffnessArg::Method(m)) => {
                p.stiffness = m;
                p.kt = None;
            }
            Some(StiffnessArg::Value(v)) => p.kt = Some(PerStage::splat(stages, v)),
            None => {}
        }
        if let Some(kt) = &self.kt {
            p.kt = Some(per_stage("kt", &kt.0, stages)?);
        }
        if let Some(d) = &self.bore_mm {
            p.bore_mm = Some(per_gear("bore-mm", &d.0, stages)?);
        }
        if let Some(e) = &self.te_amplitude_mm {
            p.te_amplitude_mm = per_stage("te-amplitude-mm", &e.0, stages)?;
        }
        if let Some(i) = &self.inertia {
            let gears = PerStage::from_gears(i.0.clone())
                .ok()
                .filter(|g| g.len() == stages)
                .ok_or_else(|| {
                    let list: Vec<String> = (1..=2 * stages).map(|k| format!("I{k}")).collect();
                    anyhow::anyhow!(
                        "invalid --inertia: give {} values {} [kg m^2]",
                        count_word(2 * stages),
                        list.join(",")
                    )
                })?;
            p.inertia = Some(gears);
        }
        p.validate()?;
        Ok(p)
    }
}

/// Steady-state settings.
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Solver")]
pub struct SolveArgs {
    /// Integration engine: exact (matrix exponentials, fast) or rk (Runge-Kutta reference)
    #[arg(long, default_value_t = SolveSettings::default().engine, value_parser = Choice::<Engine>::new())]
    pub engine: Engine,
    /// RMS measurement: sampled (uniform samples) or exact (integrated per segment; exact engine)
    #[arg(long, default_value_t = SolveSettings::default().rms, value_parser = Choice::<RmsMethod>::new())]
    pub rms: RmsMethod,
    /// Transient discarded, at least this many stage-I mesh cycles (rounded up to whole system periods)
    #[arg(long, value_name = "CYCLES", default_value_t = SolveSettings::default().transient_cycles)]
    pub transient_cycles: u32,
    /// Recorded window, at least this many stage-I mesh cycles (rounded up to whole system periods, at least 2)
    #[arg(long, value_name = "CYCLES", default_value_t = SolveSettings::default().record_cycles)]
    pub record_cycles: u32,
    /// Uniform samples per stage-I mesh cycle for RMS, time series and spectra
    #[arg(long, value_name = "N", default_value_t = SolveSettings::default().samples_per_cycle)]
    pub samples_per_cycle: u32,
    /// Runge-Kutta steps per stage-I mesh cycle (steps are also split at every stiffness switch)
    #[arg(long, value_name = "N", default_value_t = SolveSettings::default().steps_per_cycle)]
    pub steps_per_cycle: u32,
    /// Initial state u1,u2,u3,u1',u2',u3' (default: static equilibrium with mean stiffness)
    #[arg(long, value_name = "Y1,..,Y6", value_parser = parse_list, allow_hyphen_values = true)]
    pub initial_state: Option<List>,
    /// Steady state: march (transient + record), shoot (short transient, then the periodic
    /// orbit by Newton), or auto (the shot orbit only if stable and reached by marching, else march)
    #[arg(long, default_value_t = SolveSettings::default().steady, value_parser = Choice::<Steady>::new())]
    pub steady: Steady,
}

impl SolveArgs {
    pub fn settings(&self) -> anyhow::Result<SolveSettings> {
        let initial = match &self.initial_state {
            None => None,
            Some(v) => Some(
                gearphase::solve::StateVector::from_slice(v.0.as_slice()).ok_or_else(|| {
                    anyhow::anyhow!(
                        "invalid --initial-state: give the 2 (2n - 1) values of an n-stage train, \
                         displacements then velocities (six for two stages: u1,u2,u3,u1',u2',u3'; \
                         dimensionless)"
                    )
                })?,
            ),
        };
        let s = SolveSettings {
            engine: self.engine,
            transient_cycles: self.transient_cycles,
            record_cycles: self.record_cycles,
            samples_per_cycle: self.samples_per_cycle,
            steps_per_cycle: self.steps_per_cycle,
            initial,
            rms: self.rms,
            steady: self.steady,
            ..SolveSettings::default()
        };
        s.validate()?;
        Ok(s)
    }
}

/// Omega where `simulate`, `response` and the dashboard start: between the paper's resonances.
pub const DEFAULT_OMEGA: f64 = 0.8;

/// One speed in any of three units (at most one of them; docs/units.md).
#[derive(Args, Debug, Clone, Default)]
#[group(multiple = false)]
pub struct SpeedArgs {
    /// Dimensionless mesh frequency Omega = 2 pi f_m1 / omega_n (simulate, response and the
    /// dashboard start at 0.8 when no speed is given)
    #[arg(long)]
    pub omega: Option<f64>,
    /// Input-shaft speed [rpm] instead of --omega (Omega = 2 pi (rpm z1/60) / omega_n)
    #[arg(long, value_name = "RPM")]
    pub rpm: Option<f64>,
    /// Stage-I mesh frequency [Hz] instead of --omega (Omega = 2 pi f_m1 / omega_n)
    #[arg(long, value_name = "HZ")]
    pub mesh_hz: Option<f64>,
}

impl SpeedArgs {
    /// The speed given, or Omega `default`; an error names the option when none is given and
    /// there is no default, or the value is not a finite number > 0.
    pub fn speed(&self, default: Option<f64>) -> anyhow::Result<Speed> {
        let (name, speed) = match (self.omega, self.rpm, self.mesh_hz) {
            (Some(v), _, _) => ("omega", Speed::omega(v)),
            (_, Some(v), _) => ("rpm", Speed::rpm(v)),
            (_, _, Some(v)) => ("mesh-hz", Speed::mesh_hz(v)),
            _ => match default {
                Some(v) => ("omega", Speed::omega(v)),
                None => anyhow::bail!("give the speed: one of --omega, --rpm or --mesh-hz"),
            },
        };
        if !(speed.value.is_finite() && speed.value > 0.0) {
            anyhow::bail!(
                "invalid --{name} {}: the speed must be a finite number > 0",
                speed.value
            );
        }
        Ok(speed)
    }

    /// The Omega of the speed given (or of `default`) for `model`.
    pub fn omega(&self, model: &Model, default: Option<f64>) -> anyhow::Result<f64> {
        Ok(Units::of(model).omega(self.speed(default)?))
    }
}

/// The operating point: where `simulate` runs and where the dashboard starts.
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Operating point")]
pub struct PointArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Phase of each stage after the first against stage I, one per intermediate shaft
    /// (phi_2,...,phi_n) [that stage's mesh cycles]; reduced to the fundamental domain of the
    /// phase torus ([0, g/z2) for two stages). Default 0 for every shaft
    #[arg(long, value_name = "PHI[,PHI..]", value_parser = parse_phases, allow_hyphen_values = true)]
    pub phase: Option<List>,
}

impl PointArgs {
    /// The phases given (or zeros) for a train of `stages`, one per intermediate shaft.
    pub fn phases(&self, stages: usize) -> anyhow::Result<Vec<f64>> {
        phases_for(self.phase.as_ref().map(|l| l.0.as_slice()), stages)
    }

    /// The operating point for `model` (its natural frequency converts rpm and Hz).
    pub fn point(&self, model: &Model) -> anyhow::Result<OperatingPoint> {
        let phases = Phases::from_slice(&self.phases(model.teeth.len())?)?;
        Ok(OperatingPoint::with_phases(
            self.speed.omega(model, Some(DEFAULT_OMEGA))?,
            phases,
        ))
    }
}

/// `given` phases (zeros when `None`) checked against a train of `stages`: one per intermediate
/// shaft, or an error naming `--phase` and the count.
pub fn phases_for(given: Option<&[f64]>, stages: usize) -> anyhow::Result<Vec<f64>> {
    let shafts = stages.saturating_sub(1);
    match given {
        None => Ok(vec![0.0; shafts]),
        Some(p) if p.len() == shafts => Ok(p.to_vec()),
        Some(_) if shafts == 0 => anyhow::bail!(
            "invalid --phase: a single gear pair has no phase (no intermediate shaft); leave \
             --phase out"
        ),
        Some(p) => {
            let list: Vec<String> = (2..=stages).map(|j| format!("PHI{j}")).collect();
            anyhow::bail!(
                "invalid --phase: a train of {stages} stages has {} intermediate shaft{} and \
                 takes {} phase{} {} (stages II.. against stage I), got {}",
                count_word(shafts),
                if shafts == 1 { "" } else { "s" },
                count_word(shafts),
                if shafts == 1 { "" } else { "s" },
                list.join(","),
                p.len()
            )
        }
    }
}

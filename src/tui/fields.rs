//! The editable parameters of the Parameters pane: how each is shown, stepped and typed, and
//! the library rule that checks it before it is accepted.
//!
//! Every check here is cheap and the library's own: `GearTrainParams::validate` for the gear
//! set (its ranges; the geometry and the model's conditioning are checked by `Model::new` on
//! the model worker, whose refusal comes back to the row), `OperatingPoint::validate` and the
//! run limits `solve::cost::check_run` for Omega and phi (what every run of the command line
//! must pass), `SolveSettings::validate` for the steady-state mode. Omega is typed in any
//! unit [`Speed`] reads (Omega, input rpm, mesh Hz).

use strum::VariantArray;

use crate::params::GearTrainParams;
use crate::solve::{Phases, Steady};
use crate::stage::{MAX_STAGES, PerStage};
use crate::stiffness::StiffnessMethod;
use crate::units::{Speed, Units};
use crate::{OperatingPoint, SolveSettings};

use super::study::{MapRange, Study};
use super::text::error_text;

/// One row of the Parameters pane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The number of stages (1 to 4): a stage added repeats the last one's teeth.
    Stages,
    /// Teeth of gear `i + 1`.
    Teeth(usize),
    /// The phase of intermediate shaft `i + 1` of `shafts` (stage-(i+2) mesh cycles).
    Phase(usize, usize),
    Omega,
    /// The Omega range of the map.
    MapOmega,
    Module,
    FaceWidth,
    /// Load torque on the last gear [N m].
    Torque,
    /// Half backlash of each stage \[mm\]: one value for all, or typed as a list per stage.
    Backlash,
    ZetaMesh,
    ZetaShaft,
    Stiffness,
    /// How the sweep, the map and the status bar's steady state are found.
    Steady,
}

/// The rows in display order for a train of `stages` stages: its `2 n` tooth counts and its
/// `n - 1` shaft phases (none for a single pair).
pub fn rows(stages: usize) -> Vec<Field> {
    let mut rows = vec![Field::Stages];
    rows.extend((0..2 * stages).map(Field::Teeth));
    let shafts = stages.saturating_sub(1);
    rows.extend((0..shafts).map(|i| Field::Phase(i, shafts)));
    rows.extend([
        Field::Omega,
        Field::MapOmega,
        Field::Module,
        Field::FaceWidth,
        Field::Torque,
        Field::Backlash,
        Field::ZetaMesh,
        Field::ZetaShaft,
        Field::Stiffness,
        Field::Steady,
    ]);
    rows
}

/// What an accepted edit changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Proposal {
    /// A gear set within the library's ranges (its model is built on the model worker).
    Params(Box<GearTrainParams>),
    /// An operating point the library would run.
    Point(OperatingPoint),
    MapRange(MapRange),
    Settings(SolveSettings),
}

impl Field {
    pub fn label(self) -> String {
        match self {
            Field::Stages => "stages".into(),
            Field::Teeth(i) => format!("z{}", i + 1),
            // a two-stage train has the one phase of the paper
            Field::Phase(_, 1) => "phase phi".into(),
            Field::Phase(i, _) => format!("phase phi{}", i + 1),
            Field::Omega => "Omega".into(),
            Field::MapOmega => "map Omega".into(),
            Field::Module => "module".into(),
            Field::FaceWidth => "face width".into(),
            Field::Torque => "load Tout".into(),
            Field::Backlash => "backlash b".into(),
            Field::ZetaMesh => "zeta mesh".into(),
            Field::ZetaShaft => "zeta shaft".into(),
            Field::Stiffness => "stiffness".into(),
            Field::Steady => "steady".into(),
        }
    }

    pub fn unit(self, study: &Study) -> &'static str {
        match self {
            Field::Phase(..) => "cyc",
            Field::Module | Field::FaceWidth | Field::Backlash => "mm",
            Field::Torque => "N m",
            Field::MapOmega if study.map_range.follows => "auto",
            _ => "",
        }
    }

    /// The value as shown.
    pub fn show(self, study: &Study) -> String {
        let p = &study.params;
        match self {
            Field::Stages => p.stages().to_string(),
            Field::Teeth(i) => p.teeth.gears().nth(i).map_or("-".into(), u32::to_string),
            Field::Phase(i, _) => fixed(phase_of(study, i), 4),
            Field::Omega => fixed(study.op.omega, 3),
            Field::MapOmega => {
                let r = study.map_range;
                format!("{}-{}", short(r.lo), short(r.hi))
            }
            Field::Module => fixed(p.module_mm, 2),
            Field::FaceWidth => fixed(p.face_width_mm, 1),
            Field::Torque => fixed(p.torque_out_nm, 0),
            Field::Backlash => {
                let first = p.backlash_mm[0];
                if p.backlash_mm.iter().all(|&b| b == first) {
                    fixed(first, 3)
                } else {
                    let all: Vec<String> = p.backlash_mm.iter().map(|&b| fixed(b, 3)).collect();
                    all.join("/")
                }
            }
            Field::ZetaMesh => spread(&p.zeta_m),
            Field::ZetaShaft => spread(&p.zeta_s),
            Field::Stiffness => match p.kt {
                Some(_) => "direct k_t".into(),
                None => p.stiffness.to_string(),
            },
            Field::Steady => study.settings.steady.to_string(),
        }
    }

    /// Fine step (coarse is ten times, five teeth for tooth counts).
    fn step(self, study: &Study) -> f64 {
        match self {
            Field::Stages | Field::Teeth(_) | Field::Stiffness | Field::Steady => 1.0,
            Field::Phase(i, _) => phase_side(study, i) / 40.0,
            Field::Omega => 0.01,
            Field::MapOmega => 1.0,
            Field::Module => 0.1,
            Field::FaceWidth => 1.0,
            Field::Torque => 10.0,
            Field::ZetaMesh | Field::ZetaShaft | Field::Backlash => 0.005,
        }
    }

    /// Step the value by `dir` (+1 or -1) fine steps, or coarse steps.
    pub fn nudge(self, study: &Study, dir: i32, coarse: bool) -> Result<Proposal, String> {
        let scale = match (self, coarse) {
            (_, false) => 1.0,
            (Field::Teeth(_), true) => 5.0,
            (Field::Stages, true) => 1.0,
            (_, true) => 10.0,
        };
        let step = self.step(study);
        let delta = dir as f64 * scale * step;
        let p = &study.params;
        match self {
            Field::Teeth(i) => {
                let z = *p.teeth.gear(i) as i64 + delta as i64;
                let z = u32::try_from(z).map_err(|_| {
                    format!(
                        "invalid teeth z{} = {z}: must be a whole number from 5 to 10000",
                        i + 1
                    )
                })?;
                self.set_number(study, z as f64)
            }
            Field::Stiffness => {
                let all = StiffnessMethod::ALL;
                let k = all.iter().position(|m| *m == p.stiffness).unwrap_or(0);
                with_stiffness(p, all[cycle(k, dir, all.len())])
            }
            Field::Steady => {
                let all = Steady::VARIANTS;
                let k = all.iter().position(|&s| s == study.settings.steady);
                with_steady(study, all[cycle(k.unwrap_or(0), dir, all.len())])
            }
            Field::MapOmega => {
                // a fine step moves the window by a tenth of its ratio, a coarse one by all of it
                let r = study.map_range;
                let factor = (r.hi / r.lo).powf(if coarse { 1.0 } else { 0.1 } * dir as f64);
                map_range(study, r.lo * factor, r.hi * factor)
            }
            Field::Phase(i, _) => self.set_number(study, phase_of(study, i) + delta),
            _ => {
                // round to a thousandth of the step so repeated steps stay readable
                let v = self.number(study) + delta;
                let grain = step * 1e-3;
                self.set_number(study, (v / grain).round() * grain)
            }
        }
    }

    fn number(self, study: &Study) -> f64 {
        let p = &study.params;
        match self {
            Field::Stages => p.stages() as f64,
            Field::Teeth(i) => *p.teeth.gear(i) as f64,
            Field::Phase(i, _) => phase_of(study, i),
            Field::Omega => study.op.omega,
            Field::Module => p.module_mm,
            Field::FaceWidth => p.face_width_mm,
            Field::Torque => p.torque_out_nm,
            Field::Backlash => p.backlash_mm[0],
            Field::ZetaMesh => p.zeta_m.first(),
            Field::ZetaShaft => p.zeta_s.first(),
            Field::MapOmega | Field::Stiffness | Field::Steady => 0.0,
        }
    }

    /// Parse typed text; Omega also takes input rpm and mesh Hz (`43000rpm`, `8.6kHz`),
    /// converted with the gear set's units; the map's range `lo-hi` or `auto`.
    pub fn parse(self, study: &Study, text: &str) -> Result<Proposal, String> {
        let t = text.trim();
        match self {
            Field::Omega => {
                // a plain number is Omega, checked by the operating point's own rule
                let omega = match t.parse::<f64>() {
                    Ok(v) => v,
                    Err(_) => {
                        let speed: Speed = t.parse().map_err(|e: crate::Error| error_text(&e))?;
                        Units::of(&study.model).omega(speed)
                    }
                };
                self.set_number(study, omega)
            }
            Field::MapOmega => parse_map_range(study, t),
            Field::Stiffness => with_stiffness(&study.params, t.parse()?),
            Field::Stages => {
                let n: usize = t.parse().map_err(|_| stages_refusal(t))?;
                self.set_number(study, n as f64)
            }
            Field::Backlash if t.contains(',') => {
                let list: Vec<f64> = t
                    .split(',')
                    .map(|v| v.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| format!("'{t}' is not a list of numbers for backlash b"))?;
                backlash_list(study, list)
            }
            Field::Steady => {
                let steady: Steady = t.parse()?;
                with_steady(study, steady)
            }
            Field::Teeth(i) => {
                let z: u32 = t.parse().map_err(|_| {
                    format!(
                        "'{t}' is not a whole number of teeth for z{} (allowed: whole numbers \
                         from 5 to 10000)",
                        i + 1
                    )
                })?;
                self.set_number(study, z as f64)
            }
            _ => {
                let v: f64 = t
                    .parse()
                    .map_err(|_| format!("'{t}' is not a number for {}", self.label()))?;
                self.set_number(study, v)
            }
        }
    }

    /// Apply a numeric value, checked by the library's rules.
    fn set_number(self, study: &Study, v: f64) -> Result<Proposal, String> {
        let mut q = study.params.clone();
        match self {
            Field::Stages => return with_stages(&study.params, v),
            Field::Teeth(i) => {
                *q.teeth.gear_mut(i) = v as u32;
                q.name = "custom".into();
            }
            Field::Phase(i, _) => {
                let mut phases = study.op.phases.as_slice().to_vec();
                let Some(slot) = phases.get_mut(i) else {
                    return Err(format!(
                        "phase phi{} waits for the model of the new gear set",
                        i + 1
                    ));
                };
                *slot = v;
                let phases = Phases::from_slice(&phases).map_err(|e| error_text(&e))?;
                let op = OperatingPoint::with_phases(study.op.omega, phases);
                return check_point(study, op).map(Proposal::Point);
            }
            Field::Omega => return check_point(study, study.op.with_omega(v)).map(Proposal::Point),
            Field::Module => q.module_mm = v,
            Field::FaceWidth => q.face_width_mm = v,
            Field::Torque => q.torque_out_nm = v,
            Field::Backlash => q.backlash_mm.iter_mut().for_each(|b| *b = v),
            Field::ZetaMesh => q.zeta_m = v.into(),
            Field::ZetaShaft => q.zeta_s = v.into(),
            Field::MapOmega | Field::Stiffness | Field::Steady => {}
        }
        check_params(q)
    }
}

/// The phase of shaft `i` at the operating point.
fn phase_of(study: &Study, i: usize) -> f64 {
    study.op.phases.as_slice().get(i).copied().unwrap_or(0.0)
}

/// The side of the phase torus's fundamental box along shaft `i` (for two stages the phasing
/// range `g/z2`).
pub fn phase_side(study: &Study, i: usize) -> f64 {
    if study.stages() == 2 {
        return study.model.phasing.phase_range();
    }
    study
        .model
        .torus
        .fundamental_sides()
        .get(i)
        .copied()
        .unwrap_or(1.0)
}

fn stages_refusal(t: &str) -> String {
    format!("invalid stages {t}: a train has 1 to {MAX_STAGES} stages (a whole number)")
}

/// The gear set with `n` stages: the last ones dropped, or the last stage's teeth repeated for
/// each one added; every per-stage list is cut, or extended by its last value.
fn with_stages(p: &GearTrainParams, n: f64) -> Result<Proposal, String> {
    if !(n.fract() == 0.0 && (1.0..=MAX_STAGES as f64).contains(&n)) {
        return Err(stages_refusal(&format!("{n}")));
    }
    let n = n as usize;
    let mut gears: Vec<u32> = p.teeth.gears().copied().collect();
    while gears.len() < 2 * n {
        gears.push(gears[gears.len() - 2]);
    }
    gears.truncate(2 * n);
    let mut q = p.clone();
    q.teeth = PerStage::from_gears(gears).map_err(|e| e.to_string())?;
    q.backlash_mm = resized(&q.backlash_mm, n);
    q.te_amplitude_mm = resized(&q.te_amplitude_mm, n);
    q.kt = q.kt.as_ref().map(|v| resized(v, n));
    q.bore_mm = q.bore_mm.as_ref().map(|v| resized(v, n));
    q.inertia = q.inertia.as_ref().map(|v| resized(v, n));
    q.name = "custom".into();
    check_params(q)
}

/// `list` cut to `n` stages, or extended by its last value.
fn resized<T: Clone>(list: &PerStage<T>, n: usize) -> PerStage<T> {
    PerStage::from_fn(n, |s| list[s.index().min(list.len() - 1)].clone())
}

/// The half backlash typed per stage.
fn backlash_list(study: &Study, list: Vec<f64>) -> Result<Proposal, String> {
    let n = study.params.stages();
    if list.len() != n {
        return Err(format!(
            "invalid backlash b: {} values for {n} stage{} (type one value for all, or one per \
             stage, stage I first)",
            list.len(),
            if n == 1 { "" } else { "s" }
        ));
    }
    let mut q = study.params.clone();
    q.backlash_mm = PerStage::from_fn(n, |s| list[s.index()]);
    check_params(q)
}

/// Index `k` stepped by `dir` round `n` entries.
fn cycle(k: usize, dir: i32, n: usize) -> usize {
    (k as i64 + dir as i64).rem_euclid(n as i64) as usize
}

/// The operating point `op` if the library would run it for the study's model: the operating
/// point's own rule, then the steps, time and memory limits every run checks before it starts
/// (`solve::cost::check_run`, as `gearphase simulate` does).
pub fn check_point(study: &Study, op: OperatingPoint) -> Result<OperatingPoint, String> {
    op.validate_for(study.stages())
        .map_err(|e| error_text(&e))?;
    // a train the engines do not simulate runs nothing (its workers say why): no run to price
    if super::study::require_simulated(&study.model).is_ok() {
        crate::solve::cost::check_run(&study.model, op, &study.settings)
            .map_err(|e| error_text(&e))?;
    }
    Ok(op)
}

/// A gear set within the library's ranges; its model is built on the model worker.
fn check_params(q: GearTrainParams) -> Result<Proposal, String> {
    q.validate().map_err(|e| error_text(&e))?;
    Ok(Proposal::Params(Box::new(q)))
}

fn with_stiffness(p: &GearTrainParams, method: StiffnessMethod) -> Result<Proposal, String> {
    let mut q = p.clone();
    q.stiffness = method;
    q.kt = None;
    check_params(q)
}

fn with_steady(study: &Study, steady: Steady) -> Result<Proposal, String> {
    let s = SolveSettings {
        steady,
        ..study.settings.clone()
    };
    s.validate().map_err(|e| error_text(&e))?;
    Ok(Proposal::Settings(s))
}

/// `lo-hi` (or `lo:hi`, `lo..hi`), or `auto` for a range that follows the operating point.
fn parse_map_range(study: &Study, t: &str) -> Result<Proposal, String> {
    if t.eq_ignore_ascii_case("auto") {
        let r = MapRange {
            follows: true,
            ..study.map_range
        };
        return Ok(Proposal::MapRange(r.following(study.op.omega)));
    }
    let bad = || format!("'{t}' is not a map range: type lo-hi in Omega (e.g. 0.3-1.8), or auto");
    let (a, b) = ["..", ":", "-"]
        .iter()
        .find_map(|sep| t.split_once(sep))
        .ok_or_else(bad)?;
    let lo: f64 = a.trim().parse().map_err(|_| bad())?;
    let hi: f64 = b.trim().parse().map_err(|_| bad())?;
    map_range(study, lo, hi)
}

/// A fixed map range from `lo` to `hi`: both valid operating points, `lo < hi`, and the run
/// at `lo` (the costliest Omega: the exact engine's substeps grow as `1/Omega`) within the
/// library's limits.
fn map_range(study: &Study, lo: f64, hi: f64) -> Result<Proposal, String> {
    let (lo, hi) = (round_to(lo), round_to(hi));
    check_point(study, study.op.with_omega(hi))?;
    check_point(study, study.op.with_omega(lo))?;
    if lo >= hi {
        return Err(format!(
            "invalid map range {}-{}: the lower Omega must be below the upper",
            short(lo),
            short(hi)
        ));
    }
    Ok(Proposal::MapRange(MapRange {
        lo,
        hi,
        follows: false,
    }))
}

/// `x` to four significant digits (so stepped ranges stay readable).
fn round_to(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = 10f64.powi(3 - x.log10().floor() as i32);
    (x * scale).round() / scale
}

/// A range end as short as it reads: `0.3`, `1.8`, `0.0562`.
pub fn short(x: f64) -> String {
    let t = format!("{x:.4}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "0" { format!("{x:.1e}") } else { t }
}

/// A value for every stage or shaft, or the values one each joined by `/` (as backlash shows).
fn spread(v: &crate::params::Spread) -> String {
    let all: Vec<String> = v.values().iter().map(|&z| fixed(z, 3)).collect();
    all.join("/")
}

/// `x` with `decimals` decimals, or up to three more, or in exponent form, whichever first
/// shows it to 0.5 % (a load of 12.7 N m is not shown as `13`, an Omega of 0.0005 not as
/// `0.001`, a load of 1e-6 N m not as `0`).
pub fn fixed(x: f64, decimals: usize) -> String {
    for d in decimals..=decimals + 3 {
        let text = format!("{x:.d$}");
        let shown: f64 = text.parse().unwrap_or(x);
        if x == 0.0 || ((shown - x) / x).abs() <= 5e-3 {
            return text;
        }
    }
    format!("{x:.3e}")
}

#[cfg(test)]
mod tests {
    use super::{fixed, short};

    #[test]
    fn fixed_shows_the_value_to_half_a_percent() {
        assert_eq!(fixed(0.8, 3), "0.800");
        assert_eq!(fixed(400.0, 0), "400");
        assert_eq!(fixed(12.7, 0), "12.7");
        assert_eq!(fixed(0.0005, 3), "0.0005");
        assert_eq!(fixed(1e-6, 0), "1.000e-6");
        assert_eq!(fixed(0.0, 4), "0.0000");
    }

    #[test]
    fn range_ends_read_short() {
        assert_eq!(short(0.3), "0.3");
        assert_eq!(short(1.8), "1.8");
        assert_eq!(short(0.05623), "0.0562");
        assert_eq!(short(12.0), "12");
    }
}

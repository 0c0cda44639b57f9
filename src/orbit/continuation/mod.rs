//! Branches of periodic orbits by pseudo-arclength continuation in Omega or phi, with their
//! bifurcations located and the period-doubled branches switched to.
//!
//! A branch is a curve of fixed points of the period map in `x = (y, p)`. Each step predicts
//! along the unit tangent (`step::tangent`) and corrects with Newton on the extended system
//! (`step::correct`, Jacobian from `system`), so the branch is followed through folds.
//! Between consecutive points a change in the count of Floquet multipliers outside the unit
//! circle, or in the impact regime, is located by bisection (`locate`). The method is in
//! docs/branches.md.

mod cover;
mod locate;
mod point;
mod step;
mod switch;
mod system;
mod trace;

pub use cover::{Covering, Short, cover_range};
pub use point::BranchPoint;
pub use switch::{switch_at_period_doubling, switch_at_period_doubling_watched};

use nalgebra::Complex;
use serde::Serialize;

use super::{OrbitError, OrbitSettings};
use crate::error::Error;
use crate::model::Model;
use crate::solve::{OperatingPoint, SolveSettings};
use system::{System, join};

/// The continuation parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Parameter {
    /// The dimensionless mesh frequency.
    #[serde(rename = "omega")]
    Omega,
    /// The phase of stage II against stage I [stage-II mesh cycles].
    #[serde(rename = "phase")]
    Phase,
}

impl Parameter {
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Omega => "omega",
            Parameter::Phase => "phase",
        }
    }

    /// `base` with this parameter set to `p`.
    pub fn point(self, base: OperatingPoint, p: f64) -> OperatingPoint {
        match self {
            Parameter::Omega => OperatingPoint::new(p, base.phase()),
            Parameter::Phase => OperatingPoint::new(base.omega, p),
        }
    }

    pub fn value(self, op: OperatingPoint) -> f64 {
        match self {
            Parameter::Omega => op.omega,
            Parameter::Phase => op.phase(),
        }
    }
}

/// Settings of the continuation. Steps are arclengths in `(y, p)` (state in half clearances
/// and per tau, the parameter as is) relative to the state's scale `max(1, |y|_inf)`.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchSettings {
    /// Period multiple, tolerance (of the corrector too) and grazing speed of each orbit.
    pub orbit: OrbitSettings,
    pub initial_step: f64,
    pub min_step: f64,
    pub max_step: f64,
    /// Step growth after an easy correction, shrink after a failed one.
    pub grow: f64,
    pub shrink: f64,
    /// A correction in at most this many iterations is easy; the step then grows.
    pub easy_iterations: u32,
    pub corrector_iterations: u32,
    /// Branch points at most (a safeguard against a closed loop).
    pub max_points: usize,
    /// Bisection stops when the bracket is this short in `(y, p)`.
    pub locate_tolerance: f64,
    /// How far, as a fraction of the range's width, the branch may go beyond the start of
    /// its range (where a fold may turn it back) before it stops.
    pub overshoot: f64,
    /// The branch stops when the state's scale `max(1, |y|_inf)` exceeds this many times the
    /// first point's (an amplitude growing without bound).
    pub max_state_growth: f64,
    /// [`cover_range`]: branches restarted from marching at most, and points of all its
    /// branches at most (no restart once they are spent).
    pub max_restarts: usize,
    pub max_covering_points: usize,
}

impl Default for BranchSettings {
    fn default() -> Self {
        BranchSettings {
            orbit: OrbitSettings::default(),
            initial_step: 0.02,
            min_step: 1e-6,
            max_step: 0.1,
            grow: 1.5,
            shrink: 0.5,
            easy_iterations: 3,
            corrector_iterations: 10,
            max_points: 2000,
            locate_tolerance: 1e-7,
            overshoot: 0.5,
            max_state_growth: 100.0,
            max_restarts: 8,
            max_covering_points: 20_000,
        }
    }
}

impl BranchSettings {
    pub fn validate(&self) -> Result<(), Error> {
        self.orbit.validate()?;
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(name, v, "must be a finite number > 0"))
            }
        };
        positive("initial step", self.initial_step)?;
        positive("min step", self.min_step)?;
        positive("max step", self.max_step)?;
        positive("locate tolerance", self.locate_tolerance)?;
        positive("max state growth", self.max_state_growth)?;
        if self.max_points < 2 {
            return Err(Error::invalid(
                "max points",
                self.max_points,
                "must be at least 2",
            ));
        }
        if !(self.overshoot.is_finite() && self.overshoot >= 0.0) {
            return Err(Error::invalid(
                "overshoot",
                self.overshoot,
                "must be a finite number >= 0",
            ));
        }
        if !(self.min_step <= self.initial_step && self.initial_step <= self.max_step) {
            return Err(Error::invalid(
                "initial step",
                self.initial_step,
                "must lie between min step and max step",
            ));
        }
        if !(self.grow >= 1.0 && self.shrink > 0.0 && self.shrink < 1.0) {
            return Err(Error::invalid(
                "step growth/shrink",
                format!("{}/{}", self.grow, self.shrink),
                "growth must be >= 1 and shrink in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// What happens to the orbit at a bifurcation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum BifurcationKind {
    /// A real multiplier through +1: the branch turns back in the parameter (a jump).
    #[serde(rename = "fold")]
    Fold,
    /// A real multiplier through -1: a period-2k orbit branches off.
    #[serde(rename = "period-doubling")]
    PeriodDoubling,
    /// A complex pair through the unit circle: a torus branches off.
    #[serde(rename = "neimark-sacker")]
    NeimarkSacker,
    /// The impact regime changes (an orbit touches a backlash boundary tangentially), or
    /// the stability changes with no multiplier near the unit circle there.
    #[serde(rename = "grazing")]
    Grazing,
}

impl BifurcationKind {
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period-doubling",
            BifurcationKind::NeimarkSacker => "neimark-sacker",
            BifurcationKind::Grazing => "grazing",
        }
    }
}

/// A located bifurcation.
#[derive(Debug, Clone, PartialEq)]
pub struct Bifurcation {
    pub kind: BifurcationKind,
    /// The orbit at the located point (an end of the final bisection bracket).
    pub point: BranchPoint,
    /// The multiplier nearest the unit circle there.
    pub multiplier: Complex<f64>,
    /// Parameter values of the two branch points between which it was found.
    pub bracket: [f64; 2],
    /// Index of the branch point before it.
    pub after: usize,
    /// The tangent's parameter component changes sign across the bracket (a fold turns).
    pub parameter_turns: bool,
    /// A grazing point the continuation could not step through and stepped over instead
    /// (restarted past it with a longer step).
    pub stepped_over: bool,
}

/// How far a continuation has come: handed to the caller's watcher after every point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// The parameter of the newest point.
    pub parameter: f64,
    /// Points of the branch so far.
    pub points: usize,
}

/// Why the continuation stopped, and where (`at`: the parameter of the last point).
#[derive(Debug, Clone, PartialEq)]
pub enum BranchEnd {
    /// The branch reached the far end of its range (its last point lies on it).
    RangeEnd,
    /// A fold turned the branch back beyond the start of its range by more than the
    /// overshoot ([`BranchSettings::overshoot`]).
    TurnedBack { at: f64 },
    /// Every step left would run back over a stretch the branch has passed (`onto`: the
    /// parameter there), against its direction there; with `closed`, along it (a closed loop).
    Retraced { at: f64, onto: f64, closed: bool },
    /// A grazing point that neither small steps nor a step over it could pass: the last
    /// failure.
    GrazingNotPassable { at: f64, why: String },
    /// The step shrank below the minimum away from any grazing point: the last failure.
    StepTooSmall { at: f64, why: String },
    /// [`BranchSettings::max_points`] reached.
    PointLimit { at: f64 },
    /// The state grew beyond [`BranchSettings::max_state_growth`] times the first point's.
    StateLimit { at: f64 },
    /// A switched period-2k branch closed back onto the period-k branch.
    Rejoined { at: f64 },
    /// The caller's cancellation flag was set (`solve::cancel`).
    Cancelled { at: f64 },
}

impl BranchEnd {
    /// The cause in a few words: `reached end`, `retraced`, `budget`, ...
    pub fn cause(&self) -> &'static str {
        match self {
            BranchEnd::RangeEnd => "reached end",
            BranchEnd::TurnedBack { .. } => "turned back past the start",
            BranchEnd::Retraced { closed: false, .. } => "retraced",
            BranchEnd::Retraced { closed: true, .. } => "closed loop",
            BranchEnd::GrazingNotPassable { .. } => "grazing not passable",
            BranchEnd::StepTooSmall { .. } => "step below minimum",
            BranchEnd::PointLimit { .. } => "budget",
            BranchEnd::StateLimit { .. } => "amplitude limit",
            BranchEnd::Rejoined { .. } => "rejoined",
            BranchEnd::Cancelled { .. } => "cancelled",
        }
    }

    /// The parameter where the branch stopped short of its range's end (`None` at the end).
    pub fn at(&self) -> Option<f64> {
        match *self {
            BranchEnd::RangeEnd => None,
            BranchEnd::TurnedBack { at }
            | BranchEnd::Retraced { at, .. }
            | BranchEnd::GrazingNotPassable { at, .. }
            | BranchEnd::StepTooSmall { at, .. }
            | BranchEnd::PointLimit { at }
            | BranchEnd::StateLimit { at }
            | BranchEnd::Rejoined { at }
            | BranchEnd::Cancelled { at } => Some(at),
        }
    }
}

/// A branch of periodic orbits of one period.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub parameter: Parameter,
    pub period_multiple: u32,
    pub points: Vec<BranchPoint>,
    pub bifurcations: Vec<Bifurcation>,
    pub end: BranchEnd,
    /// Where a branch of [`cover_range`] started from marching, past where the one before it
    /// stopped (`None` for the first).
    pub restarted_at: Option<f64>,
}

impl Branch {
    /// The period doublings with a stable orbit on one side: those marching meets, where
    /// [`switch_at_period_doubling`] starts the branch of twice the period.
    pub fn switchable_doublings(&self) -> impl Iterator<Item = &Bifurcation> {
        let stable = |i: usize| self.points.get(i).is_some_and(|p| p.stable());
        self.bifurcations.iter().filter(move |b| {
            b.kind == BifurcationKind::PeriodDoubling && (stable(b.after) || stable(b.after + 1))
        })
    }
}

/// A failure of a continuation step in words: there Newton is the corrector, and the advice a
/// single shot's failure carries (its [`OrbitError::hints`]) means nothing.
pub fn step_failure(e: &OrbitError) -> String {
    match e {
        OrbitError::NotConverged {
            iterations,
            residual,
            reason,
            ..
        } => format!(
            "the corrector did not converge: scaled residual {residual:.3e} after {iterations} \
             iterations; {reason}"
        ),
        e => e.to_string(),
    }
}

/// The parameter range `a:b`, either direction: finite, distinct ends (Omega > 0).
fn check_range(parameter: Parameter, range: [f64; 2]) -> Result<(), Error> {
    let [a, b] = range;
    let name = parameter.name();
    if !(a.is_finite() && b.is_finite()) {
        return Err(Error::invalid(
            name,
            format!("{a}:{b}"),
            "ends must be finite",
        ));
    }
    if a == b {
        return Err(Error::invalid(
            name,
            format!("{a}:{b}"),
            "the range is empty: give two different ends a:b",
        ));
    }
    if parameter == Parameter::Omega && a.min(b) <= 0.0 {
        return Err(Error::invalid(
            name,
            format!("{a}:{b}"),
            "Omega must be > 0 over the whole range",
        ));
    }
    Ok(())
}

/// The branch of `settings.orbit.period_multiple`-periodic orbits of `model` through the
/// orbit near `start` at `parameter = range[0]`, continued towards `range[1]` (either
/// direction) until the parameter passes it, goes beyond `range[0]` by more than the
/// overshoot, or the step fails. The other coordinate of the operating point
/// is `base`'s.
pub fn continue_branch(
    model: &Model,
    base: OperatingPoint,
    parameter: Parameter,
    range: [f64; 2],
    start: [f64; 6],
    settings: &BranchSettings,
    solve: &SolveSettings,
) -> Result<Branch, OrbitError> {
    let task = Task {
        model,
        base,
        parameter,
        range,
        settings,
        solve,
    };
    continue_branch_watched(&task, start, &mut |_| {})
}

/// What a continuation runs on: the model, the fixed coordinate `base`, the parameter and its
/// range `range[0] -> range[1]`, the continuation's and the engine's settings.
#[derive(Debug, Clone, Copy)]
pub struct Task<'a> {
    pub model: &'a Model,
    pub base: OperatingPoint,
    pub parameter: Parameter,
    pub range: [f64; 2],
    pub settings: &'a BranchSettings,
    pub solve: &'a SolveSettings,
}

/// [`continue_branch`] with `watch` called after every point (a progress bar). Cancelled
/// through `solve::cancel` (the branch then ends [`BranchEnd::Cancelled`] with the points so
/// far).
pub fn continue_branch_watched(
    task: &Task,
    start: [f64; 6],
    watch: &mut dyn FnMut(&Progress),
) -> Result<Branch, OrbitError> {
    let Task {
        model,
        base,
        parameter,
        range,
        settings,
        solve,
    } = *task;
    settings.validate()?;
    check_range(parameter, range)?;
    let sys = System::new(
        model,
        base,
        parameter,
        settings.orbit.period_multiple,
        solve,
    );
    let mut along = join(&[0.0; 6], 0.0);
    along[6] = (range[1] - range[0]).signum();
    let first = trace::first_node(&sys, &join(&start, range[0]), &along, settings)?;
    Ok(trace::trace(&sys, first, range, settings, None, watch))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_must_have_two_finite_ends_and_positive_omega() {
        assert!(check_range(Parameter::Omega, [1.0, 2.0]).is_ok());
        assert!(check_range(Parameter::Omega, [2.0, 1.0]).is_ok());
        assert!(check_range(Parameter::Phase, [-0.1, 0.2]).is_ok());
        let msg = |p, r| check_range(p, r).unwrap_err().to_string();
        assert!(msg(Parameter::Omega, [1.0, 1.0]).contains("empty"));
        assert!(msg(Parameter::Omega, [0.0, 1.0]).contains("> 0"));
        assert!(msg(Parameter::Phase, [f64::NAN, 1.0]).contains("finite"));
        assert!(BranchSettings::default().validate().is_ok());
        let bad = BranchSettings {
            initial_step: 1.0,
            ..BranchSettings::default()
        };
        assert!(
            bad.validate()
                .unwrap_err()
                .to_string()
                .contains("initial step")
        );
    }
}

//! The steady state by shooting (`shoot`), or by shooting checked against marching (`auto`).
//! The rules are in docs/orbits.md, "Steady states by shooting".

use super::settle::settle_on;
use super::{ShotOrbit, SteadyOutcome, SteadyPath};
use crate::error::{Error, Result};
use crate::measure::SteadyState;
use crate::model::Model;
use crate::orbit::{Critical, OrbitError, OrbitSettings, measure_over, scaled_residual};
use crate::solve::{Batch, Engine, OperatingPoint, Simulation, SolveSettings};

/// Shooting starts with the first period multiple `k` (1, 2, 4) whose scaled residual
/// `|P_k(y) - y|` at the marched start is at most this: Newton from farther mostly fails, at
/// many times the cost of marching. When none passes, `shoot` tries `k = 1`; `auto` shoots
/// only once one passes [`AUTO_START_RESIDUAL`].
pub const START_RESIDUAL: f64 = 0.1;
/// Stage-I cycles `shoot` marches before shooting, rounded up to whole system periods (fewer
/// if `transient_cycles` asks for less).
pub const SHORT_TRANSIENT_CYCLES: u64 = 50;
/// Newton iterations `auto` allows: from a marched start a periodic orbit converges in a few;
/// a start that needs more is far from any, and marching decides (`shoot` allows the
/// `orbit` command's 40).
pub const STEADY_NEWTON_ITERATIONS: u32 = 5;
/// Largest period multiple tried: 1, then 2 and 4 while the orbit loses stability through -1.
pub const MAX_PERIOD_MULTIPLE: u32 = 4;
/// `auto` keeps a stable shot orbit only when marching from the usual start comes within this
/// scaled distance ([`scaled_residual`]'s norm: displacements in half clearances, velocities
/// per tau, relative to `max(1, |y*|)`) of the orbit state `y*` at an orbit period's end,
/// within the transient marching would discard.
pub const CLOSE_DISTANCE: f64 = 1e-2;

/// `shoot`: march a short transient, screen the period multiple, shoot; a failure is the
/// run's error.
pub(super) fn shoot(
    batch: &Batch,
    op: OperatingPoint,
    settings: &SolveSettings,
) -> Result<SteadyOutcome> {
    let start = short_transient(batch, op, settings)?;
    let k = screen(batch, op, start.0, settings)?;
    let shot =
        shoot_doubling(batch, op, start, k, None, settings).map_err(|e| Error::Shooting {
            omega: op.omega,
            phase: op.phase(),
            message: e.to_string(),
        })?;
    Ok(SteadyOutcome {
        state: shot.state,
        path: SteadyPath::Shoot,
        orbit: Some(shot.orbit),
        fallback: None,
    })
}

/// `auto`: march one system period at a time and shoot as soon as the marched states repeat
/// with some period multiple (the start screen for free: marching has already mapped them),
/// keep a stable orbit that marching reaches, and otherwise march on to `march`'s result,
/// the transient lengthened while the record has not settled ([`settled`]).
/// Continuing the one simulation is `march`'s trajectory to the bit: the engine's runs stop at
/// whole system periods, where its pieces end anyway (tests/cli/steady.rs checks it).
pub(super) fn auto(
    batch: &Batch,
    op: OperatingPoint,
    settings: &SolveSettings,
) -> Result<SteadyOutcome> {
    let mut sim = batch.simulation(op, settings)?;
    if settings.engine == Engine::Rk {
        let why = "no orbit: not tried, the Runge-Kutta engine has no period map".to_string();
        return settled(batch.model(), op, sim, settings, None, why);
    }
    let period = sim.period() as u64;
    let budget = settings.window(period as u32).0;
    let mut recent = Recent::new(sim.state.y.fixed::<6>());
    let mut tries = Tries::default();
    loop {
        if let Some((k, residual)) = recent.repeating()
            && tries.worth(residual)
        {
            let start = (sim.state.y.fixed::<6>(), sim.state.c as u64, period as u32);
            match shoot_doubling(batch, op, start, k, Some(&mut sim), settings) {
                Err(e) => tries.failed(None, format!("no orbit: {e}")),
                Ok(shot) => match rejection(&shot.orbit) {
                    None => {
                        return Ok(SteadyOutcome {
                            state: shot.state,
                            path: SteadyPath::AutoShoot,
                            orbit: Some(shot.orbit),
                            fallback: None,
                        });
                    }
                    Some(why) => tries.failed(Some(shot.orbit), why),
                },
            }
        }
        let next = sim.state.c as u64 + period;
        if next > budget {
            break;
        }
        sim.advance_to(next as f64, None)?;
        recent.push(sim.state.y.fixed::<6>());
    }
    debug_assert!(sim.state.c <= budget as f64);
    let (orbit, why) = tries.last.unwrap_or_else(|| (None, never_repeating()));
    settled(batch.model(), op, sim, settings, orbit, why)
}

/// `auto`'s fallback: the march from `sim` ([`settle_on`]), the reason `why` saying how far
/// the transient was lengthened.
fn settled(
    model: &Model,
    op: OperatingPoint,
    sim: Simulation,
    settings: &SolveSettings,
    orbit: Option<ShotOrbit>,
    why: String,
) -> Result<SteadyOutcome> {
    let asked = settings.window(sim.period()).0;
    let state = settle_on(model, op, sim, settings)?;
    let why = match state.transient_cycles {
        n if n > asked => format!(
            "{why}; transient lengthened from {asked} to {n} cycles while the record had not \
             settled"
        ),
        _ => why,
    };
    Ok(SteadyOutcome {
        state,
        path: SteadyPath::AutoMarch,
        orbit,
        fallback: Some(why),
    })
}

/// Shooting attempts `auto` makes while marching the transient.
pub const MAX_ATTEMPTS: u32 = 3;
/// After a failed attempt, `auto` tries again only once the marched states repeat this many
/// times more closely: marching has moved on towards another orbit (a period-4 one after an
/// unstable period-2 one, say), not just wandered on a torus or a chaotic set.
pub const RETRY_DROP: f64 = 0.1;

/// `auto`'s attempts so far and the last one's reason for not keeping an orbit.
#[derive(Default)]
struct Tries {
    count: u32,
    residual: Option<f64>,
    last: Option<(Option<ShotOrbit>, String)>,
}

impl Tries {
    /// Whether to shoot at marched states repeating to `residual`.
    fn worth(&mut self, residual: f64) -> bool {
        let closer = self.residual.is_none_or(|r| residual <= RETRY_DROP * r);
        if self.count >= MAX_ATTEMPTS || !closer {
            return false;
        }
        self.count += 1;
        self.residual = Some(residual);
        true
    }

    fn failed(&mut self, orbit: Option<ShotOrbit>, why: String) {
        self.last = Some((orbit, why));
    }
}

fn never_repeating() -> String {
    format!(
        "no orbit: not tried, the marched states did not repeat with period 1, 2 or 4 within \
         the transient (scaled residual above {AUTO_START_RESIDUAL:.0e})"
    )
}

/// The last marched states on the section (one per system period, newest last), enough to
/// see a repetition with any period multiple up to [`MAX_PERIOD_MULTIPLE`].
struct Recent {
    states: std::collections::VecDeque<[f64; 6]>,
}

impl Recent {
    fn new(y: [f64; 6]) -> Self {
        let mut states =
            std::collections::VecDeque::with_capacity(MAX_PERIOD_MULTIPLE as usize + 1);
        states.push_back(y);
        Recent { states }
    }

    fn push(&mut self, y: [f64; 6]) {
        if self.states.len() > MAX_PERIOD_MULTIPLE as usize {
            self.states.pop_front();
        }
        self.states.push_back(y);
    }

    /// The period multiple to shoot with and the smallest residual, once the scaled residual
    /// `|P_k(y) - y|` (the state `k` periods back against the newest) of some `k` of 1, 2, 4 is
    /// at most [`AUTO_START_RESIDUAL`]: the smallest `k` whose residual is at most
    /// [`START_RESIDUAL`]. A period-1 orbit approached with a multiplier near -1 repeats with
    /// period 2 long before it does with period 1; Newton on `k = 1` from there still converges,
    /// at half the cost of `k = 2` (whose fixed point would then be halved again).
    fn repeating(&self) -> Option<(u32, f64)> {
        let newest = self.states.back()?;
        let n = self.states.len();
        let residuals: Vec<(u32, f64)> = std::iter::successors(Some(1u32), |k| Some(k * 2))
            .take_while(|&k| k <= MAX_PERIOD_MULTIPLE && (k as usize) < n)
            .map(|k| (k, scaled_residual(&self.states[n - 1 - k as usize], newest)))
            .collect();
        let best = residuals.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
        if best > AUTO_START_RESIDUAL {
            return None;
        }
        // some k has r <= AUTO_START_RESIDUAL < START_RESIDUAL
        let (k, _) = residuals.into_iter().find(|&(_, r)| r <= START_RESIDUAL)?;
        Some((k, best))
    }
}

/// `auto` shoots once the marched states repeat to this scaled residual. It keeps an orbit
/// only when marching comes within [`CLOSE_DISTANCE`] of it, and there the residual
/// `|P(y) - y| <= |P(y) - y*| + |y* - y|` is at most about `(1 + |mu|)` times the distance:
/// shooting earlier would mostly find orbits marching has yet to reach, or never reaches.
pub const AUTO_START_RESIDUAL: f64 = 2.0 * CLOSE_DISTANCE;

/// Why `auto` does not keep `orbit`, or `None` when it does.
fn rejection(orbit: &ShotOrbit) -> Option<String> {
    if !orbit.stable {
        return Some(format!(
            "the orbit is unstable ({}, largest multiplier {:.4})",
            orbit.critical, orbit.max_multiplier
        ));
    }
    if orbit.approached_in.is_none() {
        return Some(format!(
            "marching did not come close to the orbit within the transient \
             (scaled distance {:.2e} > {CLOSE_DISTANCE:.0e}): another attractor or a slow approach",
            orbit.marched_distance
        ));
    }
    None
}

/// The state at the end of the short transient (a whole number of system periods), its
/// length in cycles and the system period.
fn short_transient(
    batch: &Batch,
    op: OperatingPoint,
    settings: &SolveSettings,
) -> Result<([f64; 6], u64, u32)> {
    short_transient_on(&mut batch.simulation(op, settings)?, settings)
}

/// [`short_transient`] on `sim`, which is left at its end.
fn short_transient_on(
    sim: &mut Simulation,
    settings: &SolveSettings,
) -> Result<([f64; 6], u64, u32)> {
    let period = sim.period() as u64;
    let (full, _) = settings.window(period as u32);
    let cycles = SHORT_TRANSIENT_CYCLES.div_ceil(period).max(1) * period;
    let cycles = cycles.min(full);
    sim.advance_to(cycles as f64, None)?;
    Ok((sim.state.y.fixed::<6>(), cycles, period as u32))
}

/// A shot orbit and what was measured on it.
struct Shot {
    state: SteadyState,
    orbit: ShotOrbit,
}

/// `shoot`'s period multiple: the first `k` of 1, 2, 4 whose scaled residual
/// `|P_k(y) - y|` at the marched `start` is at most [`START_RESIDUAL`], or 1 when none is (Newton
/// tries it anyway and says why it fails).
fn screen(
    batch: &Batch,
    op: OperatingPoint,
    start: [f64; 6],
    settings: &SolveSettings,
) -> Result<u32> {
    let mut k = 1;
    while k <= MAX_PERIOD_MULTIPLE {
        let mut map = batch.period_map(op, k, settings)?;
        if scaled_residual(&start, &map.map(start)?) <= START_RESIDUAL {
            return Ok(k);
        }
        k *= 2;
    }
    Ok(1)
}

/// Shoot from `start` with period multiple `k`, doubling it while the orbit is unstable
/// through -1; the last orbit found, measured over two of its periods (the halves test sees
/// two whole orbit periods), with `transient` cycles marched before it. With the `approach`
/// simulation (at `start`), a stable orbit is also approached by marching it on within the
/// transient.
fn shoot_doubling(
    batch: &Batch,
    op: OperatingPoint,
    (start, transient, _): ([f64; 6], u64, u32),
    mut k: u32,
    mut approach: Option<&mut Simulation>,
    settings: &SolveSettings,
) -> std::result::Result<Shot, OrbitError> {
    let mut from = start;
    let mut halved = false;
    let mut iterations = 0;
    let (orbit, mut state) = loop {
        let orbit_settings = OrbitSettings {
            period_multiple: k,
            // auto gives up early (marching decides); shoot is asked for, and tries as `orbit`
            max_iterations: match approach.as_ref() {
                Some(_) => STEADY_NEWTON_ITERATIONS,
                None => OrbitSettings::default().max_iterations,
            },
            ..OrbitSettings::default()
        };
        let mut map = batch.period_map(op, k, settings)?;
        let orbit = map.shoot(from, &orbit_settings)?;
        iterations += orbit.newton_iterations;
        let doubling = orbit.floquet.critical == Critical::PeriodDoubling;
        if doubling && k < MAX_PERIOD_MULTIPLE && !halved {
            (k, from) = (k * 2, start);
            continue;
        }
        let state = measure_over(&mut map, orbit.state, 2)?;
        if k > 1 && repeats_in_half(&sixes(&state.poincare), k) {
            // a fixed point of P_k that is one of P_{k/2}: marching's transient alternated
            (k, from, halved) = (k / 2, orbit.state, true);
            continue;
        }
        break (orbit, state);
    };
    state.transient_cycles = transient;
    // the orbit's points on the section: one per system period
    let section = &sixes(&state.poincare[..k as usize]);
    let mut marched_distance = nearest(section, &start);
    let mut approached_in = None;
    if let Some(sim) = approach.take().filter(|_| orbit.floquet.stable) {
        (marched_distance, approached_in) = approach_orbit(sim, settings, section)?;
    }
    let f = &orbit.floquet;
    Ok(Shot {
        state,
        orbit: ShotOrbit {
            period_multiple: k,
            period_cycles: orbit.period_cycles,
            max_multiplier: f.max_modulus(),
            stable: f.stable,
            critical: f.critical,
            newton_iterations: iterations,
            residual: orbit.residual,
            marched_distance,
            approached_in,
        },
    })
}

/// Scaled residual below which an orbit of `P_k` counts as one of `P_{k/2}`: Newton's
/// tolerance with room for the two maps' rounding.
const SAME_STATE: f64 = 1e-8;

/// Whether an orbit of `k` system periods, with `section` its points on the section over
/// two periods, is one of half the period.
fn repeats_in_half(section: &[[f64; 6]], k: u32) -> bool {
    let half = (k / 2) as usize;
    (0..section.len() - half)
        .all(|i| scaled_residual(&section[i], &section[i + half]) <= SAME_STATE)
}

/// March `sim` on one system period at a time until its state is within [`CLOSE_DISTANCE`]
/// of a point of the orbit's `section` or the transient `march` discards is spent: the last
/// distance, and the cycles marched when it came close.
fn approach_orbit(
    sim: &mut Simulation,
    settings: &SolveSettings,
    section: &[[f64; 6]],
) -> Result<(f64, Option<u64>)> {
    let step = sim.period() as u64;
    let budget = settings.window(step as u32).0;
    let mut cycles = sim.state.c as u64;
    loop {
        let d = nearest(section, &sim.state.y.fixed::<6>());
        if d <= CLOSE_DISTANCE {
            return Ok((d, Some(cycles)));
        }
        if cycles + step > budget {
            return Ok((d, None));
        }
        cycles += step;
        sim.advance_to(cycles as f64, None)?;
    }
}

/// The scaled distance from `y` to the nearest point of `section`.
fn nearest(section: &[[f64; 6]], y: &[f64; 6]) -> f64 {
    section
        .iter()
        .map(|p| scaled_residual(p, y))
        .fold(f64::INFINITY, f64::min)
}

/// Two-stage section points as arrays (the shooting code is written for two stages).
fn sixes(points: &[crate::solve::StateVector]) -> Vec<[f64; 6]> {
    points.iter().map(|p| p.fixed::<6>()).collect()
}

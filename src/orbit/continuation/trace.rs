//! Following a branch: predict along the tangent, correct, refuse what is not the next
//! stretch of this branch (a jump to another branch, a sharp turn, a stretch already passed),
//! adapt the step, step over grazing points, locate what changes between consecutive points,
//! and stop at the range's end or at a named cause ([`BranchEnd`]).

use super::locate::{Node, Watch, locate, on_branch};
use super::system::{System, Vector7, state};
use super::{Bifurcation, BifurcationKind, Branch, BranchEnd, BranchSettings, Progress};
use crate::orbit::{OrbitError, shoot};
use crate::solve::cancel;

/// A step whose tangent turns by more than this (cosine) is retried shorter: the predictor
/// would cut across a fold.
const MIN_TANGENT_COSINE: f64 = 0.9;
/// A corrected point farther from its prediction than this fraction of the step is refused:
/// the corrector may have left the branch for a nearby stretch of it (the chord would turn by
/// more than 14 degrees from the tangent).
const MAX_CORRECTION: f64 = 0.25;
/// A point nearer than this fraction of the step to a stretch of the branch at least
/// [`RETRACE_BEHIND`] steps of arclength behind, and (anti)parallel to it, retraces it.
const RETRACE_RADIUS: f64 = 0.5;
const RETRACE_BEHIND: f64 = 4.0;
/// Restarts past a corner at fixed parameters `2^j` times the parameter change of the first
/// refused step beyond the last point (its tangent's parameter component at least
/// `RESTART_MIN_SLOPE`), `j < RESTART_OFFSETS`, on either side.
const RESTART_MIN_SLOPE: f64 = 1e-3;
const RESTART_OFFSETS: i32 = 6;
/// A boundary crossing slower than this (half clearances per tau) makes the orbit near
/// grazing: a point where the steps fail there is a grazing point, not a plain failure.
const NEAR_GRAZING_VELOCITY: f64 = 0.05;
/// A largest multiplier beyond this is named in a step failure: the period map's round-off,
/// amplified by it, can keep the corrector from its tolerance.
const VERY_UNSTABLE: f64 = 1e3;

/// The unit vector along the parameter.
fn along_parameter() -> Vector7 {
    let mut e = Vector7::zeros();
    e[6] = 1.0;
    e
}

/// The first branch point: the orbit near `x0`'s state at `x0`'s parameter (damped Newton
/// of [`shoot`], then the extended system for the tangent), oriented like `along`.
pub fn first_node(
    sys: &System,
    x0: &Vector7,
    along: &Vector7,
    settings: &BranchSettings,
) -> Result<Node, OrbitError> {
    let orbit = shoot(
        sys.model,
        sys.point(x0[6]),
        state(x0),
        &settings.orbit,
        &sys.solve,
    )?;
    let z = sys.shot_through(orbit.state, x0[6])?;
    on_branch(sys, &z, &along_parameter(), &sys.widen(along), settings)
}

/// Continue from `first` until the parameter leaves `range` through its far end (or its
/// start end by more than the overshoot, [`window`]) or a cause in [`BranchEnd`] stops it.
/// With `rejoin = Some(k)` the branch is a switched period-2k one: it stops where it closes
/// back onto a k-orbit. `watch` sees every point.
pub fn trace(
    sys: &System,
    first: Node,
    range: [f64; 2],
    settings: &BranchSettings,
    rejoin: Option<u32>,
    watch: &mut dyn FnMut(&Progress),
) -> Branch {
    let rejoin = rejoin.map(|k| (k, period_k_distance(sys, k, &first)));
    let mut tracer = Tracer {
        sys,
        settings,
        range,
        window: window(sys, range, settings.overshoot),
        rejoin,
        bound: settings.max_state_growth * scale(&first.x),
        nodes: vec![first],
        arc: vec![0.0],
        bifurcations: Vec::new(),
    };
    watch(&tracer.progress());
    let end = tracer.run(watch);
    Branch {
        parameter: sys.parameter,
        period_multiple: sys.period_multiple,
        points: tracer.nodes.into_iter().map(|n| n.point).collect(),
        bifurcations: tracer.bifurcations,
        end,
        restarted_at: None,
    }
}

/// Why a trial step was refused.
enum Refusal {
    /// The corrector failed: its message.
    Failed(String),
    /// The corrected point lies too far from its prediction (another branch).
    Jump,
    /// The tangent turned too sharply.
    Turn,
    /// The point runs back over the stretch after node `onto` (along it: `closed`).
    Retrace { onto: usize, closed: bool },
}

impl Refusal {
    fn words(&self) -> String {
        match self {
            Refusal::Failed(why) => why.clone(),
            Refusal::Jump => "the corrector leaves the branch (its point lies far from the \
                              prediction)"
                .into(),
            Refusal::Turn => "the tangent turns too sharply".into(),
            Refusal::Retrace { .. } => "the next point lies on a stretch already passed".into(),
        }
    }
}

struct Tracer<'a, 'm> {
    sys: &'a System<'m>,
    settings: &'a BranchSettings,
    range: [f64; 2],
    window: [f64; 2],
    /// The switched branch's `k` and its first point's distance from repeating after `k`.
    rejoin: Option<(u32, f64)>,
    bound: f64,
    nodes: Vec<Node>,
    /// Arclength (sum of chords in `(y, p)`) from the first node to each node.
    arc: Vec<f64>,
    bifurcations: Vec<Bifurcation>,
}

impl Tracer<'_, '_> {
    fn last(&self) -> &Node {
        self.nodes.last().expect("the first node")
    }

    fn progress(&self) -> Progress {
        Progress {
            parameter: self.last().x[6],
            points: self.nodes.len(),
        }
    }

    fn run(&mut self, watch: &mut dyn FnMut(&Progress)) -> BranchEnd {
        let s = self.settings;
        let mut h = s.initial_step;
        // the step at the first refusal of the current run of refusals, and the last refusal
        let mut refused: Option<(f64, Refusal)> = None;
        loop {
            let at = self.last().x[6];
            if cancel::requested() {
                return BranchEnd::Cancelled { at };
            }
            if self.nodes.len() >= s.max_points {
                return BranchEnd::PointLimit { at };
            }
            if scale(&self.last().x) > self.bound {
                return BranchEnd::StateLimit { at };
            }
            let (node, stepped_over) = match self.attempt(h) {
                Ok(node) => (node, false),
                Err(why) => {
                    if cancel::requested() {
                        return BranchEnd::Cancelled { at };
                    }
                    let first = refused.as_ref().map_or(h, |r| r.0);
                    refused = Some((first, why));
                    h *= s.shrink;
                    if h >= s.min_step {
                        continue;
                    }
                    match self.near_grazing().then(|| self.step_over(first)).flatten() {
                        Some((node, h_over)) => {
                            h = h_over;
                            (node, true)
                        }
                        None => return self.stuck(refused.take().expect("a refusal").1),
                    }
                }
            };
            refused = None;
            let iterations = node.point.orbit.newton_iterations;
            if let Some(end) = self.advance(node, stepped_over) {
                watch(&self.progress());
                return end;
            }
            watch(&self.progress());
            h = next_step(h, iterations, s);
        }
    }

    /// The corrected point a step `h` ahead along the tangent, or why it is refused.
    fn attempt(&self, h: f64) -> Result<Node, Refusal> {
        let last = self.last();
        let step = h * scale(&last.x);
        let t = last.tangent;
        let predicted_x = last.x + t * step;
        let predicted = &last.z + &last.tz * step;
        let node = on_branch(self.sys, &predicted, &t, &last.tz, self.settings)
            .map_err(|e| Refusal::Failed(super::step_failure(&e)))?;
        if (node.x - predicted_x).norm() > MAX_CORRECTION * step {
            return Err(Refusal::Jump);
        }
        // on a smooth stretch the chord lies between the two tangents
        let chord = (node.x - last.x).normalize();
        if node.tangent.dot(&t) < MIN_TANGENT_COSINE
            || node.tangent.dot(&chord) < MIN_TANGENT_COSINE
        {
            return Err(Refusal::Turn);
        }
        if let Some((onto, closed)) = self.retraces(&node, step) {
            return Err(Refusal::Retrace { onto, closed });
        }
        Ok(node)
    }

    /// Whether `node` lies on a stretch of the branch passed well before the last node
    /// (nearer than [`RETRACE_RADIUS`] steps to its chord, more than [`RETRACE_BEHIND`] steps of
    /// arclength back) with its tangent along that chord: the stretch's start and whether the
    /// branch runs along it (a closed loop) rather than back over it.
    fn retraces(&self, node: &Node, step: f64) -> Option<(usize, bool)> {
        let here = *self.arc.last().expect("the first node");
        let behind = self
            .arc
            .iter()
            .take_while(|&&a| here - a >= RETRACE_BEHIND * step)
            .count();
        (0..behind.saturating_sub(1)).find_map(|i| {
            let (a, b) = (&self.nodes[i].x, &self.nodes[i + 1].x);
            if distance_to_chord(&node.x, a, b) >= RETRACE_RADIUS * step {
                return None;
            }
            let along = (b - a).normalize().dot(&node.tangent);
            (along.abs() >= MIN_TANGENT_COSINE).then_some((i, along > 0.0))
        })
    }

    /// A step over a point the branch cannot pass in small steps (a grazing point, where the
    /// period map is not smooth and Newton's iterates straddle it): steps of 2, 4, ... times
    /// `first` (the step at the first refusal), up to the largest step, until one lands past
    /// it on the branch.
    fn step_over(&self, first: f64) -> Option<(Node, f64)> {
        let max = self.settings.max_step;
        std::iter::successors(Some(2.0 * first), |h| (*h < max).then_some(2.0 * h))
            .map(|h| h.min(max))
            .find_map(|h| self.attempt(h).ok().map(|n| (n, h)))
            .or_else(|| self.restart_past(first).map(|n| (n, first)))
    }

    /// Whether the last point's orbit crosses a backlash boundary slowly (slower than
    /// [`NEAR_GRAZING_VELOCITY`]): a point where the steps fail there is a grazing point.
    fn near_grazing(&self) -> bool {
        self.last()
            .point
            .slowest_crossing()
            .is_some_and(|g| g.relative_velocity.abs() < NEAR_GRAZING_VELOCITY)
    }

    /// A restart past a corner of the branch (a grazing point where the branch bends more
    /// than a step can follow): the orbit at a parameter beyond the last point's, on either
    /// side, corrected at that fixed parameter from the last point; kept when it lies at least
    /// half the first refused step `first` away, not on the stretch just passed. Its tangent
    /// points away from the last point.
    fn restart_past(&self, first: f64) -> Option<Node> {
        let last = self.last();
        let p = last.x[6];
        let ahead = if last.tangent[6] != 0.0 {
            last.tangent[6].signum()
        } else {
            (self.range[1] - self.range[0]).signum()
        };
        let unit = along_parameter();
        let reach = first * scale(&last.x);
        let slope = last.tangent[6].abs().max(RESTART_MIN_SLOPE);
        let offsets = (0..RESTART_OFFSETS).map(|j| reach * slope * 2f64.powi(j));
        offsets.flat_map(|d| [ahead * d, -ahead * d]).find_map(|d| {
            let mut predicted = last.z.clone();
            predicted[self.sys.dim() - 1] = p + d;
            let hint = self.sys.widen(&(unit * d));
            let mut node = on_branch(self.sys, &predicted, &unit, &hint, self.settings).ok()?;
            let away = node.x - last.x;
            if away.norm() < 0.5 * reach || self.behind(&node.x, away.norm()) {
                return None;
            }
            if node.tangent.dot(&away) < 0.0 {
                node.tangent = -node.tangent;
                node.tz = -node.tz;
            }
            let step = away.norm();
            (self.retraces(&node, step).is_none()).then_some(node)
        })
    }

    /// Whether `x`, at distance `d` from the last node, lies along the stretch of the last
    /// few nodes (back where the branch came from).
    fn behind(&self, x: &Vector7, d: f64) -> bool {
        let n = self.nodes.len();
        (n.saturating_sub(4)..n.saturating_sub(1)).any(|i| {
            distance_to_chord(x, &self.nodes[i].x, &self.nodes[i + 1].x) < RETRACE_RADIUS * d
        })
    }

    /// The cause when no step passes: a retrace, a grazing point, or a plain failure.
    fn stuck(&self, why: Refusal) -> BranchEnd {
        let last = &self.last().point;
        let at = last.parameter;
        if let Refusal::Retrace { onto, closed } = why {
            let onto = self.nodes[onto].x[6];
            return BranchEnd::Retraced { at, onto, closed };
        }
        let mut why = why.words();
        let mu = last.max_multiplier();
        if mu > VERY_UNSTABLE {
            why += &format!(
                " (the orbit is strongly unstable, largest multiplier {mu:.3e}: the period \
                 map's round-off, amplified by it, keeps the corrector from its tolerance)"
            );
        }
        if self.near_grazing() {
            BranchEnd::GrazingNotPassable { at, why }
        } else {
            BranchEnd::StepTooSmall { at, why }
        }
    }

    /// Add `node` (accepted) to the branch with what changed since the last one; the end
    /// when the branch leaves its window or rejoins.
    fn advance(&mut self, node: Node, stepped_over: bool) -> Option<BranchEnd> {
        let last = self.last().clone();
        let p = node.x[6];
        let [lo, hi] = self.window;
        if p < lo || p > hi {
            let edge = if p > hi { hi } else { lo };
            if let Some(n) = at_edge(self.sys, &last, &node, edge, self.settings) {
                self.push(n, stepped_over);
            }
            let far = edge == self.range[1] || self.rejoin.is_some();
            return Some(if far {
                BranchEnd::RangeEnd
            } else {
                BranchEnd::TurnedBack { at: edge }
            });
        }
        if let Some((k, d0)) = self.rejoin
            && self.nodes.len() >= 2
            && period_k_distance(self.sys, k, &node) < 0.5 * d0
        {
            return Some(BranchEnd::Rejoined { at: last.x[6] });
        }
        self.push(node, stepped_over);
        None
    }

    /// Append `node` after locating what changed between the last node and it.
    fn push(&mut self, node: Node, stepped_over: bool) {
        let last = self.last().clone();
        let after = self.nodes.len() - 1;
        let found = events(self.sys, &last, &node, self.settings, after);
        let marked = found.iter().any(|b| b.kind == BifurcationKind::Grazing);
        self.bifurcations.extend(found);
        if stepped_over {
            if let Some(b) = self
                .bifurcations
                .iter_mut()
                .rev()
                .find(|b| b.after == after && b.kind == BifurcationKind::Grazing)
            {
                b.stepped_over = true;
            } else if !marked {
                self.bifurcations
                    .push(stepped_over_mark(&last, &node, after));
            }
        }
        let chord = (node.x - last.x).norm();
        self.arc.push(self.arc[after] + chord);
        self.nodes.push(node);
    }
}

/// The grazing mark of a step over a point where no impact regime change located it: the
/// point before it, with the bracket of the step.
fn stepped_over_mark(last: &Node, node: &Node, after: usize) -> Bifurcation {
    Bifurcation {
        kind: BifurcationKind::Grazing,
        point: last.point.clone(),
        multiplier: last.point.nearest_unit(),
        bracket: [last.point.parameter, node.point.parameter],
        after,
        parameter_turns: Watch::Turn.changes(last, node),
        stepped_over: true,
    }
}

/// The distance from `x` to the chord from `a` to `b`.
fn distance_to_chord(x: &Vector7, a: &Vector7, b: &Vector7) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let s = if len2 > 0.0 {
        ((x - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (x - (a + ab * s)).norm()
}

/// The parameter interval a branch may visit: `range` widened beyond its start by
/// `overshoot` times its width (a branch turned back by a fold usually turns again beyond the
/// start; Omega stays above half the start's).
fn window(sys: &System, range: [f64; 2], overshoot: f64) -> [f64; 2] {
    let [a, b] = range;
    let mut near = a - overshoot * (b - a);
    if sys.parameter == super::Parameter::Omega {
        near = near.max(0.5 * a);
    }
    [near.min(b), near.max(b)]
}

/// The state's scale `max(1, |y|_inf)`: steps are relative to it, as the residual is
/// ([`crate::orbit::scaled_residual`]), so a large-amplitude branch is not crawled along.
fn scale(x: &Vector7) -> f64 {
    state(x).iter().fold(1.0, |m, v| m.max(v.abs()))
}

/// Grow after an easy correction, shrink after a slow one.
fn next_step(h: f64, iterations: u32, s: &BranchSettings) -> f64 {
    if iterations <= s.easy_iterations {
        (h * s.grow).min(s.max_step)
    } else if iterations > s.corrector_iterations / 2 {
        (h * s.shrink).max(s.min_step)
    } else {
        h
    }
}

/// The branch point at parameter `edge`, between `last` (inside) and `beyond` (outside):
/// interpolated on the chord, corrected at fixed parameter.
fn at_edge(
    sys: &System,
    last: &Node,
    beyond: &Node,
    edge: f64,
    settings: &BranchSettings,
) -> Option<Node> {
    let s = (edge - last.x[6]) / (beyond.x[6] - last.x[6]);
    let mut predicted = &last.z + (&beyond.z - &last.z) * s;
    predicted[sys.dim() - 1] = edge;
    on_branch(sys, &predicted, &along_parameter(), &last.tz, settings).ok()
}

/// What changes between consecutive nodes `a` (index `after`) and `b`: a turn of the
/// parameter (a fold, or a corner of the flow), a change of stability (the fold's own
/// multiplier crossing is the turn's), a change of impact regime, an orbit grazing.
fn events(
    sys: &System,
    a: &Node,
    b: &Node,
    settings: &BranchSettings,
    after: usize,
) -> Vec<Bifurcation> {
    let mut out = Vec::new();
    let turns = Watch::Turn.changes(a, b);
    if turns {
        out.push(locate(sys, a, b, Watch::Turn, settings, after));
    }
    if Watch::Stability.changes(a, b) {
        let f = locate(sys, a, b, Watch::Stability, settings, after);
        if !(turns && f.kind == BifurcationKind::Fold) {
            out.push(f);
        }
    }
    if Watch::Impact.changes(a, b) {
        out.push(locate(sys, a, b, Watch::Impact, settings, after));
    }
    let grazes = b
        .point
        .slowest_crossing()
        .is_some_and(|g| g.relative_velocity.abs() < settings.orbit.grazing_velocity);
    if grazes && !Watch::Impact.changes(a, b) {
        out.push(Bifurcation {
            kind: BifurcationKind::Grazing,
            point: b.point.clone(),
            multiplier: b.point.nearest_unit(),
            bracket: [a.point.parameter, b.point.parameter],
            after,
            parameter_turns: false,
            stepped_over: false,
        });
    }
    out
}

/// How far the node's orbit is from repeating after `k` system periods (the scaled
/// residual of the period-k map at its state); infinite when the map fails.
pub fn period_k_distance(sys: &System, k: u32, node: &Node) -> f64 {
    let y = state(&node.x);
    let image = crate::orbit::PeriodMap::new(sys.model, sys.point(node.x[6]), k, &sys.solve)
        .and_then(|mut m| m.map(y));
    image.map_or(f64::INFINITY, |py| crate::orbit::scaled_residual(&y, &py))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_grows_when_easy_and_shrinks_when_slow_within_its_bounds() {
        let s = BranchSettings::default();
        assert_eq!(next_step(0.02, 2, &s), 0.02 * s.grow);
        assert_eq!(next_step(s.max_step, 1, &s), s.max_step);
        assert_eq!(next_step(0.02, 4, &s), 0.02);
        assert_eq!(next_step(0.02, 7, &s), 0.02 * s.shrink);
        assert_eq!(next_step(s.min_step, 9, &s), s.min_step);
    }

    #[test]
    fn distance_to_a_chord_is_to_its_nearest_point() {
        let e = |i: usize| Vector7::from_fn(|k, _| if k == i { 1.0 } else { 0.0 });
        let (a, b) = (Vector7::zeros(), e(0) * 2.0);
        assert!((distance_to_chord(&(e(0) + e(1) * 0.5), &a, &b) - 0.5).abs() < 1e-15);
        assert!((distance_to_chord(&(e(0) * 3.0), &a, &b) - 1.0).abs() < 1e-15);
        assert!((distance_to_chord(&(e(0) * -1.0), &a, &b) - 1.0).abs() < 1e-15);
    }
}

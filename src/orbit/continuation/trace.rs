//! Following a branch: predict along the tangent, correct, adapt the step, locate what
//! changes between consecutive points, stop at the range's end.

use super::locate::{Node, Watch, locate, on_branch};
use super::system::{System, Vector7, join, state};
use super::{Bifurcation, BifurcationKind, Branch, BranchEnd, BranchSettings};
use crate::orbit::{OrbitError, shoot};

/// A step whose tangent turns by more than this (cosine) is retried shorter: the predictor
/// would cut across a fold.
const MIN_TANGENT_COSINE: f64 = 0.9;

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
    let x = join(&orbit.state, x0[6]);
    on_branch(sys, &x, &along_parameter(), along, settings)
}

/// Continue from `first` until the parameter leaves `range` through its far end (or its
/// start end by more than the overshoot, [`window`]). With `rejoin = Some(k)` the
/// branch is a switched period-2k one: it stops where it closes back onto a k-orbit.
pub fn trace(
    sys: &System,
    first: Node,
    range: [f64; 2],
    settings: &BranchSettings,
    rejoin: Option<u32>,
) -> Branch {
    let [lo, hi] = window(sys, range, settings.overshoot);
    let start_split = rejoin.map(|k| period_k_distance(sys, k, &first));
    let mut nodes = vec![first];
    let mut bifurcations = Vec::new();
    let bound = settings.max_state_growth * scale(&nodes[0].x);
    let mut h = settings.initial_step;
    let end = loop {
        if nodes.len() >= settings.max_points {
            break BranchEnd::PointLimit;
        }
        let last = nodes.last().expect("the first node").clone();
        if scale(&last.x) > bound {
            break BranchEnd::StateLimit;
        }
        let t = last.tangent;
        let predicted = last.x + t * (h * scale(&last.x));
        let node = match on_branch(sys, &predicted, &t, &t, settings) {
            Ok(n) if accepted(&n, &last, &predicted, h * scale(&last.x)) => n,
            failed => {
                h *= settings.shrink;
                if h < settings.min_step {
                    let why = match failed {
                        Err(e) => e.to_string(),
                        Ok(_) => "the tangent turns too sharply".to_string(),
                    };
                    break BranchEnd::StepTooSmall(why);
                }
                continue;
            }
        };
        let p = node.x[6];
        if p < lo || p > hi {
            let edge = if p > hi { hi } else { lo };
            if let Some(n) = at_edge(sys, &last, &node, edge, settings) {
                events(sys, &last, &n, settings, nodes.len() - 1, &mut bifurcations);
                nodes.push(n);
            }
            break BranchEnd::RangeEnd;
        }
        if let (Some(k), Some(d0)) = (rejoin, start_split)
            && nodes.len() >= 2
            && period_k_distance(sys, k, &node) < 0.5 * d0
        {
            break BranchEnd::Rejoined;
        }
        events(
            sys,
            &last,
            &node,
            settings,
            nodes.len() - 1,
            &mut bifurcations,
        );
        h = next_step(h, node.point.orbit.newton_iterations, settings);
        nodes.push(node);
    };
    Branch {
        parameter: sys.parameter,
        period_multiple: sys.period_multiple,
        points: nodes.into_iter().map(|n| n.point).collect(),
        bifurcations,
        end,
    }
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

/// A corrected point is kept when it stayed near its prediction (no jump to another branch)
/// and the tangent turned little.
fn accepted(node: &Node, last: &Node, predicted: &Vector7, h: f64) -> bool {
    (node.x - predicted).norm() <= h && node.tangent.dot(&last.tangent) >= MIN_TANGENT_COSINE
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
    let mut predicted = last.x + (beyond.x - last.x) * s;
    predicted[6] = edge;
    on_branch(sys, &predicted, &along_parameter(), &last.tangent, settings).ok()
}

/// Locate what changes between consecutive nodes `a` (index `after`) and `b`.
fn events(
    sys: &System,
    a: &Node,
    b: &Node,
    settings: &BranchSettings,
    after: usize,
    out: &mut Vec<Bifurcation>,
) {
    for watch in [Watch::Stability, Watch::Impact] {
        if watch.changes(&a.point, &b.point) {
            out.push(locate(sys, a, b, watch, settings, after));
        }
    }
    let grazes = b
        .point
        .slowest_crossing()
        .is_some_and(|g| g.relative_velocity.abs() < settings.orbit.grazing_velocity);
    if grazes && !Watch::Impact.changes(&a.point, &b.point) {
        out.push(Bifurcation {
            kind: BifurcationKind::Grazing,
            point: b.point.clone(),
            multiplier: b.point.nearest_unit(),
            bracket: [a.point.parameter, b.point.parameter],
            after,
            parameter_turns: false,
        });
    }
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
}

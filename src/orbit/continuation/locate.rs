//! Locating a bifurcation between two branch points by bisection along the branch: each
//! point tried on the chord is corrected back onto the branch (on the hyperplane normal to the
//! chord, so a fold between the points is no obstacle) and replaces the end it agrees with.
//! A fold is where the parameter turns (the tangent's parameter component changes sign) with
//! a multiplier at +1; a turn with no multiplier near +1 is a corner of the piecewise-linear
//! flow, reported as grazing.

use nalgebra::{Complex, DVector};

use super::point::BranchPoint;
use super::step::{correct, tangent};
use super::system::{System, Vector7};
use super::{Bifurcation, BifurcationKind, BranchSettings};
use crate::orbit::OrbitError;

/// Bisections at most (a step of 0.1 halves to 1e-7 in 20).
const MAX_BISECTIONS: u32 = 40;
/// Imaginary part, relative to the modulus, above which the critical multiplier is a pair.
const COMPLEX_TOLERANCE: f64 = 1e-6;
/// False position stops when the crossing modulus is this close to one.
const CROSSING_TOLERANCE: f64 = 1e-9;
/// A stability change whose nearest multiplier stays farther than this from the unit circle
/// is not a smooth crossing but a jump of the monodromy: the orbit grazed a backlash boundary.
const SMOOTH_CROSSING: f64 = 1e-2;

/// A branch point with its position `x = (y_0, p)` and unit tangent there, and the same in
/// the full unknowns of the multiple shooting (`z`, and the tangent `tz`, whose part in
/// `(y_0, p)` is `tangent`).
#[derive(Clone)]
pub struct Node {
    pub point: BranchPoint,
    pub x: Vector7,
    pub tangent: Vector7,
    pub z: DVector<f64>,
    pub tz: DVector<f64>,
}

/// What changes between the ends of a bracket.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Watch {
    /// The count of multipliers outside the unit circle.
    Stability,
    /// The impact regime of either stage.
    Impact,
    /// The sign of the tangent's parameter component (the branch turns in the parameter).
    Turn,
}

impl Watch {
    fn same(self, a: &Node, b: &Node) -> bool {
        match self {
            Watch::Stability => a.point.unstable_count() == b.point.unstable_count(),
            Watch::Impact => a.point.impact == b.point.impact,
            Watch::Turn => a.tangent[6] * b.tangent[6] > 0.0,
        }
    }

    /// Whether the bracket `a`, `b` changes.
    pub fn changes(self, a: &Node, b: &Node) -> bool {
        !self.same(a, b)
    }
}

/// The bifurcation between `a` and `b` (where `watch` changes), located to
/// `settings.locate_tolerance` in `(y, p)`. `after` is the index of `a` on its branch.
pub fn locate(
    sys: &System,
    a: &Node,
    b: &Node,
    watch: Watch,
    settings: &BranchSettings,
    after: usize,
) -> Bifurcation {
    let crossing = Crossing::between(a, b, watch);
    let (mut lo, mut hi) = (a.clone(), b.clone());
    let (mut g_lo, mut g_hi) = (crossing.g(&lo), crossing.g(&hi));
    let mut kept = 0i32;
    for _ in 0..MAX_BISECTIONS {
        let gap = hi.x - lo.x;
        if gap.norm() <= settings.locate_tolerance {
            break;
        }
        let s = crossing.next_fraction(g_lo, g_hi);
        let predicted = &lo.z + (&hi.z - &lo.z) * s;
        let chord = gap.normalize();
        let hint = &hi.z - &lo.z;
        let Ok(node) = on_branch(sys, &predicted, &chord, &hint, settings) else {
            break;
        };
        let g = crossing.g(&node);
        if g.is_some_and(|g| g.abs() <= CROSSING_TOLERANCE) {
            (lo, hi) = (node.clone(), node);
            break;
        }
        // Illinois: an end kept twice running has its value halved, so false position
        // does not stall on one side
        if crossing.same_side(&node, a, g, g_lo) {
            (lo, g_lo) = (node, g);
            kept = if kept < 0 { kept - 1 } else { -1 };
            if kept <= -2 {
                g_hi = g_hi.map(|v| v / 2.0);
            }
        } else {
            (hi, g_hi) = (node, g);
            kept = if kept > 0 { kept + 1 } else { 1 };
            if kept >= 2 {
                g_lo = g_lo.map(|v| v / 2.0);
            }
        }
    }
    let turns = Watch::Turn.changes(a, b);
    let (point, multiplier, kind) = match watch {
        Watch::Impact => {
            let (p, m) = nearest_crossing(&lo.point, &hi.point);
            (p, m, BifurcationKind::Grazing)
        }
        Watch::Stability => {
            let (p, m) = nearest_crossing(&lo.point, &hi.point);
            (p, m, classify(m))
        }
        Watch::Turn => turning_point(&lo, &hi),
    };
    Bifurcation {
        kind,
        point,
        multiplier,
        bracket: [a.point.parameter, b.point.parameter],
        after,
        parameter_turns: turns,
        stepped_over: false,
    }
}

/// Of a turn's bracket ends, the one nearer the turn (smaller parameter component of the
/// tangent), its multiplier nearest +1, and the kind: a fold when that multiplier is at +1
/// (within [`SMOOTH_CROSSING`]), else a corner of the flow (grazing).
fn turning_point(lo: &Node, hi: &Node) -> (BranchPoint, Complex<f64>, BifurcationKind) {
    let at = if lo.tangent[6].abs() <= hi.tangent[6].abs() {
        lo
    } else {
        hi
    };
    let m = at.point.nearest_plus_one();
    let kind = if (m - Complex::new(1.0, 0.0)).norm() <= SMOOTH_CROSSING {
        BifurcationKind::Fold
    } else {
        BifurcationKind::Grazing
    };
    (at.point.clone(), m, kind)
}

/// The function whose sign change is located. For a stability bracket a multiplier modulus
/// crossing one: the `j`-th largest, `j` the smaller end's count of multipliers outside the
/// circle, so `g = |m_j| - 1` is continuous along the branch and changes sign in the
/// bracket. For a turn the tangent's parameter component. Without one (an impact bracket, or
/// ends of the same sign) the bracket is bisected.
struct Crossing {
    watch: Watch,
    g: Option<Test>,
}

#[derive(Clone, Copy)]
enum Test {
    Modulus(usize),
    Slope,
}

impl Crossing {
    fn between(a: &Node, b: &Node, watch: Watch) -> Self {
        let test = match watch {
            Watch::Stability => {
                let j = a.point.unstable_count().min(b.point.unstable_count());
                (j < 6).then_some(Test::Modulus(j))
            }
            Watch::Turn => Some(Test::Slope),
            Watch::Impact => None,
        };
        let g = |n: &Node| test.map(|t| value(t, n));
        let usable = matches!((g(a), g(b)), (Some(x), Some(y)) if x * y < 0.0);
        Crossing {
            watch,
            g: test.filter(|_| usable),
        }
    }

    fn g(&self, n: &Node) -> Option<f64> {
        self.g.map(|t| value(t, n))
    }

    /// Where along the chord to try next: false position on `g`, else the midpoint.
    fn next_fraction(&self, g_lo: Option<f64>, g_hi: Option<f64>) -> f64 {
        match (g_lo, g_hi) {
            (Some(l), Some(h)) if l != h => (l / (l - h)).clamp(0.05, 0.95),
            _ => 0.5,
        }
    }

    /// Whether `p` (with `g`) lies on the side of the bracket's start `a` (with `g_a`).
    fn same_side(&self, p: &Node, a: &Node, g: Option<f64>, g_a: Option<f64>) -> bool {
        match (g, g_a) {
            (Some(g), Some(ga)) => g * ga > 0.0,
            _ => self.watch.same(p, a),
        }
    }
}

fn value(test: Test, n: &Node) -> f64 {
    match test {
        Test::Modulus(j) => n.point.orbit.floquet.multipliers[j].norm() - 1.0,
        Test::Slope => n.tangent[6],
    }
}

/// The branch point through `predicted` (full unknowns) on the hyperplane normal to
/// `normal` (in `(y_0, p)`), measured, with its tangent oriented like `hint` (full unknowns).
pub fn on_branch(
    sys: &System,
    predicted: &DVector<f64>,
    normal: &Vector7,
    hint: &DVector<f64>,
    settings: &BranchSettings,
) -> Result<Node, OrbitError> {
    let c = correct(
        sys,
        predicted,
        normal,
        settings.orbit.tolerance,
        settings.corrector_iterations,
    )?;
    let mut lin = c.lin;
    let point = BranchPoint::of(sys, &mut lin, c.iterations)?;
    let tz = tangent(sys, &lin.jacobian, hint).ok_or_else(|| OrbitError::NotConverged {
        iterations: c.iterations,
        residual: lin.residual,
        tolerance: settings.orbit.tolerance,
        reason: "the branch has no unique tangent here (a branch point)".to_string(),
        state: point.orbit.state,
    })?;
    Ok(Node {
        point,
        x: sys.project(&lin.z),
        tangent: sys.project(&tz),
        z: lin.z,
        tz,
    })
}

/// Of the bracket's ends, the one whose multiplier is nearest the unit circle, and that one.
fn nearest_crossing(lo: &BranchPoint, hi: &BranchPoint) -> (BranchPoint, Complex<f64>) {
    let off = |m: Complex<f64>| (m.norm() - 1.0).abs();
    let (ml, mh) = (lo.nearest_unit(), hi.nearest_unit());
    if off(ml) <= off(mh) {
        (lo.clone(), ml)
    } else {
        (hi.clone(), mh)
    }
}

/// The kind of a smooth crossing by where the multiplier leaves the unit circle.
fn classify(m: Complex<f64>) -> BifurcationKind {
    if (m.norm() - 1.0).abs() > SMOOTH_CROSSING {
        BifurcationKind::Grazing
    } else if m.im.abs() > COMPLEX_TOLERANCE * m.norm() {
        BifurcationKind::NeimarkSacker
    } else if m.re > 0.0 {
        BifurcationKind::Fold
    } else {
        BifurcationKind::PeriodDoubling
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classifies_by_where_the_multiplier_crosses() {
        let c = |re, im| Complex::new(re, im);
        assert_eq!(classify(c(1.0001, 0.0)), BifurcationKind::Fold);
        assert_eq!(classify(c(-0.9999, 0.0)), BifurcationKind::PeriodDoubling);
        assert_eq!(classify(c(0.6, 0.8)), BifurcationKind::NeimarkSacker);
        assert_eq!(classify(c(-1.3, 0.0)), BifurcationKind::Grazing);
    }
}

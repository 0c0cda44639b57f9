//! What the response at the current Omega is, read off the computed branches: the orbit the
//! branches have there (the stable one nearest the live RMS where there are several), its
//! period and stability, or the bifurcation after which no orbit of the branches is stable.

use std::sync::Arc;

use crate::orbit::continuation::{BifurcationKind, Branch};

/// The verdict shown on the status bar.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Response {
    #[default]
    Computing,
    /// The branches do not reach this Omega (or could not be computed); `gearphase orbit` may
    /// still find an orbit here.
    NotFound,
    /// An orbit of `period` system periods; `doubled_at`: the Omega of the period doubling
    /// its branch was switched at.
    Periodic {
        period: u32,
        stable: bool,
        max_multiplier: f64,
        doubled_at: Option<f64>,
    },
    /// Only unstable orbits here: the bifurcation where the branch lost stability.
    Unstable { kind: BifurcationKind, at: f64 },
}

/// A branch segment that crosses the Omega of interest.
struct Hit {
    branch: usize,
    segment: usize,
    rms: f64,
}

/// The response at `omega`; `live_rms` (RMS u1' of the live simulation) picks among several
/// stable orbits; `complete`: every branch has arrived.
pub fn response(
    branches: &[Arc<Branch>],
    omega: f64,
    live_rms: Option<f64>,
    complete: bool,
) -> Response {
    let hits = crossings(branches, omega);
    let stable_at = |h: &Hit| nearest_point(branches, h, omega).stable();
    let stable: Vec<&Hit> = hits.iter().filter(|h| stable_at(h)).collect();
    let pool: Vec<&Hit> = if stable.is_empty() {
        hits.iter().collect()
    } else {
        stable
    };
    let distance = |h: &&Hit| live_rms.map_or(0.0, |r| (h.rms - r).abs());
    let best = pool
        .iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)));
    // the same orbit on two switched branches (one from each end of a period-2 loop; RMS
    // equal to within the interpolation between points): the one whose doubling is nearer
    let born = |h: &&Hit| (doubled_at(branches, h).unwrap_or(omega) - omega).abs();
    let same = |h: &&&Hit| best.is_some_and(|b| (h.rms - b.rms).abs() <= 1e-3 * b.rms.abs());
    let Some(hit) = pool
        .iter()
        .filter(same)
        .min_by(|a, b| born(a).total_cmp(&born(b)))
    else {
        return if complete {
            Response::NotFound
        } else {
            Response::Computing
        };
    };
    let branch = &branches[hit.branch];
    let point = nearest_point(branches, hit, omega);
    if !point.stable()
        && let Some(b) = branch
            .bifurcations
            .iter()
            .rev()
            .find(|b| b.after <= hit.segment && b.kind != BifurcationKind::Grazing)
    {
        return Response::Unstable {
            kind: b.kind,
            at: b.point.point.omega,
        };
    }
    Response::Periodic {
        period: branch.period_multiple,
        stable: point.stable(),
        max_multiplier: point.max_multiplier(),
        doubled_at: doubled_at(branches, hit),
    }
}

/// Where a switched branch left its period doubling (its first point); none for the main one.
fn doubled_at(branches: &[Arc<Branch>], h: &Hit) -> Option<f64> {
    let first = branches[h.branch].points.first();
    (h.branch > 0)
        .then(|| first.map(|p| p.point.omega))
        .flatten()
}

/// Every segment of every branch whose Omega interval holds `omega`, with its RMS u1' there.
fn crossings(branches: &[Arc<Branch>], omega: f64) -> Vec<Hit> {
    let mut hits = Vec::new();
    for (bi, b) in branches.iter().enumerate() {
        for (i, w) in b.points.windows(2).enumerate() {
            let (a, c) = (w[0].point.omega, w[1].point.omega);
            if a == c || (a - omega) * (c - omega) > 0.0 {
                continue;
            }
            let t = (omega - a) / (c - a);
            hits.push(Hit {
                branch: bi,
                segment: i,
                rms: w[0].rms[0] + t * (w[1].rms[0] - w[0].rms[0]),
            });
        }
    }
    hits
}

fn nearest_point<'a>(
    branches: &'a [Arc<Branch>],
    h: &Hit,
    omega: f64,
) -> &'a crate::orbit::continuation::BranchPoint {
    let p = &branches[h.branch].points;
    let (a, c) = (&p[h.segment], &p[h.segment + 1]);
    if (a.point.omega - omega).abs() <= (c.point.omega - omega).abs() {
        a
    } else {
        c
    }
}

/// Short name of a bifurcation kind, as in the branch view's legend.
pub fn kind_short(k: BifurcationKind) -> &'static str {
    match k {
        BifurcationKind::Fold => "fold",
        BifurcationKind::PeriodDoubling => "PD",
        BifurcationKind::NeimarkSacker => "NS",
        BifurcationKind::Grazing => "grazing",
    }
}

impl Response {
    /// The status bar's words: the full form and the short one for a narrow line.
    pub fn text(&self) -> (String, String) {
        match self {
            Response::Computing => ("orbit: computing".into(), "orbit…".into()),
            // the branches start at the view's lowest Omega and may turn back at a fold before
            // this one: that says nothing of whether an orbit exists here
            Response::NotFound => ("orbit: off the branches".into(), "off branch".into()),
            Response::Periodic {
                period,
                stable,
                max_multiplier,
                doubled_at,
            } => {
                let word = if *stable { "stable" } else { "unstable" };
                let full = match doubled_at {
                    Some(at) if *stable => format!("period-{period} after PD at {at:.3}"),
                    _ => format!("period-{period} {word} |mu| {max_multiplier:.2}"),
                };
                (full, format!("P{period} {word}"))
            }
            Response::Unstable { kind, at } => {
                let lead = if *kind == BifurcationKind::NeimarkSacker {
                    "not periodic"
                } else {
                    "unstable"
                };
                (
                    format!("{lead}: {} at {at:.3}", kind_short(*kind)),
                    lead.into(),
                )
            }
        }
    }
}

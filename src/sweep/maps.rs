//! Maps over (Omega, phi) reduced along phi (docs/model.md section 8, the paper's Figs. 12-14): the
//! optimal-phase distribution over Omega, the critical Omega above which the phase has no
//! effect, max/min RMS over phi versus Omega, and the resonance peaks of the max curve.

use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};

use super::map_responses::{MapResponses, several_at};
use super::plan::{Direction, SweepRow};
use super::responses::RobustOptimum;
use crate::error::{Error, Hint, Result};
use crate::measure::objective::{
    BandTable, Objective, band_optimum, objective_by_phase, reduction, worst_within,
};
use crate::measure::{PhaseWorth, Verdict};
use crate::stage::Stage;

/// RMS versus phi at one Omega, reduced: what the phase is worth there, and how many of the
/// curve's points are not settled or not periodic. JSON keys `omega`, `count` (of optimal
/// phases), `optimal`, `no_effect`, `max`, `min`, `mean`, `worst_phase`, `best_phase`,
/// `reduction` (a fraction), `not_settled`, `not_periodic`.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseStats {
    pub omega: f64,
    pub worth: PhaseWorth,
    /// Points of the curve whose verdict is `not-settled` / `not-periodic` (docs/verdict.md).
    pub not_settled: usize,
    pub not_periodic: usize,
    /// Points whose record is too short to tell (`undetermined`; JSON key only when any).
    pub undetermined: usize,
    /// The responses of the curve where a map's analysis took this Omega's row (a sign of
    /// several responses, [`MapResponses`]); `None` where it did not (JSON keys only when
    /// taken).
    pub responses: Option<RowWorth>,
}

/// The responses of one Omega's curve over phi, each continued where it exists: how many,
/// at how many grid phases two or more coexist, and what the phase is worth on each alone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowWorth {
    pub count: usize,
    pub coexisting_points: usize,
    pub per_response: Vec<ResponseWorth>,
}

/// One response of a curve: its phi interval and the worth of the phase on it alone (the
/// judged stage).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseWorth {
    pub phi_from: f64,
    pub phi_to: f64,
    pub full_range: bool,
    pub worth: PhaseWorth,
}

impl PhaseStats {
    /// What choosing the phase is worth at this Omega as a fraction: the curve's reduction, or,
    /// where several responses were found, the largest reduction on one response alone (a
    /// jump between responses is not the phase's effect).
    pub fn phase_effect(&self) -> f64 {
        self.effect_worth().reduction()
    }

    /// The worth [`PhaseStats::phase_effect`] is taken from: the curve's, or, where several
    /// responses were found, that of the response the phase lowers the most (the first of
    /// equal).
    pub fn effect_worth(&self) -> &PhaseWorth {
        match &self.responses {
            Some(r) if r.count > 1 => r
                .per_response
                .iter()
                .map(|x| &x.worth)
                .reduce(|a, b| if b.reduction() > a.reduction() { b } else { a })
                .unwrap_or(&self.worth),
            _ => &self.worth,
        }
    }

    /// Several responses were found on this Omega's curve.
    pub fn several_responses(&self) -> bool {
        self.responses.as_ref().is_some_and(|r| r.count > 1)
    }
}

impl Serialize for PhaseStats {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let w = &self.worth;
        let mut m = s.serialize_struct("PhaseStats", 12)?;
        m.serialize_field("omega", &self.omega)?;
        m.serialize_field("count", &w.optimal.len())?;
        m.serialize_field("optimal", &w.optimal)?;
        m.serialize_field("no_effect", &w.no_effect)?;
        m.serialize_field("max", &w.rms_max)?;
        m.serialize_field("min", &w.rms_min)?;
        m.serialize_field("mean", &w.rms_mean)?;
        m.serialize_field("worst_phase", &w.worst_phase)?;
        m.serialize_field("best_phase", &w.best_phase)?;
        m.serialize_field("reduction", &w.reduction())?;
        m.serialize_field("not_settled", &self.not_settled)?;
        m.serialize_field("not_periodic", &self.not_periodic)?;
        if self.undetermined > 0 {
            m.serialize_field("undetermined", &self.undetermined)?;
        }
        if let Some(r) = &self.responses {
            m.serialize_field("responses", &r.count)?;
            m.serialize_field("coexisting_points", &r.coexisting_points)?;
            m.serialize_field("per_response", &r.per_response)?;
            m.serialize_field("phase_effect", &self.phase_effect())?;
        }
        m.end()
    }
}

/// The optimal-phase distribution of one stage over Omega.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalDistribution {
    /// The stage whose mesh velocity is judged (serialized by its number, 1 for `u1'`).
    pub stage: Stage,
    pub phase_range: f64,
    /// Phases per curve (the periodic grid `i range / n`).
    pub phase_points: usize,
    pub tolerance_fraction: f64,
    pub per_omega: Vec<PhaseStats>,
    /// Lowest Omega of the band from which on, up to the band's top, the phase has no effect
    /// (`None` when it has an effect at the top of the band).
    pub critical_omega: Option<f64>,
}

impl OptimalDistribution {
    /// Attach the responses a map's analysis found (`m`, on this distribution's grid) to the
    /// Omegas whose rows it took.
    pub fn with_responses(mut self, m: &MapResponses) -> Self {
        let stage = self.stage.index();
        for r in &m.rows {
            let Some(s) = self.per_omega.get_mut(r.i_omega) else {
                continue;
            };
            let rs = &r.responses;
            let n = rs.sample_response.len();
            s.responses = Some(RowWorth {
                count: rs.responses.len(),
                coexisting_points: (0..n).filter(|&ip| several_at(rs, ip)).count(),
                per_response: rs
                    .responses
                    .iter()
                    .map(|x| ResponseWorth {
                        phi_from: x.phi_from,
                        phi_to: x.phi_to,
                        full_range: x.full_range,
                        worth: x.worth(stage).clone(),
                    })
                    .collect(),
            });
        }
        self
    }
}

/// Indices into `phases` of a periodic grid `i range / n` (`i = 0..n`), dropping a last point at
/// `range` (the same system as 0). Errors unless the phases cover the complete range evenly.
pub fn periodic_phase_grid(phases: &[f64], range: f64) -> Result<Vec<usize>> {
    let mut n = phases.len();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * range.max(1e-300);
    if n >= 2 && close(phases[n - 1], range) && close(phases[0], 0.0) {
        n -= 1;
    }
    let even = n >= 3 && (0..n).all(|i| close(phases[i], range * i as f64 / n as f64));
    if !even {
        return Err(Error::invalid(
            "phase",
            format!(
                "{} values from {} to {}",
                phases.len(),
                phases[0],
                phases[phases.len() - 1]
            ),
            &format!(
                "optimal phases need at least 3 evenly spaced phases over the complete phasing range [0, {range})"
            ),
        )
        .hinted([Hint::FullPhaseRange]));
    }
    Ok((0..n).collect())
}

/// The default "calculation error" (docs/model.md section 7): the depth an optimal phase must exceed, as a fraction
/// of the mean RMS over phi.
pub const DEFAULT_TOLERANCE_FRACTION: f64 = 0.01;

/// The optimal-phase distribution of `stage` from the rows of one `direction` (the default start
/// when several were used), on the periodic phase grid. `tolerance_fraction` is the
/// "calculation error" of docs/model.md section 7 (default [`DEFAULT_TOLERANCE_FRACTION`]).
pub fn optimal_distribution(
    rows: &[SweepRow],
    omegas: &[f64],
    phases: &[f64],
    phase_range: f64,
    direction: Direction,
    stage: Stage,
    tolerance_fraction: f64,
) -> Result<OptimalDistribution> {
    let grid = periodic_phase_grid(phases, phase_range)?;
    let np = phases.len();
    let mut curve = vec![f64::NAN; omegas.len() * np];
    let mut verdict = vec![Verdict::Periodic; omegas.len() * np];
    for r in rows
        .iter()
        .filter(|r| r.direction == direction && r.start == 0)
    {
        curve[r.i_omega * np + r.i_phi] = r.rms[stage];
        verdict[r.i_omega * np + r.i_phi] = r.verdict;
    }
    let mut per_omega = Vec::with_capacity(omegas.len());
    for (io, &omega) in omegas.iter().enumerate() {
        let y: Vec<f64> = grid.iter().map(|&ip| curve[io * np + ip]).collect();
        if y.iter().any(|v| v.is_nan()) {
            return Err(Error::invalid(
                "sweep rows",
                format!("Omega {omega}"),
                "every grid point needs a result before the distribution is taken",
            ));
        }
        let count = |which| {
            grid.iter()
                .filter(|&&ip| verdict[io * np + ip] == which)
                .count()
        };
        let grid_phases: Vec<f64> = grid.iter().map(|&ip| phases[ip]).collect();
        per_omega.push(PhaseStats {
            omega,
            worth: PhaseWorth::of_curve(&grid_phases, &y, phase_range, tolerance_fraction),
            not_settled: count(Verdict::NotSettled),
            not_periodic: count(Verdict::NotPeriodic),
            undetermined: count(Verdict::Undetermined),
            responses: None,
        });
    }
    let critical_omega = {
        let mut k = per_omega.len();
        while k > 0 && per_omega[k - 1].worth.no_effect {
            k -= 1;
        }
        (k < per_omega.len()).then(|| per_omega[k].omega)
    };
    Ok(OptimalDistribution {
        stage,
        phase_range,
        phase_points: grid.len(),
        tolerance_fraction,
        per_omega,
        critical_omega,
    })
}

/// The single phase best over a speed band (docs/model.md section 7.4): the band objective of
/// one stage's RMS at every grid phase, its best and worst phase, what survives an assembly
/// error, and the same objective over the per-Omega optima (the phase chosen anew at every
/// speed, which one assembly cannot do).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandPhase {
    pub objective: Objective,
    /// The stage whose mesh velocity is judged (serialized by its number, 1 for `u1'`).
    pub stage: Stage,
    /// The objective at every grid phase.
    pub by_phase: Vec<f64>,
    pub best_phase: f64,
    pub best_value: f64,
    pub worst_phase: f64,
    pub worst_value: f64,
    /// `100 (worst - best) / worst` [%].
    pub reduction_percent: f64,
    /// The objective over the per-Omega smallest RMS: no single phase can do better.
    pub per_omega_optima_value: f64,
    /// `100 (best_value - per_omega_optima_value) / per_omega_optima_value` [%]: what one
    /// phase for the whole band costs against changing it with the speed.
    pub above_per_omega_percent: f64,
    /// The assembly error [stage-II mesh cycles], the worst objective within it (RMS linear in
    /// phi between grid phases) and the reduction that survives.
    pub half_width: f64,
    pub worst_within: f64,
    pub surviving_reduction_percent: f64,
}

/// [`BandPhase`] of `stage` from the independent rows of every Omega of the band, on the
/// periodic phase grid, with an assembly error of `+- half_width` stage-II mesh cycles.
#[allow(clippy::too_many_arguments)]
pub fn band_phase(
    rows: &[SweepRow],
    omegas: &[f64],
    phases: &[f64],
    phase_range: f64,
    stage: Stage,
    objective: Objective,
    half_width: f64,
) -> Result<BandPhase> {
    let (grid, values) = band_values(rows, omegas, phases, phase_range, stage)?;
    let table = BandTable {
        values: &values,
        phases: grid.len(),
    };
    let by_phase = objective_by_phase(objective, table);
    let opt = band_optimum(&by_phase);
    let step = phase_range / grid.len() as f64;
    let optima: Vec<f64> = (0..omegas.len())
        .map(|io| {
            (0..grid.len())
                .map(|ip| table.at(io, ip))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let ideal = objective.of(&optima);
    let best_phase = opt.best as f64 * step;
    let within = worst_within(objective, table, phase_range, best_phase, half_width);
    Ok(BandPhase {
        objective,
        stage,
        best_phase,
        best_value: opt.best_value,
        worst_phase: opt.worst as f64 * step,
        worst_value: opt.worst_value,
        reduction_percent: 100.0 * opt.reduction(),
        per_omega_optima_value: ideal,
        above_per_omega_percent: if ideal > 0.0 {
            100.0 * (opt.best_value - ideal) / ideal
        } else {
            0.0
        },
        half_width,
        worst_within: within,
        surviving_reduction_percent: 100.0 * reduction(opt.worst_value, within),
        by_phase,
    })
}

/// One stage's RMS of the independent rows on the periodic phase grid, band-major (a
/// [`BandTable`]'s values), with the grid's indices into `phases`.
fn band_values(
    rows: &[SweepRow],
    omegas: &[f64],
    phases: &[f64],
    phase_range: f64,
    stage: Stage,
) -> Result<(Vec<usize>, Vec<f64>)> {
    let grid = periodic_phase_grid(phases, phase_range)?;
    let np = phases.len();
    let mut curve = vec![f64::NAN; omegas.len() * np];
    for r in rows
        .iter()
        .filter(|r| r.direction == Direction::Independent && r.start == 0)
    {
        curve[r.i_omega * np + r.i_phi] = r.rms[stage];
    }
    let values: Vec<f64> = (0..omegas.len())
        .flat_map(|io| grid.iter().map(move |&ip| io * np + ip))
        .map(|k| curve[k])
        .collect();
    if omegas.is_empty() || values.iter().any(|v| v.is_nan()) {
        return Err(Error::invalid(
            "sweep rows",
            format!("{} Omegas", omegas.len()),
            "every band point needs a result at every grid phase",
        ));
    }
    Ok((grid, values))
}

/// Each optimal phase of `d` (per Omega) under an assembly error of `+- half_width` stage-II
/// mesh cycles: the worst RMS within it (linear between grid phases) and the reduction that
/// survives, against that Omega's largest RMS over phi.
pub fn robust_optima(
    d: &OptimalDistribution,
    rows: &[SweepRow],
    omegas: &[f64],
    phases: &[f64],
    half_width: f64,
) -> Result<Vec<Vec<RobustOptimum>>> {
    let (grid, values) = band_values(rows, omegas, phases, d.phase_range, d.stage)?;
    let n = grid.len();
    Ok(d.per_omega
        .iter()
        .enumerate()
        .map(|(io, s)| {
            let table = BandTable {
                values: &values[io * n..(io + 1) * n],
                phases: n,
            };
            s.worth
                .optimal
                .iter()
                .map(|o| {
                    let worst =
                        worst_within(Objective::Max, table, d.phase_range, o.phase, half_width);
                    RobustOptimum {
                        phase: o.phase,
                        rms: o.rms,
                        half_width,
                        worst_rms: worst,
                        surviving_reduction_percent: 100.0 * reduction(s.worth.rms_max, worst),
                        leaves_response: false,
                    }
                })
                .collect()
        })
        .collect())
}

/// Resonance peaks of the max-over-phi curve: interior local maxima whose prominence (the drop
/// to the lowest point on each side before a higher value, the smaller side) is at least
/// `min_prominence` of the peak value. Indices into `stats`, ascending in Omega.
pub fn resonance_peaks(stats: &[PhaseStats], min_prominence: f64) -> Vec<usize> {
    let y: Vec<f64> = stats.iter().map(|s| s.worth.rms_max).collect();
    let n = y.len();
    let mut peaks = Vec::new();
    for i in 1..n.saturating_sub(1) {
        if !(y[i] > y[i - 1] && y[i] >= y[i + 1]) {
            continue;
        }
        let side = |range: &mut dyn Iterator<Item = usize>| {
            let mut low = y[i];
            for k in range {
                if y[k] > y[i] {
                    break;
                }
                low = low.min(y[k]);
            }
            y[i] - low
        };
        let left = side(&mut (0..i).rev());
        let right = side(&mut (i + 1..n));
        if left.min(right) >= min_prominence * y[i] {
            peaks.push(i);
        }
    }
    peaks
}

/// A point where the up and down continuation branches disagree.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BranchDifference {
    pub omega: f64,
    pub phi: f64,
    /// RMS of `u1'` on the up and down branch.
    pub up: f64,
    pub down: f64,
}

/// Points where the up and down branches' RMS (either stage) differ by more than `relative`.
pub fn branch_differences(rows: &[SweepRow], relative: f64) -> Vec<BranchDifference> {
    use std::collections::HashMap;
    let down: HashMap<(usize, usize), &SweepRow> = rows
        .iter()
        .filter(|r| r.direction == Direction::Down)
        .map(|r| ((r.i_omega, r.i_phi), r))
        .collect();
    rows.iter()
        .filter(|r| r.direction == Direction::Up)
        .filter_map(|u| {
            let d = down.get(&(u.i_omega, u.i_phi))?;
            let differs = u
                .rms
                .iter()
                .zip(&d.rms)
                .any(|(&a, &b)| (a - b).abs() > relative * a.abs().max(b.abs()));
            differs.then_some(BranchDifference {
                omega: u.omega,
                phi: u.phi,
                up: u.rms[Stage::I],
                down: d.rms[Stage::I],
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_grid_accepts_full_and_closed_ranges() {
        let full: Vec<f64> = (0..5).map(|i| 0.5 * i as f64 / 5.0).collect();
        assert_eq!(periodic_phase_grid(&full, 0.5).unwrap().len(), 5);
        let closed: Vec<f64> = (0..6).map(|i| 0.1 * i as f64).collect();
        assert_eq!(periodic_phase_grid(&closed, 0.5).unwrap().len(), 5);
        assert!(periodic_phase_grid(&[0.0, 0.1, 0.2], 0.5).is_err());
    }

    fn stats(max: &[f64]) -> Vec<PhaseStats> {
        max.iter()
            .enumerate()
            .map(|(i, &m)| PhaseStats {
                omega: i as f64,
                worth: PhaseWorth {
                    rms_max: m,
                    rms_min: m,
                    rms_mean: m,
                    no_effect: true,
                    ..PhaseWorth::default()
                },
                not_settled: 0,
                not_periodic: 0,
                undetermined: 0,
                responses: None,
            })
            .collect()
    }

    #[test]
    fn peaks_are_prominent_local_maxima() {
        let s = stats(&[1.0, 3.0, 1.0, 1.05, 1.0, 2.0, 0.5]);
        assert_eq!(resonance_peaks(&s, 0.2), vec![1, 5]);
    }
}

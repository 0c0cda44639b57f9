//! The editable parameters of the Parameters pane: how each is shown, stepped and typed.
//!
//! Omega is typed in any unit [`Speed`] reads (Omega, input rpm, mesh Hz).
//! Every change goes through the library's own validation ([`Model::new`] for the gear set,
//! [`OperatingPoint::validate`] for Omega and phi): a refused value leaves the last valid one
//! running and the library's message is shown in place.

use crate::params::GearTrainParams;
use crate::stiffness::StiffnessMethod;
use crate::units::{Speed, Units};
use crate::{Model, OperatingPoint};

/// One row of the Parameters pane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Teeth of gear 1..4 (index 0..3).
    Teeth(usize),
    Phase,
    Omega,
    ZetaMesh,
    ZetaShaft,
    /// Half backlash of both stages \[mm\].
    Backlash,
    /// Load torque on gear 4 [N m].
    Torque,
    Stiffness,
}

/// The rows in display order.
pub const FIELDS: [Field; 11] = [
    Field::Teeth(0),
    Field::Teeth(1),
    Field::Teeth(2),
    Field::Teeth(3),
    Field::Phase,
    Field::Omega,
    Field::ZetaMesh,
    Field::ZetaShaft,
    Field::Backlash,
    Field::Torque,
    Field::Stiffness,
];

/// What a valid edit changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// A new gear set (already checked by `Model::new`).
    Params(Box<GearTrainParams>),
    /// A new operating point (already validated).
    Operating(OperatingPoint),
}

impl Field {
    pub fn label(self) -> &'static str {
        match self {
            Field::Teeth(0) => "z1",
            Field::Teeth(1) => "z2",
            Field::Teeth(2) => "z3",
            Field::Teeth(_) => "z4",
            Field::Phase => "phase phi",
            Field::Omega => "Omega",
            Field::ZetaMesh => "zeta mesh",
            Field::ZetaShaft => "zeta shaft",
            Field::Backlash => "backlash b",
            Field::Torque => "load Tout",
            Field::Stiffness => "stiffness",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Field::Phase => "cyc",
            Field::Backlash => "mm",
            Field::Torque => "N m",
            _ => "",
        }
    }

    /// The value as shown.
    pub fn show(self, p: &GearTrainParams, op: OperatingPoint) -> String {
        match self {
            Field::Teeth(i) => p.teeth.gear(i).to_string(),
            Field::Phase => fixed(op.phase, 4),
            Field::Omega => fixed(op.omega, 3),
            Field::ZetaMesh => fixed(p.zeta_m, 3),
            Field::ZetaShaft => fixed(p.zeta_s, 3),
            Field::Backlash => fixed(p.backlash_mm[0], 3),
            Field::Torque => fixed(p.torque_out_nm, 0),
            Field::Stiffness => {
                if p.kt.is_some() {
                    "direct k_t".into()
                } else {
                    p.stiffness.to_string()
                }
            }
        }
    }

    /// Fine step (coarse is ten times, five teeth for tooth counts).
    fn step(self, phase_range: f64) -> f64 {
        match self {
            Field::Teeth(_) => 1.0,
            Field::Phase => phase_range / 40.0,
            Field::Omega => 0.01,
            Field::ZetaMesh | Field::ZetaShaft => 0.005,
            Field::Backlash => 0.005,
            Field::Torque => 10.0,
            Field::Stiffness => 1.0,
        }
    }

    /// Step the value by `dir` (+1 or -1) fine steps, or coarse steps.
    pub fn nudge(
        self,
        p: &GearTrainParams,
        op: OperatingPoint,
        phase_range: f64,
        dir: i32,
        coarse: bool,
    ) -> Result<Edit, String> {
        let scale = match (self, coarse) {
            (_, false) => 1.0,
            (Field::Teeth(_), true) => 5.0,
            (_, true) => 10.0,
        };
        let delta = dir as f64 * scale * self.step(phase_range);
        match self {
            Field::Teeth(i) => {
                let z = *p.teeth.gear(i) as i64 + delta as i64;
                let z = u32::try_from(z).map_err(|_| {
                    format!(
                        "invalid teeth z{} = {z}: must be a whole number from 5 to 10000",
                        i + 1
                    )
                })?;
                self.set_number(p, op, z as f64)
            }
            Field::Stiffness => {
                let all = StiffnessMethod::ALL;
                let k = all.iter().position(|m| *m == p.stiffness).unwrap_or(0) as i64;
                let next = all[(k + dir as i64).rem_euclid(all.len() as i64) as usize];
                let mut q = p.clone();
                q.stiffness = next;
                q.kt = None;
                check_params(q)
            }
            Field::Phase => self.set_number(p, op, op.phase + delta),
            Field::Omega => {
                // round to the step grid so repeated steps stay readable
                let v = ((op.omega + delta) / 0.001).round() * 0.001;
                self.set_number(p, op, v)
            }
            _ => {
                let current = self.number(p, op);
                let v = current + delta;
                let v =
                    (v / (self.step(phase_range) * 1e-3)).round() * self.step(phase_range) * 1e-3;
                self.set_number(p, op, v)
            }
        }
    }

    fn number(self, p: &GearTrainParams, op: OperatingPoint) -> f64 {
        match self {
            Field::Teeth(i) => *p.teeth.gear(i) as f64,
            Field::Phase => op.phase,
            Field::Omega => op.omega,
            Field::ZetaMesh => p.zeta_m,
            Field::ZetaShaft => p.zeta_s,
            Field::Backlash => p.backlash_mm[0],
            Field::Torque => p.torque_out_nm,
            Field::Stiffness => 0.0,
        }
    }

    /// Parse typed text and apply it; Omega also takes input rpm and mesh Hz (`43000rpm`,
    /// `8.6kHz`), converted with the gear set's `units`.
    pub fn set_text(
        self,
        p: &GearTrainParams,
        op: OperatingPoint,
        units: &Units,
        text: &str,
    ) -> Result<Edit, String> {
        let t = text.trim();
        match self {
            Field::Omega => {
                // a plain number is Omega, checked by the operating point's own rule
                let omega = match t.parse::<f64>() {
                    Ok(v) => v,
                    Err(_) => {
                        let speed: Speed = t.parse().map_err(|e: crate::Error| e.to_string())?;
                        units.omega(speed)
                    }
                };
                self.set_number(p, op, omega)
            }
            Field::Stiffness => {
                let m: StiffnessMethod = t.parse()?;
                let mut q = p.clone();
                q.stiffness = m;
                q.kt = None;
                check_params(q)
            }
            Field::Teeth(i) => {
                let z: u32 = t.parse().map_err(|_| {
                    format!(
                        "'{t}' is not a whole number of teeth for z{} (allowed: whole numbers from 5 to 10000)",
                        i + 1
                    )
                })?;
                self.set_number(p, op, z as f64)
            }
            _ => {
                let v: f64 = t
                    .parse()
                    .map_err(|_| format!("'{t}' is not a number for {}", self.label()))?;
                self.set_number(p, op, v)
            }
        }
    }

    /// Apply a numeric value, validated by the library.
    fn set_number(self, p: &GearTrainParams, op: OperatingPoint, v: f64) -> Result<Edit, String> {
        let mut q = p.clone();
        match self {
            Field::Teeth(i) => {
                *q.teeth.gear_mut(i) = v as u32;
                q.name = "custom".into();
            }
            Field::Phase | Field::Omega => {
                let mut o = op;
                if self == Field::Phase {
                    o.phase = v;
                } else {
                    o.omega = v;
                }
                o.validate().map_err(|e| e.to_string())?;
                return Ok(Edit::Operating(o));
            }
            Field::ZetaMesh => q.zeta_m = v,
            Field::ZetaShaft => q.zeta_s = v,
            Field::Backlash => q.backlash_mm = [v, v].into(),
            Field::Torque => q.torque_out_nm = v,
            Field::Stiffness => {}
        }
        check_params(q)
    }
}

/// Accept a gear set only if the library builds a model from it.
fn check_params(q: GearTrainParams) -> Result<Edit, String> {
    Model::new(&q).map_err(|e| crate::tui::hints::error_text(&e))?;
    Ok(Edit::Params(Box::new(q)))
}

/// `x` with `decimals` decimals, or up to three more, or in exponent form, whichever first
/// shows it to 0.5 % (a load of 12.7 N m is not shown as `13`, an Omega of 0.0005 not as
/// `0.001`, a load of 1e-6 N m not as `0`).
fn fixed(x: f64, decimals: usize) -> String {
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
    use super::fixed;

    #[test]
    fn fixed_shows_the_value_to_half_a_percent() {
        assert_eq!(fixed(0.8, 3), "0.800");
        assert_eq!(fixed(400.0, 0), "400");
        assert_eq!(fixed(12.7, 0), "12.7");
        assert_eq!(fixed(0.0005, 3), "0.0005");
        assert_eq!(fixed(1e-6, 0), "1.000e-6");
        assert_eq!(fixed(0.0, 4), "0.0000");
    }
}

//! Physical units beside the dimensionless ones (docs/units.md).
//!
//! The model is nondimensionalised (docs/model.md section 4.6) with time `tau = wn t`,
//! `wn = sqrt(kbar_1 / m_e1)`, and displacements in half clearances `u = x / b1`. Hence:
//! - stage-I mesh frequency `f_m1 = Omega wn / (2 pi)` [Hz];
//! - input-shaft speed `n_1 = 60 f_m1 / z1` [rpm] (gear 1 meets `z1` teeth per revolution);
//! - a dimensionless velocity `u'` is `b1 wn u'` [m/s] of the dynamic transmission error.

use std::f64::consts::PI;
use std::str::FromStr;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numfmt::num;
use crate::stage::Stage;

/// The scales that turn the model's dimensionless quantities into physical ones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Units {
    /// Reference frequency `wn = sqrt(kbar_1 / m_e1)` [rad/s].
    pub wn: f64,
    /// Teeth of the input gear (gear 1).
    pub z1: u32,
    /// Stage-I half backlash `b1` [m], the displacement scale.
    pub b1: f64,
}

impl Units {
    /// The scales of `model`.
    pub fn of(model: &Model) -> Self {
        Units {
            wn: model.wn,
            z1: model.teeth[Stage::I].driver,
            b1: model.params.backlash_mm[Stage::I] * 1e-3,
        }
    }

    /// Stage-I mesh frequency [Hz] at `omega`: `f_m1 = Omega wn / (2 pi)`.
    pub fn mesh_hz(&self, omega: f64) -> f64 {
        omega * self.wn / (2.0 * PI)
    }

    /// Omega of the stage-I mesh frequency `hz`.
    pub fn omega_of_mesh_hz(&self, hz: f64) -> f64 {
        hz * 2.0 * PI / self.wn
    }

    /// Input-shaft speed [rpm] at `omega`: `n_1 = 60 f_m1 / z1`.
    pub fn input_rpm(&self, omega: f64) -> f64 {
        60.0 * self.mesh_hz(omega) / self.z1 as f64
    }

    /// Omega of the input-shaft speed `rpm`.
    pub fn omega_of_rpm(&self, rpm: f64) -> f64 {
        self.omega_of_mesh_hz(rpm * self.z1 as f64 / 60.0)
    }

    /// A dimensionless DTE velocity (or its RMS) `u'` in m/s: `b1 wn u'`.
    pub fn velocity_m_per_s(&self, u_dot: f64) -> f64 {
        u_dot * self.b1 * self.wn
    }

    /// Omega of `speed`.
    pub fn omega(&self, speed: Speed) -> f64 {
        match speed.unit {
            SpeedUnit::Omega => speed.value,
            SpeedUnit::Rpm => self.omega_of_rpm(speed.value),
            SpeedUnit::MeshHz => self.omega_of_mesh_hz(speed.value),
        }
    }

    /// `omega` in `unit` (the inverse of [`Units::omega`]).
    pub fn in_unit(&self, omega: f64, unit: SpeedUnit) -> f64 {
        match unit {
            SpeedUnit::Omega => omega,
            SpeedUnit::Rpm => self.input_rpm(omega),
            SpeedUnit::MeshHz => self.mesh_hz(omega),
        }
    }

    /// `omega` in all three units to six significant digits, as the text outputs say it:
    /// `Omega 0.8 (43134.4 rpm input, 8626.73 Hz mesh)`.
    pub fn speed_text(&self, omega: f64) -> String {
        format!(
            "Omega {} ({} rpm input, {} Hz mesh)",
            num(omega),
            num(self.input_rpm(omega)),
            num(self.mesh_hz(omega))
        )
    }
}

/// The CSV columns of [`Units::speed_columns`]: input-shaft speed [rpm], stage-I mesh
/// frequency [Hz].
pub const SPEED_COLUMNS: &str = "input_rpm,mesh_hz";

impl Units {
    /// `omega` as the values of [`SPEED_COLUMNS`] (shortest round-trip form).
    pub fn speed_columns(&self, omega: f64) -> String {
        format!("{},{}", self.input_rpm(omega), self.mesh_hz(omega))
    }
}

/// The unit a speed is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedUnit {
    /// Dimensionless mesh frequency `Omega = 2 pi f_m1 / wn`.
    Omega,
    /// Input-shaft speed [rpm].
    Rpm,
    /// Stage-I mesh frequency [Hz].
    MeshHz,
}

impl SpeedUnit {
    /// The name of a speed axis in this unit, for plots.
    pub fn axis_label(self) -> &'static str {
        match self {
            SpeedUnit::Omega => "dimensionless mesh frequency Omega",
            SpeedUnit::Rpm => "input-shaft speed [rpm]",
            SpeedUnit::MeshHz => "stage-I mesh frequency [Hz]",
        }
    }
}

/// A speed as a user gave it: Omega, input rpm or stage-I mesh Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Speed {
    pub value: f64,
    pub unit: SpeedUnit,
}

impl Speed {
    pub fn omega(value: f64) -> Self {
        Speed {
            value,
            unit: SpeedUnit::Omega,
        }
    }
    pub fn rpm(value: f64) -> Self {
        Speed {
            value,
            unit: SpeedUnit::Rpm,
        }
    }
    pub fn mesh_hz(value: f64) -> Self {
        Speed {
            value,
            unit: SpeedUnit::MeshHz,
        }
    }
}

/// Parses `0.8` (Omega), `43000rpm`, `8600hz` or `8.6khz` (spaces and case ignored), for a
/// field that takes any of the three.
impl FromStr for Speed {
    type Err = Error;

    fn from_str(text: &str) -> Result<Self> {
        let t: String = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect::<String>()
            .to_ascii_lowercase();
        let (number, make, scale): (&str, fn(f64) -> Speed, f64) =
            if let Some(n) = t.strip_suffix("rpm") {
                (n, Speed::rpm, 1.0)
            } else if let Some(n) = t.strip_suffix("khz") {
                (n, Speed::mesh_hz, 1e3)
            } else if let Some(n) = t.strip_suffix("hz") {
                (n, Speed::mesh_hz, 1.0)
            } else {
                (t.as_str(), Speed::omega, 1.0)
            };
        match number.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(make(v * scale)),
            _ => Err(Error::invalid(
                "speed",
                format!("'{text}'"),
                "a number > 0: Omega (0.8), input rpm (43000rpm) or mesh Hz (8600hz, 8.6khz)",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_parse_in_three_units() {
        assert_eq!("0.8".parse::<Speed>().unwrap(), Speed::omega(0.8));
        assert_eq!("43000 RPM".parse::<Speed>().unwrap(), Speed::rpm(43000.0));
        assert_eq!("8.6kHz".parse::<Speed>().unwrap(), Speed::mesh_hz(8600.0));
        assert_eq!("8600hz".parse::<Speed>().unwrap(), Speed::mesh_hz(8600.0));
        for bad in ["", "rpm", "-1", "0", "nan", "1e400hz", "fast"] {
            assert!(bad.parse::<Speed>().is_err(), "{bad}");
        }
    }
}

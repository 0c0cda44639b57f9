//! Physical parameters of a two-stage train, presets and validation (docs/model.md sections 1
//! and 4).
//!
//! Units follow the TOML keys: lengths in mm where the key says `_mm`, SI otherwise.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, require_range};
use crate::spelling::spelled;
use crate::stiffness::{StiffnessMethod, Tvms};

mod file;

pub use file::MAX_PRESET_BYTES;

spelled! {
    /// Which contact ratio drives the stiffness wave.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum ContactRatioMode for "contact-ratio mode" {
        /// The paper's formula (reproduces its Tables 2-3).
        #[default]
        Paper,
        /// Contact capped at the interference points.
        Capped,
    }
}

/// Every physical input of the model. Defaults are the paper's Table 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GearTrainParams {
    /// Preset name (informational).
    pub name: String,
    /// Teeth `[z1, z2, z3, z4]`; gears 2 and 3 share the intermediate shaft.
    pub teeth: Vec<u32>,
    pub module_mm: f64,
    pub pressure_angle_deg: f64,
    pub face_width_mm: f64,
    /// Addendum coefficient `ha*`.
    pub addendum_coeff: f64,
    /// Clearance coefficient `c*`.
    pub clearance_coeff: f64,
    /// Young's modulus \[Pa\].
    pub youngs_modulus_pa: f64,
    pub poisson: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Load torque on gear 4 [N m]; the input torque follows from static balance.
    pub torque_out_nm: f64,
    /// Half backlash `b` of stage I and stage II \[mm\].
    #[serde(deserialize_with = "file::exact")]
    pub backlash_mm: [f64; 2],
    pub shaft_diameter_mm: f64,
    pub shaft_length_mm: f64,
    /// Shaft torsional stiffness [N m/rad]; overrides diameter and length when given.
    pub shaft_stiffness: Option<f64>,
    /// Mesh damping ratio.
    pub zeta_m: f64,
    /// Shaft damping ratio.
    pub zeta_s: f64,
    pub stiffness: StiffnessMethod,
    /// Single-pair stiffness per stage [N/m]; overrides `stiffness` when given.
    #[serde(deserialize_with = "file::exact_opt")]
    pub kt: Option<[f64; 2]>,
    /// Hub bore diameter of gears 1-4 \[mm\] (the energy method's fillet foundation);
    /// half the root diameter when absent.
    pub bore_mm: Option<[f64; 4]>,
    /// Stiffness in the dynamics: the rectangular wave or the method's mesh curve.
    pub tvms: Tvms,
    /// Staircase levels per mesh cycle for `tvms = "curve"` in the exact engine.
    pub tvms_levels: u32,
    /// Gear inertias [kg m^2]; solid discs at the pitch radius when absent.
    #[serde(deserialize_with = "file::exact_opt")]
    pub inertia: Option<[f64; 4]>,
    /// Amplitude of the static transmission error `e_aj sin(2 pi s_j)` per stage \[mm\].
    #[serde(deserialize_with = "file::exact")]
    pub te_amplitude_mm: [f64; 2],
    pub contact_ratio: ContactRatioMode,
}

impl Default for GearTrainParams {
    fn default() -> Self {
        GearTrainParams {
            name: "custom".into(),
            teeth: vec![12, 24, 12, 24],
            module_mm: 3.0,
            pressure_angle_deg: 20.0,
            face_width_mm: 20.0,
            addendum_coeff: 1.0,
            clearance_coeff: 0.25,
            youngs_modulus_pa: 206e9,
            poisson: 0.3,
            density: 7850.0,
            torque_out_nm: 400.0,
            backlash_mm: [0.05, 0.05],
            shaft_diameter_mm: 40.0,
            shaft_length_mm: 100.0,
            shaft_stiffness: None,
            zeta_m: 0.05,
            zeta_s: 0.02,
            stiffness: StiffnessMethod::Iso6336,
            kt: None,
            bore_mm: None,
            tvms: Tvms::Rect,
            tvms_levels: 16,
            inertia: None,
            te_amplitude_mm: [0.0, 0.0],
            contact_ratio: ContactRatioMode::Paper,
        }
    }
}

/// Presets shipped in `assets/presets/`, compiled into the binary.
pub const PRESETS: [(&str, &str); 4] = [
    ("ratio1", include_str!("../assets/presets/ratio1.toml")),
    ("ratio2", include_str!("../assets/presets/ratio2.toml")),
    ("ratio3", include_str!("../assets/presets/ratio3.toml")),
    ("defaults", include_str!("../assets/presets/defaults.toml")),
];

impl GearTrainParams {
    /// A shipped preset by name.
    pub fn preset(name: &str) -> Result<Self> {
        let (_, text) =
            PRESETS
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| Error::UnknownPreset {
                    name: name.to_string(),
                    available: PRESETS
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
        Self::from_toml(text, Path::new(&format!("assets/presets/{name}.toml")))
    }

    /// A preset name, or a path (anything containing '/' or ending in `.toml`, `.json` or
    /// `.csv`) to a regular file of at most [`MAX_PRESET_BYTES`], checked before it is opened:
    /// a TOML preset, or a JSON or CSV result of gearphase, whose run record holds the gear
    /// set it was computed with ([`crate::io::provenance`]).
    pub fn load(name_or_path: &str) -> Result<Self> {
        let result = [".json", ".csv"].iter().any(|e| name_or_path.ends_with(e));
        if name_or_path.contains('/') || name_or_path.ends_with(".toml") || result {
            let path = Path::new(name_or_path);
            let limit = if result {
                file::MAX_RESULT_BYTES
            } else {
                MAX_PRESET_BYTES
            };
            let text = file::read_preset(path, limit)?;
            if !result {
                return Self::from_toml(&text, path);
            }
            let toml = crate::io::provenance::preset_of_result(&text)
                .ok_or_else(|| crate::io::provenance::no_preset(path))?;
            Self::from_toml(&toml, path)
        } else {
            Self::preset(name_or_path)
        }
    }

    /// Parse TOML (unknown keys rejected, arrays of exactly one item per stage or gear, at
    /// least one key, errors with line and column) and validate.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self> {
        file::require_settings(text).map_err(|message| Error::Config {
            path: path.into(),
            message: message.trim_end().to_string(),
        })?;
        let params: GearTrainParams = toml::from_str(text).map_err(|e| Error::Config {
            path: path.into(),
            message: e.to_string().trim_end().to_string(),
        })?;
        params.validate().map_err(|e| Error::Config {
            path: path.into(),
            message: e.to_string(),
        })?;
        Ok(params)
    }

    /// Teeth as a fixed array (validated to four entries).
    pub fn teeth4(&self) -> [u32; 4] {
        [self.teeth[0], self.teeth[1], self.teeth[2], self.teeth[3]]
    }

    /// Check every value against its allowed range (geometry checks live in the model).
    pub fn validate(&self) -> Result<()> {
        if self.teeth.len() != 4 {
            return Err(Error::invalid(
                "teeth",
                format!("{:?}", self.teeth),
                "need exactly four tooth counts z1,z2,z3,z4 (two stages)",
            ));
        }
        for (i, &z) in self.teeth.iter().enumerate() {
            if !(5..=10_000).contains(&z) {
                return Err(Error::invalid(
                    &format!("teeth z{}", i + 1),
                    z,
                    "must be a whole number from 5 to 10000",
                ));
            }
        }
        require_range("module_mm", self.module_mm, 0.01, 1000.0, " mm")?;
        if !(self.pressure_angle_deg.is_finite()
            && self.pressure_angle_deg > 5.0
            && self.pressure_angle_deg < 45.0)
        {
            return Err(Error::invalid(
                "pressure_angle_deg",
                self.pressure_angle_deg,
                "must lie between 5 and 45 degrees",
            ));
        }
        require_range("face_width_mm", self.face_width_mm, 0.01, 1e4, " mm")?;
        require_range("addendum_coeff", self.addendum_coeff, 0.01, 2.0, "")?;
        require_range("clearance_coeff", self.clearance_coeff, 0.0, 1.0, "")?;
        require_range(
            "youngs_modulus_pa",
            self.youngs_modulus_pa,
            1e6,
            1e13,
            " Pa",
        )?;
        if !(self.poisson.is_finite() && self.poisson > -1.0 && self.poisson < 0.5) {
            return Err(Error::invalid(
                "poisson",
                self.poisson,
                "must lie in (-1, 0.5)",
            ));
        }
        require_range("density", self.density, 1.0, 1e5, " kg/m^3")?;
        require_range("torque_out_nm", self.torque_out_nm, 1e-9, 1e10, " N m")?;
        require_range(
            "backlash_mm (stage I)",
            self.backlash_mm[0],
            1e-6,
            100.0,
            " mm",
        )?;
        require_range(
            "backlash_mm (stage II)",
            self.backlash_mm[1],
            0.0,
            100.0,
            " mm",
        )?;
        require_range(
            "shaft_diameter_mm",
            self.shaft_diameter_mm,
            0.01,
            1e4,
            " mm",
        )?;
        require_range("shaft_length_mm", self.shaft_length_mm, 0.01, 1e5, " mm")?;
        if let Some(ks) = self.shaft_stiffness {
            require_range("shaft_stiffness", ks, 1e-6, 1e15, " N m/rad")?;
        }
        for (name, z) in [("zeta_m", self.zeta_m), ("zeta_s", self.zeta_s)] {
            if !(z.is_finite() && (0.0..1.0).contains(&z)) {
                return Err(Error::invalid(name, z, "damping ratio must lie in [0, 1)"));
            }
        }
        if let Some(kt) = self.kt {
            require_range("kt (stage I)", kt[0], 1e3, 1e13, " N/m")?;
            require_range("kt (stage II)", kt[1], 1e3, 1e13, " N/m")?;
        }
        if let Some(bore) = self.bore_mm {
            for (i, d) in bore.iter().enumerate() {
                require_range(&format!("bore_mm (gear {})", i + 1), *d, 0.01, 1e4, " mm")?;
            }
        }
        crate::stiffness::check_levels(self.tvms_levels)?;
        if let Some(inertia) = self.inertia {
            for (i, v) in inertia.iter().enumerate() {
                require_range(&format!("inertia I{}", i + 1), *v, 1e-20, 1e12, " kg m^2")?;
            }
        }
        require_range(
            "te_amplitude_mm (stage I)",
            self.te_amplitude_mm[0],
            0.0,
            100.0,
            " mm",
        )?;
        require_range(
            "te_amplitude_mm (stage II)",
            self.te_amplitude_mm[1],
            0.0,
            100.0,
            " mm",
        )?;
        Ok(())
    }
}

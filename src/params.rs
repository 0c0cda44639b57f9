//! Physical parameters of a train, presets and validation (docs/model.md sections 1 and 4).
//!
//! Units follow the TOML keys: lengths in mm where the key says `_mm`, SI otherwise. What each
//! stage or gear has is a [`PerStage`] list (gear lists as a driver-driven [`Pair`] per stage),
//! written in TOML as a plain list in stage (gear) order: a train of 1 to [`MAX_STAGES`] stages
//! (2 to 8 tooth counts). A per-stage key left out takes its default for every stage.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, require_range};
use crate::stage::{MAX_STAGES, Pair, PerStage, Stage, gear_order};
use crate::stiffness::{StiffnessMethod, Tvms};

mod file;
mod spread;

pub use crate::choices::{ContactLaw, ContactRatioMode};
pub use file::{CSV_PRESET_MARK, MAX_PRESET_BYTES};
pub use spread::{Each, Spread};

/// Every physical input of the model. Defaults are the paper's Table 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GearTrainParams {
    /// Preset name (informational).
    pub name: String,
    /// Teeth of each stage's driver and driven gear; TOML `teeth = [z1, z2, z3, z4]` in gear
    /// order (gears 2 and 3 share the intermediate shaft).
    #[serde(with = "gear_order")]
    pub teeth: PerStage<Pair<u32>>,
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
    /// Half backlash `b` per stage \[mm\].
    pub backlash_mm: PerStage<f64>,
    /// Diameter of each intermediate shaft \[mm\], one value for all or one per shaft.
    pub shaft_diameter_mm: Spread,
    /// Length of each intermediate shaft \[mm\], one value for all or one per shaft.
    pub shaft_length_mm: Spread,
    /// Torsional stiffness of each intermediate shaft [N m/rad], one value for all or one per
    /// shaft; overrides diameter and length when given.
    pub shaft_stiffness: Option<Spread>,
    /// Mesh damping ratio, one value for all stages or one per stage.
    pub zeta_m: Spread,
    /// Shaft damping ratio, one value for all shafts or one per shaft.
    pub zeta_s: Spread,
    pub stiffness: StiffnessMethod,
    /// Single-pair stiffness per stage [N/m]; overrides `stiffness` when given.
    pub kt: Option<PerStage<f64>>,
    /// Hub bore diameter of each gear \[mm\] (the energy method's fillet foundation), TOML in
    /// gear order; half the root diameter when absent.
    #[serde(with = "gear_order::option")]
    pub bore_mm: Option<PerStage<Pair<f64>>>,
    /// Stiffness in the dynamics: the rectangular wave or the method's mesh curve.
    pub tvms: Tvms,
    /// Staircase levels per mesh cycle for `tvms = "curve"` in the exact engine.
    pub tvms_levels: u32,
    /// Gear inertias [kg m^2], TOML in gear order; solid discs at the pitch radius when absent.
    #[serde(with = "gear_order::option")]
    pub inertia: Option<PerStage<Pair<f64>>>,
    /// Amplitude of the static transmission error `e_aj sin(2 pi s_j)` per stage \[mm\].
    pub te_amplitude_mm: PerStage<f64>,
    pub contact_ratio: ContactRatioMode,
    /// The contact law; written only when not the default, so existing outputs are unchanged.
    #[serde(skip_serializing_if = "ContactLaw::is_backlash")]
    pub contact: ContactLaw,
}

impl Default for GearTrainParams {
    fn default() -> Self {
        GearTrainParams {
            name: "custom".into(),
            teeth: PerStage::from([Pair::new(12, 24), Pair::new(12, 24)]),
            module_mm: 3.0,
            pressure_angle_deg: 20.0,
            face_width_mm: 20.0,
            addendum_coeff: 1.0,
            clearance_coeff: 0.25,
            youngs_modulus_pa: 206e9,
            poisson: 0.3,
            density: 7850.0,
            torque_out_nm: 400.0,
            backlash_mm: PerStage::from([0.05, 0.05]),
            shaft_diameter_mm: Spread::all(40.0),
            shaft_length_mm: Spread::all(100.0),
            shaft_stiffness: None,
            zeta_m: Spread::all(0.05),
            zeta_s: Spread::all(0.02),
            stiffness: StiffnessMethod::Iso6336,
            kt: None,
            bore_mm: None,
            tvms: Tvms::Rect,
            tvms_levels: 16,
            inertia: None,
            te_amplitude_mm: PerStage::from([0.0, 0.0]),
            contact_ratio: ContactRatioMode::Paper,
            contact: ContactLaw::Backlash,
        }
    }
}

/// Presets shipped in `assets/presets/`, compiled into the binary.
pub const PRESETS: [(&str, &str); 8] = [
    ("ratio1", include_str!("../assets/presets/ratio1.toml")),
    ("ratio2", include_str!("../assets/presets/ratio2.toml")),
    ("ratio3", include_str!("../assets/presets/ratio3.toml")),
    ("defaults", include_str!("../assets/presets/defaults.toml")),
    ("single", include_str!("../assets/presets/single.toml")),
    ("reducer3", include_str!("../assets/presets/reducer3.toml")),
    (
        "reducer3-coprime",
        include_str!("../assets/presets/reducer3-coprime.toml"),
    ),
    ("reducer4", include_str!("../assets/presets/reducer4.toml")),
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
    /// set it was computed with ([`crate::provenance`]).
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
            let toml = file::preset_of_result(&text).ok_or_else(|| file::no_preset(path))?;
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
        let mut params: GearTrainParams = toml::from_str(text).map_err(|e| Error::Config {
            path: path.into(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| Error::Config {
            path: path.into(),
            message: e.to_string().trim_end().to_string(),
        })?;
        params.spread_defaults(|key| !table.contains_key(key));
        params.validate().map_err(|e| Error::Config {
            path: path.into(),
            message: e.to_string(),
        })?;
        Ok(params)
    }

    /// Set the tooth counts, and spread every per-stage list that holds one value for all its
    /// stages (a default, or a value given once) over the new stage count; a list of differing
    /// values is left for [`GearTrainParams::validate`] to refuse if its length no longer fits.
    pub fn set_teeth(&mut self, teeth: PerStage<Pair<u32>>) {
        self.teeth = teeth;
        self.spread_defaults(|_| true);
    }

    /// Spread the per-stage lists that `spread(key)` allows and that hold one value for all
    /// stages over the tooth list's stage count (a three-stage preset that leaves
    /// `backlash_mm` out gets the default for all three stages).
    fn spread_defaults(&mut self, spread: impl Fn(&str) -> bool) {
        let n = self.stages();
        let uniform = |v: &PerStage<f64>| v.iter().all(|x| *x == *v.first());
        for (key, list) in [
            ("backlash_mm", &mut self.backlash_mm),
            ("te_amplitude_mm", &mut self.te_amplitude_mm),
        ] {
            if list.len() != n && (1..=MAX_STAGES).contains(&n) && spread(key) && uniform(list) {
                *list = PerStage::splat(n, *list.first());
            }
        }
        if let Some(kt) = &mut self.kt
            && kt.len() != n
            && (1..=MAX_STAGES).contains(&n)
            && spread("kt")
            && uniform(kt)
        {
            *kt = PerStage::splat(n, *kt.first());
        }
    }

    /// Number of stages (the tooth list's).
    pub fn stages(&self) -> usize {
        self.teeth.len()
    }

    /// Check every value against its allowed range (geometry checks live in the model).
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_STAGES).contains(&self.stages()) {
            return Err(Error::invalid(
                "teeth",
                format!("{:?}", self.teeth.gears().collect::<Vec<_>>()),
                &format!(
                    "need an even count of 2 to {} tooth counts z1,z2,...: a driver and a \
                     driven gear per stage, 1 to {MAX_STAGES} stages",
                    2 * MAX_STAGES
                ),
            ));
        }
        for (i, &z) in self.teeth.gears().enumerate() {
            if !(5..=10_000).contains(&z) {
                return Err(Error::invalid(
                    &format!("teeth z{}", i + 1),
                    z,
                    "must be a whole number from 5 to 10000",
                ));
            }
        }
        self.require_per_stage("backlash_mm", self.backlash_mm.len())?;
        self.require_per_stage("te_amplitude_mm", self.te_amplitude_mm.len())?;
        if let Some(kt) = &self.kt {
            self.require_per_stage("kt", kt.len())?;
        }
        if let Some(bore) = &self.bore_mm {
            self.require_per_stage("bore_mm", bore.len())?;
        }
        if let Some(inertia) = &self.inertia {
            self.require_per_stage("inertia", inertia.len())?;
        }
        let n = self.stages();
        self.zeta_m.require_count("zeta_m", Each::Stage, n)?;
        self.zeta_s.require_count("zeta_s", Each::Shaft, n)?;
        self.shaft_diameter_mm
            .require_count("shaft_diameter_mm", Each::Shaft, n)?;
        self.shaft_length_mm
            .require_count("shaft_length_mm", Each::Shaft, n)?;
        if let Some(ks) = &self.shaft_stiffness {
            ks.require_count("shaft_stiffness", Each::Shaft, n)?;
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
        for (stage, &b) in self.backlash_mm.enumerate() {
            // stage I's backlash is the length scale; the others may be zero
            let least = if stage == Stage::I { 1e-6 } else { 0.0 };
            require_range(
                &format!("backlash_mm (stage {stage})"),
                b,
                least,
                100.0,
                " mm",
            )?;
        }
        let shaft = Each::Shaft;
        self.shaft_diameter_mm
            .require_range("shaft_diameter_mm", shaft, 0.01, 1e4, " mm")?;
        self.shaft_length_mm
            .require_range("shaft_length_mm", shaft, 0.01, 1e5, " mm")?;
        if let Some(ks) = &self.shaft_stiffness {
            ks.require_range("shaft_stiffness", shaft, 1e-6, 1e15, " N m/rad")?;
        }
        let ratios = [
            self.zeta_m.named("zeta_m", Each::Stage),
            self.zeta_s.named("zeta_s", shaft),
        ];
        for (name, z) in ratios.into_iter().flatten() {
            if !(z.is_finite() && (0.0..1.0).contains(&z)) {
                return Err(Error::invalid(&name, z, "damping ratio must lie in [0, 1)"));
            }
        }
        if let Some(kt) = &self.kt {
            for (stage, &k) in kt.enumerate() {
                require_range(&format!("kt (stage {stage})"), k, 1e3, 1e13, " N/m")?;
            }
        }
        if let Some(bore) = &self.bore_mm {
            for (i, d) in bore.gears().enumerate() {
                require_range(&format!("bore_mm (gear {})", i + 1), *d, 0.01, 1e4, " mm")?;
            }
        }
        crate::stiffness::check_levels(self.tvms_levels)?;
        if let Some(inertia) = &self.inertia {
            for (i, v) in inertia.gears().enumerate() {
                require_range(&format!("inertia I{}", i + 1), *v, 1e-20, 1e12, " kg m^2")?;
            }
        }
        for (stage, &e) in self.te_amplitude_mm.enumerate() {
            require_range(
                &format!("te_amplitude_mm (stage {stage})"),
                e,
                0.0,
                100.0,
                " mm",
            )?;
        }
        Ok(())
    }

    /// Refuse a per-stage list of `len` items that is not one per stage.
    fn require_per_stage(&self, key: &str, len: usize) -> Result<()> {
        if len == self.stages() {
            return Ok(());
        }
        Err(Error::invalid(
            key,
            format!("{len} item{}", if len == 1 { "" } else { "s" }),
            &format!(
                "need one value per stage ({} for {} stages; at most {MAX_STAGES})",
                self.stages(),
                self.stages()
            ),
        ))
    }
}

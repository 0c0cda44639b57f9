//! The theory read-out of a gear set: geometry, phasing, stiffness and linear modes in one
//! serialisable record (shared by `gearphase theory` and the dashboard).

use serde::Serialize;

use crate::model::{GeometryWarning, Model, Resonance, WarningKind};
use crate::phase::PhasingTheory;
use crate::stage::{Pair, PerStage, Shaft, gear_order};

/// Shaft-to-mesh torsional stiffness ratio below which the stages count as decoupled.
pub const DECOUPLED_RATIO: f64 = 0.05;

/// Everything `gearphase theory` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Theory {
    pub name: String,
    /// Teeth in gear order (JSON `[z1, z2, z3, z4]`).
    #[serde(with = "gear_order")]
    pub teeth: PerStage<Pair<u32>>,
    /// Contact ratio per stage as used (paper's formula unless `contact_ratio = "capped"`).
    pub contact_ratio: PerStage<f64>,
    pub contact_ratio_paper: PerStage<f64>,
    pub contact_ratio_capped: PerStage<f64>,
    /// The first intermediate shaft's phasing (the whole torus for two stages; a single pair
    /// has none: gcd 1, range 0); `phasing` has every shaft's and the torus.
    pub gcd: u32,
    pub coprime: bool,
    /// Complete phasing range `g/z2` (stage-II mesh cycles).
    pub phase_range: f64,
    /// The same range as a relative angle of gear 3 against gear 2 \[deg\], `360 / lcm(z2, z3)`.
    pub phase_range_shaft_deg: f64,
    /// The train's system period in stage-I mesh cycles (`z2/g` for two stages) and in stage-II
    /// cycles (`z3/g`; 0 for a single pair).
    pub system_period_mesh_cycles: u64,
    pub system_period_stage2_cycles: u64,
    pub mesh_ratio: f64,
    /// Every shaft's phasing and the phase torus (docs/model.md section 2.3).
    pub phasing: PhasingTheory,
    /// Single-pair and mean mesh stiffness per stage [N/m].
    pub k_t: PerStage<f64>,
    pub k_mean: PerStage<f64>,
    pub stiffness_method: String,
    /// The first shaft's stiffness [N m/rad] and coupling ratio (none for a single pair).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k_shaft: Option<f64>,
    /// `ks / min(kbar1 rb2^2, kbar2 rb3^2)`: how strongly the shaft couples the stages.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shaft_coupling_ratio: Option<f64>,
    /// Every shaft's stiffness [N m/rad] and coupling ratio, in shaft order.
    pub shafts: Vec<ShaftCoupling>,
    /// Gear inertias [kg m^2] in gear order.
    #[serde(with = "gear_order")]
    pub inertia: PerStage<Pair<f64>>,
    pub torque_in_nm: f64,
    pub torque_out_nm: f64,
    /// `wn = sqrt(kbar_1 / m_e1)` [rad/s].
    pub omega_n: f64,
    /// `w_k / wn`, ascending.
    pub natural_frequencies: Vec<f64>,
    /// Linear resonance predictions in Omega (ascending).
    pub resonances: Vec<Resonance>,
    pub warnings: Vec<GeometryWarning>,
}

/// How stiffly one intermediate shaft couples the two stages it joins.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShaftCoupling {
    pub shaft: Shaft,
    /// Torsional stiffness [N m/rad].
    pub k_shaft: f64,
    /// `ks / min(kbar_i rb_2i^2, kbar_i+1 rb_2i+1^2)`.
    pub coupling_ratio: f64,
}

impl ShaftCoupling {
    fn of(model: &Model, shaft: Shaft, kbar: &PerStage<f64>) -> Self {
        let (before, after) = shaft.stages();
        // the shaft's gears: the driven one of the stage before and the driver of the one after
        let (rb_in, rb_out) = (
            model.gears[before].driven.base_radius,
            model.gears[after].driver.base_radius,
        );
        let mesh_torsional = (kbar[before] * rb_in * rb_in).min(kbar[after] * rb_out * rb_out);
        let ks = model.shafts[shaft].stiffness;
        ShaftCoupling {
            shaft,
            k_shaft: ks,
            coupling_ratio: ks / mesh_torsional,
        }
    }

    /// The warning when the shaft nearly decouples its stages.
    fn warning(&self, shafts: usize) -> Option<GeometryWarning> {
        (self.coupling_ratio < DECOUPLED_RATIO).then(|| GeometryWarning {
            kind: WarningKind::SoftShaft,
            stage: None,
            gear: None,
            overshoot_mm: None,
            capped_contact_ratio: None,
            message: format!(
                "the {}shaft is very soft (ks = {:.3e} N m/rad, {:.3} of the mesh torsional \
                 stiffness): the stages are nearly decoupled and the phase has little effect",
                if shafts > 1 {
                    format!("{} ", ordinal(self.shaft.number()))
                } else {
                    String::new()
                },
                self.k_shaft,
                self.coupling_ratio
            ),
            hint: None,
        })
    }
}

/// "first", "second", "third".
fn ordinal(n: usize) -> &'static str {
    ["first", "second", "third"]
        .get(n - 1)
        .copied()
        .unwrap_or("next")
}

impl Theory {
    pub fn new(model: &Model) -> Self {
        let ph = model.phasing;
        let modes = model.linear_modes();
        let kbar = model.mean_stiffness();
        let teeth: Vec<u32> = model.teeth.gears().copied().collect();
        let phasing = PhasingTheory::new(&teeth);
        let count = teeth.len() / 2 - 1;
        let shafts: Vec<ShaftCoupling> = (0..count)
            .map(|i| ShaftCoupling::of(model, Shaft::at(i), &kbar))
            .collect();
        let mut warnings = model.warnings.clone();
        warnings.extend(shafts.iter().filter_map(|s| s.warning(count)));
        let first = phasing.shafts.first();
        let periods = &phasing.torus.system_period_mesh_cycles;
        Theory {
            name: model.params.name.clone(),
            teeth: model.teeth.clone(),
            contact_ratio: model.waves.map(|w| w.contact_ratio),
            contact_ratio_paper: model.contact_ratio_paper.clone(),
            contact_ratio_capped: model.contact_ratio_capped.clone(),
            gcd: first.map_or(1, |s| s.gcd),
            coprime: first.is_some_and(|s| s.coprime),
            phase_range: first.map_or(0.0, |s| s.phase_range),
            phase_range_shaft_deg: first.map_or(0.0, |s| s.phase_range_shaft_deg),
            system_period_mesh_cycles: periods[0],
            system_period_stage2_cycles: periods.get(1).copied().unwrap_or(0),
            mesh_ratio: first.map_or(0.0, |_| ph.mesh_ratio()),
            phasing,
            k_t: model.waves.map(|w| w.k_t),
            k_mean: kbar,
            stiffness_method: if model.params.kt.is_some() {
                "direct".into()
            } else {
                model.params.stiffness.to_string()
            },
            k_shaft: shafts.first().map(|s| s.k_shaft),
            shaft_coupling_ratio: shafts.first().map(|s| s.coupling_ratio),
            shafts,
            inertia: model.inertia.clone(),
            torque_in_nm: model.torque_in,
            torque_out_nm: model.params.torque_out_nm,
            omega_n: model.wn,
            natural_frequencies: modes.natural_frequencies,
            resonances: modes.resonances,
            warnings,
        }
    }
}

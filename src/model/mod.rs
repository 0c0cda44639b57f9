//! The dimensionless 3-DOF backlash model of a two-stage train (docs/model.md section 4).
//!
//! Coordinates `x1 = rb1 th1 - rb2 th2`, `x2 = th2 - th3`, `x3 = rb3 th3 - rb4 th4`;
//! `x'' = -G [F1, Ts, F2]^T + g` with `G` the inverse mass matrix in these coordinates.
//! Scaled by `tau = wn t`, `u1 = x1/b1`, `u2 = rb2 x2/b1`, `u3 = x3/b1`, this becomes
//! `u'' = p - K diag(kappa1, 1, kappa2) n(u) - C u'` with `kappa_j = k_j(t)/kbar_j` and
//! `n = [f(u1 - e1; 1), u2, f(u3 - e2; beta2)]`, `f` the backlash function.

mod checks;
pub mod dynamic_factor;
mod modes;

pub use checks::{MAX_STATIC_DEFLECTION, NATURAL_FREQUENCY_RANGE};
pub use modes::{LinearModes, Resonance};

use std::f64::consts::PI;

use crate::error::{Error, Hint, Result};
use crate::gear::{Gear, MeshGeometry, undercut_limit};
use crate::params::{ContactRatioMode, GearTrainParams};
use crate::phase::TwoStagePhasing;
use crate::stage::{Pair, PerShaft, PerStage, Shaft, Stage};
use crate::stiffness::{
    MeshCurve, PairSpec, RectangularWave, Staircase, StiffnessMethod, Tvms, default_bore_diameter,
};
use nalgebra::Matrix6;

/// Contact state of one mesh: where `d = u - e` sits relative to the half clearance `beta`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Contact {
    /// `d > beta`: drive-side contact, force `k (d - beta)`.
    Drive,
    /// `|d| <= beta`: teeth separated, no elastic force.
    Separated,
    /// `d < -beta`: back-side contact, force `k (d + beta)`.
    Back,
}

impl Contact {
    pub const ALL: [Contact; 3] = [Contact::Drive, Contact::Separated, Contact::Back];

    /// Region of `d` for half clearance `beta`.
    pub fn of(d: f64, beta: f64) -> Contact {
        if d > beta {
            Contact::Drive
        } else if d < -beta {
            Contact::Back
        } else {
            Contact::Separated
        }
    }

    /// The backlash function `f(d; beta)` restricted to this region (linear in `d`).
    pub fn force_arg(self, d: f64, beta: f64) -> f64 {
        match self {
            Contact::Drive => d - beta,
            Contact::Separated => 0.0,
            Contact::Back => d + beta,
        }
    }

    /// Index 0..3 for tables.
    pub fn index(self) -> usize {
        match self {
            Contact::Drive => 0,
            Contact::Separated => 1,
            Contact::Back => 2,
        }
    }
}

/// What a [`GeometryWarning`] is about; serialized as `"undercut"`, `"interference"` or
/// `"soft-shaft"`.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, strum::Display, strum::IntoStaticStr,
)]
#[serde(into = "&'static str")]
#[strum(serialize_all = "kebab-case")]
pub enum WarningKind {
    /// A gear has fewer teeth than a standard rack generates without undercut.
    Undercut,
    /// Contact starts before the interference point of a gear.
    Interference,
    /// The intermediate shaft is so soft that the stages are nearly decoupled.
    SoftShaft,
    /// A stiffness method used outside the range its coefficients were fitted on.
    StiffnessRange,
}

/// A warning about the gear set that does not stop the simulation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GeometryWarning {
    pub kind: WarningKind,
    /// The stage concerned (none for the shaft: the key is left out), serialized by its number.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stage: Option<Stage>,
    /// Gear number concerned (1-based, gear order; none for the shaft).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gear: Option<usize>,
    /// Interference overshoot along the line of action \[mm\] (interference only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overshoot_mm: Option<f64>,
    /// Contact ratio with contact capped at the interference point (interference only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capped_contact_ratio: Option<f64>,
    pub message: String,
    /// What avoids the warned-about condition, for the front end to say in its own words.
    #[serde(skip)]
    pub hint: Option<Hint>,
}

/// The torsion of an intermediate shaft.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Torsion {
    /// Torsional stiffness [N m/rad].
    pub stiffness: f64,
    /// Torsional damping [N m s/rad].
    pub damping: f64,
}

/// The model built from physical parameters: SI quantities and the dimensionless system.
#[derive(Debug, Clone)]
pub struct Model {
    pub params: GearTrainParams,
    /// Teeth of each stage's driver and driven gear.
    pub teeth: PerStage<Pair<u32>>,
    pub gears: PerStage<Pair<Gear>>,
    pub meshes: PerStage<MeshGeometry>,
    /// Contact ratios by the paper's formula and capped at interference, per stage.
    pub contact_ratio_paper: PerStage<f64>,
    pub contact_ratio_capped: PerStage<f64>,
    /// The stiffness waves actually used (contact ratio per `params.contact_ratio`).
    pub waves: PerStage<RectangularWave>,
    /// The stiffness levels of the dynamics per stage (the wave's two, or the curve's
    /// staircase), and the curve itself under `tvms = "curve"`.
    pub stairs: PerStage<Staircase>,
    pub curve: Option<PerStage<MeshCurve>>,
    /// Gear inertias [kg m^2].
    pub inertia: PerStage<Pair<f64>>,
    /// The intermediate shafts' torsion.
    pub shafts: PerShaft<Torsion>,
    /// Mesh damping per stage [N s/m].
    pub c_mesh: PerStage<f64>,
    /// Equivalent mass of each stage `m_e = 1/(rb_a^2/I_a + rb_b^2/I_b)` \[kg\].
    pub m_e: PerStage<f64>,
    /// Input torque [N m] from static balance `Tin = Tout prod(z_driver) / prod(z_driven)`.
    pub torque_in: f64,
    /// Reference frequency `wn = sqrt(kbar_1 / m_e1)` [rad/s].
    pub wn: f64,
    /// Inverse mass matrix `G` in `(x1, x2, x3)` coordinates.
    pub g: [[f64; 3]; 3],
    /// Dimensionless system: stiffness matrix `K` (columns for n1, u2, n3), damping `C`, force `p`.
    pub k: [[f64; 3]; 3],
    pub c: [[f64; 3]; 3],
    pub p: [f64; 3],
    /// Dimensionless half clearances `b_j / b1` (stage I's is 1).
    pub beta: PerStage<f64>,
    /// Dimensionless transmission-error amplitudes `e_aj / b1`.
    pub te: PerStage<f64>,
    pub phasing: TwoStagePhasing,
    pub warnings: Vec<GeometryWarning>,
}

impl Model {
    /// Build and check the model. Rejects invalid parameters, stages with contact ratio <= 1,
    /// and derived quantities that are not finite or not well conditioned (docs/limits.md).
    pub fn new(params: &GearTrainParams) -> Result<Self> {
        params.validate()?;
        let teeth = params.teeth.clone();
        let m = params.module_mm * 1e-3;
        let alpha0 = params.pressure_angle_deg.to_radians();
        let (ha, cc) = (params.addendum_coeff, params.clearance_coeff);
        let gears = teeth.map(|t| t.map(|z| Gear::new(z, m, alpha0, ha, cc)));
        for (i, gear) in gears.gears().enumerate() {
            if gear.root_radius <= 0.0 {
                return Err(Error::invalid(
                    &format!("teeth z{}", i + 1),
                    gear.teeth,
                    "too few teeth for the addendum and clearance: the root radius would be <= 0",
                ));
            }
        }
        let meshes = gears.map(|g| MeshGeometry::new(g.driver, g.driven, m, alpha0));
        let contact_ratio_paper = meshes.map(|mg| mg.contact_ratio());
        let contact_ratio_capped = meshes.map(|mg| mg.capped_contact_ratio());
        let eps = match params.contact_ratio {
            ContactRatioMode::Paper => contact_ratio_paper.clone(),
            ContactRatioMode::Capped => contact_ratio_capped.clone(),
        };
        for (stage, &e) in eps.enumerate() {
            if e.is_nan() || e <= 1.0 {
                return Err(Error::ContactRatio {
                    stage,
                    za: teeth[stage].driver,
                    zb: teeth[stage].driven,
                    eps: e,
                });
            }
        }
        let mut warnings = geometry_warnings(&teeth, &meshes, alpha0, ha);

        let b = params.face_width_mm * 1e-3;
        let specs = eps.map_stages(|stage, &e| pair_spec(params, &gears, stage, e));
        for (stage, spec) in specs.enumerate() {
            if params.bore_mm.is_some() {
                spec.check(stage.gears().driver)?;
            }
            if params.kt.is_none() {
                params.stiffness.check_domain(spec)?;
                warnings.extend(params.stiffness.warnings(spec).into_iter().map(|message| {
                    GeometryWarning {
                        kind: WarningKind::StiffnessRange,
                        stage: Some(stage),
                        gear: Some(stage.gears().driver),
                        overshoot_mm: None,
                        capped_contact_ratio: None,
                        message: format!("stage {}: {message}", stage.number()),
                        hint: None,
                    }
                }));
            }
        }
        let kt = match &params.kt {
            Some(kt) => kt.clone(),
            None => specs.map(|spec| params.stiffness.single_pair_stiffness(spec)),
        };
        let waves = eps.zip_with(&kt, |&e, &k| RectangularWave::new(e, k));
        let mesh_curve = |stage: Stage| match &params.kt {
            Some(kt) => MeshCurve::new(waves[stage], |_| kt[stage]),
            None => MeshCurve::new(waves[stage], |u| params.stiffness.pair_at(&specs[stage], u)),
        };
        // A constant pair stiffness (ISO 6336, or k_t given) has the wave itself; a geometric
        // method's wave takes its two levels from the curve, the means of its double- and
        // single-contact zones (a two-level staircase), so the wave keeps the curve's mean.
        let constant_pair = params.kt.is_some() || params.stiffness == StiffnessMethod::Iso6336;
        let (stairs, curve) = match params.tvms {
            Tvms::Rect if constant_pair => (waves.map(Staircase::rect), None),
            Tvms::Rect => (
                waves.map_stages(|s, _| Staircase::of_curve(&mesh_curve(s), 2)),
                None,
            ),
            Tvms::Curve => {
                let curve = waves.map_stages(|s, _| mesh_curve(s));
                let stairs = curve.map(|c| Staircase::of_curve(c, params.tvms_levels));
                (stairs, Some(curve))
            }
        };
        let kbar = waves.map(|w| w.mean());
        let inertia = match &params.inertia {
            Some(i) => i.clone(),
            None => gears.map(|g| g.map(|g| g.disc_inertia(params.density, b))),
        };
        let m_e = gears.zip_with(&inertia, |g, i| {
            1.0 / (g.driver.base_radius.powi(2) / i.driver
                + g.driven.base_radius.powi(2) / i.driven)
        });
        let c_mesh = kbar.zip_with(&m_e, |&k, &me| 2.0 * params.zeta_m * (k * me).sqrt());
        let ks = params.shaft_stiffness.unwrap_or_else(|| {
            let g_mod = params.youngs_modulus_pa / (2.0 * (1.0 + params.poisson));
            let d = params.shaft_diameter_mm * 1e-3;
            g_mod * PI * d.powi(4) / (32.0 * params.shaft_length_mm * 1e-3)
        });
        let shafts = inertia.shaft_gears().map(|&(i_in, i_out)| Torsion {
            stiffness: ks,
            damping: 2.0 * params.zeta_s * (ks * i_in * i_out / (i_in + i_out)).sqrt(),
        });
        let torque_out = params.torque_out_nm;
        // the train's ratio as whole numbers (exact), then one division
        let product = |f: fn(&Pair<u32>) -> u32| teeth.iter().map(|t| f(t) as u64).product::<u64>();
        let torque_in = torque_out * product(|t| t.driver) as f64 / product(|t| t.driven) as f64;

        // two stages: x = (x1, x2, x3), gears 1..4 (issue 26 generalises G to n stages)
        let rb: [f64; 4] = gear_order(&gears.map(|g| g.map(|g| g.base_radius)));
        let inertia4: [f64; 4] = gear_order(&inertia);
        let g = [
            [
                rb[0].powi(2) / inertia4[0] + rb[1].powi(2) / inertia4[1],
                -rb[1] / inertia4[1],
                0.0,
            ],
            [
                -rb[1] / inertia4[1],
                1.0 / inertia4[1] + 1.0 / inertia4[2],
                -rb[2] / inertia4[2],
            ],
            [
                0.0,
                -rb[2] / inertia4[2],
                rb[2].powi(2) / inertia4[2] + rb[3].powi(2) / inertia4[3],
            ],
        ];
        let wn = (kbar[Stage::I] / m_e[Stage::I]).sqrt();
        let b1 = params.backlash_mm[Stage::I] * 1e-3;
        let torsion = shafts[Shaft::FIRST];
        // u = S^-1 x with S = b1 diag(1, 1/rb2, 1); generalised forces [F1, Ts, F2] = b1 (Kx n + Cx u')
        // with Kx = diag(kbar1, ks/rb2, kbar2) and Cx = wn diag(c1, cs/rb2, c2); R = b1 S^-1.
        let r = [1.0, rb[1], 1.0];
        let kx = [kbar[0], torsion.stiffness / rb[1], kbar[1]];
        let cx = [c_mesh[0], torsion.damping / rb[1], c_mesh[1]];
        let mut k = [[0.0; 3]; 3];
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                k[i][j] = r[i] * g[i][j] * kx[j] / (wn * wn);
                c[i][j] = r[i] * g[i][j] * cx[j] / wn;
            }
        }
        let p = [
            rb[0] * torque_in / (inertia4[0] * b1 * wn * wn),
            0.0,
            rb[3] * torque_out / (inertia4[3] * b1 * wn * wn),
        ];
        let te = params.te_amplitude_mm.map(|e| e * 1e-3 / b1);
        let beta = params
            .backlash_mm
            .map_stages(|s, b| if s == Stage::I { 1.0 } else { b * 1e-3 / b1 });

        let model = Model {
            params: params.clone(),
            phasing: TwoStagePhasing::new(gear_order(&teeth)),
            teeth,
            gears,
            meshes,
            contact_ratio_paper,
            contact_ratio_capped,
            waves,
            stairs,
            curve,
            inertia,
            shafts,
            c_mesh,
            m_e,
            torque_in,
            wn,
            g,
            k,
            c,
            p,
            beta,
            te,
            warnings,
        };
        checks::check_derived(&model)?;
        Ok(model)
    }

    /// Number of stages.
    pub fn stages(&self) -> usize {
        self.teeth.len()
    }

    /// A stage's pair as the stiffness methods see it, with the contact ratio used.
    pub fn pair_spec(&self, stage: Stage) -> PairSpec {
        pair_spec(
            &self.params,
            &self.gears,
            stage,
            self.waves[stage].contact_ratio,
        )
    }

    /// Mean mesh stiffness `kbar_j = eps_j k_t` [N/m] per stage.
    pub fn mean_stiffness(&self) -> PerStage<f64> {
        self.waves.map(|w| w.mean())
    }

    /// The mesh frequency of each stage relative to stage I's, `f_mj / f_m1` (1, `z3/z2`, ...).
    pub fn mesh_frequency_ratios(&self) -> PerStage<f64> {
        self.teeth.map_stages(|s, _| {
            if s == Stage::I {
                1.0
            } else {
                self.mesh_ratio()
            }
        })
    }

    /// The static torque each stage's driver carries [N m]: the input torque, reduced by the
    /// ratios of the stages before it (`T_in z2/z1` for stage II).
    pub fn driver_torque(&self, stage: Stage) -> f64 {
        self.teeth
            .iter()
            .take(stage.index())
            .fold(self.torque_in, |t, z| t * z.driven as f64 / z.driver as f64)
    }

    /// The stiffness factors `D = diag(kappa_1 on_1, 1, kappa_2 on_2)` of the columns of `K`
    /// (mesh I, shaft, mesh II) at stiffness `levels` (of [`Model::stairs`]; for the wave the
    /// pairs above the minimum) and `contact`: `kappa_j` the level relative to the mean,
    /// `on_j = 0` while stage j is separated.
    pub fn stiffness_factors(&self, levels: [usize; 2], contact: [Contact; 2]) -> [f64; 3] {
        let kappa = [0, 1].map(|j| self.stairs[j].kappa[levels[j]]);
        let on = |c: Contact| if c == Contact::Separated { 0.0 } else { 1.0 };
        [kappa[0] * on(contact[0]), 1.0, kappa[1] * on(contact[1])]
    }

    /// The linear part of the dimensionless system in one state, `y' = [[0, I], [-K D, -C]] y`
    /// for `y = [u, u']` (D from [`Model::stiffness_factors`]; the constant forcing is apart).
    pub fn dynamic_matrix(&self, levels: [usize; 2], contact: [Contact; 2]) -> Matrix6<f64> {
        let d = self.stiffness_factors(levels, contact);
        let mut m = Matrix6::zeros();
        for i in 0..3 {
            m[(i, 3 + i)] = 1.0;
            for j in 0..3 {
                m[(3 + i, j)] = -self.k[i][j] * d[j];
                m[(3 + i, 3 + j)] = -self.c[i][j];
            }
        }
        m
    }

    /// The largest eigenvalue modulus `|lambda|` (per unit tau) of [`Model::dynamic_matrix`] over
    /// every stiffness level and contact state (back-side contact has the drive side's matrix):
    /// the fastest rate an explicit integrator's step must resolve. 16 eigenvalue problems of
    /// size 6 (nalgebra's Schur form) for the wave, `4 levels^2` for a staircase.
    pub fn fastest_rate(&self) -> f64 {
        let mut rate: f64 = 0.0;
        let (n0, n1) = (self.stairs[0].count(), self.stairs[1].count());
        for levels in (0..n1).flat_map(|l1| (0..n0).map(move |l0| [l0, l1])) {
            for c0 in [Contact::Drive, Contact::Separated] {
                for c1 in [Contact::Drive, Contact::Separated] {
                    let a = self.dynamic_matrix(levels, [c0, c1]);
                    for l in a.complex_eigenvalues().iter() {
                        rate = rate.max(l.norm());
                    }
                }
            }
        }
        rate
    }

    /// `f_m2 / f_m1 = z3 / z2`.
    pub fn mesh_ratio(&self) -> f64 {
        self.phasing.mesh_ratio()
    }

    /// Dimensionless static transmission errors `e_j / b1` at mesh states `s`.
    #[inline]
    pub fn transmission_error(&self, s: [f64; 2]) -> [f64; 2] {
        [
            self.te[0] * (2.0 * PI * s[0]).sin(),
            self.te[1] * (2.0 * PI * s[1]).sin(),
        ]
    }

    /// Acceleration `u''` for displacements `u`, velocities `v`, relative stiffnesses `kappa`,
    /// contact regions (frozen over a step) and transmission errors `e`.
    #[inline]
    pub fn acceleration(
        &self,
        u: [f64; 3],
        v: [f64; 3],
        kappa: [f64; 2],
        contact: [Contact; 2],
        e: [f64; 2],
    ) -> [f64; 3] {
        let n = [
            kappa[0] * contact[0].force_arg(u[0] - e[0], self.beta[0]),
            u[1],
            kappa[1] * contact[1].force_arg(u[2] - e[1], self.beta[1]),
        ];
        std::array::from_fn(|i| {
            self.p[i]
                - (self.k[i][0] * n[0] + self.k[i][1] * n[1] + self.k[i][2] * n[2])
                - (self.c[i][0] * v[0] + self.c[i][1] * v[1] + self.c[i][2] * v[2])
        })
    }

    /// Static equilibrium with the mean stiffnesses, drive-side contact, zero velocity:
    /// solves `K [u1 - 1, u2, u3 - beta2] = p`. State order `[u1, u2, u3, u1', u2', u3']`.
    pub fn static_state(&self) -> [f64; 6] {
        let km = nalgebra::Matrix3::from_fn(|i, j| self.k[i][j]);
        let w = km
            .lu()
            .solve(&nalgebra::Vector3::new(self.p[0], self.p[1], self.p[2]))
            .expect("K is invertible: Model::new refuses natural frequencies below 1e-3");
        [
            w[0] + self.beta[0],
            w[1],
            w[2] + self.beta[1],
            0.0,
            0.0,
            0.0,
        ]
    }

    /// Dimensionless mesh frequency `Omega = 2 pi f_m1 / wn` of an input speed \[rpm\].
    pub fn omega_of_input_rpm(&self, rpm: f64) -> f64 {
        2.0 * PI * rpm / 60.0 * self.teeth[Stage::I].driver as f64 / self.wn
    }

    /// Linearised modes and resonance predictions.
    pub fn linear_modes(&self) -> LinearModes {
        LinearModes::new(self)
    }
}

/// The stiffness methods' description of `stage`'s pair.
fn pair_spec(
    params: &GearTrainParams,
    gears: &PerStage<Pair<Gear>>,
    stage: Stage,
    eps: f64,
) -> PairSpec {
    let pair = gears[stage];
    let bore = |gear: Gear, number: usize| match &params.bore_mm {
        Some(d) => *gear_order(d).get(number - 1).expect("one bore per gear") * 1e-3,
        None => default_bore_diameter(gear.root_radius),
    };
    let numbers = stage.gears();
    let teeth = [pair.driver.teeth, pair.driven.teeth];
    let bores = [
        bore(pair.driver, numbers.driver),
        bore(pair.driven, numbers.driven),
    ];
    pair_of(params, teeth, bores, eps)
}

/// The gears' values of a two-stage train in gear order, `[1, 2, 3, 4]` (the model is written
/// for two stages; [`GearTrainParams::validate`] refuses other counts).
fn gear_order<T: Copy + Default>(pairs: &PerStage<Pair<T>>) -> [T; 4] {
    let mut out = [T::default(); 4];
    for (slot, v) in out.iter_mut().zip(pairs.gears()) {
        *slot = *v;
    }
    out
}

/// A pair of `teeth` with the tooth form, width and material of `params` (in SI units), the hub
/// bores `bore_diameter` [m] and the contact ratio `contact_ratio`.
pub fn pair_of(
    params: &GearTrainParams,
    teeth: [u32; 2],
    bore_diameter: [f64; 2],
    contact_ratio: f64,
) -> PairSpec {
    PairSpec {
        teeth,
        module: params.module_mm * 1e-3,
        alpha0: params.pressure_angle_deg.to_radians(),
        addendum_coeff: params.addendum_coeff,
        clearance_coeff: params.clearance_coeff,
        face_width: params.face_width_mm * 1e-3,
        youngs_modulus: params.youngs_modulus_pa,
        poisson: params.poisson,
        bore_diameter,
        contact_ratio,
    }
}

fn geometry_warnings(
    teeth: &PerStage<Pair<u32>>,
    meshes: &PerStage<MeshGeometry>,
    alpha0: f64,
    ha: f64,
) -> Vec<GeometryWarning> {
    let mut warnings = Vec::new();
    let zmin = undercut_limit(alpha0, ha);
    for (stage, pair) in teeth.enumerate() {
        for (gear, z) in [
            (stage.gears().driver, pair.driver),
            (stage.gears().driven, pair.driven),
        ] {
            if z < zmin {
                warnings.push(GeometryWarning {
                    kind: WarningKind::Undercut,
                    stage: Some(stage),
                    gear: Some(gear),
                    overshoot_mm: None,
                    capped_contact_ratio: None,
                    message: format!(
                        "gear {gear} has {z} teeth < {zmin}: undercut when generated by a standard rack (no profile shift)"
                    ),
                    hint: None,
                });
            }
        }
    }
    for (stage, mesh) in meshes.enumerate() {
        let gears = stage.gears().to_array();
        for (gear, over) in gears.into_iter().zip(mesh.interference_overshoot()) {
            if over > 0.0 {
                let capped = mesh.capped_contact_ratio();
                let (consequence, hint) = if capped > 1.0 {
                    ("", Some(Hint::ContactRatio(ContactRatioMode::Capped)))
                } else {
                    (
                        ": without the non-involute flank the pair cannot mesh continuously",
                        None,
                    )
                };
                warnings.push(GeometryWarning {
                    kind: WarningKind::Interference,
                    stage: Some(stage),
                    gear: Some(gear),
                    overshoot_mm: Some(over * 1e3),
                    capped_contact_ratio: Some(capped),
                    message: format!(
                        "stage {}: contact starts {:.3} mm before the interference point of gear {gear} \
                         (its mate's tip cuts the non-involute flank); contact ratio capped there = {capped:.4}{consequence}",
                        stage.number(),
                        over * 1e3,
                    ),
                    hint,
                });
            }
        }
    }
    warnings
}

//! The dimensionless 3-DOF backlash model (docs/model.md section 4).
//!
//! Coordinates `x1 = rb1 th1 - rb2 th2`, `x2 = th2 - th3`, `x3 = rb3 th3 - rb4 th4`;
//! `x'' = -G [F1, Ts, F2]^T + g` with `G` the inverse mass matrix in these coordinates.
//! Scaled by `tau = wn t`, `u1 = x1/b1`, `u2 = rb2 x2/b1`, `u3 = x3/b1`, this becomes
//! `u'' = p - K diag(kappa1, 1, kappa2) n(u) - C u'` with `kappa_j = k_j(t)/kbar_j` and
//! `n = [f(u1 - e1; 1), u2, f(u3 - e2; beta2)]`, `f` the backlash function.

mod checks;
mod modes;

pub use checks::{MAX_STATIC_DEFLECTION, NATURAL_FREQUENCY_RANGE};
pub use modes::{LinearModes, Resonance};

use std::f64::consts::PI;

use crate::error::{Error, Result};
use crate::gear::{Gear, MeshGeometry, undercut_limit};
use crate::params::{ContactRatioMode, GearTrainParams};
use crate::phase::TwoStagePhasing;
use crate::solve::exact::SystemsCache;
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
    pub stage: usize,
    /// Gear index 1..4 concerned.
    pub gear: usize,
    /// Interference overshoot along the line of action \[mm\] (interference only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overshoot_mm: Option<f64>,
    /// Contact ratio with contact capped at the interference point (interference only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capped_contact_ratio: Option<f64>,
    pub message: String,
}

/// The model built from physical parameters: SI quantities and the dimensionless system.
#[derive(Debug, Clone)]
pub struct Model {
    pub params: GearTrainParams,
    pub teeth: [u32; 4],
    pub gears: [Gear; 4],
    pub meshes: [MeshGeometry; 2],
    /// Contact ratios by the paper's formula and capped at interference, per stage.
    pub contact_ratio_paper: [f64; 2],
    pub contact_ratio_capped: [f64; 2],
    /// The stiffness waves actually used (contact ratio per `params.contact_ratio`).
    pub waves: [RectangularWave; 2],
    /// The stiffness levels of the dynamics per stage (the wave's two, or the curve's
    /// staircase), and the curve itself under `tvms = "curve"`.
    pub stairs: [Staircase; 2],
    pub curve: Option<[MeshCurve; 2]>,
    /// Gear inertias [kg m^2].
    pub inertia: [f64; 4],
    /// Shaft torsional stiffness [N m/rad] and damping [N m s/rad].
    pub ks: f64,
    pub cs: f64,
    /// Mesh damping per stage [N s/m].
    pub c_mesh: [f64; 2],
    /// Equivalent mass of each stage `m_e = 1/(rb_a^2/I_a + rb_b^2/I_b)` \[kg\].
    pub m_e: [f64; 2],
    /// Input torque [N m] from static balance `Tin = Tout z1 z3 / (z2 z4)`.
    pub torque_in: f64,
    /// Reference frequency `wn = sqrt(kbar_1 / m_e1)` [rad/s].
    pub wn: f64,
    /// Inverse mass matrix `G` in `(x1, x2, x3)` coordinates.
    pub g: [[f64; 3]; 3],
    /// Dimensionless system: stiffness matrix `K` (columns for n1, u2, n3), damping `C`, force `p`.
    pub k: [[f64; 3]; 3],
    pub c: [[f64; 3]; 3],
    pub p: [f64; 3],
    /// Dimensionless half clearances `[1, b2/b1]`.
    pub beta: [f64; 2],
    /// Dimensionless transmission-error amplitudes `e_aj / b1`.
    pub te: [f64; 2],
    pub phasing: TwoStagePhasing,
    pub warnings: Vec<GeometryWarning>,
    /// The exact engine's systems, built on first use and shared by its engines of every Omega.
    pub(crate) systems: SystemsCache,
}

impl Model {
    /// Build and check the model. Rejects invalid parameters, stages with contact ratio <= 1,
    /// and derived quantities that are not finite or not well conditioned (docs/limits.md).
    pub fn new(params: &GearTrainParams) -> Result<Self> {
        params.validate()?;
        let teeth = params.teeth4();
        let m = params.module_mm * 1e-3;
        let alpha0 = params.pressure_angle_deg.to_radians();
        let (ha, cc) = (params.addendum_coeff, params.clearance_coeff);
        let gears = teeth.map(|z| Gear::new(z, m, alpha0, ha, cc));
        for (i, gear) in gears.iter().enumerate() {
            if gear.root_radius <= 0.0 {
                return Err(Error::invalid(
                    &format!("teeth z{}", i + 1),
                    gear.teeth,
                    "too few teeth for the addendum and clearance: the root radius would be <= 0",
                ));
            }
        }
        let meshes = [
            MeshGeometry::new(gears[0], gears[1], m, alpha0),
            MeshGeometry::new(gears[2], gears[3], m, alpha0),
        ];
        let contact_ratio_paper = meshes.map(|mg| mg.contact_ratio());
        let contact_ratio_capped = meshes.map(|mg| mg.capped_contact_ratio());
        let eps = match params.contact_ratio {
            ContactRatioMode::Paper => contact_ratio_paper,
            ContactRatioMode::Capped => contact_ratio_capped,
        };
        for j in 0..2 {
            if eps[j].is_nan() || eps[j] <= 1.0 {
                return Err(Error::ContactRatio {
                    stage: j + 1,
                    za: teeth[2 * j],
                    zb: teeth[2 * j + 1],
                    eps: eps[j],
                });
            }
        }
        let warnings = geometry_warnings(&teeth, &meshes, alpha0, ha);

        let b = params.face_width_mm * 1e-3;
        let mut warnings = warnings;
        let specs = [0, 1].map(|j| pair_spec(params, &gears, j, eps[j]));
        for (j, spec) in specs.iter().enumerate() {
            if params.bore_mm.is_some() {
                spec.check(2 * j + 1)?;
            }
            if params.kt.is_none() {
                warnings.extend(params.stiffness.warnings(spec).into_iter().map(|message| {
                    GeometryWarning {
                        kind: WarningKind::StiffnessRange,
                        stage: j + 1,
                        gear: 2 * j + 1,
                        overshoot_mm: None,
                        capped_contact_ratio: None,
                        message: format!("stage {}: {message}", j + 1),
                    }
                }));
            }
        }
        let kt = match params.kt {
            Some(kt) => kt,
            None => specs.map(|spec| params.stiffness.single_pair_stiffness(&spec)),
        };
        let waves = [
            RectangularWave::new(eps[0], kt[0]),
            RectangularWave::new(eps[1], kt[1]),
        ];
        let mesh_curve = |j: usize| match params.kt {
            Some(kt) => MeshCurve::new(waves[j], |_| kt[j]),
            None => MeshCurve::new(waves[j], |u| params.stiffness.pair_at(&specs[j], u)),
        };
        // A constant pair stiffness (ISO 6336, or k_t given) has the wave itself; a geometric
        // method's wave takes its two levels from the curve, the means of its double- and
        // single-contact zones (a two-level staircase), so the wave keeps the curve's mean.
        let constant_pair = params.kt.is_some() || params.stiffness == StiffnessMethod::Iso6336;
        let (stairs, curve) = match params.tvms {
            Tvms::Rect if constant_pair => (waves.map(|w| Staircase::rect(&w)), None),
            Tvms::Rect => ([0, 1].map(|j| Staircase::of_curve(&mesh_curve(j), 2)), None),
            Tvms::Curve => {
                let curve = [0, 1].map(mesh_curve);
                let stairs = [0, 1].map(|j| Staircase::of_curve(&curve[j], params.tvms_levels));
                (stairs, Some(curve))
            }
        };
        let kbar = waves.map(|w| w.mean());
        let inertia = params
            .inertia
            .unwrap_or_else(|| gears.map(|g| g.disc_inertia(params.density, b)));
        let rb = gears.map(|g| g.base_radius);

        let ks = params.shaft_stiffness.unwrap_or_else(|| {
            let g_mod = params.youngs_modulus_pa / (2.0 * (1.0 + params.poisson));
            let d = params.shaft_diameter_mm * 1e-3;
            g_mod * PI * d.powi(4) / (32.0 * params.shaft_length_mm * 1e-3)
        });
        let m_e = [
            1.0 / (rb[0].powi(2) / inertia[0] + rb[1].powi(2) / inertia[1]),
            1.0 / (rb[2].powi(2) / inertia[2] + rb[3].powi(2) / inertia[3]),
        ];
        let c_mesh = [0, 1].map(|j| 2.0 * params.zeta_m * (kbar[j] * m_e[j]).sqrt());
        let cs =
            2.0 * params.zeta_s * (ks * inertia[1] * inertia[2] / (inertia[1] + inertia[2])).sqrt();
        let torque_out = params.torque_out_nm;
        let torque_in = torque_out * (teeth[0] * teeth[2]) as f64 / (teeth[1] * teeth[3]) as f64;

        let g = [
            [
                rb[0].powi(2) / inertia[0] + rb[1].powi(2) / inertia[1],
                -rb[1] / inertia[1],
                0.0,
            ],
            [
                -rb[1] / inertia[1],
                1.0 / inertia[1] + 1.0 / inertia[2],
                -rb[2] / inertia[2],
            ],
            [
                0.0,
                -rb[2] / inertia[2],
                rb[2].powi(2) / inertia[2] + rb[3].powi(2) / inertia[3],
            ],
        ];
        let wn = (kbar[0] / m_e[0]).sqrt();
        let b1 = params.backlash_mm[0] * 1e-3;
        let b2 = params.backlash_mm[1] * 1e-3;
        // u = S^-1 x with S = b1 diag(1, 1/rb2, 1); generalised forces [F1, Ts, F2] = b1 (Kx n + Cx u')
        // with Kx = diag(kbar1, ks/rb2, kbar2) and Cx = wn diag(c1, cs/rb2, c2); R = b1 S^-1.
        let r = [1.0, rb[1], 1.0];
        let kx = [kbar[0], ks / rb[1], kbar[1]];
        let cx = [c_mesh[0], cs / rb[1], c_mesh[1]];
        let mut k = [[0.0; 3]; 3];
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                k[i][j] = r[i] * g[i][j] * kx[j] / (wn * wn);
                c[i][j] = r[i] * g[i][j] * cx[j] / wn;
            }
        }
        let p = [
            rb[0] * torque_in / (inertia[0] * b1 * wn * wn),
            0.0,
            rb[3] * torque_out / (inertia[3] * b1 * wn * wn),
        ];
        let te = [
            params.te_amplitude_mm[0] * 1e-3 / b1,
            params.te_amplitude_mm[1] * 1e-3 / b1,
        ];

        let model = Model {
            params: params.clone(),
            teeth,
            gears,
            meshes,
            contact_ratio_paper,
            contact_ratio_capped,
            waves,
            stairs,
            curve,
            inertia,
            ks,
            cs,
            c_mesh,
            m_e,
            torque_in,
            wn,
            g,
            k,
            c,
            p,
            beta: [1.0, b2 / b1],
            te,
            phasing: TwoStagePhasing::new(teeth),
            warnings,
            systems: SystemsCache::default(),
        };
        checks::check_derived(&model)?;
        Ok(model)
    }

    /// Stage `j`'s pair (0 or 1) as the stiffness methods see it, with the contact ratio used.
    pub fn pair_spec(&self, j: usize) -> PairSpec {
        pair_spec(&self.params, &self.gears, j, self.waves[j].contact_ratio)
    }

    /// Mean mesh stiffness `kbar_j = eps_j k_t` [N/m] per stage.
    pub fn mean_stiffness(&self) -> [f64; 2] {
        self.waves.map(|w| w.mean())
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
        2.0 * PI * rpm / 60.0 * self.teeth[0] as f64 / self.wn
    }

    /// Linearised modes and resonance predictions.
    pub fn linear_modes(&self) -> LinearModes {
        LinearModes::new(self)
    }
}

/// The stiffness methods' description of stage `j` (gears `2j+1`, `2j+2`).
fn pair_spec(params: &GearTrainParams, gears: &[Gear; 4], j: usize, eps: f64) -> PairSpec {
    let bore = |i: usize| match params.bore_mm {
        Some(d) => d[i] * 1e-3,
        None => default_bore_diameter(gears[i].root_radius),
    };
    let teeth = [gears[2 * j].teeth, gears[2 * j + 1].teeth];
    pair_of(params, teeth, [bore(2 * j), bore(2 * j + 1)], eps)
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
    teeth: &[u32; 4],
    meshes: &[MeshGeometry; 2],
    alpha0: f64,
    ha: f64,
) -> Vec<GeometryWarning> {
    let mut warnings = Vec::new();
    let zmin = undercut_limit(alpha0, ha);
    for (i, &z) in teeth.iter().enumerate() {
        if z < zmin {
            warnings.push(GeometryWarning {
                kind: WarningKind::Undercut,
                stage: i / 2 + 1,
                gear: i + 1,
                overshoot_mm: None,
                capped_contact_ratio: None,
                message: format!(
                    "gear {} has {z} teeth < {zmin}: undercut when generated by a standard rack (no profile shift)",
                    i + 1
                ),
            });
        }
    }
    for (j, mesh) in meshes.iter().enumerate() {
        for (side, over) in mesh.interference_overshoot().iter().enumerate() {
            if *over > 0.0 {
                let gear = 2 * j + side + 1;
                let capped = mesh.capped_contact_ratio();
                warnings.push(GeometryWarning {
                    kind: WarningKind::Interference,
                    stage: j + 1,
                    gear,
                    overshoot_mm: Some(over * 1e3),
                    capped_contact_ratio: Some(capped),
                    message: format!(
                        "stage {}: contact starts {:.3} mm before the interference point of gear {gear} \
                         (its mate's tip cuts the non-involute flank); contact ratio capped there = {capped:.4}{}",
                        j + 1,
                        over * 1e3,
                        if capped > 1.0 {
                            " (use --contact-ratio capped to simulate with it)"
                        } else {
                            ": without the non-involute flank the pair cannot mesh continuously"
                        }
                    ),
                });
            }
        }
    }
    warnings
}

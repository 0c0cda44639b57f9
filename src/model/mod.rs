//! The dimensionless 3-DOF backlash model of a two-stage train (docs/model.md section 4).
//!
//! Coordinates `x1 = rb1 th1 - rb2 th2`, `x2 = th2 - th3`, `x3 = rb3 th3 - rb4 th4`;
//! `x'' = -G [F1, Ts, F2]^T + g` with `G` the inverse mass matrix in these coordinates.
//! Scaled by `tau = wn t`, `u1 = x1/b1`, `u2 = rb2 x2/b1`, `u3 = x3/b1`, this becomes
//! `u'' = p - K diag(kappa1, 1, kappa2) n(u) - C u'` with `kappa_j = k_j(t)/kbar_j` and
//! `n = [f(u1 - e1; 1), u2, f(u3 - e2; beta2)]`, `f` the backlash function.

mod checks;
pub mod dynamic_factor;
mod matrix;
mod modes;
mod state;

pub use checks::{MAX_STATIC_DEFLECTION, NATURAL_FREQUENCY_RANGE};
use matrix::with_dof;
pub use matrix::{DofMatrix, DofVector, MAX_DOF};
pub use modes::{LinearModes, Resonance};
pub(crate) use state::with_stages;
pub use state::{MAX_STATE, Staged, StateVector};

use std::f64::consts::PI;

use crate::error::{Error, Hint, Result};
use crate::gear::{Gear, MeshGeometry, undercut_limit};
use crate::params::{ContactLaw, ContactRatioMode, GearTrainParams};
use crate::phase::{MultiStagePhasing, TwoStagePhasing};
use crate::stage::{Pair, PerShaft, PerStage, Stage};
use crate::stiffness::{
    MeshCurve, PairSpec, RectangularWave, Staircase, StiffnessMethod, Tvms, default_bore_diameter,
};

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

/// Each intermediate shaft's torsion from its own values: the stiffness given, or a solid round
/// shaft's `k_s = G pi d^4 / (32 L)` with `G = E / (2 (1 + nu))`; damping `c_s = 2 zeta_s
/// sqrt(k_s I_in I_out / (I_in + I_out))` from the two gears it carries.
fn shaft_torsions(params: &GearTrainParams, inertia: &PerStage<Pair<f64>>) -> PerShaft<Torsion> {
    let gears = inertia.shaft_gears();
    PerShaft::from_fn(params.stages(), |shaft| {
        let i = shaft.index();
        let ks = match &params.shaft_stiffness {
            Some(ks) => ks.at(i),
            None => {
                let g_mod = params.youngs_modulus_pa / (2.0 * (1.0 + params.poisson));
                let d = params.shaft_diameter_mm.at(i) * 1e-3;
                g_mod * PI * d.powi(4) / (32.0 * params.shaft_length_mm.at(i) * 1e-3)
            }
        };
        let (&i_in, &i_out) = gears[shaft];
        Torsion {
            stiffness: ks,
            damping: 2.0 * params.zeta_s.at(i) * (ks * i_in * i_out / (i_in + i_out)).sqrt(),
        }
    })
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
    /// Inverse mass matrix `G` in `(x_m1, x_s1, x_m2, ..., x_mn)` coordinates.
    pub g: DofMatrix,
    /// Dimensionless system: stiffness matrix `K` (columns for `n_1, u_2, n_3, ...`), damping
    /// `C`, force `p`.
    pub k: DofMatrix,
    pub c: DofMatrix,
    pub p: DofVector,
    /// Dimensionless half clearances `b_j / b1` (stage I's is 1).
    pub beta: PerStage<f64>,
    /// Dimensionless transmission-error amplitudes `e_aj / b1`.
    pub te: PerStage<f64>,
    /// The first shaft's phasing (gears 2 and 3); a single pair has none and gets the
    /// trivial one (phase range and system period 1).
    pub phasing: TwoStagePhasing,
    /// The phase torus of all the shafts: system period, fundamental domain, canonical phases.
    pub torus: MultiStagePhasing,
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
        let c_mesh = kbar
            .zip_with(&m_e, |&k, &me| (k * me).sqrt())
            .map_stages(|s, &root| 2.0 * params.zeta_m.at(s.index()) * root);
        let shafts = shaft_torsions(params, &inertia);
        let torque_out = params.torque_out_nm;
        // the train's ratio as whole numbers (exact), then one division
        let product = |f: fn(&Pair<u32>) -> u32| teeth.iter().map(|t| f(t) as u64).product::<u64>();
        let torque_in = torque_out * product(|t| t.driver) as f64 / product(|t| t.driven) as f64;

        // x = (x_m1, x_s1, x_m2, ..., x_mn); gear values in gear order 1..2n
        let rb: Vec<f64> = gears.gears().map(|g| g.base_radius).collect();
        let inertia_g: Vec<f64> = inertia.gears().copied().collect();
        let g = inverse_mass(&rb, &inertia_g);
        let wn = (kbar[Stage::I] / m_e[Stage::I]).sqrt();
        let b1 = params.backlash_mm[Stage::I] * 1e-3;
        let (k, c, p) = dimensionless_system(
            &g,
            &rb,
            &inertia_g,
            &kbar,
            &c_mesh,
            &shafts,
            b1,
            wn,
            [torque_in, torque_out],
        );
        let te = params.te_amplitude_mm.map(|e| e * 1e-3 / b1);
        let beta = params
            .backlash_mm
            .map_stages(|s, b| if s == Stage::I { 1.0 } else { b * 1e-3 / b1 });

        let model = Model {
            params: params.clone(),
            phasing: first_shaft_phasing(&teeth),
            torus: MultiStagePhasing::new(&teeth.gears().copied().collect::<Vec<_>>()),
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

    /// The mesh frequency of each stage relative to stage I's, `r_j = f_mj / f_m1 =
    /// prod_{k<j} z_{2k+1} / z_{2k}` (1, `z3/z2`, `z3 z5/(z2 z4)`, ...), from whole numbers.
    pub fn mesh_frequency_ratios(&self) -> PerStage<f64> {
        let mut num: u64 = 1;
        let mut den: u64 = 1;
        self.teeth.map_stages(|s, t| {
            if s == Stage::I {
                return 1.0;
            }
            num *= t.driver as u64;
            den *= self.teeth[s.index() - 1].driven as u64;
            num as f64 / den as f64
        })
    }

    /// Number of coordinates, `2n - 1`.
    pub fn dof(&self) -> usize {
        2 * self.stages() - 1
    }

    /// The system period in stage-I mesh cycles: the group order of the phase torus (`z2/g`
    /// for two stages, 1 for a single pair).
    pub fn system_period_cycles(&self) -> u64 {
        self.torus.group_order()
    }

    /// The static torque each stage's driver carries [N m]: the input torque, reduced by the
    /// ratios of the stages before it (`T_in z2/z1` for stage II).
    pub fn driver_torque(&self, stage: Stage) -> f64 {
        self.teeth
            .iter()
            .take(stage.index())
            .fold(self.torque_in, |t, z| t * z.driven as f64 / z.driver as f64)
    }

    /// The stiffness factors `D = diag(kappa_1 on_1, 1, kappa_2 on_2, ..., kappa_n on_n)` of the
    /// columns of `K` (meshes and shafts in coordinate order) at stiffness `levels` (of
    /// [`Model::stairs`]; for the wave the pairs above the minimum) and `contact`, one each per
    /// stage: `kappa_j` the level relative to the mean, `on_j = 0` while stage j is separated.
    pub fn stiffness_factors(&self, levels: &[usize], contact: &[Contact]) -> DofVector {
        let on = |c: Contact| if c == Contact::Separated { 0.0 } else { 1.0 };
        DofVector::from_fn(self.dof(), |i| {
            if i % 2 == 1 {
                return 1.0;
            }
            let j = i / 2;
            self.stairs[j].kappa[levels[j]] * on(contact[j])
        })
    }

    /// The linear part of the dimensionless system in one state, `y' = [[0, I], [-K D, -C]] y`
    /// for `y = [u, u']` (D from [`Model::stiffness_factors`]; the constant forcing is apart),
    /// as an `M x M` matrix, `M = 2 dof` (6 for two stages).
    pub fn dynamic_matrix<const M: usize>(
        &self,
        levels: &[usize],
        contact: &[Contact],
    ) -> nalgebra::SMatrix<f64, M, M> {
        let dof = self.dof();
        assert_eq!(
            M,
            2 * dof,
            "the state of a {dof}-coordinate train has {} values",
            2 * dof
        );
        let d = self.stiffness_factors(levels, contact);
        let mut m = nalgebra::SMatrix::<f64, M, M>::zeros();
        for i in 0..dof {
            m[(i, dof + i)] = 1.0;
            for j in 0..dof {
                m[(dof + i, j)] = -self.k[i][j] * d[j];
                m[(dof + i, dof + j)] = -self.c[i][j];
            }
        }
        m
    }

    /// The largest eigenvalue modulus `|lambda|` (per unit tau) of [`Model::dynamic_matrix`] over
    /// every stiffness level and contact state (back-side contact has the drive side's matrix):
    /// the fastest rate an explicit integrator's step must resolve. `2^n` contact states times
    /// every combination of the stages' levels (16 eigenvalue problems of size 6 for two stages
    /// on the wave); beyond [`MAX_RATE_PROBLEMS`] combinations only each stage's lowest and
    /// highest level are combined, with [`Model::fastest_rate_bound`] (above every eigenvalue)
    /// as a floor.
    pub fn fastest_rate(&self) -> f64 {
        with_dof!(self.dof(), D => {
            const M: usize = 2 * D;
            self.fastest_rate_of(|levels, contact| {
                let a = self.dynamic_matrix::<M>(levels, contact);
                a.complex_eigenvalues().iter().fold(0.0, |r: f64, l| r.max(l.norm()))
            })
        })
    }

    /// The largest of `rate(levels, contact)` over the combinations [`Model::fastest_rate`]
    /// searches.
    fn fastest_rate_of(&self, rate_of: impl Fn(&[usize], &[Contact]) -> f64) -> f64 {
        let n = self.stages();
        let counts: Vec<usize> = self.stairs.iter().map(|s| s.count()).collect();
        let all: usize = counts.iter().product::<usize>() << n;
        let choices: Vec<Vec<usize>> = if all <= MAX_RATE_PROBLEMS {
            counts.iter().map(|&c| (0..c).collect()).collect()
        } else {
            self.stairs
                .iter()
                .map(|s| extreme_levels(&s.kappa))
                .collect()
        };
        let mut rate: f64 = 0.0;
        let combos: usize = choices.iter().map(Vec::len).product();
        // stage I's index varies fastest, as the two-stage loops did
        for combo in 0..combos {
            let mut rest = combo;
            let levels: Vec<usize> = choices
                .iter()
                .map(|c| {
                    let l = c[rest % c.len()];
                    rest /= c.len();
                    l
                })
                .collect();
            for mask in 0..1usize << n {
                // stage I's contact varies slowest: Drive before Separated, as before
                let contact: Vec<Contact> = (0..n)
                    .map(|j| {
                        if mask >> (n - 1 - j) & 1 == 0 {
                            Contact::Drive
                        } else {
                            Contact::Separated
                        }
                    })
                    .collect();
                rate = rate.max(rate_of(&levels, &contact));
            }
        }
        if all > MAX_RATE_PROBLEMS {
            rate = rate.max(self.fastest_rate_bound());
        }
        rate
    }

    /// An upper bound of [`Model::fastest_rate`] in a few flops: the largest row sum of
    /// `|[[0, I], [-K D, -C]]|` with every stiffness factor at its highest level, which bounds
    /// the spectral radius of every state's dynamic matrix.
    pub fn fastest_rate_bound(&self) -> f64 {
        let high = self.waves.map(|w| w.relative(w.min_pairs() + 1));
        let dof = self.dof();
        let d = |j: usize| {
            if j.is_multiple_of(2) {
                high[j / 2]
            } else {
                1.0
            }
        };
        (0..dof)
            .map(|i| {
                (0..dof)
                    .map(|j| (self.k[i][j] * d(j)).abs() + self.c[i][j].abs())
                    .sum::<f64>()
            })
            .fold(1.0, f64::max)
    }

    /// `f_m2 / f_m1 = z3 / z2`: the first shaft's ratio (1 for a single pair).
    pub fn mesh_ratio(&self) -> f64 {
        self.phasing.mesh_ratio()
    }

    /// Dimensionless static transmission errors `e_j / b1` at mesh states `s` (one per stage).
    #[inline]
    pub fn transmission_error<const S: usize>(&self, s: [f64; S]) -> [f64; S] {
        std::array::from_fn(|j| self.te[j] * (2.0 * PI * s[j]).sin())
    }

    /// Acceleration `u''` for displacements `u`, velocities `v` (`D = 2S - 1` coordinates),
    /// relative stiffnesses `kappa`, contact regions (frozen over a step) and transmission
    /// errors `e` of the `S` stages.
    #[inline]
    pub fn acceleration<const D: usize, const S: usize>(
        &self,
        u: [f64; D],
        v: [f64; D],
        kappa: [f64; S],
        contact: [Contact; S],
        e: [f64; S],
    ) -> [f64; D] {
        debug_assert_eq!(D, 2 * S - 1);
        let n: [f64; D] = std::array::from_fn(|i| {
            if i % 2 == 1 {
                u[i]
            } else {
                let j = i / 2;
                kappa[j] * contact[j].force_arg(u[i] - e[j], self.beta[j])
            }
        });
        std::array::from_fn(|i| {
            let (mut kn, mut cv) = (self.k.at(i, 0) * n[0], self.c.at(i, 0) * v[0]);
            for j in 1..D {
                kn += self.k.at(i, j) * n[j];
                cv += self.c.at(i, j) * v[j];
            }
            self.p.at(i) - kn - cv
        })
    }

    /// Contact region of stage `j` at `d = u - e`: by the backlash function, or always drive-side
    /// contact under `ContactLaw::Linear` (the linear time-varying model).
    #[inline]
    pub fn contact_of(&self, j: usize, d: f64) -> Contact {
        match self.params.contact {
            ContactLaw::Backlash => Contact::of(d, self.beta[j]),
            ContactLaw::Linear => Contact::Drive,
        }
    }

    /// Static equilibrium displacements with the mean stiffnesses and drive-side contact: solves
    /// `K [u1 - 1, u2, u3 - beta2, ...] = p` (meshes shifted by their half clearances).
    pub fn static_displacement(&self) -> DofVector {
        let w = solve_static(self);
        DofVector::from_fn(self.dof(), |i| {
            if i.is_multiple_of(2) {
                w[i] + self.beta[i / 2]
            } else {
                w[i]
            }
        })
    }

    /// The static equilibrium as the engines' state `[u, u']` (zero velocity).
    pub fn static_state(&self) -> StateVector {
        let u = self.static_displacement();
        StateVector::from_fn(u.dof(), |i| if i < u.dof() { u[i] } else { 0.0 })
    }

    /// Each coordinate's own stiffness in physical units: `kbar_j` [N/m] on a mesh, `ks_i`
    /// [N m/rad] on a shaft (the diagonal `Kx` of docs/model.md section 4 without the scaling).
    pub fn coordinate_stiffness(&self) -> DofVector {
        let kbar = self.mean_stiffness();
        DofVector::from_fn(self.dof(), |i| {
            if i.is_multiple_of(2) {
                kbar[i / 2]
            } else {
                self.shafts.as_slice()[i / 2].stiffness
            }
        })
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
        Some(d) => *d.gear(number - 1) * 1e-3,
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

/// At most this many stiffness-level combinations (times the `2^n` contact states) are
/// searched for [`Model::fastest_rate`] (two stages on a 16-level curve: 256).
pub const MAX_RATE_PROBLEMS: usize = 4096;

/// The lowest and the highest level of a staircase's `kappa` (one when they are the same).
fn extreme_levels(kappa: &[f64]) -> Vec<usize> {
    let by = |a: &usize, b: &usize| kappa[*a].total_cmp(&kappa[*b]);
    let lo = (0..kappa.len()).min_by(by).unwrap_or(0);
    let hi = (0..kappa.len()).max_by(by).unwrap_or(0);
    if lo == hi { vec![lo] } else { vec![lo, hi] }
}

/// `K w = p` (nalgebra's LU with partial pivoting, at the train's fixed size).
fn solve_static(m: &Model) -> DofVector {
    with_dof!(m.dof(), D => {
        let km = nalgebra::SMatrix::<f64, D, D>::from_fn(|i, j| m.k[i][j]);
        let p = nalgebra::SVector::<f64, D>::from_fn(|i, _| m.p[i]);
        let w = km
            .lu()
            .solve(&p)
            .expect("K is invertible: Model::new refuses natural frequencies below 1e-3");
        DofVector::from_fn(D, |i| w[i])
    })
}

/// The inverse mass matrix `G` of `x'' = -G [F_1, T_s1, F_2, ..., F_n]^T + ...` in the
/// coordinates `x_{m,i} = rb_{2i-1} th_{2i-1} - rb_{2i} th_{2i}`, `x_{s,i} = th_{2i} - th_{2i+1}`
/// (docs/model.md section 4): tridiagonal, from the base radii `rb` and inertias `i` in gear
/// order. Symmetric positive definite: `G = J M^-1 J^T` with `J` of full row rank.
fn inverse_mass(rb: &[f64], i: &[f64]) -> DofMatrix {
    let stages = rb.len() / 2;
    let mut g = DofMatrix::zeros(2 * stages - 1);
    for s in 0..stages {
        let (a, b) = (2 * s, 2 * s + 1); // gears of stage s; mesh coordinate 2s
        g[a][a] = rb[a].powi(2) / i[a] + rb[b].powi(2) / i[b];
        if s + 1 < stages {
            // shaft s carries gear b and the next stage's driver b + 1; coordinate 2s + 1
            let t = a + 1;
            g[a][t] = -rb[b] / i[b];
            g[t][a] = -rb[b] / i[b];
            g[t][t] = 1.0 / i[b] + 1.0 / i[b + 1];
            g[t][t + 1] = -rb[b + 1] / i[b + 1];
            g[t + 1][t] = -rb[b + 1] / i[b + 1];
        }
    }
    g
}

/// The dimensionless system of docs/model.md section 4: `u = S^-1 x` with `S = b1 diag(1,
/// 1/rb_2, 1, 1/rb_4, ..., 1)`; the generalised forces are `b1 (Kx n + Cx u')` with
/// `Kx = diag(kbar_1, ks_1/rb_2, kbar_2, ...)` and `Cx = wn diag(c_1, cs_1/rb_2, c_2, ...)`, so
/// `K = R G Kx / wn^2` and `C = R G Cx / wn` with `R = b1 S^-1`. The forcing `p` is the input
/// torque on gear 1 and the load on gear `2n` (both on the one mesh of a single pair).
#[allow(clippy::too_many_arguments)]
fn dimensionless_system(
    g: &DofMatrix,
    rb: &[f64],
    inertia: &[f64],
    kbar: &PerStage<f64>,
    c_mesh: &PerStage<f64>,
    shafts: &PerShaft<Torsion>,
    b1: f64,
    wn: f64,
    [torque_in, torque_out]: [f64; 2],
) -> (DofMatrix, DofMatrix, DofVector) {
    let dof = g.dof();
    let shaft = |j: usize| &shafts.as_slice()[j / 2];
    let r = |j: usize| if j.is_multiple_of(2) { 1.0 } else { rb[j] };
    let kx = |j: usize| {
        if j.is_multiple_of(2) {
            kbar[j / 2]
        } else {
            shaft(j).stiffness / rb[j]
        }
    };
    let cx = |j: usize| {
        if j.is_multiple_of(2) {
            c_mesh[j / 2]
        } else {
            shaft(j).damping / rb[j]
        }
    };
    let k = DofMatrix::from_fn(dof, |i, j| r(i) * g[i][j] * kx(j) / (wn * wn));
    let c = DofMatrix::from_fn(dof, |i, j| r(i) * g[i][j] * cx(j) / wn);
    let last = rb.len() - 1;
    let input = rb[0] * torque_in / (inertia[0] * b1 * wn * wn);
    let load = rb[last] * torque_out / (inertia[last] * b1 * wn * wn);
    let mut p = DofVector::zeros(dof);
    if dof == 1 {
        p[0] = input + load;
    } else {
        p[0] = input;
        p[dof - 1] = load;
    }
    (k, c, p)
}

/// The phasing of the first shaft, gears 2 and 3 (a single pair: the trivial one of its
/// driven gear against itself, phase range 1 and period 1).
fn first_shaft_phasing(teeth: &PerStage<Pair<u32>>) -> TwoStagePhasing {
    let z2 = teeth[Stage::I].driven;
    let z3 = teeth.as_slice().get(1).map_or(z2, |t| t.driver);
    TwoStagePhasing { z2, z3 }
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

//! The potential-energy method (Yang & Lin 1987; Tian 2004; Chaari, Fakhfakh & Haddar 2009):
//! the tooth a non-uniform cantilever on the root circle storing bending, shear and axial
//! compressive energy, plus the fillet-foundation flexibility of Sainsot, Velex & Duverger
//! (2004, J. Mech. Des. 126) and Hertzian contact. Pair stiffness
//! `1/k = 1/k_h + sum over both gears (1/k_b + 1/k_s + 1/k_a + 1/k_f)`.

use std::f64::consts::PI;

use super::quadrature::gauss_legendre;
use super::tooth::{PairSpec, Tooth};

/// Gauss-Legendre nodes over the involute flank (the integrands are smooth there).
const FLANK_NODES: usize = 32;

/// Compliances of one tooth [m/N] for contact at one radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothCompliance {
    /// `1/k_b = int (cos a1 (y_m - y))^2 / (E I) dy`, `I = (2x)^3 L / 12`, `y_m` where the
    /// load line crosses the centre line.
    pub bending: f64,
    /// `1/k_s = int 1.2 cos^2 a1 / (G A) dy`, `A = 2 x L`.
    pub shear: f64,
    /// `1/k_a = int sin^2 a1 / (E A) dy`.
    pub axial: f64,
    /// Fillet foundation (Sainsot 2004):
    /// `1/k_f = cos^2 a1 / (E L) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 a1)]`.
    pub fillet: f64,
}

impl ToothCompliance {
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.fillet
    }
}

/// Sainsot's polynomial `X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F`
/// for `X = L, M, P, Q` (their Table 1), `h_f = r_f / r_int`.
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-5, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// The ranges over which Sainsot et al. fitted their coefficients.
pub const SAINSOT_HF_RANGE: (f64, f64) = (1.4, 7.0);
pub const SAINSOT_THETA_RANGE: (f64, f64) = (0.01, 0.12);

/// `[L*, M*, P*, Q*]` for `h_f = r_f / r_int` and `theta_f` \[rad\].
pub fn sainsot_coefficients(h_f: f64, theta_f: f64) -> [f64; 4] {
    SAINSOT.map(|[a, b, c, d, e, f]| {
        a / (theta_f * theta_f) + b * h_f * h_f + c * h_f / theta_f + d / theta_f + e * h_f + f
    })
}

/// Why the energy method has no meaning for this tooth, if it has none: Sainsot's polynomial
/// gives a non-positive `L*`, `M*` or `P*`, the coefficients of the fillet compliance's
/// squared, linear and constant terms, which a compliance (`>= 0` for every load position)
/// cannot have. Its `A / theta_f^2` terms do this below `theta_f` = 0.0073 rad (`P*` at
/// `h_f = 2`), under the fitted range's 0.01: from 336 teeth on the standard rack. Beyond, the
/// method's stiffness falls to 0.2x ISO 6336 at 1000 teeth and 1e-5x at 10000.
pub fn sainsot_domain_error(tooth: &Tooth) -> Option<String> {
    let h_f = tooth.gear.root_radius / tooth.bore_radius;
    let theta_f = tooth.root_angle();
    let [l, m, p, _] = sainsot_coefficients(h_f, theta_f);
    (l <= 0.0 || m <= 0.0 || p <= 0.0).then(|| {
        format!(
            "gear of {} teeth: root half-angle theta_f {} rad gives Sainsot's fillet \
             coefficients L* {}, M* {}, P* {}, not all positive (fitted for theta_f {}..{} rad, \
             h_f {}..{})",
            tooth.gear.teeth,
            crate::numfmt::num(theta_f),
            crate::numfmt::num(l),
            crate::numfmt::num(m),
            crate::numfmt::num(p),
            SAINSOT_THETA_RANGE.0,
            SAINSOT_THETA_RANGE.1,
            SAINSOT_HF_RANGE.0,
            SAINSOT_HF_RANGE.1
        )
    })
}

/// Why the fillet term is extrapolated for this tooth, if it is.
pub fn sainsot_range_warning(tooth: &Tooth) -> Option<String> {
    let h_f = tooth.gear.root_radius / tooth.bore_radius;
    let theta_f = tooth.root_angle();
    let (h_lo, h_hi) = SAINSOT_HF_RANGE;
    let (t_lo, t_hi) = SAINSOT_THETA_RANGE;
    let mut out = Vec::new();
    if !(h_lo..=h_hi).contains(&h_f) {
        out.push(format!(
            "root-to-bore radius ratio {h_f:.2} outside {h_lo}..{h_hi}"
        ));
    }
    if !(t_lo..=t_hi).contains(&theta_f) {
        out.push(format!(
            "root half-angle theta_f {theta_f:.3} rad outside {t_lo}..{t_hi}"
        ));
    }
    (!out.is_empty()).then(|| {
        format!(
            "{} teeth: the fillet-foundation term (Sainsot 2004) is extrapolated: {}",
            tooth.gear.teeth,
            out.join(", ")
        )
    })
}

/// Compliances of `tooth` for contact at radius `r`, per unit face width (divide by `L`).
pub fn tooth_compliance(tooth: &Tooth, r: f64, e: f64, nu: f64) -> ToothCompliance {
    let g_mod = e / (2.0 * (1.0 + nu));
    let a1 = tooth.load_angle(r);
    let (c1, s1) = (a1.cos(), a1.sin());
    let (x_c, y_c) = tooth.flank_point(r);
    let y_m = y_c - x_c * a1.tan();
    let rb = tooth.gear.base_radius;
    let a2 = tooth.alpha2;
    // Section at parameter alpha (Yang & Lin): t = a2 - alpha, x = rb (sin a + t cos a),
    // y = rb (cos a - t sin a), |dy/dalpha| = rb t cos a; contact at alpha = -a1.
    let start = tooth.involute_start();
    let alpha_start = a2 - ((start / rb).powi(2) - 1.0).max(0.0).sqrt();
    let per_section = |x: f64, y: f64| {
        let bend = 12.0 * (c1 * (y_m - y)).powi(2) / (e * 8.0 * x.powi(3));
        let shear = 1.2 * c1 * c1 / (g_mod * 2.0 * x);
        let axial = s1 * s1 / (e * 2.0 * x);
        [bend, shear, axial]
    };
    let mut sum = [0.0; 3];
    for (node, w) in gauss_legendre(FLANK_NODES, -a1, alpha_start) {
        let t = a2 - node;
        let x = rb * (node.sin() + t * node.cos());
        let y = rb * (node.cos() - t * node.sin());
        let dy = rb * t * node.cos();
        let f = per_section(x, y);
        for k in 0..3 {
            sum[k] += w * f[k] * dy;
        }
    }
    // Straight flank x = rb sin(a2) from the root circle to the base circle (z < 42):
    // constant section, integrated in closed form.
    if tooth.gear.root_radius < rb {
        let x = tooth.root_half_thickness();
        let (y_f, y_b) = (tooth.root_y(), rb * a2.cos());
        let len = y_b - y_f;
        sum[0] += 12.0 * c1 * c1 / (e * 8.0 * x.powi(3))
            * ((y_m - y_f).powi(3) - (y_m - y_b).powi(3))
            / 3.0;
        sum[1] += 1.2 * c1 * c1 * len / (g_mod * 2.0 * x);
        sum[2] += s1 * s1 * len / (e * 2.0 * x);
    }
    let [l, m, p, q] = sainsot_coefficients(
        tooth.gear.root_radius / tooth.bore_radius,
        tooth.root_angle(),
    );
    let s_f = 2.0 * tooth.root_half_thickness();
    let u = (y_m - tooth.gear.root_radius) / s_f;
    let fillet = c1 * c1 / e * (l * u * u + m * u + p * (1.0 + q * a1.tan().powi(2)));
    ToothCompliance {
        bending: sum[0],
        shear: sum[1],
        axial: sum[2],
        fillet,
    }
}

/// Hertzian contact compliance of the pair per unit width, `4 (1 - nu^2) / (pi E)`
/// (Yang & Sun 1985; the peer ROSS uses the same).
pub fn hertz_compliance(e: f64, nu: f64) -> f64 {
    4.0 * (1.0 - nu * nu) / (PI * e)
}

/// Stiffness [N/m] of one tooth pair touching at `radius` (on gears a and b).
pub fn pair_stiffness(spec: &PairSpec, radius: [f64; 2]) -> f64 {
    let teeth = spec.teeth_geometry();
    let (e, nu) = (spec.youngs_modulus, spec.poisson);
    let c: f64 = (0..2)
        .map(|i| tooth_compliance(&teeth[i], radius[i], e, nu).total())
        .sum::<f64>()
        + hertz_compliance(e, nu);
    spec.face_width / c
}

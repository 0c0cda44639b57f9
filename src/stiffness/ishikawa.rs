//! The equivalent tooth profile method (Ishikawa 1951, as used by the paper, its Eq. 17 and
//! Fig. 3): the tooth as a rectangle at the root plus a trapezoid up to the tip, a
//! cantilever on the root circle. Flexibility of one gear `lambda = lambda_B + lambda_S +
//! lambda_G`, of the pair `lambda_a + lambda_b + lambda_pv`; stiffness `1/lambda`.

use std::f64::consts::PI;

use super::tooth::{PairSpec, Tooth};

/// The equivalent tooth of one gear. Heights are measured on the centre line from the point
/// where the tooth meets the root circle ([`Tooth::root_y`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentTooth {
    /// Rectangle height `h_r`: from the root circle to the start of the involute (the base
    /// circle, `rb cos(alpha2)` on the centre line) when the root circle lies below it,
    /// else 0 (the involute rises from the root circle).
    pub h_r: f64,
    /// Tooth height `h`: to the tip corner `ra cos(psi_a)`.
    pub h: f64,
    /// Root width `S_f`: the tooth's thickness at the root circle (the rectangle's width and
    /// the trapezoid's base), `2 rb sin(alpha2)` or the involute's thickness there.
    pub s_f: f64,
    /// Tip width `S_k = 2 ra sin(psi_a)`, the chordal thickness at the tip circle.
    pub s_k: f64,
    /// Auxiliary height `h_i = (h S_f - h_r S_k)/(S_f - S_k)`: where the trapezoid's sides,
    /// the chord of the involute from its start to the tip corner, meet.
    pub h_i: f64,
}

impl EquivalentTooth {
    pub fn new(tooth: &Tooth) -> Self {
        let y_f = tooth.root_y();
        let h_r = if tooth.gear.root_radius < tooth.gear.base_radius {
            tooth.gear.base_radius * tooth.alpha2.cos() - y_f
        } else {
            0.0
        };
        let (x_tip, y_tip) = tooth.flank_point(tooth.gear.tip_radius);
        let h = y_tip - y_f;
        let s_f = 2.0 * tooth.root_half_thickness();
        let s_k = 2.0 * x_tip;
        let h_i = (h * s_f - h_r * s_k) / (s_f - s_k);
        EquivalentTooth {
            h_r,
            h,
            s_f,
            s_k,
            h_i,
        }
    }

    /// Width of the equivalent tooth at height `y`.
    pub fn width(&self, y: f64) -> f64 {
        if y <= self.h_r {
            self.s_f
        } else {
            self.s_f * (self.h_i - y) / (self.h_i - self.h_r)
        }
    }
}

/// Flexibilities of one gear's tooth for a unit load at height `h_x` inclined `omega` to the
/// normal of the centre line, per unit face width: multiply by `1/b`. Euler-Bernoulli
/// bending and Timoshenko shear (factor 1.2) of the cantilever, integrated in closed form
/// over the rectangle and the trapezoid (width `S_f (h_i - y)/(h_i - h_r)`); only the load's
/// component across the tooth, `cos(omega)`, bends and shears it, and the deflection is
/// projected back on the line of action (`cos^2 omega`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothFlexibility {
    /// Bending of the rectangle `12 cos^2 w / (E S_f^3) [h_x h_r (h_x - h_r) + h_r^3/3]`.
    pub bending_rect: f64,
    /// Bending of the trapezoid `12 cos^2 w U^3 / (E S_f^3) [ln(U/a) + 2a/U - 3/2 - a^2/(2U^2)]`,
    /// `U = h_i - h_r`, `a = h_i - h_x`.
    pub bending_trap: f64,
    /// Shear `1.2 cos^2 w / (G S_f) [h_r + U ln(U/a)]`, `G = E / (2 (1 + nu))`.
    pub shear: f64,
    /// Elastic tilt of the tooth base `24 h_x^2 cos^2 w / (pi E S_f^2)` (Ishikawa's base
    /// rotation).
    pub base_tilt: f64,
}

impl ToothFlexibility {
    pub fn total(&self) -> f64 {
        self.bending_rect + self.bending_trap + self.shear + self.base_tilt
    }
}

/// Flexibility [m/N times m] of one tooth loaded at radius `r` (see [`ToothFlexibility`]).
pub fn tooth_flexibility(tooth: &Tooth, r: f64, e: f64, nu: f64) -> ToothFlexibility {
    let eq = EquivalentTooth::new(tooth);
    let h_x = tooth.flank_point(r).1 - tooth.root_y();
    let c2 = tooth.load_angle(r).cos().powi(2);
    let sf = eq.s_f;
    let hr = eq.h_r;
    let g = e / (2.0 * (1.0 + nu));
    let u = eq.h_i - hr;
    let a = eq.h_i - h_x;
    let bending_rect = 12.0 * c2 / (e * sf.powi(3)) * (h_x * hr * (h_x - hr) + hr.powi(3) / 3.0);
    let bending_trap = 12.0 * c2 * u.powi(3) / (e * sf.powi(3))
        * ((u / a).ln() + 2.0 * a / u - 1.5 - a * a / (2.0 * u * u));
    let shear = 1.2 * c2 / (g * sf) * (hr + u * (u / a).ln());
    let base_tilt = 24.0 * h_x * h_x * c2 / (PI * e * sf * sf);
    ToothFlexibility {
        bending_rect,
        bending_trap,
        shear,
        base_tilt,
    }
}

/// Contact flexibility of the pair per unit width, `4 (1 - nu^2) / (pi E)`: the paper's
/// `lambda_pv` is the same line-contact term as the energy method's (Yang & Sun 1985).
pub use super::energy::hertz_compliance as contact_flexibility;

/// Stiffness [N/m] of one tooth pair touching at `radius` (on gears a and b).
pub fn pair_stiffness(spec: &PairSpec, radius: [f64; 2]) -> f64 {
    let teeth = spec.teeth_geometry();
    let (e, nu) = (spec.youngs_modulus, spec.poisson);
    let lambda: f64 = (0..2)
        .map(|i| tooth_flexibility(&teeth[i], radius[i], e, nu).total())
        .sum::<f64>()
        + contact_flexibility(e, nu);
    spec.face_width / lambda
}

//! Standard full-depth involute spur gears without profile shift.
//!
//! All lengths in metres, angles in radians, inertias in kg m^2.

use std::f64::consts::PI;

/// One gear: radii from the module, teeth and pressure angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gear {
    pub teeth: u32,
    /// Pitch radius `r = m z / 2`.
    pub pitch_radius: f64,
    /// Base radius `rb = r cos(alpha0)`.
    pub base_radius: f64,
    /// Tip radius `ra = r + ha* m`.
    pub tip_radius: f64,
    /// Root radius `rf = r - (ha* + c*) m`.
    pub root_radius: f64,
}

impl Gear {
    /// Geometry of a gear with `teeth` teeth, module `m` \[m\], pressure angle `alpha0` \[rad\],
    /// addendum coefficient `ha` and clearance coefficient `cc`.
    pub fn new(teeth: u32, m: f64, alpha0: f64, ha: f64, cc: f64) -> Self {
        let r = m * teeth as f64 / 2.0;
        Gear {
            teeth,
            pitch_radius: r,
            base_radius: r * alpha0.cos(),
            tip_radius: r + ha * m,
            root_radius: r - (ha + cc) * m,
        }
    }

    /// Tip pressure angle `alpha_a = acos(rb / ra)`.
    pub fn tip_pressure_angle(&self) -> f64 {
        (self.base_radius / self.tip_radius).acos()
    }

    /// Length of the line of action from the base-circle tangent point to the tip circle,
    /// `sqrt(ra^2 - rb^2)`.
    pub fn tip_line_length(&self) -> f64 {
        (self.tip_radius.powi(2) - self.base_radius.powi(2)).sqrt()
    }

    /// Solid-disc inertia at the pitch radius, `I = rho pi B r^4 / 2` (SI units).
    pub fn disc_inertia(&self, density: f64, face_width: f64) -> f64 {
        density * PI * face_width * self.pitch_radius.powi(4) / 2.0
    }
}

/// Fewest teeth free of undercut for a standard rack, `floor(2 ha* / sin^2 alpha0)` (17 at 20 deg).
pub fn undercut_limit(alpha0: f64, ha: f64) -> u32 {
    (2.0 * ha / alpha0.sin().powi(2) + 1e-9).floor() as u32
}

/// Geometry of a meshing pair (a, b) at the standard centre distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshGeometry {
    pub a: Gear,
    pub b: Gear,
    /// Operating pressure angle (= alpha0 at the standard centre distance) \[rad\].
    pub alpha0: f64,
    /// Centre distance `a = r_a + r_b`.
    pub centre_distance: f64,
    /// Base pitch `pb = pi m cos(alpha0)`.
    pub base_pitch: f64,
}

impl MeshGeometry {
    pub fn new(a: Gear, b: Gear, m: f64, alpha0: f64) -> Self {
        MeshGeometry {
            a,
            b,
            alpha0,
            centre_distance: a.pitch_radius + b.pitch_radius,
            base_pitch: PI * m * alpha0.cos(),
        }
    }

    /// Length of the line of action between the two base-circle tangent points, `a sin(alpha0)`.
    pub fn line_of_action(&self) -> f64 {
        self.centre_distance * self.alpha0.sin()
    }

    /// Contact ratio by the paper's formula
    /// `eps = [z_a (tan alpha_aa - tan alpha0) + z_b (tan alpha_ab - tan alpha0)] / (2 pi)`.
    pub fn contact_ratio(&self) -> f64 {
        let t0 = self.alpha0.tan();
        (self.a.teeth as f64 * (self.a.tip_pressure_angle().tan() - t0)
            + self.b.teeth as f64 * (self.b.tip_pressure_angle().tan() - t0))
            / (2.0 * PI)
    }

    /// Overshoot \[m\] of the contact path beyond the interference point of gear a (where the
    /// line of action touches a's base circle): `sqrt(ra_b^2 - rb_b^2) - a sin(alpha0)`,
    /// positive when b's tip cuts into a's non-involute flank. Index 0 = gear a, 1 = gear b.
    pub fn interference_overshoot(&self) -> [f64; 2] {
        let l = self.line_of_action();
        [self.b.tip_line_length() - l, self.a.tip_line_length() - l]
    }

    /// Contact ratio with contact capped at the interference points:
    /// `[min(sqrt(ra_a^2 - rb_a^2), a sin a0) + min(sqrt(ra_b^2 - rb_b^2), a sin a0) - a sin a0] / pb`.
    /// Equals [`Self::contact_ratio`] when there is no interference.
    pub fn capped_contact_ratio(&self) -> f64 {
        let l = self.line_of_action();
        (self.a.tip_line_length().min(l) + self.b.tip_line_length().min(l) - l) / self.base_pitch
    }
}

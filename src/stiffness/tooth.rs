//! The involute tooth and the pair's path of contact, shared by the geometric stiffness
//! methods (Ishikawa and the potential-energy method).
//!
//! Coordinates of one tooth: `y` along its centre line from the gear centre, `x` across it
//! (half thickness). Lengths in metres, angles in radians.

use crate::error::{Error, Result};
use crate::gear::{Gear, MeshGeometry};

/// `inv(a) = tan a - a`.
pub fn involute(a: f64) -> f64 {
    a.tan() - a
}

/// Everything a geometric stiffness method needs about one spur pair (gear `a` drives `b`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSpec {
    pub teeth: [u32; 2],
    /// Module \[m\].
    pub module: f64,
    /// Pressure angle \[rad\].
    pub alpha0: f64,
    pub addendum_coeff: f64,
    pub clearance_coeff: f64,
    /// Face width \[m\].
    pub face_width: f64,
    /// Young's modulus \[Pa\] and Poisson's ratio (both gears).
    pub youngs_modulus: f64,
    pub poisson: f64,
    /// Hub bore diameter of each gear \[m\] (the energy method's fillet-foundation term).
    pub bore_diameter: [f64; 2],
    /// Contact ratio of the path used (the model's choice: the paper's formula or capped).
    pub contact_ratio: f64,
}

impl PairSpec {
    /// The two gears.
    pub fn gears(&self) -> [Gear; 2] {
        self.teeth.map(|z| {
            Gear::new(
                z,
                self.module,
                self.alpha0,
                self.addendum_coeff,
                self.clearance_coeff,
            )
        })
    }

    /// The mesh at the standard centre distance.
    pub fn mesh(&self) -> MeshGeometry {
        let [a, b] = self.gears();
        MeshGeometry::new(a, b, self.module, self.alpha0)
    }

    /// The tooth of each gear, with its bore.
    pub fn teeth_geometry(&self) -> [Tooth; 2] {
        let g = self.gears();
        [0, 1].map(|i| Tooth::new(g[i], self.alpha0, self.bore_diameter[i] / 2.0))
    }

    /// Reject a bore that does not fit inside the root circle, and non-positive sizes.
    /// `gear_index` names gear 1..4 in the message (`first` is the index of gear a).
    pub fn check(&self, first: usize) -> Result<()> {
        for (name, v) in [
            ("face_width_mm", self.face_width * 1e3),
            ("module_mm", self.module * 1e3),
            ("youngs_modulus_pa", self.youngs_modulus),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, v, "must be a positive number"));
            }
        }
        for (i, g) in self.gears().iter().enumerate() {
            let d = self.bore_diameter[i];
            let root_d = 2.0 * g.root_radius;
            if !(d.is_finite() && d > 0.0 && d < root_d) {
                return Err(Error::invalid(
                    &format!("bore_mm (gear {})", first + i),
                    format!("{:.3}", d * 1e3),
                    &format!(
                        "the hub bore diameter must be positive and smaller than the root \
                         circle diameter {:.3} mm",
                        root_d * 1e3
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// One involute tooth (no profile shift), after Yang & Lin (1987) and Tian (2004): the
/// involute from the base circle, and, when the root circle lies below the base circle
/// (`z < 42` for the standard rack), a straight flank parallel to the centre line from the
/// root circle up to the base circle (Liang, Zuo & Pandey 2014, Mech. Mach. Theory 76).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tooth {
    pub gear: Gear,
    /// Half the tooth's angle at the base circle, `alpha2 = pi/(2z) + inv(alpha0)`.
    pub alpha2: f64,
    /// Hub bore radius \[m\].
    pub bore_radius: f64,
}

impl Tooth {
    pub fn new(gear: Gear, alpha0: f64, bore_radius: f64) -> Self {
        let alpha2 = std::f64::consts::PI / (2.0 * gear.teeth as f64) + involute(alpha0);
        Tooth {
            gear,
            alpha2,
            bore_radius,
        }
    }

    /// Lowest radius of the involute flank: the base circle, or the root circle above it.
    pub fn involute_start(&self) -> f64 {
        self.gear.base_radius.max(self.gear.root_radius)
    }

    /// Half the tooth's angle at radius `r >= rb`: `psi = alpha2 - inv(acos(rb/r))`.
    pub fn half_angle(&self, r: f64) -> f64 {
        self.alpha2 - involute((self.gear.base_radius / r).min(1.0).acos())
    }

    /// The flank point at radius `r` on the involute: `(x, y) = r (sin psi, cos psi)`.
    pub fn flank_point(&self, r: f64) -> (f64, f64) {
        let psi = self.half_angle(r);
        (r * psi.sin(), r * psi.cos())
    }

    /// Angle between the contact force (along the line of action) and the normal to the
    /// centre line, for contact at radius `r`: `alpha1 = tan(acos(rb/r)) - alpha2`.
    pub fn load_angle(&self, r: f64) -> f64 {
        (self.gear.base_radius / r).min(1.0).acos().tan() - self.alpha2
    }

    /// Half thickness at the root circle: `rb sin(alpha2)` on the straight flank below the
    /// base circle, else the involute's.
    pub fn root_half_thickness(&self) -> f64 {
        if self.gear.root_radius < self.gear.base_radius {
            self.gear.base_radius * self.alpha2.sin()
        } else {
            self.flank_point(self.gear.root_radius).0
        }
    }

    /// Height `y` on the centre line where the tooth meets the root circle: the straight
    /// flank `x = rb sin(alpha2)` or the involute at `rf`.
    pub fn root_y(&self) -> f64 {
        let h = self.root_half_thickness();
        (self.gear.root_radius.powi(2) - h * h).sqrt()
    }

    /// Sainsot's `theta_f`: half the angle the tooth spans at the root circle,
    /// `asin(h_f / rf)`.
    pub fn root_angle(&self) -> f64 {
        (self.root_half_thickness() / self.gear.root_radius).asin()
    }
}

/// Where the pair touches at contact age `u` (in base pitches, `0..eps`): the distance of
/// the contact point from each gear's base-circle tangent point along the line of action
/// \[m\], the radii there, and whether the point was held at the end of the valid involute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    pub radius: [f64; 2],
    pub clamped: bool,
}

/// The contact point at age `u`: contact ends at gear a's tip after `eps` base pitches, so
/// gear a's roll distance is `rho_a = sqrt(ra_a^2 - rb_a^2) - (eps - u) pb` and
/// `rho_b = a sin(alpha0) - rho_a`. A point below either gear's involute start (interference,
/// or a path longer than the real one) is held at that start and flagged.
pub fn contact_point(spec: &PairSpec, u: f64) -> ContactPoint {
    let mesh = spec.mesh();
    let teeth = spec.teeth_geometry();
    let l = mesh.line_of_action();
    let rho_min = teeth.map(|t| (t.involute_start().powi(2) - t.gear.base_radius.powi(2)).sqrt());
    let rho_tip = teeth.map(|t| t.gear.tip_line_length());
    let raw = mesh.a.tip_line_length() - (spec.contact_ratio - u) * mesh.base_pitch;
    let lo = rho_min[0].max(l - rho_tip[1]);
    let hi = rho_tip[0].min(l - rho_min[1]);
    let rho_a = raw.clamp(lo, hi.max(lo));
    let clamped = raw < lo - 1e-12 || raw > hi + 1e-12;
    let rho = [rho_a, l - rho_a];
    ContactPoint {
        radius: [0, 1].map(|i| (teeth[i].gear.base_radius.powi(2) + rho[i] * rho[i]).sqrt()),
        clamped,
    }
}

//! Mesh stiffness (docs/model.md section 3, docs/stiffness.md): the single-pair stiffness
//! `k_t` by a selectable method, the mesh stiffness curve over a cycle, and the rectangular
//! mesh-stiffness wave built on it.

mod curve;
pub mod dynamic_factor;
pub mod energy;
pub mod harmonics;
pub mod ishikawa;
mod iso6336;
mod quadrature;
mod staircase;
pub mod tooth;
mod wave;

pub use curve::{StiffnessCurve, single_pair_mean};
pub use iso6336::iso6336_single_stiffness;
pub use staircase::{MAX_LEVELS, MIN_LEVELS, MeshCurve, Staircase, Tvms, check_levels};
pub use tooth::PairSpec;
pub use wave::RectangularWave;

use crate::error::Result;
use crate::spelling::spelled;

spelled! {
    /// How the single-pair stiffness `k_t` of a stage is obtained (a value in N/m is given as
    /// `kt`, which overrides the method).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum StiffnessMethod for "stiffness method" {
        /// ISO 6336-1 method B single stiffness (default).
        #[default]
        Iso6336,
        /// The paper's equivalent tooth profile (Ishikawa) method.
        Ishikawa,
        /// The potential-energy method with Sainsot's fillet foundation.
        Energy,
    }
}

impl StiffnessMethod {
    /// Every method, in the order the dashboard cycles through them.
    pub const ALL: &'static [StiffnessMethod] = <Self as strum::VariantArray>::VARIANTS;

    /// Single-pair stiffness `k_t` [N/m] of the pair: ISO 6336-1's `c' b`, or for the
    /// geometric methods the mean of the single-pair curve over its contact (so that the
    /// rectangular wave has the mesh curve's mean).
    pub fn single_pair_stiffness(self, spec: &PairSpec) -> f64 {
        single_pair_mean(self, spec)
    }

    /// Stiffness [N/m] of the pair at contact age `u` (base pitches since it entered).
    pub fn pair_at(self, spec: &PairSpec, u: f64) -> f64 {
        curve::pair_at(self, spec, u)
    }

    /// Warnings about the method's validity for this pair, each naming the method, the
    /// parameter and its range (the energy method's fillet term outside Sainsot's fitted
    /// range).
    pub fn warnings(self, spec: &PairSpec) -> Vec<String> {
        match self {
            StiffnessMethod::Energy => spec
                .teeth_geometry()
                .iter()
                .filter_map(energy::sainsot_range_warning)
                .map(|w| format!("energy method: {w}"))
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Refuse a pair outside the method's domain of meaning (docs/stiffness.md, "Where each
    /// method holds"): the energy method where Sainsot's fillet coefficients are not positive
    /// ([`energy::sainsot_domain_error`]). ISO 6336 and Ishikawa are defined for every
    /// involute tooth gearphase builds (no profile shift; Ishikawa's trapezoid apex lies above
    /// the tip since the tip is narrower than the root).
    pub fn check_domain(self, spec: &PairSpec) -> Result<()> {
        if self != StiffnessMethod::Energy {
            return Ok(());
        }
        match spec
            .teeth_geometry()
            .iter()
            .find_map(energy::sainsot_domain_error)
        {
            None => Ok(()),
            Some(why) => Err(crate::error::Error::invalid(
                "stiffness",
                "energy",
                &format!(
                    "the energy method has no meaning here: {why} (allowed: iso6336 or \
                     ishikawa, a value in N/m, or fewer teeth)"
                ),
            )),
        }
    }
}

/// Default hub bore diameter of a gear \[m\] when none is given: the root radius, so that
/// Sainsot's ratio `r_f / r_int = 2` lies inside the range of his fit.
pub fn default_bore_diameter(root_radius: f64) -> f64 {
    root_radius
}

/// Check a pair for a geometric method and build its curve.
pub fn stiffness_curve(
    method: StiffnessMethod,
    spec: &PairSpec,
    first: usize,
) -> Result<StiffnessCurve> {
    spec.check(first)?;
    method.check_domain(spec)?;
    Ok(StiffnessCurve::new(method, spec))
}

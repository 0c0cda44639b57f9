//! Floquet multipliers of a periodic orbit: the eigenvalues of its monodromy matrix.

use nalgebra::{Complex, Matrix6};

/// Imaginary part, relative to the modulus, below which a multiplier counts as real.
const REAL_TOLERANCE: f64 = 1e-8;

crate::spelling::spelled! {
    /// How an unstable orbit loses stability: where its largest multiplier left the unit circle.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    #[strum(serialize_all = "kebab-case")]
    pub enum Critical for "critical multiplier" {
        /// Stable: every multiplier inside the unit circle.
        None,
        /// A real multiplier through +1 (saddle-node of orbits, jump).
        Fold,
        /// A real multiplier through -1 (period doubling).
        PeriodDoubling,
        /// A complex pair across the unit circle (torus, quasi-periodic response).
        NeimarkSacker,
    }
}

/// The multipliers, largest modulus first, and what they say about stability.
#[derive(Debug, Clone, PartialEq)]
pub struct Floquet {
    pub multipliers: Vec<Complex<f64>>,
    /// Largest modulus below one.
    pub stable: bool,
    pub critical: Critical,
}

impl Floquet {
    /// The Floquet analysis of monodromy `m`.
    pub fn of(m: &Matrix6<f64>) -> Self {
        let mut multipliers: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
        // by modulus, then the upper member of a conjugate pair first
        multipliers.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
        let top = multipliers[0];
        let stable = top.norm() < 1.0;
        let critical = if stable {
            Critical::None
        } else if top.im.abs() > REAL_TOLERANCE * top.norm() {
            Critical::NeimarkSacker
        } else if top.re > 0.0 {
            Critical::Fold
        } else {
            Critical::PeriodDoubling
        };
        Floquet {
            multipliers,
            stable,
            critical,
        }
    }

    /// The largest modulus.
    pub fn max_modulus(&self) -> f64 {
        self.multipliers[0].norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diag_with_block(d: [f64; 4], re: f64, im: f64) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        for (i, v) in d.into_iter().enumerate() {
            m[(i, i)] = v;
        }
        m[(4, 4)] = re;
        m[(5, 5)] = re;
        m[(4, 5)] = im;
        m[(5, 4)] = -im;
        m
    }

    #[test]
    fn classifies_the_critical_multiplier() {
        let stable = Floquet::of(&diag_with_block([0.5, -0.2, 0.1, 0.0], 0.3, 0.4));
        assert!(stable.stable);
        assert_eq!(stable.critical, Critical::None);
        assert!((stable.max_modulus() - 0.5).abs() < 1e-14);
        let fold = Floquet::of(&diag_with_block([1.2, -0.2, 0.1, 0.0], 0.3, 0.4));
        assert_eq!(fold.critical, Critical::Fold);
        let pd = Floquet::of(&diag_with_block([0.2, -1.3, 0.1, 0.0], 0.3, 0.4));
        assert_eq!(pd.critical, Critical::PeriodDoubling);
        let ns = Floquet::of(&diag_with_block([0.2, -0.3, 0.1, 0.0], 0.6, 0.9));
        assert_eq!(ns.critical, Critical::NeimarkSacker);
        // the pair 0.6 +- 0.9i has modulus 1.0817..., sorted first, upper member first
        assert!((ns.multipliers[0].im - 0.9).abs() < 1e-12);
        assert!((ns.multipliers[1].im + 0.9).abs() < 1e-12);
        assert!(!ns.stable);
    }
}

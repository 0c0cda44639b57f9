//! The rectangular mesh-stiffness wave of one stage.

/// Rectangular wave over one mesh cycle `s in [0, 1)`: `n + 1` pairs in contact for
/// `s in [0, eps - n)` and `n` pairs for `s in [eps - n, 1)`, with `n = floor(eps)`;
/// stiffness `pairs * k_t`, mean `eps * k_t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RectangularWave {
    pub contact_ratio: f64,
    /// Single-pair stiffness [N/m].
    pub k_t: f64,
}

impl RectangularWave {
    pub fn new(contact_ratio: f64, k_t: f64) -> Self {
        RectangularWave { contact_ratio, k_t }
    }

    /// Fewest pairs in contact, `n = floor(eps)`.
    pub fn min_pairs(&self) -> u32 {
        self.contact_ratio.floor() as u32
    }

    /// End of the `n + 1`-pair zone within the cycle, `eps - n`.
    pub fn switch_point(&self) -> f64 {
        self.contact_ratio - self.contact_ratio.floor()
    }

    /// Pairs in contact at mesh state `s` (any real; reduced mod 1).
    pub fn pairs(&self, s: f64) -> u32 {
        let s = s.rem_euclid(1.0);
        if s < self.switch_point() {
            self.min_pairs() + 1
        } else {
            self.min_pairs()
        }
    }

    /// Stiffness [N/m] at mesh state `s`.
    pub fn stiffness(&self, s: f64) -> f64 {
        self.pairs(s) as f64 * self.k_t
    }

    /// Mean stiffness `kbar = eps k_t` [N/m].
    pub fn mean(&self) -> f64 {
        self.contact_ratio * self.k_t
    }

    /// Stiffness relative to the mean, `pairs / eps`, for `pairs` in contact.
    pub fn relative(&self, pairs: u32) -> f64 {
        pairs as f64 / self.contact_ratio
    }
}

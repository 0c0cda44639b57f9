//! Exact positive rationals as typed (`4`, `3.95`, `51/13`, `1%`), so that a set exactly on the
//! edge of the ratio tolerance is inside it: the ratio test runs in integers.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::phase::gcd;

/// Largest numerator or denominator accepted (twelve decimal digits), so that the ratio test
/// `t |q z2 z4 - p z1 z3| <= s p z1 z3` stays within 128-bit integers for teeth up to 10^4.
pub const MAX_TERM: u64 = 1_000_000_000_000;

/// A rational `num / den` in lowest terms, `den > 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Exact {
    pub num: u64,
    pub den: u64,
}

impl Exact {
    /// `num / den` reduced (`den > 0`).
    pub fn new(num: u64, den: u64) -> Exact {
        let g = gcd(num, den).max(1);
        Exact {
            num: num / g,
            den: den / g,
        }
    }

    pub fn value(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// Parse `text` for the option `name`: a decimal (`4`, `3.95`), a fraction (`51/13`), or
    /// with `percent` also a percentage (`1%`). Zero is allowed only when `zero` is.
    pub fn parse(name: &str, text: &str, percent: bool, zero: bool) -> Result<Exact> {
        let shapes = if percent {
            "a decimal (0.01), a percentage (1%) or a fraction (1/100)"
        } else {
            "a decimal (4, 3.95) or a fraction (51/13)"
        };
        let bad = |why: &str| {
            Error::invalid(
                name,
                format!("'{text}'"),
                &format!("{why}; allowed: {shapes} with at most 12 digits"),
            )
        };
        let t = text.trim();
        let (body, scale) = match t.strip_suffix('%') {
            Some(b) if percent => (b.trim(), 100),
            Some(_) => return Err(bad("a percentage is not meaningful here")),
            None => (t, 1),
        };
        let value = match body.split_once('/') {
            Some((a, b)) => {
                let (a, b) = (decimal(a.trim()), decimal(b.trim()));
                match (a, b) {
                    (Some(a), Some(b)) if b.num > 0 => {
                        mul(a, Exact::new(b.den, b.num)).ok_or_else(|| bad("too many digits"))?
                    }
                    (Some(_), Some(_)) => return Err(bad("the denominator must not be 0")),
                    _ => return Err(bad("not a number")),
                }
            }
            None => decimal(body).ok_or_else(|| bad("not a number"))?,
        };
        let value = mul(value, Exact::new(1, scale)).ok_or_else(|| bad("too many digits"))?;
        if value.num == 0 && !zero {
            return Err(bad("must be greater than 0"));
        }
        if value.num > MAX_TERM || value.den > MAX_TERM {
            return Err(bad("too many digits"));
        }
        Ok(value)
    }
}

impl std::fmt::Display for Exact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// A plain decimal `123`, `1.25`, `.5` (no sign, no exponent), exactly.
fn decimal(s: &str) -> Option<Exact> {
    let (int, frac) = s.split_once('.').unwrap_or((s, ""));
    if int.is_empty() && frac.is_empty() {
        return None;
    }
    if !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit()) || int.len() + frac.len() > 12 {
        return None;
    }
    let digits = format!("{int}{frac}");
    let num: u64 = digits.parse().ok()?;
    Some(Exact::new(num, 10u64.pow(frac.len() as u32)))
}

/// `a b`, reduced, or `None` past [`MAX_TERM`] squared.
fn mul(a: Exact, b: Exact) -> Option<Exact> {
    let (g1, g2) = (gcd(a.num, b.den).max(1), gcd(b.num, a.den).max(1));
    let num = (a.num / g1).checked_mul(b.num / g2)?;
    let den = (a.den / g2).checked_mul(b.den / g1)?;
    Some(Exact::new(num, den))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_fractions_and_percentages_are_exact() {
        let p = |s| Exact::parse("ratio", s, true, false).unwrap();
        assert_eq!(p("4"), Exact::new(4, 1));
        assert_eq!(p("3.95"), Exact::new(79, 20));
        assert_eq!(p("51/13"), Exact::new(51, 13));
        assert_eq!(p("1%"), Exact::new(1, 100));
        assert_eq!(p("0.01"), Exact::new(1, 100));
        assert_eq!(p("0.5%"), Exact::new(1, 200));
        assert_eq!(p(".5"), Exact::new(1, 2));
        assert_eq!(Exact::new(79, 20).to_string(), "79/20");
        for bad in [
            "",
            "-4",
            "1e3",
            "4/0",
            "abc",
            "0",
            "1234567890123",
            "1%%",
            "4 4",
        ] {
            let e = Exact::parse("ratio", bad, true, false).unwrap_err();
            assert!(e.to_string().starts_with("invalid ratio"), "{bad}: {e}");
        }
        assert!(Exact::parse("ratio", "1%", false, false).is_err());
        assert_eq!(
            Exact::parse("ratio-tol", "0", true, true).unwrap(),
            Exact::new(0, 1)
        );
    }
}

//! Grid axes from the command line: `START:END:N` (N evenly spaced values, both ends included),
//! a single value, or `full:N` (N phases over the complete phasing range `[0, g/z2)`, end
//! excluded because it is the same system as 0; docs/model.md section 2.2).

use std::str::FromStr;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::phase::MAX_PHASE_MAGNITUDE;

/// Largest number of values one axis may have.
pub const MAX_AXIS_POINTS: usize = 1_000_000;

/// The count a message suggests for a range written without one (`A:B`).
const DEFAULT_HINT_POINTS: usize = 21;

/// One axis of a sweep grid as the user wrote it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Axis {
    /// `n` values from `start` to `end`, both included (`n = 1` needs `start == end`).
    Linear { start: f64, end: f64, points: usize },
    /// `n` values `i range / n`, `i = 0..n`, over the complete phasing range.
    Full { points: usize },
}

impl Axis {
    /// Number of values.
    pub fn len(&self) -> usize {
        match *self {
            Axis::Linear { points, .. } | Axis::Full { points } => points,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values; `full_range` is the phasing range `g/z2` that `full:N` spans.
    pub fn values(&self, full_range: f64) -> Vec<f64> {
        match *self {
            Axis::Linear { start, end, points } => {
                if points == 1 {
                    return vec![start];
                }
                let span = end - start;
                (0..points)
                    .map(|i| {
                        if i + 1 == points {
                            end
                        } else {
                            tidy(start + span * i as f64 / (points - 1) as f64)
                        }
                    })
                    .collect()
            }
            Axis::Full { points } => (0..points)
                .map(|i| full_range * i as f64 / points as f64)
                .collect(),
        }
    }

    /// Parse an Omega axis: like [`parse_axis`], and every value must be > 0; `full:N` is refused.
    pub fn parse_omega(text: &str) -> Result<Axis> {
        Axis::parse_speed("omega", text)
    }

    /// Parse a speed axis for the option `name` (`omega`, `rpm`, `mesh-hz`): like
    /// [`parse_axis`], every value > 0, `full:N` refused.
    pub fn parse_speed(name: &str, text: &str) -> Result<Axis> {
        let axis = parse_axis(name, text, false)?;
        if let Axis::Linear { start, end, .. } = axis
            && (start <= 0.0 || end <= 0.0)
        {
            return Err(Error::invalid(
                name,
                format!("'{text}'"),
                match name {
                    "rpm" => "the speed must be > 0 everywhere (e.g. --rpm 1000:6000:51)",
                    "mesh-hz" => "the speed must be > 0 everywhere (e.g. --mesh-hz 200:1200:51)",
                    _ => "the speed must be > 0 everywhere (e.g. --omega 0.1:2.5:121)",
                },
            ));
        }
        Ok(axis)
    }

    /// Parse a phase axis: `START:END:N`, a single value, or `full:N`.
    pub fn parse_phase(text: &str) -> Result<Axis> {
        parse_axis("phase", text, true)
    }
}

/// `x` rounded to 12 significant digits, so `0.5:1.2:36` gives 0.68 rather than 0.6799999999999999.
fn tidy(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// Parse `START:END:N`, `VALUE` or (when `allow_full`) `full:N` for the parameter `name`.
pub fn parse_axis(name: &str, text: &str, allow_full: bool) -> Result<Axis> {
    let shapes = if allow_full {
        "START:END:N (N evenly spaced values, both ends included), a single value, or full:N (N phases over the complete phasing range)"
    } else {
        "START:END:N (N evenly spaced values, both ends included) or a single value"
    };
    let bad = |why: &str| {
        Error::invalid(
            name,
            format!("'{text}'"),
            &format!("{why}; allowed: {shapes}"),
        )
    };
    // numbers without spaces, the one rule of every numeric option
    let parts: Vec<&str> = text.split(':').collect();
    let number = |s: &str, what: &str| -> Result<f64> {
        let v = f64::from_str(s).map_err(|_| {
            bad(&format!(
                "{what} '{s}' is not a number (write numbers without spaces)"
            ))
        })?;
        if !v.is_finite() {
            Err(bad(&format!("{what} '{s}' is not finite")))
        } else if allow_full && v.abs() > MAX_PHASE_MAGNITUDE {
            Err(bad(&format!(
                "{what} {s} is larger than {} mesh cycles and loses its fraction in double \
                 precision (phases are periodic: give it within one cycle)",
                crate::numfmt::num(MAX_PHASE_MAGNITUDE)
            )))
        } else {
            Ok(v)
        }
    };
    let count = |s: &str| -> Result<usize> {
        let n = usize::from_str(s)
            .map_err(|_| bad(&format!("the point count '{s}' is not a whole number")))?;
        if n == 0 {
            return Err(bad("the point count must be at least 1"));
        }
        if n > MAX_AXIS_POINTS {
            return Err(bad(&format!(
                "the point count {n} exceeds {MAX_AXIS_POINTS}"
            )));
        }
        Ok(n)
    };
    match parts.as_slice() {
        [v] => {
            let v = number(v, "the value")?;
            Ok(Axis::Linear {
                start: v,
                end: v,
                points: 1,
            })
        }
        [f, n] if f.eq_ignore_ascii_case("full") => {
            if !allow_full {
                return Err(bad("'full' is only meaningful for the phase"));
            }
            Ok(Axis::Full { points: count(n)? })
        }
        [a, b, n] => {
            let start = number(a, "the start")?;
            let end = number(b, "the end")?;
            let points = count(n)?;
            if points == 1 && start != end {
                return Err(bad(
                    "one point needs START == END (or write a single value)",
                ));
            }
            if points > 1 && end <= start {
                return Err(bad(&format!(
                    "the end {} must be greater than the start {} (the sweep direction is the continuation's, not the range's)",
                    crate::numfmt::num(end),
                    crate::numfmt::num(start)
                )));
            }
            Ok(Axis::Linear { start, end, points })
        }
        // `A:B` names a range without its count: say exactly what to add rather than guess
        // a density (every range option takes the same three fields)
        [a, b] if number(a, "the start").is_ok() && number(b, "the end").is_ok() => Err(bad(
            &format!("the point count is missing: add ':N', e.g. '{a}:{b}:{DEFAULT_HINT_POINTS}'"),
        )),
        _ => Err(bad("wrong number of ':'-separated fields")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_axis_includes_both_ends_with_even_steps() {
        let a = Axis::parse_omega("0.1:2.5:121").unwrap();
        let v = a.values(0.0);
        assert_eq!(v.len(), 121);
        assert_eq!(v[0], 0.1);
        assert_eq!(v[120], 2.5);
        assert!((v[1] - 0.12).abs() < 1e-12);
    }

    #[test]
    fn full_axis_excludes_the_periodic_end() {
        let v = Axis::parse_phase("full:4").unwrap().values(0.5);
        assert_eq!(v, vec![0.0, 0.125, 0.25, 0.375]);
    }

    #[test]
    fn single_value_is_one_point() {
        assert_eq!(Axis::parse_phase("0.2").unwrap().values(0.5), vec![0.2]);
    }

    #[test]
    fn malformed_ranges_name_the_parameter() {
        for bad in [
            "0.5:0.1:10",
            "0.1:0.5:0",
            "a:1:3",
            "0.1:1:x",
            "0.1:1",
            "1:2:3:4",
            "0:1:2.5",
            "nan:1:3",
            "0.1:0.2:1",
        ] {
            let e = Axis::parse_omega(bad).unwrap_err().to_string();
            assert!(e.starts_with("invalid omega"), "{bad}: {e}");
        }
        assert!(Axis::parse_omega("full:10").is_err());
        let e = Axis::parse_omega("0.6:0.8").unwrap_err().to_string();
        assert!(e.contains("add ':N', e.g. '0.6:0.8:21'"), "{e}");
        assert!(Axis::parse_omega("0:1:5").is_err());
        assert!(Axis::parse_omega("-1").is_err());
        assert!(Axis::parse_phase("full:0").is_err());
        assert!(Axis::parse_phase("full:3").is_ok());
    }
}

//! Numbers in messages: plain decimals for everyday magnitudes, exponent form for the rest,
//! so `1e300` reads `1e300` and not 301 digits.

/// `x` for a message, to six significant digits: a plain decimal for `1e-4 <= |x| < 1e9`
/// (`0.05`, `2990`), exponent form otherwise (`1e300`, `2.5e-7`); `0`, `NaN`, `inf` and
/// `-inf` as themselves.
pub fn num(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    // the nearest double to the six-digit decimal prints as at most six digits
    let x: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    if (1e-4..1e9).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A value already written out: a plain decimal that is long (over 16 characters, what `{}`
/// makes of a computed or very large float) or outside `1e-4..1e9` is rewritten by [`num`];
/// anything else (short decimals as typed, words, lists) is kept as it is.
pub fn tidy(text: &str) -> String {
    let plain = !text.is_empty()
        && text
            .bytes()
            .all(|b| b.is_ascii_digit() || b == b'.' || b == b'-');
    match text.parse::<f64>() {
        Ok(x) if plain && (text.len() > 16 || (x != 0.0 && !(1e-4..1e9).contains(&x.abs()))) => {
            num(x)
        }
        _ => text.to_string(),
    }
}

/// `90 s`, `12.5 min`, `3.2 h`, `4.1 days`, `2.3e12 days`; `an unbounded time` when not finite.
pub fn human_duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        "an unbounded time".to_string()
    } else if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 2.0 * 86400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else if seconds < 1e4 * 86400.0 {
        format!("{:.1} days", seconds / 86400.0)
    } else {
        format!("{:.1e} days", seconds / 86400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extremes_use_the_exponent_form() {
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(-1e-300), "-1e-300");
        assert_eq!(num(2.5e-7), "2.5e-7");
        assert_eq!(num(0.8), "0.8");
        assert_eq!(num(400.0), "400");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(num(f64::NEG_INFINITY), "-inf");
        assert_eq!(tidy(&1e300.to_string()), "1e300");
        assert_eq!(tidy(&1e-300.to_string()), "1e-300");
        assert_eq!(num(2989.9961245541767), "2990");
        assert_eq!(num(156496.57968199052), "156497");
        assert_eq!(num(1.0724127681384404e301), "1.07241e301");
        assert_eq!(tidy("0.0000000001"), "1e-10");
        assert_eq!(tidy("0.05"), "0.05");
        assert_eq!(tidy("0.30000000000000004"), "0.3");
        assert_eq!(tidy("4000000000"), "4e9");
        assert_eq!(tidy("[12, 24]"), "[12, 24]");
        assert_eq!(tidy("exact"), "exact");
        assert_eq!(human_duration(90.0), "90 s");
        assert_eq!(human_duration(1e300), "1.2e295 days");
        assert_eq!(human_duration(f64::INFINITY), "an unbounded time");
    }
}

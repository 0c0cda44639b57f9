//! One spelling per enum value. strum derives each value's name (`Display`, `IntoStaticStr`)
//! from the variant; [`spelled!`] parses the same names back, with an error that names the
//! parameter and the allowed values, and lets serde read and write them (so the CLI, JSON, CSV,
//! TOML and the dashboard cannot disagree).

use strum::VariantArray;

/// `"a, b, c"`: the spellings of every value of `T`, in declaration order.
pub(crate) fn allowed<T>() -> String
where
    T: VariantArray + Copy + Into<&'static str>,
{
    let names: Vec<&str> = T::VARIANTS.iter().map(|&v| v.into()).collect();
    names.join(", ")
}

/// The value of `T` spelled `s`, or "unknown `what` 's' (allowed: a, b)".
pub(crate) fn parse<T>(what: &str, s: &str) -> Result<T, String>
where
    T: VariantArray + Copy + Into<&'static str>,
{
    T::VARIANTS
        .iter()
        .copied()
        .find(|&v| v.into() == s)
        .ok_or_else(|| format!("unknown {what} '{s}' (allowed: {})", allowed::<T>()))
}

/// An enum whose values are spelled by their strum names everywhere.
///
/// ```text
/// spelled! {
///     /// Which way a sweep goes.
///     #[derive(Debug, Clone, Copy, PartialEq, Eq)]
///     #[strum(serialize_all = "lowercase")]
///     pub enum Way for "way" {
///         Up,
///         Down,
///     }
/// }
/// ```
///
/// defines the enum as written, deriving besides strum's `Display`, `IntoStaticStr` and
/// `VariantArray` and serde's `Serialize` and `Deserialize` (through the names:
/// `#[serde(into = "&'static str", try_from = "String")]`), and implements `FromStr` and
/// `TryFrom<String>` by [`parse`]: `"way"` names the parameter in the error, as in
/// "unknown way 'left' (allowed: up, down)".
///
/// `spelled!(Type, "what")` implements only `FromStr` and `TryFrom<String>`, for an enum that
/// derives the rest itself.
macro_rules! spelled {
    (
        $(#[$attr:meta])*
        $vis:vis enum $t:ident for $what:literal { $($variants:tt)* }
    ) => {
        #[derive(
            ::serde::Serialize,
            ::serde::Deserialize,
            ::strum::Display,
            ::strum::IntoStaticStr,
            ::strum::VariantArray,
        )]
        #[serde(into = "&'static str", try_from = "String")]
        $(#[$attr])*
        $vis enum $t { $($variants)* }

        $crate::spelling::spelled!($t, $what);
    };
    ($t:ty, $what:literal) => {
        impl std::str::FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> std::result::Result<Self, String> {
                $crate::spelling::parse($what, s)
            }
        }

        impl TryFrom<String> for $t {
            type Error = String;
            fn try_from(s: String) -> std::result::Result<Self, String> {
                s.parse()
            }
        }
    };
}
pub(crate) use spelled;

#[cfg(test)]
mod tests {
    use std::fmt::Display;
    use std::str::FromStr;

    use serde::Serialize;
    use serde::de::DeserializeOwned;
    use strum::VariantArray;

    use crate::measure::{Impact, Verdict};
    use crate::orbit::Critical;
    use crate::params::ContactRatioMode;
    use crate::solve::{Engine, RmsMethod, Steady};
    use crate::steady::SteadyPath;
    use crate::stiffness::{StiffnessMethod, Tvms};
    use crate::sweep::{Continuation, Direction};

    /// Every value reads back from its name, in text, JSON and TOML alike.
    fn round_trips<T>(names: &[&str])
    where
        T: VariantArray
            + Copy
            + PartialEq
            + std::fmt::Debug
            + Display
            + Into<&'static str>
            + FromStr<Err = String>
            + Serialize
            + DeserializeOwned,
    {
        let got: Vec<&str> = T::VARIANTS.iter().map(|&v| v.into()).collect();
        assert_eq!(got, names);
        for &v in T::VARIANTS {
            let name: &str = v.into();
            assert_eq!(v.to_string(), name);
            assert_eq!(name.parse::<T>(), Ok(v));
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("\"{name}\""));
            assert_eq!(
                serde_json::from_str::<T>(&format!("\"{name}\"")).unwrap(),
                v
            );
        }
    }

    #[test]
    fn every_value_has_one_spelling() {
        round_trips::<Engine>(&["exact", "rk"]);
        round_trips::<RmsMethod>(&["sampled", "exact"]);
        round_trips::<ContactRatioMode>(&["paper", "capped"]);
        round_trips::<Direction>(&["independent", "up", "down"]);
        round_trips::<Continuation>(&["up", "down", "both"]);
        round_trips::<StiffnessMethod>(&["iso6336", "ishikawa", "energy"]);
        round_trips::<Tvms>(&["rect", "curve"]);
        round_trips::<Impact>(&["none", "single-sided", "double-sided"]);
        round_trips::<Verdict>(&[
            "periodic",
            "not-settled",
            "not-periodic",
            "undetermined",
            "diverged",
        ]);
        round_trips::<Critical>(&["none", "fold", "period-doubling", "neimark-sacker"]);
        round_trips::<Steady>(&["march", "shoot", "auto"]);
        round_trips::<SteadyPath>(&["march", "shoot", "auto-shoot", "auto-march"]);
    }

    #[test]
    fn unknown_values_name_the_parameter_and_the_allowed_ones() {
        let err = "euler".parse::<Engine>().unwrap_err();
        assert_eq!(err, "unknown engine 'euler' (allowed: exact, rk)");
        let err = "Paper".parse::<ContactRatioMode>().unwrap_err();
        assert_eq!(
            err,
            "unknown contact-ratio mode 'Paper' (allowed: paper, capped)"
        );
        let err = serde_json::from_str::<Continuation>("\"sideways\"").unwrap_err();
        assert!(
            err.to_string()
                .contains("unknown continuation 'sideways' (allowed: up, down, both)"),
            "{err}"
        );
    }
}

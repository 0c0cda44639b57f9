//! A parameter given once for every stage (or intermediate shaft) or once for each.
//!
//! TOML `zeta_m = 0.05` holds for every stage, `zeta_m = [0.05, 0.03, 0.04]` gives one value per
//! stage; a list of equal values is the single value and is written back as it, so a uniform
//! train's preset, run record and outputs read as they did when the key was a single number.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{Error, Result, require_range};
use crate::stage::{PerShaft, PerStage};

/// What a [`Spread`] has one value of: a stage or an intermediate shaft.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Each {
    Stage,
    Shaft,
}

impl Each {
    /// How many a train of `stages` has.
    pub fn count(self, stages: usize) -> usize {
        match self {
            Each::Stage => stages,
            Each::Shaft => stages.saturating_sub(1),
        }
    }

    /// The name of item `i` (0-based) as people read it: "stage II", "shaft 2".
    pub fn name(self, i: usize) -> String {
        match self {
            Each::Stage => format!("stage {}", crate::stage::Stage::at(i)),
            Each::Shaft => format!("shaft {}", i + 1),
        }
    }
}

/// One value for all, or one value each in order (never empty; all equal means one value).
#[derive(Debug, Clone, PartialEq)]
pub struct Spread(Vec<f64>);

impl Spread {
    /// `value` for every stage or shaft.
    pub fn all(value: f64) -> Self {
        Spread(vec![value])
    }

    /// One value each (a single value, or all equal, is [`Spread::all`]); `None` when empty.
    pub fn each(values: Vec<f64>) -> Option<Self> {
        let first = *values.first()?;
        // bit equality: a list that differs in any value stays a list
        if values.iter().all(|v| v.to_bits() == first.to_bits()) {
            Some(Spread::all(first))
        } else {
            Some(Spread(values))
        }
    }

    /// True when one value holds for all.
    pub fn is_uniform(&self) -> bool {
        self.0.len() == 1
    }

    /// The values as given: one, or one each.
    pub fn values(&self) -> &[f64] {
        &self.0
    }

    /// The value of item `i` (0-based stage or shaft).
    pub fn at(&self, i: usize) -> f64 {
        if self.is_uniform() {
            self.0[0]
        } else {
            self.0[i]
        }
    }

    /// The first item's value (stage I's, or shaft 1's).
    pub fn first(&self) -> f64 {
        self.0[0]
    }

    /// One value per stage of a train of `stages`.
    pub fn per_stage(&self, stages: usize) -> PerStage<f64> {
        PerStage::from_fn(stages, |s| self.at(s.index()))
    }

    /// One value per intermediate shaft of a train of `stages`.
    pub fn per_shaft(&self, stages: usize) -> PerShaft<f64> {
        PerShaft::from_fn(stages, |s| self.at(s.index()))
    }

    /// Refuse a list that is not one value per `each` of a train of `stages`, naming `key` and
    /// the count expected.
    pub fn require_count(&self, key: &str, each: Each, stages: usize) -> Result<()> {
        let (len, count) = (self.0.len(), each.count(stages));
        if self.is_uniform() || len == count {
            return Ok(());
        }
        let allowed = match (each, count) {
            (Each::Shaft, 0) => {
                "a single gear pair has no intermediate shaft: give one value".to_string()
            }
            (Each::Stage, _) => format!(
                "give one value for all stages or one per stage ({count} for {stages} stages)"
            ),
            (Each::Shaft, _) => format!(
                "give one value for all shafts or one per intermediate shaft ({count} for \
                 {stages} stages)"
            ),
        };
        Err(Error::invalid(key, format!("{len} values"), &allowed))
    }

    /// Check every value lies in `[lo, hi]` (`unit` after the bound): a single value under
    /// `key`, a list under `key (stage II)` and so on.
    pub fn require_range(&self, key: &str, each: Each, lo: f64, hi: f64, unit: &str) -> Result<()> {
        if self.is_uniform() {
            return require_range(key, self.0[0], lo, hi, unit);
        }
        for (i, &v) in self.0.iter().enumerate() {
            require_range(&format!("{key} ({})", each.name(i)), v, lo, hi, unit)?;
        }
        Ok(())
    }

    /// The names and values to check one by one: `(key, value)`, or `(key (stage II), value)`
    /// per item of a list.
    pub fn named(&self, key: &str, each: Each) -> Vec<(String, f64)> {
        if self.is_uniform() {
            return vec![(key.to_string(), self.0[0])];
        }
        let named = |(i, &v): (usize, &f64)| (format!("{key} ({})", each.name(i)), v);
        self.0.iter().enumerate().map(named).collect()
    }
}

impl From<f64> for Spread {
    fn from(value: f64) -> Self {
        Spread::all(value)
    }
}

impl Serialize for Spread {
    /// The single value when all are equal, else the list.
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        if self.is_uniform() {
            s.serialize_f64(self.0[0])
        } else {
            self.0.serialize(s)
        }
    }
}

impl<'de> Deserialize<'de> for Spread {
    /// A number, or a non-empty list of numbers.
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum OneOrList {
            One(f64),
            List(Vec<f64>),
        }
        let items = match OneOrList::deserialize(d).map_err(|_| {
            serde::de::Error::custom(
                "expected a number, or a list of one number per stage (or shaft)",
            )
        })? {
            OneOrList::One(v) => vec![v],
            OneOrList::List(v) => v,
        };
        Spread::each(items).ok_or_else(|| {
            serde::de::Error::custom(
                "an empty list (allowed: a number, or one number per stage or shaft)",
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_of_equal_values_is_the_single_value() {
        let v = Spread::each(vec![0.05, 0.05, 0.05]).unwrap();
        assert_eq!(v, Spread::all(0.05));
        assert_eq!(serde_json::to_string(&v).unwrap(), "0.05");
        let list = Spread::each(vec![0.05, 0.03]).unwrap();
        assert_eq!(serde_json::to_string(&list).unwrap(), "[0.05,0.03]");
        assert_eq!(list.per_stage(2), [0.05, 0.03]);
        assert_eq!(Spread::all(0.02).per_shaft(3).as_slice(), [0.02, 0.02]);
        assert!(Spread::each(vec![]).is_none());
        assert!(serde_json::from_str::<Spread>("[]").is_err());
        assert_eq!(
            serde_json::from_str::<Spread>("0.5").unwrap(),
            Spread::all(0.5)
        );
    }

    #[test]
    fn a_list_of_the_wrong_length_is_refused_with_the_count_expected() {
        let list = Spread::each(vec![0.05, 0.03]).unwrap();
        let e = list.require_count("zeta_m", Each::Stage, 3).unwrap_err();
        assert!(e.to_string().contains("zeta_m") && e.to_string().contains("3 for 3 stages"));
        let e = list
            .require_count("shaft_length_mm", Each::Shaft, 4)
            .unwrap_err();
        assert!(e.to_string().contains("3 for 4 stages"), "{e}");
        assert!(
            list.require_count("shaft_length_mm", Each::Shaft, 3)
                .is_ok()
        );
        assert!(
            Spread::all(1.0)
                .require_count("zeta_s", Each::Shaft, 1)
                .is_ok()
        );
    }
}

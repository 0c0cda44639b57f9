//! Stages and shafts of a train, and the containers of what each one has.
//!
//! Stage `i = 1..n` meshes gear `2i - 1` (its driver) with gear `2i` (driven); intermediate
//! shaft `i = 1..n-1` carries gears `2i` and `2i + 1`. In the dimensionless coordinates
//! (docs/model.md section 4) the mesh of stage `i` is `u_{2i-1}` and the twist of shaft `i` is
//! `u_{2i}`. A [`Stage`] and a [`Shaft`] are 0-based inside and numbered from 1 (stage I, II,
//! ...) where people read them; [`PerStage`] and [`PerShaft`] hold one item each, in order, for
//! a train of 1 to [`MAX_STAGES`] stages (the count is the gear set's, known at run time).

use std::fmt;
use std::ops::{Index, IndexMut};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The most stages a train may have.
pub const MAX_STAGES: usize = 4;

/// Roman numerals of the stages, as the paper names them.
const ROMAN: [&str; MAX_STAGES] = ["I", "II", "III", "IV"];

/// One stage of the train (0-based inside; [`Stage::number`] is the 1-based one people read).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Stage(usize);

impl Stage {
    /// The first stage, whose mesh frequency and backlash make the model dimensionless.
    pub const I: Stage = Stage(0);
    /// The second stage.
    pub const II: Stage = Stage(1);

    /// The stage at 0-based position `index` (below [`MAX_STAGES`]).
    pub const fn at(index: usize) -> Stage {
        assert!(index < MAX_STAGES, "a train has at most MAX_STAGES stages");
        Stage(index)
    }

    /// The stage people call `number` (1-based), if there can be one.
    pub fn numbered(number: usize) -> Option<Stage> {
        (1..=MAX_STAGES)
            .contains(&number)
            .then(|| Stage(number - 1))
    }

    /// 0-based position.
    pub const fn index(self) -> usize {
        self.0
    }

    /// 1-based number, as in "stage 2" and the gear numbers.
    pub const fn number(self) -> usize {
        self.0 + 1
    }

    /// "I", "II", ...
    pub fn roman(self) -> &'static str {
        ROMAN[self.0]
    }

    /// The 1-based numbers of its gears: `2i - 1` drives `2i`.
    pub const fn gears(self) -> Pair<usize> {
        Pair {
            driver: 2 * self.0 + 1,
            driven: 2 * self.0 + 2,
        }
    }

    /// The 1-based index `k` of its mesh coordinate `u_k` (`u1`, `u3`, `u5`, ...).
    pub const fn mesh_coordinate(self) -> usize {
        2 * self.0 + 1
    }

    /// The output key of a value of this stage's mesh coordinate: `{prefix}u{k}{suffix}`, e.g.
    /// `rms_u1_dot` for stage I's RMS mesh velocity (the JSON and CSV keys).
    pub fn mesh_key(self, prefix: &str, suffix: &str) -> String {
        format!("{prefix}u{}{suffix}", self.mesh_coordinate())
    }

    /// The intermediate shaft after this stage, in a train of `stages`.
    pub fn shaft_after(self, stages: usize) -> Option<Shaft> {
        (self.0 + 1 < stages).then_some(Shaft(self.0))
    }
}

impl fmt::Display for Stage {
    /// The Roman numeral: "stage {s}" reads "stage II".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.roman())
    }
}

impl Serialize for Stage {
    /// By its number, 1 for stage I.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(self.number() as u64)
    }
}

impl<'de> Deserialize<'de> for Stage {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let n = u64::deserialize(d)?;
        Stage::numbered(n as usize).ok_or_else(|| {
            serde::de::Error::invalid_value(
                serde::de::Unexpected::Unsigned(n),
                &"a stage number from 1 to 4",
            )
        })
    }
}

impl Serialize for Shaft {
    /// By its number, 1 for the shaft after stage I.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(self.number() as u64)
    }
}

/// An intermediate shaft (0-based inside): shaft `i` (1-based) carries gears `2i` and `2i + 1`,
/// the driven gear of stage `i` and the driver of stage `i + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shaft(usize);

impl Shaft {
    /// The shaft between stages I and II.
    pub const FIRST: Shaft = Shaft(0);

    /// The shaft at 0-based position `index`.
    pub const fn at(index: usize) -> Shaft {
        assert!(
            index + 1 < MAX_STAGES,
            "a train has at most MAX_STAGES - 1 shafts"
        );
        Shaft(index)
    }

    pub const fn index(self) -> usize {
        self.0
    }

    /// 1-based number.
    pub const fn number(self) -> usize {
        self.0 + 1
    }

    /// The 1-based index `k` of its twist coordinate `u_k` (`u2`, `u4`, ...).
    pub const fn twist_coordinate(self) -> usize {
        2 * self.0 + 2
    }

    /// The stages it joins: the one it is driven by and the one it drives.
    pub const fn stages(self) -> (Stage, Stage) {
        (Stage(self.0), Stage(self.0 + 1))
    }
}

/// What the two gears of one stage have: the driver's and the driven gear's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Pair<T> {
    pub driver: T,
    pub driven: T,
}

impl<T> Pair<T> {
    pub const fn new(driver: T, driven: T) -> Self {
        Pair { driver, driven }
    }

    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Pair<U> {
        Pair {
            driver: f(self.driver),
            driven: f(self.driven),
        }
    }

    /// `[driver, driven]`.
    pub fn to_array(self) -> [T; 2] {
        [self.driver, self.driven]
    }
}

/// One item per stage, in stage order, for a train of 1 to [`MAX_STAGES`] stages; indexed by
/// [`Stage`] (and by 0-based position, for loops over positions such as the engines' arrays).
/// Serialized as a list in stage order.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct PerStage<T>(Vec<T>);

/// One item per intermediate shaft (a train of `n` stages has `n - 1`), in order, indexed by
/// [`Shaft`]. Serialized as a list.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct PerShaft<T>(Vec<T>);

/// Why a list cannot be one item per stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StageCountError(pub usize);

impl fmt::Display for StageCountError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} items, need one per stage (1 to {MAX_STAGES} stages)",
            self.0
        )
    }
}

impl std::error::Error for StageCountError {}

impl<T> PerStage<T> {
    /// `f(stage)` for each of `stages` stages (1 to [`MAX_STAGES`]).
    pub fn from_fn(stages: usize, f: impl FnMut(Stage) -> T) -> Self {
        assert!(
            (1..=MAX_STAGES).contains(&stages),
            "a train has 1 to MAX_STAGES stages"
        );
        PerStage((0..stages).map(Stage).map(f).collect())
    }

    /// `value` for every one of `stages` stages.
    pub fn splat(stages: usize, value: T) -> Self
    where
        T: Clone,
    {
        Self::from_fn(stages, |_| value.clone())
    }

    /// Number of stages.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Never true: a train has at least one stage.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The stages, in order.
    pub fn stages(&self) -> impl ExactSizeIterator<Item = Stage> + use<T> {
        (0..self.0.len()).map(Stage)
    }

    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.0.iter()
    }

    pub fn iter_mut(&mut self) -> std::slice::IterMut<'_, T> {
        self.0.iter_mut()
    }

    /// Each stage with its item.
    pub fn enumerate(&self) -> impl ExactSizeIterator<Item = (Stage, &T)> {
        self.0.iter().enumerate().map(|(i, t)| (Stage(i), t))
    }

    pub fn as_slice(&self) -> &[T] {
        &self.0
    }

    /// Stage I's item.
    pub fn first(&self) -> &T {
        &self.0[0]
    }

    /// The last stage's item.
    pub fn last(&self) -> &T {
        &self.0[self.0.len() - 1]
    }

    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> PerStage<U> {
        PerStage(self.0.iter().map(f).collect())
    }

    /// `f(stage, item)` per stage.
    pub fn map_stages<U>(&self, mut f: impl FnMut(Stage, &T) -> U) -> PerStage<U> {
        PerStage(self.enumerate().map(|(s, t)| f(s, t)).collect())
    }

    /// Item by item with `other` (of the same stages).
    pub fn zip_with<U, V>(
        &self,
        other: &PerStage<U>,
        mut f: impl FnMut(&T, &U) -> V,
    ) -> PerStage<V> {
        assert_eq!(self.len(), other.len(), "per-stage lists of one train");
        PerStage(self.0.iter().zip(&other.0).map(|(a, b)| f(a, b)).collect())
    }

    pub fn into_vec(self) -> Vec<T> {
        self.0
    }

    /// The items as a fixed array of `N`, for code that is written for `N` stages.
    pub fn to_array<const N: usize>(&self) -> Option<[T; N]>
    where
        T: Clone,
    {
        self.0.clone().try_into().ok()
    }
}

impl<T> PerStage<Pair<T>> {
    /// The gears' items in gear order: `[driver I, driven I, driver II, ...]`.
    pub fn gears(&self) -> impl Iterator<Item = &T> {
        self.0.iter().flat_map(|p| [&p.driver, &p.driven])
    }

    /// The item of the gear at 0-based position `i` in gear order (gear `i + 1`).
    pub fn gear(&self, i: usize) -> &T {
        let pair = &self.0[i / 2];
        if i.is_multiple_of(2) {
            &pair.driver
        } else {
            &pair.driven
        }
    }

    /// [`PerStage::gear`], to change it.
    pub fn gear_mut(&mut self, i: usize) -> &mut T {
        let pair = &mut self.0[i / 2];
        if i.is_multiple_of(2) {
            &mut pair.driver
        } else {
            &mut pair.driven
        }
    }

    /// From gear order (an even count of 2 to `2 MAX_STAGES` items).
    pub fn from_gears(gears: Vec<T>) -> Result<Self, StageCountError> {
        let n = gears.len();
        if !n.is_multiple_of(2) || !(1..=MAX_STAGES).contains(&(n / 2)) {
            return Err(StageCountError(n));
        }
        let mut it = gears.into_iter();
        Ok(PerStage(
            (0..n / 2)
                .map(|_| {
                    let driver = it.next().expect("even count");
                    let driven = it.next().expect("even count");
                    Pair { driver, driven }
                })
                .collect(),
        ))
    }

    /// The intermediate shafts' two gears each: `(driven of stage i, driver of stage i + 1)`.
    pub fn shaft_gears(&self) -> PerShaft<(&T, &T)> {
        PerShaft(
            self.0
                .windows(2)
                .map(|w| (&w[0].driven, &w[1].driver))
                .collect(),
        )
    }
}

impl<T> TryFrom<Vec<T>> for PerStage<T> {
    type Error = StageCountError;

    fn try_from(items: Vec<T>) -> Result<Self, StageCountError> {
        if (1..=MAX_STAGES).contains(&items.len()) {
            Ok(PerStage(items))
        } else {
            Err(StageCountError(items.len()))
        }
    }
}

impl<T, const N: usize> From<[T; N]> for PerStage<T> {
    /// A fixed array of `N` stages (1 to [`MAX_STAGES`]).
    fn from(items: [T; N]) -> Self {
        assert!((1..=MAX_STAGES).contains(&N), "1 to MAX_STAGES stages");
        PerStage(items.into())
    }
}

impl<T: PartialEq, const N: usize> PartialEq<[T; N]> for PerStage<T> {
    fn eq(&self, other: &[T; N]) -> bool {
        self.0.as_slice() == other.as_slice()
    }
}

impl<T> Index<Stage> for PerStage<T> {
    type Output = T;
    fn index(&self, stage: Stage) -> &T {
        &self.0[stage.0]
    }
}

impl<T> IndexMut<Stage> for PerStage<T> {
    fn index_mut(&mut self, stage: Stage) -> &mut T {
        &mut self.0[stage.0]
    }
}

impl<T> Index<usize> for PerStage<T> {
    type Output = T;
    /// By 0-based position.
    fn index(&self, position: usize) -> &T {
        &self.0[position]
    }
}

impl<T> IndexMut<usize> for PerStage<T> {
    fn index_mut(&mut self, position: usize) -> &mut T {
        &mut self.0[position]
    }
}

impl<'a, T> IntoIterator for &'a PerStage<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl<T> IntoIterator for PerStage<T> {
    type Item = T;
    type IntoIter = std::vec::IntoIter<T>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl<T: Serialize> Serialize for PerStage<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for PerStage<T> {
    /// A list of 1 to [`MAX_STAGES`] items.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let items = Vec::<T>::deserialize(d)?;
        let n = items.len();
        PerStage::try_from(items)
            .map_err(|_| serde::de::Error::invalid_length(n, &"one item per stage (1 to 4 stages)"))
    }
}

impl<T> PerShaft<T> {
    /// `f(shaft)` for each of the `stages - 1` shafts of a train of `stages`.
    pub fn from_fn(stages: usize, f: impl FnMut(Shaft) -> T) -> Self {
        assert!(
            (1..=MAX_STAGES).contains(&stages),
            "a train has 1 to MAX_STAGES stages"
        );
        PerShaft((0..stages - 1).map(Shaft).map(f).collect())
    }

    /// Number of shafts.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True for a single pair.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub fn shafts(&self) -> impl ExactSizeIterator<Item = Shaft> + use<T> {
        (0..self.0.len()).map(Shaft)
    }

    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.0.iter()
    }

    pub fn as_slice(&self) -> &[T] {
        &self.0
    }

    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> PerShaft<U> {
        PerShaft(self.0.iter().map(f).collect())
    }
}

impl<T> Index<Shaft> for PerShaft<T> {
    type Output = T;
    fn index(&self, shaft: Shaft) -> &T {
        &self.0[shaft.0]
    }
}

impl<T> IndexMut<Shaft> for PerShaft<T> {
    fn index_mut(&mut self, shaft: Shaft) -> &mut T {
        &mut self.0[shaft.0]
    }
}

impl<T: Serialize> Serialize for PerShaft<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

/// A per-stage list written as one map entry per stage under `key(stage)`: put it in an output
/// struct with `#[serde(flatten)]` to keep keys such as `rms_u1_dot`, `rms_u3_dot`
/// ([`Stage::mesh_key`]) while the data stays one [`PerStage`].
pub struct Keyed<'a, T> {
    values: &'a PerStage<T>,
    key: fn(Stage) -> String,
}

impl<'a, T> Keyed<'a, T> {
    pub fn new(values: &'a PerStage<T>, key: fn(Stage) -> String) -> Self {
        Keyed { values, key }
    }
}

impl<T: Serialize> Serialize for Keyed<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.values.len()))?;
        for (stage, v) in self.values.enumerate() {
            m.serialize_entry(&(self.key)(stage), v)?;
        }
        m.end()
    }
}

/// Serde for a per-stage [`Pair`] list written in gear order, `[z1, z2, z3, z4]` (what presets
/// and JSON hold): `#[serde(with = "crate::stage::gear_order")]`.
pub mod gear_order {
    use super::*;

    pub fn serialize<T: Serialize, S: Serializer>(
        v: &PerStage<Pair<T>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.gears())
    }

    pub fn deserialize<'de, T: Deserialize<'de>, D: Deserializer<'de>>(
        d: D,
    ) -> Result<PerStage<Pair<T>>, D::Error> {
        let items = Vec::<T>::deserialize(d)?;
        let n = items.len();
        PerStage::from_gears(items).map_err(|_| {
            serde::de::Error::invalid_length(
                n,
                &"one value per gear, a driver and a driven gear per stage: an even count of 2 to 8",
            )
        })
    }

    /// The same for an optional key.
    pub mod option {
        use super::*;

        pub fn serialize<T: Serialize, S: Serializer>(
            v: &Option<PerStage<Pair<T>>>,
            s: S,
        ) -> Result<S::Ok, S::Error> {
            match v {
                Some(v) => s.collect_seq(v.gears()),
                None => s.serialize_none(),
            }
        }

        pub fn deserialize<'de, T: Deserialize<'de>, D: Deserializer<'de>>(
            d: D,
        ) -> Result<Option<PerStage<Pair<T>>>, D::Error> {
            super::deserialize(d).map(Some)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stage i meshes gears 2i-1 and 2i and has the mesh coordinate u_{2i-1}; shaft i carries
    /// gears 2i and 2i+1 and has the twist u_{2i} (docs/model.md section 4, n stages).
    #[test]
    fn stages_and_shafts_are_numbered_as_the_model_numbers_them() {
        let iii = Stage::numbered(3).unwrap();
        assert_eq!((iii.index(), iii.number(), iii.roman()), (2, 3, "III"));
        assert_eq!(iii.gears(), Pair::new(5, 6));
        assert_eq!(iii.mesh_coordinate(), 5);
        assert_eq!(Stage::numbered(0), None);
        assert_eq!(Stage::numbered(MAX_STAGES + 1), None);
        let s2 = Shaft::at(1);
        assert_eq!((s2.number(), s2.twist_coordinate()), (2, 4));
        assert_eq!(s2.stages(), (Stage::II, Stage::at(2)));
        assert_eq!(Stage::II.shaft_after(2), None);
        assert_eq!(Stage::I.shaft_after(2), Some(Shaft::FIRST));
        assert_eq!(format!("stage {}", Stage::II), "stage II");
    }

    #[test]
    fn gear_order_round_trips_and_pairs_driver_with_driven() {
        let teeth = PerStage::from_gears(vec![12, 24, 13, 25]).unwrap();
        assert_eq!(teeth[Stage::II], Pair::new(13, 25));
        assert_eq!(teeth.gears().copied().collect::<Vec<_>>(), [12, 24, 13, 25]);
        let shafts = teeth.shaft_gears();
        assert_eq!(shafts.len(), 1);
        assert_eq!(shafts[Shaft::FIRST], (&24, &13));
        assert!(PerStage::from_gears(vec![12, 24, 13]).is_err());
        assert!(PerStage::<Pair<u32>>::from_gears(vec![]).is_err());
        assert!(PerStage::from_gears(vec![12; 10]).is_err());
    }

    #[test]
    fn per_stage_lists_serialize_as_plain_lists() {
        let v = PerStage::from([0.05, 0.04]);
        assert_eq!(serde_json::to_string(&v).unwrap(), "[0.05,0.04]");
        let back: PerStage<f64> = serde_json::from_str("[0.05,0.04]").unwrap();
        assert_eq!(back, v);
        assert!(serde_json::from_str::<PerStage<f64>>("[]").is_err());
        assert!(serde_json::from_str::<PerStage<f64>>("[1,2,3,4,5]").is_err());
        assert_eq!(v.stages().collect::<Vec<_>>(), [Stage::I, Stage::II]);
        assert_eq!(v.map_stages(|s, x| s.number() as f64 * x), [0.05, 0.08]);
    }
}

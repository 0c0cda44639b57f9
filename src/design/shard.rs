//! Deterministic, balanced parts of a search: part `K` of `N` holds the sets whose enumeration
//! index is `K - 1` modulo `N`, so every part has the same number of sets within one and the
//! sets of each part spread over the whole enumeration (neighbouring sets, of similar cost, go to
//! different parts).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Part `index` (from 1) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole search, unsharded.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// The enumeration indices of this part among `total` sets, ascending.
    pub fn members(self, total: usize) -> Vec<usize> {
        (self.index - 1..total).step_by(self.count).collect()
    }

    /// Whether set `index` belongs to this part.
    pub fn holds(self, index: usize) -> bool {
        index % self.count == self.index - 1
    }

    /// The part file's name, `part-K-of-N.jsonl`.
    pub fn file_name(self) -> String {
        format!("part-{}-of-{}.jsonl", self.index, self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Most parts of one search.
pub const MAX_SHARDS: usize = 100_000;

impl std::str::FromStr for Shard {
    type Err = Error;

    /// `K/N` with `1 <= K <= N`.
    fn from_str(text: &str) -> Result<Shard> {
        let bad = |why: &str| {
            Error::invalid(
                "shard",
                format!("'{text}'"),
                &format!("{why}; allowed: K/N with 1 <= K <= N <= {MAX_SHARDS} (part K of N)"),
            )
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("not of the form K/N"))?;
        let whole = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad("K and N must be whole numbers"))
        };
        let (index, count) = (whole(k)?, whole(n)?);
        if count == 0 || count > MAX_SHARDS {
            return Err(bad("N out of range"));
        }
        if index == 0 || index > count {
            return Err(bad(&format!("K = {index} is not a part of {count}")));
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_cover_every_set_once_and_are_balanced() {
        for total in [0, 1, 5, 118, 1000] {
            for count in [1, 2, 3, 7, 16] {
                let mut seen = vec![0; total];
                let mut sizes = Vec::new();
                for index in 1..=count {
                    let s = Shard { index, count };
                    let m = s.members(total);
                    assert!(m.iter().all(|&i| s.holds(i)));
                    sizes.push(m.len());
                    for i in m {
                        seen[i] += 1;
                    }
                }
                assert!(seen.iter().all(|&c| c == 1));
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1, "{total} in {count}: {sizes:?}");
            }
        }
    }

    #[test]
    fn shard_parse_refuses_zero_and_past_the_end() {
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
        for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/3", "1/3/4"] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.starts_with("invalid shard"), "{bad}: {e}");
        }
    }
}

//! Enumerated names (algorithms, planners, statuses, suites): one source for
//! each, the `strum` attributes on its enum. Parsing, printing, the lists in
//! error messages and the JSON formats all go through it.

use strum::IntoEnumIterator;

/// A name that is not one of an enumeration's, with the names it could be.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} \"{given}\"; known: {}", known.join(", "))]
pub struct UnknownName {
    /// What was named: `algorithm`, `planner`, ...
    pub kind: &'static str,
    /// The name given.
    pub given: String,
    /// Every name of the enumeration, in its order.
    pub known: Vec<&'static str>,
}

/// The names of an enumeration, in its order.
pub(crate) fn all<T: IntoEnumIterator + Into<&'static str>>() -> Vec<&'static str> {
    T::iter().map(Into::into).collect()
}

/// The error for `given`, which is none of `T`'s names.
pub(crate) fn unknown<T: IntoEnumIterator + Into<&'static str>>(
    kind: &'static str,
    given: &str,
) -> UnknownName {
    UnknownName {
        kind,
        given: given.to_string(),
        known: all::<T>(),
    }
}

/// Serde for an enumeration through its names (`Display` and `FromStr`), so
/// that files use exactly the names the command line and messages use.
macro_rules! serde_by_name {
    ($t:ty) => {
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(<&'static str>::from(*self))
            }
        }

        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = String::deserialize(d)?;
                text.parse().map_err(serde::de::Error::custom)
            }
        }
    };
}
pub(crate) use serde_by_name;

/// Edit distance counting insertions, deletions, substitutions and swaps of
/// neighbouring characters as one edit each (optimal string alignment).
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

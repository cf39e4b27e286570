//! Unknown keys: a warning, or an error naming the known key it is most
//! likely a typo of (`"requirse"` for `"requires"`), since a misspelt key is
//! otherwise ignored and the problem silently means something else.
//! The known keys are read off the file types' own `Deserialize` (serde's
//! field lists), so they cannot drift from what is accepted.

use serde::de::{self, Deserialize, Visitor};

use crate::names::edit_distance;
use crate::problem::diagnostic::{Diagnostic, JsonPath, Segment};
use crate::problem::file::{
    BoundsSpec, MapObject, ObstacleSpec, ProblemFile, RegionSpec, RobotSpec, SolverSpec,
    SpeciesSpec, TaskSpec,
};

/// A key this close to a known one is taken for a typo of it.
const TYPO_DISTANCE: usize = 2;

/// The diagnostic of an unknown key at `path`.
pub(super) fn unknown_key(path: JsonPath) -> Diagnostic {
    let key = match path.0.last() {
        Some(Segment::Key(k)) => k.clone(),
        _ => String::new(),
    };
    let known = known_keys(&path.0[..path.0.len().saturating_sub(1)]);
    let typo = known
        .iter()
        .map(|&k| (edit_distance(&key, k), k))
        .filter(|&(d, _)| d <= TYPO_DISTANCE)
        .min_by_key(|&(d, _)| d);
    match typo {
        Some((_, k)) => Diagnostic::error(
            path,
            format!("unknown key \"{key}\"; did you mean \"{k}\"?"),
        )
        .help(format!(
            "rename it \"{k}\" (a misspelt key would be ignored)"
        )),
        None => Diagnostic::warning(path, format!("unknown key \"{key}\" is ignored"))
            .help("check the spelling against docs/format.md"),
    }
}

/// The keys an object at `parent` may have (none where it is not one of
/// the file's fixed objects: trait maps and places take any key).
fn known_keys(parent: &[Segment]) -> &'static [&'static str] {
    use Segment::{Index, Key};
    let key = |s: &Segment, name: &str| matches!(s, Key(k) if k == name);
    match parent {
        [] => fields::<ProblemFile>(),
        [s] if key(s, "map") => fields::<MapObject>(),
        [s] if key(s, "solver") => fields::<SolverSpec>(),
        [m, b] if key(m, "map") && key(b, "bounds") => fields::<BoundsSpec>(),
        [m, o, Index(_)] if key(m, "map") && key(o, "obstacles") => fields::<ObstacleSpec>(),
        [m, r, Index(_)] if key(m, "map") && key(r, "regions") => fields::<RegionSpec>(),
        [s, Index(_)] if key(s, "species") => fields::<SpeciesSpec>(),
        [s, Index(_)] if key(s, "robots") => fields::<RobotSpec>(),
        [s, Index(_)] if key(s, "tasks") => fields::<TaskSpec>(),
        _ => &[],
    }
}

/// The field names serde's derive gives `T`, caught as it asks for them.
fn fields<T: for<'de> Deserialize<'de>>() -> &'static [&'static str] {
    let mut catch = FieldCatcher(&[]);
    let _ = T::deserialize(&mut catch);
    catch.0
}

/// A deserializer that records the fields of the struct asked for, then
/// stops.
struct FieldCatcher(&'static [&'static str]);

#[derive(Debug)]
struct Stop;

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stop")
    }
}
impl std::error::Error for Stop {}
impl de::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop
    }
}

impl<'de> de::Deserializer<'de> for &mut FieldCatcher {
    type Error = Stop;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
        Err(Stop)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Stop> {
        self.0 = fields;
        Err(Stop)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_known_keys_are_the_types_fields() {
        assert!(fields::<TaskSpec>().contains(&"requires"));
        assert!(fields::<SolverSpec>().contains(&"improve"));
        assert_eq!(fields::<BoundsSpec>(), ["min", "max"]);
    }
}

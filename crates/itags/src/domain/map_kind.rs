//! The map a generated problem is set on ([`MapKind`]): a generated map or
//! a RoboCup Rescue map file with its scenario ([`RobocupMapFile`]), and
//! the rewriting of a problem's map path to where it is written
//! ([`rebase_map_file`]).

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use crate::problem::file::{MapSpec, ProblemFile};
use crate::world::robocup::{self, RobocupError, RobocupMap};

/// The map a generated problem is set on.
#[derive(Clone, Debug, PartialEq)]
pub enum MapKind {
    /// Random polygon buildings in an open square, as the paper's maps
    /// ([`super::maps::blocks`], defaults, the problem's seed).
    Blocks,
    /// A street grid of building blocks ([`super::maps::city`]).
    City,
    /// A RoboCup Rescue map file and its scenario, referred to by the
    /// problem (`"map": {"file": ..., "format": "robocup-gml"}`).
    Robocup(RobocupMapFile),
}

impl MapKind {
    /// The generated maps by name; a path ending in `.gml` names a RoboCup
    /// map.
    pub const NAMES: &'static [&'static str] = &["blocks", "city"];

    /// `blocks`, `city`, or the path of a RoboCup GML map (ending in `.gml`,
    /// its `scenario.xml` beside it), loaded now with `scale` (default 1).
    /// A scale is only meaningful for a map file.
    pub fn named(text: &str, scale: Option<f64>) -> Result<MapKind, MapKindError> {
        let kind = match text {
            "blocks" => MapKind::Blocks,
            "city" => MapKind::City,
            _ if text.ends_with(".gml") => {
                return Ok(MapKind::Robocup(RobocupMapFile::load(
                    text,
                    scale.unwrap_or(1.0),
                )?));
            }
            _ => return Err(MapKindError::Unknown(text.to_string())),
        };
        match scale {
            Some(s) if s != 1.0 => Err(MapKindError::Scale(s, text.to_string())),
            _ => Ok(kind),
        }
    }
}

/// Why a map name does not name a map.
#[derive(Debug, thiserror::Error)]
pub enum MapKindError {
    /// Neither a generated map's name nor a `.gml` path.
    #[error("unknown map \"{0}\"; known: blocks, city, or a RoboCup map PATH.gml")]
    Unknown(String),
    /// A scale was given for a generated map.
    #[error("a scale ({0}) applies to a RoboCup map file, not to the generated map \"{1}\"")]
    Scale(f64, String),
    /// The RoboCup map file (or its scenario) could not be read.
    #[error(transparent)]
    Robocup(#[from] RobocupError),
}

impl std::str::FromStr for MapKind {
    type Err = MapKindError;
    fn from_str(s: &str) -> Result<MapKind, MapKindError> {
        MapKind::named(s, None)
    }
}

/// A RoboCup Rescue GML map with its scenario, loaded once so that every
/// problem generated on it shares the reading.
#[derive(Clone, Debug, PartialEq)]
pub struct RobocupMapFile {
    path: PathBuf,
    scale: f64,
    map: Arc<RobocupMap>,
}

impl RobocupMapFile {
    /// Loads `path` and the `scenario.xml` beside it (see
    /// [`robocup::load`]). Problems refer to the map by this path as given:
    /// relative paths are relative to the current folder until
    /// [`rebase_map_file`] makes them relative to where a problem is written.
    pub fn load(path: impl Into<PathBuf>, scale: f64) -> Result<RobocupMapFile, RobocupError> {
        let path = path.into();
        let map = robocup::load(&path, scale)?;
        Ok(RobocupMapFile {
            path,
            scale,
            map: Arc::new(map),
        })
    }

    /// The map file's path, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The factor its coordinates were multiplied by (1: as in the file).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The map as the problem's validation will read it.
    pub fn map(&self) -> &RobocupMap {
        &self.map
    }
}

/// Rewrites the map file a problem refers to (if any: `file`, or a ROS
/// map's `ros`) so that it is
/// relative to `dir`, the folder the problem is written to: paths in
/// problem files are relative to the problem's folder. The map path is read
/// as it stands now (relative to the current folder, or absolute); `dir`
/// must exist.
///
/// ```
/// use itags::domain::{rebase_map_file, MapKind};
/// use itags::domain::icra2021::Icra2021;
/// let mut file = Icra2021 { map: MapKind::Blocks, ..Icra2021::default() }.generate(1);
/// let before = file.clone();
/// rebase_map_file(&mut file, std::path::Path::new(".")).unwrap();
/// assert_eq!(file, before, "an inline map has no file to rebase");
/// ```
pub fn rebase_map_file(file: &mut ProblemFile, dir: &Path) -> std::io::Result<()> {
    let MapSpec::Object(o) = &mut file.map else {
        return Ok(());
    };
    let Some(map) = o.file.as_mut().or(o.ros.as_mut()) else {
        return Ok(());
    };
    let target = Path::new(map.as_str()).canonicalize()?;
    let base = dir.canonicalize()?;
    let relative = relative_path(&base, &target);
    *map = relative
        .to_str()
        .ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("{} is not valid UTF-8", relative.display()),
            )
        })?
        .to_string();
    Ok(())
}

/// `target` as seen from the folder `base` (both absolute and canonical).
fn relative_path(base: &Path, target: &Path) -> PathBuf {
    let (b, t): (Vec<Component>, Vec<Component>) =
        (base.components().collect(), target.components().collect());
    let common = b.iter().zip(&t).take_while(|(x, y)| x == y).count();
    if common == 0 {
        return target.to_path_buf(); // another root (a Windows drive)
    }
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_and_descend() {
        let rel = relative_path(Path::new("/a/b/out"), Path::new("/a/data/map.gml"));
        assert_eq!(rel, Path::new("../../data/map.gml"));
        let rel = relative_path(Path::new("/a"), Path::new("/a/map.gml"));
        assert_eq!(rel, Path::new("map.gml"));
    }
}

//! Problem generators and map generators.
//!
//! [`icra2021`] is the paper's emergency-response domain, [`emergency`] a
//! richer one of this project's; both are set on a [`MapKind`]: a generated
//! map or a RoboCup Rescue map file with its scenario. [`random`] makes
//! random valid problems for tests and benchmarks, [`maps`] the generated
//! maps.

mod build;
pub mod emergency;
pub mod icra2021;
mod map_kind;
pub mod maps;
pub mod random;
mod sites;

pub use map_kind::{rebase_map_file, MapKind, RobocupMapFile};

use std::ops::RangeInclusive;

use crate::problem::file::ProblemFile;

/// A problem generator chosen by name, as on a command line.
///
/// ```
/// use itags::domain::{Generator, MapKind};
/// let g = Generator::named("emergency", Some(6..=6), None, MapKind::City).unwrap();
/// assert_eq!(g.generate(3).robots.len(), 6);
/// assert!(Generator::named("warehouse", None, None, MapKind::Blocks).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Generator {
    Icra2021(icra2021::Icra2021),
    Emergency(emergency::Emergency),
}

impl Generator {
    pub const NAMES: &'static [&'static str] = &["icra2021", "emergency"];

    /// The domain `name` with its default sizes, save those given.
    pub fn named(
        name: &str,
        robots: Option<RangeInclusive<usize>>,
        tasks: Option<RangeInclusive<usize>>,
        map: MapKind,
    ) -> Result<Generator, String> {
        match name {
            "icra2021" => {
                let d = icra2021::Icra2021::default();
                Ok(Generator::Icra2021(icra2021::Icra2021 {
                    robots: robots.unwrap_or(d.robots),
                    tasks: tasks.unwrap_or(d.tasks),
                    map,
                    ..d
                }))
            }
            "emergency" => {
                let d = emergency::Emergency::default();
                Ok(Generator::Emergency(emergency::Emergency {
                    robots: robots.unwrap_or(d.robots),
                    tasks: tasks.unwrap_or(d.tasks),
                    map,
                }))
            }
            _ => Err(format!(
                "unknown domain \"{name}\"; known: {}",
                Generator::NAMES.join(", ")
            )),
        }
    }

    /// The problem for `seed`.
    pub fn generate(&self, seed: u64) -> ProblemFile {
        match self {
            Generator::Icra2021(g) => g.generate(seed),
            Generator::Emergency(g) => g.generate(seed),
        }
    }
}

//! The emergency-response problems of the ITAGS paper's experiments
//! (Section V), after the facts of the authors' generator.
//!
//! Traits `speed`, `map_class` and `payload`, of which tasks only ever
//! require payload. Three robot types, all starting at the hangar: aerial
//! (speed 50, payload 2.5, flies over buildings), ground (speed 25, payload
//! 5) and utility (speed 37.5, payload 3.75, on the ground). Scenario units:
//! medicine to a survivor (hangar -> survivor, 360 s, payload U(1, 2)); food
//! to a survivor (hangar -> survivor, 300 s, U(3, 4.9)); a hospital survivor
//! (carry the survivor to the hospital, 600 s, U(3, 4.9); medicine hangar ->
//! hospital, 360 s, U(1, 2); both before "healed" at the hospital, 0 s, no
//! requirement); a fire (water hangar -> fire, 600 s, 3.74; supplies
//! hangar -> fire, 600 s, 3.74; repair at the fire, 3600 s, 1.0; water before
//! supplies before repair). The map is a 1000 x 1000 square of polygon
//! buildings ([`super::maps::blocks`]).
//!
//! ```
//! use itags::domain::icra2021::Icra2021;
//! use itags::problem::Problem;
//! let file = Icra2021::default().generate(4);
//! let (p, _) = Problem::from_file(&file, None).unwrap();
//! assert!((6..=12).contains(&p.robots().len()));
//! assert!((12..=45).contains(&p.tasks().len()));
//! ```

use std::ops::RangeInclusive;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::maps::{blocks, city, free_points, BlocksMap, CityMap};
use crate::problem::file::{
    Entries, MapSpec, PointSpec, ProblemFile, RobotSpec, SpeciesSpec, TaskSpec, PROBLEM_FORMAT,
};

/// Sizes of a generated problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Icra2021 {
    pub robots: RangeInclusive<usize>,
    pub tasks: RangeInclusive<usize>,
    pub map: MapKind,
}

/// The generated map a problem is set on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    /// Random polygon buildings in an open square, as the paper's maps.
    Blocks,
    /// A street grid of building blocks.
    City,
}

impl MapKind {
    pub const NAMES: &'static [&'static str] = &["blocks", "city"];
}

impl std::str::FromStr for MapKind {
    type Err = String;
    fn from_str(s: &str) -> Result<MapKind, String> {
        match s {
            "blocks" => Ok(MapKind::Blocks),
            "city" => Ok(MapKind::City),
            _ => Err(format!(
                "unknown map \"{s}\"; known: {}",
                MapKind::NAMES.join(", ")
            )),
        }
    }
}

impl Default for Icra2021 {
    /// The first two experiments: 6-12 robots, 12-45 tasks.
    fn default() -> Self {
        Icra2021 {
            robots: 6..=12,
            tasks: 12..=45,
            map: MapKind::Blocks,
        }
    }
}

impl Icra2021 {
    /// The third experiment: 20 robots and 40 tasks.
    pub fn large() -> Icra2021 {
        Icra2021 {
            robots: 20..=20,
            tasks: 40..=40,
            map: MapKind::Blocks,
        }
    }

    /// The problem for `seed`; the same seed always gives the same problem.
    pub fn generate(&self, seed: u64) -> ProblemFile {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let map = match self.map {
            MapKind::Blocks => blocks(&BlocksMap::default(), seed),
            MapKind::City => city(&CityMap::default(), seed),
        };
        let n_robots = rng.gen_range(self.robots.clone());
        let target = rng.gen_range(self.tasks.clone());
        // Scenario units of 1 or 3 tasks until the target is reached.
        let mut units = Vec::new();
        let mut count = 0;
        while count < target {
            let left = target - count;
            let kind = if left >= 3 {
                rng.gen_range(0..4)
            } else {
                rng.gen_range(0..2)
            };
            count += if kind < 2 { 1 } else { 3 };
            units.push(kind);
        }
        // Places: the hangar, hospitals, and one site per unit.
        let hospitals = 1 + usize::from(units.len() > 6);
        let sites = free_points(
            &map,
            "ground",
            2.0,
            1 + hospitals + units.len(),
            seed ^ 0x51735,
        );
        let mut places = vec![("hangar".to_string(), sites[0])];
        for h in 0..hospitals {
            places.push((format!("hospital-{h}"), sites[1 + h]));
        }
        let mut tasks = Vec::new();
        let mut precedence = Vec::new();
        let payload = |rng: &mut Pcg64Mcg, lo: f64, hi: f64| {
            ((rng.gen_range(lo..hi)) * 100.0).round() / 100.0
        };
        let task = |name: String, duration: f64, need: f64, from: &str, to: &str| TaskSpec {
            name,
            requires: if need > 0.0 {
                Entries(vec![("payload".to_string(), need)])
            } else {
                Entries::default()
            },
            duration,
            from: PointSpec::Place(from.to_string()),
            to: (from != to).then(|| PointSpec::Place(to.to_string())),
        };
        for (i, &kind) in units.iter().enumerate() {
            let site = match kind {
                0..=2 => format!("survivor-{i}"),
                _ => format!("fire-{i}"),
            };
            places.push((site.clone(), sites[1 + hospitals + i]));
            let hospital = format!("hospital-{}", rng.gen_range(0..hospitals));
            match kind {
                0 => tasks.push(task(
                    format!("medicine-{i}"),
                    360.0,
                    payload(&mut rng, 1.0, 2.0),
                    "hangar",
                    &site,
                )),
                1 => tasks.push(task(
                    format!("food-{i}"),
                    300.0,
                    payload(&mut rng, 3.0, 4.9),
                    "hangar",
                    &site,
                )),
                2 => {
                    let (carry, meds, healed) = (
                        format!("carry-{i}"),
                        format!("hospital-meds-{i}"),
                        format!("healed-{i}"),
                    );
                    tasks.push(task(
                        carry.clone(),
                        600.0,
                        payload(&mut rng, 3.0, 4.9),
                        &site,
                        &hospital,
                    ));
                    tasks.push(task(
                        meds.clone(),
                        360.0,
                        payload(&mut rng, 1.0, 2.0),
                        "hangar",
                        &hospital,
                    ));
                    tasks.push(task(healed.clone(), 0.0, 0.0, &hospital, &hospital));
                    precedence.push((carry, healed.clone()));
                    precedence.push((meds, healed));
                }
                _ => {
                    let (water, supplies, repair) = (
                        format!("water-{i}"),
                        format!("supplies-{i}"),
                        format!("repair-{i}"),
                    );
                    tasks.push(task(water.clone(), 600.0, 3.74, "hangar", &site));
                    tasks.push(task(supplies.clone(), 600.0, 3.74, "hangar", &site));
                    tasks.push(task(repair.clone(), 3600.0, 1.0, &site, &site));
                    precedence.push((water, supplies.clone()));
                    precedence.push((supplies, repair));
                }
            }
        }
        let species = vec![
            species("aerial", 50.0, 2.5, 2.0, "air"),
            species("ground", 25.0, 5.0, 1.0, "ground"),
            species("utility", 37.5, 3.75, 1.0, "ground"),
        ];
        // One of each kind first, so every kind is in the team.
        let robots = (0..n_robots)
            .map(|r| {
                let s = if r < 3 { r } else { rng.gen_range(0..3) };
                RobotSpec {
                    name: format!("{}-{r}", species[s].name),
                    species: species[s].name.clone(),
                    at: PointSpec::Place("hangar".to_string()),
                }
            })
            .collect();
        ProblemFile {
            format: PROBLEM_FORMAT.to_string(),
            name: format!("icra2021-{seed}"),
            description: Some(
                "Emergency response after the ITAGS paper's generator (ICRA 2021)".to_string(),
            ),
            traits: vec![
                "speed".to_string(),
                "map_class".to_string(),
                "payload".to_string(),
            ],
            map: MapSpec::Object(map),
            places: Entries(places),
            species,
            robots,
            tasks,
            precedence,
            mutex: Vec::new(),
            solver: None,
        }
    }
}

fn species(name: &str, speed: f64, payload: f64, map_class: f64, space: &str) -> SpeciesSpec {
    SpeciesSpec {
        name: name.to_string(),
        traits: Entries(vec![
            ("speed".to_string(), speed),
            ("map_class".to_string(), map_class),
            ("payload".to_string(), payload),
        ]),
        speed,
        radius: 1.0,
        space: space.to_string(),
    }
}

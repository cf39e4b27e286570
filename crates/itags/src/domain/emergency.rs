//! A richer emergency-response domain of this project's: fires, survivors,
//! medicine and damaged buildings, for a team of five species over five
//! traits.
//!
//! Traits: `water` (tank, t), `medical` (care capacity), `payload` (t),
//! `lift` (crane capacity, t) and `survey` (camera). Species:
//!
//! | species | space | speed m/s | radius m | water | medical | payload | lift | survey |
//! |---|---|---|---|---|---|---|---|---|
//! | `fire-truck` | ground | 12 | 1.5 | 4 | | 1 | | |
//! | `ambulance` | ground | 18 | 1.0 | | 2 | 1 | | |
//! | `crane` | ground | 6 | 1.5 | | | 2 | 5 | |
//! | `supply-truck` | ground | 14 | 1.0 | 1 | 0.5 | 4 | 1 | |
//! | `drone` | air | 25 | 0.5 | | 0.5 | 0.5 | | 1 |
//!
//! Drones fly over buildings (only the paper map's few tall ones block
//! them). The team is a fire truck, an ambulance, a drone, a crane, a supply
//! truck and a second fire truck, then species drawn uniformly; robots start
//! at the depot (at the scenario's agents on a RoboCup map).
//!
//! Task units (`U(a, b)`: uniform, rounded to 1/100; a site of unit `i` is
//! named after it, e.g. `survivor-4`):
//!
//! | unit | tasks (from -> to) | requires | duration s | order |
//! |---|---|---|---|---|
//! | treat | `treat-i` at `survivor-i` | medical U(1, 2) | 600 | |
//! | medicine | `medicine-i` depot -> `shelter-i` | payload U(0.5, 2) | 300 | |
//! | airdrop | `airdrop-i` depot -> `roof-i`, a roof only the air reaches | payload U(0.2, 0.5) | 60 | |
//! | rescue | `stabilise-i` at `survivor-i`; `carry-i` `survivor-i` -> a hospital | medical U(0.5, 1.5); medical 1, payload U(0.5, 1) | 300; 300 | stabilise before carry |
//! | fire | `extinguish-i` at `fire-i`; `inspect-i` there | water U(2, 4), or for a large fire (2 in 5) U(5, 8), more than a truck holds; survey 1 | 900 (large 1800); 120 | extinguish before inspect |
//! | building | `survey-i`, `shutoff-i`, `clear-i`, `rebuild-i` at `damaged-i` | survey 1; payload 1; lift U(3, 6), payload U(1, 3); lift U(1, 3), payload U(2, 5) | 300; 600; 1800; 3600 | survey before clear (rubble) before rebuild; shutoff and clear are mutex (one narrow site) |
//!
//! The first units are a building, a fire and a rescue (while they fit), so
//! that every trait is required; then units are drawn uniformly among those
//! that fit in the tasks left, until the drawn task count is reached
//! exactly. There is one hospital per 8 units (at least 1, at most 3). Every
//! requirement is capped at what the robots that can reach its site
//! provide together (the drones alone for a roof), which matters only for
//! teams of fewer than 6: with the first six robots every range fits.
//!
//! On a RoboCup map the scenario's refuges are the hospitals, civilians the
//! survivors and fires the fires (cycled through when there are more units);
//! the first fire station, ambulance centre or police office (else the
//! first agent) is the depot, agents are the robot starts (cycled), roofs
//! are building roofs, and other sites are sampled on roads.
//!
//! ```
//! use itags::domain::emergency::Emergency;
//! use itags::problem::Problem;
//! let file = Emergency::default().generate(4);
//! assert_eq!(file, Emergency::default().generate(4), "same seed, same problem");
//! let (p, warnings) = Problem::from_file(&file, None).unwrap();
//! assert!(warnings.is_empty());
//! assert!((6..=12).contains(&p.robots().len()));
//! assert!((12..=45).contains(&p.tasks().len()));
//! assert_eq!(p.traits(), ["water", "medical", "payload", "lift", "survey"]);
//! let rubble = p.task_by_name("clear-0").unwrap();
//! let rebuild = p.task_by_name("rebuild-0").unwrap();
//! assert!(p.network().precedes(rubble.index(), rebuild.index()));
//! ```

use std::ops::RangeInclusive;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::build::{Parts, draw_units, problem_file, sizes, species, task, team, uniform};
use super::map_kind::MapKind;
use super::sites::{Layout, SiteKind, layout};
use crate::problem::file::{ProblemFile, RobotSpec, SpeciesSpec, TaskSpec};

/// Sizes of a generated problem and its map.
#[derive(Clone, Debug, PartialEq)]
pub struct Emergency {
    /// The team size is drawn uniformly from this range (non-empty); the
    /// first six robots are the fixed team of the module documentation.
    /// Default 6 to 12.
    pub robots: RangeInclusive<usize>,
    /// The task count is drawn uniformly from this range (non-empty) and
    /// met exactly by the task units. Default 12 to 45.
    pub tasks: RangeInclusive<usize>,
    /// The map the problem is set on; default [`MapKind::Blocks`], the
    /// paper's kind of map.
    pub map: MapKind,
}

impl Default for Emergency {
    /// 6-12 robots, 12-45 tasks, on the paper's kind of map.
    fn default() -> Self {
        Emergency {
            robots: 6..=12,
            tasks: 12..=45,
            map: MapKind::Blocks,
        }
    }
}

const TRAITS: &[&str] = &["water", "medical", "payload", "lift", "survey"];

/// The species table of the module doc: name, space, speed, radius, traits.
type SpeciesRow = (
    &'static str,
    &'static str,
    f64,
    f64,
    &'static [(&'static str, f64)],
);
const SPECIES: [SpeciesRow; 5] = [
    (
        "fire-truck",
        "ground",
        12.0,
        1.5,
        &[("water", 4.0), ("payload", 1.0)],
    ),
    (
        "ambulance",
        "ground",
        18.0,
        1.0,
        &[("medical", 2.0), ("payload", 1.0)],
    ),
    (
        "crane",
        "ground",
        6.0,
        1.5,
        &[("payload", 2.0), ("lift", 5.0)],
    ),
    (
        "supply-truck",
        "ground",
        14.0,
        1.0,
        &[
            ("water", 1.0),
            ("medical", 0.5),
            ("payload", 4.0),
            ("lift", 1.0),
        ],
    ),
    (
        "drone",
        "air",
        25.0,
        0.5,
        &[("medical", 0.5), ("payload", 0.5), ("survey", 1.0)],
    ),
];

/// The first robots' species: fire truck, ambulance, drone, crane, supply
/// truck, fire truck.
const FIRST_TEAM: [usize; 6] = [0, 1, 4, 2, 3, 0];

/// The largest ground radius: ground sites have room for it.
const GROUND_RADIUS: f64 = 1.5;

/// Unit kinds, in ascending size.
const TREAT: usize = 0;
const MEDICINE: usize = 1;
const AIRDROP: usize = 2;
const RESCUE: usize = 3;
const FIRE: usize = 4;
const BUILDING: usize = 5;
const UNIT_SIZES: [usize; 6] = [1, 1, 1, 2, 2, 4];

/// Share of large fires.
const LARGE_FIRE: f64 = 0.4;

impl Emergency {
    /// The problem for `seed`; the same seed always gives the same problem.
    /// On a RoboCup map it can be solved: a problem some task of which the
    /// robots that can reach it cannot meet is drawn again (see
    /// [`REDRAWS`](super::REDRAWS)).
    pub fn generate(&self, seed: u64) -> ProblemFile {
        super::redrawn(&self.map, seed, |s| self.draw(s))
    }

    /// The problem drawn from `seed`, as it comes.
    fn draw(&self, seed: u64) -> ProblemFile {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let (n_robots, target) = sizes(&mut rng, &self.robots, &self.tasks);
        let units = draw_units(&mut rng, target, &UNIT_SIZES, &[BUILDING, FIRE, RESCUE]);
        let sites = unit_sites(&units);
        let hospitals = (1 + units.len() / 8).min(3);
        let layout = layout(&self.map, seed, "depot", hospitals, &sites, GROUND_RADIUS);
        let species = species_table();
        let robots = team(&mut rng, n_robots, &FIRST_TEAM, &species, &layout.starts);
        let cap = Capacity::of(&robots, &species);

        let mut unit_tasks = UnitTasks::new(&cap, &layout);
        for (i, &kind) in units.iter().enumerate() {
            unit_tasks.add(&mut rng, i, kind);
        }
        let UnitTasks {
            tasks,
            precedence,
            mutex,
            ..
        } = unit_tasks;
        let parts = Parts {
            name: format!("emergency-{seed}"),
            description:
                "Emergency response: fires, survivors, medicine and damaged buildings (itags emergency domain)"
                    .to_string(),
            traits: TRAITS,
            species,
            robots,
            tasks,
            precedence,
            mutex,
        };
        problem_file(layout, parts)
    }
}

/// The site of each unit, of the kind its tasks need, named after it.
fn unit_sites(units: &[usize]) -> Vec<(SiteKind, String)> {
    units
        .iter()
        .enumerate()
        .map(|(i, &kind)| match kind {
            TREAT | RESCUE => (SiteKind::Survivor, format!("survivor-{i}")),
            MEDICINE => (SiteKind::Ground, format!("shelter-{i}")),
            AIRDROP => (SiteKind::Roof, format!("roof-{i}")),
            FIRE => (SiteKind::Fire, format!("fire-{i}")),
            _ => (SiteKind::Ground, format!("damaged-{i}")),
        })
        .collect()
}

/// The species of [`SPECIES`] as specs.
fn species_table() -> Vec<SpeciesSpec> {
    SPECIES
        .iter()
        .map(|&(name, space, speed, radius, traits)| species(name, speed, radius, space, traits))
        .collect()
}

/// The tasks, precedence and mutex pairs of the units, added unit by unit.
struct UnitTasks<'a> {
    cap: &'a Capacity,
    depot: &'a str,
    hospitals: &'a [String],
    sites: &'a [String],
    tasks: Vec<TaskSpec>,
    precedence: Vec<(String, String)>,
    mutex: Vec<(String, String)>,
}

impl<'a> UnitTasks<'a> {
    /// No tasks yet, for the units laid out in `layout`.
    fn new(cap: &'a Capacity, layout: &'a Layout) -> UnitTasks<'a> {
        UnitTasks {
            cap,
            depot: layout.depot.as_str(),
            hospitals: &layout.hospitals,
            sites: &layout.sites,
            tasks: Vec::new(),
            precedence: Vec::new(),
            mutex: Vec::new(),
        }
    }

    /// The tasks of unit `i`, of unit kind `kind`, at its site.
    fn add(&mut self, rng: &mut Pcg64Mcg, i: usize, kind: usize) {
        let sites = self.sites;
        let site = sites[i].as_str();
        match kind {
            TREAT => self.treat(rng, i, site),
            MEDICINE => self.medicine(rng, i, site),
            AIRDROP => self.airdrop(rng, i, site),
            RESCUE => self.rescue(rng, i, site),
            FIRE => self.fire(rng, i, site),
            _ => self.building(rng, i, site),
        }
    }

    /// A requirement on the ground, drawn and capped.
    fn need(&self, rng: &mut Pcg64Mcg, t: &str, lo: f64, hi: f64) -> f64 {
        self.cap.ground(t, uniform(rng, lo, hi))
    }

    /// A treat unit: one task at the survivor.
    fn treat(&mut self, rng: &mut Pcg64Mcg, i: usize, site: &str) {
        let medical = self.need(rng, "medical", 1.0, 2.0);
        self.tasks.push(task(
            format!("treat-{i}"),
            600.0,
            &[("medical", medical)],
            site,
            site,
        ));
    }

    /// A medicine unit: a delivery from the depot to the shelter.
    fn medicine(&mut self, rng: &mut Pcg64Mcg, i: usize, site: &str) {
        let payload = self.need(rng, "payload", 0.5, 2.0);
        self.tasks.push(task(
            format!("medicine-{i}"),
            300.0,
            &[("payload", payload)],
            self.depot,
            site,
        ));
    }

    /// An airdrop unit: a delivery from the depot to a roof.
    fn airdrop(&mut self, rng: &mut Pcg64Mcg, i: usize, site: &str) {
        let payload = self.cap.air("payload", uniform(rng, 0.2, 0.5));
        self.tasks.push(task(
            format!("airdrop-{i}"),
            60.0,
            &[("payload", payload)],
            self.depot,
            site,
        ));
    }

    /// A rescue unit: stabilise the survivor, then carry them to a hospital.
    fn rescue(&mut self, rng: &mut Pcg64Mcg, i: usize, site: &str) {
        let stabilise = self.need(rng, "medical", 0.5, 1.5);
        let carry = self.need(rng, "payload", 0.5, 1.0);
        let hospital = &self.hospitals[rng.gen_range(0..self.hospitals.len())];
        let names = (format!("stabilise-{i}"), format!("carry-{i}"));
        self.tasks.push(task(
            names.0.clone(),
            300.0,
            &[("medical", stabilise)],
            site,
            site,
        ));
        self.tasks.push(task(
            names.1.clone(),
            300.0,
            &[
                ("medical", self.cap.ground("medical", 1.0)),
                ("payload", carry),
            ],
            site,
            hospital,
        ));
        self.precedence.push(names);
    }

    /// A fire unit: extinguish the fire, then inspect the site.
    fn fire(&mut self, rng: &mut Pcg64Mcg, i: usize, site: &str) {
        let large = rng.gen_bool(LARGE_FIRE);
        let (water, duration) = if large {
            (self.need(rng, "water", 5.0, 8.0), 1800.0)
        } else {
            (self.need(rng, "water", 2.0, 4.0), 900.0)
        };
        let names = (format!("extinguish-{i}"), format!("inspect-{i}"));
        let survey = [("survey", self.cap.ground("survey", 1.0))];
        self.tasks.push(task(
            names.0.clone(),
            duration,
            &[("water", water)],
            site,
            site,
        ));
        self.tasks
            .push(task(names.1.clone(), 120.0, &survey, site, site));
        self.precedence.push(names);
    }

    /// A building unit: survey, shut off, clear the rubble and rebuild.
    fn building(&mut self, rng: &mut Pcg64Mcg, i: usize, site: &str) {
        let clear = [
            ("lift", self.need(rng, "lift", 3.0, 6.0)),
            ("payload", self.need(rng, "payload", 1.0, 3.0)),
        ];
        let rebuild = [
            ("lift", self.need(rng, "lift", 1.0, 3.0)),
            ("payload", self.need(rng, "payload", 2.0, 5.0)),
        ];
        let [survey, shutoff, rubble, build] =
            ["survey", "shutoff", "clear", "rebuild"].map(|t| format!("{t}-{i}"));
        let survey_need = [("survey", self.cap.ground("survey", 1.0))];
        let shutoff_need = [("payload", self.cap.ground("payload", 1.0))];
        let tasks = &mut self.tasks;
        tasks.push(task(survey.clone(), 300.0, &survey_need, site, site));
        tasks.push(task(shutoff.clone(), 600.0, &shutoff_need, site, site));
        tasks.push(task(rubble.clone(), 1800.0, &clear, site, site));
        tasks.push(task(build.clone(), 3600.0, &rebuild, site, site));
        self.precedence.push((survey, rubble.clone()));
        self.precedence.push((rubble.clone(), build));
        self.mutex.push((shutoff, rubble));
    }
}

/// What the team holds of each trait: all robots (every ground site is
/// reachable from the air too) and the air robots alone.
struct Capacity {
    ground: Vec<f64>,
    air: Vec<f64>,
}

impl Capacity {
    fn of(robots: &[RobotSpec], species: &[SpeciesSpec]) -> Capacity {
        let mut cap = Capacity {
            ground: vec![0.0; TRAITS.len()],
            air: vec![0.0; TRAITS.len()],
        };
        for r in robots {
            let s = species
                .iter()
                .find(|s| s.name == r.species)
                .expect("own species");
            for (t, v) in &s.traits.0 {
                let u = Capacity::index(t);
                cap.ground[u] += v;
                if s.space == "air" {
                    cap.air[u] += v;
                }
            }
        }
        cap
    }

    fn index(t: &str) -> usize {
        TRAITS.iter().position(|x| *x == t).expect("listed trait")
    }

    /// `need` of trait `t` at a ground site, capped at the team's total.
    fn ground(&self, t: &str, need: f64) -> f64 {
        need.min(self.ground[Capacity::index(t)])
    }

    /// `need` of trait `t` at a site only the air reaches.
    fn air(&self, t: &str, need: f64) -> f64 {
        need.min(self.air[Capacity::index(t)])
    }
}

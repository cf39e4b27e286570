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
//! buildings ([`super::maps::blocks`]) by default, or another
//! [`MapKind`]. On a RoboCup map the scenario's refuges are the hospitals,
//! its civilians the survivors and its fires the fires (each cycled
//! through), its first fire station, ambulance centre or police office
//! (else its first agent) the hangar, and its agents the robot starts
//! (cycled); sites the scenario lacks are sampled on roads.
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

use super::build::{Parts, draw_units, problem_file, sizes, species, task, team, uniform};
pub use super::map_kind::{MapKind, RobocupMapFile};
use super::sites::{Layout, SiteKind, layout};
use crate::problem::file::{ProblemFile, SpeciesSpec, TaskSpec};

/// The fewest robots with which every problem can be solved: the largest
/// payload a task needs is 4.9, and the first two robots (aerial and
/// ground, or two aerials when survivors are on roofs) carry 7.5 or 5.
pub const MIN_ROBOTS: usize = 2;

/// Sizes of a generated problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Icra2021 {
    /// The team size is drawn uniformly from this range (non-empty); the
    /// first robots are one aerial, one ground and one utility robot (two
    /// aerial ones when survivors are on roofs). Default 6 to 12.
    pub robots: RangeInclusive<usize>,
    /// The task count is drawn uniformly from this range (non-empty) and
    /// met exactly by scenario units of 1 or 3 tasks. Default 12 to 45.
    pub tasks: RangeInclusive<usize>,
    /// The map the problem is set on; default [`MapKind::Blocks`], the
    /// paper's kind of map.
    pub map: MapKind,
    /// Share of survivors on a roof, where only the air reaches them (0,
    /// the default, is the paper's generator, byte for byte). Their tasks
    /// then need aerial robots only, so an allocation that sends a ground
    /// robot there has no schedule: the case where interleaving pays.
    pub roof_survivors: f64,
}

impl Default for Icra2021 {
    /// The first two experiments: 6-12 robots, 12-45 tasks.
    fn default() -> Self {
        Icra2021 {
            robots: 6..=12,
            tasks: 12..=45,
            map: MapKind::Blocks,
            roof_survivors: 0.0,
        }
    }
}

/// Seed of the stream that puts survivors on roofs.
const ROOF_SURVIVOR_SALT: u64 = 0x726f_6f66_7375_7276;

/// Tasks per unit kind: medicine, food, hospital survivor, fire.
const UNIT_SIZES: [usize; 4] = [1, 1, 3, 3];

impl Icra2021 {
    /// The third experiment: 20 robots and 40 tasks.
    pub fn large() -> Icra2021 {
        Icra2021 {
            robots: 20..=20,
            tasks: 40..=40,
            map: MapKind::Blocks,
            roof_survivors: 0.0,
        }
    }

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
        // Scenario units of 1 or 3 tasks until the target is reached.
        let units = draw_units(&mut rng, target, &UNIT_SIZES, &[]);
        // Places: the hangar, hospitals, and one site per unit.
        let sites = self.unit_sites(seed, &units);
        let on_roofs = sites.iter().any(|s| s.0 == SiteKind::Roof);
        let hospitals = 1 + usize::from(units.len() > 6);
        let layout = layout(&self.map, seed, "hangar", hospitals, &sites, 2.0);
        let (tasks, precedence) = unit_tasks(&mut rng, &units, &layout);
        let species = vec![
            robot_type("aerial", 50.0, 2.5, 2.0, "air"),
            robot_type("ground", 25.0, 5.0, 1.0, "ground"),
            robot_type("utility", 37.5, 3.75, 1.0, "ground"),
        ];
        // One of each kind first, so every kind is in the team; with roof
        // survivors two aerial robots, whose 5.0 payload covers any need.
        let first: &[usize] = if on_roofs { &[0, 0, 1, 2] } else { &[0, 1, 2] };
        let robots = team(&mut rng, n_robots, first, &species, &layout.starts);
        let parts = Parts {
            name: format!("icra2021-{seed}"),
            description: "Emergency response after the ITAGS paper's generator (ICRA 2021)"
                .to_string(),
            traits: &["speed", "map_class", "payload"],
            species,
            robots,
            tasks,
            precedence,
            mutex: Vec::new(),
        };
        problem_file(layout, parts)
    }

    /// The site of each unit: a survivor (on a roof for a share of them) or
    /// a fire.
    fn unit_sites(&self, seed: u64, units: &[usize]) -> Vec<(SiteKind, String)> {
        // Roofs come from a stream of their own, so that the main stream
        // (and the paper's problems) do not depend on the share.
        let mut roofs = Pcg64Mcg::seed_from_u64(seed ^ ROOF_SURVIVOR_SALT);
        units
            .iter()
            .enumerate()
            .map(|(i, &kind)| match kind {
                0..=2
                    if self.roof_survivors > 0.0
                        && roofs.gen_bool(self.roof_survivors.min(1.0)) =>
                {
                    (SiteKind::Roof, format!("roof-survivor-{i}"))
                }
                0..=2 => (SiteKind::Survivor, format!("survivor-{i}")),
                _ => (SiteKind::Fire, format!("fire-{i}")),
            })
            .collect()
    }
}

/// The tasks and precedence pairs of the units, unit by unit.
fn unit_tasks(
    rng: &mut Pcg64Mcg,
    units: &[usize],
    layout: &Layout,
) -> (Vec<TaskSpec>, Vec<(String, String)>) {
    let hangar = layout.depot.as_str();
    let mut tasks = Vec::new();
    let mut precedence = Vec::new();
    let payload = |need: f64| [("payload", need)];
    for (i, &kind) in units.iter().enumerate() {
        let site = layout.sites[i].as_str();
        let hospital = &layout.hospitals[rng.gen_range(0..layout.hospitals.len())];
        match kind {
            0 => tasks.push(task(
                format!("medicine-{i}"),
                360.0,
                &payload(uniform(rng, 1.0, 2.0)),
                hangar,
                site,
            )),
            1 => tasks.push(task(
                format!("food-{i}"),
                300.0,
                &payload(uniform(rng, 3.0, 4.9)),
                hangar,
                site,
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
                    &payload(uniform(rng, 3.0, 4.9)),
                    site,
                    hospital,
                ));
                tasks.push(task(
                    meds.clone(),
                    360.0,
                    &payload(uniform(rng, 1.0, 2.0)),
                    hangar,
                    hospital,
                ));
                tasks.push(task(healed.clone(), 0.0, &[], hospital, hospital));
                precedence.push((carry, healed.clone()));
                precedence.push((meds, healed));
            }
            _ => {
                let (water, supplies, repair) = (
                    format!("water-{i}"),
                    format!("supplies-{i}"),
                    format!("repair-{i}"),
                );
                tasks.push(task(water.clone(), 600.0, &payload(3.74), hangar, site));
                tasks.push(task(supplies.clone(), 600.0, &payload(3.74), hangar, site));
                tasks.push(task(repair.clone(), 3600.0, &payload(1.0), site, site));
                precedence.push((water, supplies.clone()));
                precedence.push((supplies, repair));
            }
        }
    }
    (tasks, precedence)
}

fn robot_type(name: &str, speed: f64, payload: f64, map_class: f64, space: &str) -> SpeciesSpec {
    species(
        name,
        speed,
        1.0,
        space,
        &[
            ("speed", speed),
            ("map_class", map_class),
            ("payload", payload),
        ],
    )
}

//! Random valid problems of a given size, for tests and benchmarks.
//!
//! The map is a square of `cells` x `cells` cells; buildings fill some cells
//! (inset so streets stay open) and block `ground`, a few also block `air`.
//! Every point sits at the centre of a cell that blocks nothing, so every
//! robot can stand at every point; requirements never exceed the team.
//!
//! ```
//! use itags::domain::random::RandomProblem;
//! use itags::problem::Problem;
//! let file = RandomProblem { robots: 4, tasks: 6, ..RandomProblem::default() }.generate(7);
//! let (problem, _) = Problem::from_file(&file, None).unwrap();
//! assert_eq!(problem.tasks().len(), 6);
//! ```

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::geometry::Point;
use crate::problem::file::{
    BoundsSpec, Entries, MapObject, MapSpec, ObstacleSpec, PROBLEM_FORMAT, PointSpec, ProblemFile,
    RobotSpec, SpeciesSpec, TaskSpec,
};

/// Sizes and densities of a random problem.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomProblem {
    /// Robots in the team (at least 1: 0 counts as 1); robot 0 is of
    /// species 0, so every trait is in the team. Default 5.
    pub robots: usize,
    /// Tasks, each requiring about one to three robots' worth of some
    /// traits, never more than the team has. Default 8.
    pub tasks: usize,
    /// Trait columns, named `trait-0`, `trait-1`, ... (at least 1). Default 3.
    pub traits: usize,
    /// Species (at least 1), alternately in space `ground` (even) and `air`
    /// (odd); species 0 has every trait. Default 3.
    pub species: usize,
    /// Cells per side of the square map; 0 gives an open map.
    pub cells: usize,
    /// Side of a cell in map units (metres); the map is `cells * cell_size`
    /// wide. Default 25.
    pub cell_size: f64,
    /// Share of cells holding a building.
    pub building_density: f64,
    /// Chance that a pair (i, j), i < j, is a precedence pair.
    pub precedence_density: f64,
    /// Mutex pairs drawn at random (two distinct tasks each; repeats are
    /// possible); none with fewer than 2 tasks. Default 1.
    pub mutex_pairs: usize,
}

impl Default for RandomProblem {
    fn default() -> Self {
        RandomProblem {
            robots: 5,
            tasks: 8,
            traits: 3,
            species: 3,
            cells: 8,
            cell_size: 25.0,
            building_density: 0.3,
            precedence_density: 0.15,
            mutex_pairs: 1,
        }
    }
}

impl RandomProblem {
    /// The problem for `seed`; the same seed always gives the same problem.
    pub fn generate(&self, seed: u64) -> ProblemFile {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let traits: Vec<String> = (0..self.traits.max(1))
            .map(|u| format!("trait-{u}"))
            .collect();
        let species = self.draw_species(&mut rng, &traits);
        let (map, free_cells) = self.map(&mut rng);
        let robots = self.draw_robots(&mut rng, &species, &free_cells);
        let tasks = self.draw_tasks(&mut rng, &traits, &species, &robots, &free_cells);
        let precedence = self.draw_precedence(&mut rng, &tasks);
        let mutex = self.draw_mutex(&mut rng, &tasks);

        ProblemFile {
            format: PROBLEM_FORMAT.to_string(),
            name: format!("random-{seed}"),
            description: None,
            traits,
            map,
            places: Entries::default(),
            species,
            robots,
            tasks,
            precedence,
            mutex,
            solver: None,
        }
    }

    /// The species, each with random values of some traits (species 0 all).
    fn draw_species(&self, rng: &mut Pcg64Mcg, traits: &[String]) -> Vec<SpeciesSpec> {
        let n_species = self.species.max(1);
        (0..n_species)
            .map(|s| {
                // Every species has at least one trait; species 0 has all, so
                // every trait exists in the team.
                let mut values = Vec::new();
                for (u, t) in traits.iter().enumerate() {
                    if s == 0 || rng.gen_bool(0.5) || (u == s % traits.len() && values.is_empty()) {
                        values.push((t.clone(), round(rng.gen_range(0.5..5.0))));
                    }
                }
                SpeciesSpec {
                    name: format!("species-{s}"),
                    traits: Entries(values),
                    speed: round(rng.gen_range(1.0..10.0)),
                    radius: round(rng.gen_range(0.0..1.0)),
                    space: if s % 2 == 1 { "air" } else { "ground" }.to_string(),
                }
            })
            .collect()
    }

    /// The robots, of random species (robot 0 of species 0), at random points.
    fn draw_robots(
        &self,
        rng: &mut Pcg64Mcg,
        species: &[SpeciesSpec],
        free_cells: &[Point],
    ) -> Vec<RobotSpec> {
        let n_species = self.species.max(1);
        (0..self.robots.max(1))
            .map(|r| RobotSpec {
                name: format!("robot-{r}"),
                // Species 0 first, so that every trait is in the team.
                species: species[if r == 0 {
                    0
                } else {
                    rng.gen_range(0..n_species)
                }]
                .name
                .clone(),
                at: PointSpec::At(point(rng, free_cells)),
            })
            .collect()
    }

    /// The tasks, with requirements the team can meet and random sites.
    fn draw_tasks(
        &self,
        rng: &mut Pcg64Mcg,
        traits: &[String],
        species: &[SpeciesSpec],
        robots: &[RobotSpec],
        free_cells: &[Point],
    ) -> Vec<TaskSpec> {
        (0..self.tasks)
            .map(|i| {
                let mut requires = Vec::new();
                for t in traits {
                    if rng.gen_bool(0.4) || (requires.is_empty() && t == traits.last().unwrap()) {
                        // About one to three robots' worth, never more than the
                        // team has.
                        let (cap, one) = team_total(robots, species, t);
                        if cap > 0.0 {
                            let need = (one * rng.gen_range(0.5..2.5)).min(cap);
                            requires.push((t.clone(), (need * 100.0).floor() / 100.0));
                        }
                    }
                }
                let from = point(rng, free_cells);
                let to = rng
                    .gen_bool(0.3)
                    .then(|| PointSpec::At(point(rng, free_cells)));
                TaskSpec {
                    name: format!("task-{i}"),
                    requires: Entries(requires),
                    duration: round(rng.gen_range(0.0..60.0)),
                    from: PointSpec::At(from),
                    to,
                }
            })
            .collect()
    }

    /// The precedence pairs, each pair (i, j), i < j, drawn with its density.
    fn draw_precedence(&self, rng: &mut Pcg64Mcg, tasks: &[TaskSpec]) -> Vec<(String, String)> {
        let mut precedence = Vec::new();
        for i in 0..self.tasks {
            for j in i + 1..self.tasks {
                if rng.gen_bool(self.precedence_density) {
                    precedence.push((tasks[i].name.clone(), tasks[j].name.clone()));
                }
            }
        }
        precedence
    }

    /// The mutex pairs, two distinct random tasks each.
    fn draw_mutex(&self, rng: &mut Pcg64Mcg, tasks: &[TaskSpec]) -> Vec<(String, String)> {
        let mut mutex = Vec::new();
        for _ in 0..self.mutex_pairs {
            if self.tasks >= 2 {
                let a = rng.gen_range(0..self.tasks);
                let b = (a + rng.gen_range(1..self.tasks)) % self.tasks;
                mutex.push((tasks[a].name.clone(), tasks[b].name.clone()));
            }
        }
        mutex
    }

    /// The map and the centres of cells where anything can stand.
    fn map(&self, rng: &mut Pcg64Mcg) -> (MapSpec, Vec<Point>) {
        if self.cells == 0 {
            return (MapSpec::Open, Vec::new());
        }
        let size = self.cell_size;
        let inset = size * 0.2;
        let mut obstacles = Vec::new();
        let mut free = Vec::new();
        for i in 0..self.cells {
            for j in 0..self.cells {
                let (x0, y0) = (i as f64 * size, j as f64 * size);
                if rng.gen_bool(self.building_density) {
                    let blocks = if rng.gen_bool(0.1) {
                        vec!["ground".to_string(), "air".to_string()]
                    } else {
                        vec!["ground".to_string()]
                    };
                    let (a, b) = (inset, size - inset);
                    obstacles.push(ObstacleSpec {
                        name: Some(format!("building-{i}-{j}")),
                        polygon: vec![
                            Point::new(x0 + a, y0 + a),
                            Point::new(x0 + b, y0 + a),
                            Point::new(x0 + b, y0 + b),
                            Point::new(x0 + a, y0 + b),
                        ],
                        blocks,
                    });
                } else {
                    free.push(Point::new(x0 + size / 2.0, y0 + size / 2.0));
                }
            }
        }
        if free.is_empty() {
            // Keep one open cell so that points exist.
            let o = obstacles
                .pop()
                .expect("a map with no free cell has obstacles");
            let c = o.polygon[0];
            free.push(Point::new(
                c.x - inset + size / 2.0,
                c.y - inset + size / 2.0,
            ));
        }
        let extent = self.cells as f64 * size;
        let map = MapSpec::Object(MapObject {
            bounds: Some(BoundsSpec {
                min: Point::new(0.0, 0.0),
                max: Point::new(extent, extent),
            }),
            obstacles,
            ..MapObject::default()
        });
        (map, free)
    }
}

/// A random free cell's centre, or a random point when no cell is free.
fn point(rng: &mut Pcg64Mcg, free_cells: &[Point]) -> Point {
    match free_cells.choose(rng) {
        Some(&p) => p,
        None => Point::new(
            round(rng.gen_range(0.0..100.0)),
            round(rng.gen_range(0.0..100.0)),
        ),
    }
}

/// The team's total of a trait, and the most one robot has.
fn team_total(robots: &[RobotSpec], species: &[SpeciesSpec], t: &str) -> (f64, f64) {
    robots
        .iter()
        .map(|r| {
            let s = species.iter().find(|s| s.name == r.species).unwrap();
            s.traits
                .0
                .iter()
                .find(|(k, _)| k == t)
                .map_or(0.0, |(_, v)| *v)
        })
        .fold((0.0, 0.0), |(sum, most), v| (sum + v, f64::max(most, v)))
}

/// Rounds to 1/100, so that generated files read well.
fn round(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// A random allocation that meets every requirement of a validated problem:
/// for each task, robots in a seeded random order join while they add a
/// trait the task still lacks. Deterministic for a seed.
///
/// ```
/// use itags::domain::random::{random_allocation, RandomProblem};
/// use itags::problem::Problem;
/// let (p, _) = Problem::from_file(&RandomProblem::default().generate(3), None).unwrap();
/// let a = random_allocation(&p, 3);
/// assert!(itags::problem::traits::shortfalls(&p, &a).is_empty());
/// ```
pub fn random_allocation(
    problem: &crate::problem::Problem,
    seed: u64,
) -> crate::problem::Allocation {
    use crate::problem::traits::unmet;
    use crate::problem::{RobotId, TaskId};
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut a = crate::problem::Allocation::for_problem(problem);
    let (q, y) = (problem.robot_traits(), problem.desired_traits());
    let traits = problem.traits().len();
    for t in 0..problem.tasks().len() {
        let mut robots: Vec<usize> = (0..problem.robots().len()).collect();
        robots.shuffle(&mut rng);
        let mut have = vec![0.0; traits];
        for r in robots {
            let lacking = |u: usize, have: &[f64]| unmet(y.get(t, u), have[u]) > 0.0;
            if !(0..traits).any(|u| lacking(u, &have)) {
                break;
            }
            if (0..traits).any(|u| lacking(u, &have) && q.get(r, u) > 0.0) {
                a.assign(TaskId::from(t), RobotId::from(r));
                for (u, h) in have.iter_mut().enumerate() {
                    *h += q.get(r, u);
                }
            }
        }
    }
    a
}

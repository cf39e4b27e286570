//! A small multi-robot task allocation benchmark with MILP-proven optima
//! (issue 13): robots with 0/1 skill vectors, tasks that each need some
//! skills, on an open 100 x 100 grid.
//!
//! Traits `skill-1` to `skill-S`. Robot `robot-k` is of a species of its own
//! (also named `robot-k`: speed 1, radius 0.5, space `ground`) with a random
//! nonempty set of the skills at value 1; when the union of the robots'
//! skills misses some, each missing skill `s` (from 1) is given to robot
//! `(s - 1) mod R + 1`, so every skill is in the team. Task `task-i` needs a
//! random nonempty set of the skills, 1 of each: its coalition must hold at
//! least one robot with every skill it needs. Durations are integers drawn
//! uniformly from 50 to 100 s. The depot (`depot`, where every robot starts)
//! and the tasks (from = to) are at distinct integer points of `[0, 100]^2`
//! on an open map (no obstacles: travel is along straight lines).
//!
//! Precedence: `precedence` random pairs between the tasks, acyclic: each
//! from a lower to a higher position of a random permutation of the tasks,
//! no pair twice (at most `T (T - 1) / 2` of them). They are drawn from a
//! stream of their own, so the count does not change the other draws.
//!
//! With `return_depot`, the robots must end at a second depot
//! (`end-depot`): a zero-duration task `end-depot` there, after every other
//! task, that requires trait `at-end-robot-k` (1 for robot `k` alone) of
//! every robot. Its coalition is therefore the whole team and its end, the
//! makespan, is when the last robot is back. Its place is drawn after
//! everything else, so the rest of the problem is the one without it.
//!
//! ```
//! use itags::domain::mrta::Mrta;
//! use itags::problem::Problem;
//! let file = Mrta::default().generate(1);
//! let (p, _) = Problem::from_file(&file, None).unwrap();
//! assert_eq!((p.robots().len(), p.tasks().len()), (3, 8));
//! assert_eq!(p.traits(), ["skill-1", "skill-2", "skill-3"]);
//! assert_eq!(p.precedence().len(), 1);
//! ```

use std::collections::BTreeSet;
use std::ops::RangeInclusive;

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::build::{sizes, species};
use crate::geometry::Point;
use crate::problem::file::{
    Entries, MapSpec, PROBLEM_FORMAT, PointSpec, ProblemFile, RobotSpec, SpeciesSpec, TaskSpec,
};

/// The sizes and options of a generated benchmark problem.
///
/// ```
/// use itags::domain::mrta::Mrta;
/// use itags::problem::Problem;
/// let params = Mrta { robots: 4..=4, tasks: 6..=6, skills: 2, precedence: 3, return_depot: true };
/// let file = params.generate(5);
/// assert_eq!(file, params.generate(5), "same seed, same problem");
/// let (p, _) = Problem::from_file(&file, None).unwrap();
/// // Six tasks and the end task, which every robot attends, after all others.
/// assert_eq!((p.robots().len(), p.tasks().len()), (4, 7));
/// let end = p.task_by_name("end-depot").unwrap().index();
/// assert_eq!(p.tasks()[end].duration, 0.0);
/// assert!((0..6).all(|t| p.network().precedes(t, end)));
/// assert_eq!(p.precedence().len(), 3 + 6);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Mrta {
    /// The team size R is drawn uniformly from this range (non-empty; 0
    /// counts as 1). Default 3.
    pub robots: RangeInclusive<usize>,
    /// The task count T is drawn uniformly from this range (non-empty), not
    /// counting the end task. Default 8.
    pub tasks: RangeInclusive<usize>,
    /// The number of skills S (0 counts as 1). Default 3.
    pub skills: usize,
    /// Random precedence pairs between the tasks (fewer when the tasks have
    /// fewer pairs, `T (T - 1) / 2`). Default 1.
    pub precedence: usize,
    /// Whether the robots must end at a second depot (the `end-depot`
    /// task). Default false.
    pub return_depot: bool,
}

impl Default for Mrta {
    /// The benchmark's form: 3 robots, 8 tasks, 3 skills, 1 precedence pair.
    fn default() -> Self {
        Mrta {
            robots: 3..=3,
            tasks: 8..=8,
            skills: 3,
            precedence: 1,
            return_depot: false,
        }
    }
}

/// Coordinates are integers from 0 to `GRID`.
const GRID: i64 = 100;
/// Seed of the precedence stream.
const PRECEDENCE_SALT: u64 = 0x6d72_7461_7072_6563;
/// Every robot's speed and radius.
const SPEED: f64 = 1.0;
const RADIUS: f64 = 0.5;
/// The end task's name, and its place's.
const END: &str = "end-depot";

impl Mrta {
    /// The problem for `seed`; the same seed always gives the same problem.
    pub fn generate(&self, seed: u64) -> ProblemFile {
        self.draw(seed)
            .to_file(&format!("mrta-{seed}"), &self.description())
    }

    /// The instance for `seed`, in the benchmark's terms.
    pub fn draw(&self, seed: u64) -> MrtaInstance {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let (n_robots, n_tasks) = sizes(&mut rng, &self.robots, &self.tasks);
        let (n_robots, n_skills) = (n_robots.max(1), self.skills.max(1));
        let mut grid = Grid::default();
        let depot = grid.point(&mut rng);
        let robot_skills = team_skills(&mut rng, n_robots, n_skills);
        let tasks: Vec<MrtaTask> = (0..n_tasks)
            .map(|_| {
                let at = grid.point(&mut rng);
                let needs = nonempty_subset(&mut rng, n_skills);
                let duration = rng.gen_range(50..=100) as f64;
                MrtaTask {
                    at,
                    needs: needs.into_iter().map(|s| (s, 1.0)).collect(),
                    duration,
                }
            })
            .collect();
        let precedence = self.draw_precedence(seed, n_tasks);
        let end_depot = self.return_depot.then(|| grid.point(&mut rng));
        MrtaInstance {
            skills: n_skills,
            depot,
            robot_skills: robot_skills
                .into_iter()
                .map(|has| has.into_iter().map(|s| (s, 1.0)).collect())
                .collect(),
            tasks,
            precedence,
            end_depot,
        }
    }

    /// What the problem is, in words.
    fn description(&self) -> String {
        let end = if self.return_depot {
            "; the robots end at end-depot"
        } else {
            ""
        };
        format!(
            "Multi-robot task allocation benchmark (issue 13 form): robots with 0/1 vectors of \
             {} skills, tasks needing nonempty sets of them, an open 100 x 100 grid, speed 1{end}",
            self.skills.max(1)
        )
    }

    /// [`Mrta::precedence`] pairs between `n` tasks (indices), from their
    /// own stream: from a lower to a higher position of a random
    /// permutation, distinct, in task order.
    fn draw_precedence(&self, seed: u64, n: usize) -> Vec<(usize, usize)> {
        let all = n * n.saturating_sub(1) / 2;
        let count = self.precedence.min(all);
        if count == 0 {
            return Vec::new();
        }
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ PRECEDENCE_SALT);
        let mut order: Vec<usize> = (0..n).collect();
        order.shuffle(&mut rng);
        // Pair k of the n (n - 1) / 2 position pairs (i, j), i < j, row by row.
        let mut picked = rand::seq::index::sample(&mut rng, all, count).into_vec();
        picked.sort_unstable();
        let (mut i, mut row_start) = (0, 0);
        let mut pairs: Vec<(usize, usize)> = picked
            .into_iter()
            .map(|k| {
                while k >= row_start + (n - 1 - i) {
                    row_start += n - 1 - i;
                    i += 1;
                }
                (order[i], order[i + 1 + (k - row_start)])
            })
            .collect();
        pairs.sort_unstable();
        pairs
    }
}

/// A benchmark instance in the benchmark's own terms: the generator draws
/// one, `itags import mrta` reads one, and [`MrtaInstance::to_file`] makes
/// either a problem.
#[derive(Clone, Debug, PartialEq)]
pub struct MrtaInstance {
    /// The number of skills S (traits `skill-1` to `skill-S`).
    pub skills: usize,
    /// Where every robot starts.
    pub depot: Point,
    /// Per robot `robot-k` (from 1), its skills (index from 0, amount).
    pub robot_skills: Vec<Vec<(usize, f64)>>,
    /// The tasks `task-i` (from 1).
    pub tasks: Vec<MrtaTask>,
    /// Precedence pairs of task indices (from 0): the first ends before the
    /// second starts.
    pub precedence: Vec<(usize, usize)>,
    /// The second depot, where every robot must end (an `end-depot` task
    /// after all others that the whole team attends), if any.
    pub end_depot: Option<Point>,
}

/// One task of an [`MrtaInstance`].
#[derive(Clone, Debug, PartialEq)]
pub struct MrtaTask {
    /// Where it is done.
    pub at: Point,
    /// The skills it needs (index from 0, amount the coalition must hold).
    pub needs: Vec<(usize, f64)>,
    /// Seconds.
    pub duration: f64,
}

impl MrtaInstance {
    /// The problem: robots `robot-k` each of a species of its own (speed 1,
    /// radius 0.5, space `ground`) at `depot`, tasks `task-i`, an open map.
    pub fn to_file(&self, name: &str, description: &str) -> ProblemFile {
        let mut tasks: Vec<TaskSpec> = self
            .tasks
            .iter()
            .enumerate()
            .map(|(i, t)| TaskSpec {
                name: format!("task-{}", i + 1),
                requires: Entries(t.needs.iter().map(|&(s, v)| (skill(s), v)).collect()),
                duration: t.duration,
                from: PointSpec::At(t.at),
                to: None,
            })
            .collect();
        let mut precedence: Vec<(String, String)> = self
            .precedence
            .iter()
            .map(|&(a, b)| (tasks[a].name.clone(), tasks[b].name.clone()))
            .collect();
        let mut places = vec![("depot".to_string(), self.depot)];
        let mut traits: Vec<String> = (0..self.skills).map(skill).collect();
        let robots: Vec<String> = (1..=self.robot_skills.len())
            .map(|k| format!("robot-{k}"))
            .collect();
        if let Some(end) = self.end_depot {
            places.push((END.to_string(), end));
            let at_end: Vec<String> = robots.iter().map(|r| format!("at-end-{r}")).collect();
            precedence.extend(tasks.iter().map(|t| (t.name.clone(), END.to_string())));
            tasks.push(TaskSpec {
                name: END.to_string(),
                requires: Entries(at_end.iter().map(|t| (t.clone(), 1.0)).collect()),
                duration: 0.0,
                from: PointSpec::Place(END.to_string()),
                to: None,
            });
            traits.extend(at_end);
        }
        let species = robots
            .iter()
            .zip(&self.robot_skills)
            .map(|(name, has)| self.robot_species(name, has))
            .collect();
        ProblemFile {
            format: PROBLEM_FORMAT.to_string(),
            name: name.to_string(),
            description: Some(description.to_string()),
            traits,
            map: MapSpec::Open,
            places: Entries(places),
            species,
            robots: robots
                .iter()
                .map(|name| RobotSpec {
                    name: name.clone(),
                    species: name.clone(),
                    at: PointSpec::Place("depot".to_string()),
                })
                .collect(),
            tasks,
            precedence,
            mutex: Vec::new(),
            solver: None,
        }
    }

    /// The species of robot `name`, with the skills `has` and, for a return
    /// to the depot, its own end trait.
    fn robot_species(&self, name: &str, has: &[(usize, f64)]) -> SpeciesSpec {
        let mut traits: Vec<(String, f64)> = has.iter().map(|&(s, v)| (skill(s), v)).collect();
        if self.end_depot.is_some() {
            traits.push((format!("at-end-{name}"), 1.0));
        }
        let traits: Vec<(&str, f64)> = traits.iter().map(|(t, v)| (t.as_str(), *v)).collect();
        species(name, SPEED, RADIUS, "ground", &traits)
    }
}

/// The name of skill `s` (from 0): `skill-1`, ...
fn skill(s: usize) -> String {
    format!("skill-{}", s + 1)
}

/// A uniformly random nonempty subset of `0..n` (n >= 1), ascending.
fn nonempty_subset(rng: &mut Pcg64Mcg, n: usize) -> Vec<usize> {
    loop {
        let subset: Vec<usize> = (0..n).filter(|_| rng.gen_bool(0.5)).collect();
        if !subset.is_empty() {
            return subset;
        }
    }
}

/// The skills of each of `robots` robots over `skills` skills: a random
/// nonempty set each, then every skill no robot has given to robot
/// `s mod robots`.
fn team_skills(rng: &mut Pcg64Mcg, robots: usize, skills: usize) -> Vec<Vec<usize>> {
    let mut team: Vec<Vec<usize>> = (0..robots).map(|_| nonempty_subset(rng, skills)).collect();
    for s in 0..skills {
        if !team.iter().any(|has| has.contains(&s)) {
            let has = &mut team[s % robots];
            let at = has.partition_point(|&x| x < s);
            has.insert(at, s);
        }
    }
    team
}

/// Random integer points of `[0, GRID]^2`, distinct while there are
/// unused ones.
#[derive(Default)]
struct Grid {
    used: BTreeSet<(i64, i64)>,
}

impl Grid {
    fn point(&mut self, rng: &mut Pcg64Mcg) -> Point {
        let cells = ((GRID + 1) * (GRID + 1)) as usize;
        loop {
            let p = (rng.gen_range(0..=GRID), rng.gen_range(0..=GRID));
            if self.used.len() >= cells || self.used.insert(p) {
                return Point::new(p.0 as f64, p.1 as f64);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_skill_is_in_the_team_and_every_robot_has_one() {
        let mut rng = Pcg64Mcg::seed_from_u64(9);
        for (robots, skills) in [(1, 5), (2, 8), (3, 3), (6, 1), (4, 12)] {
            for _ in 0..20 {
                let team = team_skills(&mut rng, robots, skills);
                assert_eq!(team.len(), robots);
                assert!(team.iter().all(|has| !has.is_empty()));
                assert!(team.iter().all(|has| has.windows(2).all(|w| w[0] < w[1])));
                for s in 0..skills {
                    assert!(team.iter().any(|has| has.contains(&s)), "skill {s}");
                }
            }
        }
    }

    #[test]
    fn grid_points_are_distinct_integers_until_the_grid_is_full() {
        let mut rng = Pcg64Mcg::seed_from_u64(2);
        let mut grid = Grid::default();
        let points: Vec<Point> = (0..500).map(|_| grid.point(&mut rng)).collect();
        let keys: BTreeSet<(i64, i64)> = points
            .iter()
            .map(|p| {
                assert!(p.x.fract() == 0.0 && p.y.fract() == 0.0);
                assert!((0.0..=100.0).contains(&p.x) && (0.0..=100.0).contains(&p.y));
                (p.x as i64, p.y as i64)
            })
            .collect();
        assert_eq!(keys.len(), 500);
    }
}

//! The unit and team draws of the problem generators and the assembly of
//! a [`ProblemFile`] from a [`Layout`] and its [`Parts`].

use std::ops::RangeInclusive;

use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::sites::Layout;
use crate::problem::file::{
    Entries, PROBLEM_FORMAT, PointSpec, ProblemFile, RobotSpec, SpeciesSpec, TaskSpec,
};

/// The robot and task counts, drawn from their ranges (robots first).
pub(super) fn sizes(
    rng: &mut Pcg64Mcg,
    robots: &RangeInclusive<usize>,
    tasks: &RangeInclusive<usize>,
) -> (usize, usize) {
    let n_robots = rng.gen_range(robots.clone());
    let target = rng.gen_range(tasks.clone());
    (n_robots, target)
}

/// Kinds of scenario units (indices into `sizes`, the tasks of each kind,
/// in ascending order) until they hold `target` tasks: first the kinds in
/// `first` while they fit, then each uniform among the kinds that fit in
/// what is left. A kind of size 1 must exist (`sizes[0] == 1`).
pub(super) fn draw_units(
    rng: &mut Pcg64Mcg,
    target: usize,
    sizes: &[usize],
    first: &[usize],
) -> Vec<usize> {
    debug_assert!(sizes.first() == Some(&1) && sizes.windows(2).all(|w| w[0] <= w[1]));
    let mut units = Vec::new();
    let mut count = 0;
    let mut forced = first.iter();
    while count < target {
        let left = target - count;
        let kind = match forced.next() {
            Some(&k) if sizes[k] <= left => k,
            _ => {
                forced = [].iter();
                // Drawn as u32, as the first generator did.
                let fitting = sizes.iter().filter(|&&s| s <= left).count() as u32;
                rng.gen_range(0..fitting) as usize
            }
        };
        count += sizes[kind];
        units.push(kind);
    }
    units
}

/// A value drawn from `[lo, hi)`, rounded to 1/100.
pub(super) fn uniform(rng: &mut Pcg64Mcg, lo: f64, hi: f64) -> f64 {
    ((rng.gen_range(lo..hi)) * 100.0).round() / 100.0
}

/// A task from place `from` to place `to` (none written when they are the
/// same); traits of value 0 are left out.
pub(super) fn task(
    name: String,
    duration: f64,
    requires: &[(&str, f64)],
    from: &str,
    to: &str,
) -> TaskSpec {
    TaskSpec {
        name,
        requires: Entries(
            requires
                .iter()
                .filter(|(_, v)| *v > 0.0)
                .map(|(t, v)| (t.to_string(), *v))
                .collect(),
        ),
        duration,
        from: PointSpec::Place(from.to_string()),
        to: (from != to).then(|| PointSpec::Place(to.to_string())),
    }
}

/// A species with its traits in the given order.
pub(super) fn species(
    name: &str,
    speed: f64,
    radius: f64,
    space: &str,
    traits: &[(&str, f64)],
) -> SpeciesSpec {
    SpeciesSpec {
        name: name.to_string(),
        traits: Entries(traits.iter().map(|(t, v)| (t.to_string(), *v)).collect()),
        speed,
        radius,
        space: space.to_string(),
    }
}

/// `n` robots named `<species>-<r>`: robot r is of species `first[r]`
/// while there are such, then of a species drawn uniformly; robot r starts
/// at `starts[r % starts.len()]`.
pub(super) fn team(
    rng: &mut Pcg64Mcg,
    n: usize,
    first: &[usize],
    species: &[SpeciesSpec],
    starts: &[String],
) -> Vec<RobotSpec> {
    (0..n)
        .map(|r| {
            let s = match first.get(r) {
                Some(&s) => s,
                None => rng.gen_range(0..species.len()),
            };
            RobotSpec {
                name: format!("{}-{r}", species[s].name),
                species: species[s].name.clone(),
                at: PointSpec::Place(starts[r % starts.len()].clone()),
            }
        })
        .collect()
}

/// The parts of a problem a generator assembles.
pub(super) struct Parts {
    pub name: String,
    pub description: String,
    pub traits: &'static [&'static str],
    pub species: Vec<SpeciesSpec>,
    pub robots: Vec<RobotSpec>,
    pub tasks: Vec<TaskSpec>,
    pub precedence: Vec<(String, String)>,
    pub mutex: Vec<(String, String)>,
}

/// The problem file of a layout and its parts.
pub(super) fn problem_file(layout: Layout, parts: Parts) -> ProblemFile {
    ProblemFile {
        format: PROBLEM_FORMAT.to_string(),
        name: parts.name,
        description: Some(parts.description),
        traits: parts.traits.iter().map(|t| t.to_string()).collect(),
        map: layout.map,
        places: Entries(layout.places),
        species: parts.species,
        robots: parts.robots,
        tasks: parts.tasks,
        precedence: parts.precedence,
        mutex: parts.mutex,
        solver: None,
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn units_fill_the_target_exactly() {
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        for target in 1..40 {
            let units = draw_units(&mut rng, target, &[1, 2, 4], &[2, 1]);
            let total: usize = units.iter().map(|&k| [1, 2, 4][k]).sum();
            assert_eq!(total, target);
            if target >= 6 {
                assert_eq!(&units[..2], &[2, 1]);
            }
        }
    }
}

//! The lower bound against a second method: every bound at most the
//! optimum the exact solver proves (mrta benchmark instances, random
//! problems, small problems of the paper's generator), at most every
//! makespan found under the planners that do not prove one, and an
//! allocation's bound at most the best schedule of every allocation that
//! adds robots to it. And how close it comes on the benchmark.

use crate::common;

use itags::domain::icra2021::Icra2021;
use itags::domain::mrta::Mrta;
use itags::domain::random::random_allocation;
use itags::motion::{Motion, PlannerKind};
use itags::problem::{Allocation, Problem, RobotId, TaskId};
use itags::schedule::{Scheduler, TabuParams, lower_bound, optimal_makespan};
use itags::solution::verify;
use itags::solve::{Algorithm, SolveOptions, Solver, Status};
use rand::{Rng, SeedableRng};

/// Relative slack for rounding when comparing a bound with a makespan.
const SLACK: f64 = 1e-9;

/// The optimum of `p` under `planner` as the exact solver proves it
/// (verified), or None when it proves none.
fn proven_optimum(p: &Problem, planner: PlannerKind) -> Option<f64> {
    let options = SolveOptions {
        algorithm: Algorithm::Exact,
        planner,
        time_limit: Some(std::time::Duration::from_secs(60)),
        ..SolveOptions::default()
    };
    let o = Solver::new(p, options).solve();
    let proven = o.stats.exact.as_ref().is_some_and(|e| e.proven_optimal);
    if o.status != Status::Solved || !proven {
        return None;
    }
    assert!(verify(p, &o.solution).is_empty());
    o.solution.makespan
}

fn mrta(seed: u64, return_depot: bool, precedence: usize) -> Problem {
    let generator = Mrta {
        return_depot,
        precedence,
        ..Mrta::default()
    };
    Problem::from_file(&generator.generate(seed), None)
        .unwrap()
        .0
}

/// The bound over the proven optimum, asserting that it is at most 1.
fn ratio(p: &Problem, optimum: f64, what: &str) -> f64 {
    let bound = lower_bound(p);
    assert!(
        bound <= optimum * (1.0 + SLACK),
        "{what}: bound {bound} above the optimum {optimum}"
    );
    bound / optimum
}

/// The benchmark's form (3 robots x 8 tasks, 3 skills, 1 precedence pair,
/// a return depot), the 100 instances of seeds 0 to 99: every bound at
/// most the optimum, and on average at least 0.89 of it (measured: 0.900,
/// worst 0.755; before the workload bound: 0.61 and 0.43; `cargo bench -p
/// itags --bench gap -- --bound-only` prints the same figures).
#[test]
fn bound_on_the_benchmark() {
    let ratios: Vec<f64> = (0..100)
        .map(|seed| {
            let p = mrta(seed, true, 1);
            let optimum = proven_optimum(&p, PlannerKind::Visibility).expect("proven");
            ratio(&p, optimum, &format!("seed {seed}"))
        })
        .collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let worst = ratios.iter().copied().fold(1.0, f64::min);
    eprintln!("bound / optimum: mean {mean:.4}, worst {worst:.4}");
    assert!(mean >= 0.89, "mean bound / optimum {mean}");
    assert!(worst >= 0.74, "worst bound / optimum {worst}");
}

/// The mrta form with and without a return depot, with 0 to 5 precedence
/// pairs, and with other sizes: every bound at most the optimum.
#[test]
fn bound_at_most_the_optimum_on_mrta() {
    let mut checked = 0;
    for (return_depot, precedence) in [(false, 0), (false, 1), (true, 0), (true, 5), (false, 5)] {
        for seed in 20..32 {
            let p = mrta(seed, return_depot, precedence);
            let optimum = proven_optimum(&p, PlannerKind::Straight).expect("proven");
            ratio(&p, optimum, &format!("{return_depot} {precedence} {seed}"));
            checked += 1;
        }
    }
    for seed in 0..20 {
        let generator = Mrta {
            robots: 2..=4,
            tasks: 3..=7,
            skills: 1 + seed as usize % 4,
            precedence: seed as usize % 4,
            return_depot: seed % 2 == 0,
        };
        let p = Problem::from_file(&generator.generate(seed), None)
            .unwrap()
            .0;
        if let Some(optimum) = proven_optimum(&p, PlannerKind::Visibility) {
            ratio(&p, optimum, &format!("sizes, seed {seed}"));
            checked += 1;
        }
    }
    assert!(checked >= 75, "only {checked} checked");
}

/// Random problems (1 to 3 continuous traits, open maps and maps with
/// buildings, precedence, mutex pairs): the bound at most the proven
/// optimum under the visibility planner (shortest paths), and at most
/// every makespan found with the lazy PRM and straight lines, whose paths
/// are never shorter than straight lines either.
#[test]
fn bound_at_most_the_optimum_on_random_problems() {
    let (mut proven, mut found) = (0, 0);
    for seed in 0..60u64 {
        let p = common::random_problem(5000 + seed, 2..5, 3..7);
        if let Some(optimum) = proven_optimum(&p, PlannerKind::Visibility) {
            ratio(&p, optimum, &format!("seed {seed}"));
            proven += 1;
        }
        for planner in [PlannerKind::LazyPrm, PlannerKind::Straight] {
            let options = SolveOptions {
                algorithm: Algorithm::Exact,
                planner,
                ..SolveOptions::default()
            };
            let o = Solver::new(&p, options).solve();
            if let Some(makespan) = o.solution.makespan {
                let bound = o.stats.lower_bound;
                assert!(bound <= makespan * (1.0 + SLACK), "seed {seed} {planner}");
                found += 1;
            }
        }
    }
    assert!(
        proven >= 50 && found >= 80,
        "{proven} proven, {found} found"
    );
}

/// Small problems of the paper's generator (buildings, continuous payload,
/// three species): the bound at most the proven optimum.
#[test]
fn bound_at_most_the_optimum_on_small_paper_problems() {
    let mut checked = 0;
    for seed in 0..12u64 {
        let generator = Icra2021 {
            robots: 2..=3,
            tasks: 3..=5,
            ..Icra2021::default()
        };
        let p = Problem::from_file(&generator.generate(seed), None)
            .unwrap()
            .0;
        if let Some(optimum) = proven_optimum(&p, PlannerKind::Visibility) {
            ratio(&p, optimum, &format!("seed {seed}"));
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} checked");
}

/// An allocation's bound (what `--improve` prunes with) is at most the best
/// schedule (every task order) of the allocation and of random
/// allocations that add robots to it until every task is met; and an
/// allocation with members is bounded at least as high as the problem.
#[test]
fn allocation_bound_at_most_every_completion() {
    let (mut checked, mut above) = (0, 0);
    for seed in 0..40u64 {
        let p = if seed % 2 == 0 {
            mrta(seed, seed % 4 == 0, 1)
        } else {
            common::random_problem(7000 + seed, 2..4, 3..6)
        };
        if p.tasks().len() > 7 {
            continue; // every order of 8 or more tasks is too many
        }
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let s = Scheduler::new(&p, &motion, TabuParams::default());
        let global = lower_bound(&p);
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
        // Part of a complete random allocation.
        let full = random_allocation(&p, seed);
        let mut part = Allocation::for_problem(&p);
        for t in 0..p.tasks().len() {
            for r in full.coalition(TaskId::from(t)) {
                if rng.gen_bool(0.5) {
                    part.assign(TaskId::from(t), r);
                }
            }
        }
        let Ok(prepared) = s.prepare(&part) else {
            continue;
        };
        let bound = prepared.lower_bound();
        assert!(bound >= global, "seed {seed}: {bound} < {global}");
        above += usize::from(bound > global * (1.0 + SLACK));
        for k in 0..6 {
            let mut more = part.clone();
            for (t, r) in completion(&p, &part, seed * 10 + k) {
                more.assign(t, r);
            }
            if let Ok(best) = optimal_makespan(&s, &more) {
                assert!(
                    bound <= best * (1.0 + SLACK),
                    "seed {seed}: {bound} > {best}"
                );
                checked += 1;
            }
        }
    }
    eprintln!("{checked} completions checked; above the problem's bound on {above}");
    assert!(
        checked >= 100 && above >= 5,
        "{checked} checked, {above} above"
    );
}

/// Robots to add to `part` so that every task is met: for each task, the
/// members of a random complete allocation, and now and then one more.
fn completion(p: &Problem, part: &Allocation, seed: u64) -> Vec<(TaskId, RobotId)> {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let full = random_allocation(p, seed);
    let mut add = Vec::new();
    for t in (0..p.tasks().len()).map(TaskId::from) {
        add.extend(full.coalition(t).map(|r| (t, r)));
        if rng.gen_bool(0.3) {
            add.push((t, RobotId::from(rng.gen_range(0..p.robots().len()))));
        }
    }
    add.retain(|&(t, r)| !part.coalition(t).any(|m| m == r));
    add
}

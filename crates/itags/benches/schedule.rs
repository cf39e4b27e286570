//! Scheduling a 20-robot, 40-task allocation: from scratch, and a child
//! allocation (one more robot on one task) from its parent's schedule.
//! Then the path the allocation search really takes, on a 50-robot,
//! 100-task icra2021 problem: `prepare` plus `Prepared::child(.., 0)` for
//! every child of a node, and `Prepared::improve`. Motion answers are
//! memoised before timing, so this measures the scheduler, as the
//! allocation search sees it after its first nodes.

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use itags::domain::icra2021::Icra2021;
use itags::domain::random::{RandomProblem, random_allocation};
use itags::motion::{Motion, PlannerKind};
use itags::problem::Allocation;
use itags::problem::traits::trait_unmet;
use itags::problem::{Problem, RobotId, TaskId};
use itags::schedule::{Scheduler, TabuParams};

fn setup() -> (Problem, Allocation) {
    let params = RandomProblem {
        robots: 20,
        tasks: 40,
        traits: 3,
        species: 4,
        cells: 10,
        cell_size: 100.0,
        building_density: 0.3,
        precedence_density: 0.03,
        mutex_pairs: 3,
    };
    let (problem, _) =
        Problem::from_file(&params.generate(11), None).expect("generated problems are valid");
    let alloc = random_allocation(&problem, 11);
    (problem, alloc)
}

fn schedule(c: &mut Criterion) {
    let (problem, alloc) = setup();
    let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
    let s = Scheduler::new(&problem, &motion, TabuParams::default());
    let full = s
        .schedule(&alloc)
        .expect("random maps keep every point reachable");
    // A parent without one robot of a shared task, and that robot back.
    let (t, r) = (0..problem.tasks().len())
        .map(TaskId::from)
        .find_map(|t| alloc.coalition(t).last().map(|r| (t, r)))
        .expect("some task has a robot");
    let mut parent = Allocation::for_problem(&problem);
    for x in (0..problem.tasks().len()).map(TaskId::from) {
        for y in alloc.coalition(x).filter(|&y| (x, y) != (t, r)) {
            parent.assign(x, y);
        }
    }
    let parent_schedule = s.schedule(&parent).unwrap();
    let members: usize = (0..problem.tasks().len())
        .map(|x| alloc.coalition(TaskId::from(x)).count())
        .sum();
    eprintln!(
        "20 robots, 40 tasks, {members} assignments: makespan {:.1} (parent {:.1}, child {:.1})",
        full.makespan,
        parent_schedule.makespan,
        s.schedule_child(&parent, &parent_schedule, r, t)
            .unwrap()
            .makespan
    );
    let mut g = c.benchmark_group("schedule");
    g.bench_function("full/20x40", |b| {
        b.iter(|| s.schedule(black_box(&alloc)).unwrap())
    });
    g.bench_function("child/20x40", |b| {
        b.iter(|| {
            s.schedule_child(
                black_box(&parent),
                &parent_schedule,
                RobotId::from(r.index()),
                t,
            )
            .unwrap()
        })
    });
    // As the allocation search does it: the parent prepared once for all
    // its children.
    let prepared = s.prepare(&parent).unwrap();
    let it = TabuParams::default().child_iterations;
    g.bench_function("child_prepared/20x40", |b| {
        b.iter(|| {
            prepared
                .child(black_box(&parent_schedule), r, t, it)
                .unwrap()
        })
    });
    g.bench_function("child_insertion_only/20x40", |b| {
        b.iter(|| {
            prepared
                .child(black_box(&parent_schedule), r, t, 0)
                .unwrap()
        })
    });
    g.finish();
}

/// A node as the search expands it: a 50 x 100 icra2021 problem, a random
/// complete allocation with every fifth task's coalition emptied, and the
/// children the search would generate (a robot on a task that lacks a trait
/// the robot has).
fn search_node() -> (Problem, Allocation, Vec<(TaskId, RobotId)>) {
    let params = Icra2021 {
        robots: 50..=50,
        tasks: 100..=100,
        ..Icra2021::default()
    };
    let (problem, _) =
        Problem::from_file(&params.generate(5), None).expect("generated problems are valid");
    let full = random_allocation(&problem, 5);
    let mut parent = Allocation::for_problem(&problem);
    for t in (0..problem.tasks().len()).filter(|t| t % 5 != 0) {
        let t = TaskId::from(t);
        for r in full.coalition(t) {
            parent.assign(t, r);
        }
    }
    let q = problem.robot_traits();
    let mut children = Vec::new();
    for t in (0..problem.tasks().len()).map(TaskId::from) {
        let lacking: Vec<usize> = (0..problem.traits().len())
            .filter(|&u| trait_unmet(&problem, t, parent.coalition(t), u) > 0.0)
            .collect();
        for r in (0..problem.robots().len()).map(RobotId::from) {
            if !parent.has(t, r) && lacking.iter().any(|&u| q.get(r.index(), u) > 0.0) {
                children.push((t, r));
            }
        }
    }
    (problem, parent, children)
}

fn search_path(c: &mut Criterion) {
    let (problem, parent, children) = search_node();
    let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
    let params = TabuParams::default();
    let s = Scheduler::new(&problem, &motion, params);
    let schedule = s.schedule(&parent).expect("icra2021 maps are connected");
    let prepared = s.prepare(&parent).unwrap();
    // The search improves the parent by `expand_iterations` (10) first.
    let improved = prepared.improve(&schedule, 10).unwrap();
    // Warm the motion memo with every child's queries.
    let makespans: Vec<f64> = children
        .iter()
        .map(|&(t, r)| prepared.child(&improved, r, t, 0).unwrap().makespan)
        .collect();
    eprintln!(
        "50 robots, 100 tasks, {} children: parent makespan {:.1} (improved {:.1}), \
         children {:.1} to {:.1}",
        children.len(),
        schedule.makespan,
        improved.makespan,
        makespans.iter().copied().fold(f64::INFINITY, f64::min),
        makespans.iter().copied().fold(0.0, f64::max),
    );
    let mut g = c.benchmark_group("search");
    g.sample_size(20);
    g.bench_function("children/50x100", |b| {
        b.iter(|| {
            let prepared = s.prepare(black_box(&parent)).unwrap();
            children
                .iter()
                .map(|&(t, r)| prepared.child(&improved, r, t, 0).unwrap().makespan)
                .sum::<f64>()
        })
    });
    g.bench_function("prepare/50x100", |b| {
        b.iter(|| s.prepare(black_box(&parent)).unwrap())
    });
    g.bench_function("improve_expand/50x100", |b| {
        b.iter(|| prepared.improve(black_box(&schedule), 10).unwrap())
    });
    g.bench_function("improve_goal/50x100", |b| {
        b.iter(|| {
            prepared
                .improve(black_box(&schedule), params.iterations)
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, schedule, search_path);
criterion_main!(benches);

//! Scheduling a 20-robot, 40-task allocation: from scratch, and a child
//! allocation (one more robot on one task) from its parent's schedule.
//! Motion answers are memoised before timing, so this measures the
//! scheduler, as the allocation search sees it after its first nodes.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use itags::domain::random::{random_allocation, RandomProblem};
use itags::motion::{Motion, PlannerKind};
use itags::problem::Allocation;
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

criterion_group!(benches, schedule);
criterion_main!(benches);

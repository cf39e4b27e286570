//! A schedule written out as an `itags-solution/1` document, with the paths
//! from the motion layer.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use super::{Schedule, ScheduleError, Scheduler, TabuParams};
use crate::motion::Motion;
use crate::problem::traits::shortfalls;
use crate::problem::{Allocation, PlannerKind, Problem, RobotId};
use crate::solution::{Leg, RobotPlan, SOLUTION_FORMAT, SolutionFile, Status, TaskPlan};

/// The solution file of a schedule. Legs depart when the robot's previous
/// task ends (or at 0) and arrive after the travel time; the robot then
/// waits for the task's start.
pub fn solution_file(
    problem: &Problem,
    motion: &Motion,
    alloc: &Allocation,
    schedule: &Schedule,
) -> Result<SolutionFile, ScheduleError> {
    let tasks = problem.tasks();
    let robot_name = |r: RobotId| problem.robots()[r.index()].name.clone();
    let motion_error = |r: RobotId, from: String, to: String, error| ScheduleError::Motion {
        robot: robot_name(r),
        from,
        to,
        error,
    };
    let mut allocation = BTreeMap::new();
    let mut plans = Vec::new();
    for &t in &schedule.order {
        let task = &tasks[t.index()];
        let coalition: Vec<RobotId> = alloc.coalition(t).collect();
        let mut paths = BTreeMap::new();
        for &r in &coalition {
            let species = problem.robots()[r.index()].species;
            let path = motion
                .path(species, task.from.point, task.to.point)
                .map_err(|e| {
                    motion_error(
                        r,
                        format!("the start of task \"{}\"", task.name),
                        "its end".into(),
                        e,
                    )
                })?;
            paths.insert(robot_name(r), path);
        }
        let names: Vec<String> = coalition.iter().map(|&r| robot_name(r)).collect();
        allocation.insert(task.name.clone(), names.clone());
        plans.push(TaskPlan {
            name: task.name.clone(),
            coalition: names,
            start: schedule.start[t.index()],
            end: schedule.end[t.index()],
            paths,
        });
    }
    let mut robots = Vec::new();
    for (r, robot) in problem.robots().iter().enumerate() {
        let rid = RobotId::from(r);
        let species = &problem.species()[robot.species.index()];
        let (mut at, mut free, mut came_from) = (robot.at.point, 0.0, "its start".to_string());
        let mut legs = Vec::new();
        for &t in schedule.order.iter().filter(|&&t| alloc.has(t, rid)) {
            let task = &tasks[t.index()];
            let path = motion
                .path(robot.species, at, task.from.point)
                .map_err(|e| {
                    motion_error(rid, came_from.clone(), format!("task \"{}\"", task.name), e)
                })?;
            let travel = crate::geometry::polyline_length(&path) / species.speed;
            legs.push(Leg {
                to_task: task.name.clone(),
                depart: free,
                arrive: free + travel,
                path,
            });
            at = task.to.point;
            free = schedule.end[t.index()];
            came_from = format!("the end of task \"{}\"", task.name);
        }
        robots.push(RobotPlan {
            name: robot.name.clone(),
            legs,
        });
    }
    Ok(SolutionFile::solved(
        problem.name(),
        schedule.makespan,
        allocation,
        plans,
        robots,
    ))
}

/// A solution file saying there is no solution, and why.
pub fn unsolved_file(problem: &Problem, status: Status, reason: String) -> SolutionFile {
    SolutionFile {
        format: SOLUTION_FORMAT.to_string(),
        problem: problem.name().to_string(),
        status,
        reason: Some(reason),
        makespan: None,
        allocation: None,
        tasks: None,
        robots: None,
        stats: serde_json::Map::new(),
    }
}

/// The solution file of a given allocation (what `itags schedule` writes):
/// `solved` with its schedule and paths, or `infeasible` saying which
/// requirements it leaves unmet or which move cannot be made. `planner` and
/// `seed` are those `motion` was built with, recorded in the stats.
pub fn allocation_solution(
    problem: &Problem,
    motion: &Motion,
    alloc: &Allocation,
    planner: PlannerKind,
    seed: u64,
) -> SolutionFile {
    let clock = Instant::now();
    let unmet = shortfalls(problem, alloc);
    let mut solution = if !unmet.is_empty() {
        let list: Vec<String> = unmet
            .iter()
            .map(|s| {
                format!(
                    "task \"{}\" needs {} {}, its coalition has {}",
                    s.task, s.name, s.need, s.given
                )
            })
            .collect();
        let why = format!(
            "the allocation leaves requirements unmet: {}",
            list.join("; ")
        );
        unsolved_file(problem, Status::Infeasible, why)
    } else {
        let scheduler = Scheduler::new(problem, motion, TabuParams::default());
        match scheduler
            .schedule(alloc)
            .and_then(|s| solution_file(problem, motion, alloc, &s))
        {
            Ok(solution) => solution,
            Err(e) => unsolved_file(problem, Status::Infeasible, e.to_string()),
        }
    };
    let m = motion.stats();
    solution.set_stats(&ScheduleStats {
        algorithm: "schedule",
        planner,
        seed,
        seconds: clock.elapsed().as_secs_f64(),
        motion_queries: m.queries,
        motion_cache_hits: m.hits,
        motion_seconds: m.planning_seconds,
    });
    solution
}

/// The `stats` of a solution file written by [`allocation_solution`].
#[derive(Serialize)]
struct ScheduleStats {
    algorithm: &'static str,
    planner: PlannerKind,
    seed: u64,
    seconds: f64,
    motion_queries: u64,
    motion_cache_hits: u64,
    motion_seconds: f64,
}

//! CCF, later renamed CTS (cluster-based task scheduling; Capezzuto et al.
//! 2020): at each time step every free robot heads for the nearest task it
//! can reach that is not complete, preferring tasks nobody is on yet, and a
//! task takes at most one new robot per step; the robots at a task work on
//! it, it progresses by u(t, c) per second while they do, and it is
//! complete when its workload is done, freeing its robots.

use super::preprocess::Graph;
use super::timeline::Timeline;
use super::{Clock, Sim, Stop};
use crate::problem::{PointId, RobotId, TaskId};

#[derive(Clone, Copy, Debug, PartialEq)]
enum State {
    Free,
    /// On the way to a task's `from`, there at step `arrive`.
    Reaching {
        task: usize,
        arrive: u64,
    },
    /// At a task's `from`, waiting for enough robots (or a mutex partner).
    Working(usize),
    /// In the coalition of a task that has started, until it ends.
    InCoalition(usize),
    /// At a task that started without it: held there, outside the
    /// coalition, until the task ends.
    Joined(usize),
}

#[derive(Clone, Copy, Debug)]
struct Robot {
    /// Where the robot is, or where it is going.
    at: PointId,
    state: State,
}

pub(crate) fn run<'g, 'p>(g: &'g Graph<'p>, clock: &Clock) -> Sim<'g, 'p> {
    let mut robots: Vec<Robot> = g
        .problem
        .robots()
        .iter()
        .map(|r| Robot {
            at: r.at.point,
            state: State::Free,
        })
        .collect();
    let mut tl = Timeline::new(g);
    let mut k = 0u64;
    let stop = loop {
        let mut changed = free_finished(&mut tl, &mut robots, k);
        changed |= tl.start_milestones(k);
        if let Some(stop) = clock.stop_at(&tl, k) {
            break stop;
        }
        changed |= arrive(&mut tl, &mut robots, k);
        changed |= head_for_tasks(&mut tl, &mut robots, k);
        changed |= start_work(&mut tl, &mut robots, k);
        if changed {
            k += 1;
            continue;
        }
        match next_event(&tl, &robots, k) {
            Some(next) => k = next,
            None => break Stop::Stuck,
        }
    };
    finish(tl, &robots, stop, k)
}

/// Robots of tasks complete at step `k` are free again (coalition members
/// at the task's `to`); whether any was.
fn free_finished(tl: &mut Timeline, robots: &mut [Robot], k: u64) -> bool {
    let mut changed = false;
    for robot in robots.iter_mut() {
        match robot.state {
            State::InCoalition(t) if tl.complete(t, k) => {
                *robot = Robot {
                    at: tl.g.problem.tasks()[t].to.point,
                    state: State::Free,
                };
                changed = true;
            }
            State::Joined(t) if tl.complete(t, k) => {
                robot.state = State::Free;
                changed = true;
            }
            _ => {}
        }
    }
    changed
}

/// Robots due at step `k` arrive (at a task that ended meanwhile: a wasted
/// trip); whether any did.
fn arrive(tl: &mut Timeline, robots: &mut [Robot], k: u64) -> bool {
    let mut changed = false;
    for (r, robot) in robots.iter_mut().enumerate() {
        if let State::Reaching { task, arrive } = robot.state {
            if arrive <= k {
                robot.state = arrived(tl, r, task, k);
                changed = true;
            }
        }
    }
    changed
}

/// Each free robot, in index order, takes the nearest task; a task takes at
/// most one new robot per step. Whether any robot set out.
fn head_for_tasks(tl: &mut Timeline, robots: &mut [Robot], k: u64) -> bool {
    let mut changed = false;
    let mut taken = vec![false; tl.g.problem.tasks().len()];
    for r in 0..robots.len() {
        if robots[r].state != State::Free {
            continue;
        }
        let Some((t, steps)) = nearest_task(tl, robots, r, k, &taken) else {
            continue;
        };
        taken[t] = true;
        let from = tl.g.problem.tasks()[t].from.point;
        tl.hop(r, (robots[r].at, from), (k, k + steps), t);
        robots[r] = Robot {
            at: from,
            state: if steps == 0 {
                arrived(tl, r, t, k)
            } else {
                State::Reaching {
                    task: t,
                    arrive: k + steps,
                }
            },
        };
        changed = true;
    }
    changed
}

/// Work starts once the robots at a task meet its traits (u > 0) and no
/// mutex partner is in the way; the coalition and its rate are then fixed.
/// Whether any task started.
fn start_work(tl: &mut Timeline, robots: &mut [Robot], k: u64) -> bool {
    let g = tl.g;
    let mut changed = false;
    for t in 0..g.problem.tasks().len() {
        if tl.tasks[t].is_some() || g.is_milestone(t) {
            continue;
        }
        let workers = working_at(robots, t);
        let Some(steps) = g.work_steps(t, &workers) else {
            continue;
        };
        if workers.is_empty() || tl.earliest_start(t, k, steps) != k {
            continue;
        }
        for &r in &workers {
            robots[r].state = State::InCoalition(t);
        }
        tl.join(t, &workers);
        tl.commit(t, k, steps, workers);
        changed = true;
    }
    changed
}

/// When nothing happened at step `k`, nothing will until a robot arrives or
/// a task ends: the first such step, or None if neither is coming.
fn next_event(tl: &Timeline, robots: &[Robot], k: u64) -> Option<u64> {
    let arrival = robots
        .iter()
        .filter_map(|r| match r.state {
            State::Reaching { arrive, .. } => Some(arrive),
            _ => None,
        })
        .min();
    tl.next_completion(k).into_iter().chain(arrival).min()
}

/// What robot `r` arriving at task `t` at step `k` does: waits for it to
/// start, is held by it while it runs (both count as working on it), or, if
/// it has ended, is free.
fn arrived(tl: &mut Timeline, r: usize, t: usize, k: u64) -> State {
    let state = match tl.tasks[t] {
        None => State::Working(t),
        Some(_) if tl.complete(t, k) => return State::Free,
        Some(_) => State::Joined(t),
    };
    tl.worked.assign(TaskId::from(t), RobotId::from(r));
    state
}

/// The robots at task `t`'s `from`, waiting for it to start.
fn working_at(robots: &[Robot], t: usize) -> Vec<usize> {
    (0..robots.len())
        .filter(|&r| robots[r].state == State::Working(t))
        .collect()
}

/// Whether some robot is on its way to, waiting at or working on task `t`.
fn allocated(tl: &Timeline, robots: &[Robot], t: usize) -> bool {
    tl.tasks[t].is_some()
        || robots.iter().any(|r| match r.state {
            State::Reaching { task, .. } | State::Working(task) | State::Joined(task) => task == t,
            _ => false,
        })
}

/// The task free robot `r` goes to at step `k`, and the steps to get
/// there: among the available tasks not complete, not taken by another
/// robot this step, that it can reach and execute, one nobody is on yet if
/// there is any, the nearest by arrival, then the lowest index.
fn nearest_task(
    tl: &Timeline,
    robots: &[Robot],
    r: usize,
    k: u64,
    taken: &[bool],
) -> Option<(usize, u64)> {
    let g = tl.g;
    (0..g.problem.tasks().len())
        .filter(|&t| {
            !taken[t]
                && !tl.complete(t, k)
                && !g.is_milestone(t)
                && g.can_serve(r, t)
                && tl.available(t, k)
        })
        .filter_map(|t| {
            let steps = g.travel_steps(r, robots[r].at, g.problem.tasks()[t].from.point)?;
            Some((allocated(tl, robots, t), steps, t))
        })
        .min()
        .map(|(_, steps, t)| (t, steps))
}

/// The run as it stands, with why each unfinished task is unfinished.
fn finish<'g, 'p>(tl: Timeline<'g, 'p>, robots: &[Robot], stop: Stop, k: u64) -> Sim<'g, 'p> {
    let g = tl.g;
    let names = |rs: &[usize]| {
        let quoted: Vec<String> = rs
            .iter()
            .map(|&r| format!("\"{}\"", g.problem.robots()[r].name))
            .collect();
        quoted.join(", ")
    };
    let mut why = Vec::new();
    for t in 0..g.problem.tasks().len() {
        if tl.complete(t, k) {
            continue;
        }
        let workers = working_at(robots, t);
        let text = if let Some(c) = &tl.tasks[t] {
            format!("started, would end at {} s", c.end)
        } else if let Some(waits) = super::waits_for(&tl, t, k) {
            waits
        } else if !workers.is_empty() && !g.meets(t, &workers) {
            format!(
                "robots [{}] wait at it with only {}",
                names(&workers),
                g.shortfall(t, &workers)
            )
        } else if !workers.is_empty() {
            format!(
                "robots [{}] wait at it for a mutex partner",
                names(&workers)
            )
        } else if allocated(&tl, robots, t) {
            "robots are on their way".to_string()
        } else {
            let free: Vec<usize> = (0..robots.len())
                .filter(|&r| robots[r].state == State::Free && g.can_serve(r, t))
                .collect();
            if !free.is_empty() {
                format!("robots [{}] are free but cannot reach it", names(&free))
            } else if (0..robots.len()).any(|r| g.can_serve(r, t)) {
                "no robot came: every robot that could execute it is held at another task"
                    .to_string()
            } else {
                "no robot can execute it".to_string()
            }
        };
        why.push(format!("task \"{}\": {text}", g.problem.tasks()[t].name));
    }
    Sim {
        timeline: tl,
        stop,
        step: k,
        why,
    }
}

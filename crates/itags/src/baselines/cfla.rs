//! CFLA (Ramchurn et al. 2010) and CFLA2 (Capezzuto et al. 2020): at each
//! time step, the earliest-completion-first (ECF) coalition of every
//! unallocated task, a one-step look-ahead that scores each task by the
//! tasks still completable after it, and one allocation: the best task gets
//! its ECF coalition, which travels there, works, and is free again at the
//! task's end.

use std::ops::ControlFlow;

use super::preprocess::Graph;
use super::timeline::Timeline;
use super::{Clock, Sim, Stop};
use crate::problem::PointId;

/// Where a robot is (or will be, once its task ends) and from which step it
/// is free.
#[derive(Clone, Copy, Debug)]
struct Robot {
    at: PointId,
    free_from: u64,
}

/// A task's ECF coalition as of the current step: who, when work can
/// start, and for how many steps.
#[derive(Clone, Debug)]
struct Ecf {
    task: usize,
    coalition: Vec<usize>,
    start: u64,
    steps: u64,
}

impl Ecf {
    fn end(&self) -> u64 {
        self.start + self.steps
    }
}

/// Runs CFLA, or CFLA2 when `improved`.
pub(crate) fn run<'g, 'p>(g: &'g Graph<'p>, improved: bool, clock: &Clock) -> Sim<'g, 'p> {
    let mut robots: Vec<Robot> = g
        .problem
        .robots()
        .iter()
        .map(|r| Robot {
            at: r.at.point,
            free_from: 0,
        })
        .collect();
    let mut tl = Timeline::new(g);
    let weights = look_ahead_weights(g, improved);
    let mut k = 0u64;
    let stop = loop {
        tl.start_milestones(k);
        if let Some(stop) = clock.stop_at(&tl, k) {
            break stop;
        }
        let mut best: Option<(f64, Ecf)> = None;
        for t in 0..g.problem.tasks().len() {
            if tl.tasks[t].is_some() || g.is_milestone(t) || !tl.available(t, k) {
                continue;
            }
            let Ok(found) = ecf(&tl, &robots, t, k, clock) else {
                return finish(tl, &robots, clock.limit(), k);
            };
            let Some(e) = found else { continue };
            let degree = degree(&tl, &robots, &e, &weights);
            // Ties go to the lowest task index, as the authors' code does.
            if best.as_ref().is_none_or(|(d, _)| degree > *d) {
                best = Some((degree, e));
            }
        }
        match best {
            Some((_, e)) => {
                allocate(&mut tl, &mut robots, e, k);
                k += 1;
            }
            // Nothing can be allocated until a busy coalition is free again.
            None => match tl.next_completion(k) {
                Some(next) => k = next,
                None => break Stop::Stuck,
            },
        }
    };
    finish(tl, &robots, stop, k)
}

/// The weight of each task in the look-ahead: 1 in CFLA; in CFLA2,
/// 2 - z(w_t), with z the workload normalised to [0, 1] over the tasks, so
/// that light tasks count up to twice as much (z = 0 when every workload is
/// the same, as after the paper's preprocessing).
fn look_ahead_weights(g: &Graph, improved: bool) -> Vec<f64> {
    let work: Vec<f64> = (0..g.workload.len())
        .filter(|&t| !g.is_milestone(t))
        .map(|t| g.workload[t])
        .collect();
    let lo = work.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = work.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    g.workload
        .iter()
        .map(|&w| match improved {
            false => 1.0,
            true if hi > lo => 2.0 - (w - lo) / (hi - lo),
            true => 2.0,
        })
        .collect()
}

/// The ECF coalition of task `t` at step `k` among the free robots that can
/// reach and execute it: the smallest size at which some coalition meets
/// the traits, and of that size the one that completes first (ties: the
/// lexicographically first by robot index). Err when the time limit passes.
fn ecf(
    tl: &Timeline,
    robots: &[Robot],
    t: usize,
    k: u64,
    clock: &Clock,
) -> Result<Option<Ecf>, ()> {
    let g = tl.g;
    let from = g.problem.tasks()[t].from.point;
    let eligible: Vec<(usize, u64)> = (0..robots.len())
        .filter(|&r| robots[r].free_from <= k && g.can_serve(r, t))
        .filter_map(|r| Some((r, k + g.travel_steps(r, robots[r].at, from)?)))
        .collect();
    let everyone: Vec<usize> = eligible.iter().map(|e| e.0).collect();
    if !g.meets(t, &everyone) {
        return Ok(None);
    }
    let mut members = Vec::with_capacity(eligible.len());
    let mut tried = 0u64;
    for size in 1..=eligible.len() {
        let mut best: Option<Ecf> = None;
        let flow = combinations(eligible.len(), size, |pick| {
            tried += 1;
            if tried % 1024 == 0 && clock.expired() {
                return ControlFlow::Break(());
            }
            members.clear();
            members.extend(pick.iter().map(|&i| eligible[i].0));
            let Some(steps) = g.work_steps(t, &members) else {
                return ControlFlow::Continue(());
            };
            let arrive = pick.iter().map(|&i| eligible[i].1).max().unwrap_or(k);
            let start = tl.earliest_start(t, arrive, steps);
            if best.as_ref().is_none_or(|b| start + steps < b.end()) {
                best = Some(Ecf {
                    task: t,
                    coalition: members.clone(),
                    start,
                    steps,
                });
            }
            ControlFlow::Continue(())
        });
        if flow.is_break() {
            return Err(());
        }
        if best.is_some() {
            return Ok(best);
        }
    }
    Ok(None)
}

/// Calls `f` on every `size`-subset of 0..n, in lexicographic order, until
/// it breaks.
fn combinations(
    n: usize,
    size: usize,
    mut f: impl FnMut(&[usize]) -> ControlFlow<()>,
) -> ControlFlow<()> {
    if size > n {
        return ControlFlow::Continue(());
    }
    let mut pick: Vec<usize> = (0..size).collect();
    loop {
        f(&pick)?;
        let Some(i) = (0..size).rev().find(|&i| pick[i] < n - size + i) else {
            return ControlFlow::Continue(());
        };
        pick[i] += 1;
        for j in i + 1..size {
            pick[j] = pick[j - 1] + 1;
        }
    }
}

/// The one-step look-ahead: the weighted number of other unallocated tasks
/// that could still be completed once `e.task` is, by the robots free at
/// that moment (its coalition, now at the task's `to`, and every robot free
/// by then, where it will be) that can reach and execute them. A task
/// counts only if its predecessors will all be complete by then (allocated
/// already, or this task, or milestones behind those).
fn degree(tl: &Timeline, robots: &[Robot], e: &Ecf, weights: &[f64]) -> f64 {
    let g = tl.g;
    let net = g.problem.network();
    let end = e.end();
    let to = g.problem.tasks()[e.task].to.point;
    let free: Vec<(usize, PointId)> = (0..robots.len())
        .filter_map(|r| {
            if e.coalition.contains(&r) {
                Some((r, to))
            } else {
                (robots[r].free_from <= end).then_some((r, robots[r].at))
            }
        })
        .collect();
    let mut done = vec![false; g.problem.tasks().len()];
    for &t in net.topological_order() {
        let preds = net.predecessors(t).iter().all(|&a| done[a]);
        done[t] = t == e.task || tl.tasks[t].is_some() || (g.is_milestone(t) && preds);
    }
    let mut degree = 0.0;
    let mut members = Vec::with_capacity(free.len());
    for (v, weight) in weights.iter().enumerate() {
        if v == e.task
            || tl.tasks[v].is_some()
            || g.is_milestone(v)
            || !net.predecessors(v).iter().all(|&a| done[a])
        {
            continue;
        }
        let from = g.problem.tasks()[v].from.point;
        members.clear();
        members.extend(
            free.iter()
                .filter(|&&(r, at)| g.can_serve(r, v) && g.travel(r, at, from).is_some())
                .map(|&(r, _)| r),
        );
        // Some coalition of them completes v exactly when all of them meet
        // its traits: there are no deadlines.
        if g.meets(v, &members) {
            degree += weight;
        }
    }
    degree
}

/// The coalition leaves now, waits at the task's `from` until all have
/// come (and mutex partners are done), works, and is free at its `to`.
fn allocate(tl: &mut Timeline, robots: &mut [Robot], e: Ecf, k: u64) {
    let task = &tl.g.problem.tasks()[e.task];
    let (from, to) = (task.from.point, task.to.point);
    for &r in &e.coalition {
        let steps = tl.g.travel_steps(r, robots[r].at, from).unwrap_or(0);
        tl.hop(r, (robots[r].at, from), (k, k + steps), e.task);
        robots[r] = Robot {
            at: to,
            free_from: e.end(),
        };
    }
    tl.join(e.task, &e.coalition);
    tl.commit(e.task, e.start, e.steps, e.coalition);
}

/// The run as it stands, with why each unfinished task is unfinished.
fn finish<'g, 'p>(tl: Timeline<'g, 'p>, robots: &[Robot], stop: Stop, k: u64) -> Sim<'g, 'p> {
    let g = tl.g;
    let mut why = Vec::new();
    for t in 0..g.problem.tasks().len() {
        if tl.complete(t, k) {
            continue;
        }
        let name = &g.problem.tasks()[t].name;
        let text = if let Some(c) = &tl.tasks[t] {
            format!("allocated, would end at {} s", c.end)
        } else if let Some(waits) = super::waits_for(&tl, t, k) {
            waits
        } else {
            let from = g.problem.tasks()[t].from.point;
            let able: Vec<usize> = (0..robots.len())
                .filter(|&r| g.can_serve(r, t) && g.travel(r, robots[r].at, from).is_some())
                .collect();
            if able.is_empty() {
                "no robot can reach it from where the robots are and execute it".to_string()
            } else {
                format!(
                    "the robots that can reach it have only {}",
                    g.shortfall(t, &able)
                )
            }
        };
        why.push(format!("task \"{name}\": {text}"));
    }
    Sim {
        timeline: tl,
        stop,
        step: k,
        why,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::Clock;
    use crate::motion::{Motion, PlannerKind};
    use crate::problem::Problem;

    /// One robot (payload 1, speed 1) at x = 0; b at x = 1 and a at x = 2
    /// (1 s each) are available; x (x = 3) follows a, y (x = 4) follows b.
    fn problem() -> Problem {
        let text = r#"{"format": "itags-problem/1", "name": "weights", "traits": ["p"], "map": "open",
          "species": [{"name": "s", "traits": {"p": 1}, "speed": 1, "space": "ground"}],
          "robots": [{"name": "r", "species": "s", "at": [0, 0]}],
          "tasks": [{"name": "b", "requires": {"p": 1}, "duration": 1, "from": [1, 0]},
                    {"name": "a", "requires": {"p": 1}, "duration": 1, "from": [2, 0]},
                    {"name": "x", "requires": {"p": 1}, "duration": 1, "from": [3, 0]},
                    {"name": "y", "requires": {"p": 1}, "duration": 1, "from": [4, 0]}],
          "precedence": [["a", "x"], ["b", "y"]]}"#;
        Problem::parse(text, None).unwrap().0
    }

    #[test]
    fn cfla2_weights_light_tasks_up_to_twice() {
        // Workloads 1, 1, 1, 5: z = (w - 1) / 4 = 0, 0, 0, 1.
        let p = problem();
        let motion = Motion::new(&p, PlannerKind::Straight, 0);
        let mut g = Graph::build(&p, &motion, 1.0, &Default::default()).unwrap();
        assert_eq!(look_ahead_weights(&g, true), vec![2.0; 4]);
        assert_eq!(look_ahead_weights(&g, false), vec![1.0; 4]);
        g.workload = vec![1.0, 1.0, 1.0, 5.0];
        assert_eq!(look_ahead_weights(&g, true), vec![2.0, 2.0, 2.0, 1.0]);
    }

    #[test]
    fn cfla2_prefers_the_task_that_leaves_light_tasks() {
        // Step 0: ECF(b) = r, [1, 2]; ECF(a) = r, [2, 3]. CFLA: degree(b) =
        // a + y = 2 and degree(a) = b + x = 2, a tie: b (lower index).
        // CFLA2 with y's workload 5: degree(b) = 2 + 1 = 3, degree(a) =
        // 2 + 2 = 4: a. The durations do not change (u scales with w).
        let p = problem();
        let motion = Motion::new(&p, PlannerKind::Straight, 0);
        let mut g = Graph::build(&p, &motion, 1.0, &Default::default()).unwrap();
        g.workload = vec![1.0, 1.0, 1.0, 5.0];
        let clock = Clock {
            deadline: Default::default(),
        };
        let first = |improved| {
            let sim = run(&g, improved, &clock);
            assert_eq!(sim.stop, Stop::Done);
            let t = sim.timeline.hops[0][0].task;
            (t, sim.timeline.tasks[t].as_ref().map(|c| c.start))
        };
        assert_eq!(first(false), (0, Some(1.0)));
        assert_eq!(first(true), (1, Some(2.0)));
    }
}

//! What a baseline run commits to, shared by the algorithms: each task's
//! interval and coalition, each robot's trips, precedence and mutex as the
//! runs see them, milestones, and the solution file written from it all.

use std::collections::BTreeMap;

use super::preprocess::{Graph, before, steps_for};
use super::{TaskTrace, Trace, Trip};
use crate::motion::Motion;
use crate::problem::{Allocation, PointId, RobotId, TaskId};
use crate::schedule::Schedule;
use crate::solution::{Leg, RobotPlan, SolutionFile, TaskPlan};

/// A task whose work has started: its interval is fixed.
#[derive(Clone, Debug)]
pub(crate) struct Committed {
    pub start: f64,
    pub end: f64,
    /// The first step at which the task counts as complete.
    pub end_step: u64,
    pub coalition: Vec<usize>,
}

/// One move of a robot between two locations, in steps.
#[derive(Clone, Debug)]
pub(crate) struct Hop {
    pub from: PointId,
    pub to: PointId,
    pub depart: u64,
    pub arrive: u64,
    /// The task the robot was sent to.
    pub task: usize,
    /// Whether it joined that task's coalition on arrival.
    pub joined: bool,
}

/// A run so far: what each task and robot is committed to.
pub(crate) struct Timeline<'g, 'p> {
    pub g: &'g Graph<'p>,
    pub tasks: Vec<Option<Committed>>,
    pub hops: Vec<Vec<Hop>>,
    /// Robots that worked on each task: were there before it ended.
    pub worked: Allocation,
}

impl<'g, 'p> Timeline<'g, 'p> {
    pub fn new(g: &'g Graph<'p>) -> Timeline<'g, 'p> {
        Timeline {
            g,
            tasks: vec![None; g.problem.tasks().len()],
            hops: vec![Vec::new(); g.problem.robots().len()],
            worked: Allocation::for_problem(g.problem),
        }
    }

    /// Seconds at step `k`.
    pub fn time(&self, k: u64) -> f64 {
        k as f64 * self.g.step
    }

    pub fn complete(&self, t: usize, k: u64) -> bool {
        self.tasks[t].as_ref().is_some_and(|c| c.end_step <= k)
    }

    pub fn all_complete(&self, k: u64) -> bool {
        (0..self.tasks.len()).all(|t| self.complete(t, k))
    }

    /// Every predecessor of `t` is complete at step `k`.
    pub fn available(&self, t: usize, k: u64) -> bool {
        self.g
            .problem
            .network()
            .predecessors(t)
            .iter()
            .all(|&a| self.complete(a, k))
    }

    /// Seconds at which `t` ends when it starts at step `s` and takes `n`
    /// steps; a milestone takes exactly its duration.
    fn end_time(&self, t: usize, s: u64, n: u64) -> f64 {
        if self.g.is_milestone(t) {
            self.time(s) + self.g.problem.tasks()[t].duration
        } else {
            self.time(s + n)
        }
    }

    /// The first step from `from` at which `t`, taking `n` steps, overlaps
    /// no committed mutex partner.
    pub fn earliest_start(&self, t: usize, from: u64, n: u64) -> u64 {
        let mut s = from;
        loop {
            let (a, b) = (self.time(s), self.end_time(t, s, n));
            let blocker = self.g.mutex[t]
                .iter()
                .filter_map(|&p| self.tasks[p].as_ref())
                .filter(|c| before(c.start, b) && before(a, c.end))
                .map(|c| c.end_step)
                .max();
            match blocker {
                None => return s,
                Some(e) => s = e.max(s + 1),
            }
        }
    }

    /// Fixes `t`'s interval: start at step `s`, `n` steps of work.
    pub fn commit(&mut self, t: usize, s: u64, n: u64, coalition: Vec<usize>) {
        for &r in &coalition {
            self.worked.assign(TaskId::from(t), RobotId::from(r));
        }
        self.tasks[t] = Some(Committed {
            start: self.time(s),
            end: self.end_time(t, s, n),
            end_step: s + n,
            coalition,
        });
    }

    /// Milestones need no robot: each starts as soon as its predecessors are
    /// complete and no mutex partner is in the way, and takes its duration.
    /// Chains of instant milestones all finish at `k`. True if any started.
    pub fn start_milestones(&mut self, k: u64) -> bool {
        let mut any = false;
        loop {
            let mut progress = false;
            for &t in self.g.problem.network().topological_order() {
                if self.tasks[t].is_none() && self.g.is_milestone(t) && self.available(t, k) {
                    let n = steps_for(self.g.problem.tasks()[t].duration, self.g.step);
                    let s = self.earliest_start(t, k, n);
                    self.commit(t, s, n, Vec::new());
                    progress = true;
                }
            }
            if !progress {
                return any;
            }
            any = true;
        }
    }

    /// The first step after `k` at which a committed task completes.
    pub fn next_completion(&self, k: u64) -> Option<u64> {
        self.tasks
            .iter()
            .flatten()
            .map(|c| c.end_step)
            .filter(|&e| e > k)
            .min()
    }

    /// Robot `r` moves from `from` to `to` between steps `depart` and
    /// `arrive`, sent to task `task`.
    pub fn hop(
        &mut self,
        r: usize,
        (from, to): (PointId, PointId),
        (depart, arrive): (u64, u64),
        task: usize,
    ) {
        self.hops[r].push(Hop {
            from,
            to,
            depart,
            arrive,
            task,
            joined: false,
        });
    }

    /// The robots of `coalition` join task `t`: each one's last hop brought
    /// it to the task.
    pub fn join(&mut self, t: usize, coalition: &[usize]) {
        for &r in coalition {
            if let Some(h) = self.hops[r].last_mut().filter(|h| h.task == t) {
                h.joined = true;
            }
        }
    }

    /// Whether any robot was ever sent to task `t`.
    pub fn sent(&self, t: usize) -> bool {
        self.hops.iter().flatten().any(|h| h.task == t)
    }

    /// What happened, as of step `k`, in seconds.
    pub fn trace(&self, k: u64) -> Trace {
        let robot = |r: &usize| RobotId::from(*r);
        Trace {
            tasks: self
                .tasks
                .iter()
                .enumerate()
                .map(|(t, c)| match c {
                    Some(c) => TaskTrace {
                        start: Some(c.start),
                        end: Some(c.end),
                        completed: self.complete(t, k),
                        coalition: c.coalition.iter().map(robot).collect(),
                    },
                    None => TaskTrace {
                        start: None,
                        end: None,
                        completed: false,
                        coalition: Vec::new(),
                    },
                })
                .collect(),
            trips: self
                .hops
                .iter()
                .map(|hops| {
                    hops.iter()
                        .map(|h| Trip {
                            from: h.from,
                            to: h.to,
                            depart: self.time(h.depart),
                            arrive: self.time(h.arrive),
                            task: TaskId::from(h.task),
                            joined: h.joined,
                        })
                        .collect()
                })
                .collect(),
        }
    }

    /// The schedule of a complete run: tasks by start, then end, then
    /// precedence (a linear extension of it, as [`Schedule`] wants).
    pub fn schedule(&self) -> Schedule {
        let net = self.g.problem.network();
        let mut rank = vec![0usize; self.tasks.len()];
        for (i, &t) in net.topological_order().iter().enumerate() {
            rank[t] = i;
        }
        let times: Vec<(f64, f64)> = self
            .tasks
            .iter()
            .map(|c| c.as_ref().map_or((0.0, 0.0), |c| (c.start, c.end)))
            .collect();
        let mut order: Vec<usize> = (0..self.tasks.len()).collect();
        order.sort_by(|&a, &b| {
            times[a]
                .0
                .total_cmp(&times[b].0)
                .then(times[a].1.total_cmp(&times[b].1))
                .then(rank[a].cmp(&rank[b]))
        });
        Schedule {
            order: order.into_iter().map(TaskId::from).collect(),
            start: times.iter().map(|x| x.0).collect(),
            end: times.iter().map(|x| x.1).collect(),
            makespan: times.iter().map(|x| x.1).fold(0.0, f64::max),
        }
    }

    /// The solution file of a complete run. A robot's leg to a task is every
    /// hop since its previous coalition ended, wasted trips included: the
    /// paths joined end to end, departing when the first hop did and
    /// arriving when the last did.
    pub fn solution(&self, motion: &Motion) -> Result<(SolutionFile, Schedule), String> {
        let p = self.g.problem;
        let schedule = self.schedule();
        let name = |r: usize| p.robots()[r].name.clone();
        let path = |r: usize, a: PointId, b: PointId| {
            let species = p.robots()[r].species;
            motion.path(species, a, b).map_err(|e| {
                format!(
                    "robot \"{}\" has no path from {} to {}: {}",
                    name(r),
                    p.point(a),
                    p.point(b),
                    motion.explain(species, &e)
                )
            })
        };
        let mut allocation = BTreeMap::new();
        let mut plans = Vec::new();
        for &t in &schedule.order {
            let task = &p.tasks()[t.index()];
            let c = self.tasks[t.index()]
                .as_ref()
                .ok_or_else(|| format!("task \"{}\" never started", task.name))?;
            let mut paths = BTreeMap::new();
            for &r in &c.coalition {
                paths.insert(name(r), path(r, task.from.point, task.to.point)?);
            }
            let names: Vec<String> = c.coalition.iter().map(|&r| name(r)).collect();
            allocation.insert(task.name.clone(), names.clone());
            plans.push(TaskPlan {
                name: task.name.clone(),
                coalition: names,
                start: c.start,
                end: c.end,
                paths,
            });
        }
        let mut robots = Vec::new();
        for (r, hops) in self.hops.iter().enumerate() {
            let mut legs = Vec::new();
            let mut pending: Vec<&Hop> = Vec::new();
            for hop in hops {
                pending.push(hop);
                if !hop.joined {
                    continue;
                }
                let mut joined = Vec::new();
                for h in &pending {
                    let piece = path(r, h.from, h.to)?;
                    let skip = usize::from(joined.last() == piece.first());
                    joined.extend_from_slice(&piece[skip.min(piece.len())..]);
                }
                legs.push(Leg {
                    to_task: p.tasks()[hop.task].name.clone(),
                    depart: self.time(pending[0].depart),
                    arrive: self.time(hop.arrive),
                    path: joined,
                });
                pending.clear();
            }
            robots.push(RobotPlan {
                name: name(r),
                legs,
            });
        }
        let file = SolutionFile::solved(p.name(), schedule.makespan, allocation, plans, robots);
        Ok((file, schedule))
    }
}

//! The improvement phase's large neighbourhood search over allocation and
//! order together (`--improve`).
//!
//! An iteration ruins a few tasks of the current solution (takes their
//! coalitions away; the tasks keep their places in the order, with no
//! robot to hold them there) and recreates them by best insertion
//! (`insert.rs`), which puts each new member at the best place of its
//! sequence. The ruined tasks are related, so that recreating them can
//! change how they share robots: random ones, tasks near one another, tasks
//! at about the same time, tasks of the critical path, or a string of one
//! robot's sequence. The candidate is accepted by late acceptance (no worse
//! than the current solution, or than the current one was a fixed number of
//! iterations ago), which lets the walk cross plateaus and climb out of
//! local minima; an accepted candidate's order is improved by tabu search.
//!
//! Several walkers search at once, one per thread (rayon), each with its
//! own random stream from the seed and its index. They go in rounds of a
//! fixed number of iterations each; between rounds the best solution is
//! taken, and a walker that has not bettered its own best for a while
//! starts again from the best of all. Nothing depends on the clock but when
//! to stop, so for one seed and thread count a run that ends by its
//! iteration limit gives the same answer every time.

use std::time::Instant;

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;

use super::insert::{BLINK, Builder, CHEAPEST, Pick};
use crate::problem::traits::task_mismatch;
use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::schedule::{Schedule, Scheduler};
use crate::stop::Deadline;

/// Iterations of each walker in a round.
pub(super) const ROUND: u64 = 16;
/// Late acceptance's history: a candidate may be as bad as the current
/// solution was this many iterations ago.
const HISTORY: usize = 32;
/// Rounds without a better best of its own before a walker starts again
/// from the best of all.
const RESTART_IDLE: u64 = 4;
/// The search stops when its best has not improved for this many
/// iterations of each walker per task it may ruin, or for as many rounds
/// as it took to find it if that is more.
const STALL: u64 = 200;
/// The most tasks one ruin takes away.
const MOST_RUINED: usize = 12;

/// What the search depends on besides the problem and the first solution.
#[derive(Clone, Copy, Debug)]
pub(super) struct LnsParams {
    /// The random streams' seed.
    pub(super) seed: u64,
    /// Tabu iterations on each accepted candidate's order.
    pub(super) tabu: usize,
    /// Stop after this many iterations in all, at the end of a round.
    pub(super) iterations: Option<u64>,
}

/// How the search went.
pub(super) struct LnsOutcome {
    pub(super) alloc: Allocation,
    pub(super) schedule: Schedule,
    /// Times the best of all got better.
    pub(super) improvements: u64,
    /// Seconds since the run began when it last did.
    pub(super) last: Option<f64>,
    /// Iterations done, over all walkers.
    pub(super) iterations: u64,
    /// Candidates accepted.
    pub(super) accepted: u64,
    /// Candidates recreated and scheduled.
    pub(super) evaluated: u64,
    /// The search stopped because its best stopped improving.
    pub(super) stalled: bool,
}

/// One walker: its random stream, current and best solutions, and late
/// acceptance's history.
struct Walker {
    rng: Pcg64Mcg,
    current: (Allocation, Schedule),
    best: (Allocation, Schedule),
    history: Vec<f64>,
    iterations: u64,
    accepted: u64,
    evaluated: u64,
    /// Rounds since its best last got better.
    idle: u64,
}

/// The problem's facts every ruin asks: the tasks worth ruining.
struct Ruins {
    /// Tasks that need robots and can be met more than one way.
    free: Vec<TaskId>,
}

/// The seed of walker `index`'s random stream.
fn stream(seed: u64, index: usize) -> u64 {
    let mut z = seed ^ (index as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Improves `start` until `deadline` or the iteration limit; `tick` hears
/// the best makespan after every round (for progress reports).
pub(super) fn lns(
    scheduler: &Scheduler,
    params: LnsParams,
    start: (Allocation, Schedule),
    clock: Instant,
    deadline: &Deadline,
    mut tick: impl FnMut(f64),
) -> LnsOutcome {
    let ruins = Ruins::new(scheduler.problem());
    let threads = rayon::current_num_threads().max(1);
    let mut walkers: Vec<Walker> = (0..threads)
        .map(|i| Walker::new(stream(params.seed, i), start.clone()))
        .collect();
    let mut out = LnsOutcome {
        alloc: start.0,
        schedule: start.1,
        improvements: 0,
        last: None,
        iterations: 0,
        accepted: 0,
        evaluated: 0,
        stalled: false,
    };
    if ruins.free.is_empty() {
        return out;
    }
    let stall = (STALL * ruins.free.len() as u64).div_ceil(ROUND);
    let (mut rounds, mut gained) = (0u64, 0u64);
    loop {
        if params.iterations.is_some_and(|n| out.iterations >= n) || deadline.passed() {
            break;
        }
        if rounds - gained >= stall.max(gained) {
            out.stalled = true;
            break;
        }
        rounds += 1;
        walkers
            .par_iter_mut()
            .for_each(|w| w.round(scheduler, &ruins, params.tabu, deadline));
        out.iterations = walkers.iter().map(|w| w.iterations).sum();
        out.accepted = walkers.iter().map(|w| w.accepted).sum();
        out.evaluated = walkers.iter().map(|w| w.evaluated).sum();
        let leader = (0..walkers.len())
            .min_by(|&a, &b| {
                let (x, y) = (walkers[a].best.1.makespan, walkers[b].best.1.makespan);
                x.total_cmp(&y).then(a.cmp(&b))
            })
            .expect("at least one walker");
        let best = &walkers[leader].best;
        if best.1.makespan < out.schedule.makespan * (1.0 - 1e-9) {
            (out.alloc, out.schedule) = best.clone();
            out.improvements += 1;
            gained = rounds;
            out.last = Some(clock.elapsed().as_secs_f64());
        }
        tick(out.schedule.makespan);
        for w in &mut walkers {
            if w.idle >= RESTART_IDLE && w.best.1.makespan > out.schedule.makespan {
                w.restart((out.alloc.clone(), out.schedule.clone()));
            }
        }
    }
    out
}

impl Walker {
    fn new(seed: u64, start: (Allocation, Schedule)) -> Walker {
        let m = start.1.makespan;
        Walker {
            rng: Pcg64Mcg::seed_from_u64(seed),
            best: start.clone(),
            current: start,
            history: vec![m; HISTORY],
            iterations: 0,
            accepted: 0,
            evaluated: 0,
            idle: 0,
        }
    }

    /// Goes on from `from` (the best of all), its history forgotten.
    fn restart(&mut self, from: (Allocation, Schedule)) {
        self.history.fill(from.1.makespan);
        self.best = from.clone();
        self.current = from;
        self.idle = 0;
    }

    /// One round of iterations (fewer if the deadline comes).
    fn round(&mut self, scheduler: &Scheduler, ruins: &Ruins, tabu: usize, deadline: &Deadline) {
        let before = self.best.1.makespan;
        for _ in 0..ROUND {
            if deadline.passed() {
                break;
            }
            self.iterate(scheduler, ruins, tabu, deadline);
        }
        if self.best.1.makespan < before {
            self.idle = 0;
        } else {
            self.idle += 1;
        }
    }

    /// Ruin, recreate, accept or not.
    fn iterate(&mut self, scheduler: &Scheduler, ruins: &Ruins, tabu: usize, deadline: &Deadline) {
        let slot = (self.iterations % self.history.len() as u64) as usize;
        self.iterations += 1;
        let tasks = ruins.choose(scheduler, &self.current, &mut self.rng);
        let Some(b) = recreate(scheduler, &self.current, &tasks, deadline, &mut self.rng) else {
            return;
        };
        self.evaluated += 1;
        let m = b.schedule.makespan;
        let now = self.current.1.makespan;
        if m <= now || m <= self.history[slot] {
            if let Some(next) = b.finish(tabu) {
                self.current = next;
                self.accepted += 1;
                if self.current.1.makespan < self.best.1.makespan {
                    self.best = self.current.clone();
                }
            }
        }
        let now = self.current.1.makespan;
        if now < self.history[slot] {
            self.history[slot] = now;
        }
    }
}

/// `current` with `tasks`' coalitions taken away and given again by best
/// insertion, the cheapest task first or in a random order.
fn recreate<'s, 'a>(
    scheduler: &'s Scheduler<'a>,
    current: &(Allocation, Schedule),
    tasks: &[TaskId],
    deadline: &Deadline,
    rng: &mut Pcg64Mcg,
) -> Option<Builder<'s, 'a>> {
    let mut alloc = current.0.clone();
    for &t in tasks {
        let members: Vec<RobotId> = alloc.coalition(t).collect();
        for r in members {
            alloc.unassign(t, r);
        }
    }
    let mut b = Builder::new(scheduler, alloc, Some(&current.1.order))?;
    b.blink = BLINK;
    let mut pending = tasks.to_vec();
    let pick = match rng.gen_range(0..3) {
        0 if pending.len() <= CHEAPEST => Pick::Cheapest,
        1 => Pick::InOrder,
        _ => {
            pending.shuffle(rng);
            Pick::Given
        }
    };
    b.recreate(pending, pick, deadline, rng)?;
    Some(b)
}

impl Ruins {
    fn new(problem: &Problem) -> Ruins {
        let free = (0..problem.tasks().len())
            .map(TaskId::from)
            .filter(|&t| !forced(problem, t))
            .collect();
        Ruins { free }
    }

    /// A few related tasks of `current` to ruin (at least one).
    fn choose(
        &self,
        scheduler: &Scheduler,
        current: &(Allocation, Schedule),
        rng: &mut Pcg64Mcg,
    ) -> Vec<TaskId> {
        let p = scheduler.problem();
        let most = (self.free.len() / 4)
            .clamp(2, MOST_RUINED)
            .min(self.free.len());
        let k = rng.gen_range(1..=most);
        let seed = self.free[rng.gen_range(0..self.free.len())];
        let schedule = &current.1;
        let mut tasks = match rng.gen_range(0..5) {
            0 => self.free.choose_multiple(rng, k).copied().collect(),
            1 => {
                let at = |t: TaskId| p.point(p.tasks()[t.index()].from.point);
                self.nearest(k, seed, |t| at(t).distance(at(seed)))
            }
            2 => {
                let start = |t: TaskId| schedule.start[t.index()];
                self.nearest(k, seed, |t| (start(t) - start(seed)).abs())
            }
            3 => self.critical(scheduler, current, k, rng),
            _ => self.string(p, current, k, rng),
        };
        if tasks.is_empty() {
            tasks.push(seed);
        }
        tasks
    }

    /// The `k` free tasks nearest `seed` by `distance` (`seed` first).
    fn nearest(&self, k: usize, seed: TaskId, distance: impl Fn(TaskId) -> f64) -> Vec<TaskId> {
        let mut by: Vec<(f64, TaskId)> = self.free.iter().map(|&t| (distance(t), t)).collect();
        by.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1 != seed).cmp(&(b.1 != seed))));
        by.into_iter().take(k).map(|(_, t)| t).collect()
    }

    /// Up to `k` free tasks of the critical path, a run of it from a random
    /// place.
    fn critical(
        &self,
        scheduler: &Scheduler,
        current: &(Allocation, Schedule),
        k: usize,
        rng: &mut Pcg64Mcg,
    ) -> Vec<TaskId> {
        let path = scheduler
            .prepare(&current.0)
            .and_then(|p| p.critical_path(&current.1.order))
            .unwrap_or_default();
        let path: Vec<TaskId> = path
            .into_iter()
            .filter(|t| self.free.binary_search(t).is_ok())
            .collect();
        if path.len() <= k {
            return path;
        }
        let from = rng.gen_range(0..=path.len() - k);
        path[from..from + k].to_vec()
    }

    /// Up to `k` consecutive free tasks of a random robot's sequence.
    fn string(
        &self,
        problem: &Problem,
        (alloc, schedule): &(Allocation, Schedule),
        k: usize,
        rng: &mut Pcg64Mcg,
    ) -> Vec<TaskId> {
        let r = RobotId::from(rng.gen_range(0..problem.robots().len()));
        let own: Vec<TaskId> = schedule
            .order
            .iter()
            .copied()
            .filter(|&t| alloc.has(t, r) && self.free.binary_search(&t).is_ok())
            .collect();
        if own.len() <= k {
            return own;
        }
        let from = rng.gen_range(0..=own.len() - k);
        own[from..from + k].to_vec()
    }
}

/// Whether task `t` needs no robot, or can be met only one way: by every
/// robot that brings any trait it requires (the end task of the `mrta`
/// benchmark, which every robot attends). Ruining it changes nothing.
fn forced(problem: &Problem, t: TaskId) -> bool {
    let mut able = Allocation::for_problem(problem);
    if task_mismatch(problem, &able, t) <= 0.0 {
        return true;
    }
    let q = problem.robot_traits();
    let need = problem.desired_traits().row(t.index());
    for r in (0..problem.robots().len()).map(RobotId::from) {
        let brings = need
            .iter()
            .zip(q.row(r.index()))
            .any(|(&n, &v)| n > 0.0 && v > 0.0);
        if brings {
            able.assign(t, r);
        }
    }
    let members: Vec<RobotId> = able.coalition(t).collect();
    members.into_iter().all(|r| {
        let mut without = able.clone();
        without.unassign(t, r);
        task_mismatch(problem, &without, t) > 0.0
    })
}

//! The workload bound: no robot's route ends after the makespan, and every
//! task must be covered by robots that have its traits.
//!
//! **Routes.** Robot r that attends the tasks S, in the order t1, ..., tk
//! (a task order settles every robot's sequence, so they do not overlap),
//! ends t_k no earlier than the sum over S of its execution time (the
//! duration plus at least r's own straight line from `from` to `to`, and at
//! least the slowest path any coalition able to meet the task needs) and of
//! the travel into each task, from its start for t1 and from the `to` of
//! t_(i-1) for the others, never shorter than the straight line. So the
//! makespan is at least that sum for every robot. Two facts shrink the
//! choices: t_(i-1) is never a task that t_i must precede; and a robot that
//! brings nothing a task requires can be taken off it (and off its route:
//! by the triangle inequality of straight lines the route only gets
//! shorter), so each robot's route may be taken to hold only tasks where it
//! is useful (or, for an allocation, a member).
//!
//! **Relaxation.** Write x_rt = 1 when r attends t and z_r(i, t) = 1 when r
//! goes from i (its start or a task) to t; each attended task has one way
//! in, and each task at most one way out (none unless attended), the start
//! at most one. For weights lambda >= 0 summing to 1 and multipliers
//! mu >= 0 on the ways out, the makespan of any solution is at least
//!
//! sum_r lambda_r load_r + sum_(r, i) mu_ri (out_ri - x_ri)   (out_r,start - 1 for the start)
//!
//! since the load is at most the makespan and each bracket is at most 0.
//! This equals the sum over tasks of sum over the coalition of
//! w_rt = lambda_r exec_rt - mu_rt + (lambda_r travel_r(i, t) + mu_ri) for
//! the way in i, minus sum_r mu_r,start; each w_rt is at least its least
//! value over the ways in that could be r's, and the coalition's sum at
//! least the cheapest coalition that meets the task ([`Cover`]). So the
//! bound is a Lagrangian relaxation: sound for every lambda and mu, the
//! best value found by its search (exponentiated gradient on lambda,
//! projected subgradient on mu) is taken, and no proof of convergence is
//! needed. With mu = 0 the travel into a task is simply the least over
//! its possible ways in; with mu the ways in must come from tasks the
//! robot attends, once each (the assignment relaxation of its route).
//!
//! **Coalitions.** A task's cheapest coalition is bounded from below: the
//! robots every coalition has (its members, and robots without which a
//! trait stays unmet) at their weights, every other robot of negative
//! weight, and the larger of an exact set cover (a DP over subsets) of the
//! traits that any one robot bringing them meets alone (0/1 skills) and
//! the fractional cover of each other trait alone, at the weights' positive
//! parts.
//!
//! **Effort.** The search's rounds, their stopping rules and the sizes
//! past which it keeps mu = 0 or shares the ways in of every task change
//! only how close it comes, never its soundness. When a greedy allocation's
//! busiest route (an upper bound on every value of the relaxation) is at
//! most the bound the caller already has, the search is skipped.

use cover::Cover;

use crate::problem::Problem;
use crate::problem::traits::TRAIT_TOLERANCE;

mod cover;

/// At most this many traits of a task are covered exactly, by a set-cover
/// DP over their subsets (2^5 states); any more are bounded one at a time.
const EXACT_TRAITS: usize = 5;

/// How much work the search may do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Effort {
    /// Once per solve.
    Problem,
    /// Once per search node: a tenth of that.
    Node,
}

impl Effort {
    /// Robot-task terms the search may evaluate over its rounds.
    fn budget(self) -> usize {
        match self {
            Effort::Problem => 2_000_000,
            Effort::Node => 200_000,
        }
    }

    /// Ways in the search may hold ([`Ways`]): beyond, it keeps mu = 0.
    fn ways(self) -> usize {
        match self {
            Effort::Problem => 2_000_000,
            Effort::Node => 100_000,
        }
    }

    /// Distance evaluations [`nearest`] may spend on robots' own ways in.
    fn nearest(self) -> usize {
        match self {
            Effort::Problem => 40_000_000,
            Effort::Node => 4_000_000,
        }
    }
}

/// Rounds of the search, at most and at least (size permitting).
const MAX_ROUNDS: usize = 400;
const MIN_ROUNDS: usize = 8;
/// The relative margin taken off the bound for rounding.
const ROUNDING: f64 = 1e-12;

/// The workload bound (module documentation) when each task `t` already
/// has the robots `members(t)` (every allocation that adds robots to them
/// is bounded) and executes for at least `exec[t]`, searching with
/// `effort`; `floor` is a bound known already, below which the search may
/// give up (its value is then of no use, but still sound). With a finite
/// `goal` only whether the result reaches it matters: the search is
/// skipped when it cannot, and stops when it does, so the result reaches
/// the goal exactly when the full search's would.
pub(super) fn workload_bound<'m>(
    problem: &Problem,
    members: impl Fn(usize) -> &'m [usize],
    exec: &[f64],
    (effort, floor, goal): (Effort, f64, f64),
) -> f64 {
    if problem.robots().is_empty() || problem.tasks().is_empty() || floor >= goal {
        return 0.0;
    }
    // No value of the relaxation is above a real allocation's busiest
    // route (module documentation): when one is at most the floor, or
    // short of the goal, the search cannot matter.
    let busiest = busiest_greedy(problem, &members, exec);
    if busiest <= floor || busiest * (1.0 - ROUNDING) < goal && goal.is_finite() {
        return 0.0;
    }
    // Rounding in the sums may put the value a hair above the exact
    // relaxation's: a margin far above any rounding error keeps it sound.
    let work = Workload::new(problem, members, exec, effort);
    work.search(effort.budget(), floor, goal / (1.0 - ROUNDING)) * (1.0 - ROUNDING)
}

/// The busiest robot's route, by the relaxation's costs (execution at
/// least `exec[t]` and the robot's own straight line, straight-line travel
/// from its start or its last task), of a greedy allocation that adds
/// robots to `members`: tasks in topological order, each trait still unmet
/// by the robot that would end it earliest. Infinite when one cannot be
/// met. Every (lambda, mu) of the relaxation values this allocation's
/// routes at most their busiest (its brackets are at most 0), and the
/// relaxation's value is at most that.
fn busiest_greedy<'m>(
    problem: &Problem,
    members: &impl Fn(usize) -> &'m [usize],
    exec: &[f64],
) -> f64 {
    let (tasks, robots, q) = (problem.tasks(), problem.robots(), problem.robot_traits());
    let y = problem.desired_traits();
    let mut at: Vec<_> = robots.iter().map(|r| problem.point(r.at.point)).collect();
    let mut load = vec![0.0f64; robots.len()];
    let speed = |r: usize| problem.species()[robots[r].species.index()].speed;
    for &t in problem.network().topological_order() {
        let (from, to) = (
            problem.point(tasks[t].from.point),
            problem.point(tasks[t].to.point),
        );
        let cost = |r: usize, at: &[crate::geometry::Point]| {
            let own = tasks[t].duration + from.distance(to) / speed(r);
            exec[t].max(own) + at[r].distance(from) / speed(r)
        };
        let mut short: Vec<(usize, f64)> = (0..problem.traits().len())
            .filter(|&u| y.get(t, u) > 0.0)
            .map(|u| (u, y.get(t, u) * (1.0 - TRAIT_TOLERANCE)))
            .collect();
        let mut coalition: Vec<usize> = members(t).to_vec();
        for &r in &coalition {
            short.iter_mut().for_each(|(u, need)| *need -= q.get(r, *u));
        }
        while let Some(&(u, _)) = short.iter().find(|s| s.1 > 0.0) {
            let pick = (0..robots.len())
                .filter(|&r| q.get(r, u) > 0.0 && !coalition.contains(&r))
                .min_by(|&a, &b| (load[a] + cost(a, &at)).total_cmp(&(load[b] + cost(b, &at))));
            let Some(r) = pick else {
                return f64::INFINITY;
            };
            short.iter_mut().for_each(|(u, need)| *need -= q.get(r, *u));
            coalition.push(r);
        }
        for &r in &coalition {
            load[r] += cost(r, &at);
            at[r] = to;
        }
    }
    load.into_iter().fold(0.0, f64::max)
}

/// Robot r's travel into a task from its start (`None`) or a task.
type Way = Option<u32>;

/// What the search reads: per (task, robot), at `t * R + r`.
struct Workload {
    robots: usize,
    /// Execution time.
    exec: Vec<f64>,
    /// Travel from the robot's start.
    start: Vec<f64>,
    /// The least travel in over every possible way in (start included).
    entry: Vec<f64>,
    /// Every possible way in from a task, when there are few enough.
    ways: Option<Ways>,
    /// Each robot's speed.
    speed: Vec<f64>,
    covers: Vec<Cover>,
}

impl Workload {
    fn new<'m>(
        problem: &Problem,
        members: impl Fn(usize) -> &'m [usize],
        exec: &[f64],
        effort: Effort,
    ) -> Self {
        let (tasks, robots) = (problem.tasks(), problem.robots());
        let (n, m) = (tasks.len(), robots.len());
        let attends = attendance(problem, &members);
        let ways = Ways::new(problem, &attends, effort.ways());
        let near: Vec<std::rc::Rc<Vec<f64>>> = match &ways {
            Some(w) => w.nearest(),
            None => nearest(problem, &attends, effort.nearest()),
        };
        let speed: Vec<f64> = robots
            .iter()
            .map(|r| problem.species()[r.species.index()].speed)
            .collect();
        let (mut exec_rt, mut start, mut entry) =
            (vec![0.0; n * m], vec![0.0; n * m], vec![0.0; n * m]);
        for (r, robot) in robots.iter().enumerate() {
            for (t, task) in tasks.iter().enumerate() {
                let (from, to) = (problem.point(task.from.point), problem.point(task.to.point));
                let k = t * m + r;
                exec_rt[k] = exec[t].max(task.duration + from.distance(to) / speed[r]);
                start[k] = problem.point(robot.at.point).distance(from) / speed[r];
                entry[k] = start[k].min(near[r][t] / speed[r]);
            }
        }
        Workload {
            robots: m,
            exec: exec_rt,
            start,
            entry,
            ways,
            speed,
            covers: (0..n).map(|t| Cover::new(problem, t, members(t))).collect(),
        }
    }

    /// The best value of the relaxation found (module documentation):
    /// first with mu = 0, then, when the size allows, with mu as well;
    /// stopping once it reaches `goal`.
    fn search(&self, budget: usize, floor: f64, goal: f64) -> f64 {
        let terms: usize = self
            .covers
            .iter()
            .map(|c| c.robots.len())
            .sum::<usize>()
            .max(1);
        let rounds = (budget / terms).clamp(MIN_ROUNDS, MAX_ROUNDS);
        let mut state = State::new(self.robots, self.covers.len());
        let mut since = Progress::default();
        for round in 0..rounds {
            let value = self.round(&mut state, false);
            state.step_lambda(round);
            // Near the busiest robot of the choices, or below the floor,
            // these rounds are of no more use.
            let upper = state.upper(round);
            let done = state.best >= upper * (1.0 - 1e-6) || state.best >= goal;
            if done || upper < floor || since.stalled(value) {
                break;
            }
        }
        // The ways out raise the value by at most a third on the mrta
        // benchmark (a tenth at the median): further below the floor than
        // that, they are not worth their rounds.
        if self.ways.is_some() && state.best * REACH >= floor && state.best < goal {
            // A robot's cheapest way in is found after a few of its
            // nearest: count each term four times.
            let more = (budget / (4 * terms)).clamp(MIN_ROUNDS, MAX_ROUNDS);
            let mut since = Progress {
                best: state.best,
                ..Progress::default()
            };
            for round in 0..more {
                self.round(&mut state, true);
                state.step_lambda(round);
                state.step_mu(round);
                if since.stalled(state.best) || state.best >= goal {
                    break;
                }
            }
        }
        state.best
    }

    /// One evaluation of the relaxation at the state's multipliers: its
    /// value, and the loads and ways out of the coalitions chosen.
    fn round(&self, s: &mut State, routes: bool) -> f64 {
        let m = self.robots;
        s.load.iter_mut().for_each(|l| *l = 0.0);
        s.out.iter_mut().for_each(|o| *o = 0.0);
        s.attend.iter_mut().for_each(|a| *a = 0.0);
        let mut value = -(0..m).map(|r| s.mu[r * s.stride]).sum::<f64>();
        for (t, cover) in self.covers.iter().enumerate() {
            for &r in &cover.robots {
                let k = t * m + r;
                let (travel, way) = if routes {
                    self.way_in(s, r, t, k)
                } else {
                    (self.entry[k], None)
                };
                let mu_in = way.map_or(s.mu[r * s.stride], |o| s.mu[r * s.stride + 1 + o as usize]);
                let mu_own = s.mu[r * s.stride + 1 + t];
                s.weight[r] = s.lambda[r] * (self.exec[k] + travel) + mu_in - mu_own;
                s.trip[r] = (self.exec[k] + travel, way);
            }
            value += cover.cheapest(&s.weight, &mut s.scratch);
            for &(r, x) in &s.scratch.picks {
                s.load[r] += s.trip[r].0 * x;
                s.attend[r * s.stride + 1 + t] += x;
                let way = s.trip[r].1.map_or(0, |o| 1 + o as usize);
                s.out[r * s.stride + way] += x;
            }
        }
        s.best = s.best.max(value);
        value
    }

    /// Robot r's cheapest way into task t (at index `k`) under the
    /// state's multipliers: its travel time and where from. The ways come
    /// nearest first and the multipliers are at least 0, so the scan stops
    /// at the first way whose travel alone costs more than the best.
    fn way_in(&self, s: &State, r: usize, t: usize, k: usize) -> (f64, Way) {
        let (lambda, base, speed) = (s.lambda[r], r * s.stride, self.speed[r]);
        let mut best = (lambda * self.start[k] + s.mu[base], self.start[k], None);
        let ways = self.ways.as_ref().expect("routes");
        for &(d, o) in &ways.lists[ways.of[r]][t] {
            let time = d / speed;
            if lambda * time >= best.0 {
                break;
            }
            let v = lambda * time + s.mu[base + 1 + o as usize];
            if v < best.0 {
                best = (v, time, Some(o));
            }
        }
        (best.1, best.2)
    }
}

/// The ways into each task from the other tasks a robot may attend (not
/// one the task must precede), shared by robots that may attend the same
/// tasks.
struct Ways {
    /// Per robot, its list (an index into `lists`).
    of: Vec<usize>,
    /// Per list, per task: the straight-line distance from each possible
    /// task's `to` to the task's `from`, and that task; nearest first.
    lists: Vec<Vec<Vec<(f64, u32)>>>,
}

impl Ways {
    /// The ways of the robots that may attend `attends`, or None when they
    /// would be more than `limit`.
    fn new(problem: &Problem, attends: &[Vec<bool>], limit: usize) -> Option<Ways> {
        let (tasks, net) = (problem.tasks(), problem.network());
        let n = tasks.len();
        let mut rows: std::collections::BTreeMap<&[bool], usize> = Default::default();
        let of: Vec<usize> = attends
            .iter()
            .map(|row| {
                let next = rows.len();
                *rows.entry(&row[..]).or_insert(next)
            })
            .collect();
        if rows.len().saturating_mul(n * n) > limit {
            return None;
        }
        let mut lists = vec![Vec::new(); rows.len()];
        for (row, &i) in &rows {
            lists[i] = (0..n)
                .map(|t| {
                    let from = problem.point(tasks[t].from.point);
                    let mut list: Vec<(f64, u32)> = (0..n)
                        .filter(|&o| o != t && row[o] && !net.precedes(t, o))
                        .map(|o| (problem.point(tasks[o].to.point).distance(from), o as u32))
                        .collect();
                    list.sort_by(|a, b| a.0.total_cmp(&b.0));
                    list
                })
                .collect();
        }
        Some(Ways { of, lists })
    }

    /// Per robot and task, the distance of the nearest way in from a task
    /// (infinite when there is none).
    fn nearest(&self) -> Vec<std::rc::Rc<Vec<f64>>> {
        let near: Vec<std::rc::Rc<Vec<f64>>> = self
            .lists
            .iter()
            .map(|list| {
                let first = list
                    .iter()
                    .map(|w| w.first().map_or(f64::INFINITY, |f| f.0));
                std::rc::Rc::new(first.collect())
            })
            .collect();
        self.of.iter().map(|&i| near[i].clone()).collect()
    }
}

/// Whether robot r may attend task t on a route (module documentation):
/// it is a member, or brings something t requires; `[r][t]`.
fn attendance<'m>(problem: &Problem, members: &impl Fn(usize) -> &'m [usize]) -> Vec<Vec<bool>> {
    let (y, q) = (problem.desired_traits(), problem.robot_traits());
    let (n, m) = (problem.tasks().len(), problem.robots().len());
    let mut attends = vec![vec![false; n]; m];
    for t in 0..n {
        let needs: Vec<usize> = (0..problem.traits().len())
            .filter(|&u| y.get(t, u) > 0.0)
            .collect();
        for (r, row) in attends.iter_mut().enumerate() {
            row[t] = needs.iter().any(|&u| q.get(r, u) > 0.0);
        }
        for &r in members(t) {
            attends[r][t] = true;
        }
    }
    attends
}

/// For each robot and task, the straight-line distance into the task's
/// `from` from the nearest `to` of a task the robot may attend that may
/// come before it (not one it must precede); infinite when there is none.
/// Robots that may attend the same tasks share the answer; past `budget`
/// distance evaluations, the rest take the nearest over every task (fewer
/// exclusions, so no larger: still sound).
fn nearest(problem: &Problem, attends: &[Vec<bool>], budget: usize) -> Vec<std::rc::Rc<Vec<f64>>> {
    let (tasks, net) = (problem.tasks(), problem.network());
    let n = tasks.len();
    let ends: Vec<_> = tasks.iter().map(|k| problem.point(k.to.point)).collect();
    let near = |may: &dyn Fn(usize) -> bool| -> std::rc::Rc<Vec<f64>> {
        let near = (0..n).map(|t| {
            let from = problem.point(tasks[t].from.point);
            (0..n)
                .filter(|&o| o != t && may(o) && !net.precedes(t, o))
                .map(|o| ends[o].distance(from))
                .fold(f64::INFINITY, f64::min)
        });
        std::rc::Rc::new(near.collect())
    };
    let any = near(&|_| true);
    let mut shared: std::collections::BTreeMap<&[bool], std::rc::Rc<Vec<f64>>> = Default::default();
    let mut spent = n * n;
    attends
        .iter()
        .map(|row| match shared.get(&row[..]) {
            Some(v) => v.clone(),
            None if spent + n * n > budget => any.clone(),
            None => {
                spent += n * n;
                let v = near(&|o| row[o]);
                shared.insert(&row[..], v.clone());
                v
            }
        })
        .collect()
}

/// How far the rounds with mu may take the value above those without it,
/// for the search's effort only (never its soundness).
const REACH: f64 = 1.5;

/// Rounds without a gain after which a phase of the search stops, and
/// the least relative gain that counts.
const PATIENCE: usize = 40;
const GAIN: f64 = 1e-4;

/// A phase that has not gained at all in its first this many rounds stops.
const FIRST_PATIENCE: usize = 30;

/// The best value of a phase so far and how many rounds ago it last grew
/// by more than [`GAIN`], and whether it ever did.
#[derive(Default)]
struct Progress {
    best: f64,
    idle: usize,
    gained: bool,
}

impl Progress {
    /// Takes this round's value: whether the phase has stalled.
    fn stalled(&mut self, value: f64) -> bool {
        if value > self.best * (1.0 + GAIN) {
            self.best = value;
            self.idle = 0;
            self.gained = true;
        } else {
            self.idle += 1;
        }
        self.idle
            >= if self.gained {
                PATIENCE
            } else {
                FIRST_PATIENCE
            }
    }
}

/// The multipliers and what the last round chose.
struct State {
    lambda: Vec<f64>,
    /// Per robot, the start's then each task's multiplier (`stride` each).
    mu: Vec<f64>,
    stride: usize,
    load: Vec<f64>,
    /// Ways out used, as `mu`; and attendance, as `mu` (start unused).
    out: Vec<f64>,
    attend: Vec<f64>,
    weight: Vec<f64>,
    trip: Vec<(f64, Way)>,
    scratch: Scratch,
    best: f64,
    /// The loads summed over the rounds with mu = 0, and the least
    /// busiest robot of one of those rounds.
    loads: Vec<f64>,
    least: f64,
}

impl State {
    fn new(robots: usize, tasks: usize) -> State {
        let stride = tasks + 1;
        State {
            lambda: vec![1.0 / robots as f64; robots],
            mu: vec![0.0; robots * stride],
            stride,
            load: vec![0.0; robots],
            out: vec![0.0; robots * stride],
            attend: vec![0.0; robots * stride],
            weight: vec![0.0; robots],
            trip: vec![(0.0, None); robots],
            scratch: Scratch::default(),
            best: 0.0,
            loads: vec![0.0; robots],
            least: f64::INFINITY,
        }
    }

    /// The busiest robot of the averaged choices of the rounds with mu = 0
    /// so far (this one the `round`-th), or of the least busy round's: when
    /// every task's cover is of one kind (exact, or one fractional trait)
    /// these are fractional allocations of the relaxation, so an upper
    /// bound on its value with mu = 0 for every lambda; an estimate
    /// otherwise, which only the search's effort depends on.
    fn upper(&mut self, round: usize) -> f64 {
        let (mut mean, mut this) = (0.0f64, 0.0f64);
        for (sum, &l) in self.loads.iter_mut().zip(&self.load) {
            *sum += l;
            mean = mean.max(*sum / (round + 1) as f64);
            this = this.max(l);
        }
        self.least = self.least.min(this);
        mean.min(self.least)
    }

    /// Exponentiated gradient on lambda: more weight on the busiest robots.
    fn step_lambda(&mut self, round: usize) {
        let top = self.load.iter().copied().fold(0.0f64, f64::max);
        if top <= 0.0 {
            return;
        }
        let step = 1.0 / ((round + 1) as f64).sqrt();
        for (l, &g) in self.lambda.iter_mut().zip(&self.load) {
            *l *= (step * (g / top - 1.0)).exp();
        }
        let sum: f64 = self.lambda.iter().sum();
        self.lambda.iter_mut().for_each(|l| *l /= sum);
    }

    /// Projected subgradient on mu: up where a way out is used more often
    /// than its task is attended (or the start more than once).
    fn step_mu(&mut self, round: usize) {
        let scale = self.best / self.lambda.len().max(1) as f64 / self.stride as f64;
        let step = 0.5 * scale / ((round + 1) as f64).sqrt();
        for r in 0..self.lambda.len() {
            for i in 0..self.stride {
                let k = r * self.stride + i;
                let have = if i == 0 { 1.0 } else { self.attend[k] };
                self.mu[k] = (self.mu[k] + step * (self.out[k] - have)).max(0.0);
            }
        }
    }
}

/// Buffers reused across tasks and rounds; `picks` holds the robots the
/// last [`Cover::cheapest`] chose, with their shares.
#[derive(Default)]
struct Scratch {
    picks: Vec<(usize, f64)>,
    order: Vec<(f64, usize, f64)>,
    cheapest: Vec<(f64, usize)>,
    best: Vec<(f64, u32)>,
}

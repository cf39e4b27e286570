//! The scheduling layer (the paper's Section IV-B): for an allocation, a
//! temporally consistent schedule of small makespan that includes travel and
//! execution times from the motion layer, or why there is none.
//!
//! The simple temporal network has a start and an end time point per task;
//! its edges are precedence, each task's execution (static duration plus the
//! slowest member's path from `from` to `to`), and for each robot the travel
//! between consecutive tasks. The disjunctive constraints (tasks sharing a
//! robot, mutex pairs) are settled by one *task order*, a linear extension of
//! the precedence: every robot does its tasks in that order, and of two
//! mutually exclusive tasks the earlier in the order goes first. Any such
//! order is consistent (its constraint graph is acyclic by construction), and
//! every consistent choice of disjunctions is given by some order, so the
//! search is over orders. A forward pass in order is the longest-path pass
//! over the resulting DAG: earliest times and the makespan in
//! O(tasks + members + precedence + mutex).
//!
//! Orders are chosen by list scheduling (earliest start first), improved by
//! tabu search whose moves reverse a disjunction on the critical path.
//! [`Scheduler::schedule_child`] is the incremental entry point of the
//! allocation search: the parent's order, the new task placed at the best
//! position in the robot's sequence, then a short tabu pass.

pub mod solution;

use std::collections::BTreeMap;

use crate::motion::{Motion, MotionError};
use crate::problem::{Allocation, Map, PointId, Problem, RobotId, SpeciesId, TaskId};

/// Parameters of the tabu search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TabuParams {
    /// Iterations a reversed pair stays forbidden.
    pub tenure: usize,
    /// Iterations of a search from scratch.
    pub iterations: usize,
    /// Iterations after inserting a task for a child allocation.
    pub child_iterations: usize,
    /// Accept a tabu move when it beats the best makespan found.
    pub aspiration: bool,
    /// Stop after this many iterations without a new best.
    pub patience: usize,
}

impl Default for TabuParams {
    fn default() -> Self {
        TabuParams {
            tenure: 5,
            iterations: 60,
            child_iterations: 2,
            aspiration: true,
            patience: 12,
        }
    }
}

/// Why an allocation has no schedule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    /// A robot cannot make a move its tasks need.
    #[error("robot \"{robot}\" cannot go from {from} to {to}: {error}")]
    Motion {
        robot: String,
        /// Where the move starts, in words (`its start`, `the end of task "x"`).
        from: String,
        /// Where it should end, in words.
        to: String,
        error: MotionError,
    },
}

/// A schedule: the task order that settles the disjunctions, and the
/// earliest start and end of every task under it.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    pub order: Vec<TaskId>,
    pub start: Vec<f64>,
    pub end: Vec<f64>,
    pub makespan: f64,
}

/// What fixed a task's start, for the critical path.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    Zero,
    Precedence(usize),
    Mutex(usize),
    /// The robot's previous task (None: its start position).
    Robot(usize, Option<usize>),
}

/// The scheduler of one problem: shares the motion layer, keeps no state
/// between calls, so one scheduler serves many threads.
pub struct Scheduler<'a> {
    problem: &'a Problem,
    motion: &'a Motion,
    params: TabuParams,
    /// Mutex partners of each task.
    mutex: Vec<Vec<usize>>,
}

/// An allocation ready to evaluate: members, execution times, and the motion
/// queries every order needs.
struct Instance<'s, 'a> {
    s: &'s Scheduler<'a>,
    members: Vec<Vec<usize>>,
    /// Static duration plus the slowest member's path from `from` to `to`.
    exec: Vec<f64>,
    /// Per robot, the slot of each task: 0 for none, i + 1 for its i-th task.
    slot: Vec<Vec<u32>>,
    /// Per robot, how many tasks it has.
    count: Vec<usize>,
    /// Per robot with k tasks, a (k + 1) x k table of travel times: from
    /// its start (row 0) or the `to` of its task i (row i + 1) to the `from`
    /// of its task j; NaN where the motion layer found no path.
    legs: Vec<Vec<f64>>,
}

struct Pass {
    start: Vec<f64>,
    end: Vec<f64>,
    bound: Vec<Bound>,
    makespan: f64,
}

impl<'a> Scheduler<'a> {
    pub fn new(problem: &'a Problem, motion: &'a Motion, params: TabuParams) -> Scheduler<'a> {
        let mut mutex = vec![Vec::new(); problem.tasks().len()];
        for &(a, b) in problem.mutex() {
            mutex[a.index()].push(b.index());
            mutex[b.index()].push(a.index());
        }
        Scheduler {
            problem,
            motion,
            params,
            mutex,
        }
    }

    pub fn problem(&self) -> &Problem {
        self.problem
    }

    fn species(&self, r: usize) -> (SpeciesId, f64) {
        let robot = &self.problem.robots()[r];
        (
            robot.species,
            self.problem.species()[robot.species.index()].speed,
        )
    }

    /// Travel time of robot `r` between two points.
    fn travel(&self, r: usize, a: PointId, b: PointId) -> Result<f64, MotionError> {
        let (species, speed) = self.species(r);
        Ok(self.motion.length(species, a, b)? / speed)
    }

    /// The execution time of task `t` for robot `r` alone: the duration
    /// plus its path from `from` to `to`.
    fn exec_time(&self, r: usize, t: usize) -> Result<f64, ScheduleError> {
        let task = &self.problem.tasks()[t];
        let time = self
            .travel(r, task.from.point, task.to.point)
            .map_err(|error| ScheduleError::Motion {
                robot: self.problem.robots()[r].name.clone(),
                from: format!("the start of task \"{}\"", task.name),
                to: format!("its end at {}", self.problem.point(task.to.point)),
                error,
            })?;
        Ok(task.duration + time)
    }

    /// Robot `r`'s travel table over its tasks `own` (see [`Instance`]).
    fn legs_of(&self, r: usize, own: &[usize]) -> Vec<f64> {
        let tasks = self.problem.tasks();
        let at = self.problem.robots()[r].at.point;
        let mut table = Vec::with_capacity((own.len() + 1) * own.len());
        for from in std::iter::once(at).chain(own.iter().map(|&x| tasks[x].to.point)) {
            for &t in own {
                table.push(
                    self.travel(r, from, tasks[t].from.point)
                        .unwrap_or(f64::NAN),
                );
            }
        }
        table
    }

    fn instance(&self, alloc: &Allocation) -> Result<Instance<'_, 'a>, ScheduleError> {
        let tasks = self.problem.tasks();
        let mut members = Vec::with_capacity(tasks.len());
        let mut exec = Vec::with_capacity(tasks.len());
        for (t, task) in tasks.iter().enumerate() {
            let m: Vec<usize> = alloc
                .coalition(TaskId::from(t))
                .map(RobotId::index)
                .collect();
            let mut e = task.duration;
            for &r in &m {
                e = e.max(self.exec_time(r, t)?);
            }
            exec.push(e);
            members.push(m);
        }
        let robots = self.problem.robots().len();
        let mut slot = vec![vec![0u32; tasks.len()]; robots];
        let mut own: Vec<Vec<usize>> = vec![Vec::new(); robots];
        for (t, m) in members.iter().enumerate() {
            for &r in m {
                own[r].push(t);
                slot[r][t] = own[r].len() as u32;
            }
        }
        let legs = own
            .iter()
            .enumerate()
            .map(|(r, ts)| self.legs_of(r, ts))
            .collect();
        Ok(Instance {
            s: self,
            members,
            exec,
            slot,
            count: own.iter().map(Vec::len).collect(),
            legs,
        })
    }

    /// An allocation made ready for many evaluations: children derived from
    /// it only recompute what the added robot changes.
    pub fn prepare(&self, alloc: &Allocation) -> Result<Prepared<'_, 'a>, ScheduleError> {
        Ok(Prepared(self.instance(alloc)?))
    }

    /// A schedule from scratch: list scheduling, then tabu search.
    pub fn schedule(&self, alloc: &Allocation) -> Result<Schedule, ScheduleError> {
        let inst = self.instance(alloc)?;
        let order = inst.list_order()?;
        inst.tabu(order, self.params.iterations)
    }

    /// The schedule of `parent_alloc` plus `robot` on `task`, from the
    /// parent's schedule: the task is placed at the best position of the
    /// robot's sequence, then a short tabu pass.
    pub fn schedule_child(
        &self,
        parent_alloc: &Allocation,
        parent: &Schedule,
        robot: RobotId,
        task: TaskId,
    ) -> Result<Schedule, ScheduleError> {
        self.prepare(parent_alloc)?
            .child(parent, robot, task, self.params.child_iterations)
    }

    /// sigma_best of NSQ (Eq. 3): precedence only, static durations, no
    /// allocation, no travel.
    pub fn best_makespan(&self) -> f64 {
        let net = self.problem.network();
        let mut end = vec![0.0f64; self.problem.tasks().len()];
        for &t in net.topological_order() {
            let s = net
                .predecessors(t)
                .iter()
                .map(|&a| end[a])
                .fold(0.0, f64::max);
            end[t] = s + self.problem.tasks()[t].duration;
        }
        end.into_iter().fold(0.0, f64::max)
    }

    /// sigma_worst of NSQ: the paper's over-estimate 2 M z / w + sum of
    /// durations, with w the slowest speed and z = [`longest_path_bound`].
    pub fn worst_makespan(&self) -> f64 {
        let p = self.problem;
        let w = p
            .species()
            .iter()
            .map(|s| s.speed)
            .fold(f64::INFINITY, f64::min);
        let w = if w.is_finite() { w } else { 1.0 };
        let m = p.tasks().len() as f64;
        2.0 * m * longest_path_bound(p) / w + p.tasks().iter().map(|t| t.duration).sum::<f64>()
    }
}

/// A cheap over-estimate of the longest path a robot may need: the diagonal
/// of the map (its bounds, or the box around the problem's points on an open
/// map) plus the perimeters of all obstacles and regions, since a shortest
/// path never needs more than the straight line plus walks around what it
/// meets. Used only to normalise NSQ.
pub fn longest_path_bound(p: &Problem) -> f64 {
    use crate::geometry::{ring_edges, Rect};
    let perimeter =
        |ring: &[crate::geometry::Point]| ring_edges(ring).map(|(a, b)| a.distance(b)).sum::<f64>();
    let points_box = Rect::around(p.points().iter().copied());
    let (bounds, walls) = match p.map() {
        Map::Open => (points_box, 0.0),
        Map::Polygons(m) | Map::File { geometry: m, .. } => (
            Some(m.bounds),
            m.obstacles
                .iter()
                .map(|o| perimeter(&o.polygon))
                .sum::<f64>()
                + m.regions.iter().map(|r| perimeter(&r.polygon)).sum::<f64>(),
        ),
    };
    let diagonal = bounds.map_or(0.0, |b| b.width().hypot(b.height()));
    (diagonal + walls).max(1.0)
}

/// An allocation ready for repeated scheduling (see [`Scheduler::prepare`]).
pub struct Prepared<'s, 'a>(Instance<'s, 'a>);

impl Prepared<'_, '_> {
    /// Improves `schedule` (of this allocation) by tabu search from its order.
    pub fn improve(
        &self,
        schedule: &Schedule,
        iterations: usize,
    ) -> Result<Schedule, ScheduleError> {
        self.0.tabu(
            schedule.order.iter().map(|t| t.index()).collect(),
            iterations,
        )
    }

    /// The schedule of this allocation plus `robot` on `task`, from this
    /// allocation's `parent` schedule: the task at the best position of the
    /// robot's sequence, then at most `iterations` of tabu search.
    pub fn child(
        &self,
        parent: &Schedule,
        robot: RobotId,
        task: TaskId,
        iterations: usize,
    ) -> Result<Schedule, ScheduleError> {
        let inst = self.0.with_member(task.index(), robot.index())?;
        let t = task.index();
        let order: Vec<usize> = parent.order.iter().map(|x| x.index()).collect();
        // Candidate orders: the parent's, and the task moved just before each
        // task of the robot, or after its last one.
        let robot_tasks: Vec<usize> = order
            .iter()
            .copied()
            .filter(|&x| x != t && inst.members[x].contains(&robot.index()))
            .collect();
        let mut candidates = vec![order.clone()];
        for &x in &robot_tasks {
            if let Some(o) = inst.move_before(&order, t, x) {
                candidates.push(o);
            }
        }
        if let Some(&last) = robot_tasks.last() {
            if let Some(o) = inst.move_after(&order, t, last) {
                candidates.push(o);
            }
        }
        let mut best: Option<(f64, Vec<usize>)> = None;
        for o in candidates {
            let limit = best.as_ref().map_or(f64::INFINITY, |b| b.0);
            if let Some(pass) = inst.forward_within(&o, limit)? {
                best = Some((pass.makespan, o));
            }
        }
        let (makespan, order) = best.expect("the parent's order is a candidate");
        // More robots only add constraints: under any order the child is no
        // shorter than the parent, so an insertion that keeps the parent's
        // makespan is as good as the parent's search could give.
        let iterations = if makespan <= parent.makespan {
            0
        } else {
            iterations
        };
        inst.tabu(order, iterations)
    }
}

impl<'s, 'a> Instance<'s, 'a> {
    /// This instance with robot `r` added to task `t`: only the task's
    /// execution time and the robot's travel table change.
    fn with_member(&self, t: usize, r: usize) -> Result<Instance<'s, 'a>, ScheduleError> {
        let mut inst = Instance {
            s: self.s,
            members: self.members.clone(),
            exec: self.exec.clone(),
            slot: self.slot.clone(),
            count: self.count.clone(),
            legs: self.legs.clone(),
        };
        if inst.members[t].contains(&r) {
            return Ok(inst);
        }
        inst.exec[t] = inst.exec[t].max(self.s.exec_time(r, t)?);
        let m = &mut inst.members[t];
        m.insert(m.partition_point(|&x| x < r), r);
        // The robot's tasks in task order, renumbered.
        let own: Vec<usize> = (0..inst.members.len())
            .filter(|&x| inst.members[x].contains(&r))
            .collect();
        for (i, &x) in own.iter().enumerate() {
            inst.slot[r][x] = i as u32 + 1;
        }
        inst.count[r] = own.len();
        inst.legs[r] = self.s.legs_of(r, &own);
        Ok(inst)
    }
}

impl Instance<'_, '_> {
    /// Travel time of robot `r` from after `prev` (None: its start) to task
    /// `t`, or why it cannot go.
    fn leg(&self, r: usize, prev: Option<usize>, t: usize) -> Result<f64, ScheduleError> {
        let row = prev.map_or(0, |x| self.slot[r][x] as usize);
        let time = self.legs[r][row * self.count[r] + self.slot[r][t] as usize - 1];
        if time.is_nan() {
            let p = self.s.problem;
            let from = prev.map_or(p.robots()[r].at.point, |x| p.tasks()[x].to.point);
            let error = self
                .s
                .travel(r, from, p.tasks()[t].from.point)
                .expect_err("NaN marks a failed motion query");
            return Err(self.motion_error(r, prev, t, error));
        }
        Ok(time)
    }

    fn motion_error(
        &self,
        r: usize,
        prev: Option<usize>,
        t: usize,
        error: MotionError,
    ) -> ScheduleError {
        let p = self.s.problem;
        ScheduleError::Motion {
            robot: p.robots()[r].name.clone(),
            from: match prev {
                None => format!("its start {}", p.point(p.robots()[r].at.point)),
                Some(x) => format!("the end of task \"{}\"", p.tasks()[x].name),
            },
            to: format!("task \"{}\"", p.tasks()[t].name),
            error,
        }
    }

    /// Earliest times under `order` (a linear extension of precedence).
    fn forward(&self, order: &[usize]) -> Result<Pass, ScheduleError> {
        Ok(self
            .forward_within(order, f64::INFINITY)?
            .expect("no limit"))
    }

    /// [`Instance::forward`], giving up (None) as soon as some task ends at
    /// or after `limit`: such an order cannot beat a makespan of `limit`.
    fn forward_within(&self, order: &[usize], limit: f64) -> Result<Option<Pass>, ScheduleError> {
        let p = self.s.problem;
        let n = order.len();
        let mut pos = vec![0usize; n];
        for (i, &t) in order.iter().enumerate() {
            pos[t] = i;
        }
        let robots = p.robots().len();
        let mut free = vec![0.0f64; robots];
        let mut last: Vec<Option<usize>> = vec![None; robots];
        let (mut start, mut end) = (vec![0.0f64; n], vec![0.0f64; n]);
        let mut bound = vec![Bound::Zero; n];
        for &t in order {
            let (mut s, mut b) = (0.0f64, Bound::Zero);
            for &a in p.network().predecessors(t) {
                if end[a] > s {
                    (s, b) = (end[a], Bound::Precedence(a));
                }
            }
            for &m in &self.s.mutex[t] {
                if pos[m] < pos[t] && end[m] > s {
                    (s, b) = (end[m], Bound::Mutex(m));
                }
            }
            for &r in &self.members[t] {
                let arrive = free[r] + self.leg(r, last[r], t)?;
                if arrive > s {
                    (s, b) = (arrive, Bound::Robot(r, last[r]));
                }
            }
            start[t] = s;
            end[t] = s + self.exec[t];
            if end[t] >= limit {
                return Ok(None);
            }
            bound[t] = b;
            for &r in &self.members[t] {
                free[r] = end[t];
                last[r] = Some(t);
            }
        }
        let makespan = end.iter().copied().fold(0.0, f64::max);
        Ok(Some(Pass {
            start,
            end,
            bound,
            makespan,
        }))
    }

    /// List scheduling: repeatedly the ready task that can start earliest
    /// (ties: lowest index).
    fn list_order(&self) -> Result<Vec<usize>, ScheduleError> {
        let p = self.s.problem;
        let net = p.network();
        let tasks = p.tasks();
        let n = tasks.len();
        let mut missing: Vec<usize> = (0..n).map(|t| net.predecessors(t).len()).collect();
        let mut placed = vec![false; n];
        let mut end = vec![0.0f64; n];
        let robots = p.robots().len();
        let mut free = vec![0.0f64; robots];
        let mut last: Vec<Option<usize>> = vec![None; robots];
        let mut order = Vec::with_capacity(n);
        for _ in 0..n {
            let mut best: Option<(f64, usize)> = None;
            for t in (0..n).filter(|&t| !placed[t] && missing[t] == 0) {
                let mut s = net
                    .predecessors(t)
                    .iter()
                    .map(|&a| end[a])
                    .fold(0.0, f64::max);
                for &m in &self.s.mutex[t] {
                    if placed[m] {
                        s = s.max(end[m]);
                    }
                }
                for &r in &self.members[t] {
                    s = s.max(free[r] + self.leg(r, last[r], t)?);
                }
                if best.is_none_or(|(b, _)| s < b) {
                    best = Some((s, t));
                }
            }
            let (s, t) = best.expect("a DAG always has a ready task");
            placed[t] = true;
            end[t] = s + self.exec[t];
            for &r in &self.members[t] {
                free[r] = end[t];
                last[r] = Some(t);
            }
            for &x in net.successors(t) {
                missing[x] -= 1;
            }
            order.push(t);
        }
        Ok(order)
    }

    /// The order with `t` moved to just before `a`, if precedence allows.
    fn move_before(&self, order: &[usize], t: usize, a: usize) -> Option<Vec<usize>> {
        let net = self.s.problem.network();
        let (pt, pa) = (
            order.iter().position(|&x| x == t)?,
            order.iter().position(|&x| x == a)?,
        );
        if pt < pa {
            return None; // already before
        }
        if order[pa..pt].iter().any(|&x| net.precedes(x, t)) {
            return None;
        }
        let mut o = order.to_vec();
        o.remove(pt);
        o.insert(pa, t);
        Some(o)
    }

    /// The order with `a` moved to just after `t`, if precedence allows.
    fn move_after(&self, order: &[usize], a: usize, t: usize) -> Option<Vec<usize>> {
        let net = self.s.problem.network();
        let (pa, pt) = (
            order.iter().position(|&x| x == a)?,
            order.iter().position(|&x| x == t)?,
        );
        if pa > pt {
            return None; // already after
        }
        if order[pa + 1..=pt].iter().any(|&x| net.precedes(a, x)) {
            return None;
        }
        let mut o = order.to_vec();
        o.remove(pa);
        o.insert(pt, a);
        Some(o)
    }

    /// The disjunctive arcs (earlier task, later task) on the critical path.
    fn critical_disjunctions(&self, pass: &Pass) -> Vec<(usize, usize)> {
        let Some(mut t) = (0..pass.end.len())
            .max_by(|&a, &b| pass.end[a].total_cmp(&pass.end[b]).then(b.cmp(&a)))
        else {
            return Vec::new();
        };
        let mut arcs = Vec::new();
        loop {
            match pass.bound[t] {
                Bound::Zero | Bound::Robot(_, None) => break,
                Bound::Precedence(a) => t = a,
                Bound::Mutex(a) | Bound::Robot(_, Some(a)) => {
                    arcs.push((a, t));
                    t = a;
                }
            }
        }
        arcs
    }

    /// Tabu search from `order`: each iteration tries, for every disjunctive
    /// arc a -> t on the critical path, moving t before a and a after t, and
    /// takes the best move that is not tabu (or beats the best so far).
    fn tabu(&self, order: Vec<usize>, iterations: usize) -> Result<Schedule, ScheduleError> {
        let params = self.s.params;
        let mut current = order;
        let mut pass = self.forward(&current)?;
        let mut best = (
            pass.makespan,
            current.clone(),
            pass.start.clone(),
            pass.end.clone(),
        );
        // (x, y) -> iteration until which putting x before y again is tabu.
        let mut tabu: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        let mut last_gain = 0;
        for it in 0..iterations {
            if it - last_gain > params.patience {
                break;
            }
            // (makespan, order, its pass, the reversed arc)
            type Move = (f64, Vec<usize>, Pass, (usize, usize));
            let mut chosen: Option<Move> = None;
            for (a, t) in self.critical_disjunctions(&pass) {
                for o in [
                    self.move_before(&current, t, a),
                    self.move_after(&current, a, t),
                ]
                .into_iter()
                .flatten()
                {
                    let forbidden = tabu.get(&(t, a)).is_some_and(|&until| until > it);
                    // A tabu move must beat the best (aspiration); any move
                    // must beat the one chosen so far.
                    let mut limit = chosen.as_ref().map_or(f64::INFINITY, |c| c.0);
                    if forbidden {
                        if !params.aspiration {
                            continue;
                        }
                        limit = limit.min(best.0);
                    }
                    if let Some(next) = self.forward_within(&o, limit)? {
                        chosen = Some((next.makespan, o, next, (a, t)));
                    }
                }
            }
            let Some((m, o, next, (a, t))) = chosen else {
                break;
            };
            // t now precedes a; putting a back before t is tabu for a while.
            tabu.insert((a, t), it + 1 + params.tenure);
            current = o;
            pass = next;
            if m < best.0 {
                best = (m, current.clone(), pass.start.clone(), pass.end.clone());
                last_gain = it;
            }
        }
        let (makespan, order, start, end) = best;
        Ok(Schedule {
            order: order.into_iter().map(TaskId::from).collect(),
            start,
            end,
            makespan,
        })
    }
}

/// Every order (linear extension of precedence) of a small instance, and the
/// best makespan among them: the optimum the tabu search is tested against.
/// Exponential: for tests and tiny problems only.
pub fn optimal_makespan(s: &Scheduler, alloc: &Allocation) -> Result<f64, ScheduleError> {
    let inst = s.instance(alloc)?;
    let net = s.problem.network();
    let n = s.problem.tasks().len();
    let mut best = f64::INFINITY;
    let mut order = Vec::with_capacity(n);
    let mut used = vec![false; n];
    fn extend(
        inst: &Instance,
        net: &crate::problem::TaskNetwork,
        order: &mut Vec<usize>,
        used: &mut [bool],
        best: &mut f64,
    ) -> Result<(), ScheduleError> {
        if order.len() == used.len() {
            *best = best.min(inst.forward(order)?.makespan);
            return Ok(());
        }
        for t in 0..used.len() {
            if !used[t] && net.predecessors(t).iter().all(|&a| used[a]) {
                used[t] = true;
                order.push(t);
                extend(inst, net, order, used, best)?;
                order.pop();
                used[t] = false;
            }
        }
        Ok(())
    }
    extend(&inst, net, &mut order, &mut used, &mut best)?;
    Ok(if n == 0 { 0.0 } else { best })
}

//! The search over task orders: list scheduling for the first order, the
//! moves that reverse a disjunction, tabu search, and the exhaustive
//! reference the tabu search is tested against.

use std::cell::Cell;

use super::instance::{Instance, View};
use super::pass::{Pass, critical_disjunctions, forward, forward_within};
use super::{Schedule, ScheduleError, Scheduler};
use crate::problem::Allocation;
use crate::problem::TaskId;

impl Instance<'_, '_> {
    /// List scheduling: repeatedly the ready task that can start earliest
    /// (ties: lowest index).
    pub(super) fn list_order(&self) -> Result<Vec<usize>, ScheduleError> {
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
}

/// A move of one task in an order, done and undone in place.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Move {
    /// The task at the second position moved to the first.
    Before(usize, usize),
    /// The task at the first position moved to the second.
    After(usize, usize),
}

impl Move {
    fn apply(self, order: &mut [usize]) {
        match self {
            Move::Before(i, j) => order[i..=j].rotate_right(1),
            Move::After(i, j) => order[i..=j].rotate_left(1),
        }
    }

    fn undo(self, order: &mut [usize]) {
        match self {
            Move::Before(i, j) => order[i..=j].rotate_left(1),
            Move::After(i, j) => order[i..=j].rotate_right(1),
        }
    }
}

/// `t` moved to just before `a` in `order` (`pos`: each task's position),
/// if precedence allows.
fn move_before(v: &impl View, order: &[usize], pos: &[usize], t: usize, a: usize) -> Option<Move> {
    let net = v.s().problem.network();
    let (pt, pa) = (pos[t], pos[a]);
    if pt < pa {
        return None; // already before
    }
    if order[pa..pt].iter().any(|&x| net.precedes(x, t)) {
        return None;
    }
    Some(Move::Before(pa, pt))
}

/// `a` moved to just after `t` in `order` (`pos`: each task's position),
/// if precedence allows.
fn move_after(v: &impl View, order: &[usize], pos: &[usize], a: usize, t: usize) -> Option<Move> {
    let net = v.s().problem.network();
    let (pa, pt) = (pos[a], pos[t]);
    if pa > pt {
        return None; // already after
    }
    if order[pa + 1..=pt].iter().any(|&x| net.precedes(a, x)) {
        return None;
    }
    Some(Move::After(pa, pt))
}

/// The buffers of one search over orders, kept per thread between searches
/// so that the hot path allocates only the schedules it returns.
#[derive(Default)]
struct Scratch {
    /// The current order.
    order: Vec<usize>,
    /// The current order's pass.
    current: Pass,
    /// The pass of the order being tried.
    trial: Pass,
    /// The pass of the best order tried so far.
    chosen: Pass,
    /// The critical path's disjunctive arcs; the robot's tasks of a child.
    arcs: Vec<(usize, usize)>,
    tasks: Vec<usize>,
}

thread_local! {
    /// Each thread's scratch buffers. Only their capacity outlives a call:
    /// every search overwrites what it reads, so results never depend on
    /// what ran before, and threads never share them.
    static SCRATCH: Cell<Option<Box<Scratch>>> = const { Cell::new(None) };
}

/// `f` with this thread's scratch buffers (fresh ones if they are in use).
fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    let mut scratch = SCRATCH.with(Cell::take).unwrap_or_default();
    let result = f(&mut scratch);
    SCRATCH.with(|c| c.set(Some(scratch)));
    result
}

/// Tabu search from `order`: each iteration tries, for every disjunctive
/// arc a -> t on the critical path, moving t before a and a after t, and
/// takes the best move that is not tabu (or beats the best so far).
pub(super) fn tabu(
    v: &impl View,
    order: &[usize],
    iterations: usize,
) -> Result<Schedule, ScheduleError> {
    with_scratch(|sc| {
        sc.order.clear();
        sc.order.extend_from_slice(order);
        forward_within(v, &sc.order, f64::INFINITY, &mut sc.current)?;
        search(v, sc, iterations)
    })
}

/// The schedule of a child (`v`, the parent plus `r` on `t`) from the
/// parent's schedule: the parent's order, and `t` moved just before each
/// task of the robot that comes before it or after its last one (`later`:
/// also just before each that comes after it), the best of these; then at
/// most `iterations` of tabu search if that is worse than the parent.
pub(super) fn child(
    v: &impl View,
    parent: &Schedule,
    (r, t): (usize, usize),
    iterations: usize,
    later: bool,
) -> Result<Schedule, ScheduleError> {
    with_scratch(|sc| {
        let order = &mut sc.order;
        order.clear();
        order.extend(parent.order.iter().map(|x| x.index()));
        let pos = &mut sc.trial.pos;
        pos.clear();
        pos.resize(order.len(), 0);
        for (i, &x) in order.iter().enumerate() {
            pos[x] = i;
        }
        sc.tasks.clear();
        sc.tasks.extend(
            order
                .iter()
                .copied()
                .filter(|&x| x != t && v.members(x).contains(&r)),
        );
        // Candidates: None for the parent's order, then the moves.
        let mut moves: Vec<Option<Move>> = Vec::with_capacity(sc.tasks.len() + 2);
        moves.push(None);
        moves.extend(
            sc.tasks
                .iter()
                .map(|&x| move_before(v, order, pos, t, x))
                .filter(Option::is_some),
        );
        if let Some(&last) = sc.tasks.last() {
            moves.extend(move_after(v, order, pos, t, last).map(Some));
        }
        if later {
            // Just before each of the robot's tasks that comes after it
            // (not next to it), as far as its successors allow.
            for &x in &sc.tasks {
                if pos[x] > pos[t] + 1 {
                    let before = order[pos[x] - 1];
                    moves.extend(move_after(v, order, pos, t, before).map(Some));
                }
            }
        }
        let mut best: Option<(f64, Option<Move>)> = None;
        let mut error = None;
        for mv in moves {
            let limit = best.map_or(f64::INFINITY, |b| b.0);
            if let Some(m) = mv {
                m.apply(order);
            }
            let kept = forward_within(v, order, limit, &mut sc.trial);
            if let Some(m) = mv {
                m.undo(order);
            }
            // An insertion a robot cannot travel is skipped; the child has
            // no schedule only when no insertion has one.
            match kept {
                Ok(true) => {
                    std::mem::swap(&mut sc.trial, &mut sc.chosen);
                    best = Some((sc.chosen.makespan, mv));
                }
                Ok(false) => {}
                Err(e) => {
                    error.get_or_insert(e);
                }
            }
        }
        let Some((makespan, mv)) = best else {
            // No error and no schedule: the times were not finite.
            return Err(error.unwrap_or(ScheduleError::NotFinite));
        };
        if let Some(m) = mv {
            m.apply(order);
        }
        std::mem::swap(&mut sc.chosen, &mut sc.current);
        // More robots only add constraints: under any order the child is no
        // shorter than the parent, so an insertion that keeps the parent's
        // makespan is as good as the parent's search could give.
        let iterations = if makespan <= parent.makespan {
            0
        } else {
            iterations
        };
        search(v, sc, iterations)
    })
}

/// The tabu search from `sc.order`, whose pass is `sc.current`.
fn search(v: &impl View, sc: &mut Scratch, iterations: usize) -> Result<Schedule, ScheduleError> {
    let params = v.s().params;
    let Scratch {
        order: current,
        current: pass,
        trial,
        chosen: chosen_pass,
        arcs,
        ..
    } = sc;
    let n = current.len();
    let mut best = Schedule {
        order: current.iter().map(|&x| TaskId::from(x)).collect(),
        start: pass.start.clone(),
        end: pass.end.clone(),
        makespan: pass.makespan,
    };
    // n * x + y -> iteration until which putting x before y again is tabu
    // (0: never was); allocated on the first iteration.
    let mut tabu: Vec<usize> = Vec::new();
    let mut last_gain = 0;
    for it in 0..iterations {
        if it - last_gain > params.patience || v.s().past_deadline() {
            break;
        }
        if tabu.is_empty() {
            tabu = vec![0; n * n];
        }
        // (makespan, the move, the reversed arc); its pass in chosen_pass.
        let mut chosen: Option<(f64, Move, (usize, usize))> = None;
        critical_disjunctions(pass, arcs);
        for &(a, t) in arcs.iter() {
            for mv in [
                move_before(v, current, &pass.pos, t, a),
                move_after(v, current, &pass.pos, a, t),
            ]
            .into_iter()
            .flatten()
            {
                let forbidden = tabu[t * n + a] > it;
                // A tabu move must beat the best (aspiration); any move
                // must beat the one chosen so far.
                let mut limit = chosen.map_or(f64::INFINITY, |c| c.0);
                if forbidden {
                    if !params.aspiration {
                        continue;
                    }
                    limit = limit.min(best.makespan);
                }
                mv.apply(current);
                let kept = forward_within(v, current, limit, trial);
                mv.undo(current);
                // A move a robot cannot make (possible with planners that
                // find no detours) is no move; the current order is fine.
                if kept.unwrap_or(false) {
                    std::mem::swap(trial, chosen_pass);
                    chosen = Some((chosen_pass.makespan, mv, (a, t)));
                }
            }
        }
        let Some((m, mv, (a, t))) = chosen else {
            break;
        };
        // t now precedes a; putting a back before t is tabu for a while.
        tabu[a * n + t] = it + 1 + params.tenure;
        mv.apply(current);
        std::mem::swap(pass, chosen_pass);
        if m < best.makespan {
            for (o, &x) in best.order.iter_mut().zip(current.iter()) {
                *o = TaskId::from(x);
            }
            best.start.copy_from_slice(&pass.start);
            best.end.copy_from_slice(&pass.end);
            best.makespan = m;
            last_gain = it;
        }
    }
    Ok(best)
}

/// Every order (linear extension of precedence) of a small instance, and the
/// best makespan among them: the optimum the tabu search is tested against.
/// An order with a move a robot cannot make is skipped; the error is
/// returned only when every order has one. Exponential: for tests and tiny
/// problems only.
pub fn optimal_makespan(s: &Scheduler, alloc: &Allocation) -> Result<f64, ScheduleError> {
    let inst = s.instance(alloc)?;
    let net = s.problem.network();
    let n = s.problem.tasks().len();
    let mut best = f64::INFINITY;
    let mut error = None;
    let mut order = Vec::with_capacity(n);
    let mut used = vec![false; n];
    fn extend(
        inst: &Instance,
        net: &crate::problem::TaskNetwork,
        order: &mut Vec<usize>,
        used: &mut [bool],
        best: &mut f64,
        error: &mut Option<ScheduleError>,
    ) {
        if order.len() == used.len() {
            match forward(inst, order) {
                Ok(pass) => *best = best.min(pass.makespan),
                Err(e) => {
                    error.get_or_insert(e);
                }
            }
            return;
        }
        for t in 0..used.len() {
            if !used[t] && net.predecessors(t).iter().all(|&a| used[a]) {
                used[t] = true;
                order.push(t);
                extend(inst, net, order, used, best, error);
                order.pop();
                used[t] = false;
            }
        }
    }
    extend(&inst, net, &mut order, &mut used, &mut best, &mut error);
    match error {
        Some(e) if best.is_infinite() => Err(e),
        _ => Ok(if n == 0 { 0.0 } else { best }),
    }
}

//! The search over task orders: list scheduling for the first order, the
//! moves that reverse a disjunction, tabu search, and the exhaustive
//! reference the tabu search is tested against.

use std::collections::BTreeMap;

use super::instance::Instance;
use super::pass::Pass;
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

    /// The order with `t` moved to just before `a`, if precedence allows.
    pub(super) fn move_before(&self, order: &[usize], t: usize, a: usize) -> Option<Vec<usize>> {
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
    pub(super) fn move_after(&self, order: &[usize], a: usize, t: usize) -> Option<Vec<usize>> {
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

    /// Tabu search from `order`: each iteration tries, for every disjunctive
    /// arc a -> t on the critical path, moving t before a and a after t, and
    /// takes the best move that is not tabu (or beats the best so far).
    pub(super) fn tabu(
        &self,
        order: Vec<usize>,
        iterations: usize,
    ) -> Result<Schedule, ScheduleError> {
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

//! The forward pass over one order: earliest times and the makespan, as the
//! longest-path pass over the order's constraint DAG, and its critical path.

use super::instance::Instance;
use super::ScheduleError;

/// What fixed a task's start, for the critical path.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    Zero,
    Precedence(usize),
    Mutex(usize),
    /// The robot's previous task (None: its start position).
    Robot(usize, Option<usize>),
}

pub(super) struct Pass {
    pub(super) start: Vec<f64>,
    pub(super) end: Vec<f64>,
    bound: Vec<Bound>,
    pub(super) makespan: f64,
}

impl Instance<'_, '_> {
    /// Earliest times under `order` (a linear extension of precedence).
    pub(super) fn forward(&self, order: &[usize]) -> Result<Pass, ScheduleError> {
        Ok(self
            .forward_within(order, f64::INFINITY)?
            .expect("no limit"))
    }

    /// [`Instance::forward`], giving up (None) as soon as some task ends at
    /// or after `limit`: such an order cannot beat a makespan of `limit`.
    pub(super) fn forward_within(
        &self,
        order: &[usize],
        limit: f64,
    ) -> Result<Option<Pass>, ScheduleError> {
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

    /// The disjunctive arcs (earlier task, later task) on the critical path.
    pub(super) fn critical_disjunctions(&self, pass: &Pass) -> Vec<(usize, usize)> {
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
}

//! The forward pass over one order: earliest times and the makespan, as the
//! longest-path pass over the order's constraint DAG, and its critical path.
//! Passes write into a [`Pass`] that is reused from pass to pass, so the
//! search over orders allocates nothing per pass.

use super::ScheduleError;
use super::instance::View;

/// What fixed a task's start, for the critical path.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    Zero,
    Precedence(usize),
    Mutex(usize),
    /// The robot's previous task (None: its start position).
    Robot(usize, Option<usize>),
}

/// The result of a forward pass, and the buffers of the next one.
#[derive(Default)]
pub(super) struct Pass {
    /// Position of each task in the order.
    pub(super) pos: Vec<usize>,
    free: Vec<f64>,
    last: Vec<Option<usize>>,
    pub(super) start: Vec<f64>,
    pub(super) end: Vec<f64>,
    bound: Vec<Bound>,
    pub(super) makespan: f64,
}

/// Earliest times under `order` (a linear extension of precedence) into
/// `pass`, giving up (false, `pass` then holds nothing of use) as soon as
/// some task ends at or after `limit`: such an order cannot beat a makespan
/// of `limit`.
pub(super) fn forward_within<V: View>(
    v: &V,
    order: &[usize],
    limit: f64,
    pass: &mut Pass,
) -> Result<bool, ScheduleError> {
    let s = v.s();
    let p = s.problem;
    let n = order.len();
    let Pass {
        pos,
        free,
        last,
        start,
        end,
        bound,
        makespan,
    } = pass;
    reset(pos, n, 0);
    for (i, &t) in order.iter().enumerate() {
        pos[t] = i;
    }
    let robots = p.robots().len();
    reset(free, robots, 0.0);
    reset(last, robots, None);
    reset(start, n, 0.0);
    reset(end, n, 0.0);
    reset(bound, n, Bound::Zero);
    for &t in order {
        let (mut st, mut b) = (0.0f64, Bound::Zero);
        for &a in p.network().predecessors(t) {
            if end[a] > st {
                (st, b) = (end[a], Bound::Precedence(a));
            }
        }
        for &m in &s.mutex[t] {
            if pos[m] < pos[t] && end[m] > st {
                (st, b) = (end[m], Bound::Mutex(m));
            }
        }
        let members = v.members(t);
        for &r in members {
            let arrive = free[r] + v.leg(r, last[r], t)?;
            if arrive > st {
                (st, b) = (arrive, Bound::Robot(r, last[r]));
            }
        }
        start[t] = st;
        end[t] = st + v.exec(t);
        if end[t] >= limit {
            return Ok(false);
        }
        bound[t] = b;
        for &r in members {
            free[r] = end[t];
            last[r] = Some(t);
        }
    }
    *makespan = end.iter().copied().fold(0.0, f64::max);
    Ok(true)
}

/// `buf` as `n` copies of `value`, keeping its allocation.
fn reset<T: Clone>(buf: &mut Vec<T>, n: usize, value: T) {
    buf.clear();
    buf.resize(n, value);
}

/// Earliest times under `order`, in a pass of its own.
pub(super) fn forward<V: View>(v: &V, order: &[usize]) -> Result<Pass, ScheduleError> {
    let mut pass = Pass::default();
    forward_within(v, order, f64::INFINITY, &mut pass)?;
    Ok(pass)
}

/// The disjunctive arcs (earlier task, later task) on the critical path of
/// `pass`, into `arcs`.
pub(super) fn critical_disjunctions(pass: &Pass, arcs: &mut Vec<(usize, usize)>) {
    arcs.clear();
    let Some(mut t) =
        (0..pass.end.len()).max_by(|&a, &b| pass.end[a].total_cmp(&pass.end[b]).then(b.cmp(&a)))
    else {
        return;
    };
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
}

/// The tasks of the critical path of `pass`, from the last to end back to
/// the first, into `tasks`.
pub(super) fn critical_tasks(pass: &Pass, tasks: &mut Vec<usize>) {
    tasks.clear();
    let Some(mut t) =
        (0..pass.end.len()).max_by(|&a, &b| pass.end[a].total_cmp(&pass.end[b]).then(b.cmp(&a)))
    else {
        return;
    };
    loop {
        tasks.push(t);
        match pass.bound[t] {
            Bound::Zero | Bound::Robot(_, None) => break,
            Bound::Precedence(a) | Bound::Mutex(a) | Bound::Robot(_, Some(a)) => t = a,
        }
    }
}

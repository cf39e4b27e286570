//! A cheap upper bound on a child's makespan, from its parent's schedule
//! alone: the first stage of the search's two-stage child evaluation.
//!
//! The child's constraint DAG under the parent's order differs from the
//! parent's only around the added robot `r` on task `t`: the edge from `r`'s
//! previous task `p` to `t`, the edge from `t` to `r`'s next task `n`
//! replacing the edge `p -> n`, and `t`'s execution time, which may grow. So
//! the child's longest path either avoids `t`, and then is a path of the
//! parent's DAG (at most the parent's makespan), or passes through `t`, and
//! then is `head(t) + exec(t) + tail(t)` with the head and the tail read
//! from the parent's forward pass and one backward pass. The maximum of the
//! two is exact when the path through `t` is the longer one, and never below
//! what [`Prepared::child`](super::Prepared::child) returns, which tries the
//! parent's order among others.

use super::instance::{Instance, View};
use super::{Schedule, ScheduleError};
use crate::problem::{RobotId, TaskId};

/// The parent's schedule made ready for estimates: each task's position and
/// tail, and each robot's tasks in order.
pub struct Estimator<'i, 's, 'a> {
    inst: &'i Instance<'s, 'a>,
    parent: &'i Schedule,
    pos: Vec<usize>,
    /// The longest path from the end of each task to the makespan.
    tail: Vec<f64>,
    /// Each robot's tasks, in the parent's order.
    own: Vec<Vec<usize>>,
}

impl<'i, 's, 'a> Estimator<'i, 's, 'a> {
    /// One backward pass over `parent` (a schedule of `inst`'s allocation).
    pub(super) fn new(
        inst: &'i Instance<'s, 'a>,
        parent: &'i Schedule,
    ) -> Result<Estimator<'i, 's, 'a>, ScheduleError> {
        let p = inst.s.problem;
        let n = parent.order.len();
        let mut pos = vec![0; n];
        let mut own = vec![Vec::new(); p.robots().len()];
        for (i, t) in parent.order.iter().enumerate() {
            pos[t.index()] = i;
            for &r in inst.members(t.index()) {
                own[r].push(t.index());
            }
        }
        // Each member's next task after each task, for the robot edges.
        let mut next: Vec<Option<usize>> = vec![None; p.robots().len()];
        let mut tail = vec![0.0f64; n];
        for t in parent.order.iter().rev().map(|t| t.index()) {
            let mut longest = 0.0f64;
            for &y in p.network().successors(t) {
                longest = longest.max(inst.exec(y) + tail[y]);
            }
            for &m in &inst.s.mutex[t] {
                if pos[m] > pos[t] {
                    longest = longest.max(inst.exec(m) + tail[m]);
                }
            }
            for &r in inst.members(t) {
                if let Some(y) = next[r] {
                    longest = longest.max(inst.leg(r, Some(t), y)? + inst.exec(y) + tail[y]);
                }
                next[r] = Some(t);
            }
            tail[t] = longest;
        }
        Ok(Estimator {
            inst,
            parent,
            pos,
            tail,
            own,
        })
    }

    /// An upper bound on the makespan of the child with `robot` added to
    /// `task`, under the parent's order; the parent's makespan when the
    /// robot is already on the task.
    pub fn makespan(&self, robot: RobotId, task: TaskId) -> Result<f64, ScheduleError> {
        Ok(self.insertion(robot, task)?.makespan)
    }

    /// [`makespan`](Estimator::makespan), with what the insertion does
    /// locally: how much later the task ends, and how much later the
    /// robot could start its next task (0 for either when it is no later).
    pub(crate) fn insertion(
        &self,
        robot: RobotId,
        task: TaskId,
    ) -> Result<Insertion, ScheduleError> {
        let (r, t) = (robot.index(), task.index());
        let (s, p) = (self.inst.s, self.inst.s.problem);
        if self.inst.members(t).contains(&r) {
            let makespan = self.parent.makespan;
            return Ok(Insertion {
                makespan,
                later: 0.0,
                push: 0.0,
            });
        }
        let own = &self.own[r];
        let i = own.partition_point(|&x| self.pos[x] < self.pos[t]);
        let prev = i.checked_sub(1).map(|j| own[j]);
        let next = own.get(i).copied();
        let task = &p.tasks()[t];
        let from = prev.map_or(p.robots()[r].at.point, |x| p.tasks()[x].to.point);
        let arrive = prev.map_or(0.0, |x| self.parent.end[x])
            + s.travel(r, from, task.from.point)
                .map_err(|e| s.motion_error(r, prev, t, e))?;
        let start = self.parent.start[t].max(arrive);
        let exec = self.inst.exec(t).max(s.exec_time(r, t)?);
        let mut tail = self.tail[t];
        let mut push = 0.0f64;
        if let Some(y) = next {
            let leg = s
                .travel(r, task.to.point, p.tasks()[y].from.point)
                .map_err(|e| s.motion_error(r, Some(t), y, e))?;
            tail = tail.max(leg + self.inst.exec(y) + self.tail[y]);
            push = (start + exec + leg - self.parent.start[y]).max(0.0);
        }
        Ok(Insertion {
            makespan: self.parent.makespan.max(start + exec + tail),
            later: (start + exec - self.parent.end[t]).max(0.0),
            push,
        })
    }
}

/// What adding a robot to a task does under the parent's order (see
/// [`Estimator::insertion`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Insertion {
    /// An upper bound on the child's makespan.
    pub(crate) makespan: f64,
    /// How much later the task ends.
    pub(crate) later: f64,
    /// How much later the robot's next task could start.
    pub(crate) push: f64,
}

//! One allocation made ready to evaluate: coalitions, execution times and
//! each robot's travel table over its own tasks, so that passes over many
//! orders never query the motion layer.

use super::{ScheduleError, Scheduler};
use crate::motion::MotionError;
use crate::problem::Allocation;
use crate::problem::{PointId, RobotId, SpeciesId, TaskId};

/// An allocation ready to evaluate: members, execution times, and the motion
/// queries every order needs.
pub(super) struct Instance<'s, 'a> {
    pub(super) s: &'s Scheduler<'a>,
    pub(super) members: Vec<Vec<usize>>,
    /// Static duration plus the slowest member's path from `from` to `to`.
    pub(super) exec: Vec<f64>,
    /// Per robot, the slot of each task: 0 for none, i + 1 for its i-th task.
    slot: Vec<Vec<u32>>,
    /// Per robot, how many tasks it has.
    count: Vec<usize>,
    /// Per robot with k tasks, a (k + 1) x k table of travel times: from
    /// its start (row 0) or the `to` of its task i (row i + 1) to the `from`
    /// of its task j; NaN where the motion layer found no path.
    legs: Vec<Vec<f64>>,
}

impl<'a> Scheduler<'a> {
    fn species(&self, r: usize) -> (SpeciesId, f64) {
        let robot = &self.problem.robots()[r];
        (
            robot.species,
            self.problem.species()[robot.species.index()].speed,
        )
    }

    /// Travel time of robot `r` between two points.
    pub(super) fn travel(&self, r: usize, a: PointId, b: PointId) -> Result<f64, MotionError> {
        let (species, speed) = self.species(r);
        Ok(self.motion.length(species, a, b)? / speed)
    }

    /// The execution time of task `t` for robot `r` alone: the duration
    /// plus its path from `from` to `to`.
    pub(super) fn exec_time(&self, r: usize, t: usize) -> Result<f64, ScheduleError> {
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

    pub(super) fn instance(&self, alloc: &Allocation) -> Result<Instance<'_, 'a>, ScheduleError> {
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
}

/// What a forward pass reads of an allocation: an [`Instance`], or a
/// [`Child`] of one (one more robot on one task).
pub(super) trait View {
    /// The scheduler (problem, mutex partners, tabu parameters).
    fn s(&self) -> &Scheduler<'_>;
    /// The members of task `t`, ascending.
    fn members(&self, t: usize) -> &[usize];
    /// The execution time of task `t`.
    fn exec(&self, t: usize) -> f64;
    /// Travel time of robot `r` from after `prev` (None: its start) to task
    /// `t`, or why it cannot go.
    fn leg(&self, r: usize, prev: Option<usize>, t: usize) -> Result<f64, ScheduleError>;
}

/// An instance with robot `r` added to task `t`, as a delta over its
/// parent: only the task's members and execution time and the robot's
/// slots and travel table differ, everything else is the parent's.
pub(super) struct Child<'i, 's, 'a> {
    base: &'i Instance<'s, 'a>,
    t: usize,
    r: usize,
    members_t: Vec<usize>,
    exec_t: f64,
    slot_r: Vec<u32>,
    count_r: usize,
    legs_r: Vec<f64>,
}

impl<'s, 'a> Instance<'s, 'a> {
    /// This instance with robot `r` added to task `t` (None when `r` is
    /// already a member: the child is this instance). The robot's travel
    /// table is asked of the motion layer afresh, exactly as
    /// [`Scheduler::instance`] does, so the motion counters stay as they
    /// were (copying the parent's entries would skip those memo hits).
    pub(super) fn child(
        &self,
        t: usize,
        r: usize,
    ) -> Result<Option<Child<'_, 's, 'a>>, ScheduleError> {
        if self.members[t].contains(&r) {
            return Ok(None);
        }
        let exec_t = self.exec[t].max(self.s.exec_time(r, t)?);
        let mut members_t = Vec::with_capacity(self.members[t].len() + 1);
        members_t.extend_from_slice(&self.members[t]);
        members_t.insert(members_t.partition_point(|&x| x < r), r);
        // The robot's tasks in task order, renumbered: t is its i0-th.
        let mut slot_r = self.slot[r].clone();
        let mut i0 = 0;
        for (x, slot) in slot_r.iter_mut().enumerate() {
            if *slot != 0 {
                if x < t {
                    i0 += 1;
                } else {
                    *slot += 1;
                }
            }
        }
        slot_r[t] = i0 as u32 + 1;
        let k = self.count[r];
        let mut own = vec![0usize; k + 1];
        for (x, &slot) in slot_r.iter().enumerate() {
            if slot != 0 {
                own[slot as usize - 1] = x;
            }
        }
        let legs_r = self.s.legs_of(r, &own);
        Ok(Some(Child {
            base: self,
            t,
            r,
            members_t,
            exec_t,
            slot_r,
            count_r: k + 1,
            legs_r,
        }))
    }
}

impl Instance<'_, '_> {
    /// Robot `r` added to task `t` in place (nothing when it is a member):
    /// the same instance as [`Scheduler::instance`] builds for the larger
    /// allocation, at the cost of one robot's travel table.
    pub(super) fn assign(&mut self, t: usize, r: usize) -> Result<(), ScheduleError> {
        if self.members[t].contains(&r) {
            return Ok(());
        }
        let e = self.s.exec_time(r, t)?;
        let m = &mut self.members[t];
        m.insert(m.partition_point(|&x| x < r), r);
        self.exec[t] = self.exec[t].max(e);
        self.slot[r][t] = 1;
        self.renumber(r);
        Ok(())
    }

    /// Robot `r` taken off task `t` in place (nothing when it is not a
    /// member).
    pub(super) fn unassign(&mut self, t: usize, r: usize) -> Result<(), ScheduleError> {
        let Some(i) = self.members[t].iter().position(|&x| x == r) else {
            return Ok(());
        };
        self.members[t].remove(i);
        let mut e = self.s.problem.tasks()[t].duration;
        for &x in &self.members[t] {
            e = e.max(self.s.exec_time(x, t)?);
        }
        self.exec[t] = e;
        self.slot[r][t] = 0;
        self.renumber(r);
        Ok(())
    }

    /// Robot `r`'s slots, count and travel table again from which slots
    /// are set.
    fn renumber(&mut self, r: usize) {
        let mut own = Vec::with_capacity(self.count[r] + 1);
        for (x, slot) in self.slot[r].iter_mut().enumerate() {
            if *slot != 0 {
                own.push(x);
                *slot = own.len() as u32;
            }
        }
        self.count[r] = own.len();
        self.legs[r] = self.s.legs_of(r, &own);
    }
}

impl View for Instance<'_, '_> {
    fn s(&self) -> &Scheduler<'_> {
        self.s
    }
    fn members(&self, t: usize) -> &[usize] {
        &self.members[t]
    }
    fn exec(&self, t: usize) -> f64 {
        self.exec[t]
    }
    fn leg(&self, r: usize, prev: Option<usize>, t: usize) -> Result<f64, ScheduleError> {
        leg_in(
            self.s,
            &self.slot[r],
            self.count[r],
            &self.legs[r],
            r,
            prev,
            t,
        )
    }
}

impl View for Child<'_, '_, '_> {
    fn s(&self) -> &Scheduler<'_> {
        self.base.s
    }
    fn members(&self, t: usize) -> &[usize] {
        if t == self.t {
            &self.members_t
        } else {
            &self.base.members[t]
        }
    }
    fn exec(&self, t: usize) -> f64 {
        if t == self.t {
            self.exec_t
        } else {
            self.base.exec[t]
        }
    }
    fn leg(&self, r: usize, prev: Option<usize>, t: usize) -> Result<f64, ScheduleError> {
        if r == self.r {
            leg_in(
                self.base.s,
                &self.slot_r,
                self.count_r,
                &self.legs_r,
                r,
                prev,
                t,
            )
        } else {
            self.base.leg(r, prev, t)
        }
    }
}

/// Robot `r`'s leg from after `prev` to `t` in its table (`slot`, `count`,
/// `legs`, see [`Instance`]), or why it cannot go.
fn leg_in(
    s: &Scheduler,
    slot: &[u32],
    count: usize,
    legs: &[f64],
    r: usize,
    prev: Option<usize>,
    t: usize,
) -> Result<f64, ScheduleError> {
    let row = prev.map_or(0, |x| slot[x] as usize);
    let time = legs[row * count + slot[t] as usize - 1];
    if time.is_nan() {
        let p = s.problem;
        let from = prev.map_or(p.robots()[r].at.point, |x| p.tasks()[x].to.point);
        let error = s
            .travel(r, from, p.tasks()[t].from.point)
            .expect_err("NaN marks a failed motion query");
        return Err(s.motion_error(r, prev, t, error));
    }
    Ok(time)
}

impl Scheduler<'_> {
    /// Robot `r` cannot go from after `prev` (None: its start) to task `t`.
    pub(super) fn motion_error(
        &self,
        r: usize,
        prev: Option<usize>,
        t: usize,
        error: MotionError,
    ) -> ScheduleError {
        let p = self.problem;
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
}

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

impl<'s, 'a> Instance<'s, 'a> {
    /// This instance with robot `r` added to task `t`: only the task's
    /// execution time and the robot's travel table change.
    pub(super) fn with_member(
        &self,
        t: usize,
        r: usize,
    ) -> Result<Instance<'s, 'a>, ScheduleError> {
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
    pub(super) fn leg(
        &self,
        r: usize,
        prev: Option<usize>,
        t: usize,
    ) -> Result<f64, ScheduleError> {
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
}

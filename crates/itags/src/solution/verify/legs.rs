//! A robot's legs, rule by rule: one before each of its tasks, in order,
//! each from where the robot was to the task's `from`, departing after the
//! previous task ends, no faster than its speed allows, arriving by the
//! task's start; and one task at a time.

use std::collections::BTreeMap;

use super::rules::{Planned, Verifier};
use super::{Rule, geq, names, near, num, pt, tolerance};
use crate::geometry::{Point, polyline_length};
use crate::problem::{RobotId, TaskId};
use crate::solution::file::{Leg, RobotPlan};

/// One leg under check, and how its messages name it.
struct LegAt<'a> {
    r: RobotId,
    robot: &'a str,
    /// Its index among the robot's legs (0: the first).
    k: usize,
    task: TaskId,
    task_name: &'a str,
    /// `robot "r", leg n (to task "t")`: the subject of its messages.
    what: String,
}

/// The tasks whose coalition has robot `r`, in task order.
fn tasks_of(r: RobotId, planned: &[Option<Planned>]) -> Vec<TaskId> {
    (0..planned.len())
        .filter(|&t| {
            planned[t]
                .as_ref()
                .is_some_and(|p| p.coalition.contains(&r))
        })
        .map(TaskId::from)
        .collect()
}

impl<'a> Verifier<'a> {
    /// A robot's legs, and that its tasks do not overlap.
    pub(super) fn check_robot(
        &mut self,
        r: RobotId,
        planned: &[Option<Planned>],
        robots: &[RobotPlan],
    ) {
        let robot = self.robot_name(r);
        let mine = tasks_of(r, planned);
        self.check_overlap(r, &mine, planned);
        let Some(plan) = robots.iter().find(|p| p.name == robot) else {
            self.check_no_entry(robot, &mine);
            return;
        };
        self.check_leg_tasks(robot, plan, &mine, planned);
        self.check_legs(r, plan, planned);
    }

    /// A robot without an entry in `robots` is in no coalition.
    fn check_no_entry(&mut self, robot: &str, mine: &[TaskId]) {
        if !mine.is_empty() {
            let tasks: Vec<&str> = mine.iter().map(|&t| self.task_name(t)).collect();
            self.push(
                Rule::Legs,
                format!(
                    "robot \"{robot}\" is in the coalition of {} {} but has no entry in robots",
                    if tasks.len() == 1 { "task" } else { "tasks" },
                    names(&tasks)
                ),
            );
        }
    }

    /// The legs name exactly the robot's tasks (`mine`), each once.
    fn check_leg_tasks(
        &mut self,
        robot: &str,
        plan: &RobotPlan,
        mine: &[TaskId],
        planned: &[Option<Planned>],
    ) {
        let problem = self.problem;
        let mut leg_of: BTreeMap<TaskId, usize> = BTreeMap::new();
        for (k, leg) in plan.legs.iter().enumerate() {
            let Some(t) = problem.task_by_name(&leg.to_task) else {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\": leg {} goes to unknown task \"{}\"",
                        k + 1,
                        leg.to_task
                    ),
                );
                continue;
            };
            if planned[t.index()].is_some() && !mine.contains(&t) {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\": leg {} goes to task \"{}\", but the robot is not in its coalition",
                        k + 1,
                        leg.to_task
                    ),
                );
            }
            if let Some(j) = leg_of.get(&t) {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\": leg {} goes to task \"{}\" again (leg {} did)",
                        k + 1,
                        leg.to_task,
                        j + 1
                    ),
                );
            } else {
                leg_of.insert(t, k);
            }
        }
        for &t in mine {
            if !leg_of.contains_key(&t) {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\" is in the coalition of task \"{}\" but has no leg to it",
                        self.task_name(t)
                    ),
                );
            }
        }
    }

    /// Leg by leg: where it starts and ends, when, how fast.
    fn check_legs(&mut self, r: RobotId, plan: &RobotPlan, planned: &[Option<Planned>]) {
        let problem = self.problem;
        let robot = self.robot_name(r);
        let start_at = problem.point(problem.robots()[r.index()].at.point);
        // Where the robot is before the leg (None: unknown) and in words.
        let mut pos: Option<(Point, String)> = Some((start_at, "its start".to_string()));
        // The previous leg's task, when known.
        let mut prev: Option<TaskId> = None;
        for (k, leg) in plan.legs.iter().enumerate() {
            let Some(t) = problem.task_by_name(&leg.to_task) else {
                pos = None;
                prev = None;
                continue;
            };
            let n = k + 1;
            let task_name = self.task_name(t);
            let at = LegAt {
                r,
                robot,
                k,
                task: t,
                task_name,
                what: format!("robot \"{robot}\", leg {n} (to task \"{task_name}\")"),
            };
            let length = self.check_leg_path(&at, leg, pos.as_ref());
            self.check_leg_times(&at, leg, length, prev, planned);
            let task = &problem.tasks()[t.index()];
            pos = Some((
                problem.point(task.to.point),
                format!("the end of task \"{task_name}\""),
            ));
            prev = Some(t);
        }
    }

    /// A leg's path: from where the robot is (`pos`, when known) to the
    /// task's `from`, in free space. Returns its length, when it has one.
    fn check_leg_path(
        &mut self,
        at: &LegAt,
        leg: &Leg,
        pos: Option<&(Point, String)>,
    ) -> Option<f64> {
        let problem = self.problem;
        let from = problem.point(problem.tasks()[at.task.index()].from.point);
        let what = &at.what;
        let (Some(&first), Some(&last)) = (leg.path.first(), leg.path.last()) else {
            self.push(Rule::Legs, format!("{what}: path is empty"));
            return None;
        };
        if !self.finite_path(what, &leg.path) {
            return None;
        }
        if let Some((p, where_)) = pos {
            if !near(first, *p) {
                self.push(
                    Rule::Legs,
                    format!(
                        "{what}: path starts at {}, but the robot is at {} ({where_})",
                        pt(first),
                        pt(*p)
                    ),
                );
            }
        }
        if !near(last, from) {
            self.push(
                Rule::Legs,
                format!(
                    "{what}: path ends at {}, not at the task's from {}",
                    pt(last),
                    pt(from)
                ),
            );
        }
        self.check_free(what, at.r, &leg.path);
        Some(polyline_length(&leg.path))
    }

    /// A leg's times: finite; the first departs at time 0 or later, later
    /// ones after the previous leg's task; fast enough for its `length`;
    /// arriving by the task's start.
    fn check_leg_times(
        &mut self,
        at: &LegAt,
        leg: &Leg,
        length: Option<f64>,
        prev: Option<TaskId>,
        planned: &[Option<Planned>],
    ) {
        let (robot, task_name, what) = (at.robot, at.task_name, &at.what);
        let times = planned[at.task.index()].as_ref().and_then(|p| p.times);
        let prev_times = prev.and_then(|u| planned[u.index()].as_ref()?.times);
        if !(leg.depart.is_finite() && leg.arrive.is_finite()) {
            self.push(
                Rule::Format,
                format!(
                    "{what}: depart {} and arrive {} must be finite",
                    num(leg.depart),
                    num(leg.arrive)
                ),
            );
            return;
        }
        let (depart, arrive) = (leg.depart, leg.arrive);
        if at.k == 0 && !geq(depart, 0.0) {
            self.push(
                Rule::Legs,
                format!("{what}: departs at {}, before time 0", num(depart)),
            );
        }
        if let (Some(u), Some(prev_times)) = (prev, prev_times) {
            self.check_leg_order(at, depart, times, u, prev_times);
        }
        if let Some(length) = length {
            self.check_travel(at, depart, arrive, length);
        }
        if let Some((s, _)) = times {
            if !geq(s, arrive) {
                self.push(
                    Rule::Arrival,
                    format!(
                        "robot \"{robot}\" arrives at task \"{task_name}\" at {}, after it starts at {}",
                        num(arrive),
                        num(s)
                    ),
                );
            }
        }
    }

    /// A leg after the one to task `u` (times `(ps, pe)`): its task starts
    /// no earlier than `u`, and it departs after `u` ends.
    fn check_leg_order(
        &mut self,
        at: &LegAt,
        depart: f64,
        times: Option<(f64, f64)>,
        u: TaskId,
        (ps, pe): (f64, f64),
    ) {
        let (what, task_name) = (&at.what, at.task_name);
        let prev_name = self.task_name(u);
        match times {
            Some((s, _)) if !geq(s, ps) => self.push(
                Rule::Legs,
                format!(
                    "{what}: task \"{task_name}\" starts at {}, before the previous leg's task \"{prev_name}\" at {}: legs must follow the order of the robot's tasks",
                    num(s),
                    num(ps)
                ),
            ),
            // The two tasks overlap: reported as one task at a time.
            Some((s, _)) if !geq(s, pe) => {}
            _ if !geq(depart, pe) => self.push(
                Rule::Legs,
                format!(
                    "{what}: departs at {}, before the previous task \"{prev_name}\" ends at {}",
                    num(depart),
                    num(pe)
                ),
            ),
            _ => {}
        }
    }

    /// A leg is no faster than the robot's speed allows for its `length`.
    fn check_travel(&mut self, at: &LegAt, depart: f64, arrive: f64, length: f64) {
        let (what, species) = (&at.what, self.problem.robot_species(at.r));
        let need = length / species.speed;
        let took = arrive - depart;
        if took < need - tolerance(&[depart, arrive, need]) {
            self.push(
                Rule::Travel,
                format!(
                    "{what}: departs at {} and arrives at {}, {} s for length {} at speed {}, which needs {} s",
                    num(depart),
                    num(arrive),
                    num(took),
                    num(length),
                    num(species.speed),
                    num(need)
                ),
            );
        }
    }

    /// A robot's tasks, by start, do not overlap.
    fn check_overlap(&mut self, r: RobotId, mine: &[TaskId], planned: &[Option<Planned>]) {
        let mut timed: Vec<(f64, f64, TaskId)> = mine
            .iter()
            .filter_map(|&t| {
                let (s, e) = planned[t.index()].as_ref()?.times?;
                Some((s, e, t))
            })
            .collect();
        timed.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        for w in timed.windows(2) {
            let ((_, pe, a), (s, _, b)) = (w[0], w[1]);
            if !geq(s, pe) {
                self.push(
                    Rule::OneTaskAtATime,
                    format!(
                        "robot \"{}\": task \"{}\" starts at {} before task \"{}\" ends at {}",
                        self.robot_name(r),
                        self.task_name(b),
                        num(s),
                        self.task_name(a),
                        num(pe)
                    ),
                );
            }
        }
    }
}

//! The `Verifier` and its checks, in the order it runs them: the document,
//! the allocation, each task's traits and execution, each robot's legs (in
//! `legs.rs`), precedence and mutex pairs, the makespan.

use std::collections::{BTreeMap, BTreeSet};

use super::space::SpaceCheck;
use super::{Rule, Violation, eq, geq, more_segments, names, near, num, pt};
use crate::geometry::{Point, polyline_length};
use crate::problem::{Problem, RobotId, TRAIT_TOLERANCE, TaskId};
use crate::solution::file::{RobotPlan, SOLUTION_FORMAT, SolutionFile, TaskPlan};

/// Checks one solution against its problem, collecting violations.
pub(super) struct Verifier<'a> {
    pub(super) problem: &'a Problem,
    out: Vec<Violation>,
    /// One per species.
    spaces: Vec<SpaceCheck<'a>>,
}

/// What the checks know of one task after reading `tasks`.
pub(super) struct Planned<'s> {
    plan: &'s TaskPlan,
    /// The coalition's known robots, without repeats, in the given order.
    pub(super) coalition: Vec<RobotId>,
    /// Start and end, when both are finite.
    pub(super) times: Option<(f64, f64)>,
}

/// The coalition member whose execution path takes longest.
struct Slowest {
    robot: RobotId,
    length: f64,
    speed: f64,
    /// length / speed.
    time: f64,
}

impl<'a> Verifier<'a> {
    /// A verifier for `problem`, with the free space of each species.
    pub(super) fn new(problem: &'a Problem) -> Verifier<'a> {
        Verifier {
            problem,
            out: Vec::new(),
            spaces: problem
                .species()
                .iter()
                .map(|s| SpaceCheck::new(problem, s.space, s.radius))
                .collect(),
        }
    }

    /// Every violation of `solution`, in the order the checks find them.
    pub(super) fn violations(mut self, solution: &SolutionFile) -> Vec<Violation> {
        self.run(solution);
        self.out
    }

    pub(super) fn push(&mut self, rule: Rule, message: String) {
        self.out.push(Violation { rule, message });
    }

    pub(super) fn task_name(&self, t: TaskId) -> &'a str {
        &self.problem.tasks()[t.index()].name
    }

    pub(super) fn robot_name(&self, r: RobotId) -> &'a str {
        &self.problem.robots()[r.index()].name
    }

    fn run(&mut self, solution: &SolutionFile) {
        let problem = self.problem;
        if solution.format != SOLUTION_FORMAT {
            self.push(
                Rule::Format,
                format!(
                    "format is \"{}\", expected \"{SOLUTION_FORMAT}\"",
                    solution.format
                ),
            );
        }
        if solution.problem != problem.name() {
            self.push(
                Rule::Format,
                format!(
                    "the solution is for problem \"{}\", not \"{}\": nothing else is checked",
                    solution.problem,
                    problem.name()
                ),
            );
            // Another problem's solution: every other finding would be noise.
            return;
        }
        if solution.status != crate::solution::Status::Solved {
            let reason = solution
                .reason
                .as_ref()
                .map_or_else(String::new, |r| format!(" ({r})"));
            self.push(
                Rule::Format,
                format!(
                    "status \"{}\"{reason}: there is no schedule to verify",
                    solution.status
                ),
            );
            return;
        }
        let missing: Vec<&str> = [
            ("makespan", solution.makespan.is_none()),
            ("allocation", solution.allocation.is_none()),
            ("tasks", solution.tasks.is_none()),
            ("robots", solution.robots.is_none()),
        ]
        .iter()
        .filter(|(_, m)| *m)
        .map(|(k, _)| *k)
        .collect();
        if !missing.is_empty() {
            self.push(
                Rule::Format,
                format!(
                    "status \"solved\" but no {}",
                    missing
                        .iter()
                        .map(|k| format!("\"{k}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            return;
        }
        let (Some(makespan), Some(allocation), Some(tasks), Some(robots)) = (
            solution.makespan,
            &solution.allocation,
            &solution.tasks,
            &solution.robots,
        ) else {
            return;
        };

        self.check_allocation(allocation);
        let planned = self.read_tasks(tasks, allocation);
        self.check_robot_names(robots);
        for (t, p) in planned.iter().enumerate() {
            if let Some(p) = p {
                self.check_traits(TaskId::from(t), p);
                self.check_execution(TaskId::from(t), p);
            }
        }
        for r in 0..problem.robots().len() {
            self.check_robot(RobotId::from(r), &planned, robots);
        }
        self.check_pairs(&planned);
        self.check_makespan(makespan, &planned);
    }

    /// Unknown or repeated robot names in a coalition (`what` says whose).
    fn check_coalition_names(&mut self, what: &str, coalition: &[String]) {
        let mut seen = BTreeSet::new();
        for name in coalition {
            if self.problem.robot_by_name(name).is_none() {
                self.push(
                    Rule::Allocation,
                    format!("{what} names unknown robot \"{name}\""),
                );
            }
            if !seen.insert(name.as_str()) {
                self.push(
                    Rule::Allocation,
                    format!("{what} names robot \"{name}\" more than once"),
                );
            }
        }
    }

    fn check_allocation(&mut self, allocation: &BTreeMap<String, Vec<String>>) {
        for (task, coalition) in allocation {
            if self.problem.task_by_name(task).is_none() {
                self.push(
                    Rule::Allocation,
                    format!("allocation names unknown task \"{task}\""),
                );
            }
            self.check_coalition_names(&format!("the allocation of task \"{task}\""), coalition);
        }
        for t in self.problem.tasks() {
            if !allocation.contains_key(&t.name) {
                self.push(
                    Rule::Allocation,
                    format!("task \"{}\" is missing from allocation", t.name),
                );
            }
        }
    }

    /// Checks the names in `tasks` and returns, per problem task, its first
    /// plan.
    fn read_tasks<'s>(
        &mut self,
        tasks: &'s [TaskPlan],
        allocation: &BTreeMap<String, Vec<String>>,
    ) -> Vec<Option<Planned<'s>>> {
        let problem = self.problem;
        let mut planned: Vec<Option<Planned<'s>>> =
            (0..problem.tasks().len()).map(|_| None).collect();
        let mut count = vec![0usize; problem.tasks().len()];
        for plan in tasks {
            let Some(t) = problem.task_by_name(&plan.name) else {
                self.push(
                    Rule::Allocation,
                    format!("tasks lists unknown task \"{}\"", plan.name),
                );
                continue;
            };
            count[t.index()] += 1;
            if count[t.index()] == 2 {
                let n = tasks.iter().filter(|p| p.name == plan.name).count();
                self.push(
                    Rule::Allocation,
                    format!("task \"{}\" appears {n} times in tasks", plan.name),
                );
            }
            if planned[t.index()].is_some() {
                continue;
            }
            self.check_coalition_names(
                &format!("the coalition of task \"{}\"", plan.name),
                &plan.coalition,
            );
            if let Some(allocated) = allocation.get(&plan.name) {
                let a: BTreeSet<&str> = allocated.iter().map(String::as_str).collect();
                let c: BTreeSet<&str> = plan.coalition.iter().map(String::as_str).collect();
                if a != c {
                    let c: Vec<&str> = plan.coalition.iter().map(String::as_str).collect();
                    let a: Vec<&str> = allocated.iter().map(String::as_str).collect();
                    self.push(
                        Rule::Allocation,
                        format!(
                            "task \"{}\": coalition {} in tasks differs from allocation {}",
                            plan.name,
                            names(&c),
                            names(&a)
                        ),
                    );
                }
            }
            let mut coalition: Vec<RobotId> = Vec::new();
            for name in &plan.coalition {
                if let Some(r) = problem.robot_by_name(name) {
                    if !coalition.contains(&r) {
                        coalition.push(r);
                    }
                }
            }
            let times = if plan.start.is_finite() && plan.end.is_finite() {
                Some((plan.start, plan.end))
            } else {
                self.push(
                    Rule::Format,
                    format!(
                        "task \"{}\": start {} and end {} must be finite",
                        plan.name,
                        num(plan.start),
                        num(plan.end)
                    ),
                );
                None
            };
            planned[t.index()] = Some(Planned {
                plan,
                coalition,
                times,
            });
        }
        for (t, task) in problem.tasks().iter().enumerate() {
            if count[t] == 0 {
                self.push(
                    Rule::Allocation,
                    format!("task \"{}\" is missing from tasks", task.name),
                );
            }
        }
        planned
    }

    fn check_robot_names(&mut self, robots: &[RobotPlan]) {
        let mut count: BTreeMap<&str, usize> = BTreeMap::new();
        for plan in robots {
            if self.problem.robot_by_name(&plan.name).is_none() {
                self.push(
                    Rule::Allocation,
                    format!("robots lists unknown robot \"{}\"", plan.name),
                );
            }
            *count.entry(plan.name.as_str()).or_default() += 1;
        }
        for (name, n) in count {
            if n > 1 {
                self.push(
                    Rule::Allocation,
                    format!("robot \"{name}\" appears {n} times in robots"),
                );
            }
        }
    }

    fn check_traits(&mut self, t: TaskId, p: &Planned) {
        let problem = self.problem;
        let desired = problem.desired_traits();
        let q = problem.robot_traits();
        for (u, trait_name) in problem.traits().iter().enumerate() {
            let need = desired.get(t.index(), u);
            if need <= 0.0 {
                continue;
            }
            let have: f64 = p.coalition.iter().map(|r| q.get(r.index(), u)).sum();
            if have < need * (1.0 - TRAIT_TOLERANCE) {
                let members: Vec<&str> = p.coalition.iter().map(|&r| self.robot_name(r)).collect();
                self.push(
                    Rule::Traits,
                    format!(
                        "task \"{}\": coalition {} has {trait_name} {}, but the task requires {}",
                        self.task_name(t),
                        names(&members),
                        num(have),
                        num(need)
                    ),
                );
            }
        }
    }

    /// A path with a point that is not finite is reported and not checked
    /// further.
    pub(super) fn finite_path(&mut self, what: &str, path: &[Point]) -> bool {
        if let Some(p) = path.iter().find(|p| !p.is_finite()) {
            self.push(
                Rule::Format,
                format!("{what}: point {} is not finite", pt(*p)),
            );
            return false;
        }
        true
    }

    pub(super) fn check_free(&mut self, what: &str, r: RobotId, path: &[Point]) {
        let species = self.problem.robots()[r.index()].species;
        if let Some((why, more)) = self.spaces[species.index()].check_path(path) {
            self.push(Rule::Path, format!("{what}: {why}{}", more_segments(more)));
        }
    }

    /// A task's execution paths, then its times: a milestone without robots
    /// takes exactly its duration, any other task ends no earlier than its
    /// start plus the slowest execution plus its duration.
    fn check_execution(&mut self, t: TaskId, p: &Planned) {
        let slowest = self.check_member_paths(t, p);
        self.check_extra_paths(t, p);
        let Some((start, end)) = p.times else { return };
        if p.coalition.is_empty() && self.problem.tasks()[t.index()].is_milestone() {
            self.check_milestone(t, start, end);
            return;
        }
        self.check_task_end(t, start, end, slowest);
    }

    /// One execution path per member, from the task's `from` to its `to`, in
    /// free space; returns the member that takes longest.
    fn check_member_paths(&mut self, t: TaskId, p: &Planned) -> Option<Slowest> {
        let problem = self.problem;
        let task = &problem.tasks()[t.index()];
        let name = self.task_name(t);
        let (from, to) = (problem.point(task.from.point), problem.point(task.to.point));
        let mut slowest: Option<Slowest> = None;
        for &r in &p.coalition {
            let robot = self.robot_name(r);
            let what = format!("task \"{name}\": execution path of robot \"{robot}\"");
            let Some(path) = p.plan.paths.get(robot) else {
                self.push(
                    Rule::Execution,
                    format!("task \"{name}\": no execution path for robot \"{robot}\""),
                );
                continue;
            };
            let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
                self.push(Rule::Execution, format!("{what} is empty"));
                continue;
            };
            if !self.finite_path(&what, path) {
                continue;
            }
            if !near(first, from) {
                self.push(
                    Rule::Execution,
                    format!(
                        "{what} starts at {}, not at the task's from {}",
                        pt(first),
                        pt(from)
                    ),
                );
            }
            if !near(last, to) {
                self.push(
                    Rule::Execution,
                    format!(
                        "{what} ends at {}, not at the task's to {}",
                        pt(last),
                        pt(to)
                    ),
                );
            }
            self.check_free(&what, r, path);
            let length = polyline_length(path);
            let speed = problem.robot_species(r).speed;
            let time = length / speed;
            if slowest.as_ref().is_none_or(|s| time > s.time) {
                slowest = Some(Slowest {
                    robot: r,
                    length,
                    speed,
                    time,
                });
            }
        }
        slowest
    }

    /// No execution paths for robots outside the coalition.
    fn check_extra_paths(&mut self, t: TaskId, p: &Planned) {
        let name = self.task_name(t);
        for robot in p.plan.paths.keys() {
            if !p.plan.coalition.contains(robot) {
                self.push(
                    Rule::Execution,
                    format!(
                        "task \"{name}\": execution path for robot \"{robot}\", which is not in its coalition"
                    ),
                );
            }
        }
    }

    /// A milestone without robots starts at time 0 or later and takes
    /// exactly its duration.
    fn check_milestone(&mut self, t: TaskId, start: f64, end: f64) {
        let name = self.task_name(t);
        let duration = self.problem.tasks()[t.index()].duration;
        if !geq(start, 0.0) {
            self.push(
                Rule::Milestone,
                format!(
                    "milestone \"{name}\" starts at {}, before time 0",
                    num(start)
                ),
            );
        }
        if !eq(end, start + duration) {
            self.push(
                Rule::Milestone,
                format!(
                    "milestone \"{name}\" has no robots, so it ends exactly at start {} + duration {} = {}, not at {}",
                    num(start),
                    num(duration),
                    num(start + duration),
                    num(end)
                ),
            );
        }
    }

    /// A task starts at time 0 or later and ends no earlier than start +
    /// the slowest member's execution + duration.
    fn check_task_end(&mut self, t: TaskId, start: f64, end: f64, slowest: Option<Slowest>) {
        let name = self.task_name(t);
        let duration = self.problem.tasks()[t.index()].duration;
        if !geq(start, 0.0) {
            self.push(
                Rule::Arrival,
                format!("task \"{name}\" starts at {}, before time 0", num(start)),
            );
        }
        let exec = slowest.as_ref().map_or(0.0, |s| s.time);
        let need = start + exec + duration;
        if !geq(end, need) {
            let why = match slowest {
                Some(s) => format!(
                    " (robot \"{}\": length {} at speed {})",
                    self.robot_name(s.robot),
                    num(s.length),
                    num(s.speed)
                ),
                None => String::new(),
            };
            self.push(
                Rule::TaskEnd,
                format!(
                    "task \"{name}\" ends at {}, before start {} + execution {}{why} + duration {} = {}",
                    num(end),
                    num(start),
                    num(exec),
                    num(duration),
                    num(need)
                ),
            );
        }
    }

    fn check_pairs(&mut self, planned: &[Option<Planned>]) {
        let times = |t: TaskId| planned[t.index()].as_ref().and_then(|p| p.times);
        for &(a, b) in self.problem.precedence() {
            if let (Some((_, ea)), Some((sb, _))) = (times(a), times(b)) {
                if !geq(sb, ea) {
                    self.push(
                        Rule::Precedence,
                        format!(
                            "task \"{}\" starts at {} before task \"{}\" ends at {}",
                            self.task_name(b),
                            num(sb),
                            self.task_name(a),
                            num(ea)
                        ),
                    );
                }
            }
        }
        for &(a, b) in self.problem.mutex() {
            if let (Some((sa, ea)), Some((sb, eb))) = (times(a), times(b)) {
                if !geq(sb, ea) && !geq(sa, eb) {
                    self.push(
                        Rule::Mutex,
                        format!(
                            "tasks \"{}\" [{}, {}] and \"{}\" [{}, {}] overlap",
                            self.task_name(a),
                            num(sa),
                            num(ea),
                            self.task_name(b),
                            num(sb),
                            num(eb)
                        ),
                    );
                }
            }
        }
    }

    fn check_makespan(&mut self, makespan: f64, planned: &[Option<Planned>]) {
        if !makespan.is_finite() {
            self.push(
                Rule::Format,
                format!("makespan {} is not finite", num(makespan)),
            );
            return;
        }
        let last = (0..planned.len())
            .filter_map(|t| Some((planned[t].as_ref()?.times?.1, TaskId::from(t))))
            .max_by(|x, y| x.0.total_cmp(&y.0));
        match last {
            Some((end, t)) if !eq(makespan, end) => self.push(
                Rule::Makespan,
                format!(
                    "makespan is {}, but the last task \"{}\" ends at {}",
                    num(makespan),
                    self.task_name(t),
                    num(end)
                ),
            ),
            None if !eq(makespan, 0.0) => self.push(
                Rule::Makespan,
                format!("makespan is {}, but without tasks it is 0", num(makespan)),
            ),
            _ => {}
        }
    }
}

//! An allocation: the coalition of each task (the paper's M x N matrix A),
//! as one run of bitset words per task, all in one [`BitSet`] (cheap to
//! clone, hash and compare).

use std::collections::BTreeMap;

use crate::bitset::BitSet;
use crate::problem::{Problem, RobotId, TaskId};

/// Which robots are assigned to which task. Hash and equality over the bits
/// give exact duplicate detection.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Allocation {
    /// Words per task.
    stride: usize,
    bits: BitSet,
}

impl Allocation {
    /// No robot on any task.
    pub fn empty(tasks: usize, robots: usize) -> Allocation {
        let stride = robots.div_ceil(64).max(1);
        Allocation {
            stride,
            bits: BitSet::new(tasks * stride * 64),
        }
    }

    /// The empty allocation of a problem.
    pub fn for_problem(problem: &Problem) -> Allocation {
        Allocation::empty(problem.tasks().len(), problem.robots().len())
    }

    /// Bytes this allocation holds on the heap, for memory accounting.
    pub fn heap_bytes(&self) -> usize {
        self.bits.heap_bytes()
    }

    /// The number of tasks.
    pub fn tasks(&self) -> usize {
        self.bits.word_count() / self.stride
    }

    fn bit(&self, task: TaskId, robot: RobotId) -> usize {
        task.index() * self.stride * 64 + robot.index()
    }

    /// Adds a robot; false if it was already there.
    #[inline]
    pub fn assign(&mut self, task: TaskId, robot: RobotId) -> bool {
        self.bits.insert(self.bit(task, robot))
    }

    /// Takes a robot off a task (nothing if it was not there).
    #[inline]
    pub fn unassign(&mut self, task: TaskId, robot: RobotId) {
        self.bits.remove(self.bit(task, robot));
    }

    /// Whether `robot` is in `task`'s coalition.
    #[inline]
    pub fn has(&self, task: TaskId, robot: RobotId) -> bool {
        self.bits.contains(self.bit(task, robot))
    }

    /// The robots on a task, in increasing id order.
    ///
    /// ```
    /// use itags::problem::{Allocation, RobotId, TaskId};
    /// let mut a = Allocation::empty(2, 70);
    /// a.assign(TaskId(1), RobotId(69));
    /// a.assign(TaskId(1), RobotId(3));
    /// assert_eq!(a.coalition(TaskId(1)).collect::<Vec<_>>(), vec![RobotId(3), RobotId(69)]);
    /// assert_eq!(a.coalition(TaskId(0)).count(), 0);
    /// ```
    #[inline]
    pub fn coalition(&self, task: TaskId) -> impl Iterator<Item = RobotId> + '_ {
        let first = task.index() * self.stride;
        self.bits
            .iter_words(first..first + self.stride)
            .map(RobotId::from)
    }

    /// This allocation plus one robot on one task.
    pub fn with(&self, task: TaskId, robot: RobotId) -> Allocation {
        let mut child = self.clone();
        child.assign(task, robot);
        child
    }
}

/// Why an allocation file does not read as an allocation of its problem.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AllocationError {
    /// Not a JSON object from task names to lists of robot names.
    #[error("allocation file: {0}")]
    Json(String),
    /// Names that are not the problem's, or a robot given twice to a task:
    /// every one, in file order.
    #[error("{}", .0.join("\n"))]
    Names(Vec<String>),
}

/// Reads an allocation file: a JSON object from task name to robot names.
/// Tasks not named get no robot. Every unknown name is reported.
///
/// ```
/// use itags::problem::{read_allocation, AllocationError, Problem, TaskId};
/// let (p, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
/// let task = &p.tasks()[0].name;
/// let robot = &p.robots()[0].name;
/// let a = read_allocation(&p, &format!("{{\"{task}\": [\"{robot}\"]}}")).unwrap();
/// assert_eq!(a.coalition(TaskId(0)).count(), 1);
/// let e = read_allocation(&p, r#"{"no-such-task": ["nobody"]}"#).unwrap_err();
/// assert_eq!(e, AllocationError::Names(vec!["unknown task \"no-such-task\" in the allocation".into()]));
/// ```
pub fn read_allocation(problem: &Problem, text: &str) -> Result<Allocation, AllocationError> {
    let map: BTreeMap<String, Vec<String>> =
        serde_json::from_str(text).map_err(|e| AllocationError::Json(e.to_string()))?;
    let mut alloc = Allocation::for_problem(problem);
    let mut errors = Vec::new();
    for (task, robots) in &map {
        let Some(t) = problem.task_by_name(task) else {
            errors.push(format!("unknown task \"{task}\" in the allocation"));
            continue;
        };
        for robot in robots {
            match problem.robot_by_name(robot) {
                Some(r) => {
                    if !alloc.assign(t, r) {
                        errors.push(format!(
                            "robot \"{robot}\" is given twice to task \"{task}\""
                        ));
                    }
                }
                None => errors.push(format!(
                    "unknown robot \"{robot}\" in the allocation of task \"{task}\""
                )),
            }
        }
    }
    if errors.is_empty() {
        Ok(alloc)
    } else {
        Err(AllocationError::Names(errors))
    }
}

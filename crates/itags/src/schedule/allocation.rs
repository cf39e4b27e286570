//! An allocation: the coalition of each task, as one robot bitset per task.

use crate::bitset::BitSet;
use crate::problem::{Problem, RobotId, TaskId};

/// Which robots are assigned to which task (the paper's M x N matrix A).
/// Hash and equality over the bits give exact duplicate detection.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Allocation {
    coalitions: Vec<BitSet>,
}

impl Allocation {
    /// No robot on any task.
    pub fn empty(tasks: usize, robots: usize) -> Allocation {
        Allocation {
            coalitions: vec![BitSet::new(robots); tasks],
        }
    }

    /// The empty allocation of a problem.
    pub fn for_problem(problem: &Problem) -> Allocation {
        Allocation::empty(problem.tasks().len(), problem.robots().len())
    }

    pub fn tasks(&self) -> usize {
        self.coalitions.len()
    }

    pub fn assign(&mut self, task: TaskId, robot: RobotId) -> bool {
        self.coalitions[task.index()].insert(robot.index())
    }

    pub fn has(&self, task: TaskId, robot: RobotId) -> bool {
        self.coalitions[task.index()].contains(robot.index())
    }

    /// The robots on a task, in increasing id order.
    pub fn coalition(&self, task: TaskId) -> impl Iterator<Item = RobotId> + '_ {
        self.coalitions[task.index()].iter().map(RobotId::from)
    }

    /// This allocation plus one robot on one task.
    pub fn with(&self, task: TaskId, robot: RobotId) -> Allocation {
        let mut child = self.clone();
        child.assign(task, robot);
        child
    }
}

//! The open list's nodes, the arena of expanded nodes they point into, and
//! the seen set: the search's memory, a few words per node.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::schedule::Schedule;

/// A node waiting in the open list: a few words. Its allocation is its
/// parent's (a node already expanded) plus one robot on one task; it is
/// rebuilt, with its schedule, when the node is popped.
#[derive(Clone, Copy)]
pub(super) struct Node {
    pub(super) key: f64,
    /// What breaks ties of the key, least first (see `Search::push_child`).
    pub(super) tie: f64,
    pub(super) seq: u64,
    pub(super) origin: Origin,
    /// Keyed on an estimate of its makespan: not scheduled yet.
    pub(super) estimated: bool,
}

/// The parent of the root, which has none.
pub(super) const ROOT: u32 = u32::MAX;

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Node {}
impl Ord for Node {
    /// Lowest key first, then the lowest tie, then the earliest generated:
    /// deterministic.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .key
            .total_cmp(&self.key)
            .then_with(|| other.tie.total_cmp(&self.tie))
            .then_with(|| other.seq.cmp(&self.seq))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Bytes a node holds while it waits in the open list.
pub(super) const NODE_BYTES: u64 = std::mem::size_of::<Node>() as u64;

/// A node that was expanded: its allocation, and the (improved) schedule
/// its children were scheduled from (ITAGS). Few: one per expansion.
pub(super) struct Expanded {
    pub(super) alloc: Allocation,
    pub(super) schedule: Option<Schedule>,
    /// The allocation's Zobrist hash (see [`member_hash`]).
    pub(super) hash: u64,
}

impl Expanded {
    pub(super) fn bytes(&self) -> u64 {
        let schedule = self.schedule.as_ref().map_or(0, |s| {
            s.order.capacity() * std::mem::size_of::<TaskId>()
                + (s.start.capacity() + s.end.capacity()) * std::mem::size_of::<f64>()
        });
        (std::mem::size_of::<Expanded>() + self.alloc.heap_bytes() + schedule) as u64
    }
}

/// The Zobrist key of one (task, robot) membership: an allocation's hash is
/// the XOR of its members' keys, so a child's is its parent's XOR one key.
pub(super) fn member_hash(task: TaskId, robot: RobotId) -> u64 {
    // splitmix64 of the pair: fixed, so runs are reproducible.
    let mut z = (u64::from(task.0) << 32 | u64::from(robot.0)) ^ 0x9E37_79B9_7F4A_7C15;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Where an allocation came from: its parent's (an expanded node's)
/// allocation plus one member. The root's parent is [`ROOT`].
#[derive(Clone, Copy)]
pub(super) struct Origin {
    /// Index into `Search::expanded`, or [`ROOT`].
    pub(super) parent: u32,
    pub(super) task: u32,
    pub(super) robot: u32,
}

impl Origin {
    pub(super) const ROOT: Origin = Origin {
        parent: ROOT,
        task: 0,
        robot: 0,
    };

    pub(super) fn member(self) -> (TaskId, RobotId) {
        (TaskId(self.task), RobotId(self.robot))
    }

    /// The allocation this origin stands for.
    pub(super) fn allocation(self, expanded: &[Expanded], problem: &Problem) -> Allocation {
        let (task, robot) = self.member();
        match expanded.get(self.parent as usize) {
            Some(p) => p.alloc.with(task, robot),
            None => Allocation::for_problem(problem),
        }
    }
}

/// A hasher that passes a `u64` key through: the keys are Zobrist hashes,
/// already uniform.
#[derive(Default)]
pub(super) struct PassThrough(u64);

impl Hasher for PassThrough {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(b);
        }
    }
    fn write_u64(&mut self, n: u64) {
        self.0 = n;
    }
}

/// The allocations generated so far, for exact duplicate detection: by
/// Zobrist hash, each with its origin, from which the allocation is rebuilt
/// to compare whenever two hashes are equal. Two different allocations with
/// one hash are both kept (the second in `clashes`).
#[derive(Default)]
pub(super) struct Seen {
    pub(super) first: HashMap<u64, Origin, BuildHasherDefault<PassThrough>>,
    clashes: Vec<(u64, Origin)>,
}

/// Bytes an entry of the seen set holds: key, origin and the table's control
/// byte, over the table's 7/8 load factor.
pub(super) const SEEN_BYTES: u64 =
    ((std::mem::size_of::<(u64, Origin)>() + 1) as u64 * 8).div_ceil(7);

impl Seen {
    pub(super) fn len(&self) -> usize {
        self.first.len() + self.clashes.len()
    }

    /// Adds the allocation of hash `hash` from `origin`; false if an equal
    /// one was there. `same(o)` says whether the allocation of a stored
    /// origin `o` equals it (asked only when the hashes are equal).
    pub(super) fn insert(
        &mut self,
        hash: u64,
        origin: Origin,
        same: impl Fn(Origin) -> bool,
    ) -> bool {
        let Some(&stored) = self.first.get(&hash) else {
            self.first.insert(hash, origin);
            return true;
        };
        if same(stored) || self.clashes.iter().any(|&(h, o)| h == hash && same(o)) {
            return false;
        }
        self.clashes.push((hash, origin));
        true
    }
}

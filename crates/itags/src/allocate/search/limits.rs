//! The limits a search checks around each expansion: cancel, time, nodes
//! and memory.

use super::super::nodes::{NODE_BYTES, SEEN_BYTES};
use super::super::{Progress, time_limit_reached};
use super::Search;
use crate::bytes::{bytes_text, resident_bytes};
use crate::stop::CANCELLED;

/// What a child takes while its expansion is under way, besides its node
/// and its entry in the seen table: its candidate pair, trait mismatch,
/// floor, tie value and makespan.
const CHILD_BYTES: u64 = 48;

impl<F: FnMut(&Progress)> Search<'_, F> {
    /// The cancel flag, the time and node limits, checked as each node is
    /// popped.
    pub(super) fn limit_before_expanding(&self) -> Option<String> {
        if self.deadline.cancelled() {
            return Some(CANCELLED.to_string());
        }
        if let Some(limit) = self.options.time_limit {
            if self.clock.elapsed() >= limit {
                return Some(time_limit_reached(limit));
            }
        }
        if self
            .options
            .node_limit
            .is_some_and(|n| self.stats.expanded >= n)
        {
            let n = self.stats.expanded;
            return Some(format!("node limit of {n} expansions reached"));
        }
        self.room_for_an_expansion()
    }

    /// The memory limit, before an expansion: whether the process has room
    /// for the most children one can generate (every robot on every task),
    /// with their keys while they are scheduled, their places in the open
    /// list and the seen table, and those tables' growth. Checked before,
    /// not only after, since one expansion of a large team (1000 x 1000: a
    /// million children) can take more than the whole limit at once.
    fn room_for_an_expansion(&self) -> Option<String> {
        let limit = self.options.resident_limit?;
        let children = self.problem.robots().len() * self.problem.tasks().len();
        let ahead = (children as u64)
            .saturating_mul(NODE_BYTES + SEEN_BYTES + CHILD_BYTES)
            .saturating_add(self.growth_ahead(children));
        let held = self.resident.get().or_else(|| {
            let now = resident_bytes();
            self.resident.set(now);
            now
        });
        let r = held.filter(|&r| r.saturating_add(ahead) > limit)?;
        Some(format!(
            "memory limit of {} reached: the process holds {}, and the next expansion may take {} more ({} open nodes, {} allocations seen)",
            bytes_text(limit),
            bytes_text(r),
            bytes_text(ahead),
            self.open.len(),
            self.seen.len(),
        ))
    }

    /// The memory and open-list limits, checked after each expansion.
    pub(super) fn limit_after_expanding(&self) -> Option<String> {
        let (open, seen) = (self.open.len(), self.seen.len());
        if let Some(limit) = self.options.memory_limit.filter(|&n| self.memory > n) {
            return Some(format!(
                "memory limit of {} reached: the search holds {} ({open} open nodes, {seen} allocations seen)",
                bytes_text(limit),
                bytes_text(self.memory),
            ));
        }
        if let Some(limit) = self.options.resident_limit {
            // What the next expansion may add at once when the open list or
            // the seen table grows (both double), so the process does not
            // overshoot the limit in between two checks.
            let ahead = self.growth_ahead(self.last_generated);
            let held = resident_bytes();
            self.resident.set(held);
            if let Some(r) = held.filter(|&r| r.saturating_add(ahead) > limit) {
                let growth = if r > limit {
                    String::new()
                } else {
                    format!(
                        ", and growing its tables would take {} more",
                        bytes_text(ahead)
                    )
                };
                return Some(format!(
                    "memory limit of {} reached: the process holds {}{growth} ({open} open nodes, {seen} allocations seen)",
                    bytes_text(limit),
                    bytes_text(r),
                ));
            }
        }
        if self
            .options
            .open_limit
            .is_some_and(|n| self.open.len() as u64 > n)
        {
            let n = self.open.len();
            return Some(format!("open list limit of {n} nodes reached"));
        }
        None
    }

    /// Bytes the open list's and the seen table's next growth would
    /// allocate if `next` more nodes came (a growing table or heap briefly
    /// holds its old and new storage both).
    pub(super) fn growth_ahead(&self, next: usize) -> u64 {
        let mut extra = 0;
        if self.open.len() + next > self.open.capacity() {
            extra += 2 * self.open.capacity().max(next) as u64 * NODE_BYTES;
        }
        let table = &self.seen.first;
        if table.len() + next > table.capacity() {
            extra += 2 * table.capacity().max(next) as u64 * SEEN_BYTES;
        }
        extra
    }
}

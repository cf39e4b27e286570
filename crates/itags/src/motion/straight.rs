//! Straight lines: the path is the segment itself, or an error when the
//! segment is blocked. Right for open maps, and a cheap first try elsewhere.

use std::sync::Arc;

use super::freespace::FreeSpace;
use super::{MotionError, SpacePlanner, endpoints};
use crate::geometry::Point;

/// The straight planner ([`PlannerKind::Straight`](crate::problem::PlannerKind::Straight)):
/// the segment from start to goal when the disc may follow it, else
/// [`MotionError::Blocked`]. Never searches, so it is exact only where every
/// straight line is free (open maps).
pub struct Straight {
    space: Arc<FreeSpace>,
}

impl Straight {
    /// The straight planner for one free space; builds nothing.
    pub fn new(space: Arc<FreeSpace>) -> Straight {
        Straight { space }
    }
}

impl SpacePlanner for Straight {
    fn plan(&self, from: Point, to: Point) -> Result<Vec<Point>, MotionError> {
        endpoints(&self.space, from, to)?.ok_or(MotionError::Blocked)
    }
}

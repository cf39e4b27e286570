//! Exact Euclidean shortest paths: A* over the visibility graph of the free
//! space's convex corners.
//!
//! A shortest path among polygonal obstacles bends only at convex corners,
//! and only where it is tangent to the obstacle there; candidate edges are
//! the corner pairs tangent at both ends, collision-checked lazily and the
//! answers kept for every later query of the same free space.
//!
//! For a point robot (radius 0) the length is exact. For a disc, corners are
//! the mitre offsets of the grown obstacles (one node per quarter turn), so
//! the path is exact for the polygonal growth and at most about 0.43 r longer
//! per right-angle corner than the path around rounded corners.
//!
//! The candidate graph is built by [`SpacePlanner::prepare`] (which a run
//! calls under its deadline) or else on the first query.

use std::sync::{Arc, OnceLock};

use super::astar::lazy_astar;
use super::freespace::{Corner, FreeSpace};
use super::roadmap::LazyGraph;
use super::{MotionError, SpacePlanner, endpoints};
use crate::geometry::Point;

/// The visibility planner ([`PlannerKind::Visibility`](crate::problem::PlannerKind::Visibility)),
/// the default: shortest paths through the free space's convex corners (see
/// the module documentation for how exact they are); [`MotionError::Unreachable`]
/// when none exists.
pub struct Visibility {
    space: Arc<FreeSpace>,
    /// Corner pairs tangent at both ends.
    graph: OnceLock<LazyGraph>,
}

fn angle(from: Point, to: Point) -> f64 {
    (to.y - from.y).atan2(to.x - from.x)
}

impl Visibility {
    /// The visibility planner for one free space.
    pub fn new(space: Arc<FreeSpace>) -> Visibility {
        Visibility {
            space,
            graph: OnceLock::new(),
        }
    }

    /// The tangent candidate edges (no collision checks yet): O(n^2) angle
    /// tests over the n corners; None once `stop` says so (asked once per
    /// corner).
    fn build(&self, stop: &dyn Fn() -> bool) -> Option<LazyGraph> {
        let corners = self.space.corners();
        let mut pairs = Vec::new();
        for i in 0..corners.len() {
            if stop() {
                return None;
            }
            for j in i + 1..corners.len() {
                let (a, b) = (corners[i], corners[j]);
                let (theta, d) = (angle(a.at, b.at), a.at.distance(b.at));
                let tolerance = Corner::tolerance(d);
                if d > 0.0
                    && a.tangent_within(theta, tolerance)
                    && b.tangent_within(theta, tolerance)
                {
                    pairs.push((i, j, d));
                }
            }
        }
        Some(LazyGraph::new(corners.len(), pairs))
    }

    fn graph(&self) -> &LazyGraph {
        self.graph
            .get_or_init(|| self.build(&|| false).expect("never stopped"))
    }
}

impl SpacePlanner for Visibility {
    fn prepare(&self, stop: &dyn Fn() -> bool) -> bool {
        if self.graph.get().is_none() {
            match self.build(stop) {
                Some(graph) => drop(self.graph.set(graph)),
                None => return false,
            }
        }
        true
    }

    fn plan(&self, from: Point, to: Point) -> Result<Vec<Point>, MotionError> {
        if let Some(direct) = endpoints(&self.space, from, to)? {
            return Ok(direct);
        }
        let g = self.graph();
        let corners = self.space.corners();
        let n = corners.len();
        let (start, goal) = (n, n + 1);
        let point = |v: usize| match v {
            _ if v == start => from,
            _ if v == goal => to,
            _ => corners[v].at,
        };
        let result = lazy_astar(
            n + 2,
            start,
            goal,
            |u, parent, out| {
                if u == start {
                    for (j, c) in corners.iter().enumerate() {
                        if let Some(d) = c.tangent_to(from) {
                            out.push((j, d, false));
                        }
                    }
                } else if u < n {
                    let first = out.len();
                    g.neighbours(u, out);
                    if let Some(d) = corners[u].tangent_to(to) {
                        out.push((goal, d, false));
                    }
                    // A shortest path bends at a corner only around it: keep
                    // the edges that turn towards the blocked side.
                    if let Some(p) = parent {
                        let wraps = corners[u].wraps_from(point(p));
                        let mut kept = first;
                        for k in first..out.len() {
                            if wraps(point(out[k].0)) {
                                out[kept] = out[k];
                                kept += 1;
                            }
                        }
                        out.truncate(kept);
                    }
                }
            },
            |u, v| {
                if u < n && v < n {
                    g.valid(u, v, || {
                        self.space.segment_free_between_free(point(u), point(v))
                    })
                } else {
                    self.space.segment_free_between_free(point(u), point(v))
                }
            },
            |v| point(v).distance(to),
        );
        match result {
            Some((nodes, _)) => Ok(nodes.into_iter().map(point).collect()),
            None => Err(MotionError::Unreachable),
        }
    }
}

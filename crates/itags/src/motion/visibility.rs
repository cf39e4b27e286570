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

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, OnceLock};

use super::astar::lazy_astar;
use super::freespace::FreeSpace;
use super::{endpoints, MotionError, SpacePlanner};
use crate::geometry::Point;

const UNKNOWN: u8 = 0;
const VALID: u8 = 1;
const INVALID: u8 = 2;

/// The candidate edges of each corner: (other corner, length), sorted by
/// corner, and the collision answer for each once known.
struct Graph {
    edges: Vec<Vec<(u32, f64)>>,
    state: Vec<Vec<AtomicU8>>,
}

pub struct Visibility {
    space: Arc<FreeSpace>,
    graph: OnceLock<Graph>,
}

fn angle(from: Point, to: Point) -> f64 {
    (to.y - from.y).atan2(to.x - from.x)
}

impl Visibility {
    pub fn new(space: Arc<FreeSpace>) -> Visibility {
        Visibility {
            space,
            graph: OnceLock::new(),
        }
    }

    /// Builds the candidate graph now rather than on the first query.
    pub fn prepare(&self) {
        self.graph();
    }

    /// Builds the tangent candidate edges (no collision checks yet): O(n^2)
    /// angle tests over the n corners.
    fn graph(&self) -> &Graph {
        self.graph.get_or_init(|| {
            let corners = self.space.corners();
            let mut edges = vec![Vec::new(); corners.len()];
            for i in 0..corners.len() {
                for j in i + 1..corners.len() {
                    let (a, b) = (corners[i], corners[j]);
                    let theta = angle(a.at, b.at);
                    if a.at != b.at && a.tangent(theta) && b.tangent(theta) {
                        let len = a.at.distance(b.at);
                        edges[i].push((j as u32, len));
                        edges[j].push((i as u32, len));
                    }
                }
            }
            let state = edges
                .iter()
                .map(|e| e.iter().map(|_| AtomicU8::new(UNKNOWN)).collect())
                .collect();
            Graph { edges, state }
        })
    }

    /// Whether the corners i and j see each other, checked once per space.
    fn corner_edge_valid(&self, g: &Graph, i: usize, j: usize) -> bool {
        let (lo, hi) = (i.min(j), i.max(j));
        let k = g.edges[lo]
            .binary_search_by_key(&(hi as u32), |e| e.0)
            .expect("only candidate edges are checked");
        match g.state[lo][k].load(Ordering::Relaxed) {
            VALID => true,
            INVALID => false,
            _ => {
                let corners = self.space.corners();
                let ok = self
                    .space
                    .segment_free_between_free(corners[lo].at, corners[hi].at);
                let answer = if ok { VALID } else { INVALID };
                g.state[lo][k].store(answer, Ordering::Relaxed);
                // Also in the other end's list, where its neighbours are read.
                let back = g.edges[hi]
                    .binary_search_by_key(&(lo as u32), |e| e.0)
                    .expect("candidate edges are symmetric");
                g.state[hi][back].store(answer, Ordering::Relaxed);
                ok
            }
        }
    }
}

impl SpacePlanner for Visibility {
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
            |u, out| {
                if u == start {
                    for (j, c) in corners.iter().enumerate() {
                        if c.tangent(angle(c.at, from)) {
                            out.push((j, from.distance(c.at), false));
                        }
                    }
                } else if u < n {
                    // Edges known to be blocked are not offered again.
                    let known = &g.state[u];
                    out.extend(g.edges[u].iter().zip(known).filter_map(|(&(j, w), s)| {
                        match s.load(Ordering::Relaxed) {
                            INVALID => None,
                            known => Some((j as usize, w, known == VALID)),
                        }
                    }));
                    if corners[u].tangent(angle(corners[u].at, to)) {
                        out.push((goal, corners[u].at.distance(to), false));
                    }
                }
            },
            |u, v| {
                if u < n && v < n {
                    self.corner_edge_valid(g, u, v)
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

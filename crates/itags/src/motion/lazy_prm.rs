//! Lazy PRM (Bohlin and Kavraki 2000), the planner the ITAGS paper used.
//!
//! A roadmap of seeded random samples of the free space, each joined to its
//! nearest neighbours, is built without any collision check. A query joins
//! start and goal to their nearest roadmap nodes and searches for a shortest
//! path, checking only the edges the search is about to use (a lazy A*, the
//! one the visibility planner uses too); an invalid edge is dropped and the
//! search goes on.
//! Answers are kept, so later queries of the same free space reuse them.
//! When start and goal are not connected, the roadmap grows (each level
//! doubles the samples) up to a bound. The path is then shortcut.
//!
//! Determinism: level k of the roadmap is always the first n_k samples of one
//! seeded stream joined the same way, and a query always starts at level 0,
//! so its answer never depends on which queries ran before or on which
//! thread.

use std::sync::{Arc, Mutex, OnceLock};

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use rstar::RTree;
use rstar::primitives::GeomWithData;

use super::astar::lazy_astar;
use super::freespace::FreeSpace;
use super::roadmap::LazyGraph;
use super::{MotionError, SpacePlanner, endpoints};
use crate::geometry::{Point, Rect};

/// Sizes of the roadmap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LazyPrmOptions {
    /// Samples in the first level; each further level doubles them.
    pub initial_nodes: usize,
    /// No level has more samples than this.
    pub max_nodes: usize,
    /// Each sample is joined to this many nearest samples (and start and goal
    /// to twice as many).
    pub neighbours: usize,
    /// Give up on a query after this long, between roadmap levels (off by
    /// default: a deadline makes answers depend on the machine's speed).
    pub deadline: Option<std::time::Duration>,
}

impl Default for LazyPrmOptions {
    fn default() -> Self {
        LazyPrmOptions {
            initial_nodes: 500,
            max_nodes: 16_000,
            neighbours: 10,
            deadline: None,
        }
    }
}

type Indexed = GeomWithData<[f64; 2], u32>;

struct Level {
    points: Vec<Point>,
    tree: RTree<Indexed>,
    /// Each sample joined to its nearest samples.
    graph: LazyGraph,
}

impl Level {
    fn new(points: Vec<Point>, k: usize) -> Level {
        let tree = RTree::bulk_load(
            points
                .iter()
                .enumerate()
                .map(|(i, p)| Indexed::new([p.x, p.y], i as u32))
                .collect(),
        );
        let mut pairs = Vec::new();
        for (i, p) in points.iter().enumerate() {
            for n in tree.nearest_neighbor_iter(&[p.x, p.y]).skip(1).take(k) {
                let j = n.data as usize;
                pairs.push((i, j, p.distance(points[j])));
            }
        }
        let graph = LazyGraph::new(points.len(), pairs);
        Level {
            points,
            tree,
            graph,
        }
    }

    fn nearest(&self, p: Point, k: usize) -> Vec<usize> {
        self.tree
            .nearest_neighbor_iter(&[p.x, p.y])
            .take(k)
            .map(|n| n.data as usize)
            .collect()
    }
}

/// The seeded stream of free samples, drawn as far as any level needs.
struct Samples {
    rng: Pcg64Mcg,
    points: Vec<Point>,
    exhausted: bool,
}

/// The Lazy PRM planner ([`PlannerKind::LazyPrm`](crate::problem::PlannerKind::LazyPrm))
/// for one free space: its seeded sample stream and the roadmap levels
/// built from it so far. Answers [`MotionError::NotFound`] when even the
/// largest level joins no path, [`MotionError::Timeout`] past the deadline.
pub struct LazyPrm {
    space: Arc<FreeSpace>,
    options: LazyPrmOptions,
    area: Rect,
    samples: Mutex<Samples>,
    levels: Vec<OnceLock<Level>>,
}

impl LazyPrm {
    /// A planner for `space`; `sample_area` bounds the sampling when the
    /// space itself is unbounded.
    pub fn new(
        space: Arc<FreeSpace>,
        options: LazyPrmOptions,
        seed: u64,
        sample_area: Rect,
    ) -> LazyPrm {
        let mut sizes = 0;
        let mut n = options.initial_nodes.max(2);
        while n < options.max_nodes {
            sizes += 1;
            n *= 2;
        }
        LazyPrm {
            area: space.bounds().unwrap_or(sample_area),
            space,
            options,
            samples: Mutex::new(Samples {
                rng: Pcg64Mcg::seed_from_u64(seed),
                points: Vec::new(),
                exhausted: false,
            }),
            levels: (0..=sizes).map(|_| OnceLock::new()).collect(),
        }
    }

    fn level_size(&self, level: usize) -> usize {
        (self.options.initial_nodes.max(2) << level).min(self.options.max_nodes)
    }

    /// The first `n` samples (fewer if the free space is too small to find
    /// them by rejection).
    fn samples(&self, n: usize) -> Vec<Point> {
        let mut s = self.samples.lock().expect("sampling never panics");
        let mut misses = 0usize;
        while s.points.len() < n && !s.exhausted {
            let p = Point::new(
                s.rng.gen_range(self.area.min.x..=self.area.max.x),
                s.rng.gen_range(self.area.min.y..=self.area.max.y),
            );
            if self.space.point_free(p) {
                s.points.push(p);
                misses = 0;
            } else {
                misses += 1;
                // A free space this thin is not worth sampling further.
                s.exhausted = misses > 10_000;
            }
        }
        s.points[..n.min(s.points.len())].to_vec()
    }

    fn level(&self, level: usize) -> &Level {
        self.levels[level].get_or_init(|| {
            Level::new(
                self.samples(self.level_size(level)),
                self.options.neighbours,
            )
        })
    }

    /// Builds the first roadmap level now rather than on the first query.
    pub fn prepare(&self) {
        self.level(0);
    }

    /// Roadmap nodes at levels built so far (for statistics).
    pub fn nodes(&self) -> usize {
        self.levels
            .iter()
            .filter_map(|l| l.get())
            .map(|l| l.points.len())
            .max()
            .unwrap_or(0)
    }

    fn search(&self, level: &Level, from: Point, to: Point) -> Option<Vec<Point>> {
        let n = level.points.len();
        let k = 2 * self.options.neighbours;
        // Ends joined by at least one valid edge, else skip the search.
        let join = |p: Point| -> Vec<usize> {
            let mut near = level.nearest(p, k);
            near.retain(|&i| self.space.segment_free_between_free(p, level.points[i]));
            near.sort_unstable();
            near
        };
        let (from_near, to_near) = (join(from), join(to));
        if from_near.is_empty() || to_near.is_empty() {
            return None;
        }
        let (start, goal) = (n, n + 1);
        let point = |v: usize| match v {
            _ if v == start => from,
            _ if v == goal => to,
            _ => level.points[v],
        };
        let (nodes, _) = lazy_astar(
            n + 2,
            start,
            goal,
            |u, _, out| {
                if u == start {
                    // Start and goal edges were checked when joining.
                    out.extend(
                        from_near
                            .iter()
                            .map(|&j| (j, from.distance(level.points[j]), true)),
                    );
                } else if u < n {
                    level.graph.neighbours(u, out);
                    if to_near.binary_search(&u).is_ok() {
                        out.push((goal, level.points[u].distance(to), true));
                    }
                }
            },
            |u, v| {
                let (a, b) = (level.points[u], level.points[v]);
                level
                    .graph
                    .valid(u, v, || self.space.segment_free_between_free(a, b))
            },
            |v| point(v).distance(to),
        )?;
        Some(self.shortcut(nodes.into_iter().map(point).collect()))
    }

    /// Greedy shortcutting: from each kept point, jump to the farthest later
    /// point in straight sight.
    fn shortcut(&self, path: Vec<Point>) -> Vec<Point> {
        let mut out = vec![path[0]];
        let mut i = 0;
        while i + 1 < path.len() {
            let mut j = path.len() - 1;
            while j > i + 1 && !self.space.segment_free_between_free(path[i], path[j]) {
                j -= 1;
            }
            out.push(path[j]);
            i = j;
        }
        out
    }
}

impl SpacePlanner for LazyPrm {
    fn plan(&self, from: Point, to: Point) -> Result<Vec<Point>, MotionError> {
        if let Some(direct) = endpoints(&self.space, from, to)? {
            return Ok(direct);
        }
        let clock = std::time::Instant::now();
        let mut tried = 0;
        for l in 0..self.levels.len() {
            if let Some(limit) = self.options.deadline.filter(|&d| clock.elapsed() >= d) {
                return Err(MotionError::Timeout {
                    seconds: limit.as_secs_f64(),
                    nodes: tried,
                });
            }
            let level = self.level(l);
            if level.points.len() == tried {
                break; // sampling is exhausted: this level is the last one again
            }
            tried = level.points.len();
            if let Some(path) = self.search(level, from, to) {
                return Ok(path);
            }
        }
        Err(MotionError::NotFound { nodes: tried })
    }
}

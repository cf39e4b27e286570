//! A* whose edges are checked only when the search is about to use them.
//!
//! This is the search of Lazy PRM (Bohlin and Kavraki 2000) and of the lazy
//! visibility graph: edge weights are known cheaply (lengths), validity is
//! expensive (collision checks). An entry reached through an edge is checked
//! when it comes off the queue; an invalid edge is dropped and the node may
//! still be reached another way. The result is the shortest path over valid
//! edges, whatever order the checks happened in.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

const NONE: usize = usize::MAX;

#[derive(Clone, Copy, PartialEq)]
struct Entry {
    f: f64,
    g: f64,
    node: usize,
    parent: usize,
    /// The edge from `parent` is already known to be valid.
    checked: bool,
}

impl Eq for Entry {}

impl Ord for Entry {
    /// Smallest f first, then smallest node, so ties break the same way
    /// every run.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
            .then_with(|| other.parent.cmp(&self.parent))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Shortest path from `start` to `goal` over nodes `0..n`.
///
/// `neighbours(u, parent, out)` appends `(v, weight, known_valid)` for the
/// candidate edges of `u` reached from `parent` (a planner may use the parent
/// to skip edges no shortest path takes; any it keeps are fine)
/// (`known_valid` when the edge was checked before: such edges are relaxed
/// as in Dijkstra's algorithm, which keeps the queue small);
/// `valid(u, v)` says whether an edge may be used (called lazily, at most
/// once per edge and search); `heuristic(v)` must never overestimate the
/// remaining cost. Returns the nodes of the path and its cost. Of paths of
/// equal cost the one found is the same whichever edges are known valid
/// (only entries strictly worse than a known one are dropped), so that a
/// query's path does not depend on the queries before it.
pub fn lazy_astar(
    n: usize,
    start: usize,
    goal: usize,
    mut neighbours: impl FnMut(usize, Option<usize>, &mut Vec<(usize, f64, bool)>),
    mut valid: impl FnMut(usize, usize) -> bool,
    heuristic: impl Fn(usize) -> f64,
) -> Option<(Vec<usize>, f64)> {
    let mut parent = vec![NONE; n];
    let mut closed = vec![false; n];
    // The cost of the best path to each node known to be valid.
    let mut best = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    let mut buf = Vec::new();
    heap.push(Entry {
        f: heuristic(start),
        g: 0.0,
        node: start,
        parent: NONE,
        checked: true,
    });
    while let Some(e) = heap.pop() {
        if closed[e.node] || (!e.checked && !valid(e.parent, e.node)) {
            continue;
        }
        closed[e.node] = true;
        parent[e.node] = e.parent;
        if e.node == goal {
            let mut path = vec![goal];
            while parent[*path.last().unwrap()] != NONE {
                path.push(parent[*path.last().unwrap()]);
            }
            path.reverse();
            return Some((path, e.g));
        }
        buf.clear();
        neighbours(e.node, (e.parent != NONE).then_some(e.parent), &mut buf);
        for &(v, w, checked) in &buf {
            let g = e.g + w;
            if closed[v] || g > best[v] {
                continue;
            }
            if checked {
                best[v] = g;
            }
            heap.push(Entry {
                f: g + heuristic(v),
                g,
                node: v,
                parent: e.node,
                checked,
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_blocked_edge_is_dropped_and_the_next_shortest_path_found() {
        // A square 0-1-2-3 with the diagonal 0-2; the diagonal is blocked.
        let edges = [
            (0, 1, 1.0),
            (1, 2, 1.0),
            (0, 3, 1.0),
            (3, 2, 1.0),
            (0, 2, 1.4),
        ];
        let (path, cost) = lazy_astar(
            4,
            0,
            2,
            |u, _parent, out: &mut Vec<(usize, f64, bool)>| {
                for &(a, b, w) in &edges {
                    if a == u {
                        out.push((b, w, false))
                    } else if b == u {
                        out.push((a, w, false))
                    }
                }
            },
            |u, v| (u.min(v), u.max(v)) != (0, 2),
            |_| 0.0,
        )
        .unwrap();
        assert_eq!((path, cost), (vec![0, 1, 2], 2.0));
    }

    #[test]
    fn ties_break_the_same_way_whichever_edges_are_known_valid() {
        // Two paths of cost 2 from 0 to 3: by 2 (reached first) and by 1.
        // Knowing edge 2-3 valid before the search must not make it win:
        // the planners memoise edge checks across queries, so a path must
        // not depend on which queries came before.
        let edges = [(0, 1, 1.0), (1, 3, 1.0), (0, 2, 0.5), (2, 3, 1.5)];
        let search = |known: bool| {
            lazy_astar(
                4,
                0,
                3,
                |u, _parent, out: &mut Vec<(usize, f64, bool)>| {
                    for &(a, b, w) in &edges {
                        let checked = known && (a, b) == (2, 3);
                        if a == u {
                            out.push((b, w, checked))
                        } else if b == u {
                            out.push((a, w, checked))
                        }
                    }
                },
                |_, _| true,
                |_| 0.0,
            )
        };
        assert_eq!(search(false), Some((vec![0, 1, 3], 2.0)));
        assert_eq!(search(true), search(false));
    }
}

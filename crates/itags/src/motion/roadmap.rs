//! A graph whose edges are collision-checked at most once, when a search
//! first wants them: the shared core of the visibility graph and Lazy PRM.

use std::sync::atomic::{AtomicU8, Ordering};

const UNKNOWN: u8 = 0;
const VALID: u8 = 1;
const INVALID: u8 = 2;

/// Undirected candidate edges with weights, and for each the answer of its
/// check once known. Safe to share between threads; the answer of a check
/// never depends on when it was made, so neither do searches.
pub struct LazyGraph {
    /// Per node: (other node, weight), sorted by node.
    edges: Vec<Vec<(u32, f64)>>,
    state: Vec<Vec<AtomicU8>>,
}

impl LazyGraph {
    /// A graph over `n` nodes from undirected `(a, b, weight)` edges;
    /// repeated pairs are kept once.
    pub fn new(n: usize, pairs: impl IntoIterator<Item = (usize, usize, f64)>) -> LazyGraph {
        let mut edges: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        for (a, b, w) in pairs {
            if a != b {
                edges[a].push((b as u32, w));
                edges[b].push((a as u32, w));
            }
        }
        for e in &mut edges {
            e.sort_by_key(|x| x.0);
            e.dedup_by_key(|x| x.0);
        }
        let state = edges
            .iter()
            .map(|e| e.iter().map(|_| AtomicU8::new(UNKNOWN)).collect())
            .collect();
        LazyGraph { edges, state }
    }

    /// Appends the edges of `u` not known to be blocked, as the
    /// `(node, weight, known_valid)` triples of [`super::astar::lazy_astar`].
    pub fn neighbours(&self, u: usize, out: &mut Vec<(usize, f64, bool)>) {
        out.extend(
            self.edges[u]
                .iter()
                .zip(&self.state[u])
                .filter_map(|(&(j, w), s)| match s.load(Ordering::Relaxed) {
                    INVALID => None,
                    known => Some((j as usize, w, known == VALID)),
                }),
        );
    }

    fn slot(&self, a: usize, b: usize) -> &AtomicU8 {
        let k = self.edges[a]
            .binary_search_by_key(&(b as u32), |e| e.0)
            .expect("only candidate edges are checked");
        &self.state[a][k]
    }

    /// Whether edge (a, b) is valid, running `check` the first time only.
    pub fn valid(&self, a: usize, b: usize, check: impl FnOnce() -> bool) -> bool {
        match self.slot(a, b).load(Ordering::Relaxed) {
            VALID => true,
            INVALID => false,
            _ => {
                let answer = if check() { VALID } else { INVALID };
                self.slot(a, b).store(answer, Ordering::Relaxed);
                self.slot(b, a).store(answer, Ordering::Relaxed);
                answer == VALID
            }
        }
    }
}

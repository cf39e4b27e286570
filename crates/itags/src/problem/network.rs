//! The task network: precedence as a DAG, with its transitive closure.

use crate::bitset::BitSet;

/// Precedence among `n` tasks, known to be acyclic.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskNetwork {
    preds: Vec<Vec<usize>>,
    succs: Vec<Vec<usize>>,
    topo: Vec<usize>,
    /// `before[b]` holds every task that must end before `b` starts,
    /// directly or through a chain.
    before: Vec<BitSet>,
}

impl TaskNetwork {
    /// Builds the network, or returns the cycles (each as a task sequence
    /// whose last task precedes the first), one per strongly connected
    /// component that has one.
    ///
    /// Edges are `(a, b)`: a ends before b starts. Self-loops count as cycles.
    ///
    /// ```
    /// use itags::problem::TaskNetwork;
    /// let net = TaskNetwork::new(3, &[(0, 1), (1, 2)]).unwrap();
    /// assert!(net.precedes(0, 2));
    /// assert_eq!(TaskNetwork::new(2, &[(0, 1), (1, 0)]).unwrap_err(), vec![vec![0, 1]]);
    /// ```
    pub fn new(n: usize, edges: &[(usize, usize)]) -> Result<TaskNetwork, Vec<Vec<usize>>> {
        let mut preds = vec![Vec::new(); n];
        let mut succs = vec![Vec::new(); n];
        for &(a, b) in edges {
            if !succs[a].contains(&b) {
                succs[a].push(b);
                preds[b].push(a);
            }
        }
        for v in preds.iter_mut().chain(succs.iter_mut()) {
            v.sort_unstable();
        }
        let topo = match topological_order(&preds, &succs) {
            Some(t) => t,
            None => return Err(cycles(&succs)),
        };
        let mut before = vec![BitSet::new(n); n];
        for &b in &topo {
            let mut set = BitSet::new(n);
            for &a in &preds[b] {
                set.insert(a);
                set.union_with(&before[a]);
            }
            before[b] = set;
        }
        Ok(TaskNetwork {
            preds,
            succs,
            topo,
            before,
        })
    }

    /// The number of tasks `n` (with or without precedence); tasks are
    /// numbered `0..n`.
    pub fn len(&self) -> usize {
        self.preds.len()
    }

    /// Whether the network has no tasks at all (not merely no precedence).
    pub fn is_empty(&self) -> bool {
        self.preds.is_empty()
    }

    /// Direct predecessors of `t`, sorted.
    pub fn predecessors(&self, t: usize) -> &[usize] {
        &self.preds[t]
    }

    /// Direct successors of `t`, sorted.
    pub fn successors(&self, t: usize) -> &[usize] {
        &self.succs[t]
    }

    /// Tasks in an order where every predecessor comes first (ties by index).
    pub fn topological_order(&self) -> &[usize] {
        &self.topo
    }

    /// Whether `a` must end before `b` starts, directly or through a chain.
    pub fn precedes(&self, a: usize, b: usize) -> bool {
        self.before[b].contains(a)
    }

    /// Whether the two tasks are ordered by precedence, either way.
    pub fn ordered(&self, a: usize, b: usize) -> bool {
        self.precedes(a, b) || self.precedes(b, a)
    }

    /// Every task that must end before `b` starts.
    pub fn ancestors(&self, b: usize) -> &BitSet {
        &self.before[b]
    }

    /// The distinct precedence edges, sorted.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.succs
            .iter()
            .enumerate()
            .flat_map(|(a, s)| s.iter().map(move |&b| (a, b)))
    }
}

/// Kahn's algorithm with the smallest ready index first; `None` on a cycle.
fn topological_order(preds: &[Vec<usize>], succs: &[Vec<usize>]) -> Option<Vec<usize>> {
    let n = preds.len();
    let mut indegree: Vec<usize> = preds.iter().map(Vec::len).collect();
    let mut ready: std::collections::BTreeSet<usize> =
        (0..n).filter(|&t| indegree[t] == 0).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(t) = ready.pop_first() {
        order.push(t);
        for &s in &succs[t] {
            indegree[s] -= 1;
            if indegree[s] == 0 {
                ready.insert(s);
            }
        }
    }
    (order.len() == n).then_some(order)
}

/// One cycle per strongly connected component that contains one, each
/// starting at its smallest task.
fn cycles(succs: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let comp = strongly_connected_components(succs);
    let mut out = Vec::new();
    let mut seen = vec![false; comp.len()];
    for start in 0..succs.len() {
        let c = comp[start];
        if seen[c] {
            continue;
        }
        seen[c] = true;
        if let Some(cycle) = shortest_cycle_through(start, succs, |t| comp[t] == c) {
            out.push(cycle);
        }
    }
    out
}

/// Breadth-first search from `start` back to itself, staying where `inside`.
fn shortest_cycle_through(
    start: usize,
    succs: &[Vec<usize>],
    inside: impl Fn(usize) -> bool,
) -> Option<Vec<usize>> {
    let mut parent = vec![usize::MAX; succs.len()];
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(t) = queue.pop_front() {
        for &s in &succs[t] {
            if s == start {
                let mut cycle = vec![t];
                while *cycle.last().unwrap() != start {
                    cycle.push(parent[*cycle.last().unwrap()]);
                }
                cycle.reverse();
                return Some(cycle);
            }
            if inside(s) && parent[s] == usize::MAX {
                parent[s] = t;
                queue.push_back(s);
            }
        }
    }
    None
}

/// Component index of every vertex (Tarjan's algorithm, iterative).
fn strongly_connected_components(succs: &[Vec<usize>]) -> Vec<usize> {
    let n = succs.len();
    const UNSEEN: usize = usize::MAX;
    let (mut index, mut low) = (vec![UNSEEN; n], vec![0; n]);
    let mut on_stack = vec![false; n];
    let (mut stack, mut comp) = (Vec::new(), vec![UNSEEN; n]);
    let (mut next_index, mut next_comp) = (0, 0);
    for root in 0..n {
        if index[root] != UNSEEN {
            continue;
        }
        let mut call: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = next_index;
        low[root] = next_index;
        next_index += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut i)) = call.last_mut() {
            if let Some(&w) = succs[v].get(*i) {
                *i += 1;
                if index[w] == UNSEEN {
                    index[w] = next_index;
                    low[w] = next_index;
                    next_index += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                call.pop();
                if let Some(&(parent, _)) = call.last() {
                    low[parent] = low[parent].min(low[v]);
                }
                if low[v] == index[v] {
                    while let Some(w) = stack.pop() {
                        on_stack[w] = false;
                        comp[w] = next_comp;
                        if w == v {
                            break;
                        }
                    }
                    next_comp += 1;
                }
            }
        }
    }
    comp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closure_and_order() {
        // 0 -> 1 -> 3, 0 -> 2, 4 alone.
        let net = TaskNetwork::new(5, &[(0, 1), (1, 3), (0, 2), (0, 1)]).unwrap();
        assert_eq!(net.topological_order(), &[0, 1, 2, 3, 4]);
        assert!(net.precedes(0, 3) && !net.precedes(3, 0));
        assert!(!net.ordered(2, 3) && !net.ordered(4, 0));
        assert_eq!(net.ancestors(3).iter().collect::<Vec<_>>(), vec![0, 1]);
        assert_eq!(net.edges().count(), 3);
    }

    #[test]
    fn every_cycle_is_reported_once() {
        // Two separate cycles: 0 -> 1 -> 2 -> 0 and 3 -> 4 -> 3, plus 5 -> 5.
        let edges = [(0, 1), (1, 2), (2, 0), (3, 4), (4, 3), (5, 5), (2, 3)];
        let cycles = TaskNetwork::new(6, &edges).unwrap_err();
        assert_eq!(cycles, vec![vec![0, 1, 2], vec![3, 4], vec![5]]);
    }
}

//! Order among tasks: `precedence` and `mutex` pairs resolved to task
//! indices, the precedence network and its cycles, and mutex pairs that
//! precedence already implies.

use super::names::Names;
use super::{Checker, root};
use crate::problem::TaskNetwork;
use crate::problem::diagnostic::Diagnostic;

/// A `precedence` or `mutex` pair; a side is `None` when its name did not
/// resolve (both are `None` for a task paired with itself).
pub(super) type Pair = (Option<usize>, Option<usize>);

/// The resolved `precedence` and `mutex` pairs, and the precedence network
/// when every pair resolved and it is acyclic.
pub(super) struct Order {
    pub(super) precedence: Vec<Pair>,
    pub(super) mutex: Vec<Pair>,
    pub(super) network: Option<TaskNetwork>,
}

/// Checks `precedence` and `mutex` and builds the precedence network.
pub(super) fn order(c: &mut Checker, tasks: &Names) -> Order {
    let precedence = task_pairs(c, tasks, "precedence");
    let mutex = task_pairs(c, tasks, "mutex");
    let n = c.file.tasks.len();
    let network = precedence_network(c, &precedence, n);
    if let Some(net) = &network {
        implied_mutex(c, net, &mutex);
    }
    Order {
        precedence,
        mutex,
        network,
    }
}

/// Resolves the task names of `precedence` or `mutex` pairs.
fn task_pairs(c: &mut Checker, tasks: &Names, key: &'static str) -> Vec<Pair> {
    let list = if key == "precedence" {
        &c.file.precedence
    } else {
        &c.file.mutex
    };
    let mut out: Vec<Pair> = Vec::new();
    // Resolved pairs so far (a mutex pair both ways round), for duplicates
    // in constant time: all-pairs precedence on 400 tasks is 80,000 pairs.
    let mut seen = std::collections::HashSet::new();
    for (k, (a, b)) in list.iter().enumerate() {
        let path = root().key(key).index(k);
        let item = format!("{key} [\"{a}\", \"{b}\"]");
        let ia = tasks.resolve(a, &path.index(0), &item, &mut c.diags);
        let ib = tasks.resolve(b, &path.index(1), &item, &mut c.diags);
        if a == b && ia.is_some() {
            let message = if key == "precedence" {
                format!("task \"{a}\" cannot precede itself")
            } else {
                format!("task \"{a}\" cannot be mutually exclusive with itself")
            };
            c.error(
                Diagnostic::error(path, message)
                    .item(item)
                    .help("remove this pair"),
            );
            out.push((None, None));
            continue;
        }
        let duplicate = match (ia, ib) {
            (Some(x), Some(y)) => {
                let known = seen.contains(&(x, y)) || (key == "mutex" && seen.contains(&(y, x)));
                seen.insert((x, y));
                known
            }
            _ => false,
        };
        if duplicate {
            c.diags.push(
                Diagnostic::warning(
                    path,
                    format!("{key} pair [\"{a}\", \"{b}\"] is given more than once"),
                )
                .help("remove the repeated pair"),
            );
        }
        out.push((ia, ib));
    }
    out
}

/// The precedence network when every pair resolved; cycles are reported.
fn precedence_network(c: &mut Checker, pairs: &[Pair], n: usize) -> Option<TaskNetwork> {
    let edges: Vec<(usize, usize)> = pairs
        .iter()
        .filter_map(|&(a, b)| Some((a?, b?)))
        .filter(|(a, b)| a != b)
        .collect();
    let complete = edges.len() == pairs.len();
    match TaskNetwork::new(n, &edges) {
        Ok(net) => complete.then_some(net),
        Err(cycles) => {
            for cycle in cycles {
                let names: Vec<&str> = cycle
                    .iter()
                    .map(|&t| c.file.tasks[t].name.as_str())
                    .collect();
                // Point at the pair that closes the cycle.
                let (last, first) = (cycle[cycle.len() - 1], cycle[0]);
                let k = pairs
                    .iter()
                    .position(|&p| p == (Some(last), Some(first)))
                    .unwrap_or(0);
                c.error(
                    Diagnostic::error(
                        root().key("precedence").index(k),
                        format!("precedence cycle: {} -> {}", names.join(" -> "), names[0]),
                    )
                    .help("precedence must be acyclic; remove or reverse one pair of this cycle"),
                );
            }
            None
        }
    }
}

/// Warns about mutex pairs that precedence already orders.
fn implied_mutex(c: &mut Checker, net: &TaskNetwork, mutex: &[Pair]) {
    let file = c.file;
    for (k, &(a, b)) in mutex.iter().enumerate() {
        if let (Some(a), Some(b)) = (a, b) {
            if a != b && net.ordered(a, b) {
                let (first, second) = if net.precedes(a, b) { (a, b) } else { (b, a) };
                c.diags.push(
                    Diagnostic::warning(
                        root().key("mutex").index(k),
                        format!(
                            "mutex [\"{}\", \"{}\"] is implied: precedence already orders \"{}\" before \"{}\"",
                            file.tasks[a].name, file.tasks[b].name, file.tasks[first].name, file.tasks[second].name
                        ),
                    )
                    .help("remove this mutex pair"),
                );
            }
        }
    }
}

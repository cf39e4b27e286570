//! Splitting an experiment's runs into shards of about equal cost, so that
//! N machines (a Slurm job array) together do exactly the whole run.

/// The shard (from 0 to `n - 1`) of each run, given each run's cost: runs
/// are taken from the costliest down (ties in run order), each to the shard
/// whose cost is least so far (ties: the lowest shard). The same costs and
/// `n` always give the same shards; every run is in exactly one.
///
/// ```
/// use itags::experiment::shards;
/// // Costs 5, 4, 3, 3 over two shards: 5 + 3 and 4 + 3.
/// assert_eq!(shards(&[5.0, 4.0, 3.0, 3.0], 2), [0, 1, 1, 0]);
/// ```
pub fn shards(costs: &[f64], n: usize) -> Vec<usize> {
    let n = n.max(1);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut load = vec![0.0f64; n];
    let mut shard = vec![0; costs.len()];
    for run in order {
        let least = (0..n)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .expect("at least one shard");
        shard[run] = least;
        load[least] += costs[run];
    }
    shard
}

/// `K/N` (1 <= K <= N): shard K of N, as `(K - 1, N)`.
///
/// ```
/// assert_eq!(itags::experiment::parse_shard("2/3"), Ok((1, 3)));
/// assert!(itags::experiment::parse_shard("4/3").is_err());
/// ```
pub fn parse_shard(text: &str) -> Result<(usize, usize), ShardError> {
    let parsed = text.split_once('/').and_then(|(k, n)| {
        Some((
            k.trim().parse::<usize>().ok()?,
            n.trim().parse::<usize>().ok()?,
        ))
    });
    match parsed {
        Some((k, n)) if 1 <= k && k <= n => Ok((k - 1, n)),
        _ => Err(ShardError(text.to_string())),
    }
}

/// A shard that is not `K/N` with 1 <= K <= N (the text given).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0:?} is not K/N with 1 <= K <= N (shard K of N, e.g. 2/8)")]
pub struct ShardError(pub String);

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn shards_cover_every_run_once_and_balance_the_cost() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        for n in 1..7 {
            let costs: Vec<f64> = (0..50).map(|_| rng.gen_range(1..400) as f64).collect();
            let s = shards(&costs, n);
            assert_eq!(s.len(), costs.len());
            assert!(s.iter().all(|&k| k < n));
            let mut load = vec![0.0; n];
            for (run, &k) in s.iter().enumerate() {
                load[k] += costs[run];
            }
            // Greedy from the costliest: no shard exceeds another by more
            // than the costliest run.
            let (lo, hi) = load
                .iter()
                .fold((f64::MAX, 0.0f64), |(lo, hi), &l| (lo.min(l), hi.max(l)));
            assert!(hi - lo <= 399.0, "n {n}: {load:?}");
            assert_eq!(s, shards(&costs, n), "deterministic");
        }
    }
}

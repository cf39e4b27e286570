//! One task's covering problem: the cheapest coalition, at given robot
//! weights, that meets the task's traits (module documentation of
//! `workload`, **Coalitions**).

use super::{EXACT_TRAITS, Scratch};
use crate::problem::Problem;
use crate::problem::traits::TRAIT_TOLERANCE;

/// One task's covering problem: who its coalition must hold, and what the
/// robots that may join must bring.
#[derive(Debug)]
pub(super) struct Cover {
    /// Robots in every coalition that completes it: its members, and
    /// robots without which a trait would stay unmet.
    fixed: Vec<usize>,
    /// The others that bring something it still needs.
    may: Vec<usize>,
    /// `fixed` and `may`.
    pub(super) robots: Vec<usize>,
    /// The exactly covered traits (at most [`EXACT_TRAITS`]): each robot
    /// that brings any of them, with the set (bit i: the i-th) it meets
    /// alone. Every robot that brings one of them meets it alone.
    sets: Vec<(usize, u32)>,
    /// Bits of the exactly covered traits.
    bits: u32,
    /// The other unmet traits: the amount still needed, and what each robot
    /// that may join brings of it (at most that amount).
    sums: Vec<(f64, Vec<(usize, f64)>)>,
}

impl Cover {
    /// Task `t`'s covering problem when `members` are on it.
    pub(super) fn new(problem: &Problem, t: usize, members: &[usize]) -> Cover {
        let (y, q) = (problem.desired_traits(), problem.robot_traits());
        let robots = problem.robots().len();
        let (mut fixed, mut on) = (Vec::new(), vec![false; robots]);
        // What the coalition must still bring of each trait it needs: it
        // meets trait u when it brings need * (1 - tolerance).
        let mut short: Vec<(usize, f64)> = (0..problem.traits().len())
            .filter(|&u| y.get(t, u) > 0.0)
            .map(|u| (u, y.get(t, u) * (1.0 - TRAIT_TOLERANCE)))
            .collect();
        let add =
            |r: usize, on: &mut [bool], fixed: &mut Vec<usize>, short: &mut [(usize, f64)]| {
                if !on[r] {
                    on[r] = true;
                    fixed.push(r);
                    short.iter_mut().for_each(|(u, need)| *need -= q.get(r, *u));
                }
            };
        for &r in members {
            add(r, &mut on, &mut fixed, &mut short);
        }
        // A robot is forced when the others cannot bring a trait without
        // it (by a margin, so that rounding never forces one).
        loop {
            short.retain(|&(_, need)| need > 0.0);
            let mut forced = Vec::new();
            for &(u, need) in &short {
                let may = (0..robots).filter(|&r| !on[r] && q.get(r, u) > 0.0);
                let total: f64 = may.clone().map(|r| q.get(r, u)).sum();
                forced.extend(may.filter(|&r| total - q.get(r, u) < need * (1.0 - 1e-9)));
            }
            if forced.is_empty() {
                break;
            }
            for r in forced {
                add(r, &mut on, &mut fixed, &mut short);
            }
        }
        let (mut sets, mut slot, mut bits) = (Vec::new(), vec![usize::MAX; robots], 0u32);
        let mut sums = Vec::new();
        for &(u, need) in &short {
            let brings: Vec<(usize, f64)> = (0..robots)
                .filter(|&r| !on[r] && q.get(r, u) > 0.0)
                .map(|r| (r, q.get(r, u).min(need)))
                .collect();
            if (bits as usize) < EXACT_TRAITS && brings.iter().all(|&(_, b)| b >= need) {
                for &(r, _) in &brings {
                    if slot[r] == usize::MAX {
                        slot[r] = sets.len();
                        sets.push((r, 0u32));
                    }
                    sets[slot[r]].1 |= 1 << bits;
                }
                bits += 1;
            } else {
                sums.push((need, brings));
            }
        }
        let mut may: Vec<usize> = sets.iter().map(|s: &(usize, u32)| s.0).collect();
        may.extend(
            sums.iter()
                .flat_map(|s: &(f64, Vec<(usize, f64)>)| s.1.iter().map(|b| b.0)),
        );
        may.sort_unstable();
        may.dedup();
        let robots = fixed.iter().chain(&may).copied().collect();
        Cover {
            fixed,
            may,
            robots,
            sets,
            bits,
            sums,
        }
    }

    /// A lower bound on the least sum of `w` over the coalitions that meet
    /// the task: the fixed robots, every other robot of negative weight
    /// (they can only help), and the larger of an exact set cover of the
    /// exactly covered traits and the fractional cover of each other trait
    /// alone, at weights max(w, 0). The chosen robots and shares go to
    /// `s.picks`.
    pub(super) fn cheapest(&self, w: &[f64], s: &mut Scratch) -> f64 {
        let mut value: f64 = self.fixed.iter().map(|&r| w[r]).sum();
        let mut picks: Vec<(usize, f64)> = self.fixed.iter().map(|&r| (r, 1.0)).collect();
        for &r in self.may.iter().filter(|&&r| w[r] < 0.0) {
            value += w[r];
            picks.push((r, 1.0));
        }
        let plus = |r: usize| w[r].max(0.0);
        let (cover, chosen) = self.set_cover(&plus, s);
        let mut best = (cover, None);
        for (k, (need, brings)) in self.sums.iter().enumerate() {
            let v = fractional(*need, brings, &plus, &mut s.order);
            if v > best.0 {
                best = (v, Some(k));
            }
        }
        match best.1 {
            None => picks.extend(chosen.into_iter().map(|r| (r, 1.0))),
            Some(k) => {
                let (need, brings) = &self.sums[k];
                fractional(*need, brings, &plus, &mut s.order);
                picks.extend(s.order.iter().map(|&(_, r, x)| (r, x)));
            }
        }
        // A robot of negative weight picked again by the cover adds nothing.
        picks.sort_by_key(|p| p.0);
        picks.dedup_by_key(|p| p.0);
        s.picks = picks;
        value + best.0
    }

    /// The cheapest set of robots that meets every exactly covered trait,
    /// and who they are: a DP over the subsets of those traits, with the
    /// cheapest robot of each distinct set (two robots of one set are never
    /// both needed).
    fn set_cover(&self, w: &impl Fn(usize) -> f64, s: &mut Scratch) -> (f64, Vec<usize>) {
        if self.bits == 0 {
            return (0.0, Vec::new());
        }
        let full = (1u32 << self.bits) - 1;
        s.cheapest.clear();
        s.cheapest
            .resize(full as usize + 1, (f64::INFINITY, usize::MAX));
        for &(r, mask) in &self.sets {
            if w(r) < s.cheapest[mask as usize].0 {
                s.cheapest[mask as usize] = (w(r), r);
            }
        }
        s.best.clear();
        s.best.resize(full as usize + 1, (f64::INFINITY, 0));
        s.best[0] = (0.0, 0);
        for m in 1..=full {
            for a in 1..=full {
                let (cost, _) = s.cheapest[a as usize];
                if a & m != 0 && cost.is_finite() {
                    let v = cost + s.best[(m & !a) as usize].0;
                    if v < s.best[m as usize].0 {
                        s.best[m as usize] = (v, a);
                    }
                }
            }
        }
        let (value, mut picks, mut m) = (s.best[full as usize].0, Vec::new(), full);
        if !value.is_finite() {
            return (0.0, Vec::new()); // cannot be met: any bound holds
        }
        while m != 0 {
            let a = s.best[m as usize].1;
            picks.push(s.cheapest[a as usize].1);
            m &= !a;
        }
        (value, picks)
    }
}

/// The fractional cover of one trait: the least `sum w_r x_r` with
/// `sum brings_r x_r >= need`, `0 <= x <= 1`, the cheapest per unit first;
/// `order` holds each chosen robot's share afterwards.
fn fractional(
    need: f64,
    brings: &[(usize, f64)],
    w: &impl Fn(usize) -> f64,
    order: &mut Vec<(f64, usize, f64)>,
) -> f64 {
    order.clear();
    order.extend(brings.iter().map(|&(r, b)| (w(r) / b, r, b)));
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut left, mut value, mut used) = (need, 0.0, 0);
    for item in order.iter_mut() {
        if left <= 0.0 {
            break;
        }
        let x = (left / item.2).min(1.0);
        // Not the ratio times the amount: a subnormal amount makes the
        // ratio infinite.
        value += w(item.1) * x;
        left -= item.2 * x;
        item.2 = x;
        used += 1;
    }
    order.truncate(used);
    if left > need * 1e-12 {
        0.0 // cannot be met: any bound holds
    } else {
        value
    }
}

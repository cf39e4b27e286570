//! The significance tests of the paper's experiments: Kruskal-Wallis over
//! all configurations, then Dunn's post-hoc test for pairs, with Holm's
//! adjustment of the p-values. The rank statistics are computed here; their
//! chi-square and normal tails come from `statrs`.
//!
//! ```
//! use itags::stats::kruskal_wallis;
//! // Two groups with no overlap: H = 27/7; with two groups the p-value is
//! // that of a chi-square with one degree of freedom.
//! let (h, p) = kruskal_wallis(&[vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]);
//! assert!((h - 27.0 / 7.0).abs() < 1e-12);
//! assert!((p - 0.0495).abs() < 1e-4);
//! ```

use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Ranks of all values pooled (1-based, ties get their average rank), per
/// group, and the tie correction sum of t^3 - t.
fn ranks(groups: &[Vec<f64>]) -> (Vec<Vec<f64>>, f64) {
    let mut all: Vec<(f64, usize, usize)> = groups
        .iter()
        .enumerate()
        .flat_map(|(g, v)| v.iter().enumerate().map(move |(i, &x)| (x, g, i)))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<Vec<f64>> = groups.iter().map(|g| vec![0.0; g.len()]).collect();
    let mut ties = 0.0;
    let mut i = 0;
    while i < all.len() {
        let mut j = i;
        while j + 1 < all.len() && all[j + 1].0 == all[i].0 {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for &(_, g, k) in &all[i..=j] {
            out[g][k] = rank;
        }
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        i = j + 1;
    }
    (out, ties)
}

/// The Kruskal-Wallis statistic H (corrected for ties) and its p-value
/// (chi-square with groups - 1 degrees of freedom). Empty groups are
/// ignored; fewer than two groups give (0, 1).
pub fn kruskal_wallis(groups: &[Vec<f64>]) -> (f64, f64) {
    let groups: Vec<Vec<f64>> = groups.iter().filter(|g| !g.is_empty()).cloned().collect();
    let n: usize = groups.iter().map(Vec::len).sum();
    if groups.len() < 2 || n < 2 {
        return (0.0, 1.0);
    }
    let (r, ties) = ranks(&groups);
    let nf = n as f64;
    let sum: f64 = r
        .iter()
        .map(|g| g.iter().sum::<f64>().powi(2) / g.len() as f64)
        .sum();
    let mut h = 12.0 / (nf * (nf + 1.0)) * sum - 3.0 * (nf + 1.0);
    let correction = 1.0 - ties / (nf * nf * nf - nf);
    if correction > 0.0 {
        h /= correction;
    }
    let h = h.max(0.0);
    (h, chi_square_upper(h, (groups.len() - 1) as f64))
}

/// Dunn's test: the two-sided p-value of each pair of groups (i < j), in
/// the order (0,1), (0,2), ..., unadjusted. Pairs with an empty group get 1.
pub fn dunn(groups: &[Vec<f64>]) -> Vec<((usize, usize), f64)> {
    let (r, ties) = ranks(groups);
    let n: usize = groups.iter().map(Vec::len).sum();
    let nf = n as f64;
    let mean = |g: usize| r[g].iter().sum::<f64>() / r[g].len() as f64;
    let spread = nf * (nf + 1.0) / 12.0 - ties / (12.0 * (nf - 1.0).max(1.0));
    let mut out = Vec::new();
    for i in 0..groups.len() {
        for j in i + 1..groups.len() {
            let p = if groups[i].is_empty() || groups[j].is_empty() || spread <= 0.0 {
                1.0
            } else {
                let se =
                    (spread * (1.0 / groups[i].len() as f64 + 1.0 / groups[j].len() as f64)).sqrt();
                normal_two_sided((mean(i) - mean(j)) / se)
            };
            out.push(((i, j), p));
        }
    }
    out
}

/// Holm's step-down adjustment of p-values (same order as given).
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut out = vec![0.0; m];
    let mut running = 0.0f64;
    for (k, &i) in order.iter().enumerate() {
        running = running.max(((m - k) as f64 * p[i]).min(1.0));
        out[i] = running;
    }
    out
}

/// P(X > x) for X chi-square with `df` degrees of freedom (NaN unless
/// `df` is positive).
pub fn chi_square_upper(x: f64, df: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    ChiSquared::new(df).map_or(f64::NAN, |d| d.sf(x))
}

/// P(|Z| > |z|) for Z standard normal, as P(X > z^2) for X chi-square with
/// one degree of freedom: statrs 0.18's `erfc` (behind `Normal::sf`) is
/// good to about 1e-10 relative, its incomplete gamma to about 1e-14.
fn normal_two_sided(z: f64) -> f64 {
    chi_square_upper(z * z, 1.0)
}

/// The median of `v` (the mean of the middle two for an even count; NaN
/// when empty).
///
/// ```
/// use itags::stats::median;
/// assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
/// assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
/// assert!(median(vec![]).is_nan());
/// ```
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi_square_against_closed_forms() {
        // df = 2: P(X > x) = exp(-x / 2) exactly.
        for x in [0.1, 1.0, 3.0, 7.5, 20.0] {
            assert!(
                (chi_square_upper(x, 2.0) - (-x / 2.0f64).exp()).abs() < 1e-12,
                "x = {x}"
            );
        }
        // df = 1 at x = 3.841458820694124 (the 5% critical value).
        assert!((chi_square_upper(3.841_458_820_694_124, 1.0) - 0.05).abs() < 1e-10);
        assert_eq!(chi_square_upper(0.0, 3.0), 1.0);
    }

    #[test]
    fn tails_against_independent_values() {
        // Chi-square, df = 4: P(X > x) = exp(-x / 2) (1 + x / 2); at x = 6,
        // 4 exp(-3) = 0.199148273471456...
        let p = chi_square_upper(6.0, 4.0);
        assert!((p - 4.0 * (-3.0f64).exp()).abs() < 1e-14, "{p}");
        assert!((p - 0.199_148_273_471_456).abs() < 1e-14, "{p}");
        // Normal: 1.959963984540054 is the 97.5% quantile, so the two tails
        // beyond it hold 5%; at z = sqrt(2) they hold erfc(1).
        for z in [1.959_963_984_540_054, -1.959_963_984_540_054] {
            let p = normal_two_sided(z);
            assert!((p - 0.05).abs() < 1e-15, "{p}");
        }
        let p = normal_two_sided(std::f64::consts::SQRT_2);
        assert!((p - 0.157_299_207_050_285_13).abs() < 1e-15, "{p}");
        assert_eq!(normal_two_sided(0.0), 1.0);
    }

    #[test]
    fn kruskal_wallis_and_dunn_by_hand() {
        // Ranks 1..6: R1 = 6, R2 = 15, N = 6: H = 12/42 (36/3 + 225/3) - 21 = 27/7.
        let g = [vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]];
        let (h, p) = kruskal_wallis(&g);
        assert!((h - 27.0 / 7.0).abs() < 1e-12);
        // With two groups Dunn's z^2 equals H (no ties): the same p-value.
        let d = dunn(&g);
        assert!((d[0].1 - p).abs() < 1e-12, "{d:?} vs {p}");
        // Ties: [1, 1, 2] and [2, 3, 3] have ranks [1.5, 1.5, 3.5] and
        // [3.5, 5.5, 5.5]: sum of t^3 - t = 18, R1 = 6.5, R2 = 14.5,
        // H = (12/42 (6.5^2/3 + 14.5^2/3) - 21) / (1 - 18/210).
        let (h, _) = kruskal_wallis(&[vec![1.0, 1.0, 2.0], vec![2.0, 3.0, 3.0]]);
        let expected = (12.0 / 42.0 * (6.5f64.powi(2) / 3.0 + 14.5f64.powi(2) / 3.0) - 21.0)
            / (1.0 - 18.0 / 210.0);
        assert!((h - expected).abs() < 1e-12);
        // Identical groups: no evidence.
        let (h, p) = kruskal_wallis(&[vec![1.0, 2.0], vec![1.0, 2.0]]);
        assert!(h.abs() < 1e-12 && (p - 1.0).abs() < 1e-12);
    }

    #[test]
    fn holm_steps_down() {
        // Sorted 0.01, 0.02, 0.04 times 3, 2, 1: 0.03, 0.04, 0.04 (monotone).
        let adjusted = holm(&[0.04, 0.01, 0.02]);
        let expected = [0.04, 0.03, 0.04];
        for (a, e) in adjusted.iter().zip(expected) {
            assert!((a - e).abs() < 1e-12, "{adjusted:?}");
        }
        assert_eq!(holm(&[0.9, 0.8]), vec![1.0, 1.0]);
    }
}

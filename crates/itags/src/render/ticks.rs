//! Axis ticks: round values for linear axes (steps of 1, 2 or 5 times a
//! power of ten) and for log axes (powers of ten, with 2 and 5 times them
//! between when the range is small), and their labels.

/// Round tick values covering [lo, hi], about `n` of them: steps of 1, 2
/// or 5 times a power of ten.
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let raw = (hi - lo) / n.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).floor() as i64;
    let last = (hi / step).ceil() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// Most decades a log axis subdivides with 2 and 5; wider ranges get only
/// powers of ten, which are then dense enough.
const SUBDIVIDED_DECADES: i32 = 2;
/// Most decades a log axis ticks one by one; wider ranges tick every other
/// power of ten.
const EVERY_DECADE: i32 = 12;

/// Ticks of a log axis covering [lo, hi] (both positive): powers of ten,
/// with 2 and 5 times them between when the range spans at most two
/// decades, every other power past twelve decades. The first tick is the
/// largest at or below `lo`, the last the smallest at or above `hi`, so
/// they are the axis's ends; there are always at least two.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let (mantissas, step): (&[u8], usize) = match e1 - e0 {
        d if d <= SUBDIVIDED_DECADES => (&[1, 2, 5], 1),
        d if d <= EVERY_DECADE => (&[1], 1),
        _ => (&[1], 2),
    };
    // From a step below to one above, so that there is always a tick on
    // either side; written as text and parsed, so 0.2 is the double
    // nearest 0.2 and not 2 * 0.1.
    let candidates: Vec<f64> = (e0 - step as i32..=e1 + step as i32)
        .step_by(step)
        .flat_map(|e| {
            mantissas
                .iter()
                .map(move |m| format!("{m}e{e}").parse::<f64>().unwrap_or(f64::NAN))
        })
        .collect();
    let first = candidates.iter().rposition(|&v| v <= lo).unwrap_or(0);
    let last = candidates
        .iter()
        .position(|&v| v >= hi)
        .unwrap_or(candidates.len() - 1);
    let (first, last) = if first == last {
        (
            first.saturating_sub(1),
            (last + 1).min(candidates.len() - 1),
        )
    } else {
        (first, last)
    };
    candidates[first..=last].to_vec()
}

/// A tick value as short readable text: `0.25`, `1000`, `0`.
pub fn tick_text(v: f64) -> String {
    let t = format!("{v:.6}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".to_string()
    } else {
        t.to_string()
    }
}

/// A log axis tick as text: plain decimals from 0.0001 to 100000
/// (`0.001`, `20`), powers of ten beyond (`1e6`, `5e-7`).
pub fn log_tick_text(v: f64) -> String {
    if (1e-4..1e6).contains(&v) {
        tick_text(v)
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_round_and_cover_the_range() {
        assert_eq!(ticks(0.0, 9.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(ticks(-0.3, 1.2, 4), vec![-0.5, 0.0, 0.5, 1.0, 1.5]);
    }

    #[test]
    fn log_ticks_are_powers_of_ten_covering_the_range() {
        // Five decades: powers of ten only, from the one below to the one
        // above.
        assert_eq!(
            log_ticks(0.096, 214.0),
            [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]
        );
        // Ends on powers of ten are ticks themselves.
        assert_eq!(log_ticks(1.0, 1000.0), [1.0, 10.0, 100.0, 1000.0]);
        assert_eq!(log_ticks(0.001, 0.01), [0.001, 0.002, 0.005, 0.01]);
        // Two decades or less: 2 and 5 between, trimmed to the data.
        assert_eq!(log_ticks(0.3, 8.0), [0.2, 0.5, 1.0, 2.0, 5.0, 10.0]);
        assert_eq!(
            log_ticks(0.012, 1.0),
            [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
        );
        assert_eq!(log_ticks(3.0, 4.0), [2.0, 5.0]);
        // One value: a tick on either side of it.
        assert_eq!(log_ticks(1.0, 1.0), [0.5, 1.0, 2.0]);
        // Twenty decades: every other power of ten.
        let wide = log_ticks(1e-10, 1e10);
        assert_eq!(wide.len(), 11);
        assert_eq!((wide[0], wide[10]), (1e-10, 1e10));
    }

    #[test]
    fn log_tick_labels_are_plain_numbers_where_short() {
        let labels: Vec<String> = [1e-7, 0.0002, 0.01, 1.0, 50.0, 1e5, 1e6, 2e9]
            .iter()
            .map(|&v| log_tick_text(v))
            .collect();
        assert_eq!(
            labels,
            ["1e-7", "0.0002", "0.01", "1", "50", "100000", "1e6", "2e9"]
        );
    }
}

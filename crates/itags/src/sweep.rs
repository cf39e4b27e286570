//! The size of the tests' sweeps over generated inputs. Compiled into the
//! library's unit tests and, by path, into its integration tests, so that
//! both read `ITAGS_FUZZ_SCALE` the same way.

/// How many cases a sweep over generated inputs runs, `full` being its
/// whole size: with `ITAGS_FUZZ_SCALE=N` (a whole number from 1), N times
/// `full`, which CI runs with N = 1 and a long run with more
/// (`ITAGS_FUZZ_SCALE=100 cargo test --release -p itags --test it fuzz::`);
/// without it, a quick eighth (at least 1), so that a developer's `cargo
/// test` takes seconds. The cases are the first of the full sweep's.
#[allow(dead_code)] // each test uses what it needs
pub fn sweep(full: u64) -> u64 {
    match std::env::var("ITAGS_FUZZ_SCALE") {
        Err(_) => (full / 8).max(1),
        Ok(v) => v
            .parse::<u64>()
            .ok()
            .filter(|&n| n >= 1)
            .map(|n| full * n)
            .unwrap_or_else(|| panic!("ITAGS_FUZZ_SCALE={v:?}: give a whole number from 1")),
    }
}

//! The answer sets of issue 23: the `emergency` domain on every kind of map
//! (blocks, city, the RoboCup test map, the Sakae city), seeds 0 to 19,
//! solved with the default options under a time limit, each answer
//! verified. Prints one Markdown table: solved and verified counts, which
//! method found the answers, median makespan, the median and worst gap to
//! the lower bound, and the median and slowest wall time.
//!
//! ```text
//! cargo bench -p itags --bench sets -- [--seeds N] [--time-limit SECONDS] [--maps blocks,city,robocup-test,sakae]
//! ```
//!
//! Exits non-zero if an answer fails verification.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use itags::domain::MapKind;
use itags::domain::emergency::Emergency;
use itags::stats::median;
use itags::{Problem, SolveOptions, Solver, Status, verify};

struct Args {
    seeds: u64,
    time_limit: f64,
    maps: Vec<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        seeds: 20,
        time_limit: 10.0,
        maps: ["blocks", "city", "robocup-test", "sakae"]
            .map(String::from)
            .to_vec(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--bench" => {}
            "--seeds" => {
                a.seeds = value("--seeds")?
                    .parse()
                    .map_err(|e| format!("--seeds: {e}"))?
            }
            "--time-limit" => {
                a.time_limit = value("--time-limit")?
                    .parse()
                    .map_err(|e| format!("--time-limit: {e}"))?
            }
            "--maps" => a.maps = value("--maps")?.split(',').map(String::from).collect(),
            other if other.starts_with('-') => return Err(format!("unknown option {other}")),
            _ => {} // a cargo bench filter
        }
    }
    if !(a.time_limit > 0.0 && a.time_limit.is_finite()) {
        return Err("--time-limit: give seconds, above 0".to_string());
    }
    Ok(a)
}

/// The map a set is drawn on: a generator's own kind, or a bundled RoboCup
/// map file.
fn map(name: &str) -> Result<MapKind, String> {
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps");
    let text = match name {
        "robocup-test" => examples.join("robocup-test/map.gml"),
        "sakae" => examples.join("robocup-sakae/map.gml"),
        other => PathBuf::from(other),
    };
    MapKind::named(&text.to_string_lossy(), None).map_err(|e| format!("map {name}: {e}"))
}

/// What one set's runs gave.
#[derive(Default)]
struct Set {
    runs: usize,
    solved: usize,
    verified: usize,
    makespans: Vec<f64>,
    gaps: Vec<f64>,
    seconds: Vec<f64>,
    found_by: BTreeMap<String, usize>,
    failures: Vec<String>,
}

impl Set {
    fn row(&self, name: &str) -> String {
        let found: Vec<String> = self
            .found_by
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        let worst_gap = self.gaps.iter().copied().fold(0.0, f64::max);
        let slowest = self.seconds.iter().copied().fold(0.0, f64::max);
        format!(
            "| {name} | {} of {} | {} | {} | {:.0} | {:.1} % | {:.1} % | {:.3} s | {:.2} s |",
            self.solved,
            self.runs,
            self.verified,
            found.join(", "),
            median(self.makespans.clone()),
            100.0 * median(self.gaps.clone()),
            100.0 * worst_gap,
            median(self.seconds.clone()),
            slowest,
        )
    }
}

fn run_set(name: &str, args: &Args) -> Result<Set, String> {
    let params = Emergency {
        map: map(name)?,
        ..Emergency::default()
    };
    let mut set = Set::default();
    for seed in 0..args.seeds {
        let file = params.generate(seed);
        let (problem, _) = Problem::from_file(&file, None).map_err(|r| r.render(None))?;
        let options = SolveOptions {
            time_limit: Some(Duration::from_secs_f64(args.time_limit)),
            ..SolveOptions::default()
        };
        let clock = Instant::now();
        let outcome = Solver::new(&problem, options).solve();
        set.seconds.push(clock.elapsed().as_secs_f64());
        set.runs += 1;
        if outcome.status != Status::Solved {
            eprintln!(
                "{name} seed {seed}: {:?} {:?}",
                outcome.status, outcome.reason
            );
            continue;
        }
        set.solved += 1;
        let violations = verify(&problem, &outcome.solution);
        if violations.is_empty() {
            set.verified += 1;
        } else {
            set.failures
                .push(format!("{name} seed {seed}: {violations:?}"));
        }
        let makespan = outcome.solution.makespan.unwrap_or(f64::NAN);
        set.makespans.push(makespan);
        set.gaps.push(makespan / outcome.stats.lower_bound - 1.0);
        let by = outcome
            .stats
            .found_by
            .map_or("?".to_string(), |b| b.to_string());
        *set.found_by.entry(by).or_default() += 1;
    }
    Ok(set)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("sets: {e}");
            return ExitCode::from(2);
        }
    };
    println!(
        "emergency, seeds 0-{}, default options, --time-limit {}:\n",
        args.seeds - 1,
        args.time_limit
    );
    println!(
        "| map | solved | verified | found by | median makespan | median gap | worst gap | median time | slowest |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut failed = false;
    for name in &args.maps {
        match run_set(name, &args) {
            Ok(set) => {
                println!("{}", set.row(name));
                for f in &set.failures {
                    eprintln!("not verified: {f}");
                    failed = true;
                }
            }
            Err(e) => {
                eprintln!("sets: {e}");
                return ExitCode::from(2);
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

//! The improvement benchmark (issue 23): on problem files, ITAGS's first
//! answer, best insertion from the empty allocation, and `--improve`
//! (local search, then the large neighbourhood search), each verified.
//! Prints one Markdown row per file, then medians.
//!
//! ```text
//! cargo bench -p itags --bench improve -- [--improve SECONDS] [--planner P] [--insert-only] FILES...
//! ```
//!
//! Defaults: `--improve 10` (0: no improvement run), the planner of each problem's `solver`
//! options (else visibility). "first" and "insert" give makespan and wall
//! seconds; "improved" the makespan after the budget, and the large
//! neighbourhood search's iterations. `--insert-only` times insertion
//! alone (ITAGS is stopped at once). Exits non-zero if a solution fails
//! verification.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use itags::allocate::insertion_from_empty;
use itags::motion::Motion;
use itags::schedule::TabuParams;
use itags::schedule::solution::solution_file;
use itags::stats::median;
use itags::{PlannerKind, Problem, SolveOptions, Status, solve, verify};

struct Args {
    improve: f64,
    /// Insertion alone: no ITAGS, no improvement.
    insert_only: bool,
    planner: Option<PlannerKind>,
    files: Vec<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        improve: 10.0,
        insert_only: false,
        planner: None,
        files: Vec::new(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--bench" => {}
            "--insert-only" => a.insert_only = true,
            "--improve" => a.improve = value("--improve")?.parse().map_err(|e| format!("{e}"))?,
            "--planner" => {
                a.planner = Some(value("--planner")?.parse().map_err(|e| format!("{e}"))?)
            }
            other if other.starts_with('-') => return Err(format!("unknown option {other}")),
            file => a.files.push(file.to_string()),
        }
    }
    Ok(a)
}

/// One file's figures: first, insertion, improved makespans and seconds.
struct Row {
    first: (f64, f64),
    insert: Option<(f64, f64)>,
    improved: f64,
}

fn run(path: &str, args: &Args) -> Result<Row, String> {
    let (problem, _) = Problem::load(std::path::Path::new(path)).map_err(|e| e.to_string())?;
    let mut options = SolveOptions::from_problem(&problem);
    if let Some(p) = args.planner {
        options.planner = p;
    }
    let first = (!args.insert_only).then(|| solve(&problem, options.clone()));
    if let Some(first) = &first {
        if first.status != Status::Solved || !verify(&problem, &first.solution).is_empty() {
            return Err(format!("{path}: the first answer is {:?}", first.status));
        }
    }
    let first_figures = first.as_ref().map_or((f64::NAN, f64::NAN), |f| {
        (f.solution.makespan.unwrap_or(f64::NAN), f.stats.seconds)
    });
    let motion = Motion::new(&problem, options.planner, options.seed);
    let clock = Instant::now();
    let inserted = insertion_from_empty(&problem, &motion, TabuParams::default(), None);
    let insert_seconds = clock.elapsed().as_secs_f64();
    if let Some((a, s)) = &inserted {
        let file = solution_file(&problem, &motion, a, s).map_err(|e| e.to_string())?;
        let bad = verify(&problem, &file);
        if !bad.is_empty() {
            return Err(format!("{path}: insertion's answer fails: {bad:?}"));
        }
    }
    let improved = match first {
        Some(_) if args.improve > 0.0 => {
            options.improve = Some(Duration::from_secs_f64(args.improve));
            Some(solve(&problem, options))
        }
        first => first,
    };
    if let Some(i) = &improved {
        if !verify(&problem, &i.solution).is_empty() {
            return Err(format!("{path}: the improved answer fails verification"));
        }
    }
    let lns = improved
        .as_ref()
        .and_then(|i| i.stats.improvement.as_ref())
        .map_or(0, |i| i.lns_iterations);
    let row = Row {
        first: first_figures,
        insert: inserted.map(|(_, s)| (s.makespan, insert_seconds)),
        improved: improved
            .and_then(|i| i.solution.makespan)
            .unwrap_or(f64::NAN),
    };
    let (im, is) = row.insert.unwrap_or((f64::NAN, f64::NAN));
    println!(
        "| {path} | {:.1} | {:.3} | {im:.1} | {is:.3} | {:.1} | {lns} |",
        row.first.0, row.first.1, row.improved
    );
    Ok(row)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    println!("| problem | first | s | insert | s | improved | LNS iterations |");
    println!("|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for f in &args.files {
        match run(f, &args) {
            Ok(r) => rows.push(r),
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let col = |f: &dyn Fn(&Row) -> f64| median(rows.iter().map(f).collect());
    let ratio = |f: &dyn Fn(&Row) -> f64| col(&|r| f(r) / r.first.0);
    println!(
        "\nmedians: first {:.1} ({:.3} s), insert {:.1} ({:.4} s, x{:.3} of first), improved {:.1} (x{:.3} of first)",
        col(&|r| r.first.0),
        col(&|r| r.first.1),
        col(&|r| r.insert.map_or(f64::NAN, |i| i.0)),
        col(&|r| r.insert.map_or(f64::NAN, |i| i.1)),
        ratio(&|r| r.insert.map_or(f64::NAN, |i| i.0)),
        col(&|r| r.improved),
        ratio(&|r| r.improved),
    );
    let better = rows
        .iter()
        .filter(|r| r.improved < r.first.0 * (1.0 - 1e-9))
        .count();
    println!("improved better than first on {better} of {}", rows.len());
    ExitCode::SUCCESS
}

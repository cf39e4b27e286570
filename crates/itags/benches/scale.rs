//! The scaling benchmark: ITAGS at alpha 0.5 on icra2021 problems of
//! growing size (seed 5, robots and tasks fixed), one Markdown table row
//! per size. Each problem is generated, validated, solved and verified;
//! every solve runs in a child process of its own (this binary, invoked
//! again with `--one RxT`), so that each size's peak resident memory is its
//! own.
//!
//! ```text
//! cargo bench -p itags --bench scale -- [SIZES...] [--repeat N]
//!     [--time-limit SECONDS] [--memory-limit BYTES] [--evaluate all|K]
//! ```
//!
//! Sizes are `RxT` (robots x tasks); without any, 20x40 and 50x100. Named
//! sizes run from the smallest up, and none runs after a smaller one was
//! not solved (stopped at a limit, say). `--repeat` defaults to 3 up to
//! 50x100 and to 1 above; the table gives the median. Limits per run:
//! 300 s and 8 GiB (the search's own count of its bytes). "seconds" is the
//! wall time of `solve` alone (motion planning included; generation,
//! validation and verification not). `--evaluate` is the solver's (default
//! its default); "evaluated" counts the children scheduled. "lower bound"
//! is the problem's (`stats.lower_bound`) and "bound s" the seconds it
//! takes, timed alone before the solve (which computes it again). The
//! bench exits non-zero only when a run crashed or the verifier rejected a
//! solution.

use std::process::{Command, ExitCode};
use std::time::{Duration, Instant};

use itags::domain::icra2021::Icra2021;
use itags::solve::{Evaluate, bytes_text, parse_bytes};
use itags::stats::median;
use itags::{Problem, SolveOptions, Status, solve, verify};

/// The seed of every problem (issue 12's measurements).
const SEED: u64 = 5;
const ALPHA: f64 = 0.5;
/// What a plain `cargo bench` runs.
const DEFAULT_SIZES: [Size; 2] = [Size::new(20, 40), Size::new(50, 100)];
/// Sizes up to this many robots x tasks repeat 3 times by default.
const SMALL: usize = 50 * 100;
const DEFAULT_TIME_LIMIT: f64 = 300.0;
const DEFAULT_MEMORY_LIMIT: u64 = 8 << 30;
/// The start of the line a child prints its result on.
const RESULT: &str = "scale-result";

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Size {
    robots: usize,
    tasks: usize,
}

impl Size {
    const fn new(robots: usize, tasks: usize) -> Size {
        Size { robots, tasks }
    }

    fn parse(text: &str) -> Option<Size> {
        let (r, t) = text.split_once('x')?;
        let size = Size::new(r.parse().ok()?, t.parse().ok()?);
        (size.robots > 0 && size.tasks > 0).then_some(size)
    }

    fn cells(self) -> usize {
        self.robots * self.tasks
    }
}

impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.robots, self.tasks)
    }
}

#[derive(Debug)]
struct Args {
    sizes: Vec<Size>,
    /// Names that are not sizes: a `cargo bench FILTER` meant for benches.
    filters: Vec<String>,
    repeat: Option<usize>,
    time_limit: f64,
    memory_limit: u64,
    evaluate: Evaluate,
    /// Run one solve and print its result line (the child).
    one: Option<Size>,
    /// `cargo bench` passes `--bench`; `cargo test --benches` does not.
    bench: bool,
}

fn parse_args(args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut a = Args {
        sizes: Vec::new(),
        filters: Vec::new(),
        repeat: None,
        time_limit: DEFAULT_TIME_LIMIT,
        memory_limit: DEFAULT_MEMORY_LIMIT,
        evaluate: Evaluate::DEFAULT,
        one: None,
        bench: false,
    };
    let mut args = args.peekable();
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--bench" => a.bench = true,
            "--repeat" => {
                let n = value("--repeat")?;
                a.repeat = Some(n.parse().ok().filter(|&n| n > 0).ok_or(format!(
                    "--repeat {n}: give a whole number of runs, at least 1"
                ))?);
            }
            "--time-limit" => {
                let s = value("--time-limit")?;
                a.time_limit = s
                    .parse()
                    .ok()
                    .filter(|&s: &f64| s > 0.0 && s.is_finite())
                    .ok_or(format!("--time-limit {s}: give seconds, above 0"))?;
            }
            "--memory-limit" => {
                let m = value("--memory-limit")?;
                a.memory_limit = parse_bytes(&m).map_err(|e| e.to_string())?;
            }
            "--evaluate" => {
                let e = value("--evaluate")?;
                a.evaluate = e
                    .parse()
                    .map_err(|e: itags::solve::EvaluateError| e.to_string())?;
            }
            "--one" => {
                let s = value("--one")?;
                a.one = Some(Size::parse(&s).ok_or(format!("--one {s}: not a size RxT"))?);
            }
            flag if flag.starts_with('-') => return Err(format!("unknown option {flag}")),
            name => match Size::parse(name) {
                Some(size) => a.sizes.push(size),
                None => a.filters.push(name.to_string()),
            },
        }
    }
    Ok(a)
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("scale: {e}");
            eprintln!(
                "usage: cargo bench -p itags --bench scale -- [RxT...] [--repeat N] \
                 [--time-limit SECONDS] [--memory-limit BYTES] [--evaluate all|K]"
            );
            return ExitCode::from(2);
        }
    };
    if let Some(size) = args.one {
        return child(size, &args);
    }
    if !args.bench {
        eprintln!(
            "scale: a benchmark, not a test; run it with `cargo bench -p itags --bench scale`"
        );
        return ExitCode::SUCCESS;
    }
    if !args.filters.is_empty() && !args.filters.iter().any(|f| "scale".contains(f.as_str())) {
        return ExitCode::SUCCESS;
    }
    parent(&args)
}

/// One run, as the child reports it.
#[derive(Clone, Debug, Default)]
struct Run {
    status: String,
    /// Solved (not stopped at a limit, not infeasible).
    solved: bool,
    /// The verifier found nothing wrong (or there was nothing to verify).
    verified: bool,
    makespan: Option<f64>,
    seconds: f64,
    scheduling: f64,
    expanded: u64,
    generated: u64,
    evaluated: u64,
    memory_peak: u64,
    /// Peak resident memory (VmHWM), where the system says.
    rss: Option<u64>,
    /// The problem's lower bound, and the seconds it takes alone.
    bound: f64,
    bound_seconds: f64,
}

impl Run {
    fn line(&self) -> String {
        let opt = |v: Option<String>| v.unwrap_or_else(|| "n/a".to_string());
        format!(
            "{RESULT} status={} solved={} verified={} makespan={} seconds={} scheduling={} expanded={} \
             generated={} evaluated={} memory_peak={} rss={} bound={} bound_seconds={}",
            self.status,
            self.solved,
            self.verified,
            opt(self.makespan.map(|m| m.to_string())),
            self.seconds,
            self.scheduling,
            self.expanded,
            self.generated,
            self.evaluated,
            self.memory_peak,
            opt(self.rss.map(|r| r.to_string())),
            self.bound,
            self.bound_seconds,
        )
    }

    fn parse(line: &str) -> Option<Run> {
        let mut run = Run::default();
        for field in line.strip_prefix(RESULT)?.split_whitespace() {
            let (key, value) = field.split_once('=')?;
            match key {
                "status" => run.status = value.to_string(),
                "solved" => run.solved = value.parse().ok()?,
                "verified" => run.verified = value.parse().ok()?,
                "makespan" => run.makespan = value.parse().ok(),
                "seconds" => run.seconds = value.parse().ok()?,
                "scheduling" => run.scheduling = value.parse().ok()?,
                "expanded" => run.expanded = value.parse().ok()?,
                "generated" => run.generated = value.parse().ok()?,
                "evaluated" => run.evaluated = value.parse().ok()?,
                "memory_peak" => run.memory_peak = value.parse().ok()?,
                "rss" => run.rss = value.parse().ok(),
                "bound" => run.bound = value.parse().ok()?,
                "bound_seconds" => run.bound_seconds = value.parse().ok()?,
                _ => return None,
            }
        }
        Some(run)
    }
}

/// The child: generate, validate, solve, verify one problem; print the
/// result line on standard output, everything else on standard error.
fn child(size: Size, args: &Args) -> ExitCode {
    let generator = Icra2021 {
        robots: size.robots..=size.robots,
        tasks: size.tasks..=size.tasks,
        ..Icra2021::default()
    };
    let problem = match Problem::from_file(&generator.generate(SEED), None) {
        Ok((p, _)) => p,
        Err(report) => {
            eprintln!("scale: {size}: the generated problem is invalid:\n{report:?}");
            return ExitCode::FAILURE;
        }
    };
    let options = SolveOptions {
        alpha: ALPHA,
        time_limit: Some(Duration::from_secs_f64(args.time_limit)),
        memory_limit: Some(args.memory_limit),
        evaluate: args.evaluate,
        ..SolveOptions::from_problem(&problem)
    };
    // The solve computes it too (its stats.lower_bound); timed alone here.
    let start = Instant::now();
    let bound = itags::schedule::lower_bound(&problem);
    let bound_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let outcome = solve(&problem, options);
    let seconds = start.elapsed().as_secs_f64();
    let mut status = outcome.status.to_string();
    if let Some(reason) = &outcome.reason {
        eprintln!("scale: {size}: {status}: {reason}");
    }
    // Only a solution has a schedule to check; a limit is a result.
    let solved = outcome.status == Status::Solved;
    let violations = if solved {
        verify(&problem, &outcome.solution)
    } else {
        Vec::new()
    };
    for v in &violations {
        eprintln!("scale: {size}: verifier: {v}");
    }
    let verified = violations.is_empty();
    if !verified {
        status = "unverified".to_string();
    }
    let s = &outcome.stats;
    let run = Run {
        solved,
        verified,
        status,
        makespan: outcome.solution.makespan,
        seconds,
        scheduling: s.scheduling_seconds,
        expanded: s.expanded,
        generated: s.generated,
        evaluated: s.evaluated,
        memory_peak: s.memory_peak,
        rss: peak_resident(),
        bound,
        bound_seconds,
    };
    println!("{}", run.line());
    ExitCode::SUCCESS
}

/// This process's peak resident memory in bytes: `VmHWM` in
/// `/proc/self/status` (Linux only).
fn peak_resident() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line
        .trim_start_matches("VmHWM:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kib * 1024)
}

/// The parent: every size in its own children, one table row each.
fn parent(args: &Args) -> ExitCode {
    let mut sizes = if args.sizes.is_empty() {
        DEFAULT_SIZES.to_vec()
    } else {
        args.sizes.clone()
    };
    sizes.sort();
    sizes.dedup();
    eprintln!(
        "scale: icra2021 seed {SEED}, ITAGS alpha {ALPHA}, evaluate {}, limits {} s and {} per run",
        args.evaluate,
        args.time_limit,
        bytes_text(args.memory_limit)
    );
    println!(
        "| size | status | makespan | seconds | scheduling s | expanded | generated \
         | evaluated | search memory peak | peak resident | lower bound | bound s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    // The first size not solved (later ones are skipped), and whether any
    // run went wrong: a crash or a solution the verifier rejects.
    let mut failed: Option<Size> = None;
    let mut broken = false;
    for size in sizes {
        if let Some(smaller) = failed {
            println!("| {size} | skipped ({smaller} not solved) | | | | | | | | | | |");
            continue;
        }
        let repeat = args
            .repeat
            .unwrap_or(if size.cells() <= SMALL { 3 } else { 1 });
        match measure(size, repeat, args) {
            Ok(runs) => {
                if !runs.iter().all(|r| r.solved) {
                    failed = Some(size);
                }
                broken |= !runs.iter().all(|r| r.verified);
                println!("{}", row(size, &runs));
            }
            Err(e) => {
                eprintln!("scale: {size}: {e}");
                println!("| {size} | error | | | | | | | | | | |");
                failed = Some(size);
                broken = true;
            }
        }
    }
    if broken {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// `repeat` runs of `size`, each in a child process; stops at the first
/// run that is not solved.
fn measure(size: Size, repeat: usize, args: &Args) -> Result<Vec<Run>, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this binary: {e}"))?;
    let mut runs = Vec::new();
    for i in 0..repeat {
        eprintln!("scale: {size}: run {} of {repeat}", i + 1);
        let output = Command::new(&exe)
            .args(["--one", &size.to_string()])
            .args(["--time-limit", &args.time_limit.to_string()])
            .args(["--memory-limit", &args.memory_limit.to_string()])
            .args(["--evaluate", &args.evaluate.to_string()])
            .stderr(std::process::Stdio::inherit())
            .output()
            .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
        let stdout = String::from_utf8_lossy(&output.stdout);
        let run = stdout.lines().find_map(Run::parse).ok_or(format!(
            "the run ended ({}) without a result",
            output.status
        ))?;
        let solved = run.solved;
        runs.push(run);
        if !solved {
            break;
        }
    }
    if runs.windows(2).any(|w| w[0].expanded != w[1].expanded) {
        eprintln!("scale: {size}: runs differ in nodes expanded (a limit cut one short?)");
    }
    Ok(runs)
}

/// The table row of `runs` (at least one): median times, the last run's
/// status, makespan and nodes, the largest memory peaks.
fn row(size: Size, runs: &[Run]) -> String {
    let last = runs.last().expect("at least one run");
    let seconds = median(runs.iter().map(|r| r.seconds).collect());
    let scheduling = median(runs.iter().map(|r| r.scheduling).collect());
    let memory_peak = runs.iter().map(|r| r.memory_peak).max().unwrap_or(0);
    let rss = runs.iter().map(|r| r.rss).max().flatten();
    let bound_seconds = median(runs.iter().map(|r| r.bound_seconds).collect());
    format!(
        "| {size} | {} | {} | {seconds:.3} | {scheduling:.3} | {} | {} | {} | {} | {} | {:.1} | {bound_seconds:.4} |",
        last.status,
        last.makespan.map_or("-".to_string(), |m| format!("{m:.1}")),
        last.expanded,
        last.generated,
        last.evaluated,
        bytes_text(memory_peak),
        rss.map_or("n/a".to_string(), bytes_text),
        last.bound,
    )
}

//! The optimality-gap benchmark (issue 13): on generated instances of the
//! published benchmark form (`mrta`: 3 robots with 0/1 skills, 8 tasks, a
//! return depot), the exact solver's optimum against ITAGS alone and ITAGS
//! with `--improve`, and the lower bound (`stats.lower_bound`,
//! [`itags::schedule::lower_bound`]) against the optimum. Prints one
//! Markdown table and the bound's ratios.
//!
//! ```text
//! cargo bench -p itags --bench gap -- [--count N] [--improve SECONDS] [--alpha A] [--bound-only]
//!                                   [--precedence N] [--no-return-depot]
//! ```
//!
//! Defaults: 100 instances (seeds 0 to 99), `--improve 1`, alpha 0.5.
//! `--bound-only` skips the ITAGS runs (the bound against the optimum
//! alone). `--precedence` and `--no-return-depot` change the instances
//! (defaults: 1 precedence pair, a return depot). Every solution is verified; the bench exits non-zero if one
//! fails, if the exact solver does not prove an optimum within its 60 s
//! limit, or if a bound is above the optimum.

use std::process::ExitCode;
use std::time::Duration;

use itags::domain::mrta::Mrta;
use itags::schedule::lower_bound;
use itags::stats::median;
use itags::{Algorithm, Problem, SolveOptions, Solver, Status, verify};

struct Args {
    count: u64,
    improve: f64,
    alpha: f64,
    bench: bool,
    bound_only: bool,
    precedence: usize,
    return_depot: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        count: 100,
        improve: 1.0,
        alpha: 0.5,
        bench: false,
        bound_only: false,
        precedence: 1,
        return_depot: true,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--bench" => a.bench = true,
            "--bound-only" => a.bound_only = true,
            "--no-return-depot" => a.return_depot = false,
            "--precedence" => {
                a.precedence = value("--precedence")?
                    .parse()
                    .map_err(|e| format!("--precedence: {e}"))?
            }
            "--count" => {
                a.count = value("--count")?
                    .parse()
                    .map_err(|e| format!("--count: {e}"))?
            }
            "--improve" => {
                a.improve = value("--improve")?
                    .parse()
                    .map_err(|e| format!("--improve: {e}"))?
            }
            "--alpha" => {
                a.alpha = value("--alpha")?
                    .parse()
                    .map_err(|e| format!("--alpha: {e}"))?
            }
            other if other.starts_with('-') => return Err(format!("unknown option {other}")),
            _ => {} // a cargo bench filter
        }
    }
    if !(a.improve > 0.0 && a.improve.is_finite()) {
        return Err("--improve: give seconds, above 0".to_string());
    }
    Ok(a)
}

/// Gaps (makespan over the optimum, minus 1) of one configuration.
#[derive(Default)]
struct Gaps(Vec<f64>);

impl Gaps {
    fn row(&self, name: &str) -> String {
        let g = &self.0;
        let mean = g.iter().sum::<f64>() / g.len().max(1) as f64;
        let worst = g.iter().copied().fold(0.0, f64::max);
        let optimal = g.iter().filter(|&&x| x <= 1e-9).count();
        format!(
            "| {name} | {:.2} % | {:.2} % | {:.1} % | {optimal} of {} |",
            100.0 * mean,
            100.0 * median(g.clone()),
            100.0 * worst,
            g.len()
        )
    }
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("gap: {e}");
            return ExitCode::from(2);
        }
    };
    if !args.bench {
        return ExitCode::SUCCESS; // `cargo test --benches`: nothing to time
    }
    let generator = Mrta {
        return_depot: args.return_depot,
        precedence: args.precedence,
        ..Mrta::default()
    };
    let (mut plain, mut improved) = (Gaps::default(), Gaps::default());
    let mut exact_seconds = Vec::new();
    let mut ratios = Vec::new();
    let mut failed = false;
    for seed in 0..args.count {
        let (problem, _) = Problem::from_file(&generator.generate(seed), None).expect("valid");
        let base = SolveOptions {
            alpha: args.alpha,
            ..SolveOptions::from_problem(&problem)
        };
        let run = |options: SolveOptions| {
            let o = Solver::new(&problem, options).solve();
            let ok = o.status == Status::Solved && verify(&problem, &o.solution).is_empty();
            (o, ok)
        };
        let (exact, ok) = run(SolveOptions {
            algorithm: Algorithm::Exact,
            time_limit: Some(Duration::from_secs(60)),
            ..base.clone()
        });
        let proven = exact.stats.exact.as_ref().is_some_and(|e| e.proven_optimal);
        if !ok || !proven {
            eprintln!("gap: seed {seed}: exact {} (proven {proven})", exact.status);
            failed = true;
            continue;
        }
        exact_seconds.push(exact.stats.seconds);
        let optimum = exact.solution.makespan.unwrap_or(f64::NAN);
        let bound = lower_bound(&problem);
        if bound > optimum * (1.0 + 1e-9) {
            eprintln!("gap: seed {seed}: lower bound {bound} above the optimum {optimum}");
            failed = true;
        }
        ratios.push(bound / optimum);
        if args.bound_only {
            continue;
        }
        for (gaps, improve) in [(&mut plain, None), (&mut improved, Some(args.improve))] {
            let (o, ok) = run(SolveOptions {
                improve: improve.map(Duration::from_secs_f64),
                ..base.clone()
            });
            if !ok {
                eprintln!("gap: seed {seed}: itags {} or unverified", o.status);
                failed = true;
                continue;
            }
            gaps.0
                .push(o.solution.makespan.unwrap_or(f64::NAN) / optimum - 1.0);
        }
    }
    println!(
        "mrta, 3 robots x 8 tasks, {} precedence pairs{}, {} instances, alpha {}; exact: median {:.3} s, slowest {:.3} s",
        args.precedence,
        if args.return_depot {
            ", return depot"
        } else {
            ""
        },
        args.count,
        args.alpha,
        median(exact_seconds.clone()),
        exact_seconds.iter().copied().fold(0.0, f64::max)
    );
    println!();
    if !args.bound_only {
        println!("| | mean gap | median gap | worst gap | optimal |");
        println!("|---|---|---|---|---|");
        println!("{}", plain.row("ITAGS"));
        println!("{}", improved.row(&format!("--improve {}", args.improve)));
        println!();
    }
    println!(
        "lower bound / optimum: mean {:.3}, median {:.3}, worst {:.3}, best {:.6}, {} instances",
        ratios.iter().sum::<f64>() / ratios.len().max(1) as f64,
        median(ratios.clone()),
        ratios.iter().copied().fold(f64::INFINITY, f64::min),
        ratios.iter().copied().fold(0.0, f64::max),
        ratios.len()
    );
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

//! The `itags` command: a thin shell over the library. Parse arguments, read
//! files, call the library, print.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use itags::problem::{render, Problem};

/// Exit status when every input was fine.
const EXIT_OK: u8 = 0;
/// Exit status when some input was invalid.
const EXIT_INVALID: u8 = 1;

#[derive(Parser)]
#[command(
    name = "itags",
    version,
    about = "Trait-based task allocation and scheduling for heterogeneous robot teams (ITAGS)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check problem files: print a summary of each valid one and every error
    /// of an invalid one. Exit status 0 only when all are valid.
    Validate {
        /// Problem files (`itags-problem/1` JSON).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Do not print warnings.
        #[arg(short, long)]
        quiet: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Validate { files, quiet } => validate(&files, quiet),
    }
}

fn validate(files: &[PathBuf], quiet: bool) -> ExitCode {
    let mut all_valid = true;
    for path in files {
        let name = path.display().to_string();
        match Problem::load(path) {
            Ok((problem, warnings)) => {
                println!("{name}: ok: {}", problem.summary());
                if !quiet {
                    print!("{}", render(&warnings, Some(&name)));
                }
            }
            Err(report) => {
                all_valid = false;
                let errors: Vec<_> = report.errors().cloned().collect();
                let warnings: Vec<_> = report.warnings().cloned().collect();
                print!("{}", render(&errors, Some(&name)));
                if !quiet {
                    print!("{}", render(&warnings, Some(&name)));
                }
                println!(
                    "{name}: invalid: {} error{}, {} warning{}",
                    errors.len(),
                    if errors.len() == 1 { "" } else { "s" },
                    warnings.len(),
                    if warnings.len() == 1 { "" } else { "s" },
                );
            }
        }
    }
    ExitCode::from(if all_valid { EXIT_OK } else { EXIT_INVALID })
}

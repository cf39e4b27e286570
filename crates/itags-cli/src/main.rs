//! The `itags` command: a thin shell over the library. Parse arguments, read
//! files, call the library, print.

/// `eprintln!` that cannot panic: a closed standard error (`2>&1 | head`)
/// must not stop a run before it writes its output file.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// `eprint!` that cannot panic (see [`say!`]).
macro_rules! say_raw {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stderr(), $($arg)*);
    }};
}

mod common;
mod experiment;
mod generate;
mod import;
mod path;
mod render;
mod schedule;
mod signal;
mod solve;
mod validate;
mod verify;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use itags::experiment::{RunLimits, Suite};
use itags::solve::{Algorithm, PlannerKind};

#[derive(Parser)]
#[command(
    name = "itags",
    version,
    about = "Trait-based task allocation and scheduling for heterogeneous robot teams (ITAGS)",
    after_help = "Outputs: -o/--output FILE names a file a command writes, --out-dir DIR a folder."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The largest file read (a problem, solution, allocation, map or
    /// results file), e.g. 4GiB: a larger one, or a device or pipe that
    /// gives more, is refused before it fills the memory.
    #[arg(long, global = true, default_value = "1GiB", value_parser = itags::solve::parse_bytes)]
    max_file_size: u64,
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
    /// Plan one motion: print the path's length and polyline as JSON.
    /// Exit status 0 with a path, 1 without one.
    Path {
        /// The problem file whose map and species to use.
        problem: PathBuf,
        /// Species name.
        #[arg(long)]
        species: String,
        /// Start: `X,Y` or a place name.
        #[arg(long, allow_hyphen_values = true)]
        from: String,
        /// Goal: `X,Y` or a place name.
        #[arg(long, allow_hyphen_values = true)]
        to: String,
        /// lazy-prm, visibility or straight (default: the problem's solver
        /// options, else visibility).
        #[arg(long)]
        planner: Option<PlannerKind>,
        /// Seed of sampling planners (default: the problem's, else 0).
        #[arg(long, allow_negative_numbers = true)]
        seed: Option<u64>,
    },
    /// Schedule a given allocation: print an itags-solution/1 file with the
    /// task times, robot legs and paths. Exit status 0 when solved, 1 when
    /// the allocation has no schedule (the file then says why).
    Schedule {
        /// The problem file.
        problem: PathBuf,
        /// A JSON object from task name to the names of its robots.
        #[arg(long)]
        allocation: PathBuf,
        /// lazy-prm, visibility or straight (default: the problem's solver
        /// options, else visibility).
        #[arg(long)]
        planner: Option<PlannerKind>,
        /// Seed of sampling planners (default: the problem's, else 0).
        #[arg(long, allow_negative_numbers = true)]
        seed: Option<u64>,
        /// Write the solution here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Find an allocation, schedule and paths: the main job. Prints the
    /// solution file (stdout or -o) and a summary on stderr. Exit status 0
    /// when solved, 1 on bad input or when infeasible, 3 when a limit ended
    /// the run first, 4 when a baseline ended with tasks incomplete.
    Solve(SolveArgs),
    /// Generate problems: `icra2021` (the paper's emergency-response domain),
    /// `emergency` (a richer one: fire trucks, ambulances, cranes, drones;
    /// fires, survivors, medicine, damaged buildings) or `mrta` (a small
    /// benchmark of 0/1 skills on an open grid). Deterministic for a seed;
    /// every problem is valid. See docs/domains.md.
    Generate(GenerateArgs),
    /// Run an experiment suite over a folder of problems: one JSON line per
    /// (problem, configuration) in the results file. Runs already in the
    /// file are skipped, so an interrupted experiment resumes. `experiment
    /// merge FILE... -o OUT` merges results files (the shards of one
    /// experiment) into one.
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Experiment {
        #[command(subcommand)]
        action: Option<ExperimentAction>,
        /// alpha (ITAGS with alpha 0, 0.25, 0.5, 0.75, 1), sequential (ITAGS
        /// alpha 0.5 and ITAGS_S), baselines (ITAGS alpha 0.5, CFLA2 and
        /// CCF), or custom (only the --config ones).
        #[arg(required = true)]
        suite: Option<Suite>,
        /// Folder of problem files (*.json).
        #[arg(long, required = true)]
        problems: Option<PathBuf>,
        /// The results file (JSON lines), appended to.
        #[arg(short, long, alias = "out", required = true)]
        output: Option<PathBuf>,
        /// Extra configurations, `itags:ALPHA`, `sequential`, `cfla`, `cfla2`
        /// or `ccf`; repeatable.
        #[arg(long)]
        config: Vec<String>,
        /// Wall-time limit of each run, seconds.
        #[arg(long, allow_negative_numbers = true, default_value = "60", value_parser = common::positive_seconds)]
        time_limit: f64,
        /// Open-list limit of each run, nodes.
        #[arg(long, allow_negative_numbers = true, default_value_t = 2_000_000, value_parser = at_least_one::<u64>)]
        open_limit: u64,
        /// Memory limit of each run (what its search holds), e.g. 2GiB.
        #[arg(long, allow_negative_numbers = true, default_value = "2GiB", value_parser = itags::solve::parse_bytes)]
        memory_limit: u64,
        /// Runs at a time (each run also schedules in parallel); at most
        /// the runs to do and the machine's cores.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1, value_parser = at_least_one::<usize>)]
        jobs: usize,
        /// Seed of every run.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
        seed: u64,
        /// Keep improving each first solution for this many seconds
        /// (within --time-limit).
        #[arg(long, allow_negative_numbers = true, value_parser = common::positive_seconds)]
        improve: Option<f64>,
        /// Run only shard K of N (`K/N`): a deterministic share of the
        /// (problem, configuration) runs, balanced by problem size; the N
        /// shards together are the whole experiment.
        #[arg(long, value_parser = itags::experiment::parse_shard)]
        shard: Option<(usize, usize)>,
        /// When standard error is not a terminal (nohup, a cluster job):
        /// seconds between progress lines.
        #[arg(long, default_value = "10", value_parser = common::positive_seconds)]
        progress: f64,
        /// Write (and do not run) a Slurm job array for this experiment to
        /// this folder: array.sbatch (one task per shard), merge.sbatch
        /// (their results into -o), submit.sh (both). See docs/cluster.md.
        #[arg(long, conflicts_with = "shard")]
        slurm: Option<PathBuf>,
        /// With --slurm: the number of shards (array tasks).
        #[arg(long, default_value_t = 8, value_parser = at_least_one::<usize>, requires = "slurm")]
        shards: usize,
        /// With --slurm: how many array tasks may run at once (default: all).
        #[arg(long, value_parser = at_least_one::<usize>, requires = "slurm")]
        max_running: Option<usize>,
    },
    /// Tables of an experiment's results: solved % and tasks completed, and
    /// per metric the median, mean and median ratio to a baseline
    /// configuration, with Kruskal-Wallis and Dunn p-values; with --out-dir also
    /// report.md and the figures as SVG and PNG.
    Report {
        /// The results files (JSON lines) of `itags experiment`: one, or the
        /// shards of one experiment, merged (a record in two files is kept
        /// once; two different records of one run are refused).
        #[arg(required = true)]
        results: Vec<PathBuf>,
        /// The configuration others are compared with (default: itags-a0.5,
        /// else the file's first configuration).
        #[arg(long)]
        baseline: Option<String>,
        /// Also write report.md and the figures (SVG and PNG) to this folder.
        #[arg(long, alias = "out")]
        out_dir: Option<PathBuf>,
    },
    /// Draw a problem (and a solution: paths and a Gantt chart) as SVG or
    /// PNG.
    Render {
        /// The problem file.
        problem: PathBuf,
        /// A solution of it (optional).
        solution: Option<PathBuf>,
        /// The picture to write: .svg or .png.
        #[arg(short, long)]
        output: PathBuf,
        /// Pixels per SVG unit of a PNG (the SVG is 840 units wide).
        #[arg(long, allow_negative_numbers = true, default_value_t = 2.0)]
        scale: f32,
        /// Draw the solution even when `itags verify` rejects it (to see
        /// what is wrong with it).
        #[arg(long)]
        force: bool,
    },
    /// Read a problem written for another tool into an itags-problem/1
    /// file: `mrta`, the multi-robot task allocation benchmark form (see
    /// docs/domains.md), or `grstapse`, grstapse's ITAGS problem inputs
    /// (see docs/maps.md). Exit status 0 when the problem is valid.
    Import {
        /// The source format.
        #[arg(value_enum)]
        format: import::ImportFormat,
        /// The source file.
        file: PathBuf,
        /// Write the problem here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// grstapse: the trait names, one per entry of the trait vectors
        /// (default trait-0, trait-1, ...).
        #[arg(long, value_delimiter = ',')]
        traits: Option<Vec<String>>,
        /// grstapse: the folder map paths (`yaml_filepath`) are relative to
        /// (default: the file's folder, then each of its parents).
        #[arg(long)]
        root: Option<PathBuf>,
    },
    /// Check a solution against its problem, with code of its own: every
    /// rule of a schedule, the paths against the map, traits, the makespan.
    /// Prints each violation; exit status 0 only when there is none.
    Verify {
        /// The problem file.
        problem: PathBuf,
        /// The solution file (itags-solution/1).
        solution: PathBuf,
    },
}

/// What `itags experiment` does other than run a suite.
#[derive(Subcommand)]
enum ExperimentAction {
    /// Merge results files (the shards of one experiment, say) into one: a
    /// record found twice is kept once; two different records of one run
    /// are refused, naming both lines.
    Merge {
        /// The results files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The merged file to write (not one of the inputs).
        #[arg(short, long)]
        output: PathBuf,
    },
}

#[derive(clap::Args)]
pub struct SolveArgs {
    /// The problem file.
    problem: PathBuf,
    /// Weight of NSQ in TETAQ = (1 - alpha) APR + alpha NSQ, in [0, 1].
    #[arg(long, allow_negative_numbers = true, value_parser = share)]
    alpha: Option<f64>,
    /// itags (interleaved), sequential (ITAGS_S), exact (a proven optimum
    /// for small problems), or a baseline: cfla, cfla2, ccf.
    #[arg(long)]
    algorithm: Option<Algorithm>,
    /// lazy-prm, visibility or straight.
    #[arg(long)]
    planner: Option<PlannerKind>,
    /// Wall-time limit in seconds.
    #[arg(long, allow_negative_numbers = true, value_parser = common::positive_seconds)]
    time_limit: Option<f64>,
    /// Limit on expanded search nodes.
    #[arg(long, allow_negative_numbers = true, value_parser = at_least_one::<u64>)]
    node_limit: Option<u64>,
    /// Seconds per time step of the baselines (cfla, cfla2, ccf), 0.001
    /// to 1e9.
    #[arg(long, allow_negative_numbers = true, default_value = "1", value_parser = common::step)]
    step: f64,
    /// Limit on memory, e.g. 4GiB or 500MB: on what the search holds, and
    /// on the whole process's resident memory [default: 2GiB].
    #[arg(long, allow_negative_numbers = true, value_parser = itags::solve::parse_bytes)]
    memory_limit: Option<u64>,
    /// Which children ITAGS schedules as it generates them: all (the
    /// paper's algorithm), or the best N by an estimate from their
    /// parent's schedule, the others when they are popped.
    #[arg(long, default_value_t = itags::solve::Evaluate::DEFAULT)]
    evaluate: itags::solve::Evaluate,
    /// After the first solution, keep improving it for this many seconds
    /// (within --time-limit) by a large neighbourhood search over
    /// allocation and order (itags, sequential).
    #[arg(long, allow_negative_numbers = true, value_parser = common::positive_seconds)]
    improve: Option<f64>,
    /// Seed of every random choice.
    #[arg(long, allow_negative_numbers = true)]
    seed: Option<u64>,
    /// Never start the greedy dive that gives ITAGS an answer when its
    /// search goes long without one: the paper's algorithm alone.
    #[arg(long)]
    no_dive: bool,
    /// Write the solution here instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct GenerateArgs {
    /// The domain: icra2021, emergency or mrta.
    domain: itags::domain::Domain,
    /// How many problems.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1, value_parser = at_least_one::<u64>)]
    count: u64,
    /// Seed of the first problem; the others take the next seeds (after
    /// 18446744073709551615 comes 0).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
    seed: u64,
    /// Robots per problem, `N` or `LO..HI` (default 6..12; mrta 3).
    #[arg(long)]
    robots: Option<String>,
    /// Tasks per problem, `N` or `LO..HI` (default 12..45; mrta 8, not
    /// counting its end-depot task).
    #[arg(long)]
    tasks: Option<String>,
    /// The map: blocks (random buildings, as the paper's; the default),
    /// city (a street grid), or PATH.gml, a RoboCup Rescue map with its
    /// scenario.xml beside it (refuges become hospitals, civilians
    /// survivors, agents robot starts). Problems refer to the map file by a
    /// path relative to where they are written. Not for mrta,
    /// whose map is an open grid.
    #[arg(long)]
    map: Option<String>,
    /// Multiplies a RoboCup map's coordinates (0.001 for millimetres).
    #[arg(long, allow_negative_numbers = true)]
    scale: Option<f64>,
    /// icra2021 only: the share of survivors put on roofs, where only
    /// aerial robots reach them (default 0, the paper's generator).
    #[arg(long, allow_negative_numbers = true, value_parser = share)]
    roof_survivors: Option<f64>,
    /// mrta only: the number of skills (default 3).
    #[arg(long, allow_negative_numbers = true, value_parser = at_least_one::<u64>)]
    skills: Option<u64>,
    /// mrta only: random precedence pairs between the tasks, acyclic
    /// (default 1; fewer when the tasks have fewer pairs).
    #[arg(long, allow_negative_numbers = true)]
    precedence: Option<u64>,
    /// mrta only: the robots must end at a second depot, an `end-depot`
    /// task after all others that every robot attends.
    #[arg(long)]
    return_depot: bool,
    /// Folder for the files, `<domain>-<seed>.json` (created if missing).
    #[arg(long, alias = "out", conflicts_with = "output")]
    out_dir: Option<PathBuf>,
    /// Write the one problem (--count 1) to this file instead of standard
    /// output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// A whole number, at least 1 (a clap value parser).
fn at_least_one<T: std::str::FromStr + From<u8> + PartialOrd>(text: &str) -> Result<T, String> {
    match text.parse::<T>() {
        Ok(n) if n >= T::from(1) => Ok(n),
        _ => Err(format!("{text:?} is not a whole number of at least 1")),
    }
}

/// A number in [0, 1] (a clap value parser).
fn share(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if (0.0..=1.0).contains(&x) => Ok(x),
        _ => Err(format!("{text:?} is not a share between 0 and 1")),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version into a file or pipe: written as every other
        // output, each error checked (clap's own printing ignores them).
        Err(e) if !e.use_stderr() && !std::io::IsTerminal::is_terminal(&std::io::stdout()) => {
            return match common::print(&e.render().to_string()) {
                Ok(()) => ExitCode::from(common::EXIT_OK),
                Err(w) => w.exit(),
            };
        }
        Err(e) => e.exit(),
    };
    let max_file_size = cli.max_file_size;
    // A run held to a memory limit reads no file larger than it either (a
    // device such as /dev/zero would otherwise fill the cap first).
    let memory = match &cli.command {
        Command::Solve(args) => args.memory_limit,
        _ => None,
    };
    itags::files::set_max_file_size(memory.map_or(max_file_size, |m| m.min(max_file_size)));
    // `solve` and `experiment` answer signals their own way.
    if !matches!(
        cli.command,
        Command::Solve(_) | Command::Experiment { action: None, .. }
    ) {
        signal::exit_on_interrupt();
    }
    match cli.command {
        Command::Validate { files, quiet } => validate::validate(&files, quiet),
        Command::Path {
            problem,
            species,
            from,
            to,
            planner,
            seed,
        } => path::path(&problem, &species, &from, &to, planner, seed),
        Command::Schedule {
            problem,
            allocation,
            planner,
            seed,
            output,
        } => schedule::schedule(&problem, &allocation, planner, seed, output.as_deref()),
        Command::Verify { problem, solution } => verify::verify(&problem, &solution),
        Command::Render {
            problem,
            solution,
            output,
            scale,
            force,
        } => render::render_picture(&problem, solution.as_deref(), &output, scale, force),
        Command::Report {
            results,
            baseline,
            out_dir,
        } => experiment::report(&results, baseline.as_deref(), out_dir.as_deref()),
        Command::Experiment {
            action: Some(ExperimentAction::Merge { files, output }),
            ..
        } => experiment::merge(&files, &output),
        command @ Command::Experiment { action: None, .. } => {
            run_experiment(command, max_file_size)
        }
        Command::Generate(args) => generate::generate(&args),
        Command::Import {
            format,
            file,
            output,
            traits,
            root,
        } => import::import(
            format,
            &file,
            output.as_deref(),
            &import::GrstapseArgs { traits, root },
        ),
        Command::Solve(args) => solve::solve(&args),
    }
}

/// `itags experiment` with a suite: its plan from the flags, then the runs
/// (or the Slurm scripts).
fn run_experiment(command: Command, max_file_size: u64) -> ExitCode {
    let Command::Experiment {
        action: None,
        suite: Some(suite),
        problems: Some(problems),
        output: Some(output),
        config,
        time_limit,
        open_limit,
        memory_limit,
        jobs,
        seed,
        improve,
        shard,
        progress,
        slurm,
        shards,
        max_running,
    } = command
    else {
        // clap asks for these; this is only what a missing one would say.
        return common::usage("experiment needs a suite, --problems DIR and -o FILE");
    };
    let mut extra = Vec::new();
    for c in &config {
        match itags::experiment::Config::parse(c) {
            Ok(c) => extra.push(c),
            Err(e) => return common::usage(&e.to_string()),
        }
    }
    let limits = RunLimits {
        time: std::time::Duration::from_secs_f64(time_limit),
        open: open_limit,
        memory: Some(memory_limit),
        improve: improve.map(std::time::Duration::from_secs_f64),
    };
    let plan = itags::experiment::Plan::new(suite, extra, &problems, (limits, seed, jobs), shard);
    let how = experiment::Running {
        out: output,
        progress: std::time::Duration::from_secs_f64(progress),
        cluster: slurm.map(|dir| itags::experiment::Cluster {
            dir,
            shards,
            max_running: max_running.unwrap_or(shards),
        }),
        max_file_size,
    };
    experiment::experiment(plan, &how)
}

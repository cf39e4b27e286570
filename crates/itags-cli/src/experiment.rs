//! `itags experiment` and `itags report`.

use std::path::PathBuf;
use std::process::ExitCode;

use itags::experiment::{Cluster, Config, Differs, Plan, PlanError, SharedWarning, run};

use crate::common::*;

/// How `itags experiment` runs its plan: where the results go, how often it
/// says how far it is, and, with `--slurm`, the job array it writes instead.
pub struct Running {
    /// The results file.
    pub out: PathBuf,
    /// Seconds between progress lines where no bar can be drawn.
    pub progress: std::time::Duration,
    /// `--slurm`: the job array's folder and cut.
    pub cluster: Option<Cluster>,
    /// `--max-file-size`, passed on to the shards.
    pub max_file_size: u64,
}

pub fn experiment(plan: Result<(Plan, Vec<SharedWarning>), PlanError>, how: &Running) -> ExitCode {
    let out = how.out.as_path();
    let plan = match plan {
        Ok((plan, warnings)) => {
            for w in &warnings {
                let others = match w.files {
                    1 => String::new(),
                    n => format!(" (and {} more files)", n - 1),
                };
                say!("{}{others}: {}", w.first.display(), w.text);
            }
            plan
        }
        Err(PlanError::NoConfiguration) => {
            return usage("no configuration: give a suite or --config");
        }
        Err(PlanError::Invalid { file, report }) => {
            say_raw!("{}", report.render(Some(&file.display().to_string())));
            return fail(format!("{} is not a valid problem", file.display()));
        }
        Err(e) => return fail(e.to_string()),
    };
    if let Some(cluster) = &how.cluster {
        return write_slurm(&plan, cluster, out, (how.progress, how.max_file_size));
    }
    let records = match resume(out) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    // A run is skipped when the file has it with the same options; one with
    // other options is not silently mixed in.
    let todo = match plan.todo(&records) {
        Ok(todo) => todo,
        Err(Differs(differ)) => {
            return usage(&format!(
                "{} runs in {} ran with other options ({}{}); write to another results file (-o), \
                 or remove those records to run them again",
                differ.len(),
                out.display(),
                differ[0],
                if differ.len() > 1 { ", ..." } else { "" }
            ));
        }
    };
    say!(
        "{} problems x {} configurations{}: {} runs to do, {} already in {}",
        plan.problems.len(),
        plan.configs.len(),
        plan.shard.map_or(String::new(), |(k, n)| format!(
            ", shard {} of {n} ({} runs)",
            k + 1,
            todo.share
        )),
        todo.runs.len(),
        todo.done,
        out.display()
    );
    run_all(&plan, &todo.runs, out, how.progress)
}

/// Carries out `runs` of `plan` on a pool of `plan.jobs` threads, each
/// record appended whole to `out`; a bar on a terminal, progress lines
/// elsewhere; on a signal, says how many were saved and exits 130.
fn run_all(
    plan: &Plan,
    runs: &[(usize, &Config)],
    out: &std::path::Path,
    progress: std::time::Duration,
) -> ExitCode {
    use rayon::prelude::*;
    let file = match std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(out)
    {
        Ok(f) => std::sync::Arc::new(std::sync::Mutex::new(f)),
        Err(e) => return fail(format!("cannot open {}: {e}", out.display())),
    };
    let total = runs.len();
    let count = std::sync::Arc::new(Count::default());
    // Ctrl-C or a termination signal: once no record is being written, say
    // how many runs were saved, and stop (status 130).
    let (f, c, name) = (file.clone(), count.clone(), out.display().to_string());
    let _ = ctrlc::set_handler(move || {
        let _writing = f.lock();
        let done = c.done.load(std::sync::atomic::Ordering::SeqCst);
        say!("interrupted: {done} of {total} runs saved in {name}; the same command resumes");
        std::process::exit(130);
    });
    let jobs = capped_jobs(plan.jobs, total);
    let clock = std::time::Instant::now();
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(jobs).build() {
        Ok(p) => p,
        Err(e) => return fail(format!("cannot start {jobs} jobs: {e}")),
    };
    // Drawn only when stderr is a terminal.
    let bar = indicatif::ProgressBar::new(total as u64).with_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs, {elapsed} elapsed, about {eta} to go",
        )
        .expect("the template is valid"),
    );
    let failed: Vec<String> = std::thread::scope(|s| {
        // A line every `progress` where no bar can be drawn.
        if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            s.spawn(|| count.log(total, clock, progress));
        }
        let failed = pool.install(|| {
            runs.par_iter()
                .filter_map(|&(i, config)| {
                    let (name, problem) = &plan.problems[i];
                    let record = run(name, problem, config, (plan.limits, plan.seed), None);
                    let written = {
                        let mut f = file.lock().expect("writers never panic");
                        // Counted under the lock, so that an interrupt
                        // reports what is in the file.
                        count.add(record.status == itags::solve::Status::Solved);
                        record.append_to(&mut *f)
                    };
                    bar.inc(1);
                    written
                        .err()
                        .map(|e| format!("cannot write {}: {e}", out.display()))
                })
                .collect()
        });
        count.finish();
        failed
    });
    bar.finish_and_clear();
    say!(
        "{total} runs done in {:.1} s",
        clock.elapsed().as_secs_f64()
    );
    match failed.into_iter().next() {
        Some(e) => fail(e),
        None => ExitCode::from(EXIT_OK),
    }
}

/// `--jobs` held to the runs to do and to the threads the machine runs at
/// once ([`std::thread::available_parallelism`]), saying so when it is cut:
/// a thread more has nothing to do, or steals wall time from the runs'
/// time limits (and ten thousand threads, each scheduling in parallel in
/// the same pool, never got through four runs).
fn capped_jobs(jobs: usize, runs: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let capped = jobs.min(runs).min(cores).max(1);
    if capped < jobs {
        let why = if capped == runs.max(1) && runs <= cores {
            format!("the {runs} runs to do")
        } else {
            format!("the {cores} threads this machine runs at once")
        };
        say!("--jobs {jobs}: running {capped} at a time ({why})");
    }
    capped
}

/// Writes the Slurm scripts of `plan` on `cluster` and says how to submit
/// them.
fn write_slurm(
    plan: &Plan,
    cluster: &Cluster,
    out: &std::path::Path,
    passed_on: (std::time::Duration, u64),
) -> ExitCode {
    let itags = std::env::current_exe()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| "itags".to_string());
    let slurm = plan.slurm(cluster, itags, out, passed_on);
    let shards = slurm.shards;
    for sub in ["results", "logs"] {
        if let Err(e) = std::fs::create_dir_all(cluster.dir.join(sub)) {
            return fail(format!(
                "cannot create {}: {e}",
                cluster.dir.join(sub).display()
            ));
        }
    }
    for (name, text) in slurm.scripts() {
        let path = cluster.dir.join(name);
        if let Err(e) = write_file(&path, text.as_bytes()) {
            return fail(e);
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755));
        }
    }
    say!(
        "wrote a Slurm job array to {}: {shards} shards of at most {} runs ({} runs in all), \
         each asking for {} s and {} MiB; submit it with {}/submit.sh",
        cluster.dir.display(),
        slurm.runs_per_shard,
        plan.runs().len(),
        slurm.task_time().as_secs(),
        slurm.task_memory_mib(),
        cluster.dir.display()
    );
    ExitCode::from(EXIT_OK)
}

/// `itags experiment merge FILE... -o OUT`.
pub fn merge(files: &[PathBuf], output: &std::path::Path) -> ExitCode {
    if let Some(same) = files.iter().find(|f| f.as_path() == output) {
        return usage(&format!(
            "{}: the merged file must not be one of the inputs",
            same.display()
        ));
    }
    let read = match read_all(files) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let mut text = Vec::new();
    for r in &read.records {
        if let Err(e) = r.append_to(&mut text) {
            return fail(e.to_string());
        }
    }
    if let Err(e) = write_file(output, &text) {
        return fail(e);
    }
    say!(
        "wrote {} records from {} files to {}",
        read.records.len(),
        files.len(),
        output.display()
    );
    ExitCode::from(EXIT_OK)
}

/// The records of `files` merged ([`itags::experiment::merge`]), each
/// damaged line reported.
fn read_all(files: &[PathBuf]) -> Result<itags::experiment::Results, String> {
    let mut texts = Vec::new();
    for path in files {
        match itags::files::read_text(path) {
            Ok(t) => texts.push((path.display().to_string(), t)),
            Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
        }
    }
    let named: Vec<(&str, &str)> = texts
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    let read = itags::experiment::merge(&named).map_err(|e| e.to_string())?;
    warn_damaged(&read.damaged);
    Ok(read)
}

/// Says of each damaged line that it is skipped.
fn warn_damaged(damaged: &[itags::experiment::Damaged]) {
    for d in damaged {
        say!(
            "{}:{}: warning: not a result record ({}); skipped",
            d.file,
            d.line,
            d.why
        );
    }
}

/// The configuration a report compares with unless told otherwise.
const DEFAULT_BASELINE: &str = "itags-a0.5";

pub fn report(
    results: &[PathBuf],
    baseline: Option<&str>,
    out: Option<&std::path::Path>,
) -> ExitCode {
    let read = match read_all(results) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let records = read.records;
    let named = results
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ");
    if records.is_empty() {
        return fail(format!("{named} holds no result records"));
    }
    let has = |c: &str| records.iter().any(|r| r.config == c);
    let baseline = match baseline {
        Some(b) if has(b) => b.to_string(),
        None if has(DEFAULT_BASELINE) => DEFAULT_BASELINE.to_string(),
        None => {
            // Without the default (a custom experiment), its first one.
            let first = records[0].config.clone();
            say!(
                "{named} has no {DEFAULT_BASELINE}: comparing with {first} (choose with --baseline)"
            );
            first
        }
        Some(b) => {
            let mut have: Vec<&str> = records.iter().map(|r| r.config.as_str()).collect();
            have.sort_unstable();
            have.dedup();
            return usage(&format!(
                "no run of the baseline configuration \"{b}\" in {named}; it has {}: choose one with --baseline",
                have.join(", ")
            ));
        }
    };
    let baseline = baseline.as_str();
    let text = itags::experiment::report(&records, baseline);
    if let Err(e) = print(&text) {
        return e.exit();
    }
    if let Some(dir) = out {
        if let Err(e) = std::fs::create_dir_all(dir) {
            return fail(format!("cannot create {}: {e}", dir.display()));
        }
        let mut written = vec![dir.join("report.md")];
        if let Err(e) = write_file(&written[0], text.as_bytes()) {
            return fail(e);
        }
        let mut rasteriser = None;
        for figure in itags::experiment::figures(&records, baseline) {
            for ext in ["svg", "png"] {
                let path = dir.join(format!("{}.{ext}", figure.name));
                if let Err(e) = write_picture(&figure.svg, &path, 2.0, &mut rasteriser) {
                    return fail(e);
                }
                written.push(path);
            }
        }
        say!("wrote {} files to {}", written.len(), dir.display());
    }
    ExitCode::from(EXIT_OK)
}

/// The records of the results file `out` (none when it does not exist). A
/// damaged last line (a run cut short as it wrote) is moved to
/// `out.damaged`, with a warning, so that its run is done again; other
/// damaged lines are reported and skipped.
fn resume(out: &std::path::Path) -> Result<Vec<itags::experiment::Record>, String> {
    let text = match itags::files::read_text(out) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("cannot read {}: {e}", out.display())),
    };
    let results = itags::experiment::read_results(&out.display().to_string(), &text);
    warn_damaged(&results.damaged);
    let mut keep = text[..results.whole].to_string();
    if results.whole < text.len() {
        let mut aside = out.as_os_str().to_owned();
        aside.push(".damaged");
        let aside = std::path::PathBuf::from(aside);
        let mut torn = text[results.whole..].to_string();
        if !torn.ends_with('\n') {
            torn.push('\n');
        }
        append(&aside, &torn)?;
        say!(
            "{}: warning: its last line was cut short; moved it to {}, and its run is done again",
            out.display(),
            aside.display()
        );
    }
    if !keep.is_empty() && !keep.ends_with('\n') {
        keep.push('\n');
    }
    if keep != text {
        write_file(out, keep.as_bytes())?;
    }
    Ok(results.records)
}

/// Appends `text` to `path` (created if missing).
fn append(path: &std::path::Path, text: &str) -> Result<(), String> {
    use std::io::Write;
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Runs done so far, for the progress lines.
#[derive(Default)]
struct Count {
    done: std::sync::atomic::AtomicUsize,
    unsolved: std::sync::atomic::AtomicUsize,
    finished: std::sync::atomic::AtomicBool,
}

impl Count {
    fn add(&self, solved: bool) {
        use std::sync::atomic::Ordering::Relaxed;
        self.done.fetch_add(1, Relaxed);
        if !solved {
            self.unsolved.fetch_add(1, Relaxed);
        }
    }

    fn finish(&self) {
        self.finished
            .store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Prints a progress line every `every` until [`Count::finish`].
    fn log(&self, total: usize, clock: std::time::Instant, every: std::time::Duration) {
        use std::sync::atomic::Ordering::Relaxed;
        let mut next = every;
        while !self.finished.load(Relaxed) {
            std::thread::sleep(std::time::Duration::from_millis(20).min(every));
            let elapsed = clock.elapsed();
            if elapsed < next {
                continue;
            }
            next = elapsed + every;
            let (done, unsolved) = (self.done.load(Relaxed), self.unsolved.load(Relaxed));
            let left = match done {
                0 => "unknown".to_string(),
                d => format!(
                    "about {:.0} s",
                    elapsed.as_secs_f64() / d as f64 * (total - d.min(total)) as f64
                ),
            };
            say!(
                "progress: {done}/{total} runs done ({unsolved} not solved), {:.0} s elapsed, {left} to go",
                elapsed.as_secs_f64()
            );
        }
    }
}

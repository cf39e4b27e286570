//! `itags experiment` and `itags report`.

use std::path::PathBuf;
use std::process::ExitCode;

use itags::experiment::{RunLimits, Suite};

use crate::common::*;

#[allow(clippy::too_many_arguments)]
pub fn experiment(
    suite: Suite,
    dir: &std::path::Path,
    out: &std::path::Path,
    extra: &[String],
    limits: RunLimits,
    jobs: usize,
    seed: u64,
) -> ExitCode {
    use itags::experiment::{run, Config, Record};
    use rayon::prelude::*;
    let mut configs = suite.configs();
    for c in extra {
        match Config::parse(c) {
            Ok(c) => configs.push(c),
            Err(e) => return usage(&e.to_string()),
        }
    }
    if configs.is_empty() {
        return usage("no configuration: give a suite or --config");
    }
    let mut files: Vec<PathBuf> = match std::fs::read_dir(dir) {
        Ok(entries) => entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect(),
        Err(e) => return fail(format!("cannot read {}: {e}", dir.display())),
    };
    files.sort();
    let mut problems = Vec::new();
    for f in &files {
        match load(f) {
            Some(p) => problems.push((
                f.file_stem()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .to_string(),
                p,
            )),
            None => return fail(format!("{} is not a valid problem", f.display())),
        }
    }
    // Runs already recorded are skipped.
    let done: std::collections::BTreeSet<(String, String)> = std::fs::read_to_string(out)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str::<Record>(l).ok())
        .map(|r| (r.problem, r.config))
        .collect();
    let runs: Vec<(usize, &Config)> = (0..problems.len())
        .flat_map(|i| configs.iter().map(move |c| (i, c)))
        .filter(|(i, c)| !done.contains(&(problems[*i].0.clone(), c.name.clone())))
        .collect();
    say!(
        "{} problems x {} configurations: {} runs to do, {} already in {}",
        problems.len(),
        configs.len(),
        runs.len(),
        done.len(),
        out.display()
    );
    let file = match std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(out)
    {
        Ok(f) => std::sync::Mutex::new(f),
        Err(e) => return fail(format!("cannot open {}: {e}", out.display())),
    };
    let clock = std::time::Instant::now();
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
    {
        Ok(p) => p,
        Err(e) => return fail(format!("cannot start {jobs} jobs: {e}")),
    };
    let total = runs.len();
    // Drawn only when stderr is a terminal.
    let bar = indicatif::ProgressBar::new(total as u64).with_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs, {elapsed} elapsed, about {eta} to go",
        )
        .expect("the template is valid"),
    );
    let failed: Vec<String> = pool.install(|| {
        runs.par_iter()
            .filter_map(|&(i, config)| {
                let (name, problem) = &problems[i];
                let record = run(name, problem, config, limits, seed);
                let written = record.append_to(&mut *file.lock().expect("writers never panic"));
                bar.inc(1);
                written
                    .err()
                    .map(|e| format!("cannot write {}: {e}", out.display()))
            })
            .collect()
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

pub fn report(
    results: &std::path::Path,
    baseline: &str,
    out: Option<&std::path::Path>,
) -> ExitCode {
    let text = match std::fs::read_to_string(results) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read {}: {e}", results.display())),
    };
    let mut records = Vec::new();
    for (i, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        match serde_json::from_str::<itags::experiment::Record>(line) {
            Ok(r) => records.push(r),
            Err(e) => {
                return fail(format!(
                    "{}:{}: not a result record: {e}",
                    results.display(),
                    i + 1
                ))
            }
        }
    }
    if !records.iter().any(|r| r.config == baseline) {
        return fail(format!(
            "no run of the baseline configuration \"{baseline}\" in {}",
            results.display()
        ));
    }
    let text = itags::experiment::report(&records, baseline);
    out_raw!("{text}");
    if let Some(dir) = out {
        if let Err(e) = std::fs::create_dir_all(dir) {
            return fail(format!("cannot create {}: {e}", dir.display()));
        }
        let mut written = vec![dir.join("report.md")];
        if let Err(e) = write_output(&text, Some(&written[0])) {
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

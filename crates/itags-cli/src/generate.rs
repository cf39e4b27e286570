//! `itags generate`: problem sets.

use std::process::ExitCode;

use itags::domain::Domain;
use itags::problem::{to_pretty_json, Problem};

use crate::common::*;

#[allow(clippy::too_many_arguments)]
pub fn generate(
    domain: Domain,
    count: u64,
    seed: u64,
    robots: Option<&str>,
    tasks: Option<&str>,
    map: &str,
    scale: Option<f64>,
    roof_survivors: Option<f64>,
    out: Option<&std::path::Path>,
) -> ExitCode {
    use itags::domain::{rebase_map_file, Generator, MapKind};
    let robots = match robots.map(|r| range(r, "robots")).transpose() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let tasks = match tasks.map(|t| range(t, "tasks")).transpose() {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let map = match MapKind::named(map, scale) {
        Ok(m) => m,
        Err(e) => return fail(format!("--map: {e}")),
    };
    let cause = if matches!(map, MapKind::Robocup(_)) {
        "does not fit the map (are its roads narrower than the robots? see --scale)"
    } else {
        "is invalid (a bug)"
    };
    let generator = match (Generator::new(domain, robots, tasks, map), roof_survivors) {
        (Generator::Icra2021(g), Some(share)) => {
            Generator::Icra2021(itags::domain::icra2021::Icra2021 {
                roof_survivors: share,
                ..g
            })
        }
        (_, Some(_)) => {
            return fail(format!(
                "--roof-survivors is for icra2021 only ({domain} has roof sites of its own)"
            ))
        }
        (g, None) => g,
    };
    if out.is_none() && count != 1 {
        return fail("give --out DIR to write more than one problem".to_string());
    }
    if let Some(dir) = out {
        if let Err(e) = std::fs::create_dir_all(dir) {
            return fail(format!("cannot create {}: {e}", dir.display()));
        }
    }
    for s in seed..seed + count {
        let mut file = generator.generate(s);
        // A map file is referred to from where the problem is written.
        if let Some(dir) = out {
            if let Err(e) = rebase_map_file(&mut file, dir) {
                return fail(format!(
                    "cannot refer to the map from {}: {e}",
                    dir.display()
                ));
            }
        }
        if let Err(report) = Problem::from_file(&file, out) {
            return fail(format!(
                "generated problem {s} {cause}:\n{}",
                report.render(None)
            ));
        }
        let text = to_pretty_json(&file);
        let target = out.map(|d| d.join(format!("{}.json", file.name)));
        if let Err(e) = write_output(&text, target.as_deref()) {
            return fail(e);
        }
        if let Some(t) = target {
            eprintln!("wrote {}", t.display());
        }
    }
    ExitCode::from(EXIT_OK)
}

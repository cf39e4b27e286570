//! `itags generate`: problem sets.

use std::process::ExitCode;

use itags::domain::{Domain, DomainOptions, Generator, MapKind, rebase_map_file};
use itags::problem::{Problem, to_pretty_json};

use crate::GenerateArgs;
use crate::common::*;

pub fn generate(args: &GenerateArgs) -> ExitCode {
    let (generator, cause) = match generator(args) {
        Ok(g) => g,
        Err(e) => return usage(&e),
    };
    let (count, seed) = (args.count, args.seed);
    if args.out_dir.is_none() && count != 1 {
        return usage("give --out-dir DIR to write more than one problem");
    }
    // The folder the problems are written to (map files are referred to
    // from there), if not standard output.
    let dir = match (&args.out_dir, &args.output) {
        (Some(d), _) => Some(d.clone()),
        (None, Some(f)) => Some(match f.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        }),
        (None, None) => None,
    };
    if let Some(dir) = &dir {
        if let Err(e) = std::fs::create_dir_all(dir) {
            return fail(format!("cannot create {}: {e}", dir.display()));
        }
    }
    // The seeds after the top one wrap around to 0: `seed..seed + count`
    // would overflow there (and was empty in a release build).
    for s in (0..count).map(|i| seed.wrapping_add(i)) {
        let mut file = generator.generate(s);
        if let Some(dir) = &dir {
            if let Err(e) = rebase_map_file(&mut file, dir) {
                return fail(format!(
                    "cannot refer to the map from {}: {e}",
                    dir.display()
                ));
            }
        }
        if let Err(report) = Problem::from_file(&file, dir.as_deref()) {
            return fail(format!(
                "generated problem {s} {cause}:\n{}",
                report.render(None)
            ));
        }
        let text = to_pretty_json(&file);
        let target = match (&args.out_dir, &args.output) {
            (Some(d), _) => Some(d.join(format!("{}.json", file.name))),
            (None, f) => f.clone(),
        };
        if let Err(e) = write_output(&text, target.as_deref()) {
            return e.exit();
        }
        if let Some(t) = target.filter(|t| !is_stdout(t)) {
            say!("wrote {}", t.display());
        }
    }
    ExitCode::from(EXIT_OK)
}

/// The generator the arguments ask for, and what an invalid problem of it
/// would mean.
fn generator(args: &GenerateArgs) -> Result<(Generator, &'static str), String> {
    let robots = args
        .robots
        .as_deref()
        .map(|r| range(r, "robots"))
        .transpose()?;
    let tasks = args
        .tasks
        .as_deref()
        .map(|t| range(t, "tasks"))
        .transpose()?;
    if args.domain == Domain::Mrta && (args.map.is_some() || args.scale.is_some()) {
        return Err(
            "--map and --scale are not for mrta: its map is an open 100 x 100 grid".to_string(),
        );
    }
    let map = MapKind::named(args.map.as_deref().unwrap_or("blocks"), args.scale)
        .map_err(|e| format!("--map: {e}"))?;
    let cause = if matches!(map, MapKind::Robocup(_)) {
        "does not fit the map (are its roads narrower than the robots? see --scale)"
    } else {
        "is invalid (a bug)"
    };
    let options = DomainOptions {
        roof_survivors: args.roof_survivors,
        skills: args.skills.map(count),
        precedence: args.precedence.map(count),
        return_depot: args.return_depot,
    };
    let generator = Generator::new(args.domain, robots, tasks, map)
        .with_options(&options)
        .map_err(|e| e.spelled(flag))?;
    generator.check().map_err(|e| e.to_string())?;
    Ok((generator, cause))
}

/// A count from the command line, as large as fits.
fn count(n: u64) -> usize {
    usize::try_from(n).unwrap_or(usize::MAX)
}

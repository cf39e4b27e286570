//! What the commands share: exit statuses, loading, writing, errors.

use std::process::ExitCode;

use itags::problem::Problem;
use itags::render::{PictureKind, Rasteriser};

/// Exit status when every input was fine.
pub const EXIT_OK: u8 = 0;

/// Exit status when some input was invalid, or there is no answer (no path).
pub const EXIT_INVALID: u8 = 1;

/// Exit status of a usage error: a flag out of range or that does not fit
/// the others (clap's convention, which its own errors use).
pub const EXIT_USAGE: u8 = 2;

/// Exit status when a limit ended a run before it found a solution.
pub const EXIT_LIMIT: u8 = 3;

/// Exit status when a baseline ended with tasks it could not complete.
pub const EXIT_INCOMPLETE: u8 = 4;

/// Prints an error about the command's input and gives the exit status.
pub fn fail(msg: String) -> ExitCode {
    say!("error: {msg}");
    ExitCode::from(EXIT_INVALID)
}

/// `path` made absolute (for scripts that run elsewhere), as text.
pub fn absolute(path: &std::path::Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

/// The flag of a library choice: `time_limit` is `--time-limit`.
pub fn flag(choice: &str) -> String {
    format!("--{}", choice.replace('_', "-"))
}

/// Prints a usage error and gives its exit status.
pub fn usage(msg: &str) -> ExitCode {
    say!("error: {msg}");
    ExitCode::from(EXIT_USAGE)
}

/// Loads a problem, printing its errors (and nothing else) when invalid.
pub fn load(path: &std::path::Path) -> Option<Problem> {
    match Problem::load(path) {
        Ok((problem, warnings)) => {
            // Every command that reads a problem says what is suspicious.
            say_raw!(
                "{}",
                itags::problem::render(&warnings, Some(&path.display().to_string()))
            );
            Some(problem)
        }
        Err(report) => {
            say_raw!("{}", report.render(Some(&path.display().to_string())));
            None
        }
    }
}

/// Whether an output path names standard output (`-o -`).
pub fn is_stdout(path: &std::path::Path) -> bool {
    path == std::path::Path::new("-")
}

/// Writes `text` to `output`, or to standard output when it is None or `-`.
pub fn write_output(text: &str, output: Option<&std::path::Path>) -> Result<(), String> {
    match output.filter(|p| !is_stdout(p)) {
        Some(path) => {
            std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
        }
        None => {
            out_raw!("{text}");
            Ok(())
        }
    }
}

/// A positive number of seconds, at most `ranges::SECONDS` (a clap value
/// parser).
pub fn positive_seconds(text: &str) -> Result<f64, String> {
    let parsed = text.parse::<f64>().map_err(|_| {
        format!(
            "{text:?} is not a number of seconds above 0 and at most {}",
            itags::problem::ranges::num(itags::problem::ranges::SECONDS)
        )
    })?;
    itags::problem::ranges::positive_seconds(parsed).map(|_| parsed)
}

/// Seconds per baseline step, within `ranges::STEP` (a clap value parser).
pub fn step(text: &str) -> Result<f64, String> {
    let parsed = text
        .parse::<f64>()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    itags::problem::ranges::step(parsed)
}

/// `N` or `LO..HI` (inclusive).
pub fn range(text: &str, what: &str) -> Result<std::ops::RangeInclusive<usize>, String> {
    let bad = || format!("--{what} {text:?}: give N or LO..HI, e.g. 6..12");
    let (lo, hi) = match text.split_once("..") {
        Some((a, b)) => (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        ),
        None => {
            let n = text.trim().parse().map_err(|_| bad())?;
            (n, n)
        }
    };
    if lo == 0 || lo > hi {
        return Err(bad());
    }
    Ok(lo..=hi)
}

/// Writes an SVG drawing to `path`, rasterised when it is a .png. The
/// rasteriser is made at the first PNG (it loads the system's fonts) and
/// kept for the next ones; a machine without fonts is warned about then.
pub fn write_picture(
    svg: &str,
    path: &std::path::Path,
    scale: f32,
    rasteriser: &mut Option<Rasteriser>,
) -> Result<(), String> {
    match PictureKind::of(path) {
        Some(PictureKind::Png) => {
            let rasteriser = rasteriser.get_or_insert_with(|| {
                let r = Rasteriser::new();
                if !r.has_fonts() {
                    say!(
                        "warning: no fonts found on this machine, so PNG pictures have no labels; install a TrueType font (e.g. Debian's fonts-dejavu-core)"
                    );
                }
                r
            });
            let png = rasteriser.png(svg, scale).map_err(|e| e.to_string())?;
            std::fs::write(path, &png.bytes)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))
        }
        _ => write_output(svg, Some(path)),
    }
}

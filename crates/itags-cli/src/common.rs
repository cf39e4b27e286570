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

/// Exit status when standard output was closed before all was written
/// (`itags ... | head`): what a shell reports for a program that SIGPIPE
/// ended, without a message, as `cat` and `grep` do.
pub const EXIT_PIPE: u8 = 141;

/// Exit status when SIGINT or SIGTERM stopped the command (128 + SIGINT).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Why output could not be written.
#[derive(Debug)]
pub enum WriteError {
    /// Standard output was closed (a broken pipe): the reader's choice.
    Closed,
    /// Any other failure, in words (`cannot write to standard output: No
    /// space left on device (os error 28)`).
    Failed(String),
}

impl WriteError {
    /// Says what failed (nothing for a closed pipe) and gives the exit
    /// status: [`EXIT_PIPE`] or [`EXIT_INVALID`].
    pub fn exit(self) -> ExitCode {
        match self {
            WriteError::Closed => ExitCode::from(EXIT_PIPE),
            WriteError::Failed(msg) => fail(msg),
        }
    }
}

/// Writes `text` to standard output and flushes it, every error checked
/// (`println!` would panic on a closed pipe, and a full disk, `> /dev/full`,
/// only shows at the flush).
pub fn print(text: &str) -> Result<(), WriteError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::BrokenPipe => WriteError::Closed,
            _ => WriteError::Failed(format!("cannot write to standard output: {e}")),
        })
}

/// Held while an output file is written and renamed into place, so that an
/// interrupt ends the process only between files (see `signal`).
pub static WRITING: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Writes `bytes` to the file `path` whole or not at all: to a temporary
/// file beside it, then renamed over it, so that a reader, a full disk or
/// an interrupt never sees half a file. A path that is not a regular file
/// (`/dev/null`, a FIFO) is written to directly; a symbolic link is
/// followed.
pub fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), String> {
    use std::io::Write;
    let failed = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let _writing = WRITING.lock().unwrap_or_else(|e| e.into_inner());
    let target = match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => return std::fs::write(path, bytes).map_err(failed),
        Ok(_) => std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
        Err(_) => path.to_path_buf(),
    };
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    let temporary = target.with_file_name(format!(".{name}.itags-{}.tmp", std::process::id()));
    let written = std::fs::File::create(&temporary).and_then(|mut f| {
        f.write_all(bytes)?;
        if let Ok(old) = std::fs::metadata(&target) {
            f.set_permissions(old.permissions())?;
        }
        std::fs::rename(&temporary, &target)
    });
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written.map_err(failed)
}

/// Prints an error about the command's input and gives the exit status.
pub fn fail(msg: String) -> ExitCode {
    say!("error: {msg}");
    ExitCode::from(EXIT_INVALID)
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

/// Writes `text` to `output` ([`write_file`]: whole or not at all), or to
/// standard output ([`print`]) when it is None or `-`.
pub fn write_output(text: &str, output: Option<&std::path::Path>) -> Result<(), WriteError> {
    match output.filter(|p| !is_stdout(p)) {
        Some(path) => write_file(path, text.as_bytes()).map_err(WriteError::Failed),
        None => print(text),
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
    itags::problem::ranges::solver_seconds(parsed)
        .map(|_| parsed)
        .map_err(|e| e.to_string())
}

/// Seconds per baseline step, within `ranges::STEP` (a clap value parser).
pub fn step(text: &str) -> Result<f64, String> {
    let parsed = text
        .parse::<f64>()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    itags::problem::ranges::step(parsed).map_err(|e| e.to_string())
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
            write_file(path, &png.bytes)
        }
        _ => write_file(path, svg.as_bytes()),
    }
}

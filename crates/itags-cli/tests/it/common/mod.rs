//! What the CLI test files share.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `itags` binary under test.
pub fn itags() -> Command {
    Command::new(env!("CARGO_BIN_EXE_itags"))
}

/// Runs `command`, which must succeed (else the test fails with its
/// standard error); its output.
#[allow(dead_code)] // each test file uses what it needs
pub fn succeed(command: &mut Command) -> Output {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `itags generate icra2021 ARGS --out-dir DIR`, which must succeed; DIR.
#[allow(dead_code)] // each test file uses what it needs
pub fn generated(dir: &Path, args: &[&str]) -> PathBuf {
    succeed(
        itags()
            .args(["generate", "icra2021"])
            .args(args)
            .arg("--out-dir")
            .arg(dir),
    );
    dir.to_path_buf()
}

/// Asserts that `itags verify` accepts the solution file `solution` for
/// `problem`.
#[allow(dead_code)] // each test file uses what it needs
pub fn assert_verified(problem: &Path, solution: &Path) {
    let out = itags()
        .arg("verify")
        .arg(problem)
        .arg(solution)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}: {}",
        solution.display(),
        String::from_utf8_lossy(&out.stdout)
    );
}

/// The repository's examples folder.
#[allow(dead_code)] // each test file uses what it needs
pub fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The records of a results file (JSON lines).
#[allow(dead_code)] // each test file uses what it needs
pub fn read_records(path: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Writes `solution` (what `solve` printed) to `file` and asserts that
/// `itags verify` accepts it for `problem`.
#[allow(dead_code)] // each test file uses what it needs
pub fn assert_verifies(problem: &std::path::Path, solution: &[u8], file: &std::path::Path) {
    std::fs::write(file, solution).unwrap();
    assert_verified(problem, file);
}

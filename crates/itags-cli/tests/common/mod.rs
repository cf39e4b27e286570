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

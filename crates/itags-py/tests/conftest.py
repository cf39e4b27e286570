"""What the tests of the Python package share: the repository's files and
the command-line tool they compare against."""

import os
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


def cli_path() -> pathlib.Path:
    """The `itags` binary: $ITAGS_BIN, else the workspace's debug or release
    build. A missing binary fails the test that needs it, saying how to
    build it; it is never skipped."""
    given = os.environ.get("ITAGS_BIN")
    if given:
        return pathlib.Path(given)
    for profile in ("debug", "release"):
        candidate = ROOT / "target" / profile / "itags"
        if candidate.exists():
            return candidate
    pytest.fail(
        "no itags binary to compare with: run `cargo build -p itags-cli` "
        "or set ITAGS_BIN"
    )


def cli(*args, check=True) -> subprocess.CompletedProcess:
    """Runs the command-line tool; its output as text."""
    done = subprocess.run(
        [str(cli_path()), *map(str, args)], capture_output=True, text=True
    )
    if check and done.returncode != 0:
        pytest.fail(f"itags {' '.join(map(str, args))} failed:\n{done.stderr}")
    return done


_SECONDS = re.compile(r'("\w*seconds"): -?[0-9][0-9.eE+-]*')


def without_times(text: str) -> str:
    """A solution's text with its wall-clock measurements (the `seconds`
    stats) zeroed: the only part that differs from run to run."""
    return _SECONDS.sub(r"\1: 0", text)


def pytest_configure(config):
    # icra2021 problems warn about the paper's two unused traits every time;
    # the tests that are about warnings catch them with pytest.warns.
    config.addinivalue_line("filterwarnings", "ignore::itags.ProblemWarning")

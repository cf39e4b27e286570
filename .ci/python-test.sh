#!/usr/bin/env bash
# Builds and installs the Python package into a new venv with pip, exactly
# as README.md says, and runs its tests with pytest. Needs python3 (3.9 or
# later) with venv; pip fetches maturin and pytest from PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
venv="$target/python-venv"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install ".[test]"
# The tests compare with the command line: the debug build of `cargo test`.
cargo build --quiet -p itags-cli
export ITAGS_BIN="$target/debug/itags"
# From outside the repository, so that `import itags` is the installed
# package, not a folder of the source tree.
cd /tmp
"$venv/bin/python" -m pytest -q "$OLDPWD/crates/itags-py/tests"
# The CP-SAT benchmark's model (issue 23): its answers pass `itags verify`
# and its proven optima equal `itags solve --algorithm exact`'s. ortools
# comes from PyPI, into the same venv.
"$venv/bin/python" -m pip install --quiet -r "$OLDPWD/bench/cpsat/requirements.txt"
ITAGS="$ITAGS_BIN" "$venv/bin/python" -m pytest -q "$OLDPWD/bench/cpsat"

"""The type stubs say what the module has: mypy's stubtest compares every
name, signature and default with the installed module."""

import subprocess
import sys


def test_the_stubs_match_the_module():
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "itags"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_help_shows_signatures_and_docs():
    import itags

    for name in itags.__all__:
        f = getattr(itags, name)
        if callable(f) and not isinstance(f, type):
            assert f.__doc__ and len(f.__doc__) > 80, name
            assert f.__text_signature__, name

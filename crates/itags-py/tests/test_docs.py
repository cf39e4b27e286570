"""The examples in the docs run as written."""

import doctest
import re

import itags
from conftest import ROOT


def python_blocks(path):
    text = (ROOT / path).read_text()
    return re.findall(r"```python\n(.*?)```", text, re.S)


def test_the_five_lines_of_the_readme_and_the_guide_run():
    readme = python_blocks("README.md")[0]
    guide = python_blocks("docs/python.md")[0]
    assert readme == guide, "README.md and docs/python.md show different first examples"
    namespace = {}
    exec(compile(readme, "README.md", "exec"), namespace)
    assert namespace["solution"]["status"] == "solved"


def test_the_module_docstring_example_runs():
    failed, attempted = doctest.testmod(itags)
    assert (failed, attempted) == (0, 4)


def test_every_example_of_the_guide_runs(tmp_path, monkeypatch):
    # The Jupyter and pandas examples need IPython and pandas, which the
    # test extra does not install: they are the two left out, by name.
    blocks = python_blocks("docs/python.md")
    needs_more = [b for b in blocks if "IPython" in b or "pandas" in b]
    assert len(needs_more) == 2
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for block in blocks:
        if block not in needs_more:
            exec(compile(block, "docs/python.md", "exec"), namespace)
    assert len(namespace["solutions"]) == 20
    assert all(s["status"] == "solved" for s in namespace["solutions"])

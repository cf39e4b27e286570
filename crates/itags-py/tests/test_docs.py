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

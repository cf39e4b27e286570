"""Bad input of every shape gets a Python exception, never a crash of the
interpreter, and a problem that loads gets a verified answer."""

import copy
import json
import random

import pytest

import itags
from conftest import EXAMPLES

ODD_VALUES = [
    None, True, -1, 0, 1e308, -1e-300, "", "x" * 300, [], {}, [1, 2, 3],
    {"a": 1}, 3.5, [[0, 0]], [float("1e20"), 0],
]


def mutants(document, rng, count):
    """`count` copies of `document`, each with one value deleted, replaced
    by an odd one, or a list element duplicated."""
    paths = []

    def walk(value, path):
        paths.append(path)
        if isinstance(value, dict):
            for k, v in value.items():
                walk(v, path + [k])
        elif isinstance(value, list):
            for i, v in enumerate(value):
                walk(v, path + [i])

    walk(document, [])
    for _ in range(count):
        doc = copy.deepcopy(document)
        path = rng.choice(paths[1:])
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        last = path[-1]
        kind = rng.randrange(3)
        if kind == 0:
            del parent[last]
        elif kind == 1:
            parent[last] = copy.deepcopy(rng.choice(ODD_VALUES))
        elif isinstance(parent, list):
            parent.insert(last, copy.deepcopy(parent[last]))
        else:
            parent[last] = copy.deepcopy(rng.choice(ODD_VALUES))
        yield path, doc


@pytest.mark.parametrize("name", ["tiny", "small"])
def test_mutated_problems_raise_or_solve_verified(name):
    original = json.loads((EXAMPLES / f"{name}.json").read_text())
    rng = random.Random(16)
    outcomes = {"rejected": 0, "solved": 0, "other": 0}
    for path, doc in mutants(original, rng, 150):
        try:
            solution = itags.solve(doc, time_limit=5)
        except itags.ValidationError as e:
            assert e.diagnostics and any(d["severity"] == "error" for d in e.diagnostics)
            assert str(e).strip(), path
            outcomes["rejected"] += 1
            continue
        except ValueError as e:  # JSON that Python cannot write (NaN, ...)
            assert str(e), path
            outcomes["rejected"] += 1
            continue
        if solution["status"] == "solved":
            assert itags.verify(doc, solution) == [], path
            outcomes["solved"] += 1
        else:
            assert solution["reason"], path
            outcomes["other"] += 1
    # Both kinds happen: the mutations are neither all fatal nor all harmless.
    assert outcomes["rejected"] > 20 and outcomes["solved"] > 20, outcomes


def test_mutated_solutions_are_verified_not_crashed():
    problem = EXAMPLES / "small.json"
    solution = itags.solve(problem)
    rng = random.Random(61)
    found = checked = 0
    del solution["stats"]  # measurements: the verifier does not read them
    for path, doc in mutants(solution, rng, 200):
        try:
            violations = itags.verify(problem, doc)
        except ValueError as e:
            assert "not an itags-solution/1 file" in str(e), path
            continue
        for v in violations:
            assert v["rule"] and v["message"] and v["text"].startswith(v["rule"])
        found += bool(violations)
        checked += 1
    # Most changes to an answer break it, and the verifier says so.
    assert found > checked / 2, (found, checked)


def test_arguments_of_the_wrong_type_raise_type_or_value_errors():
    small = EXAMPLES / "small.json"
    for keywords in [
        dict(alpha="half"), dict(time_limit="soon"), dict(seed=1.5),
        dict(node_limit="many"), dict(evaluate=[1]), dict(algorithm=3),
    ]:
        with pytest.raises((TypeError, ValueError)):
            itags.solve(small, **keywords)
    for bad in [b"{}", 3.5, object(), None]:
        with pytest.raises(TypeError):
            itags.validate(bad)
    with pytest.raises(ValueError):
        itags.path(small, "firetruck", (0, float("nan")), (1, 1))
    with pytest.raises(ValueError):
        itags.path(small, "firetruck", "nowhere", (1, 1))
    with pytest.raises(ValueError, match="robots"):
        itags.generate("icra2021", robots=(5, 2))
    with pytest.raises(ValueError, match='unknown domain "farm"'):
        itags.generate("farm")
    with pytest.raises(ValueError, match="count: 0 is not a whole number of at least 1"):
        itags.generate("mrta", count=0)
    with pytest.raises(ValueError, match="seed: -3 is not a whole number of at least 0"):
        itags.generate("mrta", seed=-3)
    with pytest.raises(ValueError, match="past the last seed"):
        itags.generate("mrta", count=2, seed=2**64 - 1)


def test_files_past_the_cap_are_refused_before_they_are_read(tmp_path):
    """A file larger than the cap raises OSError naming the cap; the cap is
    raised back, and the same file then loads."""
    problem = tmp_path / "tiny.json"
    problem.write_text((EXAMPLES / "tiny.json").read_text())
    size = problem.stat().st_size
    before = itags.set_max_file_size(size - 1)
    try:
        assert before == 1 << 30
        with pytest.raises(OSError, match="set_max_file_size"):
            itags.validate(str(problem))
        assert itags.set_max_file_size(str(size)) == size - 1
        assert itags.solve(str(problem))["status"] == "solved"
        with pytest.raises(ValueError, match="set_max_file_size"):
            itags.set_max_file_size("lots")
    finally:
        itags.set_max_file_size(before)

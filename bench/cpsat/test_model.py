"""Tests of the CP-SAT model: its answers pass `itags verify`, and where it
proves optimality its makespan is itags's proven optimum (a check of both by
a second method); its lower bound never exceeds that optimum.

Needs ortools (pip install ortools) and the itags binary: $ITAGS, else
target/release/itags of this checkout, else `itags` on PATH.
Run: .venv/bin/python -m pytest bench/cpsat
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

import model

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
# A problem with what mrta lacks: a mutex pair, a milestone, a task that
# moves (from != to), decimal traits met by two robots, two speeds, a robot
# that can help with nothing, and a place name.
MIXED = {
    "format": "itags-problem/1", "name": "mixed", "traits": ["water", "medical", "payload"],
    "map": "open", "places": {"hospital": [80, 60]},
    "species": [
        {"name": "truck", "traits": {"water": 2.5, "payload": 2}, "speed": 2, "space": "ground"},
        {"name": "drone", "traits": {"medical": 1}, "speed": 7.5, "space": "air"},
        {"name": "idler", "traits": {}, "speed": 1, "space": "ground"},
    ],
    "robots": [
        {"name": "t1", "species": "truck", "at": [0, 0]},
        {"name": "t2", "species": "truck", "at": [10, 5]},
        {"name": "d1", "species": "drone", "at": [3, 3]},
        {"name": "i1", "species": "idler", "at": [3, 3]},
    ],
    "tasks": [
        {"name": "fire", "requires": {"water": 5}, "duration": 12.5, "from": [40, 10]},
        {"name": "rescue", "requires": {"payload": 2, "medical": 1}, "duration": 3,
         "from": [50, 30], "to": "hospital"},
        {"name": "safe", "requires": {}, "duration": 4, "from": "hospital"},
        {"name": "meds", "requires": {"medical": 1}, "duration": 5, "from": [20, 40], "to": [30, 45]},
        {"name": "carry", "requires": {"payload": 1}, "duration": 0, "from": [5, 50], "to": [45, 15]},
    ],
    "precedence": [["fire", "rescue"], ["rescue", "safe"]],
    "mutex": [["fire", "meds"], ["carry", "safe"]],
}


@pytest.fixture(scope="module")
def itags():
    """The itags binary; the tests fail, not skip, without it."""
    for candidate in (os.environ.get("ITAGS"), REPO / "target" / "release" / "itags", shutil.which("itags")):
        if candidate and Path(candidate).exists():
            return str(candidate)
    pytest.fail("no itags binary: build it (cargo build --release -p itags-cli) or set ITAGS")


@pytest.fixture(scope="module")
def problems(itags, tmp_path_factory):
    """Ten small open-map problems: five mrta 3 x 6 with a return depot,
    four without, and the mixed one."""
    d = tmp_path_factory.mktemp("problems")
    common = ["generate", "mrta", "--robots", "3", "--tasks", "6", "--skills", "3", "--precedence", "2"]
    subprocess.run([itags, *common, "--return-depot", "--count", "5", "--seed", "0",
                    "--out-dir", str(d / "depot")], check=True, capture_output=True)
    subprocess.run([itags, *common, "--count", "4", "--seed", "100",
                    "--out-dir", str(d / "plain")], check=True, capture_output=True)
    (d / "mixed.json").write_text(json.dumps(MIXED))
    files = sorted((d / "depot").glob("*.json")) + sorted((d / "plain").glob("*.json")) + [d / "mixed.json"]
    assert len(files) == 10
    return files


def cpsat(problem, out, *extra):
    """Runs model.py in this process; returns (exit status, solution)."""
    code = model.main([str(problem), "-o", str(out), "--time-limit", "20", "--workers", "2", *extra])
    return code, json.loads(Path(out).read_text())


def verify(itags, problem, solution):
    """`itags verify`'s exit status and output."""
    done = subprocess.run([itags, "verify", str(problem), str(solution)], capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


def exact(itags, problem, out):
    """itags's proven optimum (the test fails if it is not proven)."""
    subprocess.run([itags, "solve", str(problem), "--algorithm", "exact", "--planner", "straight",
                    "--time-limit", "60", "-o", str(out)], check=True, capture_output=True)
    doc = json.loads(Path(out).read_text())
    assert doc["stats"].get("proven_optimal") is True, f"{problem}: exact did not prove its answer"
    return doc["makespan"]


def test_answers_verify(itags, problems, tmp_path):
    """Every CP-SAT answer at the default time unit passes itags verify, and
    re-timing never makes it worse than the integer schedule CP-SAT found."""
    for p in problems:
        out = tmp_path / f"{p.stem}.json"
        code, doc = cpsat(p, out)
        assert code == 0 and doc["status"] == "solved", f"{p}: {doc.get('reason')}"
        rc, text = verify(itags, p, out)
        assert rc == 0, f"{p}: {text}"
        assert doc["makespan"] <= doc["stats"]["cpsat_objective_seconds"] + 1e-9, p


def test_optimum_matches_exact(itags, problems, tmp_path):
    """Where CP-SAT proves optimality (time unit 1 microsecond, so rounding
    moves a makespan by far less than 1e-6), its makespan is itags exact's
    within 1e-6 relative; on every problem its lower bound, at the default
    unit and at the fine one, is at most that optimum."""
    proven = 0
    for p in problems:
        best = exact(itags, p, tmp_path / f"{p.stem}.exact.json")
        _, coarse = cpsat(p, tmp_path / f"{p.stem}.ms.json")
        assert coarse["stats"]["lower_bound"] <= best * (1 + 1e-12), p
        _, fine = cpsat(p, tmp_path / f"{p.stem}.us.json", "--time-unit", "1e-6")
        assert fine["stats"]["lower_bound"] <= best * (1 + 1e-12), p
        if fine["stats"]["cpsat_status"] == "OPTIMAL":
            proven += 1
            assert abs(fine["makespan"] - best) <= 1e-6 * best, f"{p}: CP-SAT {fine['makespan']}, exact {best}"
    # All of these are small enough to prove: the check above must not be empty.
    assert proven == len(problems)


def test_refuses_other_maps(tmp_path, capsys):
    """A problem on a polygon map is refused, naming the map."""
    code = model.main([str(REPO / "examples" / "small.json"), "-o", str(tmp_path / "s.json")])
    assert code == 1
    assert "supports only \"map\": \"open\"" in capsys.readouterr().err
    assert not (tmp_path / "s.json").exists()


def test_unknown_place_is_named(tmp_path, capsys):
    """A reference to a missing place names the task and the place."""
    doc = json.loads(json.dumps(MIXED))
    doc["tasks"][2]["from"] = "morgue"
    (tmp_path / "p.json").write_text(json.dumps(doc))
    assert model.main([str(tmp_path / "p.json"), "-o", str(tmp_path / "s.json")]) == 1
    err = capsys.readouterr().err
    assert "tasks[2] (task \"safe\").from: unknown place \"morgue\"" in err


def test_bound_accounts_for_rounding():
    """The lower bound subtracts the rounding the integer model added: one
    robot, one task half a second away, at a unit of 1 s (real optimum
    1.5 s, integer optimum 2 units): the bound is 1 s, below both."""
    problem = model.Problem("p", ["w"], [model.Robot("r", (0.0, 0.0), 1.0, [1.0])],
                            [model.Task("t", [1.0], 1.0, (0.5, 0.0), (0.5, 0.0))])
    m = model.build_model(problem, 1.0)
    # Travel 0.5 s rounds up to 1, execution 1 s is exact: extra 0.5 unit.
    assert m.timing.extra == [0.5]
    assert model.lower_bound_seconds(m, 2) < 2.0
    assert model.lower_bound_seconds(m, 2) == pytest.approx(1.0)

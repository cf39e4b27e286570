"""The Python API: every function against the command line's answer for the
same input, every solution against the verifier."""

import json
import re

import pytest

import itags
from conftest import EXAMPLES, ROOT, cli, without_times


def test_version_is_the_crates():
    cargo = (ROOT / "Cargo.toml").read_text()
    version = re.search(r'^version = "([^"]+)"', cargo, re.M).group(1)
    assert itags.__version__ == version
    assert cli("--version").stdout.split()[-1] == version


@pytest.mark.parametrize("name", ["tiny", "small", "medium", "ros-depot"])
def test_examples_solve_and_verify(name, tmp_path):
    path = EXAMPLES / f"{name}.json"
    solution = itags.solve(path)
    assert solution["format"] == "itags-solution/1"
    assert solution["status"] == "solved"
    assert itags.verify(path, solution) == []
    # The command line's verifier agrees.
    written = tmp_path / "solution.json"
    written.write_text(itags.to_json(solution))
    assert ": valid: makespan " in cli("verify", path, written).stdout


def test_problem_given_as_path_text_or_dict_is_the_same_problem():
    path = EXAMPLES / "small.json"
    text = path.read_text()
    answers = [
        itags.solve(p, seed=2)
        for p in (path, str(path), text, json.loads(text))
    ]
    for a in answers[1:]:
        assert without_times(itags.to_json(a)) == without_times(itags.to_json(answers[0]))


def test_a_dict_resolves_its_map_file_against_the_working_directory(monkeypatch):
    problem = json.loads((EXAMPLES / "ros-depot.json").read_text())
    with pytest.raises(itags.ValidationError, match="depot"):
        itags.solve(problem)
    monkeypatch.chdir(EXAMPLES)
    assert itags.solve(problem)["status"] == "solved"


@pytest.mark.parametrize("domain", ["icra2021", "emergency", "mrta"])
def test_generated_problems_solve_and_verify_with_every_algorithm(domain):
    problems = itags.generate(domain, count=4, seed=10, robots=(3, 5), tasks=(4, 7))
    assert [p["name"] for p in problems] == [f"{domain}-{s}" for s in range(10, 14)]
    checked = 0
    for problem in problems:
        for algorithm in ["itags", "sequential", "cfla", "cfla2", "ccf"]:
            s = itags.solve(problem, algorithm=algorithm, time_limit=20, seed=1)
            assert s["stats"]["algorithm"] == algorithm
            if s["status"] == "solved":
                assert itags.verify(problem, s) == [], (problem["name"], algorithm)
                checked += 1
            else:
                assert s["status"] in ("infeasible", "limit", "incomplete")
    # Most of them are solved: the check above is not vacuous.
    assert checked >= 10


def test_solve_is_byte_identical_to_the_command_line():
    for name, args in [
        ("small", ["--seed", "3"]),
        ("medium", ["--alpha", "0.2", "--seed", "5"]),
        ("small", ["--algorithm", "cfla2"]),
        ("tiny", ["--algorithm", "exact"]),
    ]:
        path = EXAMPLES / f"{name}.json"
        expected = cli("solve", path, *args).stdout
        keywords = {a[2:].replace("-", "_"): v for a, v in zip(args[::2], args[1::2])}
        for k in ("seed",):
            if k in keywords:
                keywords[k] = int(keywords[k])
        if "alpha" in keywords:
            keywords["alpha"] = float(keywords["alpha"])
        got = itags.to_json(itags.solve(path, **keywords))
        assert without_times(got) == without_times(expected), (name, args)


def test_dive_false_is_no_dive_and_the_dive_answers_a_stalled_search(tmp_path):
    # Seed 6 of the emergency domain on the RoboCup test map stalls at
    # alpha 0.5 (docs/solving.md): within 400 expansions only the greedy
    # dive finds an answer, so turning it off leaves none.
    map_file = EXAMPLES / "maps" / "robocup-test" / "map.gml"
    problem = tmp_path / "em6.json"
    cli("generate", "emergency", "--seed", "6", "--map", map_file, "-o", problem)
    limit = ["--node-limit", "400"]
    with_dive = itags.solve(problem, node_limit=400)
    assert with_dive["status"] == "solved"
    assert with_dive["stats"]["found_by"] == "greedy"
    assert itags.verify(problem, with_dive) == []
    without = itags.solve(problem, node_limit=400, dive=False)
    assert without["status"] == "limit"
    assert "makespan" not in without
    expected = cli("solve", problem, *limit, "--no-dive", check=False)
    assert expected.returncode == 3
    assert without_times(itags.to_json(without)) == without_times(expected.stdout)


def test_generate_is_byte_identical_to_the_command_line():
    for domain in ["icra2021", "emergency", "mrta"]:
        expected = cli("generate", domain, "--seed", "7").stdout
        assert itags.to_json(itags.generate(domain, seed=7)[0]) == expected
    expected = cli("generate", "mrta", "--seed", "2", "--skills", "4",
                   "--precedence", "3", "--return-depot", "--robots", "2..4").stdout
    got = itags.generate("mrta", seed=2, skills=4, precedence=3, return_depot=True,
                         robots=(2, 4))[0]
    assert itags.to_json(got) == expected
    assert got["tasks"][-1]["name"] == "end-depot"
    assert [t for t in got["traits"] if t.startswith("skill-")] == [f"skill-{i}" for i in range(1, 5)]
    expected = cli("generate", "icra2021", "--roof-survivors", "0.5").stdout
    assert itags.to_json(itags.generate("icra2021", roof_survivors=0.5)[0]) == expected
    with pytest.raises(ValueError, match="skills is for mrta only, not icra2021"):
        itags.generate("icra2021", skills=2)


def test_validate_gives_what_the_command_line_prints(tmp_path):
    bad = json.loads((EXAMPLES / "small.json").read_text())
    bad["tasks"][0]["duration"] = -1
    bad["robots"][0]["species"] = "tank"
    bad["colour"] = "red"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad, indent=2))
    found = itags.validate(path)
    printed = cli("validate", path, check=False).stdout
    lines = "".join(
        f"{path}{':' if d['line'] else ': '}{d['text']}\n" for d in found
    )
    assert printed == lines + f"{path}: invalid: 2 errors, 1 warning\n"
    assert {d["severity"] for d in found} == {"error", "warning"}
    duration = next(d for d in found if d["path"] == "tasks[0].duration")
    assert duration["severity"] == "error" and "-1" in duration["message"]
    assert duration["line"] is not None
    # A valid problem has nothing to say.
    assert itags.validate(EXAMPLES / "small.json") == []


def test_validation_error_carries_the_diagnostics(tmp_path):
    bad = json.loads((EXAMPLES / "small.json").read_text())
    bad["robots"][0]["species"] = "tank"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad, indent=2))
    with pytest.raises(itags.ValidationError) as caught:
        itags.solve(path)
    assert isinstance(caught.value, ValueError)
    assert caught.value.diagnostics == itags.validate(path)
    # The words the command line prints, file and line included.
    assert str(caught.value) == cli("solve", path, check=False).stderr.strip()
    # A dict has no lines: its errors name the JSON path alone.
    with pytest.raises(itags.ValidationError) as caught:
        itags.solve(bad)
    d = [d for d in caught.value.diagnostics if d["severity"] == "error"]
    assert d[0]["path"] == "robots[0].species" and d[0]["line"] is None
    assert "tank" in str(caught.value)


def test_unreadable_files_raise_oserror(tmp_path):
    missing = tmp_path / "missing.json"
    for call in (
        lambda: itags.solve(missing),
        lambda: itags.validate(missing),
        lambda: itags.verify(EXAMPLES / "small.json", missing),
        lambda: itags.read_results(missing),
    ):
        with pytest.raises(FileNotFoundError, match="cannot read"):
            call()


def test_bad_arguments_raise_with_the_command_lines_words():
    small = EXAMPLES / "small.json"
    cases = [
        (dict(alpha=1.5), "alpha: 1.5 is not a share between 0 and 1"),
        (dict(time_limit=-5), "time_limit: -5 is not a number of seconds above 0"),
        (dict(node_limit=0), "node_limit: 0 is not a whole number of at least 1"),
        (dict(algorithm="greedy"), 'unknown algorithm "greedy"; known: itags'),
        (dict(planner="rrt"), 'unknown planner "rrt"'),
        (dict(memory_limit="lots"), "memory_limit"),
        (dict(seed=-1), "seed: -1 is not a whole number of at least 0"),
    ]
    for keywords, words in cases:
        with pytest.raises(ValueError, match=re.escape(words)):
            itags.solve(small, **keywords)
    with pytest.raises(TypeError, match="problem must be a dict, a JSON string or a path"):
        itags.solve(42)
    with pytest.raises(ValueError, match="not JSON|JSON"):
        itags.solve("{not json")
    with pytest.raises(ValueError, match='unknown species "tank"; known species: '):
        itags.path(small, "tank", (0, 0), (1, 1))


def test_every_search_outcome_is_a_solution_document():
    problem = itags.generate("icra2021", seed=2, robots=6, tasks=20)[0]
    limited = itags.solve(problem, node_limit=1)
    assert limited["status"] == "limit" and limited["format"] == "itags-solution/1"
    # The only truck is outside a walled yard that holds the fire.
    walls = [
        [[5, 5], [15, 5], [15, 6], [5, 6]],
        [[5, 14], [15, 14], [15, 15], [5, 15]],
        [[5, 6], [6, 6], [6, 14], [5, 14]],
        [[14, 6], [15, 6], [15, 14], [14, 14]],
    ]
    impossible = {
        "format": "itags-problem/1", "name": "walled", "traits": ["water"],
        "map": {"bounds": {"min": [0, 0], "max": [20, 20]}, "obstacles": [
            {"name": f"wall-{i}", "polygon": w, "blocks": ["ground"]}
            for i, w in enumerate(walls)
        ]},
        "species": [{"name": "truck", "traits": {"water": 10}, "speed": 1,
                     "radius": 0.5, "space": "ground"}],
        "robots": [{"name": "t1", "species": "truck", "at": [1, 1]}],
        "tasks": [{"name": "fire", "requires": {"water": 5}, "duration": 10,
                   "from": [10, 10]}],
    }
    out = itags.solve(impossible)
    assert out["status"] == "infeasible"
    assert 'task "fire" needs water 5, but the robots that can reach it have only 0' in out["reason"]


def test_schedule_is_the_command_lines(tmp_path):
    small = EXAMPLES / "small.json"
    solution = itags.solve(small)
    allocation = solution["allocation"]
    alloc_file = tmp_path / "alloc.json"
    alloc_file.write_text(json.dumps(allocation))
    expected = cli("schedule", small, "--allocation", alloc_file).stdout
    got = itags.schedule(small, allocation)
    assert without_times(itags.to_json(got)) == without_times(expected)
    assert got["status"] == "solved" and got["allocation"] == allocation
    assert itags.verify(small, got) == []
    with pytest.raises(ValueError, match='unknown task "nope"'):
        itags.schedule(small, {"nope": ["ft-1"]})


def test_path_is_the_command_lines():
    small = EXAMPLES / "small.json"
    problem = json.loads(small.read_text())
    species = problem["species"][0]["name"]
    start = problem["robots"][0]["at"]
    goal = problem["tasks"][0].get("at") or problem["tasks"][0]["from"]
    got = itags.path(small, species, tuple(start), tuple(goal))
    expected = cli(
        "path", small, "--species", species,
        "--from", f"{start[0]},{start[1]}", "--to", f"{goal[0]},{goal[1]}",
    ).stdout
    assert itags.to_json(got) == expected
    assert got["status"] == "ok"
    straight = ((goal[0] - start[0]) ** 2 + (goal[1] - start[1]) ** 2) ** 0.5
    assert got["length"] >= straight - 1e-9
    assert got["path"][0] == list(map(float, start)) and got["path"][-1] == list(map(float, goal))


def test_render_draws_svg_and_png_and_refuses_a_wrong_solution(tmp_path):
    small = EXAMPLES / "small.json"
    solution = itags.solve(small)
    svg = itags.render(small, solution)
    assert svg.startswith("<svg") and ">fire-north</text>" in svg
    assert itags.render(small, solution, path=tmp_path / "a.svg") is None
    assert (tmp_path / "a.svg").read_text() == svg
    itags.render(small, solution, path=tmp_path / "a.png", scale=0.5)
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    wrong = dict(solution, makespan=solution["makespan"] / 2)
    with pytest.raises(ValueError, match="fails verification"):
        itags.render(small, wrong)
    assert itags.render(small, wrong, force=True).startswith("<svg")
    with pytest.raises(ValueError, match="name the picture .svg or .png"):
        itags.render(small, path=tmp_path / "a.gif")


def test_read_results_reads_what_an_experiment_wrote(tmp_path):
    problems = tmp_path / "problems"
    cli("generate", "icra2021", "--count", "3", "--robots", "4", "--tasks", "5",
        "--out-dir", problems)
    results = tmp_path / "results.jsonl"
    cli("experiment", "alpha", "--problems", problems, "--time-limit", "5", "-o", results)
    lines = results.read_text().splitlines()
    records = itags.read_results(results)
    assert len(records) == len(lines) > 0
    assert records == [json.loads(line) for line in lines]
    assert {r["problem"] for r in records} == {"icra2021-0", "icra2021-1", "icra2021-2"}
    with results.open("a") as f:
        f.write('{"torn": \n')
    with pytest.warns(UserWarning, match=r"results.jsonl:%d: " % (len(lines) + 1)):
        assert len(itags.read_results(results)) == len(lines)


def test_to_json_is_the_command_lines_layout():
    # A document the CLI wrote reads back to the same bytes.
    solution_text = cli("solve", EXAMPLES / "small.json").stdout
    assert itags.to_json(json.loads(solution_text)) == solution_text


def test_a_problems_warnings_are_python_warnings(tmp_path):
    problem = json.loads((EXAMPLES / "small.json").read_text())
    problem["colour"] = "red"
    path = tmp_path / "warned.json"
    path.write_text(json.dumps(problem, indent=2))
    with pytest.warns(itags.ProblemWarning, match=r'warned.json:\d+:\d+: warning: colour: unknown key "colour" is ignored'):
        assert itags.solve(path)["status"] == "solved"


def test_the_quickstart_example_runs(tmp_path):
    import subprocess
    import sys

    script = ROOT / "examples" / "python" / "quickstart.py"
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert re.fullmatch(r"icra2021-7: solved, makespan [0-9.]+ s", lines[0])
    # Twelve tasks, each with its coalition.
    assert len([line for line in lines if line.startswith("  ") and "s  " not in line]) >= 12
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in done.stdout
    else:
        assert (tmp_path / "quickstart-gantt.png").read_bytes()[:4] == b"\x89PNG"


def test_the_signatures_the_issue_names_take_positional_arguments(tmp_path):
    # generate(domain, count=1, seed=0, robots=None, tasks=None, map=None)
    assert itags.generate("mrta", 2, 5, 3, 6) == itags.generate(
        "mrta", count=2, seed=5, robots=3, tasks=6
    )
    # render(problem, solution=None, path=..., scale=...)
    small = EXAMPLES / "small.json"
    assert itags.render(small, None, tmp_path / "p.svg", 2.0) is None
    assert (tmp_path / "p.svg").read_text() == itags.render(small)


def test_run_gives_the_records_itags_experiment_writes(tmp_path):
    problems = tmp_path / "problems"
    cli("generate", "icra2021", "--count", "2", "--robots", "4", "--tasks", "6",
        "--out-dir", problems)
    results = tmp_path / "results.jsonl"
    cli("experiment", "custom", "--config", "itags:0.25", "--config", "cfla2",
        "--problems", problems, "--time-limit", "5", "-o", results)
    expected = itags.read_results(results)
    got = [
        itags.run(problems / f"{r['problem']}.json", c, time_limit=5)
        for r in expected[::2]
        for c in ("itags:0.25", "cfla2")
    ]

    def timeless(record):
        return {k: v for k, v in record.items() if not k.endswith("seconds")}

    assert [timeless(r) for r in got] == [timeless(r) for r in expected]
    assert {r["config"] for r in got} == {"itags-a0.25", "cfla2"}
    # A dict is named after the problem.
    problem = json.loads((problems / "icra2021-0.json").read_text())
    assert itags.run(problem, "sequential")["problem"] == "icra2021-0"
    with pytest.raises(ValueError, match="config: "):
        itags.run(problem, "itags:7")

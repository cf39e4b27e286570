#!/usr/bin/env python3
"""itags against the CP-SAT model (model.py) at equal time budgets.

For every problem and budget B it runs

    itags solve P --planner straight --improve B --time-limit B+margin
    model.py P --time-limit B

one after the other (never side by side: they would share the cores),
checks both answers with `itags verify`, and prints one Markdown table per
problem size and budget: the makespans, the lower bounds each reports, who
won (a tie within 0.1 %) and a summary row (wins, median ratio
itags / CP-SAT). Raw results go to a JSON-lines file that `--table-from`
prints again without running anything.
"""

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
# Makespans within this relative difference are a tie.
TIE = 1e-3


def find_itags(given):
    """The itags binary: --itags, else the repository's release build, else PATH."""
    if given:
        return given
    built = REPO / "target" / "release" / "itags"
    if built.exists():
        return str(built)
    found = shutil.which("itags")
    if not found:
        sys.exit("error: no itags binary: build it (cargo build --release -p itags-cli) or pass --itags")
    return found


def problem_files(paths):
    """The problem files named, folders expanded to their *.json files."""
    out = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(p.glob("*.json"), key=lambda q: (len(q.name), q.name)))
        elif p.exists():
            out.append(p)
        else:
            sys.exit(f"error: {p}: no such file or folder")
    return out


def size_label(problem_path):
    """`R x T` of a problem, T not counting an `end-depot` task."""
    doc = json.loads(Path(problem_path).read_text())
    tasks = [t for t in doc["tasks"] if t["name"] != "end-depot"]
    depot = " + end-depot" if len(tasks) < len(doc["tasks"]) else ""
    return f"{len(doc['robots'])} x {len(tasks)}{depot}"


def run(cmd):
    """Runs `cmd`; returns (exit status, wall seconds, CPU seconds, standard
    error). The CPU time (user + system of the child) shows how much of the
    machine a run really had: on a shared machine it can be far below
    wall time x cores."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    clock = time.monotonic()
    done = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - clock
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return done.returncode, wall, cpu, done.stderr


def verify(itags, problem, solution):
    """Whether `itags verify` accepts the solution, and its message."""
    done = subprocess.run([itags, "verify", str(problem), str(solution)], capture_output=True, text=True)
    return done.returncode == 0, (done.stdout + done.stderr).strip()


def read_answer(path):
    """Makespan and lower bound of a solution file (None when unsolved)."""
    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return None, None, "no file"
    stats = doc.get("stats", {})
    return doc.get("makespan"), stats.get("lower_bound"), stats.get("cpsat_status", doc.get("status"))


def one_method(itags, name, cmd, problem, solution):
    """Runs one method on one problem and checks its answer."""
    code, wall, cpu, err = run(cmd)
    makespan, bound, status = read_answer(solution)
    ok, message = verify(itags, problem, solution) if makespan is not None else (False, err.strip())
    return {
        f"{name}_exit": code,
        f"{name}_seconds": wall,
        f"{name}_cpu_seconds": cpu,
        f"{name}_makespan": makespan,
        f"{name}_bound": bound,
        f"{name}_status": status,
        f"{name}_verified": ok,
        f"{name}_verify": message if not ok else "",
    }


def compare_one(args, itags, problem, budget, out_dir, earlier=None):
    """Both methods on one problem at one budget: a result record. With
    `earlier` (CP-SAT's fields of an earlier record of the same problem and
    budget), CP-SAT is not run again."""
    # The folder's name too: sets generated apart share file names.
    stem = f"{Path(problem).parent.name}-{Path(problem).stem}-b{budget:g}"
    s_itags = out_dir / f"{stem}.itags.json"
    s_cpsat = out_dir / f"{stem}.cpsat.json"
    record = {"instance": Path(problem).stem, "size": size_label(problem), "budget": budget}
    record.update(one_method(itags, "itags", [
        itags, "solve", str(problem), "--planner", "straight", "--improve", f"{budget:g}",
        "--time-limit", f"{budget + args.margin:g}", "--seed", str(args.seed), "-o", str(s_itags),
    ], problem, s_itags))
    if earlier is not None:
        record.update(earlier)
        return record
    record.update(one_method(itags, "cpsat", [
        sys.executable, str(HERE / "model.py"), str(problem), "--time-limit", f"{budget:g}",
        "--workers", str(args.workers), "--seed", str(args.seed), "-o", str(s_cpsat),
    ], problem, s_cpsat))
    return record


def cpsat_records(path):
    """CP-SAT's fields of each record of a results file, by (size, instance,
    budget)."""
    found = {}
    for line in Path(path).read_text().splitlines():
        if line:
            r = json.loads(line)
            key = (r["size"], r["instance"], float(r["budget"]))
            found[key] = {k: v for k, v in r.items() if k.startswith("cpsat_")}
    return found


def winner(r):
    """`itags`, `CP-SAT`, `tie`, or `-` when neither has a verified answer."""
    a = r["itags_makespan"] if r["itags_verified"] else None
    b = r["cpsat_makespan"] if r["cpsat_verified"] else None
    if a is None or b is None:
        return "itags" if a is not None else "CP-SAT" if b is not None else "-"
    if abs(a - b) <= TIE * min(a, b):
        return "tie"
    return "itags" if a < b else "CP-SAT"


def cell(value, verified=True):
    """A number for the table, or why there is none."""
    if value is None:
        return "-"
    text = f"{value:.1f}"
    return text if verified else f"{text} (INVALID)"


def cpu_cell(r):
    """CPU seconds of both runs (absent from older results files)."""
    if "itags_cpu_seconds" not in r:
        return "-"
    return f"{r['itags_cpu_seconds']:.1f} / {r['cpsat_cpu_seconds']:.1f}"


def table(records):
    """One Markdown table (one size, one budget) with its summary row."""
    lines = [
        "| instance | itags | itags bound | CP-SAT | CP-SAT bound | CP-SAT status | winner | itags / CP-SAT "
        "| CPU s itags / CP-SAT |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    ratios, wins = [], {"itags": 0, "CP-SAT": 0, "tie": 0, "-": 0}
    for r in records:
        w = winner(r)
        wins[w] += 1
        ratio = "-"
        if r["itags_verified"] and r["cpsat_verified"]:
            q = r["itags_makespan"] / r["cpsat_makespan"]
            ratios.append(q)
            ratio = f"{q:.3f}"
        lines.append(
            f"| {r['instance']} | {cell(r['itags_makespan'], r['itags_verified'])} | "
            f"{cell(r['itags_bound'])} | {cell(r['cpsat_makespan'], r['cpsat_verified'])} | "
            f"{cell(r['cpsat_bound'])} | {r['cpsat_status']} | {w} | {ratio} | {cpu_cell(r)} |"
        )
    median = f"{statistics.median(ratios):.3f}" if ratios else "-"
    lines.append(
        f"| **summary** ({len(records)}) | | | | | | itags {wins['itags']}, CP-SAT {wins['CP-SAT']}, "
        f"tie {wins['tie']} | median {median} | |"
    )
    return "\n".join(lines)


def report(records):
    """Every table, by size then budget, with its heading."""
    groups = {}
    for r in records:
        groups.setdefault((r["size"], r["budget"]), []).append(r)
    parts = []
    for (size, budget), rs in groups.items():
        parts.append(f"### {size}, budget {budget:g} s\n\n{table(rs)}")
    return "\n\n".join(parts)


def parse_args(argv):
    """The command line."""
    p = argparse.ArgumentParser(description="Compare itags --improve with the CP-SAT model at equal budgets.")
    p.add_argument("problems", nargs="*", help="problem files or folders of them")
    p.add_argument("--budgets", default="10", help="comma-separated seconds, e.g. 10,30,60 (default 10)")
    p.add_argument("--margin", type=float, default=2.0,
                   help="itags's --time-limit is the budget plus this (default 2 s)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="CP-SAT workers (default: all cores)")
    p.add_argument("--seed", type=int, default=0, help="seed of both methods (default 0)")
    p.add_argument("--itags", help="the itags binary (default: target/release/itags, else PATH)")
    p.add_argument("--out-dir", help="where the solutions go (default: a temporary folder)")
    p.add_argument("--results", help="JSON-lines file of the raw results (default: OUT_DIR/results.jsonl)")
    p.add_argument("--table-from", help="print the tables of a results file and run nothing")
    p.add_argument("--cpsat-from", help="take CP-SAT's results from this earlier results file (the same "
                   "problems and budgets) and run itags only: to compare a new itags with the same CP-SAT runs")
    args = p.parse_args(argv)
    try:
        args.budgets = [float(b) for b in args.budgets.split(",")]
    except ValueError:
        p.error(f"--budgets {args.budgets!r}: expected numbers separated by commas")
    if any(b <= 0 for b in args.budgets):
        p.error("--budgets: every budget must be above 0")
    if not args.problems and not args.table_from:
        p.error("name problem files or folders (or --table-from FILE)")
    return args


def main(argv=None):
    """Runs the comparison (or reprints one) and prints the tables."""
    args = parse_args(argv)
    if args.table_from:
        records = [json.loads(line) for line in Path(args.table_from).read_text().splitlines() if line]
        print(report(records))
        return 0
    itags = find_itags(args.itags)
    out_dir = Path(args.out_dir or tempfile.mkdtemp(prefix="cpsat-compare-"))
    out_dir.mkdir(parents=True, exist_ok=True)
    results = Path(args.results or out_dir / "results.jsonl")
    records = []
    reused = cpsat_records(args.cpsat_from) if args.cpsat_from else None
    with results.open("w") as log:
        for budget in args.budgets:
            for problem in problem_files(args.problems):
                earlier = None
                if reused is not None:
                    key = (size_label(problem), Path(problem).stem, float(budget))
                    if key not in reused:
                        print(f"--cpsat-from {args.cpsat_from}: no record of {problem} at {budget:g} s",
                              file=sys.stderr)
                        return 2
                    earlier = reused[key]
                r = compare_one(args, itags, problem, budget, out_dir, earlier)
                records.append(r)
                log.write(json.dumps(r) + "\n")
                log.flush()
                print(f"{r['instance']} at {budget:g} s: itags {cell(r['itags_makespan'], r['itags_verified'])}, "
                      f"CP-SAT {cell(r['cpsat_makespan'], r['cpsat_verified'])}: {winner(r)}", file=sys.stderr)
    print(f"raw results: {results}", file=sys.stderr)
    print(report(records))
    return 1 if any(invalid(r, m) for r in records for m in ("itags", "cpsat")) else 0


def invalid(r, method):
    """Whether `method` gave an answer that `itags verify` rejected (no
    answer at all, a limit, is not invalid)."""
    return r[f"{method}_makespan"] is not None and not r[f"{method}_verified"]


if __name__ == "__main__":
    sys.exit(main())

"""Good citizenship: the GIL is released while solving, and Ctrl-C stops a
long solve."""

import os
import signal
import threading
import time

import pytest

import itags


def long_problem():
    """A problem that takes ITAGS far longer than these tests wait when it
    keeps improving its answer."""
    return itags.generate("icra2021", seed=4, robots=12, tasks=40)[0]


LONG = dict(time_limit=600, improve=600)


def test_other_threads_run_while_solving():
    problem = long_problem()
    done = threading.Event()
    ticks = []

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        # A solve that stops on its own, with a short improvement budget.
        solution = itags.solve(problem, time_limit=600, improve=1.0)
    finally:
        done.set()
        counter.join()
    assert solution["status"] == "solved"
    assert itags.verify(problem, solution) == []
    # With the GIL held for the whole second, the counter would not have
    # ticked at all after its first slice.
    assert len(ticks) > 100


def test_ctrl_c_stops_a_long_solve():
    problem = long_problem()
    started = time.monotonic()
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            itags.solve(problem, **LONG)
    finally:
        timer.cancel()
    elapsed = time.monotonic() - started
    # Uninterrupted, this solve runs for 600 s. How fast it stops is
    # measured by bench/interrupt.py, not here (this machine is shared).
    assert elapsed < 60, elapsed
    # The interpreter is fine afterwards, and so is the next solve.
    assert itags.solve(problem, time_limit=600, improve=0.2)["status"] == "solved"


def test_many_solves_in_parallel_threads_agree_with_one():
    problems = itags.generate("icra2021", count=4, seed=20, robots=4, tasks=8)
    alone = [itags.to_json(itags.solve(p, seed=1)["allocation"]) for p in problems]
    results = [None] * len(problems)

    def run(i):
        results[i] = itags.to_json(itags.solve(problems[i], seed=1)["allocation"])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(problems))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == alone


def test_progress_reports_the_search_as_it_goes():
    problem = long_problem()
    reports = []
    solution = itags.solve(problem, time_limit=600, improve=1.5, progress=reports.append)
    assert solution["status"] == "solved"
    assert len(reports) >= 3, reports
    assert set(reports[0]) == {"seconds", "expanded", "generated", "open", "best_apr", "incumbent"}
    seconds = [r["seconds"] for r in reports]
    assert seconds == sorted(seconds)
    # While improving, the incumbent is the best makespan so far: it never
    # rises, and the answer is at most the last one reported.
    incumbents = [r["incumbent"] for r in reports if r["incumbent"] is not None]
    assert incumbents and incumbents == sorted(incumbents, reverse=True)
    assert solution["makespan"] <= incumbents[-1] + 1e-9


def test_an_exception_in_progress_stops_the_solve_and_is_raised():
    problem = long_problem()
    calls = []

    def stop(report):
        calls.append(report)
        raise RuntimeError("enough")

    started = time.monotonic()
    with pytest.raises(RuntimeError, match="enough"):
        itags.solve(problem, **LONG, progress=stop)
    assert len(calls) == 1
    assert time.monotonic() - started < 60

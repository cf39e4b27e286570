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

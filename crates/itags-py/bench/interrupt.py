"""How long Ctrl-C takes to stop a long solve: the time from SIGINT to
KeyboardInterrupt, over repeated trials, for each algorithm.

    python crates/itags-py/bench/interrupt.py [TRIALS]

Prints the median, the fastest and the slowest per algorithm. The goal is
well under a second (issue 16).
"""

import os
import signal
import statistics
import sys
import threading
import time
import warnings

import itags

warnings.simplefilter("ignore", itags.ProblemWarning)
TRIALS = int(sys.argv[1]) if len(sys.argv) > 1 else 10
problem = itags.generate("icra2021", seed=4, robots=12, tasks=40)[0]
big = itags.generate("icra2021", seed=5, robots=80, tasks=300)[0]
RUNS = {
    "itags (improving)": (problem, dict(improve=600)),
    "itags": (big, dict()),
    "sequential": (big, dict(algorithm="sequential")),
    "exact": (problem, dict(algorithm="exact")),
    "cfla": (big, dict(algorithm="cfla")),
    "cfla2": (big, dict(algorithm="cfla2")),
}

for name, (p, keywords) in RUNS.items():
    latencies = []
    for trial in range(TRIALS):
        fired = []

        def interrupt():
            fired.append(time.monotonic())
            os.kill(os.getpid(), signal.SIGINT)

        timer = threading.Timer(0.5, interrupt)
        timer.start()
        try:
            itags.solve(p, time_limit=600, **keywords)
            timer.cancel()
            print(f"{name}: finished before the interrupt; not measured")
            break
        except KeyboardInterrupt:
            latencies.append(time.monotonic() - fired[0])
    if latencies:
        print(
            f"{name:18} median {1000 * statistics.median(latencies):7.1f} ms, "
            f"min {1000 * min(latencies):7.1f} ms, max {1000 * max(latencies):7.1f} ms "
            f"({len(latencies)} trials)"
        )

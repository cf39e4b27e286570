"""Solve a generated problem, print who does what, and draw the schedule.

    pip install .            # from the repository root
    python examples/python/quickstart.py

The Gantt chart needs matplotlib (`pip install matplotlib`); without it the
script says so and prints the schedule instead.
"""

import warnings

import itags

# icra2021 problems keep the paper's `speed` and `map_class` traits, which no
# task requires; validation would say so for every problem.
warnings.simplefilter("ignore", itags.ProblemWarning)

# An emergency-response problem of the paper's kind: 6 robots, 12 tasks.
problem = itags.generate("icra2021", seed=7, robots=6, tasks=12)[0]
solution = itags.solve(problem, seed=1)
print(f"{problem['name']}: {solution['status']}, makespan {solution['makespan']:.1f} s")
assert itags.verify(problem, solution) == [], "the verifier disagrees"

for task, robots in solution["allocation"].items():
    print(f"  {task:28} {', '.join(robots) or '(no robot)'}")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed (pip install matplotlib): no chart drawn")
    for t in sorted(solution["tasks"], key=lambda t: t["start"]):
        print(f"  {t['start']:8.1f} to {t['end']:8.1f} s  {t['name']}")
else:
    robots = [r["name"] for r in problem["robots"]]
    fig, ax = plt.subplots(figsize=(10, 0.5 * len(robots) + 1.5))
    for row, robot in enumerate(robots):
        # Travel legs in grey, task work in colour.
        legs = next(r["legs"] for r in solution["robots"] if r["name"] == robot)
        for leg in legs:
            ax.barh(row, leg["arrive"] - leg["depart"], left=leg["depart"], color="0.8")
        for t in solution["tasks"]:
            if robot in t["coalition"]:
                ax.barh(row, t["end"] - t["start"], left=t["start"])
                ax.text(t["start"], row, t["name"], va="center", fontsize=6)
    ax.set_yticks(range(len(robots)), robots)
    ax.invert_yaxis()
    ax.set_xlabel("time (s)")
    ax.axvline(solution["makespan"], color="k", linestyle="--", linewidth=1)
    ax.set_title(f"{problem['name']}: makespan {solution['makespan']:.1f} s")
    fig.tight_layout()
    fig.savefig("quickstart-gantt.png", dpi=150)
    print("wrote quickstart-gantt.png")

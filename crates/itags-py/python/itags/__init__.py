"""itags: trait-based task allocation, scheduling and motion planning for
heterogeneous robot teams, after "An Interleaved Approach to Trait-Based Task
Allocation and Scheduling" (Neville, Messing et al., ICRA 2021).

Documents are plain Python data shaped as the JSON formats say (docs/format.md):
a problem is what ``json.load`` gives for an ``itags-problem/1`` file, and
``solve`` returns the ``itags-solution/1`` document that ``itags solve``
writes. Every function also takes a path or JSON text where it takes a
document.

    >>> import itags
    >>> problem = itags.generate("icra2021", seed=3, robots=4, tasks=6)[0]
    >>> solution = itags.solve(problem, seed=1)
    >>> solution["status"], itags.verify(problem, solution)
    ('solved', [])

TETAQ = (1 - alpha) * APR + alpha * NSQ: alpha = 0 is pure APR (the share of
required traits unmet), alpha = 1 pure NSQ (the normalised makespan). This is
the paper's prose, experiments and code; its Eq. (4) prints the weights the
other way round.
"""

from ._native import (
    ProblemWarning,
    ValidationError,
    __version__,
    generate,
    path,
    read_results,
    render,
    run,
    schedule,
    set_max_file_size,
    solve,
    to_json,
    validate,
    verify,
)

__all__ = [
    "ProblemWarning",
    "ValidationError",
    "__version__",
    "generate",
    "path",
    "read_results",
    "render",
    "run",
    "schedule",
    "set_max_file_size",
    "solve",
    "to_json",
    "validate",
    "verify",
]

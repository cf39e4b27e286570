#!/usr/bin/env python3
"""A CP-SAT model of an open-map itags problem, as a benchmark of itags.

Reads an ``itags-problem/1`` file whose map is ``"open"``, builds a CP-SAT
model of exactly the semantics itags schedules by (docs/format.md, "Meaning
of a schedule"; crates/itags/src/schedule/), solves it within a time budget
and writes an ``itags-solution/1`` file that ``itags verify`` accepts.

The model (README.md in this folder says more):

* a Boolean ``x[r, t]`` per robot and task, only for robots that have some
  trait the task requires (any other member could only add constraints);
  the coalition's summed traits meet each requirement;
* one start and one end per task, shared by all members (a synchronised
  start); a member's arrival is no later than the start;
* per robot a circuit through its start node and the tasks it does, whose
  arcs carry the travel time from the previous task's ``to`` (or the
  robot's ``at``) to the next task's ``from``; a redundant NoOverlap of
  the robot's optional intervals;
* precedence, mutex pairs (one Boolean per pair), milestones without
  robots, and the makespan (the latest end) as the objective.

CP-SAT needs integers, so times are counted in units of ``--time-unit``
seconds, every duration and travel time rounded UP: any integer solution
is then a real schedule. The allocation and order it gives are re-timed
exactly in floating point (the forward pass itags uses), so the written
makespan is the real one, directly comparable with itags's answers.

Exit status, as itags: 0 solved, 1 bad input or infeasible, 3 the time
limit came before any solution.
"""

import argparse
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from fractions import Fraction

# Relative shortfall of a trait sum that still meets a requirement: the
# value of itags's TRAIT_TOLERANCE (crates/itags/src/problem/traits.rs).
TRAIT_TOLERANCE = Fraction(1, 10**9)
# The largest decimal scale tried to make trait values integers.
MAX_TRAIT_DIGITS = 6
# Integers in the model stay well inside int64 (CP-SAT's limit).
MAX_MODEL_INT = 2**60

PROBLEM_FORMAT = "itags-problem/1"
SOLUTION_FORMAT = "itags-solution/1"


class InputError(Exception):
    """A problem file this model cannot read or does not support."""


# ---------------------------------------------------------------------------
# Reading the problem.


@dataclass
class Task:
    """One task: its requirement vector, duration and end points."""

    name: str
    requires: list  # one number per trait
    duration: float
    start_point: tuple  # the task's `from`
    end_point: tuple  # the task's `to`

    def is_milestone(self):
        """A task that requires nothing: it needs no robot."""
        return all(v <= 0 for v in self.requires)


@dataclass
class Robot:
    """One robot: where it starts, its speed and its trait vector."""

    name: str
    at: tuple
    speed: float
    traits: list  # one number per trait


@dataclass
class Problem:
    """What the model needs of an itags problem, names resolved."""

    name: str
    traits: list
    robots: list
    tasks: list
    precedence: list = field(default_factory=list)  # (a, b) task indices
    mutex: list = field(default_factory=list)  # (a, b) task indices


def _point(value, places, what):
    """A point given as [x, y] or as a place name; `what` names the item."""
    if isinstance(value, str):
        if value not in places:
            raise InputError(f"{what}: unknown place \"{value}\"")
        value = places[value]
    ok = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(c, (int, float)) and math.isfinite(c) for c in value)
    )
    if not ok:
        raise InputError(f"{what}: expected a point [x, y] or a place name, got {value!r}")
    return (float(value[0]), float(value[1]))


def _trait_vector(amounts, traits, what):
    """A trait object (name to amount) as one number per listed trait."""
    amounts = amounts or {}
    for name, v in amounts.items():
        if name not in traits:
            raise InputError(f"{what}: trait \"{name}\" is not in the problem's traits")
        if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            raise InputError(f"{what}: trait \"{name}\" is {v!r}; it must be a number >= 0")
    return [float(amounts.get(name, 0)) for name in traits]


def _task_index(name, index, what):
    """The index of task `name`, or an error naming the pair at fault."""
    if name not in index:
        raise InputError(f"{what}: unknown task \"{name}\"")
    return index[name]


def _check_supported(doc):
    """Refuses what this model does not cover, naming it."""
    if doc.get("format") != PROBLEM_FORMAT:
        raise InputError(f"format is {doc.get('format')!r}; expected \"{PROBLEM_FORMAT}\"")
    if doc.get("map") != "open":
        kind = "a map object" if isinstance(doc.get("map"), dict) else repr(doc.get("map"))
        raise InputError(
            f"map is {kind}: this CP-SAT model supports only \"map\": \"open\" "
            "(straight-line travel); polygon, RoboCup and ROS maps need motion planning"
        )


def read_problem(path):
    """Reads an itags-problem/1 file with an open map into a `Problem`.

    Run `itags validate` for a full check; this reads what the model needs
    and refuses, naming the item, what it cannot use.
    """
    with open(path, encoding="utf-8") as f:
        try:
            doc = json.load(f)
        except json.JSONDecodeError as e:
            raise InputError(f"{path}: not JSON: {e}") from e
    if not isinstance(doc, dict):
        raise InputError(f"{path}: the top level must be an object")
    _check_supported(doc)
    traits = list(doc.get("traits", []))
    places = doc.get("places", {})
    species = {}
    for i, s in enumerate(doc.get("species", [])):
        what = f"species[{i}] (species \"{s.get('name')}\")"
        speed = s.get("speed")
        if not isinstance(speed, (int, float)) or not speed > 0:
            raise InputError(f"{what}: speed {speed!r} must be a number > 0")
        species[s["name"]] = (float(speed), _trait_vector(s.get("traits"), traits, what))
    robots = []
    for i, r in enumerate(doc.get("robots", [])):
        what = f"robots[{i}] (robot \"{r.get('name')}\")"
        if r.get("species") not in species:
            raise InputError(f"{what}: unknown species \"{r.get('species')}\"")
        speed, vector = species[r["species"]]
        robots.append(Robot(r["name"], _point(r.get("at"), places, what + ".at"), speed, vector))
    tasks = []
    for i, t in enumerate(doc.get("tasks", [])):
        what = f"tasks[{i}] (task \"{t.get('name')}\")"
        duration = t.get("duration")
        if not isinstance(duration, (int, float)) or not duration >= 0:
            raise InputError(f"{what}: duration {duration!r} must be a number >= 0")
        start = _point(t.get("from"), places, what + ".from")
        end = _point(t["to"], places, what + ".to") if "to" in t else start
        requires = _trait_vector(t.get("requires"), traits, what + ".requires")
        tasks.append(Task(t["name"], requires, float(duration), start, end))
    index = {t.name: k for k, t in enumerate(tasks)}
    problem = Problem(doc["name"], traits, robots, tasks)
    for key in ("precedence", "mutex"):
        for i, pair in enumerate(doc.get(key, [])):
            what = f"{key}[{i}]"
            a, b = (_task_index(n, index, what) for n in pair)
            getattr(problem, key).append((a, b))
    return problem


# ---------------------------------------------------------------------------
# Times: real seconds, and integer units for the model.


def travel_time(robot, a, b):
    """Seconds robot `robot` takes along the straight line from a to b."""
    return math.hypot(b[0] - a[0], b[1] - a[1]) / robot.speed


def exec_time(robot, task):
    """The task's time with `robot` in its coalition: duration plus the
    robot's move from `from` to `to` (itags: the slowest member sets it)."""
    return task.duration + travel_time(robot, task.start_point, task.end_point)


def units_up(seconds, unit):
    """`seconds` as a whole number of `unit`s, rounded up (never less)."""
    n = math.ceil(seconds / unit)
    while n * unit < seconds:  # guard against the division rounding down
        n += 1
    return n


@dataclass
class Timing:
    """Integer times of the model, and how much rounding up added.

    `extra[t]` bounds, in units, what rounding added to the longest chain
    of constraints through task t: its own execution time's rounding plus
    the largest rounding of any travel into it.
    """

    unit: float
    exec: dict  # (r, t) -> units; (None, t) for a milestone
    leg: dict  # (r, prev or None, t) -> units
    extra: list
    horizon: int


def candidates(problem):
    """Per task, the robots that have some trait it requires (only those
    can help meet it; a robot that brings nothing only adds constraints)."""
    out = []
    for task in problem.tasks:
        out.append(
            [
                r
                for r, robot in enumerate(problem.robots)
                if any(need > 0 and have > 0 for need, have in zip(task.requires, robot.traits))
            ]
        )
    return out


def timing(problem, cands, unit):
    """The model's integer times, rounded up, and the rounding they carry."""
    tasks, robots = problem.tasks, problem.robots
    exec_units, legs = {}, {}
    extra = [0.0] * len(tasks)
    own = [[t for t in range(len(tasks)) if r in cands[t]] for r in range(len(robots))]
    for t, task in enumerate(tasks):
        err = 0.0
        for r in cands[t] or [None]:
            real = task.duration if r is None else exec_time(robots[r], task)
            exec_units[(r, t)] = units_up(real, unit)
            err = max(err, exec_units[(r, t)] - real / unit)
        extra[t] += err
    for r, mine in enumerate(own):
        robot = robots[r]
        for t in mine:
            for prev in [None] + mine:
                if prev == t:
                    continue
                a = robot.at if prev is None else tasks[prev].end_point
                real = travel_time(robot, a, tasks[t].start_point)
                legs[(r, prev, t)] = units_up(real, unit)
    # The largest travel rounding into each task, added to its exec rounding.
    into = [0.0] * len(tasks)
    for (r, prev, t), n in legs.items():
        a = robots[r].at if prev is None else tasks[prev].end_point
        into[t] = max(into[t], n - travel_time(robots[r], a, tasks[t].start_point) / unit)
    extra = [e + i for e, i in zip(extra, into)]
    horizon = horizon_units(len(tasks), exec_units, legs)
    return Timing(unit, exec_units, legs, extra, horizon)


def horizon_units(n_tasks, exec_units, legs):
    """An upper bound on the best makespan in units: every task one after
    another, each after its longest possible travel and execution. Any
    allocation's earliest schedule has a longest chain shorter than this,
    so no solution the search needs is cut off."""
    worst = [0] * n_tasks
    for (_, t), n in exec_units.items():
        worst[t] = max(worst[t], n)
    travel = [0] * n_tasks
    for (_, _, t), n in legs.items():
        travel[t] = max(travel[t], n)
    return sum(worst) + sum(travel) + 1


# ---------------------------------------------------------------------------
# Traits as integers.


def trait_scale(problem):
    """A power of ten that makes every trait value an integer, and whether
    it is exact. Without one within MAX_TRAIT_DIGITS decimals the values
    are rounded conservatively (robots' down, requirements up): every
    coalition the model accepts then meets the real requirement, but one
    that meets it only within that rounding may be missed."""
    values = [v for robot in problem.robots for v in robot.traits]
    values += [v for task in problem.tasks for v in task.requires]
    exact = [Fraction(repr(v)) for v in values]
    for digits in range(MAX_TRAIT_DIGITS + 1):
        scale = 10**digits
        if all((q * scale).denominator == 1 for q in exact):
            return scale, True
    return 10**MAX_TRAIT_DIGITS, False


def trait_rows(problem, cands):
    """Per task, the linear requirements: (trait name, {robot: amount},
    needed) in integers, meaning sum(amount * x[r, t]) >= needed."""
    scale, exact = trait_scale(problem)
    rows = []
    for t, task in enumerate(problem.tasks):
        for u, need in enumerate(task.requires):
            if need <= 0:
                continue
            have = {r: math.floor(Fraction(repr(problem.robots[r].traits[u])) * scale)
                    for r in cands[t]}
            # Met when the sum is at least need * (1 - TRAIT_TOLERANCE).
            needed = math.ceil(Fraction(repr(need)) * scale * (1 - TRAIT_TOLERANCE))
            if sum(have.values()) > MAX_MODEL_INT:
                raise InputError(
                    f"task \"{task.name}\": trait \"{problem.traits[u]}\" amounts are "
                    "too large for CP-SAT's 64-bit integers at this precision"
                )
            rows.append((t, problem.traits[u], have, needed))
    return rows, exact


# ---------------------------------------------------------------------------
# The model.


@dataclass
class Model:
    """The CP-SAT model and the variables the answer is read from."""

    cp: object
    x: dict  # (r, t) -> BoolVar
    start: list
    end: list
    makespan: object
    arcs: dict  # (r, prev or None, t) -> BoolVar
    timing: Timing
    traits_exact: bool


def reachable(problem):
    """after[a]: the tasks that precedence puts after task a (transitively)."""
    succ = [[] for _ in problem.tasks]
    for a, b in problem.precedence:
        succ[a].append(b)
    after = []
    for a in range(len(problem.tasks)):
        seen, stack = set(), list(succ[a])
        while stack:
            b = stack.pop()
            if b not in seen:
                seen.add(b)
                stack.extend(succ[b])
        after.append(seen)
    return after


def add_tasks(cp, problem, cands, tm):
    """Start, end and size of every task; members' execution times."""
    h = tm.horizon
    start, end, size, x = [], [], [], {}
    for t, task in enumerate(problem.tasks):
        s = cp.new_int_var(0, h, f"start[{task.name}]")
        e = cp.new_int_var(0, h, f"end[{task.name}]")
        if not cands[t]:
            # A milestone: no robot, exactly its duration.
            d = cp.new_constant(tm.exec[(None, t)])
        else:
            lo = min(tm.exec[(r, t)] for r in cands[t])
            hi = max(tm.exec[(r, t)] for r in cands[t])
            d = cp.new_int_var(lo, hi, f"size[{task.name}]")
            for r in cands[t]:
                x[(r, t)] = cp.new_bool_var(f"x[{problem.robots[r].name},{task.name}]")
                # The slowest member's move from `from` to `to` sets the size.
                cp.add(d >= tm.exec[(r, t)]).only_enforce_if(x[(r, t)])
        cp.add(e == s + d)
        start.append(s)
        end.append(e)
        size.append(d)
    return start, end, size, x


def add_traits(cp, problem, rows, x):
    """Every coalition meets its task's requirements."""
    for t, trait, have, needed in rows:
        if sum(have.values()) < needed:
            raise InputError(
                f"task \"{problem.tasks[t].name}\": no coalition of the robots with its traits "
                f"reaches its requirement of \"{trait}\""
            )
        cp.add(sum(a * x[(r, t)] for r, a in have.items() if a > 0) >= needed)


def add_sequences(cp, problem, cands, tm, start, end, size, x):
    """Per robot, a circuit through its start node (0) and its tasks, with
    travel times on the arcs; arcs that precedence forbids are left out."""
    after = reachable(problem)
    arcs = {}
    for r, robot in enumerate(problem.robots):
        mine = [t for t in range(len(problem.tasks)) if r in cands[t]]
        if not mine:
            continue
        node = {t: k + 1 for k, t in enumerate(mine)}
        idle = cp.new_bool_var(f"idle[{robot.name}]")
        circuit = [(0, 0, idle)]
        for t in mine:
            # A task the robot does not do is a self-loop; one it does
            # means the robot is not idle (so its tasks hang off node 0).
            circuit.append((node[t], node[t], ~x[(r, t)]))
            cp.add_implication(x[(r, t)], ~idle)
            first = cp.new_bool_var(f"first[{robot.name},{problem.tasks[t].name}]")
            circuit.append((0, node[t], first))
            arcs[(r, None, t)] = first
            last = cp.new_bool_var(f"last[{robot.name},{problem.tasks[t].name}]")
            circuit.append((node[t], 0, last))
            # The first arc's travel; and, whatever the way, the robot is no
            # earlier than the straight line from its start (triangle
            # inequality), so this holds for every member.
            cp.add(start[t] >= tm.leg[(r, None, t)]).only_enforce_if(x[(r, t)])
            for p in mine:
                if p == t or p in after[t]:
                    continue  # t must end before p starts: p cannot precede t
                lit = cp.new_bool_var(
                    f"next[{robot.name},{problem.tasks[p].name},{problem.tasks[t].name}]"
                )
                circuit.append((node[p], node[t], lit))
                cp.add(start[t] >= end[p] + tm.leg[(r, p, t)]).only_enforce_if(lit)
                arcs[(r, p, t)] = lit
        cp.add_circuit(circuit)
        # Redundant: the robot's tasks do not overlap.
        intervals = [
            cp.new_optional_interval_var(
                start[t], size[t], end[t], x[(r, t)], f"iv[{robot.name},{problem.tasks[t].name}]"
            )
            for t in mine
        ]
        cp.add_no_overlap(intervals)
    return arcs


def add_pairs(cp, problem, start, end):
    """Precedence (a ends before b starts) and mutex (one of the two first:
    a Boolean per pair, since a zero-length task inside the other's interval
    is an overlap to the verifier, which NoOverlap would not see)."""
    for a, b in problem.precedence:
        cp.add(start[b] >= end[a])
    for i, (a, b) in enumerate(problem.mutex):
        first = cp.new_bool_var(f"mutex[{i}]")
        cp.add(start[b] >= end[a]).only_enforce_if(first)
        cp.add(start[a] >= end[b]).only_enforce_if(~first)


def build_model(problem, unit):
    """The CP-SAT model of `problem` with times in units of `unit` seconds."""
    from ortools.sat.python import cp_model

    cands = candidates(problem)
    for t, task in enumerate(problem.tasks):
        if not cands[t] and not task.is_milestone():
            raise InputError(f"task \"{task.name}\": no robot has any trait it requires")
    tm = timing(problem, cands, unit)
    if tm.horizon > MAX_MODEL_INT:
        raise InputError(f"times too large for --time-unit {unit}: horizon {tm.horizon} units")
    cp = cp_model.CpModel()
    start, end, size, x = add_tasks(cp, problem, cands, tm)
    rows, exact = trait_rows(problem, cands)
    add_traits(cp, problem, rows, x)
    arcs = add_sequences(cp, problem, cands, tm, start, end, size, x)
    add_pairs(cp, problem, start, end)
    makespan = cp.new_int_var(0, tm.horizon, "makespan")
    for e in end:
        cp.add(makespan >= e)
    cp.minimize(makespan)
    return Model(cp, x, start, end, makespan, arcs, tm, exact)


# ---------------------------------------------------------------------------
# From the solver's answer to a real schedule.


def topo_rank(problem):
    """A rank per task that orders precedence (a before b: rank a < rank b)."""
    indeg = [0] * len(problem.tasks)
    succ = [[] for _ in problem.tasks]
    for a, b in problem.precedence:
        succ[a].append(b)
        indeg[b] += 1
    ready = [t for t in range(len(problem.tasks)) if indeg[t] == 0]
    rank = [0] * len(problem.tasks)
    k = 0
    while ready:
        ready.sort()
        t = ready.pop(0)
        rank[t] = k
        k += 1
        for b in succ[t]:
            indeg[b] -= 1
            if indeg[b] == 0:
                ready.append(b)
    return rank


def read_answer(problem, model, solver):
    """The allocation (task -> robots in problem order) and the task order
    (by the integer start, then end, then precedence rank)."""
    coalition = [
        [r for r in range(len(problem.robots))
         if (r, t) in model.x and solver.boolean_value(model.x[(r, t)])]
        for t in range(len(problem.tasks))
    ]
    rank = topo_rank(problem)
    starts = [solver.value(s) for s in model.start]
    ends = [solver.value(e) for e in model.end]
    order = sorted(range(len(problem.tasks)), key=lambda t: (starts[t], ends[t], rank[t], t))
    return coalition, order


def retime(problem, coalition, order):
    """Earliest real start and end of every task under `order`: the forward
    pass of itags's scheduler (crates/itags/src/schedule/pass.rs): a task
    starts when its predecessors, its mutex partners earlier in the order
    and its last member to arrive allow; it takes its duration plus the
    slowest member's move from `from` to `to`."""
    n = len(problem.tasks)
    pos = {t: i for i, t in enumerate(order)}
    preds = [[] for _ in range(n)]
    for a, b in problem.precedence:
        preds[b].append(a)
    partners = [[] for _ in range(n)]
    for a, b in problem.mutex:
        partners[a].append(b)
        partners[b].append(a)
    free = [0.0] * len(problem.robots)
    where = [robot.at for robot in problem.robots]
    start, end = [0.0] * n, [0.0] * n
    for t in order:
        task = problem.tasks[t]
        st = 0.0
        for a in preds[t]:
            if pos[a] > pos[t]:
                raise ValueError(f"order puts task \"{task.name}\" before its predecessor")
            st = max(st, end[a])
        for m in partners[t]:
            if pos[m] < pos[t]:
                st = max(st, end[m])
        run = task.duration
        for r in coalition[t]:
            robot = problem.robots[r]
            st = max(st, free[r] + travel_time(robot, where[r], task.start_point))
            run = max(run, exec_time(robot, task))
        start[t], end[t] = st, st + run
        for r in coalition[t]:
            free[r], where[r] = end[t], task.end_point
    return start, end


def _path(a, b):
    """A straight path from a to b: one point when they coincide."""
    return [list(a)] if a == b else [list(a), list(b)]


def solution_document(problem, coalition, order, start, end, stats):
    """The itags-solution/1 document of a timed allocation (as itags writes
    one: tasks in schedule order, legs departing when the previous task
    ends and arriving after the straight-line travel)."""
    robots, tasks = problem.robots, problem.tasks
    plans = []
    for t in order:
        task = tasks[t]
        plans.append({
            "name": task.name,
            "coalition": [robots[r].name for r in coalition[t]],
            "start": start[t],
            "end": end[t],
            "paths": {robots[r].name: _path(task.start_point, task.end_point) for r in coalition[t]},
        })
    robot_plans = []
    for r, robot in enumerate(robots):
        legs, at, free = [], robot.at, 0.0
        for t in order:
            if r not in coalition[t]:
                continue
            task = tasks[t]
            legs.append({
                "to_task": task.name,
                "depart": free,
                "arrive": free + travel_time(robot, at, task.start_point),
                "path": _path(at, task.start_point),
            })
            at, free = task.end_point, end[t]
        robot_plans.append({"name": robot.name, "legs": legs})
    return {
        "format": SOLUTION_FORMAT,
        "problem": problem.name,
        "status": "solved",
        "makespan": max(end, default=0.0),
        "allocation": {tasks[t].name: [robots[r].name for r in coalition[t]]
                       for t in sorted(range(len(tasks)), key=lambda t: tasks[t].name)},
        "tasks": plans,
        "robots": robot_plans,
        "stats": stats,
    }


def unsolved_document(problem, status, reason, stats):
    """A solution file saying there is no solution, and why."""
    return {
        "format": SOLUTION_FORMAT,
        "problem": problem.name,
        "status": status,
        "reason": reason,
        "stats": stats,
    }


# ---------------------------------------------------------------------------
# Bounds.


def lower_bound_seconds(model, bound_units):
    """A sound lower bound, in seconds, on the REAL problem's optimum.

    CP-SAT's bound holds for the integer model, whose times are rounded up,
    so it may exceed the real optimum: it is not a bound as it stands. But
    take the real optimum's allocation and order: in the integer model each
    of its times grows by less than one unit of rounding, and its longest
    chain passes each task once, with one execution time and at most one
    travel (or a precedence or mutex arc, not rounded) into it. So its
    integer makespan is at most the real optimum plus sum(extra) units,
    and the integer optimum, which CP-SAT's bound does not exceed, is no
    larger. Hence real optimum >= (bound - sum(extra)) * unit. It is
    rounded down (the float below), never up.

    Only when the traits were scaled exactly: with conservative rounding
    the model may miss coalitions, and then no bound is claimed (None).
    """
    if not model.traits_exact:
        return None
    units = math.floor(bound_units - sum(model.timing.extra))
    if units <= 0:
        return 0.0
    return math.nextafter(units * model.timing.unit, 0.0)


# ---------------------------------------------------------------------------
# Running it.


def parse_args(argv):
    """The command line."""
    p = argparse.ArgumentParser(
        description="Solve an open-map itags problem with a CP-SAT model; write an itags-solution/1 file."
    )
    p.add_argument("problem", help="an itags-problem/1 file with \"map\": \"open\"")
    p.add_argument("-o", "--output", default="-", help="solution file (default: standard output)")
    p.add_argument("--time-limit", type=float, default=10.0, help="seconds CP-SAT may search (default 10)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="CP-SAT search workers (default: all cores)")
    p.add_argument("--seed", type=int, default=0, help="CP-SAT random seed (default 0)")
    p.add_argument("--time-unit", type=float, default=1e-3,
                   help="seconds per integer time unit of the model (default 0.001)")
    p.add_argument("--log", action="store_true", help="print CP-SAT's search log on standard error")
    args = p.parse_args(argv)
    if not args.time_limit > 0:
        p.error(f"--time-limit {args.time_limit}: must be above 0")
    if args.workers < 1:
        p.error(f"--workers {args.workers}: must be at least 1")
    if not args.time_unit > 0:
        p.error(f"--time-unit {args.time_unit}: must be above 0")
    return args


def solve(problem, args):
    """Builds and solves the model; returns (document, exit status)."""
    from ortools import __version__ as ortools_version
    from ortools.sat.python import cp_model

    clock = time.monotonic()
    model = build_model(problem, args.time_unit)
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = args.time_limit
    solver.parameters.num_workers = args.workers
    solver.parameters.random_seed = args.seed
    solver.parameters.log_search_progress = args.log
    if args.log:
        solver.log_callback = lambda line: print(line, file=sys.stderr)
    status = solver.solve(model.cp)
    name = solver.status_name(status)
    unit = args.time_unit
    stats = {
        "algorithm": "cpsat",
        "ortools": ortools_version,
        "cpsat_status": name,
        "time_limit": args.time_limit,
        "workers": args.workers,
        "seed": args.seed,
        "time_unit": unit,
        "traits_exact": model.traits_exact,
    }
    solved = status in (cp_model.OPTIMAL, cp_model.FEASIBLE)
    if solved or status == cp_model.UNKNOWN:
        bound = solver.best_objective_bound
        # The integer model's own bound, in seconds: NOT a bound on the real
        # problem (times were rounded up); lower_bound is (see its doc).
        stats["cpsat_bound_seconds"] = bound * unit
        stats["lower_bound"] = lower_bound_seconds(model, bound)
    if solved:
        stats["cpsat_objective_seconds"] = solver.objective_value * unit
    stats["seconds"] = time.monotonic() - clock
    if solved:
        coalition, order = read_answer(problem, model, solver)
        start, end = retime(problem, coalition, order)
        return solution_document(problem, coalition, order, start, end, stats), 0
    if status == cp_model.INFEASIBLE:
        why = "CP-SAT proved the model infeasible: no allocation meets every requirement"
        return unsolved_document(problem, "infeasible", why, stats), 1
    if status == cp_model.UNKNOWN:
        why = f"the time limit of {args.time_limit} s came before CP-SAT found a solution"
        return unsolved_document(problem, "limit", why, stats), 3
    raise RuntimeError(f"CP-SAT ended with status {name}: {solver.response_proto.solution_info}")


def write(doc, output):
    """Writes the document as JSON to `output` ("-": standard output)."""
    text = json.dumps(doc, indent=2) + "\n"
    if output == "-":
        sys.stdout.write(text)
    else:
        with open(output, "w", encoding="utf-8") as f:
            f.write(text)


def summary(doc):
    """One line for standard error: status, makespan and bounds."""
    s = doc["stats"]
    if doc["status"] != "solved":
        return f"{doc['status']}: {doc['reason']}"
    lb = s.get("lower_bound")
    lb_text = "none" if lb is None else f"{lb:.3f} s"
    return (
        f"solved: makespan {doc['makespan']:.3f} s (CP-SAT {s['cpsat_status']}, "
        f"objective {s['cpsat_objective_seconds']:.3f} s, lower bound {lb_text}), "
        f"{s['seconds']:.2f} s"
    )


def main(argv=None):
    """Entry point: returns the exit status."""
    args = parse_args(argv)
    try:
        import ortools  # noqa: F401
    except ImportError:
        print("error: ortools is not installed (pip install ortools)", file=sys.stderr)
        return 2
    try:
        problem = read_problem(args.problem)
        doc, code = solve(problem, args)
    except InputError as e:
        print(f"{args.problem}: error: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    write(doc, args.output)
    print(summary(doc), file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())

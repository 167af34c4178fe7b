"""Greedy zone sides for fixed alternative choices: the anytime solve's fast construction.

With every robot's alternatives fixed (its order, positions and paths: e.g.
:func:`~robocell_cli.solve.anytime.default_choices`), what is left of the time problem at a
given cycle time is the side of every collision zone (the order variable x_k of the
disjunction (3.14)-(3.22)).  On 12-robot cells a MILP over those sides, on the model with
every alternative, takes minutes; this module decides them greedily instead, like list
scheduling:

1. :func:`restrict_to_choices`: the cell with only the chosen position and path of every
   vertex, and only the zones, compatible positions and links of that choice (a model a
   fifth of the size on the generated 12-robot cells).
2. :func:`greedy_zone_sides`: the fastest schedule at the cycle time with no zones (an LP);
   of the declared zones its phases violate, the earliest of each pair of robots gets the
   side that needs the shorter wait (:func:`greedy_side`: the phase that starts later
   waits for the other), fixed; the LP is solved again with those sides, and so on until
   no zone is violated.  Sides once fixed stay fixed, so each round is an LP.  If an LP is
   infeasible (the greedy sides shut out the cycle time), the time MILP of the restricted
   cell with all its zones at once, sides free, gives its first solution instead.  (Its
   zones added lazily instead took longer on the 12-robot cells: the MILP rounds add up,
   and with the sides found so far kept, the new ones were mostly infeasible.)

The schedule returned satisfies every declared zone of the full cell that its choices
make active (checked with :func:`~robocell_cli.schedule.timeline.zones_too_close` on the
full graph); the caller reads the zone sides from its times.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from robocell_cli.cell.graph import CellGraph, Resolution, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.milp.build import build_time_milp
from robocell_cli.milp.extract import read_schedule
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import separating_shifts, time_tolerance, zones_too_close
from robocell_cli.solve.optimise import fastest_model

Choices = Mapping[tuple[str, int, int], float]
"""(kind, graph vertex, index) -> 0 or 1, for every position x_iq and path y_it."""

SolveFunction = Callable[[LinearModel, float, float], SolveResult]
"""(model, seconds, relative gap) -> result: the caller's solver (limits, interrupt)."""


def _chosen(choices: Choices, kind: str, vertex: int) -> int | None:
    """Index of the chosen alternative of ``kind`` of a graph vertex, if one is fixed."""
    for (k, i, index), value in choices.items():
        if k == kind and i == vertex and value > 0.5:
            return index
    return None


def restrict_to_choices(graph: CellGraph, choices: Choices) -> CellGraph:
    """The graph of the cell with every vertex reduced to its chosen position and path.

    Vertices keep their names and order (so graph indices and a schedule's names carry over
    to the full graph), each path keeps its label as its name, and a zone or compatible
    pair survives only if each of its sides names the chosen alternative (or none).
    """
    cell = graph.cell
    data: dict[str, Any] = cell.model_dump(by_alias=True, exclude_none=True)
    index_of = {v.name: v.index for v in graph.vertices}
    position_name: dict[str, str] = {}
    path_names: dict[str, set[str]] = {}
    for r, robot in enumerate(cell.robots):
        for k, vertex in enumerate(robot.vertices):
            i = index_of[vertex.name]
            out = data["robots"][r]["vertices"][k]
            q = _chosen(choices, "position", i)
            if vertex.positions is not None and q is not None:
                out["positions"] = [out["positions"][q]]
                position_name[vertex.name] = vertex.positions[q].name
            t = _chosen(choices, "path", i)
            if vertex.paths is not None and t is not None:
                label = vertex.path_label(t)
                out["paths"] = [{**out["paths"][t], "name": label}]
                path_names[vertex.name] = {label}

    def kept(side: Mapping[str, Any]) -> bool:
        name = side["vertex"]
        if side.get("position") is not None and name in position_name:
            return bool(side["position"] == position_name[name])
        if side.get("path") is not None and name in path_names:
            return side["path"] in path_names[name]
        return True

    data["collision_zones"] = [
        z for z in data.get("collision_zones", []) if all(kept(s) for s in z["between"])
    ]
    data["compatible_positions"] = [
        c for c in data.get("compatible_positions", []) if all(kept(s) for s in c["between"])
    ]
    return build_graph(Cell.model_validate(data))


def greedy_side(graph: CellGraph, schedule: Schedule, res: Resolution) -> int:
    """The side x_k of a zone whose phases overlap in ``schedule``: the one needing the
    smaller wait.

    With the first phase [a_i, b_i], the second [a_j, b_j] and the rows of (3.14)-(3.22)
    ``b_i + eps <= a_j + x_k*omega`` (1) and ``b_j + x_k*omega + eps <= a_i + omega`` (2),
    :func:`~robocell_cli.schedule.timeline.separating_shifts` gives the least x_k keeping
    (1), lo, and the greatest keeping (2), hi; they overlap when lo > hi.  x_k = hi leaves
    (1) short by ``b_i + eps - (a_j + hi*omega)``: the second phase waits that long for the
    first; x_k = lo leaves (2) short by ``b_j + lo*omega + eps - (a_i + omega)``: the
    first phase's next occurrence waits for the second.  The shorter wait wins (ties: lo),
    so the phase that starts later in the timeline is the one delayed, as in list
    scheduling.  Phases that do not overlap keep their order (lo).
    """
    omega = schedule.cycle_time
    eps = graph.safety_gap
    a_i, b_i = schedule.phase_interval(graph, res.first, res.first_phase)
    a_j, b_j = schedule.phase_interval(graph, res.second, res.second_phase)
    lo, hi = separating_shifts((a_i, b_i), (a_j, b_j), omega, eps, time_tolerance(omega))
    if lo <= hi:  # not violated: any separating shift, the nearest to keeping the order
        return lo
    late_first = b_j + lo * omega + eps - (a_i + omega)
    late_second = b_i + eps - (a_j + hi * omega)
    return lo if late_first <= late_second else hi


@dataclass
class GreedyOutcome:
    """A collision-free schedule of the fixed choices, or why there is none.

    Attributes
    ----------
    schedule
        The schedule (its vertex names are those of the full cell), or ``None``.
    graph
        The restricted graph it was solved on.
    rounds
        LP (or MILP) solves made.
    method
        ``greedy`` (every side fixed greedily) or ``restricted MILP`` (the fallback).
    notes
        What happened, for the run's notes.
    """

    schedule: Schedule | None
    graph: CellGraph
    rounds: int = 0
    method: str = ""
    notes: list[str] = field(default_factory=list)


def greedy_zone_sides(
    graph: CellGraph,
    cycle_time: float,
    choices: Choices,
    solve: SolveFunction,
    deadline: float,
) -> GreedyOutcome:
    """A collision-free schedule at ``cycle_time`` s with the alternatives ``choices``
    fixed, its zone sides decided greedily (see the module docstring).

    ``solve`` runs a model within a number of seconds (one thread, the caller's
    interrupt); ``deadline`` is a :func:`time.perf_counter` instant.
    """
    restricted = restrict_to_choices(graph, choices)
    outcome = GreedyOutcome(None, restricted)
    fixed: dict[Resolution, int] = {}  # sides decided (zones met so far)
    schedule: Schedule | None = None
    new: list[Resolution] = []  # zones the last schedule violates
    while True:
        # greedy sides for the earliest violated zone of each pair of robots (an LP: the
        # others may vanish once those phases wait)
        orders = dict(fixed)
        if schedule is not None:
            for res in _earliest_per_pair(restricted, schedule, new):
                orders[res] = greedy_side(restricted, schedule, res)
        seconds = deadline - time.perf_counter()
        if seconds <= 0:
            outcome.notes.append("greedy zone sides: out of time")
            return outcome
        result, found = _fastest(restricted, cycle_time, list(orders), orders, solve, seconds)
        outcome.rounds += 1
        if found is None:
            outcome.notes.append(
                f"greedy zone sides: the LP with {len(orders)} sides fixed is "
                f"{result.status.value}; the restricted time MILP decides every side"
            )
            break
        schedule, fixed = found, orders
        new = zones_too_close(restricted, schedule, fixed.keys())
        if not new:
            return _done(outcome, graph, schedule, "greedy", len(fixed))
    # every zone of the restricted cell at once, sides free: its first solution
    zones = [z.normalised() for z in restricted.collision_zones]
    seconds = deadline - time.perf_counter()
    if seconds <= 0:
        outcome.notes.append("restricted time MILP: out of time")
        return outcome
    result, found = _fastest(restricted, cycle_time, zones, {}, solve, seconds)
    outcome.rounds += 1
    if found is None:
        outcome.notes.append(
            f"restricted time MILP with all {len(zones)} zones: {result.status.value}"
        )
        return outcome
    return _done(outcome, graph, found, "restricted MILP", len(zones))


def _earliest_per_pair(
    graph: CellGraph, schedule: Schedule, zones: list[Resolution]
) -> list[Resolution]:
    """Of each pair of robots, the zone whose earlier phase starts first in ``schedule``."""
    best: dict[tuple[int, int], tuple[float, Resolution]] = {}
    for res in zones:
        robots = (graph.vertices[res.first].robot, graph.vertices[res.second].robot)
        pair = (min(robots), max(robots))
        start = min(
            schedule.phase_interval(graph, res.first, res.first_phase)[0],
            schedule.phase_interval(graph, res.second, res.second_phase)[0],
        )
        if pair not in best or start < best[pair][0]:
            best[pair] = (start, res)
    return [best[pair][1] for pair in sorted(best)]


def _fastest(
    graph: CellGraph,
    cycle_time: float,
    resolutions: list[Resolution],
    orders: Mapping[Resolution, int],
    solve: SolveFunction,
    seconds: float,
) -> tuple[SolveResult, Schedule | None]:
    """The fastest schedule at the cycle time with ``orders`` fixed (first solution)."""
    built = build_time_milp(graph, resolutions)
    tau = 1.0 / cycle_time
    model = fastest_model(built, tau, tau)
    for res, side in orders.items():
        k = built.variables.order[res].index
        model.variables[k] = replace(model.variables[k], lb=float(side), ub=float(side))
    # any schedule will do when integers are left (relative gap 1); the LP is solved exactly
    result = solve(model, seconds, 1.0)
    if not result.status.has_solution:
        return result, None
    return result, read_schedule(built, graph, result, None)


def _done(
    outcome: GreedyOutcome, graph: CellGraph, schedule: Schedule, method: str, zones: int
) -> GreedyOutcome:
    left = zones_too_close(graph, schedule)
    if left:  # the restricted cell lost a zone of the full one (not a heuristic miss)
        outcome.notes.append(f"greedy schedule: {len(left)} zone(s) of the full cell violated")
        return outcome
    outcome.schedule, outcome.method = schedule, method
    outcome.notes.append(
        f"first schedule: the default choices with {method} zone sides "
        f"({zones} zones, {outcome.rounds} solves)"
    )
    return outcome

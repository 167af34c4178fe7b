"""A first schedule at a given cycle time from CP-SAT, without the time MILP.

On the field generator's 8- and 12-robot cells (every pair of robots joined by a hand-over,
every robot choosing its order, positions and paths) neither the time MILP nor the greedy
zone sides find a schedule within minutes, and neither does CP-SAT on the whole model
(:class:`~robocell_cli.solve.anytime.cpsat_model.TimeModel`) within 20 s: the links make
it hard (without them it solves in 1-2 s).  So the robots enter the model a few at a time
(docs/model.md, "Anytime solve", step 1):

1. **Links first.**  The robots enter :data:`ROBOTS_PER_STEP` at a time along the links
   (:func:`insertion_order`), without zones: each solve holds the orders of the robots
   placed before (their times, positions and paths stay free) and is hinted with the last
   solution.
2. **Freeing.**  Where a solve with every order held finds nothing, the held order of each
   of the :data:`SINGLE_TRIES` robots most coupled to the new ones (zones and links) is
   freed alone, then those of the 2, 4, ... most coupled together, then all; if none of
   these gives a solution within its cap, the search starts again from the first robots
   with the next seed (a different first placement).
3. **Zones last.**  With every robot placed and its order held, the zones are added (with
   every order held they take under a second on the field's cells), freeing orders as in
   2. where they do not fit.

A solve that is infeasible with nothing held proves that the rounded model has no
solution: no schedule exists at that cycle time, up to a tick's rounding.  The solves run on
one worker with a fixed seed, so a run is deterministic as long as no time cap binds.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ortools.sat.python import cp_model

from robocell_cli.cell.graph import CellGraph
from robocell_cli.milp.build import robot_cycle_lower_bounds
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import zones_too_close
from robocell_cli.solve.anytime.cpsat_model import Choices, InfeasibleRounding, Order, TimeModel

_log = logging.getLogger("robocell_cli.solve.anytime")

STEP_SECONDS = 5.0
"""Longest solve of a step with every placed robot's order held, s."""

TRY_SECONDS = 2.0
"""Longest solve with held orders freed, s per robot freed."""

SINGLE_TRIES = 4
"""Robots whose held order alone is freed before larger sets are."""

ROBOTS_PER_STEP = 2
"""Robots that enter the model at each step."""


@dataclass
class ConstructionOutcome:
    """What :func:`construct_schedule` found.

    Attributes
    ----------
    schedule
        A schedule that satisfies every declared zone at the cycle time, or ``None``.
    choices
        Its alternatives, (kind, vertex, index) -> 0 or 1 for every position and path of
        the robots that choose (for the master LP); ``None`` without a schedule.
    infeasible
        Whether a solve with nothing held proved the rounded model infeasible (no
        schedule at this cycle time, up to a tick).
    seconds
        Wall-clock time, s.
    notes
        What happened, for the run's notes.
    """

    schedule: Schedule | None = None
    choices: Choices | None = None
    infeasible: bool = False
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)


Solved = tuple[TimeModel, cp_model.CpSolver]
"""A model and the solver holding its solution."""


def construct_schedule(
    graph: CellGraph,
    cycle_time: float,
    seconds: float,
    stop: Callable[[], bool] = lambda: False,
    seed: int = 0,
) -> ConstructionOutcome:
    """A schedule of ``graph`` at ``cycle_time`` s that satisfies every declared zone, found
    by CP-SAT within ``seconds`` s (see the module docstring).

    ``stop`` is polled every 50 ms (e.g. the run's interrupt); the search then ends.

    Raises
    ------
    ValueError
        If the cycle time is shorter than a tick.
    """
    started = time.perf_counter()
    search = _Search(graph, cycle_time, started + seconds, stop, seed)
    outcome = ConstructionOutcome()
    count = len(graph.robots)
    name, shortest = max(robot_cycle_lower_bounds(graph).items(), key=lambda item: item[1])
    if shortest > cycle_time:
        outcome.infeasible = True
        outcome.notes.append(
            f"CP-SAT construction: no schedule at {cycle_time:.6g} s ({name} alone needs "
            f"{shortest:.6g} s)"
        )
        return outcome
    try:
        # place_all restarts by itself until it is out of time or proves infeasibility
        solved = search.place_all()
        if solved is not None:
            built, solver = solved
            schedule, choices = built.read(solver)
            left = zones_too_close(graph, schedule)
            if left:  # a rounding slip would show here, never silently
                outcome.notes.append(f"CP-SAT construction: {len(left)} zone(s) violated")
            else:
                outcome.schedule, outcome.choices = schedule, choices
                outcome.notes.append(
                    f"first schedule: CP-SAT construction in "
                    f"{time.perf_counter() - started:.1f} s ({search.solves} solves, "
                    f"{search.freed} held orders freed, {search.restarts} restarts)"
                )
    except InfeasibleRounding as exc:
        search.infeasible_with = f"({exc})"
    if search.infeasible_with:
        outcome.infeasible = True
        outcome.notes.append(
            f"CP-SAT construction: no schedule at {cycle_time:.6g} s {search.infeasible_with}"
        )
    elif outcome.schedule is None and not outcome.notes:
        outcome.notes.append(
            f"CP-SAT construction: none found in {time.perf_counter() - started:.1f} s "
            f"({search.placed} of {count} robots placed, {search.solves} solves, "
            f"{search.restarts} restarts)"
        )
    outcome.seconds = time.perf_counter() - started
    return outcome


def insertion_order(graph: CellGraph) -> list[int]:
    """The robots in the order they enter the model: along the links (a robot whose
    vertex a link of height 0 leaves before the robot it enters), else in cell order.

    On the field's cells every pair of robots shares a hand-over and these links order
    the robots as a line (a part passes each robot once); a robot placed before the
    robots it receives from would hold an order that they cannot meet.
    """
    before: dict[int, set[int]] = {r.index: set() for r in graph.robots}
    for link in graph.links:
        tail, head = graph.vertices[link.tail].robot, graph.vertices[link.head].robot
        if link.height == 0 and tail != head:
            before[head].add(tail)
    order: list[int] = []
    while len(order) < len(before):
        ready = [r for r in sorted(before) if r not in order and before[r] <= set(order)]
        # a cycle of links: the first robot left in cell order breaks it
        order.append(ready[0] if ready else min(r for r in before if r not in order))
    return order


class _Search:
    """The solves of :func:`construct_schedule`: limits, hints, counts."""

    def __init__(
        self,
        graph: CellGraph,
        cycle_time: float,
        deadline: float,
        stop: Callable[[], bool],
        seed: int,
    ) -> None:
        self.graph = graph
        self.cycle_time = cycle_time
        self.deadline = deadline
        self.stop = stop
        self.seed = seed
        self.hint: dict[str, int] = {}
        self.proven = False
        """Whether the last solve proved its model infeasible."""
        self.infeasible_with = ""
        """Why no schedule exists (set when a model with nothing held is infeasible)."""
        self.placed = 0
        self.solves = 0
        self.freed = 0
        self.restarts = 0

    def out_of_time(self) -> bool:
        return self.stop() or time.perf_counter() >= self.deadline

    def place_all(self) -> Solved | None:
        """Every robot placed (links first, then zones), restarting where stuck; ``None``
        when out of time or proven infeasible (:attr:`infeasible_with`)."""
        count = len(self.graph.robots)
        sequence = insertion_order(self.graph)
        while not self.out_of_time():
            active, zones = min(ROBOTS_PER_STEP, count), False
            orders: dict[int, Order] = {}
            while not self.out_of_time():
                robots = sequence[:active]
                solved = self.step(robots, orders, zones)
                if solved is None:
                    break
                self.placed = max(self.placed, active)
                orders = {r: solved[0].order(solved[1], r) for r in robots}
                if active == count and zones:
                    return solved
                if active == count:
                    zones = True  # every robot placed, its order held: now the zones
                else:
                    active = min(active + ROBOTS_PER_STEP, count)
            if self.infeasible_with or self.out_of_time():
                return None
            # stuck: start again with another seed (a different first placement)
            self.seed += 1
            self.restarts += 1
            self.hint = {}
        return None

    def step(self, robots: list[int], orders: dict[int, Order], zones: bool) -> Solved | None:
        """``robots`` with ``orders`` held, else with some or all of them freed."""
        solved = self.attempt(robots, orders, zones, STEP_SECONDS)
        if solved is not None or self.out_of_time():
            return solved
        if not orders:
            self._no_schedule(robots, zones)
            return None
        unheld = {r for r in robots if r not in orders}
        ranked = sorted(orders, key=lambda r: (-self._coupling(r, unheld), r))
        tries = [[r] for r in ranked[:SINGLE_TRIES]]
        size = 2
        while size < len(ranked):
            tries.append(ranked[:size])
            size *= 2
        tries.append(ranked)  # nothing held
        for freed in tries:
            held = {r: o for r, o in orders.items() if r not in freed}
            cap = min(TRY_SECONDS * len(freed), STEP_SECONDS)
            solved = self.attempt(robots, held, zones, cap)
            if solved is not None:
                self.freed += len(freed)
                return solved
            if not held:
                self._no_schedule(robots, zones)
            if self.out_of_time() or self.infeasible_with:
                return None
        return None

    def _no_schedule(self, robots: list[int], zones: bool) -> None:
        """After a solve with nothing held: if it proved infeasibility, say so."""
        if self.proven:
            names = ", ".join(self.graph.robots[r].name for r in robots)
            what = "with their zones" if zones else "with the links between them"
            self.infeasible_with = f"(robots {names} {what}; CP-SAT, ticks of 1 ms)"

    def attempt(
        self, robots: Sequence[int], orders: dict[int, Order], zones: bool, cap: float
    ) -> Solved | None:
        """One solve, hinted with the last solution; :attr:`proven` says whether it
        proved its model infeasible."""
        self.proven = False
        seconds = min(self.deadline - time.perf_counter(), cap)
        if seconds <= 0 or self.stop():
            return None
        built = TimeModel(self.graph, self.cycle_time, frozenset(robots), orders, zones)
        built.add_hint(self.hint)
        solver = cp_model.CpSolver()
        solver.parameters.max_time_in_seconds = seconds
        solver.parameters.num_workers = 1
        solver.parameters.random_seed = self.seed
        # the LP relaxation of every linear row: the links' time lags propagate through it
        # (medium_cells_dev-1 and -2 in 19 s and 26 s instead of 38 s and none in 48 s)
        solver.parameters.linearization_level = 2
        # CP-SAT would take over SIGINT while it solves (and the process then dies of it):
        # robocell's handlers stop it through the run's interrupt instead
        solver.parameters.catch_sigint_signal = False
        status = _solve(solver, built.model, self.stop)
        self.solves += 1
        _log.debug(
            "CP-SAT: %d robots, %d orders held%s: %s in %.2f s",
            len(robots),
            len(orders),
            ", zones" if zones else "",
            solver.status_name(status),
            solver.wall_time,
        )
        if status == cp_model.MODEL_INVALID:
            raise RuntimeError(f"CP-SAT model invalid: {built.model.validate()}")
        self.proven = status == cp_model.INFEASIBLE
        if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return None
        self.hint = built.solution(solver)
        return built, solver

    def _coupling(self, robot: int, others: set[int]) -> int:
        """Zones and links between ``robot`` and ``others``."""
        vertices = self.graph.vertices

        def joins(a: int, b: int) -> bool:
            ra, rb = vertices[a].robot, vertices[b].robot
            return (ra == robot and rb in others) or (rb == robot and ra in others)

        zones = sum(joins(z.first, z.second) for z in self.graph.collision_zones)
        return zones + sum(joins(link.tail, link.head) for link in self.graph.links)


def _solve(
    solver: cp_model.CpSolver, model: cp_model.CpModel, stop: Callable[[], bool]
) -> cp_model.CpSolverStatus:
    """``solver.solve(model)``, stopped when ``stop()`` turns true (polled from a thread)."""
    done = threading.Event()

    def watch() -> None:
        while not done.wait(0.05):
            if stop():
                solver.stop_search()
                return

    watcher = threading.Thread(target=watch, name="cpsat-watch", daemon=True)
    watcher.start()
    try:
        return solver.solve(model)
    finally:
        done.set()
        watcher.join()

"""The first schedule of an anytime run: the cycle time, the default choices, the construction
from the time schedule's zone sides and from the relaxation without zones (steps 1-3b of
docs/model.md, "Anytime solve").
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping, Sequence

from robocell_cli.cell.graph import CellGraph, GraphPath, Resolution
from robocell_cli.milp.backends import (
    Interrupt,
    SolveHooks,
    SolveOptions,
)
from robocell_cli.milp.build import (
    build_time_milp,
)
from robocell_cli.milp.extract import read_schedule
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import (
    zones_too_close,
)
from robocell_cli.solve.anytime.cpsat import construct_schedule
from robocell_cli.solve.anytime.master import _energy_milp, _order_value, _relaxed_order_value
from robocell_cli.solve.anytime.options import RELAXATION_GAP, RELAXATION_SHARE, TIME_SHARE
from robocell_cli.solve.anytime.search import _Search
from robocell_cli.solve.greedy import greedy_zone_sides
from robocell_cli.solve.optimise import fastest_at_cycle, optimise_time, relaxed

_log = logging.getLogger("robocell_cli.solve.anytime")


def _violated_zones(
    graph: CellGraph, schedule: Schedule, known: set[Resolution]
) -> list[Resolution]:
    """Declared zones not in ``known`` whose phases come closer than the safety gap."""
    return zones_too_close(graph, schedule, known)


def default_choices(graph: CellGraph) -> dict[tuple[str, int, int], float] | None:
    """A fixed feasible-looking choice for every robot that chooses, or ``None``.

    Each robot keeps its listed vertex order (when that is a cycle of allowed successions),
    at its first positions when paths join them all round, else at the positions of the
    fastest such cycle (least sum of dm_min over the chosen paths, by dynamic programming
    over the positions).  Returns (kind, vertex, index) -> 0 or 1 for every position x_iq
    and path y_it of those robots; ``None`` when no robot chooses or some robot's list
    order is not a cycle.
    """
    values: dict[tuple[str, int, int], float] = {}
    for robot in graph.robots:
        if not robot.alternative:
            continue
        order = robot.vertices
        # paths into each vertex from its predecessor in the list (cyclically)
        into = [
            [p for p in graph.vertices[i].paths if p.tail == order[k - 1]]
            for k, i in enumerate(order)
        ]
        if any(not ps for ps in into):
            return None
        chosen = _first_position_cycle(into) or _fastest_position_cycle(graph, order, into)
        if chosen is None:
            return None
        for k, i in enumerate(order):
            v = graph.vertices[i]
            path = chosen[k]
            for t in range(len(v.paths)):
                values[("path", i, t)] = 1.0 if t == path.index else 0.0
            for q in range(len(v.positions)):
                values[("position", i, q)] = 1.0 if q == path.head_position else 0.0
    return values or None


def _first_position_cycle(into: list[list[GraphPath]]) -> list[GraphPath] | None:
    """The fastest path from position 0 to position 0 into each vertex, if all exist."""
    out = []
    for ps in into:
        fits = [p for p in ps if p.tail_position == 0 and p.head_position == 0]
        if not fits:
            return None
        out.append(min(fits, key=lambda p: (p.dm_min, p.index)))
    return out


def _fastest_position_cycle(
    graph: CellGraph, order: Sequence[int], into: list[list[GraphPath]]
) -> list[GraphPath] | None:
    """The cycle through ``order`` whose chosen paths have the least sum of dm_min."""
    best: tuple[float, list[GraphPath]] | None = None
    for start in range(len(graph.vertices[order[0]].positions) or 1):
        # reach[q] = (cost, paths so far) ending at position q of the current vertex
        reach: dict[int, tuple[float, list[GraphPath]]] = {start: (0.0, [])}
        for k in range(1, len(order)):
            nxt: dict[int, tuple[float, list[GraphPath]]] = {}
            for p in sorted(into[k], key=lambda p: p.index):
                if p.tail_position in reach:
                    cost, paths = reach[p.tail_position]
                    c = cost + p.dm_min
                    if p.head_position not in nxt or c < nxt[p.head_position][0]:
                        nxt[p.head_position] = (c, [*paths, p])
            reach = nxt
        for p in sorted(into[0], key=lambda p: p.index):
            if p.head_position == start and p.tail_position in reach:
                cost, paths = reach[p.tail_position]
                c = cost + p.dm_min
                if best is None or c < best[0]:
                    best = (c, [p, *paths])
    return None if best is None else best[1]


class _Construction(_Search):
    """Steps 1-3b: the cycle time and the first schedules (the construction from the
    relaxation solves one neighbourhood of it: :meth:`_Search.solve_neighbourhood`)."""

    # ---- 1. cycle time

    def derive_cycle(self, cycle: float | None, relax: float | None) -> float | None:
        """The cycle time, and the collision-free time schedule that gives the zone sides."""
        graph = self.graph
        budget = time.perf_counter() + TIME_SHARE * self.options.time_limit
        known: set[Resolution] = set()
        resolutions: list[Resolution] = []
        # at a given cycle time, first the default choices (fixed order, paths and
        # positions): only the zone sides are left to the time MILP, which makes the first
        # schedule quick; the search frees the choices later, neighbourhood by neighbourhood
        choices = default_choices(graph) if cycle is not None else None
        if cycle is not None and choices is not None:
            # their zone sides decided greedily on the cell restricted to them (solve/greedy.py)
            greedy = greedy_zone_sides(
                graph,
                cycle,
                choices,
                self._greedy_solve,
                budget,
            )
            self.notes.extend(greedy.notes)
            if greedy.schedule is not None:
                self.time_schedule = greedy.schedule
                self.fixed_choices = choices
                return cycle
            # the restricted time MILP is the default choices' time MILP: none at this cycle
            # time (or none found in time); the time MILP chooses the alternatives
            choices = None
        if cycle is not None and self._cpsat_schedule(cycle, budget):
            return cycle
        while not self.interrupt.is_set:
            _log.debug("time loop: %d zones", len(resolutions))
            seconds = budget - time.perf_counter()
            if seconds <= 0:
                self.notes.append("the time MILP loop ran out of its share of the time limit")
                return None
            # at a given cycle time any collision-free schedule gives zone sides: the first
            # solution will do (relative gap 1); the time optimum is solved to optimality
            options = SolveOptions(
                time_limit=seconds,
                relative_gap=self.options.relative_gap if cycle is None else 1.0,
                threads=1,
                seed=self.options.seed,
            )
            # the run's interrupt reaches these solves too: the time optimum of a large
            # cell takes minutes, and Ctrl-C must not wait for it
            if cycle is None:
                outcome = optimise_time(
                    graph,
                    resolutions,
                    self.options.solver,
                    options,
                    energy=self.energy,
                    interrupt=self.interrupt,
                )
            else:
                outcome = fastest_at_cycle(
                    graph,
                    cycle,
                    resolutions,
                    self.options.solver,
                    options,
                    choices,
                    self.energy,
                    interrupt=self.interrupt,
                )
            if self.interrupt.is_set:  # an interrupted solve's schedule is not the optimum
                return None
            if outcome.schedule is None and choices is not None:
                self.notes.append(
                    f"the default choices at {cycle:.6g} s: {outcome.status.value}; "
                    "the time MILP chooses the alternatives instead"
                )
                choices = None
                continue
            if outcome.schedule is None:
                if outcome.status == SolveStatus.INFEASIBLE:
                    self.no_schedule_exists(
                        "no schedule exists"
                        + (f" at cycle time {cycle:.6g} s" if cycle is not None else "")
                        + (" (the time MILP with the zones met so far is infeasible)")
                    )
                else:
                    self.failure = f"time MILP: {outcome.status.value}"
                return None
            new = _violated_zones(graph, outcome.schedule, known)
            if not new:
                if choices is not None:
                    self.notes.append(
                        "first schedule: the default choices (listed order, first or fastest "
                        "positions and paths) with the time MILP's zone sides"
                    )
                self.time_schedule = outcome.schedule
                built = build_time_milp(graph, resolutions)
                self.time_values = {
                    spec.name: outcome.solve.values[k]
                    for k, spec in enumerate(built.model.variables)
                    if spec.integer
                }
                if cycle is not None:
                    return cycle
                assert outcome.cycle_time is not None
                proven = outcome.status == SolveStatus.OPTIMAL
                self.notes.append(
                    f"cycle time: the collision-free time optimum {outcome.cycle_time:.6g} s"
                    + ("" if proven else " (not proven optimal within the limit)")
                    + (f", lengthened by {relax:g} %" if relax else "")
                )
                return relaxed(outcome.cycle_time, relax) if relax else outcome.cycle_time
            known.update(new)
            resolutions.extend(new)
        return None

    def _cpsat_schedule(self, cycle: float, budget: float) -> bool:
        """A first schedule from CP-SAT (solve/anytime/cpsat.py) within ``budget``, where
        the default choices give none (or there are none, nothing being chosen): the time
        MILP finds none on the field's large cells."""
        seconds = min(budget, self.deadline) - time.perf_counter()
        if seconds <= 0 or self.interrupt.is_set:
            return False
        found = construct_schedule(
            self.graph, cycle, seconds, lambda: self.interrupt.is_set, self.options.seed
        )
        self.notes.extend(found.notes)
        if found.schedule is None:
            return False
        self.time_schedule = found.schedule
        self.fixed_choices = found.choices
        return True

    def _greedy_solve(self, model: LinearModel, seconds: float, gap: float) -> SolveResult:
        self.energy_failed()  # missing energy data ends the run now, not after the sides
        return self.solve(model, seconds, SolveHooks(), gap)

    # ---- 3. construction

    def construct(self) -> None:
        master = self.master
        assert master is not None
        model = master.built.model
        if self.time_schedule is not None:
            result = self._fixed_sides_solve(self.time_schedule, self.fixed_choices)
            if self._accept(result, "construction (zone sides of the time optimum)"):
                return
            if self.interrupt.is_set:
                return
            self.notes.append(
                f"construction with the time optimum's zone sides: {result.status.value}; "
                "solving the MILP for a first solution instead"
            )
        # first solution of the master: energies are >= 0, so a gap of 1 stops at the first
        result = self.solve(model, self.remaining(), SolveHooks(), gap=1.0)
        if result.status == SolveStatus.INFEASIBLE:
            self.no_schedule_exists(f"no schedule exists at cycle time {self.cycle_time:.6g} s")
        self._accept(result, "construction (first MILP solution)")

    def _fixed_sides_solve(
        self, schedule: Schedule, choices: Mapping[tuple[str, int, int], float] | None
    ) -> SolveResult:
        """The master with every integer fixed: zone sides read from ``schedule``'s times,
        alternatives from ``choices`` (else from the time MILP's values), every idle mode
        at motors on (an LP)."""
        master = self.master
        assert master is not None
        model = master.built.model
        # the schedule's alternatives, by the master's names (as the time MILP's); the time
        # MILP's own values stay as they are for the solves after this one
        values = self.time_values
        if choices:
            values = {
                model.variables[var.index].name: choices[key]
                for key, var in master.built.variables.choices.binaries.items()
                if key in choices
            }
        bounds: dict[int, tuple[float, float]] = {}
        for k in master.integers:
            name = model.variables[k].name
            if k in master.zone_of:
                res = master.zone_of[k]
                value = _order_value(master, res, schedule, k)
                if value is None and self._unselected(res, values):
                    value = _relaxed_order_value(master, res, schedule, k)
            elif k in master.idle_pick:  # every stay in its base mode (A13)
                value = 1.0 if master.idle_pick[k] else 0.0
            elif name in values:
                value = float(round(values[name]))
            else:
                continue
            if value is not None:
                bounds[k] = (value, value)
        _log.debug(
            "construction: %d of %d integers fixed; free: %s",
            len(bounds),
            len(master.integers),
            [model.variables[k].name for k in master.integers if k not in bounds][:5],
        )
        return self.solve(model, self.remaining(), SolveHooks(bounds=bounds))

    # ---- 3b. the relaxation without collision zones: a bound, and alternatives

    def relaxation_solve(
        self, cycle_time: float, seconds: float, interrupt: Interrupt | None = None
    ) -> dict[tuple[str, int, int], float] | None:
        """Solve the master at ``cycle_time`` s without its collision zones (a relaxation
        of it), for at most ``seconds`` s, stopped by ``interrupt`` (default: the run's).

        Its bound is a lower bound on the energy (often above the full MILP's, whose
        big-M rows make a weak relaxation); its robots' energies guide the search
        (:meth:`_excess_energy`).  Returns its alternatives, energy-optimal but for the
        collisions (for :meth:`construct_from_relaxation`; empty where no robot chooses), or
        ``None`` without a solution.
        """
        built = _energy_milp(self.graph, cycle_time, self.energy_data(), ())
        # a gap of 1e-4 is enough for the alternatives, and for the bound
        result = self.solve(built.model, seconds, SolveHooks(), RELAXATION_GAP, interrupt)
        if not result.status.has_solution:
            return None
        self.state.raise_bound(result.bound, "relaxation without zones")
        relaxed = read_schedule(built, self.graph, result, self.energy_data())
        self.relaxed_energy = {r.name: r.energy for r in relaxed.robots}
        return {
            key: float(round(result.values[var.index]))
            for key, var in built.variables.choices.binaries.items()
        }

    def construct_from_relaxation(self, choices: Mapping[tuple[str, int, int], float]) -> None:
        """Schedules with the relaxation's alternatives, offered like any other solution:
        zone sides greedily (:func:`~robocell_cli.solve.greedy.greedy_zone_sides`) and the
        master's LP with them fixed, then one neighbourhood freeing every zone side and idle
        mode with the alternatives held."""
        assert self.cycle_time is not None
        greedy = greedy_zone_sides(
            self.graph,
            self.cycle_time,
            choices,
            self._greedy_solve,
            min(self.deadline, time.perf_counter() + RELAXATION_SHARE * self.options.time_limit),
        )
        if greedy.schedule is None:
            self.notes.append(
                "the relaxation's alternatives: no collision-free schedule found "
                + (f"({greedy.notes[-1]})" if greedy.notes else "")
            )
            return
        source = "construction (alternatives of the relaxation without zones)"
        result = self._fixed_sides_solve(greedy.schedule, choices)
        if not result.status.has_solution:
            self.notes.append(
                f"the relaxation's alternatives with greedy zone sides: {result.status.value}"
            )
            return
        self._accept(result, source)
        # then the zone sides and idle modes of those alternatives, exactly: a neighbourhood
        # of that solution with every alternative fixed (the sides of zones on alternatives
        # not chosen are free too: their rows hold for any times with some side, and most
        # are left out as lazy)
        master = self.master
        assert master is not None
        free = set(master.zone_of) | set(master.idle_pick)
        schedule = read_schedule(master.built, master.graph, result, master.energy)
        better, _ = self.solve_neighbourhood(
            list(result.values),
            free,
            self.deadline,
            None,
            schedule,
            cap=self.options.neighbourhood_seconds,
        )
        if better is not None and better.objective < result.objective:
            self._accept(better, source)

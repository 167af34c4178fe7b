"""Anytime energy optimisation: a good schedule fast, improved until the deadline, with a bound.

For cells too large to prove optimal in the time given (issue 13).  One run, bounded as a
whole by ``AnytimeOptions.time_limit`` s:

1. **Cycle time.**  Given, or the collision-free time optimum (time MILP and the lazy
   collision loop over the declared zones, at most :data:`TIME_SHARE` of the budget),
   lengthened by ``relax`` %.
2. **The master model.**  The energy MILP at that cycle time with every declared collision
   zone (:func:`~robocell_cli.milp.build.build_energy_milp`).  Every later solve is this
   model with some integer variables fixed by bounds, so one value vector (the incumbent)
   serves as the hint of every solve.
   With alternatives and a given cycle time the first schedule keeps the *default
   choices* fixed (:func:`default_choices`: each robot's listed order, first or fastest
   positions and paths), so that only its zone sides are left to decide, and decides them
   greedily on the cell restricted to those choices
   (:func:`~robocell_cli.solve.greedy.greedy_zone_sides`; the restricted time MILP where
   greedy sides fail): the first schedule comes quickly, and the search frees the
   alternatives neighbourhood by neighbourhood.  If the default choices have no schedule,
   the time MILP chooses; if none comes within its share of the time, the master MILP
   looks for a first schedule.  The energy data is computed in a thread meanwhile.
3. **Construction.**  The zone sides (order variables x_k) and every other integer variable
   that the time MILP shares by name (alternative selections, when present) are read from
   the time-optimal schedule (a *time-optimal relaxation* of the energy problem); the master
   with those fixed and every idle mode at motors-on is an LP whose optimum is the first
   collision-free schedule.  If that fails, the master is solved for its first solution.
4. **Relaxation without zones** (cells with alternatives).  The master without its
   collision zones: its bound is a lower bound (on large cells above the full MILP's), and
   its alternatives, energy-optimal but for the collisions, make a second construction:
   greedy zone sides on the cell restricted to them, the master's LP, then a neighbourhood
   freeing every zone side and idle mode.  With two threads it runs in the bound thread
   alongside steps 1-3 (from the start when the cycle time is given), and the search waits
   for its alternatives; with one, in the search's thread after step 3.
5. **Large-neighbourhood search.**  Free the integer variables that touch one robot, a pair
   of robots sharing zones, or one time window of the incumbent; fix the rest at the
   incumbent's values; re-solve that part exactly (SCIP, hinted with the incumbent, a
   deterministic node limit) as a compact sub-MILP whose columns are only the free
   variables (:func:`_neighbourhood_model`).  Inside the neighbourhood collisions stay
   lazy: a free zone far from binding in the incumbent enters only when the sub-solution
   violates it (checked on the master's own rows), and the sub-MILP is solved again.
   Improvements are accepted only after the independent checker passes them against every
   declared zone.  The neighbourhood grows after a solve proven optimal and shrinks after
   one cut short, up to ``max_free`` integers; a robot, pair or the windows whose
   neighbourhood was cut short with nothing better frees half as many the next time.
6. **Bound.**  With two threads the full master runs alongside from the end of the
   construction (and of the relaxation), in the bound thread (MathOpt releases the GIL
   while solving), hinted with the construction's schedule, and reports its bound (and
   incumbent) as they change.
   With one thread the LP relaxation gives the first bound, and the full master, hinted
   with the incumbent, gets the second half of the remaining time.

Everything is deterministic for a seed and thread count, except where a wall-clock limit
cuts a solve short: the search's order of neighbourhoods comes from ``random.Random(seed)``,
every sub-MILP runs on one thread with a node limit, and the full master's incumbent is
used only at the end (it never steers the search).  ``max_rounds`` makes a run whose
limits do not bind exactly reproducible.

Stopping: proven (gap at most ``relative_gap``), the time limit, ``max_rounds``, or an
:class:`~robocell_cli.milp.backends.Interrupt` (Ctrl-C or SIGTERM in the main thread; it
reaches every solve, the time optimum's included): in every case the best schedule found so
far is returned, checked.
"""

from __future__ import annotations

import logging
import math
import random
import signal
import threading
import time
from collections import defaultdict
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import Future
from dataclasses import dataclass, field, replace

from robocell_cli.cell.graph import CellGraph, GraphPath, Resolution
from robocell_cli.energy.sources import (
    MOTORS_ON,
    EnergyModel,
    VertexEnergy,
    idle_options,
    measured_energy,
    position_idle_options,
    try_measured_energy,
    waiting_powers,
)
from robocell_cli.errors import OptionsError
from robocell_cli.milp.backends import (
    DEFAULT_BACKEND,
    Interrupt,
    SolveHooks,
    SolveOptions,
    get_backend,
)
from robocell_cli.milp.build import (
    BuiltModel,
    build_energy_milp,
    build_time_milp,
    robot_cycle_lower_bounds,
)
from robocell_cli.milp.extract import read_schedule
from robocell_cli.milp.model import Constraint, Expr, LinearModel
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.energy import total_energy
from robocell_cli.schedule.timeline import (
    phases_overlap,
    separating_shifts,
    time_tolerance,
    zones_too_close,
)
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.greedy import greedy_zone_sides
from robocell_cli.solve.optimise import fastest_at_cycle, optimise_time, relaxed
from robocell_cli.solve.options import (
    OptimiseOptions,
    check_at_least,
    check_gap,
    check_solver,
    check_time_limit,
)
from robocell_cli.solve.result import (
    EnergyFigures,
    Progress,
    Result,
    SearchRecord,
    StopReason,
)
from robocell_cli.solve.result import relative_gap as _gap

_log = logging.getLogger(__name__)

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that interrupt a run started in the main thread (one rule for both)."""

TIME_SHARE = 0.4
"""Largest share of the budget the derivation of the cycle time (time MILP loop) may use."""

END_MARGIN_SHARE = 0.05
END_MARGIN_SECONDS = 5.0
"""The solves end min(5 s, 5 % of the limit) before it, for the work after them."""

RELAXATION_SHARE = 0.25
"""Largest share of the time limit for the relaxation without zones, and for the greedy
zone sides of its alternatives."""

RELAXATION_GAP = 1e-4
"""Relative gap at which the relaxation without zones stops."""

FEASIBILITY_TOLERANCE = 1e-6
"""Absolute row tolerance when a sub-solution is checked against the lazy zones' rows."""


@dataclass(frozen=True)
class AnytimeOptions:
    """Limits of an anytime run.

    Attributes
    ----------
    time_limit
        Wall-clock limit of the whole run, s.
    threads
        1: search, then the full MILP; 2 or more: the full MILP (the bound) in parallel.
    seed
        Seed of the neighbourhood choice (and of the solvers).
    solver
        MILP backend (hooks such as hints and progress need a MathOpt backend).
    relative_gap
        Stop once (energy - bound) / energy is at most this.
    max_rounds
        Neighbourhoods to solve at most (``None``: until the time limit).
    node_limit
        Branch-and-bound nodes per neighbourhood (a deterministic work limit).
    neighbourhood_seconds
        Wall-clock cap per neighbourhood, its lazy re-solves included (the relaxation's zone
        sides too), s (a safety net; the node limit normally binds).
    initial_free
        Integer variables freed by the first neighbourhood; adapted as the search goes.
    max_free
        Integer variables a neighbourhood frees at most (a deterministic cap on its size:
        beyond a few hundred integers a sub-MILP of a large cell runs into its time cap
        rather than its node limit; a model with no more integers can be freed whole).
    relaxation
        Whether the relaxation without collision zones runs (cells with alternatives): a
        bound, and its alternatives for a second construction.
    full_milp
        Whether the full MILP runs for the bound (else the LP relaxation's bound only, and
        the search has the whole time; for studying the search alone).
    """

    time_limit: float = 60.0
    threads: int = 2
    seed: int = 0
    solver: str = DEFAULT_BACKEND
    relative_gap: float = 1e-6
    max_rounds: int | None = None
    node_limit: int = 2000
    neighbourhood_seconds: float = 10.0
    initial_free: int = 40
    max_free: int = 500
    relaxation: bool = True
    full_milp: bool = True

    @classmethod
    def of(cls, options: OptimiseOptions) -> AnytimeOptions:
        """The anytime options of ``options`` (``method="anytime"``, so validated): its
        time limit (the whole run's), threads, seed, solver and gap."""
        if options.time_limit is None:
            raise OptionsError(
                "the anytime method needs a {time_limit} (the whole run's)", "time_limit"
            )
        return cls(
            time_limit=options.time_limit,
            threads=options.threads,
            seed=options.seed,
            solver=options.solver,
            relative_gap=options.gap,
        )

    def __post_init__(self) -> None:
        """Refuse values the run cannot take (:class:`~robocell_cli.errors.OptionsError`,
        naming the field), as :class:`~robocell_cli.solve.options.OptimiseOptions` does."""
        check_time_limit(self.time_limit)
        check_at_least(self.threads, 1, "threads")
        check_solver(self.solver)
        check_gap(self.relative_gap, "relative_gap")
        if self.max_rounds is not None:
            check_at_least(self.max_rounds, 0, "max_rounds")  # 0: the construction alone
        check_at_least(self.node_limit, 1, "node_limit")
        check_time_limit(self.neighbourhood_seconds, "neighbourhood_seconds")
        check_at_least(self.initial_free, 1, "initial_free")
        check_at_least(self.max_free, 1, "max_free")


ProgressCallback = Callable[[Progress], None]


@dataclass
class AnytimeOutcome:
    """The best schedule of an anytime run, its bound and its history.

    Attributes
    ----------
    outcome
        The best schedule as a :class:`~robocell_cli.solve.result.Result` (status
        ``optimal`` when the gap is within ``relative_gap``, else ``feasible``; its solve's
        ``bound`` is the best proven lower bound and ``solve_seconds`` the whole run).
    stopped
        A :class:`~robocell_cli.solve.result.StopReason` (also the outcome's
        ``stop_reason``): ``proven optimal``, ``time limit``, ``round limit``,
        ``interrupted``, or
        ``no schedule``.
    first_feasible_seconds
        Time from the start to the first collision-free schedule, s.
    history
        Every change of incumbent or bound.
    rounds, improvements
        Neighbourhoods solved, and how many of them improved the incumbent.
    seconds
        Wall-clock time of the whole run, s.
    graph
        The graph optimised.
    notes
        How the cycle time was obtained and anything unusual.
    failure
        Why no schedule was found, when none was (e.g. ``no schedule exists at cycle time
        5 s``), else empty.
    stop_signal
        The signal that stopped the run (``signal.SIGINT`` or ``signal.SIGTERM``, received
        in the main thread), else ``None`` (an :class:`Interrupt` set by the caller, or not
        interrupted).
    cycle_lower_bound
        Without a schedule: ``(robot, s)``, the robot whose shortest own cycle (its
        shortest movements and minimal waits) is the longest, a proven lower bound on every
        cycle time of the cell (:func:`~robocell_cli.milp.build.robot_cycle_lower_bounds`).
    """

    outcome: Result
    stopped: StopReason
    first_feasible_seconds: float | None
    history: list[Progress]
    rounds: int
    improvements: int
    seconds: float
    graph: CellGraph
    notes: list[str] = field(default_factory=list)
    failure: str = ""
    stop_signal: int | None = None
    cycle_lower_bound: tuple[str, float] | None = None

    @property
    def energy(self) -> float | None:
        """Best MILP energy, J."""
        return self.outcome.energy.milp

    @property
    def bound(self) -> float | None:
        """Best proven lower bound on the MILP energy, J."""
        b = self.outcome.solve.bound
        return None if math.isnan(b) else b

    @property
    def gap(self) -> float | None:
        """Relative gap of the best schedule to the bound."""
        return _gap(self.energy, self.bound)


# --------------------------------------------------------------------------------------
# the structure of the master model


@dataclass
class _Master:
    """The master energy MILP and what the search needs to know about its integers."""

    built: BuiltModel
    graph: CellGraph
    energy: dict[int, VertexEnergy]
    integers: list[int]
    """Indices of the integer variables."""
    vertices_of: dict[int, frozenset[int]]
    """Integer variable -> the graph vertices whose variables share its rows."""
    robots_of: dict[int, frozenset[int]]
    """Integer variable -> the robots of those vertices."""
    zone_of: dict[int, Resolution]
    """Order variable -> its collision resolution."""
    idle_pick: dict[int, bool]
    """Idle-mode pick binary -> whether it is the motors-on mode (the construction's)."""
    robot_vars: dict[int, list[int]]
    """Robot -> the indices of its vertices' continuous variables (s, dn, dm, dw, dc, E)."""
    rows_by_var: list[list[int]]
    """Variable -> the rows it appears in (every variable)."""
    auxiliary: frozenset[int]
    """Continuous variables that are not a vertex's (path parts, idle times, stays, ...)."""


def _energy_milp(
    graph: CellGraph,
    cycle_time: float,
    energy: dict[int, VertexEnergy],
    zones: Iterable[Resolution],
) -> BuiltModel:
    """The energy MILP at ``cycle_time`` s with the collision zones ``zones``."""
    return build_energy_milp(
        graph,
        cycle_time,
        {i: ve.cuts for i, ve in energy.items()},
        waiting_powers(graph, energy),
        zones,
        idle_options(graph, energy),
        {(i, pe.index): pe.cuts for i, ve in energy.items() for pe in ve.paths},
        position_idle_options(graph),
    )


def _master(
    graph: CellGraph,
    cycle_time: float,
    energy: dict[int, VertexEnergy],
    zones: Iterable[Resolution],
) -> _Master:
    built = _energy_milp(graph, cycle_time, energy, zones)
    model = built.model
    vertex_of: dict[int, int] = {}
    robot_vars: dict[int, list[int]] = defaultdict(list)
    for i, vx in enumerate(built.variables.vertices):
        for var in (
            vx.start,
            vx.prior_wait,
            vx.movement,
            vx.post_wait,
            vx.complementary_wait,
            vx.energy,
        ):
            if var is not None:
                vertex_of[var.index] = i
                robot_vars[graph.vertices[i].robot].append(var.index)
    integers = [k for k, spec in enumerate(model.variables) if spec.integer]
    rows_by_var: list[list[int]] = [[] for _ in model.variables]
    for r, row in enumerate(model.constraints):
        for k in row.terms:
            rows_by_var[k].append(r)
    integer_set = set(integers)
    vertices_of: dict[int, frozenset[int]] = {}
    for k in integers:
        found: set[int] = set()
        auxiliary: set[int] = set()
        for r in rows_by_var[k]:
            for v in model.constraints[r].terms:
                if v in vertex_of:
                    found.add(vertex_of[v])
                elif v != k and v not in integer_set:
                    auxiliary.add(v)
        if not found:  # e.g. an idle pick: pick -> time in the mode -> the vertex's waits
            for u in auxiliary:
                for r in rows_by_var[u]:
                    found.update(vertex_of[v] for v in model.constraints[r].terms if v in vertex_of)
        vertices_of[k] = frozenset(found)
    zone_of = {var.index: res for res, var in built.variables.order.items()}
    idle_pick = {
        pick.index: mode == MOTORS_ON for (_, mode), (pick, _) in built.variables.idle.items()
    }
    return _Master(
        built,
        graph,
        energy,
        integers,
        vertices_of,
        {k: frozenset(graph.vertices[v].robot for v in vs) for k, vs in vertices_of.items()},
        zone_of,
        idle_pick,
        dict(robot_vars),
        rows_by_var,
        frozenset(
            k for k, spec in enumerate(model.variables) if not spec.integer and k not in vertex_of
        ),
    )


def _order_value(master: _Master, res: Resolution, schedule: Schedule, k: int) -> float | None:
    """x_k that keeps the resolution's two rows for the schedule's times, or ``None``."""
    graph = master.graph
    omega = schedule.cycle_time
    lo, hi = separating_shifts(
        schedule.phase_interval(graph, res.first, res.first_phase),
        schedule.phase_interval(graph, res.second, res.second_phase),
        omega,
        graph.safety_gap,
        time_tolerance(omega),
    )
    spec = master.built.model.variables[k]
    value = max(lo, math.ceil(spec.lb))
    if value > min(hi, math.floor(spec.ub)):
        return None
    return float(value)


def _relaxed_order_value(
    master: _Master, res: Resolution, schedule: Schedule, k: int
) -> float | None:
    """x_k of a conditional zone that is switched off (a side's alternative not chosen).

    Its rows (A17) hold with the slack M >= (L_i + L_j)/2 + eps, so any integer x_k within
    a half of the middle shift ((b_i + eps - a_j) + (a_i + omega - b_j - eps)) / (2 omega)
    satisfies both: the nearest one, if within the variable's bounds.
    """
    graph = master.graph
    omega = schedule.cycle_time
    a_i, b_i = schedule.phase_interval(graph, res.first, res.first_phase)
    a_j, b_j = schedule.phase_interval(graph, res.second, res.second_phase)
    eps = graph.safety_gap
    middle = ((b_i + eps - a_j) + (a_i + omega - b_j - eps)) / (2.0 * omega)
    spec = master.built.model.variables[k]
    value = min(max(round(middle), math.ceil(spec.lb)), math.floor(spec.ub))
    return float(value)


def _row_ok(model: LinearModel, r: int, values: Sequence[float]) -> bool:
    row = model.constraints[r]
    lhs = sum(c * values[k] for k, c in row.terms.items())
    return row.lb - FEASIBILITY_TOLERANCE <= lhs <= row.ub + FEASIBILITY_TOLERANCE


def _repairable(master: _Master, k: int, values: list[float]) -> bool:
    """Whether some value of integer ``k`` satisfies all its rows (others as in ``values``).

    Sets ``values[k]`` to the first such value.
    """
    model = master.built.model
    spec = model.variables[k]
    lo, hi = math.ceil(spec.lb), math.floor(spec.ub)
    original = values[k]
    candidates = sorted(range(lo, hi + 1), key=lambda v: abs(v - original))
    for v in candidates:
        values[k] = float(v)
        if all(_row_ok(model, r, values) for r in master.rows_by_var[k]):
            return True
    values[k] = original
    return False


def _neighbourhood_model(
    master: _Master,
    incumbent: Sequence[float],
    free: set[int],
    moving: frozenset[int] | None,
    dropped: set[int],
) -> tuple[LinearModel, list[int]]:
    """The master with every variable but a neighbourhood's fixed at the incumbent's values.

    Free are the integer variables ``free``, the vertex variables of the robots ``moving``
    (of every robot when ``None``), and every auxiliary continuous variable that a row joins
    to a free one, directly or through other auxiliaries (a path's movement and energy, an
    idle mode's time).  The model has only the free variables as columns: a fixed
    variable's terms move into its rows' bounds and the objective's constant, and a row
    without a free variable (which the incumbent satisfies) is left out, as are the rows
    ``dropped`` (the lazy zones').  So the objective is the master's, and a solution with
    the incumbent's other values is a solution of the master (up to the dropped rows).

    Returns the model and the master's index of each of its columns.
    """
    model = master.built.model
    rows_by_var = master.rows_by_var
    columns_set = set(free)
    if moving is None:
        columns_set.update(k for ks in master.robot_vars.values() for k in ks)
    else:
        for robot in moving:
            columns_set.update(master.robot_vars.get(robot, ()))
    frontier = list(columns_set)
    auxiliary = master.auxiliary
    while frontier:
        k = frontier.pop()
        for r in rows_by_var[k]:
            if r in dropped:
                continue
            for u in model.constraints[r].terms:
                if u in auxiliary and u not in columns_set:
                    columns_set.add(u)
                    frontier.append(u)
    columns = sorted(columns_set)
    column_of = {k: i for i, k in enumerate(columns)}
    sub = LinearModel(f"{model.name}[neighbourhood]")
    sub.variables = [model.variables[k] for k in columns]
    rows = sorted({r for k in columns for r in rows_by_var[k]} - dropped)
    for r in rows:
        row = model.constraints[r]
        fixed_part = 0.0
        terms: dict[int, float] = {}
        for k, c in row.terms.items():
            if k in column_of:
                terms[column_of[k]] = c
            else:
                fixed_part += c * incumbent[k]
        # a new Constraint, not dataclasses.replace: this runs for every row of every
        # neighbourhood (replace took 3.6 of 84 profiled seconds of an L s1 search)
        sub.constraints.append(
            Constraint(row.name, terms, row.lb - fixed_part, row.ub - fixed_part)
        )
    objective = model.objective
    constant = objective.constant + sum(
        c * incumbent[k] for k, c in objective.terms.items() if k not in column_of
    )
    sub.set_objective(
        Expr({column_of[k]: c for k, c in objective.terms.items() if k in column_of}, constant),
        model.sense,
    )
    return sub, columns


# --------------------------------------------------------------------------------------
# the shared state of a run


class _State:
    """Incumbent and bound, shared by the search and the bound thread."""

    def __init__(self, started: float, say: ProgressCallback | None) -> None:
        self.lock = threading.Lock()
        self.started = started
        self.energy: float | None = None
        self.values: list[float] | None = None
        self.schedule: Schedule | None = None
        self.source = ""
        self.bound: float | None = None
        self.full_energy: float | None = None
        """The full MILP's incumbent objective (reported, never used by the search)."""
        self.history: list[Progress] = []
        self.first_feasible: float | None = None
        self._say = say

    def _record(self, source: str) -> None:
        energy = self.energy
        if self.full_energy is not None and (energy is None or self.full_energy < energy):
            energy = self.full_energy
        p = Progress(time.perf_counter() - self.started, energy, self.bound, source)
        self.history.append(p)
        if self._say is not None:
            self._say(p)

    def offer(self, energy: float, values: list[float], schedule: Schedule, source: str) -> bool:
        with self.lock:
            if self.energy is not None and energy >= self.energy:
                return False
            self.energy, self.values, self.schedule, self.source = energy, values, schedule, source
            if self.first_feasible is None:
                self.first_feasible = time.perf_counter() - self.started
            self._record(source)
            return True

    def raise_bound(self, bound: float, source: str) -> None:
        with self.lock:
            # a solve cut short before its first LP reports -inf: no bound yet
            if not math.isfinite(bound) or (self.bound is not None and bound <= self.bound):
                return
            if self.energy is not None:
                bound = min(bound, self.energy)
            self.bound = bound
            self._record(source)

    def full_incumbent(self, energy: float) -> None:
        with self.lock:
            if math.isnan(energy) or (self.full_energy is not None and energy >= self.full_energy):
                return
            self.full_energy = energy
            if self.first_feasible is None:
                self.first_feasible = time.perf_counter() - self.started
            self._record("full MILP")

    def proven(self, relative_gap: float) -> bool:
        """Whether the checked incumbent is within ``relative_gap`` of the bound.

        The full MILP's incumbent (``full_energy``) does not count: it has not passed the
        checker, and the run would otherwise stop on a schedule it may refuse.
        """
        with self.lock:
            gap = _gap(self.energy, self.bound)
            return gap is not None and gap <= relative_gap


# --------------------------------------------------------------------------------------
# the run


def _violated_zones(
    graph: CellGraph, schedule: Schedule, known: set[Resolution]
) -> list[Resolution]:
    """Declared zones not in ``known`` whose phases come closer than the safety gap."""
    return zones_too_close(graph, schedule, known)


def default_choices(graph: CellGraph) -> dict[tuple[str, int, int], float] | None:
    """A fixed feasible-looking choice for every robot with alternatives, or ``None``.

    Each robot keeps its listed vertex order (when that is a cycle of allowed successions),
    at its first positions when paths join them all round, else at the positions of the
    fastest such cycle (least sum of dm_min over the chosen paths, by dynamic programming
    over the positions).  Returns (kind, vertex, index) -> 0 or 1 for every position x_iq
    and path y_it of those robots; ``None`` when some robot's list order is not a cycle.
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
    return values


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


class _Run:
    """One anytime run (see the module docstring)."""

    def __init__(
        self,
        graph: CellGraph,
        options: AnytimeOptions,
        interrupt: Interrupt,
        state: _State,
        energy: Future[dict[int, VertexEnergy]],
    ) -> None:
        self.graph = graph
        self._energy = energy
        """The energy data, computed once (it takes seconds on large cells), in a thread of
        its own while the first zone sides are decided, which need no energies."""
        self.options = options
        self.interrupt = interrupt
        self.state = state
        # the solves stop a little early: an interrupted solve, reading its solution back
        # and checking it take time too (seconds on the largest cells)
        margin = min(END_MARGIN_SECONDS, END_MARGIN_SHARE * options.time_limit)
        self.deadline = state.started + options.time_limit - margin
        self.backend = get_backend(options.solver)
        self.notes: list[str] = []
        self.rounds = 0
        self.improvements = 0
        self.master: _Master | None = None
        self.cycle_time: float | None = None
        self.full_result: SolveResult | None = None
        self.time_schedule: Schedule | None = None
        self.time_values: dict[str, float] = {}
        self.fixed_choices: dict[tuple[str, int, int], float] | None = None
        """The alternatives of the first schedule when the greedy construction made it."""
        self.relaxed_energy: dict[str, float | None] = {}
        """Robot name -> its energy in the relaxation's schedule, J (the search's guide)."""
        self.size_of: dict[tuple[object, ...], int] = {}
        """Neighbourhood key -> integers its next neighbourhood frees at most (halved where
        one ran out of its cap with nothing better, grown by half once one is proven)."""
        self.failure = ""
        """Why no schedule was found (for the notes and the error)."""
        self.infeasible = False
        """Whether a solve proved that no schedule exists (the status, not the text)."""

    # ---- helpers

    def no_schedule_exists(self, failure: str) -> None:
        """Record that a solve proved the cell has no schedule, and why."""
        self.failure = failure
        self.infeasible = True

    def energy_data(self) -> dict[int, VertexEnergy]:
        """The energy data (waits for it; re-raises an error computing it)."""
        return self._energy.result()

    @property
    def energy(self) -> EnergyModel:
        return EnergyModel("measured", self.energy_data())

    def energy_failed(self) -> None:
        """Re-raise at once an error of the energy computation, if it has failed."""
        if self._energy.done() and self._energy.exception() is not None:
            self._energy.result()

    def debug(self, what: str) -> None:
        _log.debug("%.2f s: %s", time.perf_counter() - self.state.started, what)

    def remaining(self) -> float:
        return self.deadline - time.perf_counter()

    def stopping(self) -> bool:
        return (
            self.interrupt.is_set
            or self.remaining() <= 0
            or self.state.proven(self.options.relative_gap)
        )

    def solve(
        self,
        model: LinearModel,
        seconds: float,
        hooks: SolveHooks,
        gap: float | None = None,
        interrupt: Interrupt | None = None,
    ) -> SolveResult:
        """Solve on one thread, stopped by ``interrupt`` (default: the run's)."""
        options = SolveOptions(
            time_limit=max(seconds, 0.01),
            relative_gap=self.options.relative_gap if gap is None else gap,
            threads=1,
            seed=self.options.seed,
        )
        hooks.interrupt = interrupt or self.interrupt
        return self.backend.solve(model, options, hooks)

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
        choices = default_choices(graph) if cycle is not None and graph.has_alternatives else None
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
        if choices is not None and master.built.variables.choices is not None:
            values = {
                model.variables[var.index].name: choices[key]
                for key, var in master.built.variables.choices.binaries.items()
                if key in choices
            }
        bounds: dict[int, tuple[float, float]] = {}
        alternatives = master.built.variables.choices
        # the alternatives' idle modes at their base mode (A13), like the motors-on picks
        base_picks = (
            {pick.index for pick, _ in alternatives.idle.values()} if alternatives else set()
        )
        for k in master.integers:
            name = model.variables[k].name
            if k in master.zone_of:
                res = master.zone_of[k]
                value = _order_value(master, res, schedule, k)
                if value is None and self._unselected(res, values):
                    value = _relaxed_order_value(master, res, schedule, k)
            elif k in master.idle_pick:  # motors on: the time schedule's waits
                value = 1.0 if master.idle_pick[k] else 0.0
            elif k in base_picks:
                value = 0.0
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
        collisions (for :meth:`construct_from_relaxation`), or ``None`` without a solution.
        """
        built = _energy_milp(self.graph, cycle_time, self.energy_data(), ())
        # a gap of 1e-4 is enough for the alternatives, and for the bound
        result = self.solve(built.model, seconds, SolveHooks(), RELAXATION_GAP, interrupt)
        if not result.status.has_solution:
            return None
        self.state.raise_bound(result.bound, "relaxation without zones")
        relaxed = read_schedule(built, self.graph, result, self.energy_data())
        self.relaxed_energy = {r.name: r.energy for r in relaxed.robots}
        if built.variables.choices is None:
            return None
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
        alternatives = master.built.variables.choices
        if alternatives is not None:
            free.update(pick.index for pick, _ in alternatives.idle.values())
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

    def _unselected(self, res: Resolution, values: Mapping[str, float]) -> bool:
        """Whether a side of a conditional zone is an alternative that ``values`` (a time
        schedule's integers by the master's names) leave out."""
        master = self.master
        assert master is not None
        choices = master.built.variables.choices
        if choices is None:
            return False
        for vertex, choice in ((res.first, res.first_choice), (res.second, res.second_choice)):
            if not choice:
                continue
            var = choices.binaries.get((choice[0], vertex, choice[1]))
            if var is None:  # the vertex's only alternative: always chosen
                continue
            value = values.get(master.built.model.variables[var.index].name)
            if value is not None and round(value) == 0:
                return True
        return False

    def _accept(self, result: SolveResult, source: str) -> bool:
        """Offer a solution of the master to the state, after the independent checker."""
        master = self.master
        assert master is not None
        if not result.status.has_solution:
            return False
        schedule = read_schedule(master.built, master.graph, result, master.energy)
        report = check_schedule(
            master.graph.cell,
            schedule,
            master.graph.collision_zones,
            graph=master.graph,
            energy=master.energy,
        )
        if not report.ok:
            self.notes.append(f"{source}: rejected by the checker ({report.violations[0]})")
            return False
        return self.state.offer(result.objective, list(result.values), schedule, source)

    # ---- 4. large-neighbourhood search

    def neighbourhood(
        self, rng: random.Random, size: int
    ) -> tuple[str, tuple[object, ...] | None, set[int], frozenset[int] | None]:
        """A neighbourhood: its name, its kind's key (a robot, a pair, windows; ``None``
        for the whole model), the
        integer variables it frees (about ``size``, fewer where that key's neighbourhoods
        ran out of time before: see :attr:`size_of`) and the robots whose timing may change
        with them (``None``: every robot).

        Robot and pair neighbourhoods also hold the other robots' timing at the incumbent's,
        which makes their sub-MILPs small; window neighbourhoods leave all timing free.
        """
        master = self.master
        assert master is not None and self.state.schedule is not None
        graph = self.graph
        if size >= len(master.integers):
            return "whole model", None, set(master.integers), None
        kind = rng.choice(("robot", "pair", "window"))
        robots_of = master.robots_of
        if kind == "window":
            schedule = self.state.schedule
            omega = schedule.cycle_time
            starts = {}
            for k, vs in master.vertices_of.items():
                times = [schedule.phase_interval(graph, v, "M")[0] % omega for v in vs]
                starts[k] = min(times) if times else 0.0
            centre = rng.uniform(0.0, omega)
            ordered = sorted(
                master.integers,
                key=lambda k: (min(abs(starts[k] - centre), omega - abs(starts[k] - centre)), k),
            )
            count = min(size, self.size_of.get(("window",), size))
            return f"window at {centre:.1f} s", ("window",), set(ordered[:count]), None
        robots = list(range(len(graph.robots)))
        excess = self._excess_energy()
        if kind == "pair":
            pairs: dict[tuple[int, int], int] = defaultdict(int)
            for rs in robots_of.values():
                if len(rs) == 2:
                    pairs[tuple(sorted(rs))] += 1  # type: ignore[index]
            if pairs:
                keys = sorted(pairs)
                weights = (
                    [excess[a] + excess[b] for a, b in keys]
                    if excess is not None
                    else [float(pairs[p]) for p in keys]
                )
                chosen = rng.choices(keys, weights=weights)[0]
                key: tuple[object, ...] = ("pair", *chosen)
                free = self._trim(
                    rng,
                    {k for k, rs in robots_of.items() if rs <= set(chosen)},
                    min(size, self.size_of.get(key, size)),
                )
                names = f"{graph.robots[chosen[0]].name}+{graph.robots[chosen[1]].name}"
                return f"robots {names}", key, free, frozenset(chosen)
        r = rng.choice(robots) if excess is None else rng.choices(robots, weights=excess)[0]
        key = ("robot", r)
        free = {k for k, rs in robots_of.items() if r in rs}
        free = self._trim(rng, free, min(size, self.size_of.get(key, size)))
        moving = frozenset(q for k in free for q in robots_of[k]) | {r}
        return f"robot {graph.robots[r].name}", key, free, moving

    def _excess_energy(self) -> list[float] | None:
        """Per robot, how much more energy the incumbent spends than the relaxation without
        zones, J, plus 1 J (so every robot keeps a chance); ``None`` without a relaxation.

        Where the collisions cost energy is where a neighbourhood can win it back: robot
        and pair neighbourhoods are drawn in proportion to this.
        """
        schedule = self.state.schedule
        if not self.relaxed_energy or schedule is None:
            return None
        now = {r.name: r.energy for r in schedule.robots}
        out = []
        for robot in self.graph.robots:
            relaxed, current = self.relaxed_energy.get(robot.name), now.get(robot.name)
            if relaxed is None or current is None:
                return None
            out.append(max(current - relaxed, 0.0) + 1.0)
        return out

    @staticmethod
    def _trim(rng: random.Random, free: set[int], size: int) -> set[int]:
        if len(free) <= size:
            return free
        return set(rng.sample(sorted(free), size))

    def lns(self, until: float) -> None:
        master = self.master
        assert master is not None
        rng = random.Random(self.options.seed)
        size = max(1, self.options.initial_free)
        total = len(master.integers)
        largest = total if total <= self.options.max_free else self.options.max_free
        while not self.stopping() and time.perf_counter() < until:
            if self.options.max_rounds is not None and self.rounds >= self.options.max_rounds:
                return
            if not master.integers:
                return
            key: tuple[object, ...] | None  # the size_of key (None: not drawn, no cap)
            if self.rounds == 0 and master.idle_pick:
                # first the idle modes alone: every pick free, every zone side kept
                label, key, free, moving = "idle modes", None, set(master.idle_pick), None
            else:
                label, key, free, moving = self.neighbourhood(rng, size)
            incumbent = self.state.values
            assert incumbent is not None and self.state.energy is not None
            best = self.state.energy
            t0 = time.perf_counter()
            result, proven = self.solve_neighbourhood(incumbent, free, until, moving)
            self.rounds += 1
            _log.debug(
                "LNS %s: %d free, %.2f s, %s, %s",
                label,
                len(free),
                time.perf_counter() - t0,
                result.status.value if result else None,
                result.objective if result else None,
            )
            better = result is not None and result.objective < best - 1e-9 * max(abs(best), 1.0)
            if better and result is not None and self._accept(result, f"LNS {label}"):
                self.improvements += 1
            if key is not None and proven and key in self.size_of:
                # grown back like the overall size (at once to the old size, the same cap
                # could be hit again)
                self.size_of[key] = int(self.size_of[key] * 1.5) + 1
            elif key is not None and not proven and not better:
                # out of time (or nodes) with nothing better: that key's next neighbourhood
                # frees half as many (drawn again, the same hard sub-MILP would eat the
                # same cap; on L s1 one robot's did, four times over)
                self.size_of[key] = max(4, len(free) // 2)
            if proven and result is not None and len(free) == total and moving is None:
                # every integer free and optimal (dropped lazy rows only relax the model,
                # and the solution keeps them): a bound for the whole problem
                self.state.raise_bound(result.bound, f"LNS {label}")
            size = min(largest, int(size * 1.5) + 1) if proven else max(4, int(size * 0.7))

    def solve_neighbourhood(
        self,
        incumbent: list[float],
        free: set[int],
        until: float,
        moving: frozenset[int] | None = None,
        schedule: Schedule | None = None,
        cap: float | None = None,
    ) -> tuple[SolveResult | None, bool]:
        """Solve with ``free`` free and the rest fixed; lazy zones inside (see the docstring).

        ``schedule`` is the schedule of ``incumbent`` (default: the state's incumbent's);
        ``cap`` the wall-clock cap of the neighbourhood, its lazy re-solves included, s
        (default ``neighbourhood_seconds``).

        With ``moving`` given, the continuous variables of the other robots are held at the
        incumbent's values too.  The solver sees only the free variables
        (:func:`_neighbourhood_model`).  Returns the best solution, as values of the whole
        master (or ``None``), and whether it was proven optimal for the neighbourhood.
        """
        master = self.master
        assert master is not None
        # lazy: a free zone whose rows hold with slack for both of its orders in the
        # incumbent is left out (its rows dropped) until a sub-solution violates it
        schedule = schedule or self.state.schedule
        assert schedule is not None
        # one wall-clock cap for the neighbourhood, its lazy re-solves included
        cap = self.options.neighbourhood_seconds if cap is None else cap
        until = min(until, time.perf_counter() + cap)
        lazy = {k for k in free if k in master.zone_of and self._far(k, schedule)}
        while True:
            seconds = until - time.perf_counter()
            if seconds <= 0 or self.interrupt.is_set:
                return None, False
            dropped = {r for k in lazy for r in master.rows_by_var[k]}
            sub, columns = _neighbourhood_model(master, incumbent, free - lazy, moving, dropped)
            result = self.solve(
                sub,
                seconds,
                SolveHooks(
                    hint=[incumbent[k] for k in columns], node_limit=self.options.node_limit
                ),
            )
            if not result.status.has_solution:
                return None, False
            values = list(incumbent)
            for k, value in zip(columns, result.values, strict=True):
                values[k] = value
            violated = [k for k in sorted(lazy) if not _repairable(master, k, values)]
            if not violated:
                return replace(result, values=values), result.status == SolveStatus.OPTIMAL
            lazy.difference_update(violated)

    def _far(self, k: int, schedule: Schedule) -> bool:
        """Whether zone variable ``k``'s phases are apart by a margin either way round in
        ``schedule``."""
        master = self.master
        assert master is not None
        res = master.zone_of[k]
        omega = schedule.cycle_time
        a = schedule.phase_interval(self.graph, res.first, res.first_phase)
        b = schedule.phase_interval(self.graph, res.second, res.second_phase)
        # a margin of a tenth of the cycle: far phases stay apart after local changes
        margin = 0.1 * omega + self.graph.safety_gap
        return not phases_overlap(a, b, omega, margin, time_tolerance(omega))

    # ---- 5. bound

    def full_solve(self, seconds: float, hint: list[float] | None) -> None:
        master = self.master
        assert master is not None

        def progress(objective: float, bound: float) -> None:
            if not math.isnan(objective):
                self.state.full_incumbent(objective)
            if not math.isnan(bound):
                self.state.raise_bound(bound, "full MILP")

        result = self.solve(
            master.built.model, seconds, SolveHooks(hint=hint, on_progress=progress)
        )
        self.full_result = result
        if result.status in (SolveStatus.OPTIMAL, SolveStatus.FEASIBLE):
            self.state.raise_bound(result.bound, "full MILP")
        if result.status == SolveStatus.OPTIMAL:
            self.state.raise_bound(result.objective, "full MILP (optimal)")
        if result.status == SolveStatus.INFEASIBLE:
            self.no_schedule_exists(f"no schedule exists at cycle time {self.cycle_time:.6g} s")

    def lp_bound(self) -> None:
        master = self.master
        assert master is not None
        model = master.built.model
        relaxation = replace(model, variables=[replace(v, integer=False) for v in model.variables])
        result = self.solve(relaxation, self.remaining(), SolveHooks())
        if result.status == SolveStatus.OPTIMAL:
            self.state.raise_bound(result.objective, "LP relaxation")


def optimise_anytime(
    graph: CellGraph,
    cycle_time: float | None = None,
    relax: float | None = None,
    options: AnytimeOptions | None = None,
    progress: ProgressCallback | None = None,
    interrupt: Interrupt | None = None,
    energy: dict[int, VertexEnergy] | None = None,
) -> AnytimeOutcome:
    """Minimise the energy per cycle within a total time limit (see the module docstring).

    ``cycle_time`` in s, or ``None`` for the collision-free time optimum lengthened by
    ``relax`` %.  ``progress`` is called (from the solving threads) whenever the incumbent
    or the bound changes; ``interrupt`` stops the run from another thread (or from a signal
    handler), which then returns the best schedule found.  Ctrl-C (SIGINT) or SIGTERM does
    the same when the run is in the main thread (its handlers are installed for the run;
    the outcome's ``stop_signal`` says which signal came).

    Raises
    ------
    EnergyDataError
        If the cell lacks energy profiles or waiting powers.
    """
    options = options or AnytimeOptions()
    if not options.time_limit > 0:
        raise ValueError(f"time limit must be positive, got {options.time_limit}")
    started = time.perf_counter()
    interrupt = interrupt or Interrupt()
    energy_future: Future[dict[int, VertexEnergy]] = Future()
    if energy:
        energy_future.set_result(energy)
    else:

        def compute_energy() -> None:
            try:
                energy_future.set_result(try_measured_energy(graph) or measured_energy(graph))
            except BaseException as exc:  # re-raised by whoever needs the data
                energy_future.set_exception(exc)

        threading.Thread(target=compute_energy, name="anytime-energy", daemon=True).start()
    state = _State(started, progress)
    run = _Run(graph, options, interrupt, state, energy_future)
    errors: list[BaseException] = []

    finished: list[threading.Event] = []

    def guarded(target: Callable[[], None]) -> Callable[[], None]:
        done = threading.Event()
        finished.append(done)

        def body() -> None:
            try:
                target()
            except BaseException as exc:  # re-raised in the calling thread
                errors.append(exc)
                interrupt.interrupt()
            finally:
                done.set()

        return body

    use_relaxation = options.relaxation and graph.has_alternatives
    parallel_bound = options.threads >= 2 and options.full_milp
    # with two threads the relaxation without zones runs in the bound thread, alongside the
    # first schedule's search (from the start when the cycle time is given), then the full
    # MILP; the search waits for the relaxation's alternatives (so they enter it at the
    # same point in every run)
    relaxed: Future[dict[tuple[str, int, int], float] | None] = Future()
    relaxation_stop = interrupt.linked()  # also ends it when there is no first schedule
    constructed = threading.Event()
    bound_started = threading.Event()

    def bound(cycle: float) -> None:
        try:
            if use_relaxation:
                seconds = min(run.remaining(), RELAXATION_SHARE * options.time_limit)
                relaxed.set_result(run.relaxation_solve(cycle, seconds, relaxation_stop))
        finally:
            if not relaxed.done():
                relaxed.set_result(None)
        while not constructed.wait(0.05):
            if run.stopping():
                return
        if run.master is not None and state.values is not None and not run.stopping():
            # hinted with the construction's schedule
            run.full_solve(run.remaining(), state.values)

    def start_bound(cycle: float) -> None:
        if parallel_bound and not bound_started.is_set() and not interrupt.is_set:
            bound_started.set()
            threading.Thread(
                target=guarded(lambda: bound(cycle)), name="anytime-bound", daemon=True
            ).start()

    def search() -> None:
        if cycle_time is not None and relax is None:
            start_bound(cycle_time)
        try:
            first_schedule()
        finally:
            constructed.set()
            if state.values is None:
                relaxation_stop.interrupt()
        if state.values is None or interrupt.is_set:
            return
        if use_relaxation:
            if bound_started.is_set():
                choices = relaxed.result()
            else:
                assert run.cycle_time is not None  # a first schedule has one
                choices = run.relaxation_solve(
                    run.cycle_time, min(run.remaining(), RELAXATION_SHARE * options.time_limit)
                )
            if choices is not None and not interrupt.is_set:
                run.construct_from_relaxation(choices)
        if parallel_bound:
            run.lns(run.deadline)
            return
        run.lp_bound()
        if not options.full_milp:
            run.lns(run.deadline)
            return
        # one thread: half of what is left to the search, the rest to the full MILP
        run.lns(time.perf_counter() + 0.5 * run.remaining())
        if not run.stopping():
            run.full_solve(run.remaining(), state.values)

    def first_schedule() -> None:
        run.cycle_time = run.derive_cycle(cycle_time, relax)
        if (
            run.cycle_time is None
            and cycle_time is not None
            and not run.infeasible
            and not interrupt.is_set
        ):
            # no zone sides within the time MILP's share (none proven impossible either):
            # the master MILP looks for a first schedule in the time left (construct)
            run.notes.append(
                f"no time schedule ({run.failure or 'out of time'}): the master MILP looks for one"
            )
            run.failure = ""
            run.cycle_time = cycle_time
        if run.cycle_time is None or interrupt.is_set:
            return
        run.debug("cycle time derived")
        start_bound(run.cycle_time)
        run.master = _master(graph, run.cycle_time, run.energy_data(), graph.collision_zones)
        run.debug("master built")
        if interrupt.is_set:
            return
        run.construct()
        run.debug("constructed")

    signalled: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        signalled.append(signum)
        interrupt.interrupt()

    # Ctrl-C and SIGTERM alike: a handler, not KeyboardInterrupt, so the threads finish
    # their solves cleanly (an interrupted Thread.join can leave a thread running into
    # interpreter shutdown), and every phase, the time optimum included, stops through the
    # interrupt with the best schedule so far
    previous = {}
    if threading.current_thread() is threading.main_thread():
        previous = {stop: signal.signal(stop, on_signal) for stop in STOP_SIGNALS}
    try:
        threading.Thread(target=guarded(search), name="anytime-search", daemon=True).start()
        while not all(done.is_set() for done in finished):
            finished[-1].wait(0.05)
            if time.perf_counter() > run.deadline or run.stopping():
                # proven, or the solves' own limits (which omit model translation) overrun
                interrupt.interrupt()
    finally:
        for stop, handler in previous.items():
            signal.signal(stop, handler)
    interrupted = bool(signalled)
    run.debug(f"threads left: {[t.name for t in threading.enumerate()]}")
    if errors:
        raise errors[0]
    natural = run.remaining() <= 0 or state.proven(options.relative_gap)
    interrupted = interrupted or (interrupt.is_set and not natural)
    outcome = _finish(run, state, started, interrupted)
    outcome.stop_signal = signalled[0] if signalled else None
    return outcome


def _finish(run: _Run, state: _State, started: float, interrupted: bool) -> AnytimeOutcome:
    """The best of the search's and the full MILP's schedules, with the bound and status."""
    master = run.master
    graph = run.graph
    # the full MILP's incumbent, if better than the search's (checked like the others)
    full = run.full_result
    if master is not None and full is not None and full.status.has_solution:
        run._accept(full, "full MILP")
    seconds = time.perf_counter() - started
    gap = _gap(state.energy, state.bound)
    proven = gap is not None and gap <= run.options.relative_gap
    stopped: StopReason
    if state.schedule is None:
        stopped = StopReason.INTERRUPTED if interrupted else StopReason.NO_SCHEDULE
        status = SolveStatus.INFEASIBLE if run.infeasible else (SolveStatus.NO_SOLUTION)
    else:
        stopped = (
            StopReason.PROVEN_OPTIMAL
            if proven
            else StopReason.INTERRUPTED
            if interrupted
            else StopReason.ROUND_LIMIT
            if run.options.max_rounds is not None and run.rounds >= run.options.max_rounds
            else StopReason.TIME_LIMIT
        )
        status = SolveStatus.OPTIMAL if proven else SolveStatus.FEASIBLE
    result = SolveResult(
        status=status,
        objective=state.energy if state.energy is not None else math.nan,
        bound=state.bound if state.bound is not None else math.nan,
        solve_seconds=seconds,
        solver=run.options.solver,
        values=list(state.values or []),
        message=f"anytime: {stopped}" + (f" ({run.failure})" if run.failure else ""),
    )
    resolutions = master.built.resolutions if master is not None else ()
    notes = [
        *run.notes,
        f"anytime solve: {stopped} after {seconds:.1f} s, {run.rounds} neighbourhood(s), "
        f"{run.improvements} improvement(s), best from {state.source or '-'}",
    ]
    if state.energy is not None:
        gap_text = "unknown" if gap is None else f"{100 * gap:.4g} %"
        bound_text = "none" if state.bound is None else f"{state.bound:,.1f} J"
        notes.append(
            f"best energy (MILP) {state.energy:,.1f} J, proven lower bound {bound_text}, "
            f"gap {gap_text}"
        )
    energy = master.energy if master is not None else None
    outcome = Result(
        "energy",
        result,
        state.schedule,
        run.cycle_time,
        EnergyFigures(
            milp=state.energy,
            evaluated=total_energy(state.schedule) if state.schedule is not None else None,
        )
        if state.schedule is not None
        else EnergyFigures(),
        energy_model=EnergyModel("measured", energy) if energy is not None else None,
        check=check_schedule(
            graph.cell, state.schedule, graph.collision_zones, graph=graph, energy=energy
        )
        if state.schedule is not None
        else None,
        resolutions=tuple(resolutions),
        notes=tuple(notes),
        stop_reason=stopped,
        graph=graph,
        search=SearchRecord(
            rounds=run.rounds,
            improvements=run.improvements,
            first_feasible_seconds=state.first_feasible,
            history=tuple(state.history),
        ),
    )
    return AnytimeOutcome(
        outcome=outcome,
        stopped=stopped,
        first_feasible_seconds=state.first_feasible,
        history=list(state.history),
        rounds=run.rounds,
        improvements=run.improvements,
        seconds=seconds,
        graph=graph,
        notes=list(run.notes),
        failure=run.failure,
        cycle_lower_bound=None
        if state.schedule is not None
        else max(robot_cycle_lower_bounds(graph).items(), key=lambda item: item[1]),
    )

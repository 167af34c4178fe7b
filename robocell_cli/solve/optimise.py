"""Solving the two MILPs for a cell: time optimum, energy at a cycle time, diagnostics.

Every schedule found passes through the independent checker before it is returned.  A solve
stopped by Ctrl-C or SIGTERM raises :class:`InterruptedWithBest`, which carries the best
solution found so far read back as a checked :class:`Result`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import replace

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.energy.sources import (
    EnergyModel,
)
from robocell_cli.milp.backends import (
    DEFAULT_BACKEND,
    Backend,
    Interrupt,
    ProgressHook,
    SolveHooks,
    SolveInterrupted,
    SolveOptions,
    get_backend,
)
from robocell_cli.milp.build import (
    BuiltModel,
    build_energy_milp,
    build_time_milp,
    cycle_time_lower_bound,
)
from robocell_cli.milp.extract import read_schedule
from robocell_cli.milp.model import LinearModel, total
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.schedule.energy import total_energy
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.result import EnergyFigures, Result


class InterruptedWithBest(SolveInterrupted):
    """A solve of an optimisation stopped by Ctrl-C or SIGTERM (a ``KeyboardInterrupt``).

    Attributes
    ----------
    result
        The interrupted solve's :class:`SolveResult` (as :class:`SolveInterrupted`).
    best
        Its best solution so far as a :class:`Result`: the schedule read back and checked
        against the resolutions that solve had (``None`` if it had no solution yet).
        :func:`robocell_cli.optimise` checks it again against every declared zone.
    graph
        The graph solved.
    """

    def __init__(self, result: SolveResult, best: Result | None, graph: CellGraph) -> None:
        super().__init__(result)
        self.best = best
        self.graph = graph


def _solve(
    backend: Backend,
    model: LinearModel,
    options: SolveOptions,
    graph: CellGraph,
    finish: Callable[[SolveResult], Result],
    interrupt: Interrupt | None = None,
    on_progress: ProgressHook | None = None,
) -> SolveResult:
    """``backend.solve(model, options)``; on an interrupt, :class:`InterruptedWithBest` with
    ``finish`` of the best solution so far.

    ``interrupt`` (a hook every backend takes) stops the solve from another thread: it then
    returns its best solution so far (status ``feasible`` or ``no_solution``), no exception.
    ``on_progress`` is called with (best objective, best bound) as they change (SCIP).
    """
    try:
        return backend.solve(
            model, options, SolveHooks(interrupt=interrupt, on_progress=on_progress)
        )
    except SolveInterrupted as exc:
        if isinstance(exc, InterruptedWithBest):
            raise
        partial = exc.result
        solved = len(partial.values) == len(model.variables)  # a solution of this model
        best = finish(partial) if partial.status.has_solution and solved else None
        raise InterruptedWithBest(partial, best, graph) from exc


def _finish(
    built: BuiltModel,
    graph: CellGraph,
    result: SolveResult,
    energy: EnergyModel | None,
    resolutions: tuple[Resolution, ...],
    cycle_time: float | None,
) -> Result:
    """The result of one solve: its schedule read back and checked with ``energy``."""
    if not result.status.has_solution:
        return Result(
            built.kind, result, None, cycle_time, energy_model=energy, resolutions=resolutions
        )
    vertices = energy.vertices if energy is not None else None
    schedule = read_schedule(built, graph, result, vertices)
    return Result(
        built.kind,
        result,
        schedule,
        schedule.cycle_time,
        EnergyFigures(
            milp=result.objective if built.kind == "energy" else None,
            evaluated=total_energy(schedule),
        ),
        energy_model=energy,
        check=check_schedule(graph.cell, schedule, resolutions, graph=graph, energy=vertices),
        resolutions=resolutions,
    )


def optimise_time(
    graph: CellGraph,
    resolutions: Iterable[Resolution] = (),
    solver: str = DEFAULT_BACKEND,
    options: SolveOptions | None = None,
    fastest_movements: bool = True,
    energy: EnergyModel | None = None,
    interrupt: Interrupt | None = None,
    progress: ProgressHook | None = None,
) -> Result:
    """Minimise the cycle time (thesis 3.1) respecting ``resolutions``.

    Many schedules share the optimal cycle time (movements off the critical path may take
    any duration that fits, waits may sit anywhere).  With ``fastest_movements`` a second
    solve at that cycle time picks the one whose movements are as fast as possible and
    start as early as possible, as a controller running at full speed would; this makes the
    time-optimal schedule, and its energy, independent of the solver that found it.

    The schedule's energies are evaluated with ``energy`` (default: the cell's measured
    profiles where it has them).  ``interrupt`` stops both solves from another thread (the
    anytime solve's Ctrl-C): the result is then the first solve's best so far, not optimal.
    ``progress`` gets the first solve's (best tau, bound on tau), tau = 1/omega in 1/s.
    """
    resolutions = tuple(resolutions)
    built = build_time_milp(graph, resolutions)
    options = options or SolveOptions()
    backend = get_backend(solver)
    if energy is None:
        energy = EnergyModel.try_measured(graph)

    def finish(result: SolveResult) -> Result:
        return _finish(built, graph, result, energy, resolutions, None)

    result = _solve(backend, built.model, options, graph, finish, interrupt, progress)
    stopped = interrupt is not None and interrupt.is_set
    if fastest_movements and result.status == SolveStatus.OPTIMAL and not stopped:
        second = _fastest_at_optimum(built, result, backend, options, graph, finish, interrupt)
        if second is not None:
            result = second
    return finish(result)


def fastest_model(built: BuiltModel, tau_lb: float, tau_ub: float) -> LinearModel:
    """The time MILP with tau in [tau_lb, tau_ub]: shortest movements, then earliest starts."""
    tau = built.frame.tau
    assert tau is not None
    # the specs are frozen: new lists are copy enough
    model = LinearModel(
        built.model.name,
        list(built.model.variables),
        list(built.model.constraints),
        built.model.objective,
        built.model.sense,
    )
    spec = model.variables[tau.index]
    model.variables[tau.index] = replace(spec, lb=tau_lb, ub=tau_ub)
    # durations dominate (each at most 1 in transformed units); starts break the ties
    movements = total(x.movement for x in built.variables.vertices)
    starts = total(x.start for x in built.variables.vertices)
    weight = 1e-3 / max(len(built.variables.vertices), 1)
    model.set_objective(movements + starts * weight, "min")
    return model


def _fastest_at_optimum(
    built: BuiltModel,
    first: SolveResult,
    backend: Backend,
    options: SolveOptions,
    graph: CellGraph,
    finish: Callable[[SolveResult], Result],
    interrupt: Interrupt | None = None,
) -> SolveResult | None:
    """Re-solve with tau fixed at its optimum: shortest movements, then earliest starts
    (interrupted: ``finish`` of its best solution so far, at the optimal cycle time)."""
    assert built.frame.tau is not None
    spec = built.model.variables[built.frame.tau.index]
    tau_star = first.values[built.frame.tau.index]
    fastest = fastest_model(built, min(tau_star, spec.ub), spec.ub)
    second = _solve(backend, fastest, options, graph, finish, interrupt)
    if not second.status.has_solution or (interrupt is not None and interrupt.is_set):
        return None
    # report the cycle-time objective and bound of the first solve, the second's values
    return replace(
        second,
        objective=first.objective,
        bound=first.bound,
        solve_seconds=first.solve_seconds + second.solve_seconds,
        status=first.status,
    )


def fastest_at_cycle(
    graph: CellGraph,
    cycle_time: float,
    resolutions: Iterable[Resolution] = (),
    solver: str = DEFAULT_BACKEND,
    options: SolveOptions | None = None,
    choices: Mapping[tuple[str, int, int], float] | None = None,
    energy: EnergyModel | None = None,
    interrupt: Interrupt | None = None,
) -> Result:
    """The schedule a controller without optimisation runs at ``cycle_time`` s.

    Every movement as fast as the links and resolutions allow, every vertex as early as
    possible, waits filling the rest of the cycle: a baseline for cells that cannot run
    everything at full speed (fixed-length work, stay limits).  ``choices`` fixes
    alternative selections, (kind, vertex, index) -> 0 or 1 (x_iq for ``"position"``,
    y_it for ``"path"``); the others stay free.  ``energy`` evaluates and checks the
    schedule (default: the cell's measured profiles, if it has them).  ``interrupt``
    stops the solve from another thread.
    """
    resolutions = tuple(resolutions)
    built = build_time_milp(graph, resolutions)
    tau = 1.0 / cycle_time
    model = fastest_model(built, tau, tau)
    binaries = built.variables.choices.binaries
    for key, value in (choices or {}).items():
        if key in binaries:
            k = binaries[key].index
            model.variables[k] = replace(model.variables[k], lb=value, ub=value)
    energy = energy if energy is not None else EnergyModel.try_measured(graph)

    def finish(result: SolveResult) -> Result:
        return _finish(built, graph, result, energy, resolutions, cycle_time)

    result = _solve(get_backend(solver), model, options or SolveOptions(), graph, finish, interrupt)
    outcome = finish(result)
    return replace(
        outcome, notes=(f"fastest schedule at {cycle_time:g} s, no energy optimisation",)
    )


def optimise_energy(
    graph: CellGraph,
    cycle_time: float,
    resolutions: Iterable[Resolution] = (),
    solver: str = DEFAULT_BACKEND,
    options: SolveOptions | None = None,
    energy: EnergyModel | None = None,
    progress: ProgressHook | None = None,
) -> Result:
    """Minimise the energy per cycle at ``cycle_time`` s (thesis 3.2) with ``energy``
    (default: the cell's measured profiles); ``progress`` gets (best energy, bound), J.

    When the cycle time is infeasible, :attr:`Result.shortest_cycle` carries the shortest
    cycle time the time MILP with the same resolutions found, and
    :attr:`Result.shortest_cycle_proven` whether it proved it the shortest.

    Raises
    ------
    EnergyDataError
        If the cell lacks energy profiles or waiting powers.
    """
    resolutions = tuple(resolutions)
    if energy is None:
        energy = EnergyModel.measured(graph)
    built = build_energy_milp(graph, cycle_time, energy, resolutions)
    options = options or SolveOptions()

    def finish(result: SolveResult) -> Result:
        return _finish(built, graph, result, energy, resolutions, cycle_time)

    result = _solve(get_backend(solver), built.model, options, graph, finish, None, progress)
    outcome = finish(result)
    if result.status == SolveStatus.INFEASIBLE:
        fastest = optimise_time(graph, resolutions, solver, options, energy=energy)
        outcome = with_shortest_cycle(outcome, graph, fastest)
    return outcome


def with_shortest_cycle(outcome: Result, graph: CellGraph, fastest: Result) -> Result:
    """``outcome`` (no schedule at its cycle time) with what the time MILP ``fastest`` knows:
    the shortest cycle time it found, whether it proved it, and a proven lower bound on
    every cycle time, s (its bound 1/tau, at least each robot's shortest own cycle)."""
    if fastest.cycle_time is None or not fastest.status.has_solution:
        return outcome
    proven = fastest.status == SolveStatus.OPTIMAL
    bound = cycle_time_lower_bound(graph)
    tau_bound = fastest.solve.bound  # the time MILP maximises tau = 1/omega
    if math.isfinite(tau_bound) and tau_bound > 0:
        bound = max(bound, 1.0 / tau_bound)
    return replace(
        outcome,
        shortest_cycle=fastest.cycle_time,
        shortest_cycle_proven=proven,
        # never above the cycle found (solver tolerances), the cycle itself when proven
        shortest_cycle_bound=fastest.cycle_time if proven else min(bound, fastest.cycle_time),
    )


def at_full_speed(graph: CellGraph) -> CellGraph:
    """The graph with every movement fixed at its fastest duration (100 % speed limit); for
    a robot with alternatives, every path at its own fastest duration."""
    vertices = []
    for v in graph.vertices:
        if v.chooses:
            # every path at its own fastest duration; the envelope over them
            paths = tuple(replace(p, dm_max=p.dm_min) for p in v.paths)
            fastest = max(p.dm_min for p in paths)
            vertices.append(replace(v, dm_max=fastest, paths=paths))
        else:
            vertices.append(replace(v, dm_max=v.dm_min))
    return replace(graph, vertices=tuple(vertices))


def at_uniform_speed(graph: CellGraph, speed: float) -> CellGraph:
    """The graph with every movement fixed at its duration at joint-speed limit ``speed`` %.

    Raises
    ------
    ValueError
        If a vertex has no data at that speed (outside its sampled range).
    """
    from robocell_cli.energy.sources import speed_map

    cell = graph.cell
    vertices = []
    for v in graph.vertices:
        if v.is_dummy:
            vertices.append(v)
            continue
        vertex = cell.find_vertex(v.name)
        if v.chooses:
            paths = []
            for p in v.paths:
                mapping = speed_map(cell, vertex.movement_data(p.label))
                d = p.dm_min if mapping is None else float(mapping.duration(speed))
                paths.append(replace(p, dm_min=d, dm_max=d))
            lo, hi = min(p.dm_min for p in paths), max(p.dm_max for p in paths)
            vertices.append(replace(v, dm_min=lo, dm_max=hi, paths=tuple(paths)))
            continue
        mapping = speed_map(cell, vertex)
        d = v.dm_min if mapping is None else float(mapping.duration(speed))
        vertices.append(replace(v, dm_min=d, dm_max=d))
    return replace(graph, vertices=tuple(vertices))


def full_speed_baseline(
    graph: CellGraph, solver: str = DEFAULT_BACKEND, options: SolveOptions | None = None
) -> Result:
    """The thesis's baseline: every movement at full speed, collisions ignored.

    The shortest cycle that the links allow with every duration at dm_min; its energy is
    the profiles at dm_min plus the waits to the end of that cycle.
    """
    fast = at_full_speed(graph)
    outcome = optimise_time(fast, (), solver, options)
    return replace(outcome, notes=("full speed (every movement at dm_min), collisions ignored",))


def relaxed(cycle_time: float, percent: float) -> float:
    """``cycle_time`` lengthened by ``percent`` %."""
    if not (percent >= 0 and math.isfinite(percent)):
        raise ValueError(f"relaxation must be a non-negative percentage, got {percent}")
    return cycle_time * (1.0 + percent / 100.0)

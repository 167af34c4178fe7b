"""The public entry points: optimise, check and simulate a cell (re-exported by the package).

This module sits above the solver, the simulators and the estimator and below the studies
and the CLI: it turns :class:`~robocell_cli.solve.options.OptimiseOptions` into a
simulator and an energy source and runs the simulate-optimise-resolve loop.  Import it
(or :mod:`robocell_cli`) from Python::

    import robocell_cli as rc

    cell = rc.load_cell("cells/figure-2-1.yaml")
    result = rc.optimise(cell, rc.OptimiseOptions(relax=15))
    print(result.status, result.cycle_time, result.energy.evaluated)

Units: s, J, W, %.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from robocell_cli import simulators
from robocell_cli.cell.graph import CellGraph, Resolution, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import EnergyModel, EnergySource
from robocell_cli.errors import NoScheduleError, OptionsError, SimulatorError
from robocell_cli.milp.backends import Interrupt
from robocell_cli.milp.result import SolveStatus
from robocell_cli.schedule import Schedule
from robocell_cli.solve.checker import CheckReport, check_schedule, resolutions_to_check
from robocell_cli.solve.loop import complete_measurements, interpolate_speeds, run_loop
from robocell_cli.solve.optimise import (
    InterruptedWithBest,
    at_uniform_speed,
    fastest_at_cycle,
    optimise_time,
)
from robocell_cli.solve.options import OptimiseOptions, check_cycle, choose_energy_source
from robocell_cli.solve.result import Result, StopReason
from robocell_cli.solve.simulator import SimulationResult, Simulator

if TYPE_CHECKING:
    # the anytime solve is imported when it runs (start-up of the other entry points)
    from robocell_cli.solve.anytime import AnytimeOptions, AnytimeOutcome, Progress

ProgressCallback = Callable[[str], None]
"""Called with a line of progress text after each MILP of the loop."""


def make_simulator(
    cell: Cell, name: str = "auto", options: Mapping[str, str] | None = None
) -> Simulator:
    """The simulator ``name`` with ``options``; ``auto``: the default for ``cell``.

    Raises
    ------
    OptionsError
        If no simulator has that name or it rejects the options.
    """
    if name == "auto":
        name = simulators.default_for(cell)
    try:
        return simulators.create(name, dict(options or {}))
    except SimulatorError as exc:
        raise OptionsError(OptionsError.literal(exc)) from None


def energy_source(
    options: OptimiseOptions, cell: Cell, simulator: Simulator
) -> EnergySource | None:
    """The energy source ``options`` ask for with ``simulator`` (``None``: measured).

    The choice is :func:`~robocell_cli.solve.options.choose_energy_source`'s; the estimator
    model is loaded (and validated) now.
    """
    if choose_energy_source(options.energy, options.objective, cell, simulator) == "measured":
        return None
    from robocell_cli.estimator import estimated_energy_source

    return estimated_energy_source(simulator)


def optimise(
    cell: Cell,
    options: OptimiseOptions | None = None,
    *,
    simulator: Simulator | None = None,
    resolutions: Iterable[Resolution] = (),
    progress: ProgressCallback | None = None,
) -> Result:
    """Find the energy-optimal (or time-optimal) collision-free schedule of ``cell``.

    Parameters
    ----------
    cell
        The cell (:func:`robocell_cli.load_cell`, :func:`robocell_cli.cell_from_dict`).
    options
        What to optimise and how (default: :class:`OptimiseOptions` ``()``: the energy at
        the shortest collision-free cycle time, by the loop).  ``method="anytime"`` runs
        :func:`optimise_anytime` within ``time_limit`` and returns its best schedule as
        a result like the loop's (stop reason ``proven optimal``, ``time limit``, ...,
        graph, simulation); its history is in :func:`optimise_anytime`'s run.
    simulator
        A simulator object to use instead of ``options.simulator`` (e.g. your own
        implementation of :class:`~robocell_cli.solve.simulator.Simulator`).
    resolutions
        Collision resolutions already known (e.g. from an earlier result): the MILP
        starts with them as cuts.
    progress
        Called with a line of text after each MILP (the anytime method: after each new
        incumbent or bound).

    Returns
    -------
    Result
        The schedule (checked independently with the same energy data), the energy model
        optimised with, the stop reason and solver status, the iterations.

    Raises
    ------
    OptionsError, EnergyDataError, SimulatorError, EstimatorError, BackendError
        (all :class:`~robocell_cli.errors.RobocellError`) with messages saying what is wrong.
    InterruptedWithBest
        Ctrl-C or SIGTERM during a solve (a ``KeyboardInterrupt``); its ``best`` is the
        best schedule so far (:func:`interrupted_result`), or ``None`` when there is none
        that passes the checker against every declared zone.
    """
    options = options or OptimiseOptions()
    sim = simulator or make_simulator(cell, options.simulator, options.simulator_options)
    if options.method == "anytime":
        return _optimise_by_anytime(cell, options, sim, progress)
    try:
        return run_loop(
            cell,
            sim,
            options.objective,
            options.cycle,
            options.relax,
            options.cuts,
            options.max_iterations,
            options.solver,
            options.solve_options,
            progress,
            resolutions,
            energy_source=energy_source(options, cell, sim),
        )
    except InterruptedWithBest as stopped:
        stopped.best = interrupted_result(stopped.best, stopped.graph)
        raise


def _optimise_by_anytime(
    cell: Cell,
    options: OptimiseOptions,
    simulator: Simulator,
    progress: ProgressCallback | None,
) -> Result:
    """:func:`optimise` with ``method="anytime"``: :func:`optimise_anytime` with the same
    options, its result (stop reason, graph, simulation) returned as the loop's is."""
    from robocell_cli.solve.anytime import AnytimeOptions

    def say(p: Progress) -> None:
        if progress is not None:
            energy = "-" if p.energy is None else f"{p.energy:,.1f} J"
            bound = "-" if p.bound is None else f"{p.bound:,.1f} J"
            progress(f"{p.seconds:.1f} s: energy {energy}, bound {bound} ({p.source})")

    run = optimise_anytime(
        cell,
        AnytimeOptions.of(options),
        cycle=options.cycle,
        relax=options.relax,
        simulator=simulator,
        progress=say,
    )
    result = run.result
    if run.anytime.stopped == StopReason.INTERRUPTED:
        graph = run.anytime.graph
        # the best schedule so far, checked against every declared zone, or none
        best = result if result.check is not None and result.check.ok else None
        raise InterruptedWithBest(result.solve, best, graph)
    return result


def interrupted_result(best: Result | None, graph: CellGraph) -> Result | None:
    """The best solution of an interrupted solve as a result, if it is a schedule of the
    cell: ``None`` unless it passes the independent checker against every declared zone
    and every resolution it lists (what ``robocell check`` verifies).

    The result has stop reason ``interrupted``; it is not proven optimal (status
    ``feasible``) and not simulated.  Its ``energy.milp`` is not stated: the objective of
    an incumbent is not the linearised energy of its schedule (the MILP's epigraph
    variables need not be tight before the solve ends).
    """
    if best is None or best.schedule is None:
        return None
    schedule = interpolate_speeds(graph.cell, best.schedule)
    vertices = best.energy_model.vertices if best.energy_model is not None else None
    report = check_schedule(
        graph.cell,
        schedule,
        resolutions_to_check(graph, schedule),
        graph=graph,
        energy=vertices,
    )
    if not report.ok:
        return None
    return replace(
        best,
        schedule=schedule,
        check=report,
        energy=replace(best.energy, milp=None),
        stop_reason=StopReason.INTERRUPTED,
        graph=graph,
        notes=(
            *best.notes,
            "interrupted: the best schedule so far of the interrupted solve, "
            "not proven optimal and not simulated",
        ),
    )


@dataclass
class AnytimeRun:
    """An anytime solve and the simulation of its best schedule.

    Attributes
    ----------
    anytime
        The run: best schedule as a :class:`Result` (``anytime.outcome``), why it stopped,
        time to the first feasible schedule, history of incumbent and bound.
    simulation
        The simulator's run of the best schedule (``None`` without one); collisions there
        that no declared zone covers are not avoided by the anytime solve.
    """

    anytime: AnytimeOutcome
    simulation: SimulationResult | None

    @property
    def result(self) -> Result:
        """The best schedule, its energies, bound and gap (``anytime.outcome``)."""
        return self.anytime.outcome


def optimise_anytime(
    cell: Cell,
    options: AnytimeOptions | None = None,
    *,
    cycle: float | None = None,
    relax: float | None = None,
    simulator: Simulator | None = None,
    progress: Callable[[Progress], None] | None = None,
    interrupt: Interrupt | None = None,
) -> AnytimeRun:
    """Minimise the energy of a large cell within one total time limit (anytime solve).

    A collision-free schedule fast, improved by large-neighbourhood search, with a proven
    lower bound and gap (docs/model.md, "Anytime solve").  ``cycle`` in s, or the
    collision-free time optimum lengthened by ``relax`` %; collisions are the cell's
    declared zones.  ``simulator`` (default: the cell's default simulator) measures what
    the cell lacks first and runs the best schedule at the end; ``interrupt`` stops the run
    from another thread (Ctrl-C or SIGTERM does the same in the main thread), which returns
    the best schedule so far, not simulated (a stop is not kept waiting for a simulation).

    Raises
    ------
    EnergyDataError, SimulatorError, BackendError
        (all :class:`~robocell_cli.errors.RobocellError`).
    """
    from robocell_cli.solve.anytime import optimise_anytime as solve_anytime

    sim = simulator or make_simulator(cell)
    measured = complete_measurements(cell, sim)
    outcome = solve_anytime(
        build_graph(measured), cycle, relax, options, progress=progress, interrupt=interrupt
    )
    simulation = None
    if outcome.outcome.schedule is not None:
        best = replace(
            outcome.outcome, schedule=interpolate_speeds(measured, outcome.outcome.schedule)
        )
        outcome = replace(outcome, outcome=best)
        assert best.schedule is not None
        if outcome.stopped != StopReason.INTERRUPTED:
            simulation = sim.run(measured, best.schedule)
            # the result carries its simulation, as a loop's does
            best = replace(
                best,
                simulation=simulation,
                energy=replace(best.energy, simulated=simulation.energy),
            )
            outcome = replace(outcome, outcome=best)
    return AnytimeRun(outcome, simulation)


def measure_cell(cell: Cell, simulator: Simulator | None = None) -> Cell:
    """``cell`` with what it lacks measured (durations, energies, waiting powers).

    Vertices given only by a robot model and joints are simulated at the initial speed
    limits, as :func:`optimise` does first (default simulator: the cell's own).  A cell
    whose vertices all carry durations is returned unchanged.

    Raises
    ------
    SimulatorError, OptionsError
        (all :class:`~robocell_cli.errors.RobocellError`).
    """
    if all(v.measured for r in cell.robots for v in r.vertices):
        return cell
    return complete_measurements(cell, simulator or make_simulator(cell))


def check(
    cell: Cell,
    schedule: Schedule,
    *,
    all_zones: bool = True,
    energy: EnergyModel | None = None,
) -> CheckReport:
    """Check ``schedule`` against ``cell``, independently of how it was found.

    Parameters
    ----------
    all_zones
        Check every declared collision zone as well as the resolutions the schedule lists
        (the default, as ``robocell check`` does); ``False``: only the resolutions the
        schedule lists (``robocell check --listed-only``).  A cell given by robot models
        only is measured first (:func:`measure_cell`).
    energy
        The energy data to recompute its energy with (e.g. a result's
        :attr:`~robocell_cli.solve.result.Result.energy_model`); default: the cell's
        measured profiles.

    Raises
    ------
    KeyError
        If the schedule names vertices the cell does not have.
    """
    cell = measure_cell(cell)
    graph = build_graph(cell)
    return check_schedule(
        cell,
        schedule,
        resolutions_to_check(graph, schedule, listed_only=not all_zones),
        graph=graph,
        energy=energy.vertices if energy is not None else None,
    )


@dataclass(frozen=True)
class SimulationRun:
    """A schedule run in a simulator.

    Attributes
    ----------
    cell
        The cell as the simulator measured it (durations and energies completed).
    schedule
        The schedule that was run.
    simulator
        The simulator's name.
    result
        What happened: energy, cycle time, collisions, per vertex.
    """

    cell: Cell
    schedule: Schedule
    simulator: str
    result: SimulationResult


def simulate(
    cell: Cell,
    schedule: Schedule | None = None,
    *,
    speed: float | None = None,
    cycle: float | None = None,
    simulator: Simulator | str = "auto",
    simulator_options: Mapping[str, str] | None = None,
) -> SimulationRun:
    """Run ``schedule`` in a simulator, or a baseline schedule of ``cell``.

    Without a schedule: every movement at the uniform joint-speed limit ``speed`` %
    (default 100) in the shortest cycle the links allow, collisions ignored (the thesis's
    baseline); or, with ``cycle``, the fastest schedule at that cycle time, s.

    Raises
    ------
    OptionsError
        On more than one of ``schedule``, ``speed`` and ``cycle``, or a bad value.
    NoScheduleError
        If no baseline schedule exists at that speed or cycle time.
    SimulatorError
        If the simulator fails.
    """
    if sum(x is not None for x in (speed, schedule, cycle)) > 1:
        raise OptionsError(
            "give one of {speed}, {cycle} and {schedule}", "speed", "cycle", "schedule"
        )
    if cycle is not None:
        check_cycle(cycle)
    sim = (
        make_simulator(cell, simulator, simulator_options)
        if isinstance(simulator, str)
        else simulator
    )
    cell = complete_measurements(cell, sim)
    if schedule is not None:
        plan = schedule
    elif cycle is not None:
        fastest = fastest_at_cycle(build_graph(cell), cycle)
        if fastest.schedule is None:
            raise NoScheduleError(
                f"no schedule at {cycle:g} s: {fastest.status.value}",
                shortest_cycle=_shortest_cycle(cell),
            )
        plan = interpolate_speeds(cell, fastest.schedule)
    else:
        limit = 100.0 if speed is None else speed
        if not 0 < limit <= 100:
            raise OptionsError(f"{{speed}} must be in (0, 100] %, got {limit}", "speed")
        try:
            graph = at_uniform_speed(build_graph(cell), limit)
        except ValueError as exc:
            raise OptionsError(
                f"{{speed}} {limit:g}: {OptionsError.literal(exc)}", "speed"
            ) from None
        timed = optimise_time(graph)
        if timed.schedule is None:
            raise _no_uniform_schedule(cell, limit, timed.status)
        plan = timed.schedule.with_speeds(
            {v.name: limit for robot in timed.schedule.robots for v in robot.vertices}
        )
    return SimulationRun(cell, plan, sim.name, sim.run(cell, plan))


def _shortest_cycle(cell: Cell) -> float | None:
    """The shortest cycle time of any schedule of ``cell``, each movement's speed free and
    collisions ignored (what ``simulate`` ignores too), s; ``None`` if there is none."""
    free = optimise_time(build_graph(cell))
    return free.cycle_time if free.schedule is not None else None


def _no_uniform_schedule(cell: Cell, speed: float, status: SolveStatus) -> NoScheduleError:
    """Why no schedule runs every movement at ``speed`` %, with :func:`_shortest_cycle`."""
    message = f"no schedule at {speed:g} %: {status.value}"
    if status == SolveStatus.INFEASIBLE:
        message += " (every movement at that speed cannot meet the links at any cycle time)"
    return NoScheduleError(message, shortest_cycle=_shortest_cycle(cell))

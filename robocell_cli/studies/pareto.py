"""Pareto sweeps (thesis chapter 5): energy-optimal schedules over a range of cycle times,
by the exact loop (:func:`pareto`) or one anytime solve per cycle time
(:func:`pareto_anytime`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from robocell_cli import api
from robocell_cli.cell.graph import Resolution
from robocell_cli.cell.model import Cell
from robocell_cli.milp.result import SolveStatus
from robocell_cli.simulators.base import Simulator
from robocell_cli.solve.loop import complete_measurements
from robocell_cli.solve.optimise import relaxed
from robocell_cli.solve.options import OptimiseOptions, check_cycle, check_sweep
from robocell_cli.solve.result import StopReason
from robocell_cli.studies.experiment import bound_and_gap

if TYPE_CHECKING:
    from robocell_cli.solve.anytime import AnytimeOptions


@dataclass
class ParetoPoint:
    """An energy-optimal schedule at one cycle time."""

    cycle_time: float
    status: str
    milp_energy: float | None
    simulated_energy: float | None


def pareto(
    cell: Cell,
    simulator: Simulator,
    steps: int = 6,
    relax: float = 30.0,
    options: OptimiseOptions | None = None,
    progress: Callable[[str], None] | None = None,
    *,
    cycle: float | None = None,
) -> list[ParetoPoint]:
    """Energy-optimal schedules from the time optimum to ``relax`` % longer, ``steps`` of them.

    Every optimisation is :func:`robocell_cli.optimise` with ``options`` (default
    :class:`OptimiseOptions` ``()``, whose energy source ``auto`` decides the profiles);
    ``progress`` is called with a line after the time optimum and after each point.
    With ``cycle`` (s) the sweep starts there instead of at the time optimum (which is
    then not computed).
    """
    say = progress or (lambda _line: None)
    check_sweep(steps, relax)  # an OptionsError, a ValueError
    if cycle is not None:
        check_cycle(cycle)
    options = options or OptimiseOptions()
    cell = complete_measurements(cell, simulator)
    resolutions: tuple[Resolution, ...] = ()
    if cycle is None:
        timed = api.optimise(
            cell, replace(options, objective="time", cycle=None, relax=None), simulator=simulator
        )
        omega = timed.cycle_time
        if timed.stop_reason != StopReason.COLLISION_FREE or omega is None:
            return []
        resolutions = timed.resolutions
        say(f"time optimum {omega:.6g} s; {steps} cycle times up to {relax:g} % longer")
    else:
        omega = cycle
        say(f"from {omega:.6g} s: {steps} cycle times up to {relax:g} % longer")
    points = []
    for k in range(steps):
        cycle = relaxed(omega, relax * k / (steps - 1))
        looped = api.optimise(
            cell,
            replace(options, objective="energy", cycle=cycle, relax=None),
            simulator=simulator,
            resolutions=resolutions,
        )
        resolutions = looped.resolutions
        points.append(
            ParetoPoint(
                cycle,
                str(looped.stop_reason) if looped.status.has_solution else looped.status.value,
                looped.energy.milp,
                looped.simulation.energy if looped.simulation else None,
            )
        )
        energy = points[-1].milp_energy
        say(
            f"{k + 1}/{steps}: cycle {cycle:.6g} s, {points[-1].status}"
            + ("" if energy is None else f", energy (MILP) {energy:,.1f} J")
        )
    return points


@dataclass
class AnytimeParetoPoint(ParetoPoint):
    """A point of an anytime sweep: the best schedule one anytime solve found at a cycle
    time, with its proven lower bound (not proven optimal unless ``status`` says so).

    ``status`` is how the step's solve stopped (``proven optimal``, ``time limit``, ...)
    or, without a schedule, ``no schedule`` (``infeasible`` when none exists at that cycle
    time), with the reason in ``failure``.  ``bound`` is the proven lower bound of the MILP
    energy (J) and ``gap_pct`` (energy - bound) / energy in %; ``collisions`` counts the
    simulator's collisions in the schedule (0 when every collision is a declared zone).
    """

    bound: float | None = None
    gap_pct: float | None = None
    collisions: int = 0
    failure: str = ""


@dataclass
class AnytimeSweep:
    """An anytime sweep: its points, the cycle time it started from and each step's run.

    ``start`` is the first cycle time (s): the one given, or the collision-free time
    optimum of the first step's anytime solve; ``None`` when the first step found none
    (``failure`` says why, and there are no points).  ``runs`` are the steps' anytime runs
    (:class:`robocell_cli.api.AnytimeRun`: schedule, check, history), one per point.
    """

    points: list[AnytimeParetoPoint]
    start: float | None
    runs: list[api.AnytimeRun] = field(default_factory=list)
    failure: str = ""


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM stopped a step of an anytime sweep (``stop_signal``: which, or
    ``None``); ``points`` are the steps finished before it."""

    def __init__(self, stop_signal: int | None, points: list[AnytimeParetoPoint]) -> None:
        super().__init__()
        self.stop_signal = stop_signal
        self.points = points


def _anytime_point(cycle: float, run: api.AnytimeRun) -> AnytimeParetoPoint:
    outcome, result = run.anytime, run.result
    if result.schedule is None:
        status = "infeasible" if result.status == SolveStatus.INFEASIBLE else "no schedule"
        return AnytimeParetoPoint(
            cycle, status, None, None, failure=outcome.failure or f"stopped: {outcome.stopped}"
        )
    bound, gap = bound_and_gap(result)
    milp = result.energy.milp
    simulation = run.simulation
    return AnytimeParetoPoint(
        cycle,
        outcome.stopped,
        milp,
        simulation.energy if simulation is not None else None,
        bound=bound,
        gap_pct=gap,
        collisions=len(simulation.collisions) if simulation is not None else 0,
        failure=""
        if result.check is None or result.check.ok
        else "; ".join(str(v) for v in result.check.violations),
    )


def pareto_anytime(
    cell: Cell,
    simulator: Simulator,
    steps: int = 6,
    relax: float = 30.0,
    options: AnytimeOptions | None = None,
    progress: Callable[[str], None] | None = None,
    *,
    cycle: float | None = None,
) -> AnytimeSweep:
    """The energy/cycle-time trade-off of a large cell: one anytime solve per cycle time.

    ``steps`` cycle times from the start to ``relax`` % longer, each solved by
    :func:`robocell_cli.api.optimise_anytime` with ``options`` (default
    :class:`~robocell_cli.solve.anytime.AnytimeOptions` ``()``); ``options.time_limit`` is
    each step's own limit, so the sweep takes up to ``steps`` times it.  The start is
    ``cycle`` (s), or else the collision-free time optimum (over the declared zones) that
    the first step's solve derives within its limit.  Collisions are the cell's declared
    zones; each best schedule is checked against all of them and simulated.  A step that
    finds no schedule is a point without energies that says why (``status``,
    ``failure``); the sweep goes on.  ``progress`` is called with a line after each step.

    Raises
    ------
    OptionsError
        On fewer than 2 steps, a bad ``relax`` or ``cycle``.
    SweepInterrupted
        Ctrl-C or SIGTERM during a step (the steps before it in ``points``).
    EnergyDataError, SimulatorError, BackendError
        As :func:`robocell_cli.api.optimise_anytime`.
    """
    from robocell_cli.solve.anytime import AnytimeOptions

    check_sweep(steps, relax)
    if cycle is not None:
        check_cycle(cycle)
    options = options or AnytimeOptions()
    say = progress or (lambda _line: None)
    cell = complete_measurements(cell, simulator)
    points: list[AnytimeParetoPoint] = []
    runs: list[api.AnytimeRun] = []
    start = cycle
    for k in range(steps):
        percent = relax * k / (steps - 1)
        if start is None:  # the first step derives the time optimum, then solves at it
            run = api.optimise_anytime(cell, options, relax=0.0, simulator=simulator)
            start = run.result.cycle_time
            if start is None:
                if run.anytime.stopped == "interrupted":
                    raise SweepInterrupted(run.anytime.stop_signal, points)
                why = run.anytime.failure or f"stopped: {run.anytime.stopped}"
                return AnytimeSweep([], None, [], f"no collision-free time optimum ({why})")
            say(f"time optimum {start:.6g} s; {steps} cycle times up to {relax:g} % longer")
            at = start
        else:
            if k == 0:
                say(f"from {start:.6g} s: {steps} cycle times up to {relax:g} % longer")
            at = relaxed(start, percent)
            run = api.optimise_anytime(cell, options, cycle=at, simulator=simulator)
        if run.anytime.stopped == "interrupted":
            raise SweepInterrupted(run.anytime.stop_signal, points)
        point = _anytime_point(at, run)
        points.append(point)
        runs.append(run)
        say(
            f"{k + 1}/{steps}: cycle {at:.6g} s, {point.status}"
            + (
                f" ({point.failure})"
                if point.milp_energy is None
                else f", energy (MILP) {point.milp_energy:,.1f} J"
                + ("" if point.gap_pct is None else f", gap {point.gap_pct:.3g} %")
            )
        )
    return AnytimeSweep(points, start, runs)

"""The thesis's experiments (chapter 5) as functions: protocol, tables, Pareto sweeps.

Protocol per cell (section 5.1):

1. energy with every movement at full speed, collisions ignored (the baseline);
2. time optimisation, collision-free (T); many schedules share the optimal cycle time, and
   the thesis takes any of them as T.  ``baseline`` says which one the protocol reports:
   ``fastest-earliest`` (default) the loop's answer, re-solved at the optimal cycle time
   for the fastest movements and earliest starts (solver-independent); ``solver-first``
   the schedule the time MILP's solver returned first, under the same collision cuts (it
   depends on the solver). ``ExperimentResult.baseline`` records which one was taken;
3. energy optimisation at the optimal cycle time with the measured profiles (T + E1) and,
   where an estimator is available, with estimated profiles (T + E2);
4. energy optimisation at the cycle time relaxed by ``relax`` % with both.

Energies are those the simulator reports ("real" in the thesis's tables), next to the
MILP's own value.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING, Any

from robocell_cli import api
from robocell_cli.cell.graph import Resolution, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.milp.result import SolveStatus
from robocell_cli.output.tables import markdown_records
from robocell_cli.simulators.base import Simulator
from robocell_cli.solve.loop import complete_measurements, interpolate_speeds
from robocell_cli.solve.optimise import full_speed_baseline, optimise_time, relaxed
from robocell_cli.solve.options import (
    EnergyChoice,
    OptimiseOptions,
    TimeBaseline,
    check_cycle,
    check_sweep,
)
from robocell_cli.solve.result import Result, StopReason

if TYPE_CHECKING:
    from robocell_cli.solve.anytime import AnytimeOptions

TIME_BASELINES: tuple[TimeBaseline, ...] = ("fastest-earliest", "solver-first")


@dataclass
class Run:
    """One optimisation of the protocol, with its MILP and simulated energies (J)."""

    label: str
    cycle_time: float | None
    status: str
    milp_energy: float | None
    simulated_energy: float | None
    collisions: int
    iterations: int
    solve_seconds: float

    @property
    def difference_pct(self) -> float | None:
        """MILP versus simulated energy, % of the simulated one (Tables 5.2/5.3)."""
        if self.milp_energy is None or not self.simulated_energy:
            return None
        return 100.0 * (self.milp_energy - self.simulated_energy) / self.simulated_energy


@dataclass
class ExperimentResult:
    """All runs of the protocol on one cell."""

    cell: str
    relax_pct: float
    runs: dict[str, Run] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    baseline: dict[str, str] = field(default_factory=dict)
    """Which time-optimal schedule T is: ``requested`` and ``used`` (a :data:`TimeBaseline`)
    and ``why`` (how it was obtained, or why the requested one could not be used)."""

    def energy(self, label: str) -> float | None:
        """Simulated energy of a run, J."""
        run = self.runs.get(label)
        return run.simulated_energy if run else None

    def decrease_pct(self, label: str, reference: str) -> float | None:
        """Energy decrease of ``label`` against ``reference``, %."""
        a, b = self.energy(label), self.energy(reference)
        if a is None or not b:
            return None
        return 100.0 * (b - a) / b

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "cell": self.cell,
            "relax_pct": self.relax_pct,
            "runs": {
                k: {**asdict(v), "difference_pct": v.difference_pct} for k, v in self.runs.items()
            },
            "tables": tables(self),
            "notes": self.notes,
            "T_baseline": self.baseline,
        }


def _record(label: str, result: Result) -> Run:
    return Run(
        label=label,
        cycle_time=result.cycle_time,
        status=str(result.stop_reason) if result.status.has_solution else result.status.value,
        milp_energy=result.energy.milp,
        simulated_energy=result.simulation.energy if result.simulation else None,
        collisions=len(result.collisions),
        iterations=len(result.iterations),
        solve_seconds=sum(it.solve_seconds for it in result.iterations),
    )


def run_experiment(
    cell: Cell,
    simulator: Simulator,
    relax: float = 15.0,
    estimator: bool = False,
    options: OptimiseOptions | None = None,
    baseline: TimeBaseline = "fastest-earliest",
) -> ExperimentResult:
    """Run the chapter-5 protocol on ``cell`` (see the module docstring).

    Every optimisation is :func:`robocell_cli.optimise` with ``options`` (solver, limits,
    cuts; default :class:`OptimiseOptions` ``()``) and ``simulator``; E1 uses the measured
    profiles, E2 (with ``estimator``) the estimated ones.  ``baseline`` picks the
    time-optimal schedule reported as T (:data:`TimeBaseline`); it changes T's energy
    (and the decreases against it), never the cycle time the energy runs use.
    """
    if baseline not in TIME_BASELINES:
        raise ValueError(f"baseline must be one of {', '.join(TIME_BASELINES)}, got {baseline!r}")
    options = options or OptimiseOptions()
    result = ExperimentResult(cell.name, relax)
    cell = complete_measurements(cell, simulator)
    graph = build_graph(cell)

    full = full_speed_baseline(graph, options.solver, options.solve_options)
    if full.schedule is not None:
        sim = simulator.run(cell, interpolate_speeds(cell, full.schedule))
        result.runs["full_speed"] = Run(
            "full speed, collisions ignored",
            sim.cycle_time,
            full.status.value,
            full.energy.evaluated,
            sim.energy,
            len(sim.collisions),
            1,
            full.solve.solve_seconds,
        )
    else:
        result.notes.append(
            f"full-speed baseline: {full.status.value} (every movement "
            "at its fastest cannot satisfy the cell's constraints)"
        )

    timed = api.optimise(
        cell,
        replace(options, objective="time", cycle=None, relax=None),
        simulator=simulator,
    )
    result.runs["T"] = _record("time optimum", timed)
    result.baseline = {
        "requested": baseline,
        "used": "fastest-earliest",
        "why": "the loop's collision-free time optimum, re-solved at its cycle time for "
        "the fastest movements and earliest starts",
    }
    omega = timed.cycle_time
    if timed.stop_reason != StopReason.COLLISION_FREE or omega is None:
        result.notes.append(f"time optimisation ended: {timed.stop_reason}")
        return result
    if baseline == "solver-first":
        _solver_first_baseline(cell, simulator, options, timed, result)
    variants: list[tuple[str, EnergyChoice]] = [("E1", "measured")]
    if estimator:
        variants.append(("E2", "estimator"))
    else:
        result.notes.append("E2 (estimated profiles): no estimator for this cell")
    for name, source in variants:
        for label, cycle in ((name, omega), (f"{name}_relaxed", relaxed(omega, relax))):
            looped = api.optimise(
                cell,
                replace(options, objective="energy", cycle=cycle, relax=None, energy=source),
                simulator=simulator,
                resolutions=timed.resolutions,
            )
            result.runs[label] = _record(label, looped)
    return result


def _solver_first_baseline(
    cell: Cell,
    simulator: Simulator,
    options: OptimiseOptions,
    timed: Result,
    result: ExperimentResult,
) -> None:
    """Replace T by the time MILP's first optimal schedule, if it is collision-free.

    The time MILP of the loop's last iteration (its collision cuts ``timed.resolutions``)
    solved once, without the fastest-earliest second solve; the schedule is simulated like
    every other run.  If it collides, or its cycle time is not T's, the fastest-earliest
    T stays and ``result.baseline`` says why.
    """
    graph = timed.graph if timed.graph is not None else build_graph(cell)
    first = optimise_time(
        graph, timed.resolutions, options.solver, options.solve_options, fastest_movements=False
    )
    omega = timed.cycle_time
    assert omega is not None
    if first.schedule is None or first.cycle_time is None:
        result.baseline["used"] = "fastest-earliest"
        result.baseline["why"] = f"the solver's first schedule: {first.status.value}"
        return
    sim = simulator.run(cell, interpolate_speeds(cell, first.schedule))
    if abs(first.cycle_time - omega) > 1e-6 * max(1.0, omega):
        result.baseline["why"] = (
            f"the solver's first schedule has cycle time {first.cycle_time:.6g} s, "
            f"not T's {omega:.6g} s"
        )
        return
    if sim.collisions:
        result.baseline["why"] = (
            f"the solver's first schedule collides in simulation ({len(sim.collisions)} "
            "collision(s)); the fastest-earliest one does not"
        )
        return
    result.runs["T"] = Run(
        "time optimum",
        first.cycle_time,
        str(timed.stop_reason),
        first.energy.milp,
        sim.energy,
        0,
        len(timed.iterations),
        first.solve.solve_seconds,
    )
    result.baseline["used"] = "solver-first"
    result.baseline["why"] = (
        f"the {options.solver} solver's first optimal schedule of the time MILP under the "
        "loop's collision cuts (no fastest-earliest re-solve); collision-free in simulation"
    )


TABLE_COLUMNS: dict[str, tuple[str, ...]] = {
    "5.1": (
        "cell",
        "cycle_time_s",
        "full_speed_kJ",
        "T_kJ",
        "T+E1_kJ",
        "T+E2_kJ",
        "decrease_E1_pct",
        "decrease_E2_pct",
    ),
    "5.2": ("cell", "cycle_time_s", "milp_kJ", "simulated_kJ", "difference_pct"),
    "5.3": ("cell", "cycle_time_s", "milp_kJ", "simulated_kJ", "difference_pct"),
    "5.4": ("cell", "type", "relaxation_pct", "energy_J", "decrease_pct"),
}
"""The columns of each of the thesis's Tables 5.1-5.4 (a table without rows still has them)."""


def _row(table: str, *values: Any) -> dict[str, Any]:
    return dict(zip(TABLE_COLUMNS[table], values, strict=True))


def tables(result: ExperimentResult) -> dict[str, list[dict[str, Any]]]:
    """Rows shaped like the thesis's Tables 5.1-5.4 (energies in kJ, shares in %), keyed by
    :data:`TABLE_COLUMNS`."""

    def kj(energy: float | None) -> float | None:
        return None if energy is None else energy / 1000.0

    t = result.runs.get("T")
    omega = t.cycle_time if t else None
    table_1 = [
        _row(
            "5.1",
            result.cell,
            omega,
            kj(result.energy("full_speed")),
            kj(result.energy("T")),
            kj(result.energy("E1")),
            kj(result.energy("E2")),
            result.decrease_pct("E1", "T"),
            result.decrease_pct("E2", "T"),
        )
    ]
    quality: dict[str, list[dict[str, Any]]] = {"5.2": [], "5.3": []}
    for table, labels in (("5.2", ("E1", "E1_relaxed")), ("5.3", ("E2", "E2_relaxed"))):
        for label in labels:
            run = result.runs.get(label)
            if run is None:
                continue
            quality[table].append(
                _row(
                    table,
                    result.cell,
                    run.cycle_time,
                    kj(run.milp_energy),
                    kj(run.simulated_energy),
                    run.difference_pct,
                )
            )
    table_4 = []
    for kind, label, ref in (("controller", "E1_relaxed", "E1"), ("estimator", "E2_relaxed", "E2")):
        run = result.runs.get(label)
        if run is None:
            continue
        table_4.append(
            _row(
                "5.4",
                result.cell,
                kind,
                result.relax_pct,
                run.simulated_energy,
                result.decrease_pct(label, ref),
            )
        )
    return {"5.1": table_1, "5.2": quality["5.2"], "5.3": quality["5.3"], "5.4": table_4}


def markdown_tables(results: list[ExperimentResult]) -> str:
    """The four tables in Markdown, one row per cell (values rounded for display)."""
    titles = {
        "5.1": "Table 5.1: energy optimisation at the time-optimal cycle time",
        "5.2": "Table 5.2: MILP versus simulated energy, measured profiles",
        "5.3": "Table 5.3: MILP versus simulated energy, estimated profiles",
        "5.4": "Table 5.4: relaxed cycle time",
    }
    out = []
    for key, title in titles.items():
        rows = [row for r in results for row in tables(r)[key]]
        out.append(f"### {title}\n")
        if not rows:
            out.append("(no rows)\n")
            continue
        out.append(markdown_records(rows))
        out.append("")
    return "\n".join(out) + "\n"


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
    bound = result.solve.bound if math.isfinite(result.solve.bound) else None
    milp = result.energy.milp
    gap = None if bound is None or not milp else 100.0 * (milp - bound) / milp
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

"""The thesis's experiments (chapter 5) as functions: the protocol and its tables (the Pareto
sweeps are in :mod:`robocell_cli.studies.pareto`).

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

The anytime protocol (:class:`ExperimentOptions` with ``OptimiseOptions(method="anytime")``,
``robocell experiment --anytime``) is for cells too large for the exact loop: each energy
run is one anytime solve within the run's time limit, as ``robocell optimise --anytime``
does (collisions from the declared zones, measured energy data), carrying its proven lower
bound and gap (:class:`BoundedRun`); T is the loop's time optimisation with every declared
zone up front within the same limit, or, at a ``cycle`` given (the cell's own, say), the
fastest schedule at it.  ``ExperimentResult.cycle_basis`` says which, and whether the
time optimum was proven.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING, Any, Literal

from robocell_cli import api
from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.errors import OptionsError
from robocell_cli.milp.result import SolveStatus
from robocell_cli.output.tables import markdown_records
from robocell_cli.simulators.base import Simulator
from robocell_cli.solve.loop import complete_measurements, interpolate_speeds
from robocell_cli.solve.optimise import (
    fastest_at_cycle,
    full_speed_baseline,
    optimise_time,
    relaxed,
)
from robocell_cli.solve.options import (
    EnergyChoice,
    OptimiseOptions,
    TimeBaseline,
    check_cycle,
    check_relax,
)
from robocell_cli.solve.result import Result, StopReason

if TYPE_CHECKING:
    pass

TIME_BASELINES: tuple[TimeBaseline, ...] = ("fastest-earliest", "solver-first")

ProtocolMethod = Literal["loop", "anytime"]
"""How the protocol solves: the exact loop, or anytime solves (the energy runs)."""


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

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the fields and :attr:`difference_pct`."""
        return {**asdict(self), "difference_pct": self.difference_pct}


@dataclass
class BoundedRun(Run):
    """An energy run of the anytime protocol: the best schedule of one anytime solve.

    It is proven optimal only when ``status`` is ``proven optimal``; else ``status`` says
    why the solve stopped (``time limit``, ...).  ``bound`` is the proven lower bound of
    the MILP energy, J, and ``gap_pct`` (energy - bound) / energy in %; ``iterations`` is
    1 (one solve, its best schedule simulated once) and ``solve_seconds`` the whole solve.
    """

    bound: float | None = None
    gap_pct: float | None = None

    @property
    def solved(self) -> str:
        """How far the run is proven: ``anytime, proven optimal``, ``anytime, gap 0.26 %``
        (not proven optimal), ``anytime, no bound`` or ``anytime, no schedule``."""
        if self.milp_energy is None:
            return "anytime, no schedule"
        if self.status == StopReason.PROVEN_OPTIMAL:
            return "anytime, proven optimal"
        if self.gap_pct is None:
            return "anytime, no bound"
        return f"anytime, gap {self.gap_pct:.3g} %"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the fields, :attr:`difference_pct` and :attr:`solved`."""
        return {**super().to_dict(), "solved": self.solved}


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
    method: ProtocolMethod = "loop"
    """``loop`` (the exact protocol) or ``anytime`` (its energy runs are :class:`BoundedRun`)."""
    cycle_basis: str | None = None
    """The anytime protocol: where T's cycle time came from (``time optimum 12 s``, a
    cycle time given, or the best found within the limit, not proven the time optimum)."""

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
        """JSON-ready (the anytime protocol's adds ``method`` and ``cycle_time_basis``)."""
        doc = {
            "cell": self.cell,
            "relax_pct": self.relax_pct,
            "runs": {k: v.to_dict() for k, v in self.runs.items()},
            "tables": tables(self),
            "notes": self.notes,
            "T_baseline": self.baseline,
        }
        if self.method == "anytime":
            doc["method"] = self.method
            doc["cycle_time_basis"] = self.cycle_basis
        return doc

    def plot_points(self) -> list[tuple[str, float, float]]:
        """The runs with a simulated energy as ``(label, cycle time s, energy J)``, for
        :func:`robocell_cli.output.plots.runs`; an anytime run's label says how far it is
        proven, on a second line (``E1\\n(anytime, gap 0.26 %)``)."""
        return [
            (label + (f"\n({run.solved})" if isinstance(run, BoundedRun) else ""), t, e)
            for label, run in self.runs.items()
            if (t := run.cycle_time) is not None and (e := run.simulated_energy) is not None
        ]


@dataclass(frozen=True, kw_only=True)
class ExperimentOptions:
    """How to run the protocol (keyword-only; validated on construction).

    Attributes
    ----------
    relax
        The relaxed cycle time, % longer than T's.
    estimator
        Also run E2, with the estimator's profiles (the exact protocol only).
    baseline
        Which time-optimal schedule is T (:data:`TimeBaseline`; the exact protocol's
        choice: the anytime protocol takes ``fastest-earliest``).
    cycle
        The anytime protocol only: T's cycle time, s (e.g. the cell's own ``cycle_time``
        when the time optimum of a large cell is out of reach); T is then the fastest
        schedule at it, not a time optimum.
    optimise
        The options of every optimisation (solver, limits); ``method="anytime"`` runs the
        anytime protocol, whose ``time_limit`` is each run's own.

    Raises
    ------
    OptionsError
        On a bad value or an option the chosen protocol would not use (refused, not
        ignored).
    """

    relax: float = 15.0
    estimator: bool = False
    baseline: TimeBaseline = "fastest-earliest"
    cycle: float | None = None
    optimise: OptimiseOptions = field(default_factory=OptimiseOptions)

    def __post_init__(self) -> None:
        check_relax(self.relax)
        if self.baseline not in TIME_BASELINES:
            raise OptionsError(
                f"{{baseline}} must be one of {', '.join(TIME_BASELINES)}, "
                f"got {OptionsError.literal(repr(self.baseline))}",
                "baseline",
            )
        if self.cycle is not None:
            check_cycle(self.cycle)
        if self.optimise.method == "loop":
            if self.cycle is not None:
                raise OptionsError(
                    "{cycle} applies to the anytime protocol only: the exact protocol's T "
                    "is the loop's time optimum",
                    "cycle",
                )
            return
        if self.estimator:
            raise OptionsError(
                "the anytime protocol uses the measured energy data: E2 ({energy} "
                "measured+estimator) does not apply to it",
                "energy",
            )
        if self.baseline != "fastest-earliest":
            raise OptionsError(
                "{baseline} solver-first does not apply to the anytime protocol: its T is "
                "the fastest-earliest schedule (at the time optimum if proven, or at the "
                "cycle time given)",
                "baseline",
            )

    @property
    def anytime(self) -> bool:
        """Whether the energy runs are anytime solves."""
        return self.optimise.method == "anytime"


def bound_and_gap(result: Result) -> tuple[float | None, float | None]:
    """An anytime result's proven lower bound (J) and gap (%), or ``None`` for each unknown."""
    bound = result.solve.bound if math.isfinite(result.solve.bound) else None
    milp = result.energy.milp
    return bound, None if bound is None or not milp else 100.0 * (milp - bound) / milp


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
    *,
    cycle: float | None = None,
    progress: Callable[[str], None] | None = None,
) -> ExperimentResult:
    """Run the chapter-5 protocol on ``cell`` (see the module docstring).

    Every optimisation is :func:`robocell_cli.optimise` with ``options`` (solver, limits,
    cuts; default :class:`OptimiseOptions` ``()``) and ``simulator``; E1 uses the measured
    profiles, E2 (with ``estimator``) the estimated ones.  ``baseline`` picks the
    time-optimal schedule reported as T (:data:`TimeBaseline`); it changes T's energy
    (and the decreases against it), never the cycle time the energy runs use.  With
    ``options.method == "anytime"`` the anytime protocol runs (:func:`run_protocol`), at
    ``cycle`` s if given; ``progress`` is called with a line after each of its runs.

    Raises
    ------
    OptionsError
        On a bad value or combination (:class:`ExperimentOptions`); an unknown
        ``baseline`` is a ``ValueError`` (of which ``OptionsError`` is one).
    """
    if baseline not in TIME_BASELINES:
        raise ValueError(f"baseline must be one of {', '.join(TIME_BASELINES)}, got {baseline!r}")
    protocol = ExperimentOptions(
        relax=relax,
        estimator=estimator,
        baseline=baseline,
        cycle=cycle,
        optimise=options or OptimiseOptions(),
    )
    return run_protocol(cell, simulator, protocol, progress)


def run_protocol(
    cell: Cell,
    simulator: Simulator,
    protocol: ExperimentOptions,
    progress: Callable[[str], None] | None = None,
) -> ExperimentResult:
    """The chapter-5 protocol on ``cell`` as ``protocol`` says: the exact one, or the
    anytime one (``protocol.anytime``; ``progress`` gets a line after each of its runs).

    Raises
    ------
    EnergyDataError, SimulatorError, BackendError
        As :func:`robocell_cli.optimise`.
    """
    if protocol.anytime:
        return _anytime_protocol(cell, simulator, protocol, progress or (lambda _line: None))
    relax, estimator, baseline = protocol.relax, protocol.estimator, protocol.baseline
    options = protocol.optimise
    result = ExperimentResult(cell.name, relax)
    cell = complete_measurements(cell, simulator)
    graph = build_graph(cell)
    _full_speed_run(result, cell, graph, simulator, options)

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


def _full_speed_run(
    result: ExperimentResult,
    cell: Cell,
    graph: CellGraph,
    simulator: Simulator,
    options: OptimiseOptions,
) -> None:
    """The baseline, every movement at full speed with collisions ignored, into ``result``
    (its run ``full_speed``, or a note why there is none)."""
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
        why = (
            "every movement at its fastest cannot satisfy the cell's constraints"
            if full.status == SolveStatus.INFEASIBLE
            else "none found within the limits; not proven that none exists"
        )
        result.notes.append(f"full-speed baseline: {full.status.value} ({why})")


def _anytime_protocol(
    cell: Cell,
    simulator: Simulator,
    protocol: ExperimentOptions,
    say: Callable[[str], None],
) -> ExperimentResult:
    """The protocol with anytime energy runs (see the module docstring): full speed, T
    (:func:`_anytime_t`), then E1 at T's cycle time and at it relaxed, each one anytime
    solve within ``protocol.optimise.time_limit`` (with its ``threads``: 2 runs the bound
    beside the search).  The exact MILPs of the full-speed baseline and T run on one
    solver thread, as the loop's do by default (deterministic where no limit binds)."""
    options = protocol.optimise
    result = ExperimentResult(cell.name, protocol.relax, method="anytime")
    cell = complete_measurements(cell, simulator)
    graph = build_graph(cell)
    _full_speed_run(result, cell, graph, simulator, replace(options, threads=1))
    full = result.runs.get("full_speed")
    if full is not None and full.status != SolveStatus.OPTIMAL:
        result.notes.append(
            f"full speed: the shortest cycle at full speed not proven within the limit "
            f"({full.status}; the best found, {full.cycle_time:.6g} s, is reported)"
        )
    say(
        "full speed: "
        + ("none" if full is None else f"cycle {full.cycle_time:.6g} s, {full.status}")
    )
    omega = _anytime_t(result, cell, graph, simulator, protocol)
    if omega is None:
        return result
    say(f"T: cycle {omega:.6g} s, {result.runs['T'].status}; basis: {result.cycle_basis}")
    result.notes.append(
        "E2 (estimated profiles): not run, the anytime solve uses the measured energy data"
    )
    energy = replace(options, objective="energy", relax=None, energy="measured")
    for label, cycle in (("E1", omega), ("E1_relaxed", relaxed(omega, protocol.relax))):
        solved = api.optimise(cell, replace(energy, cycle=cycle), simulator=simulator)
        run = _record(label, solved)
        bound, gap = bound_and_gap(solved)
        bounded = BoundedRun(
            **{**asdict(run), "iterations": 1, "solve_seconds": solved.solve.solve_seconds},
            bound=bound if run.milp_energy is not None else None,
            gap_pct=gap if run.milp_energy is not None else None,
        )
        result.runs[label] = bounded
        energy_text = "" if bounded.milp_energy is None else f", {bounded.milp_energy:,.1f} J"
        say(f"{label}: cycle {cycle:.6g} s, {bounded.status}{energy_text} ({bounded.solved})")
    return result


def _anytime_t(
    result: ExperimentResult,
    cell: Cell,
    graph: CellGraph,
    simulator: Simulator,
    protocol: ExperimentOptions,
) -> float | None:
    """T of the anytime protocol into ``result`` (run, baseline, cycle basis); its cycle
    time, or ``None`` (with a note) when there is none to optimise the energy at.

    At a given cycle time T is the fastest schedule there (every declared zone kept);
    else the loop's time optimisation with every declared zone up front, within the time
    limit, fastest-earliest only when proven optimal.
    """
    options = replace(protocol.optimise, threads=1)
    cycle = protocol.cycle
    requested = protocol.baseline
    if cycle is not None:
        own = cell.cycle_time is not None and abs(cell.cycle_time - cycle) <= 1e-9 * cycle
        result.cycle_basis = f"given, {cycle:.6g} s" + (" (the cell's cycle time)" if own else "")
        fastest = fastest_at_cycle(
            graph, cycle, graph.collision_zones, options.solver, options.solve_options
        )
        if fastest.schedule is None:
            result.notes.append(f"no schedule at the cycle time given: {fastest.status.value}")
            return None
        sim = simulator.run(cell, interpolate_speeds(cell, fastest.schedule))
        result.runs["T"] = Run(
            "fastest schedule at the cycle time given",
            cycle,
            fastest.status.value,
            fastest.energy.milp,
            sim.energy,
            len(sim.collisions),
            1,
            fastest.solve.solve_seconds,
        )
        if fastest.status == SolveStatus.OPTIMAL:
            result.baseline = {
                "requested": requested,
                "used": "fastest-earliest",
                "why": f"the fastest movements and earliest starts at the cycle time given "
                f"({cycle:.6g} s), every declared zone kept; not a time optimum",
            }
        else:
            result.baseline = {
                "requested": requested,
                "used": "solver-first",
                "why": f"the solver's best schedule at the cycle time given ({cycle:.6g} s), "
                "not proven the fastest within the limit; not a time optimum",
            }
        return cycle
    timed = api.optimise(
        cell,
        replace(
            options, method="loop", seed=0, objective="time", cycle=None, relax=None, cuts="all"
        ),
        simulator=simulator,
    )
    result.runs["T"] = _record("time optimum", timed)
    omega = timed.cycle_time
    if timed.stop_reason != StopReason.COLLISION_FREE or omega is None:
        advice = (
            ""
            if cell.cycle_time is None
            else f"; give a cycle time (the cell's own is {cell.cycle_time:.6g} s)"
        )
        result.notes.append(f"time optimisation ended: {timed.stop_reason}{advice}")
        return None
    if timed.status == SolveStatus.OPTIMAL:
        result.cycle_basis = f"time optimum {omega:.6g} s"
        result.baseline = {
            "requested": requested,
            "used": "fastest-earliest",
            "why": "the loop's collision-free time optimum (every declared zone up front), "
            "re-solved at its cycle time for the fastest movements and earliest starts",
        }
        return omega
    bound = timed.solve.bound
    lower = f" (lower bound {1.0 / bound:.6g} s)" if math.isfinite(bound) and bound > 0 else ""
    result.cycle_basis = (
        f"best cycle time found within the limit, {omega:.6g} s, not proven the time optimum{lower}"
    )
    result.baseline = {
        "requested": requested,
        "used": "solver-first",
        "why": "the time MILP's best schedule within the limit (not proven optimal, so "
        "without the fastest-earliest re-solve); collision-free in simulation",
    }
    return omega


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

ANYTIME_COLUMNS: dict[str, tuple[str, ...]] = {
    "5.1": ("T+E1_bound_kJ", "T+E1_gap_pct", "T+E1_solved", "cycle_basis"),
    "5.2": ("bound_kJ", "gap_pct", "solved"),
    "5.3": ("bound_kJ", "gap_pct", "solved"),
    "5.4": ("bound_J", "gap_pct", "solved"),
}
"""The columns the anytime protocol adds to each table, after :data:`TABLE_COLUMNS`'s: the
energy run's proven lower bound, its gap (%) and how far it is proven
(:attr:`BoundedRun.solved`); Table 5.1 also T's cycle time basis."""


def table_columns(method: ProtocolMethod = "loop") -> dict[str, tuple[str, ...]]:
    """The columns of each table of a protocol run by ``method``."""
    if method == "loop":
        return TABLE_COLUMNS
    return {key: (*columns, *ANYTIME_COLUMNS[key]) for key, columns in TABLE_COLUMNS.items()}


def _row(table: str, *values: Any) -> dict[str, Any]:
    return dict(zip(TABLE_COLUMNS[table], values, strict=True))


def _bounds(table: str, run: Run | None, scale: float) -> dict[str, Any]:
    """The anytime columns of ``table`` for energy run ``run`` (bound divided by ``scale``):
    the first three of :data:`ANYTIME_COLUMNS`' (``None`` without a bounded run)."""
    bounded = run if isinstance(run, BoundedRun) else None
    bound = None if bounded is None or bounded.bound is None else bounded.bound / scale
    values = (bound, None, None) if bounded is None else (bound, bounded.gap_pct, bounded.solved)
    return dict(zip(ANYTIME_COLUMNS[table][:3], values, strict=True))


def tables(result: ExperimentResult) -> dict[str, list[dict[str, Any]]]:
    """Rows shaped like the thesis's Tables 5.1-5.4 (energies in kJ, shares in %), keyed by
    :func:`table_columns` of ``result.method`` (the anytime protocol's rows also carry each
    energy run's bound, gap and how far it is proven)."""

    def kj(energy: float | None) -> float | None:
        return None if energy is None else energy / 1000.0

    anytime = result.method == "anytime"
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
    if anytime:
        table_1[0].update(_bounds("5.1", result.runs.get("E1"), 1000.0))
        table_1[0]["cycle_basis"] = result.cycle_basis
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
            if anytime:
                quality[table][-1].update(_bounds(table, run, 1000.0))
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
        if anytime:
            table_4[-1].update(_bounds("5.4", run, 1.0))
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

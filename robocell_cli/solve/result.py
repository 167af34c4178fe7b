"""The result of an optimisation: what was solved, with which energy data, and how it ended.

One type for a single MILP solve (:func:`~robocell_cli.solve.optimise.optimise_time`,
:func:`~robocell_cli.solve.optimise.optimise_energy`) and for the simulate-optimise-resolve
loop (:func:`~robocell_cli.solve.loop.run_loop`, :func:`robocell_cli.optimise`); the
loop's results also carry the stop reason, the iterations and the final simulation.
:meth:`Result.to_dict` is the JSON document ``robocell optimise --json`` writes.
Units: s, J, W, %.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from enum import StrEnum
from typing import Any, Literal

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.energy.sources import EnergyModel
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.schedule import Schedule
from robocell_cli.solve.checker import CheckReport
from robocell_cli.solve.simulator import Collision, SimulationResult

Objective = Literal["time", "energy"]


class StopReason(StrEnum):
    """Why an optimisation ended, the loop's or the anytime solve's (compares equal to its
    text)."""

    COLLISION_FREE = "collision-free"
    """The last schedule simulated without collisions: success."""
    NO_SCHEDULE = "no schedule"
    """The MILP has no solution (infeasible, or none found within the limits)."""
    ITERATION_LIMIT = "iteration limit"
    """Collisions were still found after the maximum number of iterations."""
    UNRESOLVABLE_COLLISION = "unresolvable collision"
    """A collision remains that no new collision resolution (cut) can avoid."""
    INTERRUPTED = "interrupted"
    """Stopped by Ctrl-C or SIGTERM during a solve: the best schedule so far, checked
    against every declared zone, not proven optimal and not simulated
    (:func:`robocell_cli.optimise`, ``robocell optimise --keep-interrupted``)."""
    PROVEN_OPTIMAL = "proven optimal"
    """Anytime solve: the best schedule is within the relative gap of the proven bound."""
    TIME_LIMIT = "time limit"
    """The run's time limit ended it: the anytime solve's search (the best schedule, a
    bound, a gap), or the loop with collisions still found (as at the iteration limit)."""
    ROUND_LIMIT = "round limit"
    """Anytime solve: the search solved as many neighbourhoods as it was allowed."""
    PATH_FAULT = "path fault"
    """A robot touches an obstacle or itself on a path: no cut can avoid it, the path must
    change (:class:`~robocell_cli.solve.simulator.PathFault`)."""


def relative_gap(energy: float | None, bound: float | None) -> float | None:
    """(energy - bound) / energy, at least 0, or ``None`` while either is unknown (NaN)."""
    if energy is None or bound is None or math.isnan(energy) or math.isnan(bound):
        return None
    return max(energy - bound, 0.0) / max(abs(energy), 1e-9)


@dataclass(frozen=True)
class Progress:
    """The state of an anytime run when the incumbent or the bound changed.

    ``seconds`` from the start; ``energy`` and ``bound`` are MILP objectives (J: movements
    by their tangent cuts plus waits), so the gap compares like with like; ``source`` says
    which step found it.
    """

    seconds: float
    energy: float | None
    bound: float | None
    source: str

    @property
    def gap(self) -> float | None:
        """(energy - bound) / energy, or ``None`` while either is unknown."""
        return relative_gap(self.energy, self.bound)


@dataclass(frozen=True)
class SearchRecord:
    """How an anytime run's search went (:attr:`Result.search`).

    Attributes
    ----------
    rounds
        Neighbourhoods solved.
    improvements
        How many of them improved the incumbent.
    first_feasible_seconds
        Time from the start to the first collision-free schedule, s (``None``: none).
    history
        Every change of incumbent or bound, in order.
    """

    rounds: int
    improvements: int
    first_feasible_seconds: float | None
    history: tuple[Progress, ...] = ()


@dataclass(frozen=True)
class Iteration:
    """One pass of the loop: a MILP solved and its schedule simulated (s, J)."""

    objective: str
    cycle_time: float | None
    status: str
    milp_objective: float | None
    simulated_energy: float | None
    solve_seconds: float
    collisions_found: int
    cuts_added: int
    samples_added: int = 0
    """Energy samples the refinement added after this solve (solve.loop.refine_energy)."""
    cuts_replaced: int = 0
    """Earlier cuts the new ones replace: fractional cuts merged into a wider one or into
    their pair's whole-phase cut (solve.cuts.learn_cut); the cuts in force after this
    iteration are those before plus ``cuts_added`` less ``cuts_replaced``."""
    prediction_gap: float | None = None
    """(simulated - MILP) / MILP energy of this solve's schedule (energy refinement)."""

    def to_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return asdict(self)


@dataclass(frozen=True)
class EnergyFigures:
    """The energy per cycle of a result's schedule, three ways (J).

    Attributes
    ----------
    milp
        The energy MILP's objective (tangent lower bounds); ``None`` for the time objective.
    evaluated
        The profiles of :attr:`Result.energy_model` evaluated at the chosen durations plus
        the waits.
    simulated
        What the simulator reported for the schedule (loop results only).
    """

    milp: float | None = None
    evaluated: float | None = None
    simulated: float | None = None


@dataclass(frozen=True)
class Result:
    """The result of an optimisation (immutable).

    Attributes
    ----------
    objective
        ``time`` or ``energy``.
    solve
        The final MILP's solver result (status, objective, bound, gap, time, message).
    schedule
        The schedule found, or ``None``.
    cycle_time
        omega of the schedule, or the one asked for, s.
    energy
        MILP, evaluated and simulated energy (:class:`EnergyFigures`).
    energy_model
        The energy data optimised with (profiles, cuts, waiting powers per graph vertex of
        :attr:`graph`); the checker, the reports and the plots read it from here.  ``None``
        when the cell has no energy data (time objective).
    check
        The independent checker's report on the schedule (with the same energy model).
    shortest_cycle
        For an infeasible cycle time: the shortest cycle time at which a schedule was
        found, s.
    shortest_cycle_proven
        Whether :attr:`shortest_cycle` is proven the shortest (the time MILP solved to
        optimality) or only the best found within the limits.
    shortest_cycle_bound
        With :attr:`shortest_cycle`: a proven lower bound on the cycle time of every
        schedule, s (the time MILP's bound, at least each robot's shortest own cycle);
        :attr:`shortest_cycle` itself when that is proven.
    resolutions
        Collision resolutions (cuts) known at the end.
    notes
        Remarks on how the result was obtained.
    cycle_basis
        Where the cycle time came from: ``given``, ``time optimum`` or ``time optimum
        T s lengthened by P %`` (``None`` for a single solve).
    conflicts
        For a cell no cycle time can satisfy: a small set of conflicting links, stay limits
        and collision resolutions (``solve/conflicts.py``), each described.
    cycle_rederived
        Every re-derivation of a derived cycle time, in order (why the time optimum was
        found again, or lengthened by the solvers' tolerance).
    stop_reason
        Why the loop or the anytime solve ended; ``None`` for a single solve.
    iterations
        The loop's iterations (MILPs solved), in order.
    simulation
        The simulation of the final schedule (loop results).
    graph
        The graph optimised (of the cell completed by the initial simulations).
    search
        The anytime solve's search: rounds, improvements, time to the first schedule,
        history of incumbent and bound (``None`` for the loop and single solves).
    cycle_lower_bound
        An anytime solve without a schedule: ``(robot, s)``, the robot whose shortest own
        cycle (its shortest movements and minimal waits) is the longest, a proven lower
        bound on every cycle time of the cell
        (:func:`~robocell_cli.milp.build.robot_cycle_lower_bounds`).
    """

    objective: Objective
    solve: SolveResult
    schedule: Schedule | None
    cycle_time: float | None
    energy: EnergyFigures = EnergyFigures()
    energy_model: EnergyModel | None = None
    check: CheckReport | None = None
    shortest_cycle: float | None = None
    shortest_cycle_proven: bool = False
    shortest_cycle_bound: float | None = None
    resolutions: tuple[Resolution, ...] = ()
    notes: tuple[str, ...] = ()
    cycle_basis: str | None = None
    cycle_rederived: tuple[str, ...] = ()
    conflicts: tuple[str, ...] = ()
    stop_reason: StopReason | None = None
    iterations: tuple[Iteration, ...] = ()
    simulation: SimulationResult | None = None
    graph: CellGraph | None = None
    search: SearchRecord | None = None
    cycle_lower_bound: tuple[str, float] | None = None

    @property
    def status(self) -> SolveStatus:
        """The final MILP's solver-independent status."""
        return self.solve.status

    @property
    def collisions(self) -> tuple[Collision, ...]:
        """Collisions left in the final simulation."""
        return self.simulation.collisions if self.simulation else ()

    @property
    def ok(self) -> bool:
        """Whether the result is a success: a checked schedule, collision-free if simulated."""
        return not self.failure_reasons()

    def failure_reasons(self) -> list[str]:
        """Why the result is not a success, one line per reason (empty if it is one)."""
        if self.check is not None and not self.check.ok:
            return [f"checker: {v}" for v in self.check.violations]
        status = self.status
        if status == SolveStatus.INFEASIBLE:
            msg = "no schedule exists"
            if self.cycle_time is not None and self.objective == "energy":
                msg += f" at cycle time {self.cycle_time:.6g} s"
            if self.shortest_cycle is not None and self.shortest_cycle_proven:
                msg += f"; the shortest feasible cycle time is {self.shortest_cycle:.6g} s"
            elif self.shortest_cycle is not None:
                msg += (
                    f"; a schedule exists at {self.shortest_cycle:.6g} s, the shortest cycle "
                    "time found within the limits (not proven the shortest"
                    + (
                        ""
                        if self.shortest_cycle_bound is None
                        else f"; no schedule has a cycle under {self.shortest_cycle_bound:.6g} s"
                    )
                    + ")"
                )
            if self.conflicts:
                msg += "; these constraints conflict: " + "; ".join(self.conflicts)
            return [msg]
        if status == SolveStatus.NO_SOLUTION:
            msg = "no schedule found within the limits (nothing proven)"
            if self.cycle_lower_bound is not None:
                robot, seconds = self.cycle_lower_bound
                msg += (
                    f"; every cycle is at least {seconds:.6g} s ({robot!r}: its shortest "
                    "movements and minimal waits alone)"
                )
            return [msg]
        if not status.has_solution:
            return [f"the solver failed: {self.solve.message}"]
        faults = self.simulation.faults if self.simulation else ()
        if faults:
            shown = "; ".join(f"{f.label()} on [{f.start:.6g}, {f.end:.6g}] s" for f in faults[:3])
            more = f" and {len(faults) - 3} more" if len(faults) > 3 else ""
            return [
                f"{len(faults)} path fault(s), which no schedule can avoid: {shown}{more}; "
                "change those paths (positions, via-points) or the obstacles"
            ]
        if self.collisions:
            return [
                f"{self.stop_reason}: {len(self.collisions)} collision(s) remain after "
                f"{len(self.iterations)} iteration(s)"
            ]
        return []

    def to_dict(self) -> dict[str, Any]:
        """The JSON document of the result (units: s, J, W, %; JSON-ready values)."""
        schedule = self.schedule
        solve = self.solve
        doc: dict[str, Any] = {
            "cell": schedule.cell if schedule else None,
            "objective": self.objective,
            "status": self.status.value,
            "cycle_time": _number(self.cycle_time),
            "energy": {
                "milp": _number(self.energy.milp),
                "evaluated": _number(self.energy.evaluated),
            },
            "gap": _number(solve.gap),
            "bound": _number(solve.bound),
            "solver": solve.solver,
            "solve_seconds": solve.solve_seconds,
            "solver_message": solve.message,
            "units": {"time": "s", "energy": "J", "power": "W", "speed": "%"},
        }
        if schedule is not None:
            sdict = schedule.to_dict()
            doc["robots"] = sdict["robots"]
            doc["resolutions"] = sdict["resolutions"]
        else:
            doc["robots"] = []
            doc["resolutions"] = []
        doc["collisions"] = []
        if self.check is not None:
            doc["check"] = {
                "ok": self.check.ok,
                "energy": _number(self.check.energy),
                "violations": [str(v) for v in self.check.violations],
            }
        if self.shortest_cycle is not None:
            doc["shortest_feasible_cycle_time"] = self.shortest_cycle
            doc["shortest_cycle_proven"] = self.shortest_cycle_proven
            doc["shortest_cycle_lower_bound"] = _number(self.shortest_cycle_bound)
        if self.notes:
            doc["notes"] = list(self.notes)
        if self.conflicts:
            doc["conflicting_constraints"] = list(self.conflicts)
        if self.cycle_lower_bound is not None:
            robot, seconds = self.cycle_lower_bound
            doc["cycle_lower_bound"] = {"robot": robot, "cycle_time": seconds}
        if self.cycle_basis is not None:
            doc["cycle_time_basis"] = {
                "basis": self.cycle_basis,
                "rederived": list(self.cycle_rederived),
            }
        if self.stop_reason is None:
            return doc
        graph = self.graph
        if doc["cell"] is None and graph is not None:
            doc["cell"] = graph.cell.name
        doc["resolved"] = [graph.describe(r) for r in self.resolutions] if graph else []
        doc["iterations"] = [it.to_dict() for it in self.iterations]
        doc["stopped"] = self.stop_reason.value
        doc["collisions"] = [asdict(c) for c in self.collisions]
        sim = self.simulation
        if sim is not None and sim.faults:
            doc["faults"] = [asdict(f) for f in sim.faults]
        doc["energy"]["simulated"] = _number(sim.energy) if sim else None
        doc["simulated_cycle_time"] = _number(sim.cycle_time) if sim else None
        return doc


def _number(x: float | None) -> float | None:
    """``x``, or ``None`` for a missing, NaN or infinite value (JSON has neither)."""
    if x is None or (isinstance(x, float) and (math.isnan(x) or math.isinf(x))):
        return None
    return x

"""What every step of an anytime run shares: its options, state, solves and the checker's
acceptance of a solution.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from concurrent.futures import Future

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.energy.sources import (
    EnergyModel,
    VertexEnergy,
)
from robocell_cli.milp.backends import (
    Interrupt,
    SolveHooks,
    SolveOptions,
    get_backend,
)
from robocell_cli.milp.extract import read_schedule
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult
from robocell_cli.schedule import Schedule
from robocell_cli.solve.anytime.master import _Master
from robocell_cli.solve.anytime.options import END_MARGIN_SECONDS, END_MARGIN_SHARE, AnytimeOptions
from robocell_cli.solve.anytime.state import _State
from robocell_cli.solve.checker import check_schedule

_log = logging.getLogger("robocell_cli.solve.anytime")


class _RunBase:
    """One anytime run's shared state and helpers (the steps are in construction.py and
    search.py; :class:`~robocell_cli.solve.anytime.run._Run` joins them)."""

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

    def _unselected(self, res: Resolution, values: Mapping[str, float]) -> bool:
        """Whether a side of a conditional zone is an alternative that ``values`` (a time
        schedule's integers by the master's names) leave out."""
        master = self.master
        assert master is not None
        choices = master.built.variables.choices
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

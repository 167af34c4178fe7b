"""An interrupted solve's best solution so far (``optimise --keep-interrupted``): carried as a
checked result, refused when it crosses a declared zone, never taken from a variant cell.

The end-to-end behaviour with real signals is in tests/signals/test_keep_interrupted.py.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from robocell_cli.api import interrupted_result
from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.milp import backends
from robocell_cli.milp.backends import (
    MathOptBackend,
    SolveInterrupted,
    SolveOptions,
    register_backend,
)
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.solve import conflicts
from robocell_cli.solve.conflicts import conflicting_constraints
from robocell_cli.solve.optimise import InterruptedWithBest, optimise_energy, optimise_time
from robocell_cli.solve.result import StopReason
from tests.conftest import example


class InterruptedAtTheEnd(MathOptBackend):
    """SCIP that solves, then reports the solve as interrupted with its solution."""

    def solve(self, model: LinearModel, options: SolveOptions, hooks: object = None) -> SolveResult:
        result = super().solve(model, options)
        raise SolveInterrupted(replace(result, status=SolveStatus.FEASIBLE))


@pytest.fixture(autouse=True)
def _interrupted_backend(monkeypatch: pytest.MonkeyPatch) -> None:
    """The backend registered for this module's tests only."""
    factories = dict(backends._BACKENDS)
    monkeypatch.setattr(backends, "_BACKENDS", factories)
    register_backend("interrupted-at-the-end", lambda: InterruptedAtTheEnd("x", "GSCIP"))


def test_the_interrupted_solution_is_carried_as_a_checked_result() -> None:
    """Figure 2.1 at 14 s with its zone as a cut: the interrupted solve's solution is read
    back, checked against every declared zone, and kept as an ``interrupted`` result that
    states no MILP energy."""
    graph = build_graph(load_cell(example("figure-2-1")))
    with pytest.raises(InterruptedWithBest) as info:
        optimise_energy(graph, 14.0, graph.collision_zones, "interrupted-at-the-end")
    best = info.value.best
    assert best is not None and best.schedule is not None
    assert best.check is not None and best.check.ok
    result = interrupted_result(best, info.value.graph)
    assert result is not None
    assert result.stop_reason == StopReason.INTERRUPTED
    assert result.status == SolveStatus.FEASIBLE
    assert result.cycle_time == pytest.approx(14.0)
    assert result.energy.milp is None and result.energy.evaluated == best.energy.evaluated
    assert result.to_dict()["stopped"] == "interrupted"


def test_a_solution_that_crosses_a_declared_zone_is_not_kept() -> None:
    """Without its zone as a cut, Figure 2.1's time optimum (10 s) runs B2 and C2 at once
    (docs/experiments.md, the thesis's first iteration): checked against every declared
    zone it is refused."""
    graph = build_graph(load_cell(example("figure-2-1")))
    with pytest.raises(InterruptedWithBest) as info:
        optimise_time(graph, (), "interrupted-at-the-end", fastest_movements=False)
    best = info.value.best
    assert best is not None and best.cycle_time == pytest.approx(10.0)
    assert best.check is not None and best.check.ok  # with the cuts that solve had: none
    assert interrupted_result(best, info.value.graph) is None
    assert interrupted_result(None, info.value.graph) is None


def test_the_conflict_search_keeps_no_schedule_of_a_variant_cell(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The deletion filter solves variants of the cell (constraints dropped): a solution
    of one is no schedule of the cell, so an interrupt there carries none."""
    cell = load_cell(example("figure-2-1"))
    graph = build_graph(cell)
    real = optimise_time(graph, graph.collision_zones)

    def interrupted(*args: object, **kwargs: object) -> object:
        raise InterruptedWithBest(real.solve, real, graph)

    monkeypatch.setattr(conflicts, "optimise_time", interrupted)
    with pytest.raises(SolveInterrupted) as info:
        conflicting_constraints(cell)
    assert not isinstance(info.value, InterruptedWithBest)

"""An infeasible cycle time says the shortest cycle found, and whether it is proven
(issue 24: "the shortest is the best found within a limit, stated as a fact")."""

from __future__ import annotations

from dataclasses import replace

import pytest

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.milp.backends import SolveOptions
from robocell_cli.milp.build import cycle_time_lower_bound
from robocell_cli.milp.result import SolveStatus
from robocell_cli.solve import optimise as optimise_module
from robocell_cli.solve.optimise import optimise_energy
from tests.conftest import example


def test_a_proven_shortest_cycle_is_stated_as_a_fact() -> None:
    """figure-2-1 at 11 s: infeasible; its time optimum, 12 s (docs/experiments.md, Table
    5.1), is proven by the time MILP."""
    graph = build_graph(load_cell(example("figure-2-1")))
    result = optimise_energy(graph, 11.0, graph.collision_zones)
    assert result.status == SolveStatus.INFEASIBLE
    assert result.shortest_cycle == pytest.approx(12.0, rel=1e-6)
    assert result.shortest_cycle_proven
    (reason,) = result.failure_reasons()
    assert "the shortest feasible cycle time is 12 s" in reason
    doc = result.to_dict()
    assert doc["shortest_cycle_proven"] is True


def test_a_shortest_cycle_found_within_a_limit_is_not_stated_as_a_fact(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """When the time MILP stops at a limit with a schedule (status feasible, not optimal),
    the message gives that cycle time as found, not proven; the document says so."""
    graph = build_graph(load_cell(example("figure-2-1")))
    real = optimise_module.optimise_time

    def stopped_at_a_limit(*args: object, **kwargs: object) -> object:
        result = real(*args, **kwargs)  # type: ignore[arg-type]
        return replace(result, solve=replace(result.solve, status=SolveStatus.FEASIBLE))

    monkeypatch.setattr(optimise_module, "optimise_time", stopped_at_a_limit)
    result = optimise_energy(graph, 11.0, graph.collision_zones, options=SolveOptions())
    assert result.shortest_cycle == pytest.approx(12.0, rel=1e-6)
    assert not result.shortest_cycle_proven
    (reason,) = result.failure_reasons()
    assert "shortest feasible" not in reason
    assert "a schedule exists at 12 s" in reason and "not proven the shortest" in reason
    assert result.to_dict()["shortest_cycle_proven"] is False


def test_an_unproven_shortest_cycle_comes_with_the_proven_bound(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Stopped at a limit with a schedule at 12 s and a bound on tau of 1/11.5 s^-1: no cycle
    is shorter than 11.5 s, the larger of that and each robot's shortest own cycle (which
    is below it here, checked by that second method), stated as the bound."""
    graph = build_graph(load_cell(example("figure-2-1")))
    real = optimise_module.optimise_time

    def stopped_at_a_limit(*args: object, **kwargs: object) -> object:
        result = real(*args, **kwargs)  # type: ignore[arg-type]
        solve = replace(result.solve, status=SolveStatus.FEASIBLE, bound=1.0 / 11.5)
        return replace(result, solve=solve)

    assert cycle_time_lower_bound(graph) < 11.5
    monkeypatch.setattr(optimise_module, "optimise_time", stopped_at_a_limit)
    result = optimise_energy(graph, 11.0, graph.collision_zones, options=SolveOptions())
    assert result.shortest_cycle_bound == pytest.approx(11.5, rel=1e-12)
    (reason,) = result.failure_reasons()
    assert reason.endswith("(not proven the shortest; no schedule has a cycle under 11.5 s)")
    assert result.to_dict()["shortest_cycle_lower_bound"] == pytest.approx(11.5, rel=1e-12)


def test_a_proven_shortest_cycle_is_its_own_bound() -> None:
    graph = build_graph(load_cell(example("figure-2-1")))
    result = optimise_energy(graph, 11.0, graph.collision_zones)
    assert result.shortest_cycle_bound == result.shortest_cycle

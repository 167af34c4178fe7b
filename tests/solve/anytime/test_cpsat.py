"""The CP-SAT first schedule at a given cycle time (solve/anytime/cpsat.py).

Second methods: the independent checker against every declared zone of the cell (with its
own time tolerance, on times the model stretched from ticks); the per-robot lower bound on
the cycle time (milp.build.robot_cycle_lower_bounds) for what must be infeasible; the
master LP of the anytime run for the choices and zone sides.
"""

from __future__ import annotations

import time

import pytest

from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.generator import generate_cell
from robocell_cli.importers import import_bukata
from robocell_cli.milp.build import cycle_time_lower_bound
from robocell_cli.solve.anytime import AnytimeOptions, optimise_anytime
from robocell_cli.solve.anytime.cpsat import construct_schedule
from robocell_cli.solve.anytime.cpsat_model import TICKS_PER_SECOND, TimeModel
from robocell_cli.solve.checker import check_schedule
from tests.conftest import SHARED_DATA, example, requires_shared_data
from tests.solve.test_anytime import ALTERNATIVES

FIELD = "bukata/generator/cells_40act.xml"


def _field_cell(k: int) -> CellGraph:
    return build_graph(import_bukata(SHARED_DATA / FIELD)[k])


def _checked(graph: CellGraph, cycle: float, seconds: float = 20.0) -> None:
    found = construct_schedule(graph, cycle, seconds)
    assert found.schedule is not None, found.notes
    assert found.schedule.cycle_time == cycle
    report = check_schedule(graph.cell, found.schedule, graph.collision_zones, graph=graph)
    assert report.ok, report
    if graph.has_alternatives:
        assert found.choices is not None
        # every vertex of a robot that chooses: one path and one position chosen, as named
        for robot in (r for r in graph.robots if r.alternative):
            for i in robot.vertices:
                v = graph.vertices[i]
                paths = [t for t in range(len(v.paths)) if found.choices[("path", i, t)] == 1.0]
                assert len(paths) == 1
                assert found.schedule.vertex(v.name).path == v.paths[paths[0]].label


@requires_shared_data(FIELD)
@pytest.mark.parametrize("k", [0, 5])
def test_field_two_robot_instances_get_a_checked_schedule(k: int) -> None:
    graph = _field_cell(k)
    assert graph.cell.cycle_time is not None
    _checked(graph, graph.cell.cycle_time)


def test_generated_cell_gets_a_checked_schedule() -> None:
    graph = build_graph(generate_cell(ALTERNATIVES, seed=3))
    assert graph.cell.cycle_time is not None
    _checked(graph, graph.cell.cycle_time)


@pytest.mark.parametrize(
    ("name", "cycle"),
    [("figure-2-1", None), ("assembly-free-order", None), ("turntable-handover", 28.0)],
)
def test_example_cells_get_a_checked_schedule(name: str, cycle: float | None) -> None:
    """Cells without alternatives (one circuit each) and with entities, anchored and
    free: at 1.5 times the per-robot lower bound, or (the turntable, whose links chain the
    robots within one anchored cycle) above its time optimum of 23.3 s."""
    graph = build_graph(load_cell(example(name)))
    _checked(graph, cycle or 1.5 * cycle_time_lower_bound(graph))


def test_below_the_time_optimum_is_infeasible() -> None:
    """turntable-handover: every robot alone fits 20 s (at most 9.9 s), but the time
    MILP's optimum is 23.3 s (`robocell optimise --objective time`)."""
    graph = build_graph(load_cell(example("turntable-handover")))
    assert cycle_time_lower_bound(graph) < 20.0
    found = construct_schedule(graph, 20.0, 20.0)
    assert found.schedule is None and found.infeasible, found.notes
    assert "with the links between them" in found.notes[-1]


def test_below_the_per_robot_lower_bound_is_infeasible() -> None:
    graph = build_graph(generate_cell(ALTERNATIVES, seed=3))
    found = construct_schedule(graph, 0.95 * cycle_time_lower_bound(graph), 20.0)
    assert found.schedule is None
    assert found.infeasible, found.notes
    assert "no schedule at" in found.notes[-1] and "alone needs" in found.notes[-1]


def test_a_cycle_time_shorter_than_a_tick_is_refused() -> None:
    graph = build_graph(load_cell(example("figure-2-1")))
    with pytest.raises(ValueError, match="too short"):
        TimeModel(graph, 0.5 / TICKS_PER_SECOND, frozenset({0}))


def test_same_input_same_schedule() -> None:
    graph = build_graph(generate_cell(ALTERNATIVES, seed=4))
    assert graph.cell.cycle_time is not None
    first = construct_schedule(graph, graph.cell.cycle_time, 20.0)
    second = construct_schedule(graph, graph.cell.cycle_time, 20.0)
    assert first.schedule is not None
    assert first.schedule == second.schedule
    assert first.choices == second.choices


def test_a_stop_ends_the_search_without_a_schedule() -> None:
    graph = build_graph(generate_cell(ALTERNATIVES, seed=3))
    assert graph.cell.cycle_time is not None
    found = construct_schedule(graph, graph.cell.cycle_time, 20.0, stop=lambda: True)
    assert found.schedule is None
    assert not found.infeasible
    assert "none found" in found.notes[-1]


@requires_shared_data(FIELD)
def test_the_anytime_run_starts_from_it_where_the_default_choices_give_none() -> None:
    """cells_40act's listed orders are no cycles (no default choices): the first schedule
    is CP-SAT's, made exact by the master LP, and it passes the checker."""
    graph = _field_cell(0)
    assert graph.cell.cycle_time is not None
    outcome = optimise_anytime(
        graph,
        graph.cell.cycle_time,
        options=AnytimeOptions(
            time_limit=10.0, max_rounds=0, threads=1, full_milp=False, relaxation=False
        ),
    )
    assert any(n.startswith("first schedule: CP-SAT construction") for n in outcome.notes)
    assert outcome.first_feasible_seconds is not None
    result = outcome.outcome
    assert result.schedule is not None and result.check is not None and result.check.ok
    assert result.search is not None
    assert result.search.history[0].source.startswith("construction (zone sides")


@pytest.mark.slow  # the 8-robot cell's import and graph: about 4 s
@requires_shared_data("bukata/generator/medium_cells_dev.xml.xz")
def test_a_stop_ends_a_running_solve_at_once() -> None:
    """The 8-robot field instance takes CP-SAT seconds per solve: a stop after 0.3 s ends
    the search within a second (CpSolver.stop_search from the watching thread)."""
    graph = build_graph(import_bukata(SHARED_DATA / "bukata/generator/medium_cells_dev.xml.xz")[0])
    assert graph.cell.cycle_time is not None
    started = time.perf_counter()
    found = construct_schedule(
        graph, graph.cell.cycle_time, 60.0, stop=lambda: time.perf_counter() > started + 0.3
    )
    assert found.schedule is None and not found.infeasible
    assert found.seconds < 1.5

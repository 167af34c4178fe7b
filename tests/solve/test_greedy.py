"""Greedy zone sides for fixed alternatives (the anytime solve's fast construction).

Second methods: a hand derivation for the side rule; the independent checker against
every declared zone of the full cell for the schedules; for the restriction, the zones
counted on the full graph with the schedule-free rule that a side names a chosen
alternative.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import cast

import pytest

from robocell_cli.cell.graph import CellGraph, Resolution, build_graph
from robocell_cli.generator import generate_cell
from robocell_cli.milp.backends import SolveOptions, get_backend
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult
from robocell_cli.schedule import Schedule
from robocell_cli.solve.anytime import default_choices
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.greedy import greedy_side, greedy_zone_sides, restrict_to_choices
from tests.solve.test_anytime import ALTERNATIVES


@dataclass
class _Timeline:
    """Just what ``greedy_side`` reads of a schedule: the cycle time and phase intervals."""

    cycle_time: float
    intervals: dict[int, tuple[float, float]]

    def phase_interval(self, graph: object, index: int, phase: str) -> tuple[float, float]:
        return self.intervals[index]


@dataclass
class _Gap:
    safety_gap: float


@pytest.mark.parametrize(
    ("first", "second", "expected"),
    [
        # omega 10, no gap.  First [0, 4], second [2, 5]: lo = ceil((4 - 2)/10) = 1,
        # hi = floor((0 + 10 - 3 - 2)/10) = 0.  x = 0: the second waits 4 - 2 = 2 s;
        # x = 1: the first's next occurrence (10) waits for [12, 15]: 15 - 10 = 5 s -> 0.
        ((0.0, 4.0), (2.0, 5.0), 0),
        # mirrored: first [2, 5], second [0, 4]: lo = ceil(5/10) = 1, hi = floor(8/10) = 0.
        # x = 0: the second waits 5 - 0 = 5 s; x = 1: the first's next (12) waits for
        # [10, 14]: 14 - 12 = 2 s -> 1 (the first, which starts later, waits).
        ((2.0, 5.0), (0.0, 4.0), 1),
        # apart: [0, 2] and [5, 7] need no wait; lo = ceil((2 - 5)/10) = 0 keeps them
        ((0.0, 2.0), (5.0, 7.0), 0),
    ],
)
def test_greedy_side_by_hand(
    first: tuple[float, float], second: tuple[float, float], expected: int
) -> None:
    timeline = _Timeline(10.0, {0: first, 1: second})
    res = Resolution(0, "M", 1, "M")
    side = greedy_side(cast(CellGraph, _Gap(0.0)), cast(Schedule, timeline), res)
    assert side == expected


def test_greedy_side_counts_the_safety_gap() -> None:
    """Gap 1 s, first [0, 4], second [6, 9.5] at omega 10: (1) needs 4 + 1 <= 6 + 10x
    (x >= 0) and (2) 9.5 + 10x + 1 <= 10 (x <= -0.05, so x <= -1): overlap.  x = -1: the
    second waits 5 - (6 - 10) = 9 s; x = 0: the first's next (10) waits until 10.5: 0.5 s."""
    timeline = _Timeline(10.0, {0: (0.0, 4.0), 1: (6.0, 9.5)})
    side = greedy_side(
        cast(CellGraph, _Gap(1.0)), cast(Schedule, timeline), Resolution(0, "M", 1, "M")
    )
    assert side == 0


def _cell_and_choices(seed: int) -> tuple[CellGraph, dict[tuple[str, int, int], float], float]:
    cell = generate_cell(ALTERNATIVES, seed)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    choices = default_choices(graph)
    assert choices is not None
    return graph, choices, cell.cycle_time


def test_restriction_keeps_the_chosen_alternatives_and_their_zones() -> None:
    graph, choices, _ = _cell_and_choices(1)
    restricted = restrict_to_choices(graph, choices)
    assert [v.name for v in restricted.vertices] == [v.name for v in graph.vertices]
    for full, small in zip(graph.vertices, restricted.vertices, strict=True):
        if full.is_dummy:
            continue
        (q,) = [q for q in range(len(full.positions)) if choices[("position", full.index, q)]]
        (t,) = [t for t in range(len(full.paths)) if choices[("path", full.index, t)]]
        assert [p.name for p in small.positions] == [full.positions[q].name]
        assert [p.label for p in small.paths] == [full.paths[t].label]

    def active(index: int, choice: tuple[()] | tuple[str, int]) -> bool:
        return not choice or choices[(choice[0], index, choice[1])] == 1.0

    expected = sum(
        active(z.first, z.first_choice) and active(z.second, z.second_choice)
        for z in graph.collision_zones
    )
    assert 0 < expected < len(graph.collision_zones)
    assert len(restricted.collision_zones) == expected


def _solve(model: LinearModel, seconds: float, gap: float) -> SolveResult:
    return get_backend("scip").solve(model, SolveOptions(time_limit=seconds, relative_gap=gap))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_greedy_schedule_passes_the_checker(seed: int) -> None:
    """At the cell's cycle time, with the default choices, the greedy construction gives a
    schedule that the independent checker accepts against every declared zone of the full
    cell (the zones of alternatives not chosen do not apply).  On seed 2 the zone-free
    timeline violates zones, so greedy sides are fixed (a second LP round)."""
    graph, choices, cycle = _cell_and_choices(seed)
    outcome = greedy_zone_sides(graph, cycle, choices, _solve, time.perf_counter() + 60.0)
    assert outcome.method == "greedy", outcome.notes
    if seed == 2:
        assert outcome.rounds >= 2
    _assert_valid(graph, choices, cycle, outcome.schedule)


def test_fallback_when_the_greedy_sides_are_infeasible(monkeypatch: pytest.MonkeyPatch) -> None:
    """A side of 10**6 cycles cannot hold (the second row of the disjunction needs the
    second phase to end before the first's next occurrence): the LP is infeasible and the
    restricted time MILP decides the sides; its schedule passes the checker too."""
    import robocell_cli.solve.greedy as greedy

    monkeypatch.setattr(greedy, "greedy_side", lambda graph, schedule, res: 10**6)
    graph, choices, cycle = _cell_and_choices(2)
    outcome = greedy_zone_sides(graph, cycle, choices, _solve, time.perf_counter() + 60.0)
    assert outcome.method == "restricted MILP", outcome.notes
    assert any("infeasible" in note for note in outcome.notes)
    _assert_valid(graph, choices, cycle, outcome.schedule)


def _assert_valid(
    graph: CellGraph,
    choices: dict[tuple[str, int, int], float],
    cycle: float,
    schedule: Schedule | None,
) -> None:
    assert schedule is not None
    assert schedule.cycle_time == pytest.approx(cycle, rel=1e-9)
    report = check_schedule(graph.cell, schedule, graph.collision_zones, graph=graph)
    assert report.ok, report.violations
    for robot in graph.robots:
        for i in robot.vertices:
            v = graph.vertices[i]
            chosen = schedule.vertex(v.name)
            (t,) = [t for t in range(len(v.paths)) if choices[("path", i, t)]]
            assert chosen.path == v.paths[t].label

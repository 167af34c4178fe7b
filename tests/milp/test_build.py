"""``milp.build``: bounds on the cycle time the MILPs are built with."""

from __future__ import annotations

import pytest

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from tests.conftest import example


def test_each_robot_s_shortest_own_cycle_by_hand() -> None:
    """figure-2-1: A 5 s (A1's shortest movement); B 1 + 2 + 1 s (B1, B2 and B2's minimal
    post-wait); C 5 + 2 + 3 s.  The cell's bound is C's 10 s, below its time optimum of
    12 s (the link and the collision add to it)."""
    from robocell_cli.milp.build import cycle_time_lower_bound, robot_cycle_lower_bounds

    graph = build_graph(load_cell(example("figure-2-1")))
    assert robot_cycle_lower_bounds(graph) == pytest.approx({"A": 5.0, "B": 4.0, "C": 10.0})
    assert cycle_time_lower_bound(graph) == pytest.approx(10.0)

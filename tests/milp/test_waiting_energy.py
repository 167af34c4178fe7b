"""``constraints.waiting_energy``: one rule for the waits of every vertex (3.27, A13-A15)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import EnergyModel
from robocell_cli.milp.build import build_energy_milp
from robocell_cli.solve.optimise import optimise_energy
from tests.milp.helpers import graph, vertex

FIXTURES = Path(__file__).parent.parent / "fixtures" / "alternatives"
TOL = 1e-6  # J: the optima below are exact sums of constants


def test_one_position_and_path_give_the_thesis_s_objective() -> None:
    """(3.27): the coefficients of dn, dw and dc are the vertex's P_N, P_W, P_W (400 W and
    500 W in the helper's cells; 300 W after b), a dummy's wait costs the robot's last
    vertex's P_W, and no split row or variable is added (the thesis's model exactly)."""
    g = graph(
        {
            "R": [
                vertex("a", 1.0, 2.0, prior_wait=True),
                vertex("b", 1.0, 2.0, wait_power={"before": 250.0, "after": 300.0}),
            ]
        }
    )
    built = build_energy_milp(g, 10.0, EnergyModel.measured(g))
    names = {spec.name: k for k, spec in enumerate(built.model.variables)}
    terms = built.model.objective.terms
    assert terms[names["prior_wait[a]"]] == 400.0
    assert terms[names["post_wait[a]"]] == terms[names["complementary_wait[a]"]] == 500.0
    assert terms[names["post_wait[b]"]] == terms[names["complementary_wait[b]"]] == 300.0
    assert terms[names["post_wait[R:start]"]] == 300.0
    assert not any("split" in row.name for row in built.model.constraints)
    assert not any(n.startswith(("stay[", "prior[", "initial_wait[")) for n in names)


def test_a_prior_wait_is_priced_at_the_position_its_path_leaves() -> None:
    """(A14) by hand, position-trade with A's prior wait allowed, B's stay capped at 1 s and
    free cycles (a free cycle's dummy has no wait: only A's waits can take the slack).

    omega = 10 s.  Far: movements 3 + 4 s (110 J), A and B wait their 1 s minimum (100 W,
    50 W); the 1 s left cannot be B's (capped) and is cheapest as a prior wait of A after
    B far (50 W, against A's 100 W): 110 + 100 + 50 + 50 = 310 J.  Near: 1 + 2 s (60 J), 5 s left at
    A's 100 W (a prior wait after B near costs 200 W): 60 + 6*100 + 200 = 860 J.  Priced at
    A's own P_W instead, far would cost 360 J: the test tells the rules apart."""
    data = yaml.safe_load(FIXTURES.joinpath("position-trade.yaml").read_text())
    a, b = data["robots"][0]["vertices"]
    a["prior_wait"] = True
    b["max_stay"] = 1.0
    data["cycles"] = "free"
    cell = Cell.model_validate(data)
    g = build_graph(cell)
    out = optimise_energy(g, 10.0, g.collision_zones)
    assert out.energy.milp == pytest.approx(310.0, abs=TOL)
    assert out.check is not None and out.check.ok
    assert out.check.energy == pytest.approx(310.0, abs=TOL)
    assert out.schedule.vertex("B").position == "far"
    assert out.schedule.vertex("A").prior_wait == pytest.approx(1.0, abs=TOL)

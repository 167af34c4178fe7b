"""What a solver is given is the same on every processor (issue 22; docs/model.md, "Same
answer on every processor"): energy data rounded to 30 significant bits, the time
structure exact, collision rows in one order."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robocell_cli.cell.graph import build_graph, canonical_cuts
from robocell_cli.cell.load import load_cell
from robocell_cli.milp.backends import SOLVER_SIGNIFICANT_BITS, _model_proto, solver_numbers
from robocell_cli.milp.build import build_time_milp
from robocell_cli.milp.model import LinearModel
from tests.conftest import example

finite = st.floats(allow_nan=False, allow_infinity=False, width=64).filter(
    lambda x: x == 0.0 or 1e-300 < abs(x) < 1e300
)


@given(finite)
def test_rounding_is_within_half_a_grid_step_and_idempotent(x: float) -> None:
    """|q(x) - x| <= 2**-30 |x| (half a step of a 30-bit mantissa grid, whose relative step
    is 2**-30 to 2**-29), q(q(x)) = q(x)."""
    (q,) = solver_numbers([x])
    assert abs(q - x) <= 2.0**-SOLVER_SIGNIFICANT_BITS * abs(x)
    assert solver_numbers([q]) == [q]


def test_zero_infinities_and_short_numbers_are_unchanged() -> None:
    """Zero, the infinities of free rows, and numbers a cell file writes (a few decimal
    digits that fit in 30 bits, such as 0.5, 2.0, 1000.0) are given as they are."""
    values = [0.0, -0.0, math.inf, -math.inf, 0.5, 2.0, 1000.0, -1.25]
    assert solver_numbers(values) == values
    assert solver_numbers([]) == []


def test_last_bit_differences_vanish() -> None:
    """An energy coefficient and the same one 1, 3 and 1000 units in the last place away
    (what another processor's BLAS kernels leave; 1000 ulps is 1.5e-13 relative, the
    scale of the largest measured) reach the solver as one number; a difference of 1e-8
    relative (a real change) does not."""
    x = 66765.88613412177
    nudged = [x]
    for _ in range(1000):
        nudged.append(float(np.nextafter(nudged[-1], np.inf)))
    assert len(set(solver_numbers([nudged[0], nudged[1], nudged[3], nudged[1000]]))) == 1
    assert solver_numbers([x]) != solver_numbers([x * (1.0 + 1e-8)])


def test_only_energy_rows_and_the_objective_are_rounded() -> None:
    """A tangent row (it holds a movement energy) and the objective are rounded; a time row
    and the variables' bounds keep every bit (rounding them breaks the energy MILP's zero
    slack at the time optimum)."""
    model = LinearModel("m")
    duration = model.add_var("movement", 0.1, 2.3456789012345678)
    energy = model.add_var("energy", energy=True)
    slope, offset, length = -1234.5678901234567, 5678.901234567891, 3.1415926535897931
    model.add_le("tangent", duration * slope + offset, energy)
    model.add_le("cycle", duration * 1.0, length)
    model.set_objective(energy * 1.0 + duration * 312.34567890123456 + 0.1234567890123457, "min")
    proto = _model_proto(model, {})
    coefficients = list(proto.linear_constraint_matrix.coefficients)
    (q_slope,) = solver_numbers([slope])
    assert coefficients[:2] == [q_slope, -1.0]  # tangent: slope*dm - E <= -offset
    assert list(proto.linear_constraints.upper_bounds) == [solver_numbers([-offset])[0], length]
    assert coefficients[2] == 1.0
    assert proto.variables.upper_bounds[0] == 2.3456789012345678
    # by variable index: the movement's price, then the energy's
    assert list(proto.objective.linear_coefficients.values) == solver_numbers(
        [312.34567890123456, 1.0]
    )
    assert proto.objective.offset == solver_numbers([0.1234567890123457])[0]
    assert q_slope != slope  # the rounding did something here


def test_a_set_of_cuts_gives_one_model_whatever_its_order() -> None:
    """The time MILP of body-welding with its collision zones in the cell's order, reversed
    and duplicated is one model (rows and order variables in canonical_cuts order)."""
    graph = build_graph(load_cell(example("body-welding")))
    zones = list(graph.collision_zones)
    assert len(zones) > 2
    forward = build_time_milp(graph, zones).model
    backward = build_time_milp(graph, [*reversed(zones), zones[0]]).model
    assert forward == backward
    assert canonical_cuts(reversed(zones)) == sorted({z.normalised() for z in zones})

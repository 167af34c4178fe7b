"""A MILP no solver finishes quickly, to test interrupts: a market split instance.

Cornuéjols and Dawande's market split problems (m equality constraints on n binary
variables with coefficients drawn from 0..99, right-hand sides half the row sums) are
notoriously hard for branch and bound: m = 5, n = 40 keeps SCIP and HiGHS busy for far longer
than any test waits.
"""

from __future__ import annotations

import random

from robocell_cli.milp.model import Expr, LinearModel, total


def market_split(m: int = 5, n: int = 40, seed: int = 3) -> LinearModel:
    """``min sum(s+ + s-)`` subject to ``sum_j a_ij x_j + s+_i - s-_i = floor(sum_j a_ij / 2)``."""
    model = LinearModel("market-split")
    model.set_objective(_add_market_split(model, m, n, seed), "min")
    return model


def with_market_split(model: LinearModel, weight: float = 1.0) -> LinearModel:
    """``model`` with an independent market split block whose slacks cost ``weight`` each:
    its feasible solutions (the block is always satisfiable with slack) are found at once,
    proving optimality is as hard as the market split.  The model's own variables keep
    their indices (the block's come after them)."""
    extended = LinearModel(
        model.name, list(model.variables), list(model.constraints), model.objective, model.sense
    )
    slacks = _add_market_split(extended, 5, 40, 3)
    sign = 1.0 if model.sense == "min" else -1.0
    extended.set_objective(model.objective + slacks * (sign * weight), model.sense)
    return extended


def _add_market_split(model: LinearModel, m: int, n: int, seed: int) -> Expr:
    """Add the market split rows to ``model``; returns the sum of the slacks."""
    rng = random.Random(seed)
    xs = [model.add_var(f"split-x{j}", 0.0, 1.0, integer=True) for j in range(n)]
    slacks = []
    for i in range(m):
        coefficients = [rng.randint(0, 99) for _ in range(n)]
        up = model.add_var(f"split-up{i}")
        down = model.add_var(f"split-down{i}")
        slacks += [up, down]
        row = total(a * x for a, x in zip(coefficients, xs, strict=True))
        model.add_eq(f"split{i}", row + up - down, float(sum(coefficients) // 2))
    return total(slacks)

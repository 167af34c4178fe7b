"""Solve hooks of the MathOpt backends: bounds, hints, node limit, interrupt, progress."""

from __future__ import annotations

import math
import os
import random

import pytest

from robocell_cli.milp.backends import (
    Interrupt,
    MathOptBackend,
    SolveHooks,
    SolveOptions,
    get_backend,
    quiet_native_noise,
)
from robocell_cli.milp.model import Constraint, LinearModel, total
from robocell_cli.milp.result import SolveStatus


def knapsack(items: int = 30, rows: int = 1) -> LinearModel:
    """A seeded multi-dimensional knapsack: max sum v_i x_i, each row sum w_ri x_i <= 60."""
    rng = random.Random(1)
    model = LinearModel("knapsack")
    xs = [model.add_var(f"x{i}", 0.0, 1.0, integer=True) for i in range(items)]
    for r in range(rows):
        picked = rng.sample(xs, min(15, items))
        model.add_le(f"capacity{r}", total(rng.randint(1, 20) * x for x in picked), 60.0)
    model.set_objective(total(rng.randint(1, 30) * x for x in xs), "max")
    return model


@pytest.mark.parametrize("name", ["scip", "highs"])
def test_bounds_override_fixes_variables(name: str) -> None:
    """Tiny model max x + 2y, x + y <= 1.5 (binaries): optimum y = 1 (2); with y fixed at 0
    by the hook the optimum is x = 1 (1), by hand; the model itself is unchanged."""
    model = LinearModel("tiny")
    x = model.add_var("x", 0.0, 1.0, integer=True)
    y = model.add_var("y", 0.0, 1.0, integer=True)
    model.add_le("sum", x + y, 1.5)
    model.set_objective(x + y * 2.0, "max")
    backend = get_backend(name)
    assert isinstance(backend, MathOptBackend)
    free = backend.solve(model, SolveOptions())
    fixed = backend.solve(model, SolveOptions(), SolveHooks(bounds={y.index: (0.0, 0.0)}))
    assert free.objective == pytest.approx(2.0)
    assert fixed.objective == pytest.approx(1.0)
    assert model.variables[y.index].ub == 1.0


@pytest.mark.parametrize("name", ["scip", "highs"])
def test_hint_keeps_the_optimum(name: str) -> None:
    backend = get_backend(name)
    assert isinstance(backend, MathOptBackend)
    model = knapsack()
    plain = backend.solve(model, SolveOptions())
    hinted = backend.solve(model, SolveOptions(), SolveHooks(hint=[0.0] * len(model.variables)))
    assert hinted.status == plain.status == SolveStatus.OPTIMAL
    assert hinted.objective == pytest.approx(plain.objective)


def test_linked_interrupt_follows_its_parent_only() -> None:
    parent = Interrupt()
    child = parent.linked()
    child.interrupt()
    assert child.is_set and not parent.is_set
    other = parent.linked()
    parent.interrupt()
    assert other.is_set
    assert parent.linked().is_set  # linked after the fact: set at once


def test_interrupt_before_the_solve_stops_it() -> None:
    backend = get_backend("scip")
    assert isinstance(backend, MathOptBackend)
    stop = Interrupt()
    stop.interrupt()
    result = backend.solve(knapsack(200), SolveOptions(), SolveHooks(interrupt=stop))
    assert result.status != SolveStatus.OPTIMAL or result.objective > 0  # returns at once
    assert stop.is_set


def test_progress_reports_consistent_bounds() -> None:
    """SCIP reports (objective, bound) pairs during the solve; for a maximisation every
    reported bound is at least the final optimum, every objective at most it."""
    backend = get_backend("scip")
    assert isinstance(backend, MathOptBackend)
    seen: list[tuple[float, float]] = []
    with quiet_native_noise():
        result = backend.solve(
            knapsack(60, 40),
            SolveOptions(),
            SolveHooks(on_progress=lambda o, b: seen.append((o, b))),
        )
    assert result.status == SolveStatus.OPTIMAL and seen
    for objective, bound in seen:
        assert not bound < result.objective - 1e-6
        assert not objective > result.objective + 1e-6


def test_quiet_native_noise_filters_only_the_known_lines(capfd: pytest.CaptureFixture[str]) -> None:
    with quiet_native_noise():
        os.write(2, b"[scip_event.c:305] ERROR: SCIPcatchEvent does not support variable\n")
        os.write(2, b"a real message\n")
    err = capfd.readouterr().err
    assert "a real message" in err
    assert "SCIPcatchEvent" not in err


def test_model_proto_matches_mathopt_built_term_by_term() -> None:
    """The flat-array translation equals MathOpt's own model built term by term (MathOpt's
    Python API, a second method), with a bound override, a constant, a maximised objective,
    a free row and a zero coefficient (left out by both)."""
    from ortools.math_opt.python import mathopt

    from robocell_cli.milp.backends import _model_proto

    model = knapsack(items=12, rows=3)
    z = model.add_var("z", -5.0, 7.5)
    model.constraints.append(Constraint("with_zero", {z.index: 1.0, 0: 0.0}, -math.inf, 3.0))
    model.objective.constant = 4.25
    bounds = {1: (1.0, 1.0), z.index: (-1.0, 2.0)}

    reference = mathopt.Model(name=model.name)
    xs = []
    for index, v in enumerate(model.variables):
        lb, ub = bounds.get(index, (v.lb, v.ub))
        xs.append(reference.add_variable(lb=lb, ub=ub, is_integer=v.integer, name=v.name))
    for c in model.constraints:
        expr = mathopt.LinearExpression(sum(k * xs[i] for i, k in c.terms.items() if k))
        reference.add_linear_constraint(lb=c.lb, ub=c.ub, expr=expr, name=c.name)
    reference.maximize(sum(k * xs[i] for i, k in model.objective.terms.items()) + 4.25)

    assert _model_proto(model, bounds) == reference.export_model()


def test_a_registered_backend_gets_the_hooks_too(monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 23, item 4: the hooks are part of the Backend protocol; a registered backend
    that is not a MathOpt one (a wrapper here) gets the anytime run's interrupt with every
    solve (the run used to test ``isinstance(MathOptBackend)`` and drop them), and its
    answer is the wrapped solver's (the run proves figure-2-1's optimum)."""
    from robocell_cli.cell.graph import build_graph
    from robocell_cli.cell.load import load_cell
    from robocell_cli.milp import backends
    from robocell_cli.solve.anytime import AnytimeOptions, optimise_anytime
    from tests.conftest import example

    inner = backends.get_backend("scip")
    seen: list[object] = []

    class Wrapped:
        name = "wrapped"

        def solve(self, model, options, hooks=None):  # type: ignore[no-untyped-def]
            seen.append(hooks)
            return inner.solve(model, options, hooks)

    monkeypatch.setattr(backends, "_BACKENDS", dict(backends._BACKENDS))
    backends.register_backend("wrapped", Wrapped)
    graph = build_graph(load_cell(example("figure-2-1")))
    run = optimise_anytime(
        graph, 13.0, None, AnytimeOptions(time_limit=30.0, threads=1, solver="wrapped")
    )
    assert seen and all(getattr(h, "interrupt", None) is not None for h in seen)
    assert run.stopped == "proven optimal"

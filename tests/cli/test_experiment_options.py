"""experiment -q, --solver and --time-limit (issue 14)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS

FIGURE = str(CELLS / "figure-2-1.yaml")
runner = CliRunner()


def test_quiet_experiment_prints_nothing() -> None:
    result = runner.invoke(app, ["experiment", FIGURE, "-q"])
    assert result.exit_code == 0, result.output
    assert result.stdout == ""


def test_solver_and_time_limit_reach_every_run() -> None:
    """The other backend gives the same cycle times (the time optimum 12 s of Figure 2.1,
    relaxed by 15 % to 13.8 s): a cross-check of both solvers through the experiment."""
    runs = {}
    for solver in ("scip", "highs"):
        result = runner.invoke(
            app, ["experiment", FIGURE, "--json", "--solver", solver, "--time-limit", "30"]
        )
        assert result.exit_code == 0, result.output
        runs[solver] = json.loads(result.stdout)[0]["runs"]
    for name in ("T", "E1", "E1_relaxed"):
        assert runs["highs"][name]["cycle_time"] == pytest.approx(
            runs["scip"][name]["cycle_time"], rel=1e-6
        )
    assert runs["scip"]["E1_relaxed"]["cycle_time"] == pytest.approx(12.0 * 1.15, rel=1e-6)


def test_unknown_solver_is_bad_input() -> None:
    result = runner.invoke(app, ["experiment", FIGURE, "--solver", "nope"], env={"COLUMNS": "300"})
    assert result.exit_code == 2
    text = " ".join(result.output.split())
    assert "Invalid value for '--solver'" in text
    assert "'nope' is not one of 'highs', 'scip'" in text

"""``robocell optimise --anytime`` through the CLI runner (its signals: tests/signals/)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from benchmarks.generate import to_yaml
from robocell_cli.cli.app import app
from tests.conftest import ROOT, example

runner = CliRunner()


def test_anytime_proves_the_exact_optimum_and_check_accepts(tmp_path: Path) -> None:
    """figure-2-1: the exact path's energy at the time optimum (12 s, test_time.py), proven."""
    exact = runner.invoke(app, ["optimise", str(example("figure-2-1")), "--json"])
    assert exact.exit_code == 0, exact.output
    out = tmp_path / "anytime.json"
    result = runner.invoke(
        app,
        [
            "optimise",
            str(example("figure-2-1")),
            "--anytime",
            "--time-limit",
            "20",
            "--json",
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    expected = json.loads(exact.stdout)
    assert doc["status"] == "optimal" and doc["stopped"] == "proven optimal"
    assert doc["cycle_time"] == pytest.approx(12.0, abs=1e-6)
    assert doc["energy"]["milp"] == pytest.approx(expected["energy"]["milp"], rel=1e-6)
    assert doc["gap"] == pytest.approx(0.0, abs=1e-6)
    assert doc["anytime"]["first_feasible_seconds"] > 0
    assert doc["check"]["ok"] and doc["collisions"] == []
    checked = runner.invoke(app, ["check", str(example("figure-2-1")), str(out), "--all-zones"])
    assert checked.exit_code == 0, checked.output


@pytest.mark.parametrize(
    "args",
    [
        ["--objective", "time"],
        ["--energy", "estimator"],
        ["--time-limit", "0"],
        ["--threads", "0"],
        ["--cycle", "14", "--relax", "5"],
    ],
)
def test_anytime_bad_options_exit_2(args: list[str]) -> None:
    result = runner.invoke(app, ["optimise", str(example("figure-2-1")), "--anytime", *args])
    assert result.exit_code == 2, result.output


def test_anytime_infeasible_cycle_exit_1() -> None:
    result = runner.invoke(
        app, ["optimise", str(example("figure-2-1")), "--anytime", "--cycle", "5", "--json"]
    )
    assert result.exit_code == 1
    assert json.loads(result.stdout)["stopped"] == "no schedule"


def test_no_schedule_in_time_suggests_the_cells_own_cycle_time(tmp_path: Path) -> None:
    """A generated 5-robot cell with 0.3 s: the time optimum over its alternatives runs out
    of its share; the error names the cell's own cycle time as --cycle (no traceback)."""
    from robocell_cli.generator import GeneratorParameters, generate_cell

    cell = generate_cell(GeneratorParameters(robots=5), 1)
    path = tmp_path / "cell.yaml"
    path.write_text(to_yaml(cell.model_dump(by_alias=True, exclude_none=True)))
    result = runner.invoke(app, ["optimise", str(path), "--anytime", "--time-limit", "0.3"])
    assert result.exit_code == 1
    assert cell.cycle_time is not None
    assert f"--cycle {cell.cycle_time:g}" in result.stderr
    assert "Traceback" not in result.output


def test_anytime_schedule_the_milp_made_touch_is_reported_collision_free() -> None:
    """rounding-touch (tests/solve/test_loop.py has the hand derivation): the anytime
    solve's best schedule at 2.1 s makes r0v2:W and r1v0:W touch, and the 0.01 % speed
    rounding ends r1v0's movement 5.1 us early; the replay reports no collision (before
    the fix: a collision on [2.099995, 2.1] s and exit 1), and the energy is the MILP's
    1848.33 J."""
    path = ROOT / "tests" / "fixtures" / "valid" / "rounding-touch.yaml"
    args = ["optimise", str(path), "--relax", "5", "--anytime", "--time-limit", "20", "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["collisions"] == [] and data["check"]["ok"]
    assert data["cycle_time"] == pytest.approx(2.1, abs=1e-6)
    assert data["energy"]["milp"] == pytest.approx(1848.3333, rel=1e-6)


def test_anytime_names_the_collisions_the_simulator_found(monkeypatch: pytest.MonkeyPatch) -> None:
    """A simulator that finds a collision the declared zones do not describe (a stand-in
    wrapping replay): exit 1 and the message names the pair of phases and its interval,
    without claiming where it lies relative to the zones it cannot know."""
    from dataclasses import replace

    from robocell_cli.simulators import base
    from robocell_cli.simulators.replay import ReplaySimulator
    from robocell_cli.solve.simulator import Collision

    class Colliding(ReplaySimulator):
        def run(self, cell, schedule):  # type: ignore[no-untyped-def]
            outcome = super().run(cell, schedule)
            hit = Collision("r0v0", "M", "r1v0", "M", 0.25, 0.375)
            return replace(outcome, collisions=(hit,))

    monkeypatch.setitem(base._REGISTRY, "replay", lambda options: Colliding())
    path = ROOT / "tests" / "fixtures" / "valid" / "rounding-touch.yaml"
    args = ["optimise", str(path), "--relax", "5", "--anytime", "--time-limit", "20", "-q"]
    result = runner.invoke(app, args)
    assert result.exit_code == 1, result.output
    assert "the simulator found 1 collision(s)" in result.stderr
    assert "r0v0:M x r1v0:M on [0.25, 0.375] s" in result.stderr


@pytest.mark.parametrize(
    ("given", "message"),
    [
        (["--objective", "time"], "--objective time does not apply to it"),
        (["--energy", "estimator"], "--energy estimator does not apply to it"),
        (["--cuts", "all"], "--cuts does not apply to the anytime method"),
        (["--max-iterations", "3"], "--max-iterations does not apply to the anytime method"),
    ],
)
def test_options_the_anytime_method_would_not_use_are_refused(
    given: list[str], message: str
) -> None:
    """Issue 23, item 2: --anytime dropped --cuts and --max-iterations silently; the
    options object refuses them (exit 2, the flag named), before any work."""
    result = runner.invoke(
        app, ["optimise", str(example("figure-2-1")), "--anytime", "--time-limit", "5", *given]
    )
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("error: ") and message in result.stderr


def test_seed_without_anytime_is_refused() -> None:
    result = runner.invoke(app, ["optimise", str(example("figure-2-1")), "--seed", "3"])
    assert result.exit_code == 2
    assert "error: --seed applies to the anytime method only" in result.stderr

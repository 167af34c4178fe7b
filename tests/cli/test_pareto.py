"""``robocell pareto``: progress, "wrote" lines, --solver, --time-limit and -q as
``studies.pareto`` has them (issue 27, item 4)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.cli.common import PROGRESS_SECONDS_VARIABLE
from robocell_cli.studies import pareto as experiment
from tests.conftest import example

FIGURE = str(example("figure-2-1"))
runner = CliRunner()
EVERY_LINE = {PROGRESS_SECONDS_VARIABLE: "0"}


def test_progress_and_wrote_lines(tmp_path: Path) -> None:
    out = tmp_path / "pareto.json"
    result = runner.invoke(
        app, ["pareto", FIGURE, "--steps", "3", "--out", str(out)], env=EVERY_LINE
    )
    assert result.exit_code == 0, result.output
    points = json.loads(out.read_text())["points"]
    lines = result.stderr.splitlines()
    assert lines[0] == "[figure-2-1] time optimum 12 s; 3 cycle times up to 30 % longer"
    # one line per point, naming its cycle time as the JSON has it
    shown = [re.match(r"\[figure-2-1\] (\d)/3: cycle ([\d.]+) s, ", line) for line in lines[1:4]]
    assert [m.group(1) for m in shown if m] == ["1", "2", "3"]
    cycles = [float(m.group(2)) for m in shown if m]
    assert cycles == pytest.approx([p["cycle_time"] for p in points], abs=1e-5)
    assert lines[4:] == [f"wrote {out}"]
    assert "energy-optimal schedules by cycle time" in result.stdout


def test_quiet_prints_nothing_and_still_writes(tmp_path: Path) -> None:
    out = tmp_path / "pareto.json"
    result = runner.invoke(
        app, ["pareto", FIGURE, "--steps", "2", "--out", str(out), "-q"], env=EVERY_LINE
    )
    assert result.exit_code == 0, result.output
    assert result.stdout == "" and result.stderr == ""
    assert len(json.loads(out.read_text())["points"]) == 2


def test_solver_and_time_limit_reach_the_sweep(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: dict[str, Any] = {}

    def sweep(cell: Any, sim: Any, steps: int, relax: float, options: Any, **_: Any) -> list:
        seen.update(solver=options.solver, time_limit=options.time_limit)
        return []

    monkeypatch.setattr(experiment, "pareto", sweep)
    result = runner.invoke(app, ["pareto", FIGURE, "--solver", "highs", "--time-limit", "7", "-q"])
    assert result.exit_code == 1  # the stand-in finds nothing to sweep
    assert seen == {"solver": "highs", "time_limit": 7.0}


def test_anytime_sweep_matches_the_exact_one(tmp_path: Path) -> None:
    """``pareto --anytime`` on figure-2-1: the same cycle times and energies as the exact
    sweep (relative 1e-6, the solvers' gap), each proven optimal with its bound."""
    exact_out, anytime_out = tmp_path / "exact.json", tmp_path / "anytime.json"
    common = ["pareto", FIGURE, "--steps", "3", "-q"]
    exact = runner.invoke(app, [*common, "--out", str(exact_out)])
    picture = tmp_path / "pareto.png"
    outputs = ["--out", str(anytime_out), "--plot", str(picture)]
    anytime = runner.invoke(app, [*common, "--anytime", "--time-limit", "30", *outputs])
    assert exact.exit_code == 0 and anytime.exit_code == 0, anytime.output
    assert picture.read_bytes().startswith(b"\x89PNG")
    reference = json.loads(exact_out.read_text())["points"]
    points = json.loads(anytime_out.read_text())["points"]
    assert [p["cycle_time"] for p in points] == pytest.approx(
        [p["cycle_time"] for p in reference], rel=1e-6
    )  # two solves' time optima: equal within the solvers' tolerance
    for point, ref in zip(points, reference, strict=True):
        assert point["status"] == "proven optimal" and point["gap_pct"] < 1e-4
        assert point["milp_energy"] == pytest.approx(ref["milp_energy"], rel=1e-6)
        assert point["bound"] <= point["milp_energy"] * (1 + 1e-9)


def test_cycle_starts_the_sweep_and_no_schedule_anywhere_fails(tmp_path: Path) -> None:
    """Both sweeps below the time optimum (12 s): every point says why it has no schedule,
    the JSON is still written, and the exit is 1 with what to try."""
    for extra in ([], ["--anytime", "--time-limit", "10"]):
        out = tmp_path / "points.json"
        result = runner.invoke(
            app,
            ["pareto", FIGURE, "--cycle", "8", "--relax", "10", "--steps", "2",
             "--out", str(out), *extra],
        )  # fmt: skip
        assert result.exit_code == 1, result.output
        points = json.loads(out.read_text())["points"]
        assert [p["cycle_time"] for p in points] == pytest.approx([8.0, 8.8], rel=1e-12)
        assert all(p["milp_energy"] is None and p["status"] == "infeasible" for p in points)
        assert "warning: cycle 8 s: infeasible" in result.stderr
        assert "error: no cycle time of the sweep has a schedule; give a longer --cycle" in (
            result.stderr
        )


@pytest.mark.parametrize(("signum", "code"), [(None, 130), (15, 143)])
def test_an_interrupted_anytime_sweep_exits_as_every_command(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, signum: int | None, code: int
) -> None:
    def stopped(*_: Any, **__: Any) -> None:
        raise experiment.SweepInterrupted(signum, [])

    monkeypatch.setattr(experiment, "pareto_anytime", stopped)
    out = tmp_path / "kept.json"
    out.write_text("earlier\n")
    result = runner.invoke(app, ["pareto", FIGURE, "--anytime", "--out", str(out)])
    assert result.exit_code == code, result.output
    assert out.read_text() == "earlier\n"  # nothing written over it

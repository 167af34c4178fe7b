"""``robocell pareto``: progress, "wrote" lines, --solver, --time-limit and -q as
``experiment`` has them (issue 27, item 4)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.cli.common import PROGRESS_SECONDS_VARIABLE
from robocell_cli.studies import experiment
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

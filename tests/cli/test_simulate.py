"""``robocell simulate`` without a schedule says what to do when there is none (issue 27,
item 6): give --cycle S, and the shortest cycle time the links allow."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import SHARED_DATA, example, requires_shared_data

runner = CliRunner()
SKODA = "bukata/SkodaRoboticCell-MotorsOnly.xml"


def _shortest(stderr: str) -> float:
    match = re.search(r"the shortest the links allow is ([\d.]+) s", stderr)
    assert match is not None, stderr
    return float(match.group(1))


def test_a_cycle_too_short_names_the_shortest_and_it_runs() -> None:
    cell = str(example("figure-2-1"))
    result = runner.invoke(app, ["simulate", cell, "--cycle", "5"])
    assert result.exit_code == 1
    (line,) = result.stderr.splitlines()
    assert line.startswith("error: no schedule at 5 s: infeasible; give a longer --cycle (")
    assert "the cell's own cycle time is 14 s" in line  # cells/figure-2-1.yaml's cycle_time
    shortest = _shortest(line)
    assert runner.invoke(app, ["simulate", cell, "--cycle", f"{shortest:g}"]).exit_code == 0
    assert runner.invoke(app, ["simulate", cell, "--cycle", f"{0.99 * shortest:g}"]).exit_code == 1


@requires_shared_data(SKODA)
def test_the_skoda_cell_at_100_percent_says_to_give_a_cycle(tmp_path: Path) -> None:
    """The Škoda cell's links cannot be met with every movement at 100 % (nor at any one
    speed): the error says to give --cycle S and states the shortest cycle time, which
    then runs."""
    imported = runner.invoke(
        app, ["import", "bukata", str(SHARED_DATA / SKODA), "--out", str(tmp_path)]
    )
    assert imported.exit_code == 0, imported.output
    (cell,) = (str(p) for p in tmp_path.glob("*.yaml"))
    result = runner.invoke(app, ["simulate", cell])
    assert result.exit_code == 1
    (line,) = result.stderr.splitlines()
    assert line.startswith("error: no schedule at 100 %: infeasible")
    assert "give --cycle S to simulate the fastest schedule" in line
    shortest = _shortest(line)
    ran = runner.invoke(app, ["simulate", cell, "--cycle", f"{shortest:g}"])
    assert ran.exit_code == 0, ran.output
    assert f"cycle time {shortest:.3f} s" in ran.stdout

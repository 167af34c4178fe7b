"""The schedule table in a narrow terminal (issue 27, item 1): split into parts that fit,
the robot and vertex repeated in each, no value cut."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.output.tables import number
from tests.conftest import example

runner = CliRunner()


def _table_lines(stdout: str) -> list[str]:
    return [line for line in stdout.splitlines() if line[:1] in "┏┃┡│└"]


def _no_cut_cells(lines: list[str]) -> None:
    for line in lines:
        for cell in line.strip("┃│").split("│" if "│" in line else "┃"):
            assert not cell.strip().endswith(("…", "...")), line


def test_figure_2_1_in_60_columns(tmp_path: Path) -> None:
    out = tmp_path / "result.json"
    result = runner.invoke(
        app,
        ["optimise", str(example("figure-2-1")), "-q", "--out", str(out)],
        env={"COLUMNS": "60"},
    )
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert max(len(line) for line in lines) <= 60
    assert "figure-2-1: cycle time 12.000 s (part 1 of 2)" in lines
    _no_cut_cells(_table_lines(result.stdout))
    doc = json.loads(out.read_text())
    for robot in doc["robots"]:
        for vertex in robot["vertices"]:
            row = next(line for line in lines if f" {vertex['name']} " in line and "│" in line)
            assert number(vertex["start"], 3) in row  # part 1 shows the start whole


def test_the_same_table_in_a_wide_terminal_is_one_table() -> None:
    result = runner.invoke(
        app, ["optimise", str(example("figure-2-1")), "-q"], env={"COLUMNS": "200"}
    )
    assert result.exit_code == 0, result.output
    assert "figure-2-1: cycle time 12.000 s" in result.stdout.splitlines()
    assert "part 1" not in result.stdout


@pytest.mark.slow
def test_an_8_robot_schedule_in_80_columns(tmp_path: Path) -> None:
    """robocell generate --robots 8 --seed 1, optimised at its own cycle time: 11 columns
    with the chosen positions and paths, in parts of at most 80 characters."""
    made = runner.invoke(app, ["generate", "--robots", "8", "--seed", "1", "--out", str(tmp_path)])
    assert made.exit_code == 0, made.output
    (cell,) = tmp_path.glob("*.yaml")
    cycle = made.stdout.rsplit("cycle time ", 1)[1].split()[0]
    result = runner.invoke(
        app,
        ["optimise", str(cell), "--cycle", cycle, "--anytime", "--time-limit", "20", "-q"],
        env={"COLUMNS": "80"},
    )
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert max(len(line) for line in lines) <= 80
    table = _table_lines(result.stdout)
    assert table
    _no_cut_cells(table)
    assert any("(part 2 of" in line for line in lines)

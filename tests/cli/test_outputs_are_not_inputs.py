"""No command writes over one of its own input files (issue 25, item 4).

Each refusal comes before any work: exit 2, one ``error:`` line naming the option and both
paths, the input left byte for byte as it was.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS

runner = CliRunner()


@pytest.fixture
def cell(tmp_path: Path) -> Path:
    path = tmp_path / "self.yaml"
    shutil.copyfile(CELLS / "figure-2-1.yaml", path)
    return path


def _refused(args: list[str], option: str, output: str, source: Path) -> None:
    before = source.read_bytes()
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.stdout == ""
    assert result.stderr.splitlines() == [
        f"error: {option} {output!r} is the input file {str(source)!r}; writing it would "
        "destroy the input (choose another file)"
    ]
    assert source.read_bytes() == before


@pytest.mark.parametrize("command", ["optimise", "pareto", "simulate"])
def test_out_may_not_be_the_input_cell(command: str, cell: Path) -> None:
    _refused([command, str(cell), "--out", str(cell)], "--out", str(cell), cell)


def test_another_spelling_or_a_hard_link_of_the_input_is_refused(cell: Path) -> None:
    (cell.parent / "sub").mkdir()
    spelled = str(cell.parent / "sub" / ".." / cell.name)
    _refused(["optimise", str(cell), "--out", spelled], "--out", spelled, cell)
    hard = cell.parent / "hard.yaml"
    os.link(cell, hard)
    _refused(["optimise", str(cell), "--out", str(hard)], "--out", str(hard), cell)


def test_simulate_out_may_not_be_its_schedule(cell: Path, tmp_path: Path) -> None:
    schedule = tmp_path / "schedule.json"
    done = runner.invoke(app, ["optimise", str(cell), "--out", str(schedule), "-q"])
    assert done.exit_code == 0, done.output
    _refused(
        ["simulate", str(cell), "--schedule", str(schedule), "--out", str(schedule)],
        "--out",
        str(schedule),
        schedule,
    )
    assert json.loads(schedule.read_text())["status"] == "optimal"


def test_experiment_out_dir_may_not_hold_an_input_under_an_output_name(tmp_path: Path) -> None:
    """A cell file called ``tables.md`` in the --out-dir would be replaced by the tables."""
    source = tmp_path / "tables.md"
    shutil.copyfile(CELLS / "figure-2-1.yaml", source)
    before = source.read_bytes()
    result = runner.invoke(app, ["experiment", str(source), "--out-dir", str(tmp_path), "-q"])
    assert result.exit_code == 2, result.output
    assert result.stderr.splitlines() == [
        f"error: {source}: is an input file; it is never replaced"
    ]
    assert source.read_bytes() == before

"""``experiment --out-dir``: every table file has its header, rows or not (issue 27, item 2)."""

from __future__ import annotations

import csv
from pathlib import Path

from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import example


def test_a_table_without_rows_still_has_its_header(tmp_path: Path) -> None:
    """Without an estimator, Table 5.3 (estimated profiles) has no rows: its file is the
    header alone, not an empty file."""
    out = tmp_path / "out"
    result = CliRunner().invoke(
        app, ["experiment", str(example("figure-2-1")), "--out-dir", str(out), "-q"]
    )
    assert result.exit_code == 0, result.output
    with (out / "table-5-3.csv").open(newline="") as f:
        assert list(csv.reader(f)) == [
            ["cell", "cycle_time_s", "milp_kJ", "simulated_kJ", "difference_pct"]
        ]
    # the measured-profile table has the same columns, and rows (E1 and E1 relaxed)
    with (out / "table-5-2.csv").open(newline="") as f:
        lines = list(csv.reader(f))
    assert lines[0] == ["cell", "cycle_time_s", "milp_kJ", "simulated_kJ", "difference_pct"]
    assert [line[0] for line in lines[1:]] == ["figure-2-1", "figure-2-1"]

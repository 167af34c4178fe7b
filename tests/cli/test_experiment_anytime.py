"""``robocell experiment --anytime`` (issue 27): the tables, JSON and CSV carry each energy
run's bound and gap; options that do not combine exit 2 before any work."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.studies.experiment import table_columns
from tests.conftest import CELLS

FIGURE = str(CELLS / "figure-2-1.yaml")
runner = CliRunner()


def test_anytime_experiment_writes_bounds_and_gaps(tmp_path: Path) -> None:
    """figure-2-1 with --anytime: the same energies as the exact experiment (relative 1e-6,
    the solvers' gap), each energy run proven optimal with its bound, in the JSON, every
    CSV (its header the anytime columns) and the text, which names T's cycle time basis."""
    exact_dir, anytime_dir = tmp_path / "exact", tmp_path / "anytime"
    picture = tmp_path / "runs.png"
    exact = runner.invoke(app, ["experiment", FIGURE, "--out-dir", str(exact_dir), "-q"])
    anytime = runner.invoke(
        app,
        ["experiment", FIGURE, "--anytime", "--time-limit", "30", "--out-dir", str(anytime_dir),
         "--plot", str(picture)],
        env={"COLUMNS": "300"},
    )  # fmt: skip
    assert exact.exit_code == 0 and anytime.exit_code == 0, anytime.output
    assert picture.read_bytes().startswith(b"\x89PNG")
    assert "cycle time basis: figure-2-1: time optimum 12 s" in anytime.stdout
    assert "anytime, proven optimal" in anytime.stdout
    (reference,) = json.loads((exact_dir / "experiment.json").read_text())
    (doc,) = json.loads((anytime_dir / "experiment.json").read_text())
    assert doc["method"] == "anytime" and doc["cycle_time_basis"] == "time optimum 12 s"
    assert "method" not in reference
    for label in ("E1", "E1_relaxed"):
        run = doc["runs"][label]
        assert run["status"] == "proven optimal" and run["solved"] == "anytime, proven optimal"
        expected = reference["runs"][label]["milp_energy"]
        assert run["milp_energy"] == pytest.approx(expected, rel=1e-6)
        assert run["bound"] == pytest.approx(run["milp_energy"], rel=1e-6)
        assert run["gap_pct"] < 1e-4
    columns = table_columns("anytime")
    for key, name in (("5.1", "table-5-1.csv"), ("5.2", "table-5-2.csv"), ("5.4", "table-5-4.csv")):
        with (anytime_dir / name).open() as f:
            reader = csv.DictReader(f)
            rows = list(reader)
        assert tuple(reader.fieldnames or ()) == columns[key]
        assert rows and all(row[columns[key][-1 if key == "5.1" else -3]] for row in rows)
    with (anytime_dir / "table-5-2.csv").open() as f:
        quality = list(csv.DictReader(f))
    assert [row["solved"] for row in quality] == ["anytime, proven optimal"] * 2
    assert all(float(row["gap_pct"]) < 1e-4 for row in quality)
    with (anytime_dir / "table-5-3.csv").open() as f:  # no E2: the header alone
        assert next(csv.reader(f)) == list(columns["5.3"])
    assert "| bound_kJ | gap_pct | solved |" in (anytime_dir / "tables.md").read_text()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--cycle", "12"], "--cycle applies to the anytime protocol only"),
        (["--anytime", "--energy", "measured+estimator"], "E2 (--energy measured+estimator)"),
        (["--anytime", "--baseline", "solver-first"], "--baseline solver-first does not apply"),
        (["--anytime", "--time-limit", "0"], "--time-limit must be positive"),
        (["--anytime", "--cycle", "-1"], "--cycle must be a positive number of seconds"),
    ],
)
def test_options_that_do_not_combine_exit_2(tmp_path: Path, extra: list[str], message: str) -> None:
    """Refused before any work: nothing written to --out-dir."""
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["experiment", FIGURE, "--out-dir", str(out), *extra], env={"COLUMNS": "300"}
    )
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.stderr.split())
    assert not out.exists()


def test_help_says_the_time_limit_is_each_runs() -> None:
    result = runner.invoke(app, ["experiment", "--help"], env={"COLUMNS": "300"})
    text = " ".join(result.output.split())
    assert "--anytime" in text and "--cycle" in text
    assert "with --anytime of each run" in text

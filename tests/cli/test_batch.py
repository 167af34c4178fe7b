"""`robocell batch` through typer's CliRunner (a local app registering the command)."""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from robocell_cli.cli import batch as batch_cmd
from robocell_cli.studies.batch import ROW_FIELDS
from tests.conftest import example

app = typer.Typer(pretty_exceptions_enable=False)
app.command("batch")(batch_cmd.batch)


@app.command("noop", hidden=True)
def _noop() -> None:
    """Keeps ``batch`` a subcommand (typer runs a lone command without its name)."""


runner = CliRunner()
FIG, TURN = str(example("figure-2-1")), str(example("turntable-handover"))
BOTH = ["batch", FIG, TURN, "--relax", "0", "--relax", "10"]
"""Both example cells at the time optimum and relaxed by 10 %: four jobs."""


@pytest.fixture(scope="module")
def baseline(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The JSON lines of both example cells at the time optimum and relaxed by 10 %."""
    path = tmp_path_factory.mktemp("batch") / "baseline.jsonl"
    result = runner.invoke(app, [*BOTH, "--jsonl", str(path)])
    assert result.exit_code == 0, result.output
    return path


def test_batch_writes_files_and_reports_a_failed_job(tmp_path: Path) -> None:
    missing = tmp_path / "missing.yaml"
    out_csv, out_jsonl = tmp_path / "out" / "rows.csv", tmp_path / "rows.jsonl"
    out_csv.parent.mkdir()  # output directories are not created (docs/reliability.md)
    result = runner.invoke(
        app,
        [
            "batch",
            FIG,
            str(missing),
            TURN,
            "--jobs",
            "2",
            "--csv",
            str(out_csv),
            "--jsonl",
            str(out_jsonl),
        ],
    )
    assert result.exit_code == 1, result.output
    assert f"error: {missing} [energy]: {missing}: no such file" in result.stderr
    assert "2 of 3 job(s) succeeded" in result.output
    assert "robocell batch: 3 job(s)" in result.stdout and "collision-free" in result.stdout
    rows = [json.loads(line) for line in out_jsonl.read_text().splitlines()]
    assert [r["cell"] for r in rows] == [FIG, str(missing), TURN]
    assert [r["status"] for r in rows] == ["optimal", "error", "optimal"]
    assert rows[0]["cycle_time"] == pytest.approx(12.0, abs=1e-6)
    with out_csv.open(newline="") as handle:
        table = list(csv.DictReader(handle))
    assert tuple(table[0]) == ROW_FIELDS and len(table) == 3
    # the CSV rounds to 1e-6 J (studies.batch.CSV_DECIMALS), the JSON lines keep every digit
    assert float(table[2]["energy_evaluated"]) == pytest.approx(
        rows[2]["energy_evaluated"], abs=5e-7
    )


def test_expect_passes_against_its_own_output(baseline: Path) -> None:
    result = runner.invoke(app, [*BOTH, "--expect", str(baseline)])
    assert result.exit_code == 0, result.output
    assert f"4 of 4 job(s) succeeded; matches {baseline} within 1 %" in result.stdout


def _changed(baseline: Path, tmp_path: Path, factor: float) -> Path:
    rows = [json.loads(line) for line in baseline.read_text().splitlines()]
    rows[3]["energy_evaluated"] *= factor
    path = tmp_path / "changed.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return path


def test_expect_fails_beyond_the_tolerance(baseline: Path, tmp_path: Path) -> None:
    changed = _changed(baseline, tmp_path, 1.03)
    args = [*BOTH, "--expect", str(changed)]
    result = runner.invoke(app, args)
    assert result.exit_code == 1, result.output
    old = json.loads(changed.read_text().splitlines()[3])["energy_evaluated"]
    new = json.loads(baseline.read_text().splitlines()[3])["energy_evaluated"]
    (line,) = [x for x in result.stderr.splitlines() if x.startswith("regression:")]
    assert line.startswith(f"regression: {TURN} [energy relax=10%]: energy (energy_evaluated)")
    assert f"{new:.10g} J" in line and f"{old:.10g} J" in line
    assert "1 difference(s)" in result.stdout
    # the same change passes a wider tolerance
    assert runner.invoke(app, [*args, "--tolerance", "5"]).exit_code == 0


def test_expect_passes_within_the_tolerance(baseline: Path, tmp_path: Path) -> None:
    changed = _changed(baseline, tmp_path, 1.005)
    result = runner.invoke(app, [*BOTH, "--expect", str(changed)])
    assert result.exit_code == 0, result.output
    strict = runner.invoke(app, [*BOTH, "--expect", str(changed), "--tolerance", "0.1"])
    assert strict.exit_code == 1


def test_expect_reports_a_missing_job(baseline: Path) -> None:
    result = runner.invoke(app, ["batch", FIG, "--relax", "0", "--expect", str(baseline)])
    assert result.exit_code == 1
    assert f"regression: {TURN} [energy relax=10%]: in the baseline but not in this run" in (
        result.stderr
    )
    assert f"{FIG} [energy relax=10%]" in result.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--jobs", "0"], "--jobs must be at least 1"),
        (["--tolerance", "2"], "--tolerance applies with --expect only"),
        (["--objective", "time", "--cycle", "14"], "apply to --objective energy only"),
        (
            ["--objective", "cost"],
            "'--objective': Value error, 'cost' is not one of 'energy', 'time'",
        ),
        (["--cycle", "-1"], "--cycle must be a positive"),
        (["--relax", "-5"], "--relax must be a non-negative"),
        (["--solver", "gurobi"], "Invalid value for '--solver': Value error, 'gurobi' is not one"),
        (["--time-limit", "0"], "--time-limit must be positive"),
        (["--jobs", "2", "--scheduler", "tcp://127.0.0.1:8786"], "--jobs or --scheduler"),
        (["--cycle", "14", "--cycle", "14"], "job given twice"),
        (["--expect", "/nonexistent/base.jsonl"], "base.jsonl: no such file"),
    ],
)
def test_bad_options_exit_2(args: list[str], message: str) -> None:
    # wide: typer's panel does not wrap the choice messages
    result = runner.invoke(app, ["batch", FIG, *args], env={"COLUMNS": "300"})
    assert result.exit_code == 2, result.output
    assert message in result.stderr


def test_scheduler_without_dask_exits_2_with_the_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    result = runner.invoke(app, ["batch", FIG, "--scheduler", "tcp://127.0.0.1:8786"])
    assert result.exit_code == 2
    assert "pip install 'robocell[dask]'" in result.stderr


def test_progress_bar_when_interactive(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr(batch_cmd, "is_interactive", lambda: True)
    result = runner.invoke(app, ["batch", FIG, str(tmp_path / "none.yaml"), "--jobs", "2"])
    assert result.exit_code == 1, result.output
    assert "1 of 2 job(s) succeeded" in result.stdout


@pytest.mark.parametrize(
    ("change", "column"),
    [({"energy_evaluated": float("nan")}, "energy_evaluated"), ({"status": None}, "status")],
)
def test_expect_refuses_a_malformed_baseline_naming_file_and_line(
    baseline: Path, tmp_path: Path, change: dict[str, object], column: str
) -> None:
    rows = [json.loads(line) for line in baseline.read_text().splitlines()]
    rows[2].update(change)
    if change.get("status", "") is None:
        del rows[2]["status"]
    bad = tmp_path / "bad.jsonl"
    bad.write_text("".join(json.dumps(r) + "\n" for r in rows))
    result = runner.invoke(app, [*BOTH, "--expect", str(bad)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and result.stdout == ""
    (line,) = result.stderr.splitlines()
    assert line.startswith(f"error: {bad}:3: {column}: not a result row: "), line


@pytest.mark.parametrize("option", ["--csv", "--jsonl"])
def test_an_output_that_is_an_input_is_refused(option: str, tmp_path: Path) -> None:
    cell = tmp_path / "x.yaml"
    text = Path(FIG).read_text()
    cell.write_text(text)
    for given in (str(cell), str(tmp_path / "." / "x.yaml")):
        result = runner.invoke(app, ["batch", str(cell), option, given])
        assert result.exit_code == 2, result.output
        (line,) = result.stderr.splitlines()
        assert line == (
            f"error: {option} {given!r} is the input file {str(cell)!r}; writing it would "
            "destroy the input (choose another file)"
        )
    assert cell.read_text() == text


def test_an_output_that_is_the_baseline_or_a_hard_link_is_refused(
    baseline: Path, tmp_path: Path
) -> None:
    result = runner.invoke(app, [*BOTH, "--expect", str(baseline), "--jsonl", str(baseline)])
    assert result.exit_code == 2 and "is the input file" in result.stderr
    cell, linked = tmp_path / "x.yaml", tmp_path / "linked.yaml"
    cell.write_text(Path(FIG).read_text())
    linked.hardlink_to(cell)
    result = runner.invoke(app, ["batch", str(cell), "--csv", str(linked)])
    assert result.exit_code == 2 and f"is the input file {str(cell)!r}" in result.stderr


def test_two_outputs_naming_one_file_are_refused(tmp_path: Path) -> None:
    out = tmp_path / "rows"
    result = runner.invoke(app, ["batch", FIG, "--csv", str(out), "--jsonl", str(out)])
    assert result.exit_code == 2
    assert result.stderr.strip() == f"error: --csv and --jsonl name the same file {str(out)!r}"


def test_anytime_jobs_match_the_loop_s_and_are_labelled(tmp_path: Path) -> None:
    """``batch --anytime``: each energy job by the anytime solve, its row labelled
    ``(anytime)``; on figure-2-1 and body-welding at 10 % over the time optimum both are
    proven optimal at the loop's energies (relative 1e-6, the solvers' gap)."""
    cells = [str(example("figure-2-1")), str(example("body-welding"))]
    rows = {}
    for extra in ([], ["--anytime", "--time-limit", "30"]):
        out = tmp_path / f"rows{len(extra)}.jsonl"
        result = CliRunner().invoke(
            app, ["batch", *cells, "--relax", "10", "--jsonl", str(out), "-q", *extra]
        )
        assert result.exit_code == 0, result.output
        rows[bool(extra)] = [json.loads(line) for line in out.read_text().splitlines()]
    for loop, anytime in zip(rows[False], rows[True], strict=True):
        assert anytime["job"] == loop["job"] + " (anytime)" == "energy relax=10% (anytime)"
        assert anytime["stopped"] == "proven optimal" and loop["stopped"] == "collision-free"
        assert anytime["energy_milp"] == pytest.approx(loop["energy_milp"], rel=1e-6)
        assert anytime["error"] is None


def test_anytime_time_jobs_are_refused() -> None:
    result = CliRunner().invoke(
        app, ["batch", str(example("figure-2-1")), "--anytime", "--objective", "time"]
    )
    assert result.exit_code == 2
    assert "--objective time does not apply to it" in result.stderr

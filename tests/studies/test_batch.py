"""Batch runs: jobs, rows, parallel = sequential, error rows, baseline comparison, Dask."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import pytest

from robocell_cli.cell.load import InputError
from robocell_cli.studies.batch import (
    ROW_FIELDS,
    BatchError,
    Job,
    Row,
    compare,
    failed,
    make_jobs,
    read_rows,
    run_batch,
    run_job,
    to_csv,
    to_jsonl,
)
from robocell_cli.studies.batch_dask import run_batch_dask
from tests.conftest import example

CELLS = [str(example("figure-2-1")), str(example("turntable-handover"))]


def _stable(rows: list[Row]) -> list[dict[str, Any]]:
    """Rows without the one column that varies between runs."""
    return [{k: v for k, v in row.items() if k != "solve_seconds"} for row in rows]


@pytest.fixture(scope="module")
def sequential() -> list[Row]:
    """Both example cells at the time optimum and relaxed by 10 %, one after the other."""
    return run_batch(make_jobs(CELLS, relaxes=[0.0, 10.0]), 1)


def test_make_jobs_labels_and_order() -> None:
    jobs = make_jobs(["a.yaml", "b.yaml"], cycles=[14.0, 12.5], relaxes=[10.0])
    assert [j.key for j in jobs] == [
        ("a.yaml", "energy cycle=14s"),
        ("a.yaml", "energy cycle=12.5s"),
        ("a.yaml", "energy relax=10%"),
        ("b.yaml", "energy cycle=14s"),
        ("b.yaml", "energy cycle=12.5s"),
        ("b.yaml", "energy relax=10%"),
    ]
    assert [j.label for j in make_jobs(["a.yaml"])] == ["energy"]
    assert [j.label for j in make_jobs(["a.yaml"], objective="time")] == ["time"]
    assert Job("a.yaml", cycle=0.1 + 0.2).label == "energy cycle=0.30000000000000004s"


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"cells": ["a.yaml", "a.yaml"]}, "job given twice: a.yaml [energy]"),
        ({"cycles": [14.0, 14.0]}, "job given twice"),
        ({"cycles": [0.0]}, "cycle must be a positive"),
        ({"cycles": [float("nan")]}, "cycle must be a positive"),
        ({"relaxes": [-1.0]}, "relax must be a non-negative"),
        ({"objective": "time", "cycles": [14.0]}, "apply to objective energy only"),
        ({"objective": "cost"}, "objective must be energy or time"),
        ({"time_limit": 0.0}, "time_limit must be positive"),
        ({"cells": []}, "no cell files"),
    ],
)
def test_make_jobs_rejects(kwargs: dict[str, Any], message: str) -> None:
    kwargs.setdefault("cells", ["a.yaml"])
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        make_jobs(**kwargs)


def test_row_of_the_running_example() -> None:
    row = run_job(Job(CELLS[0]))
    assert tuple(row) == ROW_FIELDS
    assert row["job"] == "energy" and row["objective"] == "energy"
    assert (row["status"], row["stopped"], row["error"]) == ("optimal", "collision-free", None)
    assert row["cycle_time"] == pytest.approx(12.0, abs=1e-6)  # hand-derived, test_time.py
    assert row["energy_milp"] <= row["energy_evaluated"]
    assert row["energy_simulated"] > 0 and row["iterations"] >= 2
    assert not failed(row)
    timed = run_job(Job(CELLS[0], objective="time"))
    assert timed["cycle_time"] == pytest.approx(12.0, abs=1e-6) and timed["energy_milp"] is None


@pytest.mark.slow
def test_parallel_rows_equal_sequential_rows(sequential: list[Row]) -> None:
    finished: list[Row] = []
    parallel = run_batch(make_jobs(CELLS, relaxes=[0.0, 10.0]), 2, finished.append)
    assert _stable(parallel) == _stable(sequential)
    assert sorted(map(str, _stable(finished))) == sorted(map(str, _stable(parallel)))
    assert [r["cell"] for r in parallel] == [CELLS[0], CELLS[0], CELLS[1], CELLS[1]]
    assert not any(failed(r) for r in parallel)
    assert parallel[0]["cycle_time"] == pytest.approx(12.0, abs=1e-6)
    assert parallel[1]["cycle_time"] == pytest.approx(13.2, abs=1e-6)


def _no_energy(tmp_path: Path) -> Path:
    """Figure 2.1 with C2's energy profile removed (docs/cell-format.md's example)."""
    text = example("figure-2-1").read_text()
    text = text.replace("        energy_profile: {-1: 27000.0, 0: 300.0, 1: 450.0}\n", "")
    path = tmp_path / "noenergy.yaml"
    path.write_text(text)
    return path


@pytest.mark.slow
def test_bad_jobs_give_error_rows_and_the_others_succeed(tmp_path: Path) -> None:
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: [unclosed\n")
    missing = tmp_path / "missing.yaml"
    cells = [CELLS[0], str(missing), str(broken), str(_no_energy(tmp_path)), CELLS[1]]
    rows = run_batch(make_jobs(cells, cycles=[25.0, 11.0]), 2)
    assert len(rows) == 10
    by_key = {(r["cell"], r["job"]): r for r in rows}
    for cell in CELLS:
        assert by_key[cell, "energy cycle=25s"]["error"] is None
    fig_11 = by_key[CELLS[0], "energy cycle=11s"]
    assert fig_11["status"] == "infeasible" and failed(fig_11)
    assert "shortest feasible cycle time is 12 s" in fig_11["error"]
    gone = by_key[str(missing), "energy cycle=25s"]
    assert gone["status"] == "error" and gone["error"] == f"{missing}: no such file"
    assert gone["stopped"] is None and gone["energy_evaluated"] is None
    assert "malformed YAML" in by_key[str(broken), "energy cycle=25s"]["error"]
    no_energy = by_key[str(tmp_path / "noenergy.yaml"), "energy cycle=25s"]
    assert no_energy["status"] == "error" and "energy data" in no_energy["error"]
    assert "C2" in no_energy["error"]


def crash_on_missing(job: Job) -> Row:
    """A worker whose process dies on jobs of missing files (module level: importable)."""
    if not Path(job.cell).exists():
        os._exit(3)
    return run_job(job)


@pytest.mark.slow
def test_a_dying_worker_does_not_stop_the_batch(tmp_path: Path) -> None:
    cells = [CELLS[0], str(tmp_path / "missing.yaml"), CELLS[1]]
    rows = run_batch(make_jobs(cells), 2, worker=crash_on_missing)
    assert [r["error"] is None for r in rows] == [True, False, True]
    assert "worker process died" in rows[1]["error"]


def test_files_round_trip(sequential: list[Row], tmp_path: Path) -> None:
    path = tmp_path / "rows.jsonl"
    path.write_text(to_jsonl(sequential))
    assert read_rows(path) == sequential
    table = list(csv.DictReader(io.StringIO(to_csv(sequential))))
    assert tuple(table[0]) == ROW_FIELDS
    # the CSV rounds to 1e-6 J (CSV_DECIMALS), the JSON lines keep every digit
    assert float(table[0]["energy_evaluated"]) == pytest.approx(
        sequential[0]["energy_evaluated"], abs=5e-7
    )
    assert table[0]["error"] == ""


def test_the_csv_rounds_off_arithmetic_noise_and_the_json_lines_do_not() -> None:
    row: Row = {
        "cell": "c.yaml",
        "job": "energy",
        "status": "optimal",
        "cycle_time": 12 * 1.1,  # 13.200000000000001 in floating point
        "energy_evaluated": 54416.675000000003,
        "energy_simulated": 1234.56789012345,
        "energy_milp": -1e-12,
        "solve_seconds": 0.1234567891,
        "iterations": 3,
    }
    (line,) = csv.DictReader(io.StringIO(to_csv([row])))
    assert line["cycle_time"] == "13.2"
    assert line["energy_evaluated"] == "54416.675"
    assert line["energy_simulated"] == "1234.56789"
    assert line["energy_milp"] == "0.0"  # rounded to zero: no sign
    assert line["solve_seconds"] == "0.123457"
    assert line["iterations"] == "3"
    assert json.loads(to_jsonl([row]))["cycle_time"] == 12 * 1.1 != 13.2


def test_read_rows_rejects_bad_files(tmp_path: Path) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"cell": "a", "job": "energy", "status": "optimal"}\n{oops\n')
    with pytest.raises(InputError, match=r"bad.jsonl:2:2: malformed JSON"):
        read_rows(bad)
    bad.write_text('{"cell": "a"}\n')
    with pytest.raises(InputError, match="not a result row"):
        read_rows(bad)
    with pytest.raises(InputError, match="no such file"):
        read_rows(tmp_path / "none.jsonl")


@pytest.mark.parametrize(
    ("change", "column", "message"),
    [
        ({"energy_evaluated": "abc"}, "energy_evaluated", "Input should be a valid number"),
        ({"energy_evaluated": float("nan")}, "energy_evaluated", "should be a finite number"),
        ({"cycle_time": float("inf")}, "cycle_time", "should be a finite number"),
        ({"status": None}, "status", "Input should be a valid string"),
        ({"iterations": 2.5}, "iterations", "Input should be a valid integer"),
        ({"energy_evaluted": 1.0}, "energy_evaluted", "unknown key"),
    ],
)
def test_read_rows_refuses_a_malformed_row_at_its_line(
    change: dict[str, Any], column: str, message: str, tmp_path: Path
) -> None:
    good = {"cell": "a.yaml", "job": "energy", "status": "optimal", "energy_evaluated": 1.0}
    bad = tmp_path / "base.jsonl"
    # json.dumps writes NaN and Infinity, as a hand-edited baseline may hold them
    bad.write_text(json.dumps(good) + "\n\n" + json.dumps({**good, **change}) + "\n")
    with pytest.raises(InputError) as info:
        read_rows(bad)
    (problem,) = info.value.problems
    assert (problem.file, problem.line, problem.path) == (str(bad), 3, column)
    assert message in problem.message


def test_read_rows_refuses_a_row_without_status(tmp_path: Path) -> None:
    bad = tmp_path / "base.jsonl"
    bad.write_text('{"cell": "a.yaml", "job": "energy", "energy_evaluated": 1.0}\n')
    with pytest.raises(InputError) as info:
        read_rows(bad)
    (problem,) = info.value.problems
    assert (problem.line, problem.path, problem.message) == (
        1,
        "status",
        "not a result row: required key is missing",
    )


def test_compare_never_matches_a_nan(sequential: list[Row]) -> None:
    for nan_side in ("baseline", "run", "both"):
        changed = [dict(r) for r in sequential]
        changed[0]["energy_evaluated"] = math.nan
        run, baseline = {
            "baseline": (sequential, changed),
            "run": (changed, sequential),
            "both": (changed, changed),
        }[nan_side]
        (message,) = compare(run, baseline, 1.0)
        assert "energy (energy_evaluated)" in message and "nan J" in message, nan_side


def _scaled(
    rows: list[Row], index: int, factor: float, column: str = "energy_evaluated"
) -> list[Row]:
    changed = [dict(r) for r in rows]
    changed[index][column] *= factor
    return changed


def test_compare_with_itself_and_within_tolerance(sequential: list[Row]) -> None:
    assert compare(sequential, sequential, 0.0) == []
    assert compare(sequential, _scaled(sequential, 2, 1.009), 1.0) == []
    assert compare(sequential, _scaled(sequential, 2, 0.991), 1.0) == []


def test_compare_reports_energy_beyond_tolerance(sequential: list[Row]) -> None:
    baseline = _scaled(sequential, 2, 1.02)
    (message,) = compare(sequential, baseline, 1.0)
    row, old = sequential[2], baseline[2]
    assert message.startswith(f"{row['cell']} [energy relax=0%]: energy (energy_evaluated) ")
    assert f"{row['energy_evaluated']:.10g} J" in message
    assert f"{old['energy_evaluated']:.10g} J" in message
    assert "-1.961 %" in message and "(tolerance 1 %)" in message
    assert compare(sequential, baseline, 2.5) == []


def test_compare_reports_missing_jobs_and_status_changes(sequential: list[Row]) -> None:
    baseline = [dict(r) for r in sequential[1:]]
    baseline[0]["status"] = "feasible"
    extra = dict(sequential[0], cell="gone.yaml")
    problems = compare(sequential, [*baseline, extra], 1.0)
    assert problems == [
        f"{CELLS[0]} [energy relax=0%]: not in the baseline",
        f"{CELLS[0]} [energy relax=10%]: status changed from 'feasible' to 'optimal'",
        "gone.yaml [energy relax=0%]: in the baseline but not in this run",
    ]


def test_compare_time_objective_uses_cycle_time() -> None:
    rows = run_batch(make_jobs([CELLS[0]], objective="time"), 1)
    (message,) = compare(rows, _scaled(rows, 0, 1.05, "cycle_time"), 1.0)
    assert "cycle time (cycle_time) 12 s differs from the baseline 12.6 s" in message
    assert compare(rows, _scaled(rows, 0, 5.0, "energy_evaluated"), 1.0) == []


def test_compare_failed_job_against_success(sequential: list[Row]) -> None:
    run = [dict(sequential[0], status="error", stopped=None, energy_evaluated=None, error="x")]
    problems = compare(run, sequential[:1], 1.0)
    assert problems[0].endswith("status changed from 'optimal' to 'error'")
    assert problems[-1].endswith(
        f"energy (energy_evaluated) is none, the baseline "
        f"{sequential[0]['energy_evaluated']:.10g} J"
    )


def test_dask_missing_is_a_batch_error(monkeypatch: pytest.MonkeyPatch) -> None:
    """The library says what is missing; the install hint is the CLI's (tests/cli)."""
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(BatchError, match=r"^dask\.distributed is not installed"):
        run_batch_dask(make_jobs([CELLS[0]]), "tcp://127.0.0.1:8786")


@pytest.mark.slow
def test_dask_rows_equal_local_rows(sequential: list[Row], tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    jobs = [*make_jobs(CELLS, relaxes=[0.0, 10.0]), *make_jobs([str(tmp_path / "none.yaml")])]
    local = [*sequential, run_job(jobs[-1])]
    finished: list[Row] = []
    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster:
        rows = run_batch_dask(jobs, cluster.scheduler_address, finished.append)
    assert _stable(rows) == _stable(local)
    assert len(finished) == len(jobs)

"""``optimise --keep-interrupted``: Ctrl-C or SIGTERM during a solve writes the best schedule
so far, with status ``interrupted``, and still exits 130 or 143 (issue 14: "outputs
untouched (or, with an explicit option, the best schedule so far written with status
interrupted)").

The solve is the cell's own MILP with a market split block added (``hard-cell`` backend,
tests/signals/helpers.py): SCIP finds schedules of the cell at once and never proves one
optimal.  The signal is sent once the backend reports a solution, so the test does not
depend on the machine's speed; the waits are those of tests/signals/test_signals.py.
"""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import ROOT
from tests.signals.helpers import INTERRUPT_EXITS
from tests.signals.test_signals import END_TIMEOUT_S, START_TIMEOUT_S, _cli, _wait_for

pytestmark = pytest.mark.skipif(os.name != "posix", reason="POSIX signals")

FIGURE = ROOT / "cells" / "figure-2-1.yaml"


def _interrupt(tmp_path: Path, signum: int, *extra: str) -> tuple[int, str, str]:
    proc = _cli(
        tmp_path,
        "optimise",
        str(FIGURE),
        "--solver",
        "hard-cell",
        # every declared zone in the MILP: its solutions are collision-free from the start
        "--cuts",
        "all",
        "--cycle",
        "14",
        "--time-limit",
        "300",
        *extra,
    )
    try:
        _wait_for(lambda: (tmp_path / "incumbent").exists(), START_TIMEOUT_S, "a solution")
        proc.send_signal(signum)
        stdout, stderr = proc.communicate(timeout=END_TIMEOUT_S)
    finally:
        proc.kill()
    return proc.returncode, stdout, stderr


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_keep_interrupted_writes_the_best_schedule_so_far(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    out = tmp_path / "out.json"
    out.write_text("previous result\n")
    returncode, stdout, stderr = _interrupt(
        tmp_path, signum, "--keep-interrupted", "--out", str(out), "--json", "-q"
    )
    assert returncode == code, stderr
    assert stderr.splitlines() == [
        "stopped: interrupted; the best schedule so far is reported (checked, not proven "
        f"optimal, not simulated) and written to {out}",
        line,
    ]
    document = json.loads(out.read_text())
    assert json.loads(stdout) == document
    assert document["stopped"] == "interrupted"
    assert document["status"] == "feasible"  # not proven optimal
    assert document["cycle_time"] == pytest.approx(14.0, abs=1e-6)
    assert document["check"]["ok"] is True
    # an incumbent's objective is not the linearised energy of its schedule: not stated
    assert document["energy"]["milp"] is None
    assert document["energy"]["simulated"] is None
    # the independent checker: every declared zone and every stated figure
    checked = CliRunner().invoke(app, ["check", str(FIGURE), str(out)])
    assert checked.exit_code == 0, checked.output
    assert "feasible for 'figure-2-1'" in checked.stdout


def test_without_the_option_the_outputs_stay_untouched(tmp_path: Path) -> None:
    """The default is unchanged by the option's existence: exit 130, one line, no file."""
    out = tmp_path / "out.json"
    returncode, stdout, stderr = _interrupt(tmp_path, signal.SIGINT, "--out", str(out))
    assert returncode == 130, stderr
    assert stderr.splitlines() == ["error: interrupted by Ctrl-C (SIGINT)"]
    assert stdout == ""
    assert not out.exists()


def test_keep_interrupted_before_any_schedule_writes_nothing(tmp_path: Path) -> None:
    """The ``hard`` backend solves a market split instead of the cell's MILP: nothing of
    it is a schedule of the cell, so nothing is written."""
    out = tmp_path / "out.json"
    out.write_text("previous result\n")
    proc = _cli(
        tmp_path,
        "optimise",
        str(FIGURE),
        "--solver",
        "hard",
        "--time-limit",
        "300",
        "--keep-interrupted",
        "--out",
        str(out),
    )
    try:
        _wait_for(lambda: (tmp_path / "solving").exists(), START_TIMEOUT_S, "the solve")
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=END_TIMEOUT_S)
    finally:
        proc.kill()
    assert proc.returncode == 130, stderr
    assert stderr.splitlines() == [
        "stopped: interrupted before any schedule that passes the checker: nothing written",
        "error: interrupted by Ctrl-C (SIGINT)",
    ]
    assert stdout == ""
    assert out.read_text() == "previous result\n"

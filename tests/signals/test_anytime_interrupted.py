"""``optimise --anytime`` on Ctrl-C or SIGTERM: one rule for both signals in every phase.

Every phase stops promptly (the time optimum's solves included), the exit code is 130 or
143, ``--out`` is left untouched unless ``--keep-interrupted`` is given and a schedule
exists, and stderr states a write only when one happened (issue 25).

The run is held in one phase by a backend that solves a market split there instead of the
phase's MILPs, stopped only by the run's interrupt (``hard-time``, ``hard-search``:
tests/signals/helpers.py), and the signal is sent once that backend's marker file says the
phase has begun, so the tests do not depend on the machine's speed.  Before the fix the
time optimum's solves did not see the interrupt: Ctrl-C waited for them (up to the time
MILP's share of the limit, 120 s here) and then replaced ``--out`` with a ``no_solution``
document.
"""

from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import ROOT
from tests.signals.helpers import INTERRUPT_EXITS
from tests.signals.test_signals import END_TIMEOUT_S, START_TIMEOUT_S, _cli, _wait_for

pytestmark = pytest.mark.skipif(os.name != "posix", reason="POSIX signals")

FIGURE = ROOT / "cells" / "figure-2-1.yaml"

STOP_BOUND_S = 5.0
"""How long the stop may take here: within a second on an idle machine (a solve stops
about 60 ms after its interrupt, and nothing else is left to do); a margin for a loaded
2-core machine."""

PREVIOUS = "previous result\n"


def _interrupt_anytime(
    tmp_path: Path, backend: str, signum: int, *extra: str
) -> tuple[int, str, str, float]:
    """Run ``optimise FIGURE --anytime --solver BACKEND EXTRA``, send ``signum`` once the
    backend's phase has begun; (exit code, stdout, stderr without its progress lines,
    seconds from signal to exit)."""
    phase = backend.removeprefix("hard-")
    proc = _cli(
        tmp_path,
        "optimise",
        str(FIGURE),
        "--anytime",
        "--solver",
        backend,
        "--time-limit",
        "300",
        *extra,
    )
    try:
        _wait_for(lambda: (tmp_path / phase).exists(), START_TIMEOUT_S, f"the {phase} phase")
        sent = time.monotonic()
        proc.send_signal(signum)
        stdout, stderr = proc.communicate(timeout=END_TIMEOUT_S)
        took = time.monotonic() - sent
    finally:
        proc.kill()
    # the progress lines a log gets every few seconds (stderr is no terminal here) are not
    # what these tests are about
    said = "".join(f"{line}\n" for line in stderr.splitlines() if not line.startswith("[figure"))
    return proc.returncode, stdout, said, took


def _interrupt_leaving_out(
    tmp_path: Path, backend: str, signum: int, code: int, *extra: str
) -> list[str]:
    """:func:`_interrupt_anytime` with ``--out`` over a previous result: the exit code is
    ``code``, nothing is on stdout, ``--out`` keeps the previous result and the stop took
    less than :data:`STOP_BOUND_S`; the lines on stderr."""
    out = tmp_path / "out.json"
    out.write_text(PREVIOUS)
    returncode, stdout, stderr, took = _interrupt_anytime(
        tmp_path, backend, signum, *extra, "--out", str(out)
    )
    assert returncode == code, stderr
    assert stdout == ""
    assert out.read_text() == PREVIOUS
    assert took < STOP_BOUND_S, took
    return stderr.splitlines()


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_a_signal_in_the_time_optimum_stops_at_once_and_leaves_out_untouched(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    assert _interrupt_leaving_out(tmp_path, "hard-time", signum, code) == [line]


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_keep_interrupted_in_the_time_optimum_writes_nothing_and_says_so(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    """No schedule exists before the time optimum: nothing to keep, and no claim of one."""
    said = _interrupt_leaving_out(
        tmp_path, "hard-time", signum, code, "--keep-interrupted", "--json"
    )
    assert said == [
        "stopped: interrupted before any schedule that passes the checker: nothing written",
        line,
    ]


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_a_signal_in_the_search_with_cycle_exits_130_or_143_and_leaves_out_untouched(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    """With ``--cycle`` the run is past its first schedule (the search): Ctrl-C exited 0
    and wrote the best schedule before, SIGTERM 143 without writing it."""
    said = _interrupt_leaving_out(tmp_path, "hard-search", signum, code, "--cycle", "14")
    assert said == [line]


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_keep_interrupted_in_the_search_writes_the_best_schedule_so_far(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    out = tmp_path / "out.json"
    out.write_text(PREVIOUS)
    returncode, stdout, stderr, _ = _interrupt_anytime(
        tmp_path,
        "hard-search",
        signum,
        "--cycle",
        "14",
        "--keep-interrupted",
        "--out",
        str(out),
        "--json",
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
    assert document["status"] == "feasible"  # the search was cut short: not proven
    assert document["cycle_time"] == pytest.approx(14.0, abs=1e-6)
    assert document["energy"]["simulated"] is None  # a stop does not wait for a simulation
    # the independent checker: every declared zone and every stated figure
    checked = CliRunner().invoke(app, ["check", str(FIGURE), str(out)])
    assert checked.exit_code == 0, checked.output
    assert "feasible for 'figure-2-1'" in checked.stdout


@pytest.mark.slow
@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_a_signal_in_the_time_optimum_of_a_generated_12_robot_cell_stops_at_once(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    """The issue's case, with SCIP on the real MILPs: ``robocell generate --robots 12
    --seed 1``, whose time optimum over every alternative is two solves, the second (the
    fastest movements at the optimal cycle time) 48 s on an idle machine.  Ctrl-C during it
    took 52-60 s to stop and then wrote a ``no_solution`` document over ``--out``."""
    generated = CliRunner().invoke(
        app, ["generate", "--robots", "12", "--seed", "1", "--out", str(tmp_path)]
    )
    assert generated.exit_code == 0, generated.output
    out = tmp_path / "out.json"
    out.write_text(PREVIOUS)
    proc = _cli(
        tmp_path,
        "optimise",
        str(tmp_path / "generated-R12-1.yaml"),
        "--anytime",
        "--solver",
        "marking",
        "--time-limit",
        "300",
        "--out",
        str(out),
    )
    try:
        second = tmp_path / "time-2"
        _wait_for(second.exists, START_TIMEOUT_S, "the second time MILP")
        sent = time.monotonic()
        proc.send_signal(signum)
        stdout, stderr = proc.communicate(timeout=END_TIMEOUT_S)
        took = time.monotonic() - sent
    finally:
        proc.kill()
    assert proc.returncode == code, stderr
    said = [text for text in stderr.splitlines() if not text.startswith("[generated")]
    assert said == [line]  # progress lines aside
    assert stdout == ""
    assert out.read_text() == PREVIOUS
    assert took < STOP_BOUND_S, took


def test_the_signal_handlers_are_restored_after_the_run() -> None:
    """The anytime run's handlers are its own: afterwards Ctrl-C and SIGTERM reach the
    program's handlers again (the CLI's, which end a simulation with 130 or 143)."""
    from robocell_cli.cell.graph import build_graph
    from robocell_cli.cell.load import load_cell
    from robocell_cli.solve.anytime import AnytimeOptions, optimise_anytime

    def mine(signum: int, frame: object) -> None:
        raise AssertionError("not called")

    before = {s: signal.signal(s, mine) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        result = optimise_anytime(
            build_graph(load_cell(FIGURE)), 14.0, None, AnytimeOptions(time_limit=30.0)
        )
        assert result.stop_signal is None
        assert signal.getsignal(signal.SIGINT) is mine
        assert signal.getsignal(signal.SIGTERM) is mine
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)

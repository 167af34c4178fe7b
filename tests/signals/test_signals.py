"""Ctrl-C and SIGTERM: solvers stop, children end with the parent, outputs stay untouched.

These tests start real processes and send real signals.  Every wait is generous (a loaded
2-core machine): a process gets up to 60 s to start and 15 s to end after the signal; the
time a stop takes is asserted only where the guarantee is stated (the solver: within 1 s of
the interrupt, asserted with a margin for a loaded machine, 3 s).
"""

from __future__ import annotations

import _thread
import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from robocell_cli.milp.backends import (
    SolveInterrupted,
    SolveOptions,
    get_backend,
    solves_running,
)
from robocell_cli.milp.result import SolveStatus
from tests.conftest import ROOT
from tests.milp.hard import market_split
from tests.signals.helpers import INTERRUPT_EXITS, PARENT_SIMULATOR, SLEEPY_SIMULATOR

pytestmark = pytest.mark.skipif(os.name != "posix", reason="POSIX signals")

START_TIMEOUT_S = 60.0
END_TIMEOUT_S = 15.0


def _wait_for(predicate: object, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():  # type: ignore[operator]
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie (exited, not yet reaped by its parent) counts as ended
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


# HiGHS ignores the interrupter: the CLI leaves it after 0.5 s, the test waits for it (slow)
@pytest.mark.parametrize("solver", ["scip", pytest.param("highs", marks=pytest.mark.slow)])
def test_solver_stops_within_a_second_of_the_interrupt(solver: str) -> None:
    """Ctrl-C (KeyboardInterrupt in the main thread) during a solve that would run for
    minutes: SolveInterrupted, and the solve returns within 1 s (3 s allowed here)."""
    backend = get_backend(solver)
    sent: list[float] = []

    def interrupt() -> None:
        sent.append(time.perf_counter())
        _thread.interrupt_main()

    timer = threading.Timer(1.5, interrupt)
    timer.start()
    try:
        with pytest.raises(SolveInterrupted) as info:
            # HiGHS ignores the interrupter and is left running until its time limit: keep
            # that short, and wait for it below, so that it does not load later tests
            backend.solve(market_split(), SolveOptions(time_limit=8.0))
    finally:
        timer.cancel()
    stopped_after = time.perf_counter() - sent[0]
    _wait_for(lambda: not solves_running(), 60.0, "the solver thread to end")
    assert stopped_after < 3.0, stopped_after
    assert info.value.result.status in (SolveStatus.FEASIBLE, SolveStatus.NO_SOLUTION)


def test_solver_output_is_silenced_at_the_descriptor_level(tmp_path: Path) -> None:
    """Whatever a solver library writes to descriptors 1 and 2 during a solve is dropped,
    and the descriptors work again afterwards."""
    script = tmp_path / "noisy.py"
    script.write_text(
        "import os\n"
        "from ortools.math_opt.python import mathopt\n"
        "from robocell_cli.milp import backends\n"
        "from robocell_cli.milp.model import LinearModel\n"
        "real = mathopt.solve\n"
        "def noisy(*args, **kwargs):\n"
        "    os.write(1, b'NOISE-OUT\\n'); os.write(2, b'NOISE-ERR\\n')\n"
        "    return real(*args, **kwargs)\n"
        "mathopt.solve = noisy\n"
        "m = LinearModel('tiny'); x = m.add_var('x', 0, 3, integer=True)\n"
        "m.set_objective(x, 'max')\n"
        "r = backends.get_backend('highs').solve(m, backends.SolveOptions())\n"
        "print('objective', r.objective, flush=True)\n"
        "os.write(2, b'after\\n')\n"
    )
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=120, cwd=ROOT
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == "objective 3.0\n"
    assert done.stderr == "after\n"


def _cli(tmp_path: Path, *argv: str) -> subprocess.Popen[str]:
    env = {**os.environ, "ROBOCELL_TEST_DIR": str(tmp_path), "PYTHONPATH": str(ROOT)}
    return subprocess.Popen(
        [sys.executable, "-m", "tests.signals.helpers", "cli", *argv],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_optimise_interrupted_exits_with_one_line_and_leaves_out_untouched(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    out = tmp_path / "out.json"
    out.write_text("previous result\n")
    proc = _cli(
        tmp_path,
        "optimise",
        str(ROOT / "cells" / "figure-2-1.yaml"),
        "--solver",
        "hard",
        "--time-limit",
        "300",
        "--out",
        str(out),
    )
    try:
        _wait_for(lambda: (tmp_path / "solving").exists(), START_TIMEOUT_S, "the solve")
        time.sleep(0.5)
        sent = time.monotonic()
        proc.send_signal(signum)
        stdout, stderr = proc.communicate(timeout=END_TIMEOUT_S)
        took = time.monotonic() - sent
    finally:
        proc.kill()
    assert proc.returncode == code, stderr
    assert stderr.splitlines() == [line]
    assert stdout == ""
    assert out.read_text() == "previous result\n"
    assert took < 5.0, took  # 1 s stated; margin for a loaded machine


def _optimise_with_program(tmp_path: Path, name: str, script: str) -> subprocess.Popen[str]:
    """``optimise figure-2-1`` with the command simulator running ``script`` (written to
    ``tmp_path/name``, given ``tmp_path`` as its argument), not waited for."""
    (tmp_path / name).write_text(script)
    program = f"{sys.executable} {tmp_path / name} {tmp_path}"
    return _cli(
        tmp_path,
        "optimise",
        str(ROOT / "cells" / "figure-2-1.yaml"),
        "--simulator",
        "command",
        "-S",
        f"program={program}",
        "-S",
        "timeout=600",
    )


def _pids(directory: Path, prefix: str) -> list[int]:
    """The pids the programs wrote so far (a file just created may still be empty: the
    program writing it runs at the same time)."""
    texts = (p.read_text().split() for p in directory.glob(f"{prefix}-*.pid"))
    return [int(words[0]) for words in texts if words]


def test_sigterm_to_optimise_ends_the_command_simulator_program(tmp_path: Path) -> None:
    proc = _optimise_with_program(tmp_path, "sleepy.py", SLEEPY_SIMULATOR)
    try:
        _wait_for(lambda: _pids(tmp_path, "sim"), START_TIMEOUT_S, "the simulator program")
        (sim,) = _pids(tmp_path, "sim")
        proc.send_signal(signal.SIGTERM)
        _, stderr = proc.communicate(timeout=END_TIMEOUT_S)
    finally:
        proc.kill()
    assert proc.returncode == 143, stderr
    assert stderr.splitlines() == ["error: interrupted by SIGTERM"]
    _wait_for(lambda: not _alive(sim), END_TIMEOUT_S, f"simulator program {sim} to end")


@pytest.mark.parametrize(("signum", "code", "line"), INTERRUPT_EXITS)
def test_a_signal_to_optimise_ends_the_simulator_programs_children(
    tmp_path: Path, signum: int, code: int, line: str
) -> None:
    """The simulator program's own child (``sleep 666``, not on its pipes) ends too: the
    program's whole process group is ended when robocell is interrupted."""
    proc = _optimise_with_program(tmp_path, "parent.py", PARENT_SIMULATOR)
    child = None
    try:
        _wait_for(lambda: _pids(tmp_path, "child"), START_TIMEOUT_S, "the program's child")
        (child,) = _pids(tmp_path, "child")
        proc.send_signal(signum)
        _, stderr = proc.communicate(timeout=END_TIMEOUT_S)
        assert proc.returncode == code, stderr
        assert stderr.splitlines() == [line]
        _wait_for(lambda: not _alive(child), END_TIMEOUT_S, f"the program's child {child} to end")
    finally:
        proc.kill()
        if child is not None and _alive(child):  # a failure must not leave it behind
            os.kill(child, signal.SIGKILL)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_batch_workers_and_their_children_end_with_the_parent(tmp_path: Path, signum: int) -> None:
    (tmp_path / "sleepy.py").write_text(SLEEPY_SIMULATOR)
    env = {**os.environ, "ROBOCELL_TEST_DIR": str(tmp_path), "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "tests.signals.helpers", "batch", "2"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, to find every descendant after
    )
    try:
        _wait_for(lambda: len(_pids(tmp_path, "sim")) == 2, START_TIMEOUT_S, "two jobs")
        workers = _pids(tmp_path, "worker")
        sims = _pids(tmp_path, "sim")
        proc.send_signal(signum)
        _, stderr = proc.communicate(timeout=2 * END_TIMEOUT_S)
        for pid in [*workers, *sims]:
            _wait_for(
                lambda pid=pid: not _alive(pid),
                END_TIMEOUT_S,
                f"process {pid} to end (workers {workers}, simulators {sims}); stderr: {stderr}",
            )
        # nothing of the batch's process group is left: forkserver, resource tracker, workers
        _wait_for(
            lambda: not _group_alive(proc.pid),
            END_TIMEOUT_S,
            f"the process group to end: {_group_members(proc.pid)}",
        )
    finally:  # nothing may outlive the test, even when it fails
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.kill()
        for pid in [*_pids(tmp_path, "sim"), *_pids(tmp_path, "worker")]:
            with_suppressed_kill(pid)
    assert proc.returncode != 0


def _group_alive(pgid: int) -> bool:
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            return True
    return False


def _group_members(pgid: int) -> list[str]:
    members = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            text = stat.read_text()
            cmdline = Path(stat.parent, "cmdline").read_bytes().replace(b"\0", b" ")
        except OSError:
            continue
        if int(text.rsplit(")", 1)[1].split()[2]) == pgid:
            members.append(f"{stat.parent.name}: {cmdline.decode(errors='replace')[:120]}")
    return members


def with_suppressed_kill(pid: int) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, signal.SIGKILL)


def test_dask_scheduler_without_workers_times_out_with_a_message() -> None:
    distributed = pytest.importorskip("distributed")
    from robocell_cli.studies.batch import BatchError, make_jobs
    from robocell_cli.studies.batch_dask import run_batch_dask

    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=None) as c:
        started = time.monotonic()
        with pytest.raises(BatchError, match=r"has no workers \(waited 1 s\)"):
            run_batch_dask(
                make_jobs([str(ROOT / "cells" / "figure-2-1.yaml")]),
                c.scheduler_address,
                worker_timeout=1.0,
            )
        assert time.monotonic() - started < 30.0

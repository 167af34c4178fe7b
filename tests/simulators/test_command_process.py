"""The ``command`` simulator's processes and pipes: nothing lingers, nothing floods us.

A program's children end with the request (answered, timed out or interrupted): the program
runs in a session of its own and its whole process group is ended, SIGTERM then SIGKILL.
What the program writes is bounded: its stdout up to the input limit, its stderr to the last
few KiB (issue 25).  The flood tests run robocell in a subprocess under an address-space
limit of 2 GiB, which the old behaviour (2.7 GB for 200 MB of stderr, 1.8 GB for 600 MB of
stdout) exceeds.
"""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.simulators.base import SimulatorError
from robocell_cli.simulators.command import CommandSimulator

pytestmark = pytest.mark.skipif(os.name != "posix", reason="POSIX process groups")

ROOT = Path(__file__).resolve().parents[2]
FIGURE = ROOT / "cells" / "figure-2-1.yaml"

DESCRIBED = '{"measures_energy": false, "name": "leaves a child"}'

ADDRESS_SPACE_LIMIT = 2 * 1024**3
"""RLIMIT_AS of the robocell process in the flood tests, bytes."""


@pytest.fixture(scope="module")
def cell() -> Cell:
    return load_cell(FIGURE)


def _gone(pid: int) -> bool:
    """Whether process ``pid`` has ended: no such process, or a zombie (this machine's
    init may never reap an orphan, which then stays a zombie of its old group)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0]
    except OSError:
        return True
    return state in ("Z", "X")


def _wait_gone(pid: int, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while not _gone(pid) and time.monotonic() < deadline:
        time.sleep(0.02)
    return _gone(pid)


def _kill_left_over(pids: Path) -> None:
    """End the recorded child if a failed test left it running (not the test's verdict)."""
    if pids.exists():
        child_pid = int(pids.read_text().split()[1])
        if not _gone(child_pid):
            os.kill(child_pid, signal.SIGKILL)


def _script(tmp_path: Path, name: str, body: str) -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(body))
    return path


@pytest.mark.parametrize(
    ("child", "what"),
    [
        ("sleep 666 >/dev/null 2>&1 &", "detached from the pipes"),
        ("sleep 666 &", "holding the pipes open"),
        ("(trap '' TERM; exec sleep 666) >/dev/null 2>&1 &", "ignoring SIGTERM"),
    ],
)
def test_a_child_the_program_leaves_running_ends_with_the_answer(
    tmp_path: Path, cell: Cell, child: str, what: str
) -> None:
    """The program answers and exits, leaving ``sleep 666`` behind: the answer is taken
    at once (before, a child holding the pipes made robocell wait for the timeout) and
    the child is ended (before, a detached one outlived robocell)."""
    pids = tmp_path / "pids"
    program = _script(
        tmp_path,
        "leaves-a-child.sh",
        f"""\
        cat >/dev/null
        {child}
        echo "$$ $!" > {pids}
        echo '{DESCRIBED}'
        """,
    )
    sim = CommandSimulator(["sh", str(program)], timeout=30)
    try:
        assert sim.describe(cell).name == "leaves a child"
        program_pid, child_pid = (int(p) for p in pids.read_text().split())
        assert _wait_gone(child_pid), f"the program's child ({what}) is still running"
        assert _gone(program_pid)
    finally:
        _kill_left_over(pids)


def test_a_child_ends_when_the_program_times_out(tmp_path: Path, cell: Cell) -> None:
    pids = tmp_path / "pids"
    program = _script(
        tmp_path,
        "hangs.sh",
        f"""\
        sleep 666 >/dev/null 2>&1 &
        echo "$$ $!" > {pids}
        exec sleep 666
        """,
    )
    sim = CommandSimulator(["sh", str(program)], timeout=1.0)
    try:
        with pytest.raises(SimulatorError, match=r"did not answer request 'describe' within 1 s"):
            sim.describe(cell)
        program_pid, child_pid = (int(p) for p in pids.read_text().split())
        with pytest.raises(ProcessLookupError):  # the program itself is reaped
            os.kill(program_pid, 0)
        assert _wait_gone(child_pid)
    finally:
        _kill_left_over(pids)


def _robocell_under_a_memory_limit(program: Path) -> subprocess.CompletedProcess[str]:
    """``robocell optimise FIGURE --simulator command`` with ``program``, its address space
    limited to :data:`ADDRESS_SPACE_LIMIT`."""

    def limit_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE_LIMIT, ADDRESS_SPACE_LIMIT))

    return subprocess.run(
        [
            sys.executable,
            "-m",
            "robocell_cli",
            "optimise",
            str(FIGURE),
            "--simulator",
            "command",
            "-S",
            f"program={sys.executable} {program}",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        preexec_fn=limit_memory,
        timeout=300,
    )


def test_200_mb_of_stderr_keep_only_its_end(tmp_path: Path) -> None:
    program = _script(
        tmp_path,
        "floods-stderr.py",
        """\
        import sys
        sys.stdin.read()
        block = b"x" * (1 << 20)
        for _ in range(200):
            sys.stderr.buffer.write(block)
        sys.stderr.buffer.write(b"\\nlicence server unreachable\\n")
        sys.exit(3)
        """,
    )
    done = _robocell_under_a_memory_limit(program)
    assert done.returncode == 1, done.stderr[-2000:]
    lines = done.stderr.splitlines()
    assert lines[0].startswith("error: ")
    assert "exited with status 3 on request 'describe'" in lines[0]
    assert lines[-1] == "error:     licence server unreachable"
    assert "Traceback" not in done.stderr
    assert len(done.stderr) < 8 * 1024  # the tail is 4 KiB


def test_600_mb_on_stdout_are_refused_at_the_input_limit(tmp_path: Path) -> None:
    program = _script(
        tmp_path,
        "floods-stdout.py",
        """\
        import sys
        sys.stdin.read()
        block = b" " * (1 << 20)
        for _ in range(600):
            sys.stdout.buffer.write(block)
        """,
    )
    done = _robocell_under_a_memory_limit(program)
    assert done.returncode == 1, done.stderr[-2000:]
    assert done.stderr.splitlines() == [
        f"error: {FIGURE}: simulator: simulator program `{sys.executable} {program}` gave an "
        "invalid response to 'describe':",
        "error:   response: stdout is larger than the input limit, 16 MiB (16,777,216 bytes); "
        "raise it with `robocell --max-input-mib MIB COMMAND ...`",
    ]

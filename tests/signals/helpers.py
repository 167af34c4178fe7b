"""Programs and drivers for the signal tests (run in subprocesses)."""

from __future__ import annotations

import math
import os
import signal
import sys
import time
from dataclasses import replace
from pathlib import Path

from robocell_cli.milp.backends import (
    MathOptBackend,
    SolveHooks,
    SolveInterrupted,
    SolveOptions,
    register_backend,
)
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.simulators.command import CommandSimulator
from robocell_cli.studies.batch import Job, Row
from tests.milp.hard import market_split, with_market_split

INTERRUPT_EXITS = [
    (signal.SIGINT, 130, "error: interrupted by Ctrl-C (SIGINT)"),
    (signal.SIGTERM, 143, "error: interrupted by SIGTERM"),
]
"""(signal, exit code, the one line on stderr) of an interrupted command (128 + signal)."""

SLEEPY_SIMULATOR = """\
import os, sys, time
from pathlib import Path
directory = Path(sys.argv[1])
(directory / f"sim-{os.getpid()}.pid").write_text(f"{os.getpid()} {os.getppid()}")
time.sleep(600)
"""
"""A simulator program that records its pid (and its parent's) and never answers."""


PARENT_SIMULATOR = """\
import os, subprocess, sys, time
from pathlib import Path
directory = Path(sys.argv[1])
child = subprocess.Popen(
    ["sleep", "666"], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
    stderr=subprocess.DEVNULL,
)
(directory / f"child-{os.getpid()}.pid").write_text(f"{child.pid}")
time.sleep(600)
"""
"""A simulator program that starts a child detached from its pipes (``sleep 666``),
records the child's pid and never answers."""


class HardBackend(MathOptBackend):
    """SCIP given a market split problem instead of the cell's MILP: it never finishes.

    It writes ``solving`` into ``$ROBOCELL_TEST_DIR`` when the solve starts.
    """

    def solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None = None
    ) -> SolveResult:
        # the hooks are the cell's (its progress report, its interrupt): the market split
        # keeps only the interrupt, which is what stops it
        Path(os.environ["ROBOCELL_TEST_DIR"], "solving").write_text("yes")
        stop = SolveHooks(interrupt=hooks.interrupt) if hooks is not None else None
        return super().solve(market_split(), options, stop)


class HardCellBackend(MathOptBackend):
    """SCIP given the cell's MILP with a market split block added (slacks at 1 each): it
    finds feasible schedules of the cell at once and never proves one optimal.

    It writes ``incumbent`` into ``$ROBOCELL_TEST_DIR`` once the solve has a solution (so a
    test interrupts a solve that has a best schedule so far, whatever the machine's load).
    """

    def solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None = None
    ) -> SolveResult:
        marker = Path(os.environ["ROBOCELL_TEST_DIR"], "incumbent")

        def progress(objective: float, bound: float) -> None:
            if math.isfinite(objective):
                marker.write_text("yes")

        n = len(model.variables)
        try:
            result = super().solve(
                with_market_split(model), options, SolveHooks(on_progress=progress)
            )
        except SolveInterrupted as exc:  # the values of the model's own variables
            raise SolveInterrupted(replace(exc.result, values=exc.result.values[:n])) from exc
        return replace(result, values=result.values[:n])


class HardPhaseBackend(MathOptBackend):
    """SCIP, but one phase of the anytime solve gets a market split instead of its MILPs,
    stopped only by the run's interrupt (the hooks' ``interrupt``, nothing else of them):
    the run stays in that phase until it is interrupted.

    ``phase`` ``time``: the time MILPs (the time optimum, before any schedule exists).
    ``search``: every energy MILP with collision zones but the construction's, which has
    its integers fixed by bounds (so a schedule exists: the search and the full MILP; the
    relaxation without zones, which runs beside the first schedule, is solved).  The market split's
    outcome is reported as ``no_solution``: nothing of it is a schedule of the cell.  The
    marker file ``$ROBOCELL_TEST_DIR/PHASE`` is written when such a solve starts.
    """

    def __init__(self, name: str, phase: str) -> None:
        super().__init__(name, "GSCIP")
        self.phase = phase

    def _hard(self, model: LinearModel, hooks: SolveHooks | None) -> bool:
        if self.phase == "time":
            return model.name.startswith("time[")
        zones = any(row.name.startswith("collision_") for row in model.constraints)
        return model.name.startswith("energy[") and zones and not (hooks and hooks.bounds)

    def solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None = None
    ) -> SolveResult:
        if not self._hard(model, hooks):
            return super().solve(model, options, hooks)
        Path(os.environ["ROBOCELL_TEST_DIR"], self.phase).write_text("yes")
        interrupt = hooks.interrupt if hooks is not None else None
        result = super().solve(market_split(), options, SolveHooks(interrupt=interrupt))
        return SolveResult(SolveStatus.NO_SOLUTION, solver=self.name, message=result.message)


class MarkingBackend(MathOptBackend):
    """SCIP unchanged, which writes ``$ROBOCELL_TEST_DIR/time-N`` when the N-th time MILP
    starts (to interrupt a given solve of a real cell's time optimum, whatever the
    machine's speed)."""

    time_solves = 0

    def solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None = None
    ) -> SolveResult:
        if model.name.startswith("time["):
            MarkingBackend.time_solves += 1
            Path(os.environ["ROBOCELL_TEST_DIR"], f"time-{self.time_solves}").write_text("yes")
        return super().solve(model, options, hooks)


def run_cli(argv: list[str]) -> None:
    """``robocell ARGV`` with the test backends registered: ``hard``, ``hard-cell``,
    ``hard-time`` and ``hard-search`` (:class:`HardPhaseBackend`), ``marking``."""
    register_backend("hard", lambda: HardBackend("hard", "GSCIP"))
    register_backend("hard-cell", lambda: HardCellBackend("hard-cell", "GSCIP"))
    register_backend("hard-time", lambda: HardPhaseBackend("hard-time", "time"))
    register_backend("hard-search", lambda: HardPhaseBackend("hard-search", "search"))
    register_backend("marking", lambda: MarkingBackend("marking", "GSCIP"))
    from robocell_cli.cli.app import main

    sys.argv = ["robocell", *argv]
    main()


def sleepy_worker(job: Job) -> Row:
    """A batch worker whose job asks the sleepy simulator program to measure (never ends)."""
    directory = os.environ["ROBOCELL_TEST_DIR"]
    program = [sys.executable, str(Path(directory, "sleepy.py")), directory]
    Path(directory, f"worker-{os.getpid()}.pid").write_text(str(os.getpid()))
    CommandSimulator(program, timeout=600)._execute("describe", b"{}")
    time.sleep(600)
    return {}


def run_batch_driver(jobs_n: int) -> None:
    """``run_batch`` of two sleepy jobs with the CLI's signal handling."""
    from robocell_cli.cli.errors import install_signal_handlers
    from robocell_cli.studies.batch import make_jobs, run_batch

    install_signal_handlers()
    jobs = make_jobs(["a.yaml", "b.yaml"])
    Path(os.environ["ROBOCELL_TEST_DIR"], "started").write_text("yes")
    run_batch(jobs, jobs_n, worker=sleepy_worker)


if __name__ == "__main__":
    if sys.argv[1] == "cli":
        run_cli(sys.argv[2:])
    else:
        run_batch_driver(int(sys.argv[2]))

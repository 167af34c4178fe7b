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
from robocell_cli.milp.result import SolveResult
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


class HardBackend(MathOptBackend):
    """SCIP given a market split problem instead of the cell's MILP: it never finishes.

    It writes ``solving`` into ``$ROBOCELL_TEST_DIR`` when the solve starts.
    """

    def solve(self, model: LinearModel, options: SolveOptions) -> SolveResult:
        Path(os.environ["ROBOCELL_TEST_DIR"], "solving").write_text("yes")
        return super().solve(market_split(), options)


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


def run_cli(argv: list[str]) -> None:
    """``robocell ARGV`` with the ``hard`` and ``hard-cell`` backends registered."""
    register_backend("hard", lambda: HardBackend("hard", "GSCIP"))
    register_backend("hard-cell", lambda: HardCellBackend("hard-cell", "GSCIP"))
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

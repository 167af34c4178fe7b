"""``robocell batch``: optimise many cells (and cycle times) in parallel, compare to a baseline."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from robocell_cli.cli.choices import Objective, SolverChoice
from robocell_cli.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    UsageError,
    check_outputs,
    echo_json,
    fail,
    handles_errors,
    is_interactive,
    stderr,
    stdout,
)
from robocell_cli.cli.errors import with_input_limit_advice
from robocell_cli.cli.optimise import DEFAULTS

if TYPE_CHECKING:
    from robocell_cli.output.tables import FittedTable
    from robocell_cli.studies.batch import Job, Row

DEFAULT_TOLERANCE = 1.0
"""Default ``--tolerance``, %."""

DASK_HINT = "install it with: pip install 'robocell[dask]'"
"""How to get what ``--scheduler`` needs."""


def summary_table(rows: Sequence[Row]) -> FittedTable:
    """One line per job (display rounding only; the files keep full precision)."""
    from robocell_cli.output.tables import Column, number, rich_table, text
    from robocell_cli.studies.batch import failed

    columns = ("cell", "job", "status", "stopped")
    columns_right = ("cycle s", "energy J", "simulated J", "iterations", "solve s")
    return rich_table(
        f"robocell batch: {len(rows)} job(s)",
        [Column(c, "left") for c in columns] + [Column(c) for c in columns_right],
        (
            [
                str(row["cell"]),
                str(row["job"]),
                str(row["status"]),
                str(row["stopped"] or "-"),
                number(row["cycle_time"], 3),
                number(row["energy_evaluated"], 1),
                number(row["energy_simulated"], 1),
                text(row["iterations"]),
                number(row["solve_seconds"], 3),
            ]
            for row in rows
        ),
        styles=["red" if failed(row) else None for row in rows],
        repeat=2,  # cell and job name a row
    )


@contextmanager
def _progress_bar(total: int, show: bool) -> Iterator[Callable[[Row], None]]:
    """A progress callback: a bar on stderr when ``show``, else nothing."""
    if not show:
        yield lambda _row: None
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    from robocell_cli.studies.batch import failed

    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=stderr.console,
        transient=True,
    ) as bar:
        task = bar.add_task("batch", total=total)

        def advance(row: Row) -> None:
            mark = "failed" if failed(row) else "done"
            bar.update(task, advance=1, description=f"{mark}: {row['cell']} [{row['job']}]")

        yield advance


def _run(jobs: list[Job], jobs_n: int, scheduler: str | None, show: bool) -> list[Row]:
    from robocell_cli.studies.batch import BatchError, run_batch
    from robocell_cli.studies.batch_dask import run_batch_dask

    with _progress_bar(len(jobs), show) as progress:
        if scheduler is not None:
            try:
                return run_batch_dask(jobs, scheduler, progress)
            except BatchError as exc:
                hint = f"; --scheduler needs it: {DASK_HINT}" if "not installed" in str(exc) else ""
                fail(f"{exc}{hint}", EXIT_BAD_INPUT)
        return run_batch(jobs, jobs_n, progress)


@handles_errors
def batch(
    cells: Annotated[list[Path], typer.Argument(help="Cell files (YAML).", show_default=False)],
    cycle: Annotated[
        list[float] | None,
        typer.Option("--cycle", help="Cycle time, s: one energy job per cell (repeatable)."),
    ] = None,
    relax: Annotated[
        list[float] | None,
        typer.Option(
            "--relax",
            help="Energy at the time optimum lengthened by PCT %: one job per cell (repeatable).",
        ),
    ] = None,
    objective: Annotated[
        Objective, typer.Option("--objective", help="energy (default) or time.")
    ] = DEFAULTS.objective,
    jobs_n: Annotated[
        int | None, typer.Option("--jobs", "-j", help="Parallel worker processes (default 1).")
    ] = None,
    csv_out: Annotated[
        Path | None, typer.Option("--csv", help="Write the result rows as CSV to FILE.")
    ] = None,
    jsonl_out: Annotated[
        Path | None, typer.Option("--jsonl", help="Write the result rows as JSON lines to FILE.")
    ] = None,
    expect: Annotated[
        Path | None,
        typer.Option("--expect", help="Baseline JSON-lines file (from --jsonl): exit 1 on change."),
    ] = None,
    tolerance: Annotated[
        float | None,
        typer.Option(
            "--tolerance",
            help=f"Accepted energy difference from --expect, % (default {DEFAULT_TOLERANCE:g}).",
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Run on this Dask scheduler (tcp://HOST:8786) instead of local processes "
            "(needs the dask extra of robocell).",
        ),
    ] = None,
    solver: Annotated[
        SolverChoice, typer.Option("--solver", help="MILP backend.")
    ] = DEFAULTS.solver,
    time_limit: Annotated[
        float | None,
        typer.Option("--time-limit", help="Time limit of each job (its whole run), s."),
    ] = DEFAULTS.time_limit,
    anytime: Annotated[
        bool,
        typer.Option(
            "--anytime",
            help="Each energy job by the anytime solve (as optimise --anytime, one thread), "
            "for large cells; rows labelled '(anytime)'.",
        ),
    ] = False,
    quiet: Annotated[
        bool,
        typer.Option(
            "--quiet", "-q", help="No progress, and nothing on stdout but the requested output."
        ),
    ] = False,
    as_json: Annotated[
        bool, typer.Option("--json", help="The result rows as JSON lines on stdout.")
    ] = False,
) -> None:
    """Optimise many cells, each at every --cycle and --relax, in parallel.

    Every job runs the simulate-optimise-resolve loop as optimise does (the cell's default
    simulator, --energy auto) with one solver thread, so the results do not depend on
    --jobs (with --anytime, the anytime solve instead: its best schedule within
    --time-limit, which depends on the machine's speed where the limit binds).  A failed
    job (bad file, no schedule, collisions left) is reported and the others go on.  Exit 0
    when every job found a collision-free schedule and (with --expect) nothing differs
    from the baseline, 1 when a job failed or something differs, 2 on bad options.
    """
    if jobs_n is not None and jobs_n < 1:
        raise UsageError(f"--jobs must be at least 1, got {jobs_n}")
    if jobs_n is not None and scheduler is not None:
        raise UsageError("give --jobs or --scheduler, not both")
    if tolerance is not None and expect is None:
        raise UsageError("--tolerance applies with --expect only")
    from robocell_cli.io import exclusive, write_atomic
    from robocell_cli.studies.batch import compare, failed, make_jobs, read_rows, to_csv, to_jsonl

    tolerance_pct = DEFAULT_TOLERANCE if tolerance is None else tolerance
    if not (tolerance_pct >= 0 and tolerance_pct != float("inf")):
        raise UsageError(f"--tolerance must be a non-negative percentage, got {tolerance_pct}")
    jobs = make_jobs(
        cells,
        cycle or (),
        relax or (),
        objective,
        solver,
        time_limit,
        "anytime" if anytime else "loop",
    )
    baseline = read_rows(expect) if expect is not None else None
    check_outputs(("--csv", csv_out), ("--jsonl", jsonl_out), inputs=[*cells, expect])

    # two batches writing the same file: the second refuses at once (docs/reliability.md)
    with contextlib.ExitStack() as locks:
        for option, path in (("--csv", csv_out), ("--jsonl", jsonl_out)):
            if path is not None:
                locks.enter_context(exclusive(path, option))
        rows = _run(jobs, jobs_n or 1, scheduler, show=not quiet and is_interactive())
        if csv_out is not None:
            write_atomic(csv_out, to_csv(rows))
        if jsonl_out is not None:
            write_atomic(jsonl_out, to_jsonl(rows))
    if as_json:
        echo_json(to_jsonl(rows).rstrip("\n"))
    elif not quiet:
        stdout.print(summary_table(rows))
    failures = [row for row in rows if failed(row)]
    for row in failures:
        for line in str(row["error"] or row["status"]).splitlines():
            line = with_input_limit_advice(line)
            stderr.print(f"error: {row['cell']} [{row['job']}]: {line}", markup=False)
    regressions = compare(rows, baseline, tolerance_pct) if baseline is not None else []
    for message in regressions:
        stderr.print(f"regression: {message}", markup=False)
    verdict = f"{len(rows) - len(failures)} of {len(rows)} job(s) succeeded"
    if baseline is not None:
        verdict += (
            f"; {len(regressions)} difference(s) from {expect}"
            if regressions
            else f"; matches {expect} within {tolerance_pct:g} %"
        )
    # stdout carries only the requested output with -q or --json: the verdict goes to stderr
    (stderr if quiet or as_json else stdout).print(verdict, markup=False)
    if failures or regressions:
        raise typer.Exit(EXIT_FAILED)

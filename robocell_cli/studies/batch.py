"""Batch runs: many optimisations in parallel, flat result rows, comparison with a baseline.

A :class:`Job` is one optimisation of one cell file: the energy optimum at the collision-free
time optimum, at a given cycle time (``cycle``), at the time optimum lengthened by ``relax``
%, or the time optimum itself (objective ``time``).  :func:`run_job` runs it through
:func:`robocell_cli.optimise` with the cell's default simulator, one solver thread and the
energy source that function chooses (as ``robocell optimise`` does), and returns a flat
result row (see :data:`ROW_FIELDS`); whatever goes wrong inside a job becomes
a row with status ``error`` and the message, so one bad job never stops a batch.

:func:`run_batch` runs jobs in local worker processes, :func:`run_batch_dask` on a Dask
cluster (optional extra ``robocell[dask]``); both return the rows in the order of the jobs,
and the rows do not depend on how the jobs were run (the solvers are deterministic with one
thread and a fixed seed).  :func:`compare` lists the differences of a run against a baseline
run (regressions).

Units: s, J, %.
"""

from __future__ import annotations

import csv
import io
import json
import math
import multiprocessing
import os
import signal
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from robocell_cli import api
from robocell_cli.cell.load import (
    InputError,
    Problem,
    cell_from_text,
    dotted_path,
    load_cell,
    pydantic_message,
    read_text,
)
from robocell_cli.errors import BatchError as BatchError
from robocell_cli.errors import OptionsError, RobocellError
from robocell_cli.io import DEFAULT_MAX_BYTES, current_input_limit, set_input_limit
from robocell_cli.milp.backends import DEFAULT_BACKEND, request_stop, stop_deferred
from robocell_cli.milp.result import SolveStatus
from robocell_cli.solve.options import Method, OptimiseOptions
from robocell_cli.solve.result import Result

Row = dict[str, Any]
"""One result row: the keys of :data:`ROW_FIELDS`, JSON-ready values."""

ProgressCallback = Callable[[Row], None]
"""Called with each row as its job finishes (in the order the jobs finish)."""

Objective = Literal["energy", "time"]

ROW_FIELDS: tuple[str, ...] = (
    "cell",
    "job",
    "objective",
    "status",
    "stopped",
    "cycle_time",
    "cycle_basis",
    "energy_milp",
    "energy_evaluated",
    "energy_simulated",
    "iterations",
    "solve_seconds",
    "error",
)
"""The columns of a result row, in order.

cell
    The cell file, as given.
job
    The job's label within the cell (:attr:`Job.label`): ``energy``, ``energy cycle=14s``,
    ``energy relax=10%`` or ``time``.
objective
    ``energy`` or ``time``.
status
    The final MILP's status (``optimal``, ``feasible``, ``infeasible``, ``no_solution``,
    ``error``), or ``error`` when the job raised.
stopped
    Why the loop ended (``collision-free``, ``no schedule``, ``iteration limit``,
    ``unresolvable collision``); null when the job raised.
cycle_time
    Cycle time of the final schedule (or the one asked for), s.
cycle_basis
    Where it came from (``given``, ``time optimum``, ``time optimum T s lengthened by P %``)
    and, if the loop derived it again, how often (``; re-derived N time(s)``).
energy_milp
    The energy MILP's objective, J (null for the time objective).
energy_evaluated
    The energy profiles evaluated at the chosen durations plus waits, J.
energy_simulated
    The simulated energy of the final schedule, J.
iterations
    Loop iterations (MILPs solved).
solve_seconds
    Solver wall-clock time summed over the iterations, s (the only column that varies
    between runs).
error
    Null when the job succeeded (a checked, collision-free schedule); otherwise why not.
"""

CSV_DECIMALS: dict[str, int] = {
    "cycle_time": 9,
    "energy_milp": 6,
    "energy_evaluated": 6,
    "energy_simulated": 6,
    "solve_seconds": 6,
}
"""Decimals of the figures in the CSV: 1e-9 s, 1e-6 J, 1e-6 s.  Arithmetic noise
(``13.200000000000001``) is rounded off there, for reading and spreadsheets; the JSON lines
(and the ``--expect`` comparison) keep every digit."""

_SUCCESS = frozenset({SolveStatus.OPTIMAL.value, SolveStatus.FEASIBLE.value})


def _number(x: float) -> str:
    """Shortest exact text of ``x`` (``14``, ``12.5``, ``0.1``)."""
    short = format(x, "g")
    return short if float(short) == x else repr(x)


@dataclass(frozen=True)
class Job:
    """One optimisation of one cell file.

    Attributes
    ----------
    cell
        Path of the cell file (YAML), as given; rows name the cell by it.
    objective
        ``energy`` (default) or ``time``.
    cycle
        Cycle time for the energy MILP, s; ``None`` for the time optimum.
    relax
        Energy at the collision-free time optimum lengthened by ``relax`` %.
    solver
        MILP backend name.
    time_limit
        Time limit of each job's whole run, s (``None``: no limit).
    source
        The cell file's text, when it was read beforehand (for workers that do not share
        the file system); ``None`` reads ``cell``.
    simulator_options
        KEY, VALUE options of the cell's default simulator.
    method
        ``loop`` (default) or ``anytime`` (:class:`OptimiseOptions`; the anytime solve for
        large cells, within ``time_limit``; its rows are labelled ``... (anytime)``).
    """

    cell: str
    objective: Objective = "energy"
    cycle: float | None = None
    relax: float | None = None
    solver: str = DEFAULT_BACKEND
    time_limit: float | None = 60.0
    source: str | None = field(default=None, repr=False, compare=False)
    simulator_options: tuple[tuple[str, str], ...] = ()
    method: Method = "loop"

    def __post_init__(self) -> None:
        self.options  # noqa: B018  # validates the values (OptionsError)

    @property
    def options(self) -> OptimiseOptions:
        """The job's options: one solver thread, the defaults otherwise."""
        return OptimiseOptions(
            objective=self.objective,
            cycle=self.cycle,
            relax=self.relax,
            solver=self.solver,
            time_limit=self.time_limit,
            threads=1,
            simulator_options=dict(self.simulator_options),
            method=self.method,
        )

    @property
    def label(self) -> str:
        """The job within its cell: ``energy``, ``energy cycle=14s``, ``energy relax=10%``
        or ``time``."""
        if self.objective == "time":
            return "time"
        how = " (anytime)" if self.method == "anytime" else ""
        if self.cycle is not None:
            return f"energy cycle={_number(self.cycle)}s{how}"
        if self.relax is not None:
            return f"energy relax={_number(self.relax)}%{how}"
        return f"energy{how}"

    @property
    def key(self) -> tuple[str, str]:
        """``(cell, label)``: what identifies the job's row in a run and in a baseline."""
        return (self.cell, self.label)


def make_jobs(
    cells: Iterable[str | Path],
    cycles: Sequence[float] = (),
    relaxes: Sequence[float] = (),
    objective: Objective = "energy",
    solver: str = DEFAULT_BACKEND,
    time_limit: float | None = 60.0,
    method: Method = "loop",
) -> list[Job]:
    """The jobs of a batch: every cell with every cycle time and every relaxation.

    Parameters
    ----------
    cells
        Cell files; a file need not exist (its job then gives an error row).
    cycles
        Cycle times, s, each one energy job per cell.
    relaxes
        Relaxations of the time optimum, %, each one energy job per cell.  Without cycles
        and relaxations a cell has one job: the energy (or time) optimum at the time optimum.
    objective
        ``energy`` or ``time`` (which takes no cycles or relaxations).
    solver, time_limit, method
        As in :class:`Job`.

    Returns
    -------
    list of Job
        Per cell in the order given: the cycles, then the relaxations, in the order given.

    Raises
    ------
    OptionsError
        A bad value or combination, or a job given twice (the message says which).
    """
    if objective == "time" and (cycles or relaxes):
        # checked here too: a time batch with cycles would otherwise be a plain time job
        raise OptionsError(
            "{cycle} and {relax} apply to {objective} energy only", "cycle", "relax", "objective"
        )
    for c in cycles:
        Job("", cycle=c)
    for r in relaxes:
        Job("", relax=r)
    Job("", objective, solver=solver, time_limit=time_limit, method=method)
    variants: list[tuple[float | None, float | None]] = [(c, None) for c in cycles]
    variants += [(None, r) for r in relaxes]
    jobs: list[Job] = []
    seen: set[tuple[str, str]] = set()
    for cell in cells:
        for cycle, relax in variants or [(None, None)]:
            job = Job(str(cell), objective, cycle, relax, solver, time_limit, method=method)
            if job.key in seen:
                raise OptionsError(
                    OptionsError.literal(f"job given twice: {job.cell} [{job.label}]")
                )
            seen.add(job.key)
            jobs.append(job)
    if not jobs:
        raise OptionsError("no cell files given")
    return jobs


def _clean(x: float | None) -> float | None:
    if x is None or math.isnan(x) or math.isinf(x):
        return None
    return float(x)


def _blank_row(job: Job) -> Row:
    row: Row = dict.fromkeys(ROW_FIELDS)
    row.update(cell=job.cell, job=job.label, objective=job.objective)
    return row


def error_row(job: Job, message: str) -> Row:
    """The row of a job that raised: status ``error`` and ``message``."""
    row = _blank_row(job)
    row.update(status="error", error=message)
    return row


def result_row(job: Job, result: Result) -> Row:
    """The row of a job whose optimisation finished."""
    sim = result.simulation
    row = _blank_row(job)
    row.update(
        status=result.status.value,
        stopped=None if result.stop_reason is None else result.stop_reason.value,
        cycle_time=_clean(result.cycle_time),
        cycle_basis=_basis(result),
        energy_milp=_clean(result.energy.milp),
        energy_evaluated=_clean(result.energy.evaluated),
        energy_simulated=_clean(sim.energy) if sim is not None else None,
        iterations=len(result.iterations),
        solve_seconds=sum(it.solve_seconds for it in result.iterations),
        error="; ".join(result.failure_reasons()) or None,
    )
    return row


def _basis(result: Result) -> str | None:
    """The row's ``cycle_basis``: the basis, and how often the cycle time was re-derived."""
    if result.cycle_basis is None:
        return None
    n = len(result.cycle_rederived)
    return result.cycle_basis + (f"; re-derived {n} time(s)" if n else "")


def run_job(job: Job) -> Row:
    """Run one job (:attr:`Job.options`, the cell's default simulator); never raises.

    Parameters
    ----------
    job
        The job.

    Returns
    -------
    dict
        The result row (:data:`ROW_FIELDS`).  A job that raised (unreadable or invalid cell
        file, energy data missing, solver or simulator failure, anything else) gives a row
        with status ``error`` and the message; one that ended without a checked
        collision-free schedule keeps its status and says why in ``error``.
    """
    try:
        cell = (
            cell_from_text(job.source, job.cell) if job.source is not None else load_cell(job.cell)
        )
        result = api.optimise(cell, job.options)
    except RobocellError as exc:
        return error_row(job, "\n".join(error_lines(exc, job.cell)))
    except Exception as exc:
        return error_row(job, f"{type(exc).__name__}: {exc}")
    return result_row(job, result)


def error_lines(exc: RobocellError, file: str) -> list[str]:
    """How a job's row reports ``exc`` (the cell file named where the message does not)."""
    from robocell_cli.errors import (
        EXIT_BAD_INPUT,
        BackendError,
        EnergyDataError,
        EstimatorError,
        SimulatorError,
    )

    if isinstance(exc, EnergyDataError):
        return [f"{file}: energy data: {p}" for p in exc.problems]
    if isinstance(exc, SimulatorError):
        return [f"simulator: {exc}"]
    if isinstance(exc, BackendError):
        return [f"solver: {exc}"]
    if isinstance(exc, EstimatorError) and exc.exit_code != EXIT_BAD_INPUT:
        return [f"estimator: {exc}"]
    return str(exc).splitlines()


def _context() -> multiprocessing.context.BaseContext:
    """``forkserver`` where the platform has it, else ``spawn`` (never ``fork``: the
    solvers' threads do not survive it)."""
    method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
    return multiprocessing.get_context(method)


_in_job = False
"""Whether this worker process is running a job (set by :func:`_pool_job`)."""

WORKER_STOP_GRACE_S = 3.0
"""How long stopped workers get, all together, to clean up (kill their simulator programs)
before SIGKILL, s."""


def _worker_terminated(signum: int, frame: object) -> None:
    """SIGTERM in a worker: unwind the running job (its solver is interrupted, its
    simulator program killed), or end at once between jobs."""
    if not _in_job:
        os._exit(128 + signum)
    request_stop(signum)
    if not stop_deferred():  # in a solve: it stops at its next check
        raise KeyboardInterrupt


def _worker_init(max_input_bytes: int = DEFAULT_MAX_BYTES) -> None:
    """Initialise a pool worker: Ctrl-C is the parent's to handle (it stops the workers
    with SIGTERM), SIGTERM unwinds the job; the parent's input limit applies."""
    set_input_limit(max_input_bytes)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _worker_terminated)


def _pool_job(worker: Callable[[Job], Row], job: Job) -> Row:
    """Run ``worker(job)`` in a pool worker; a stop request ends the process once the job
    has unwound (no traceback, no half row)."""
    global _in_job
    _in_job = True
    try:
        return worker(job)
    except KeyboardInterrupt:
        os._exit(128 + signal.SIGTERM)
    finally:
        _in_job = False


def _new_pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(
        max_workers=workers,
        mp_context=_context(),
        initializer=_worker_init,
        initargs=(current_input_limit(),),
    )


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop every worker now (SIGTERM, then SIGKILL after :data:`WORKER_STOP_GRACE_S`)."""
    # the executor has no public way to stop running tasks: terminate its processes
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    deadline = time.monotonic() + WORKER_STOP_GRACE_S
    for process in processes:
        process.join(max(0.0, deadline - time.monotonic()))
    for process in processes:
        if process.is_alive():
            process.kill()
            process.join(1.0)


def _isolated(job: Job, worker: Callable[[Job], Row]) -> Row:
    """Run ``job`` alone in a fresh worker process (after a worker died)."""
    pool = _new_pool(1)
    try:
        try:
            return pool.submit(_pool_job, worker, job).result()
        except BrokenProcessPool:
            return error_row(job, "the worker process died while running this job")
        except Exception as exc:
            return error_row(job, f"{type(exc).__name__}: {exc}")
    except BaseException:
        _stop_pool(pool)
        raise
    finally:
        pool.shutdown(wait=True)


def run_batch(
    jobs: Sequence[Job],
    jobs_n: int = 1,
    progress: ProgressCallback | None = None,
    *,
    worker: Callable[[Job], Row] = run_job,
) -> list[Row]:
    """Run jobs in ``jobs_n`` local worker processes.

    Parameters
    ----------
    jobs
        The jobs.
    jobs_n
        Worker processes (at least 1).  With 1, or a single job, the jobs run one after the
        other in this process.
    progress
        Called with each row as its job finishes.
    worker
        The function running one job (a module-level function, for the worker processes to
        import); :func:`run_job` unless testing.

    Returns
    -------
    list of dict
        One row per job, in the order of ``jobs``.  A worker process that dies (e.g. killed
        for memory) does not stop the batch: the jobs it took down are run again one by one
        in fresh processes, and the one that kills its process again gets an error row.

    Notes
    -----
    The workers start with ``forkserver`` (``spawn`` where that is missing) and import this
    module afresh, so a script calling this needs an ``if __name__ == "__main__":`` guard.
    """
    if jobs_n < 1:
        raise ValueError(f"jobs_n must be at least 1, got {jobs_n}")
    say = progress or (lambda _row: None)
    rows: list[Row | None] = [None] * len(jobs)
    if jobs_n == 1 or len(jobs) <= 1:
        inline = []
        for job in jobs:
            row = worker(job)
            say(row)
            inline.append(row)
        return inline
    lost: list[int] = []
    pool = _new_pool(min(jobs_n, len(jobs)))
    try:
        futures: dict[Future[Row], int] = {
            pool.submit(_pool_job, worker, job): i for i, job in enumerate(jobs)
        }
        for future in as_completed(futures):
            i = futures[future]
            try:
                row = future.result()
            except BrokenProcessPool:
                lost.append(i)
                continue
            except Exception as exc:  # e.g. a row that would not pickle
                row = error_row(jobs[i], f"{type(exc).__name__}: {exc}")
            rows[i] = row
            say(row)
    except BaseException:  # Ctrl-C, SIGTERM: the workers end with this process
        _stop_pool(pool)
        raise
    pool.shutdown(wait=True)
    for i in sorted(lost):
        row = _isolated(jobs[i], worker)
        rows[i] = row
        say(row)
    return [r for r in rows if r is not None]


def failed(row: Row) -> bool:
    """Whether a row's job failed (no checked, collision-free schedule)."""
    return row.get("error") is not None or row.get("status") not in _SUCCESS


def _compared(row: Row) -> tuple[str, str, str]:
    """The column a regression is judged on: (column, unit, name in messages)."""
    if row.get("objective") == "time":
        return "cycle_time", "s", "cycle time"
    return "energy_evaluated", "J", "energy"


def _key(row: Row) -> tuple[str, str]:
    return (str(row.get("cell")), str(row.get("job")))


def _name(key: tuple[str, str]) -> str:
    return f"{key[0]} [{key[1]}]"


def _value(x: Any) -> float | None:
    return float(x) if isinstance(x, int | float) and not isinstance(x, bool) else None


def compare(rows: Sequence[Row], baseline_rows: Sequence[Row], tolerance_pct: float) -> list[str]:
    """The regressions of a run against a baseline run.

    Parameters
    ----------
    rows
        This run's rows.
    baseline_rows
        The baseline's rows (e.g. :func:`read_rows` of a ``--jsonl`` file).
    tolerance_pct
        Largest accepted relative difference, % of the baseline value.

    Returns
    -------
    list of str
        One message per problem, each naming the job: a job missing from the baseline or
        from this run, a changed status or stop reason, or an energy (``energy_evaluated``;
        ``cycle_time`` for the time objective) differing from the baseline's by more than
        ``tolerance_pct`` % either way.  Empty when the run matches.
    """
    if not (tolerance_pct >= 0 and math.isfinite(tolerance_pct)):
        raise ValueError(f"tolerance must be a non-negative percentage, got {tolerance_pct}")
    baseline = {_key(r): r for r in baseline_rows}
    current = {_key(r): r for r in rows}
    problems: list[str] = []
    for key, row in current.items():
        old = baseline.get(key)
        name = _name(key)
        if old is None:
            problems.append(f"{name}: not in the baseline")
            continue
        for column in ("status", "stopped"):
            if row.get(column) != old.get(column):
                problems.append(
                    f"{name}: {column} changed from {old.get(column)!r} to {row.get(column)!r}"
                )
        column, unit, what = _compared(row)
        new_v, old_v = _value(row.get(column)), _value(old.get(column))
        if new_v is None and old_v is None:
            continue
        if new_v is None or old_v is None:
            shown = "none" if new_v is None else f"{new_v:.10g} {unit}"
            was = "none" if old_v is None else f"{old_v:.10g} {unit}"
            problems.append(f"{name}: {what} ({column}) is {shown}, the baseline {was}")
            continue
        diff = new_v - old_v
        if diff == 0:
            continue
        pct = math.inf if old_v == 0 else 100.0 * diff / abs(old_v)
        if not abs(pct) <= tolerance_pct:  # a NaN on either side never matches
            problems.append(
                f"{name}: {what} ({column}) {new_v:.10g} {unit} differs from the baseline "
                f"{old_v:.10g} {unit} by {pct:+.4g} % (tolerance {tolerance_pct:g} %)"
            )
    for key in baseline:
        if key not in current:
            problems.append(f"{_name(key)}: in the baseline but not in this run")
    return problems


def to_jsonl(rows: Iterable[Row]) -> str:
    """Rows as JSON lines (one object per line, full precision)."""
    return "".join(json.dumps(row, allow_nan=False) + "\n" for row in rows)


def _csv_value(column: str, value: Any) -> Any:
    """A row's value as the CSV shows it: null empty, figures to :data:`CSV_DECIMALS`."""
    if value is None:
        return ""
    if column in CSV_DECIMALS and isinstance(value, float):
        # + 0.0: a figure that rounds to zero is 0.0, never -0.0
        return round(value, CSV_DECIMALS[column]) + 0.0
    return value


def to_csv(rows: Iterable[Row]) -> str:
    """Rows as CSV with a header (:data:`ROW_FIELDS`; null as an empty field; figures
    rounded to :data:`CSV_DECIMALS`)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(
        buffer, fieldnames=ROW_FIELDS, extrasaction="ignore", lineterminator="\n"
    )
    writer.writeheader()
    for row in rows:
        writer.writerow({k: _csv_value(k, row.get(k)) for k in ROW_FIELDS})
    return buffer.getvalue()


_Figure = Annotated[float, Field(allow_inf_nan=False)]


class _RowModel(BaseModel):
    """A result row as :func:`to_jsonl` writes it (:data:`ROW_FIELDS`): the types a
    baseline must have for :func:`compare` to judge it.  Strict (``"abc"`` is no energy),
    finite (NaN would match anything), and no unknown columns."""

    model_config = ConfigDict(extra="forbid", strict=True)

    cell: str
    job: str
    status: str
    objective: Objective | None = None
    stopped: str | None = None
    cycle_time: _Figure | None = None
    cycle_basis: str | None = None
    energy_milp: _Figure | None = None
    energy_evaluated: _Figure | None = None
    energy_simulated: _Figure | None = None
    iterations: Annotated[int, Field(ge=0)] | None = None
    solve_seconds: _Figure | None = None
    error: str | None = None


def read_rows(path: str | Path) -> list[Row]:
    """Read a JSON-lines file of rows (as :func:`to_jsonl` writes them), e.g. a baseline.

    Raises
    ------
    InputError
        If the file is unreadable, a line is not JSON, or a row is not a result row: a
        column missing (``cell``, ``job``, ``status``), unknown, of the wrong type or not
        finite; each problem names the file, the line and the column.
    """
    file = str(path)
    rows: list[Row] = []
    for n, line in enumerate(read_text(Path(path)).splitlines(), start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputError(
                [Problem(file, n, exc.colno, "", f"malformed JSON: {exc.msg}")]
            ) from None
        except RecursionError:
            raise InputError([Problem(file, n, None, "", "nested too deeply")]) from None
        if not isinstance(row, dict):
            raise InputError(
                [Problem(file, n, None, "", "not a result row: expected an object with cell, job")]
            )
        try:
            _RowModel.model_validate(row)
        except ValidationError as exc:
            raise InputError(
                [
                    Problem(
                        file,
                        n,
                        None,
                        dotted_path(tuple(err["loc"])),
                        f"not a result row: {pydantic_message(err)}",
                    )
                    for err in exc.errors()
                ]
            ) from None
        rows.append(row)
    return rows

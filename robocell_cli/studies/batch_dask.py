"""Batch runs on a Dask cluster: the same jobs and rows as :func:`~.batch.run_batch`, the
cell files read here and sent with the jobs (the workers need robocell, not the files)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from robocell_cli.cell.load import InputError, read_text
from robocell_cli.errors import BatchError
from robocell_cli.studies.batch import Job, ProgressCallback, Row, error_row, run_job


def _with_source(job: Job) -> Job | Row:
    """``job`` carrying its cell file's text, or its error row when the file is unreadable."""
    try:
        return replace(job, source=read_text(Path(job.cell)))
    except InputError as exc:
        return error_row(job, str(exc))


DASK_WORKER_TIMEOUT_S = 30.0
"""How long a batch waits for a Dask scheduler to have a worker, s."""


def run_batch_dask(
    jobs: Sequence[Job],
    address: str,
    progress: ProgressCallback | None = None,
    connect_timeout: float = 10.0,
    worker_timeout: float = DASK_WORKER_TIMEOUT_S,
) -> list[Row]:
    """Run jobs on a Dask cluster; the same rows as :func:`run_batch`.

    The cell files are read here and sent with the jobs, so the workers need robocell
    installed but not the files.

    Parameters
    ----------
    jobs
        The jobs.
    address
        The scheduler's address (``tcp://host:8786``, or a local cluster's
        ``scheduler_address``).
    progress
        Called with each row as its job finishes.
    connect_timeout
        How long to try to reach the scheduler, s.
    worker_timeout
        How long to wait for the scheduler to have at least one worker, s.

    Returns
    -------
    list of dict
        One row per job, in the order of ``jobs``.

    Raises
    ------
    BatchError
        If ``dask.distributed`` is not installed (the message gives the install command),
        the scheduler cannot be reached, or it has no worker after ``worker_timeout``.
    """
    try:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_as_completed
    except ImportError as exc:
        raise BatchError(f"dask.distributed is not installed ({exc})") from None
    say = progress or (lambda _row: None)
    rows: list[Row | None] = [None] * len(jobs)
    to_send: list[tuple[int, Job]] = []
    for i, job in enumerate(jobs):
        prepared = _with_source(job)
        if isinstance(prepared, Job):
            to_send.append((i, prepared))
        else:
            rows[i] = prepared
            say(prepared)
    try:
        client = Client(address, timeout=connect_timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        raise BatchError(f"cannot connect to the Dask scheduler at {address}: {exc}") from None
    try:
        if to_send:
            try:
                client.wait_for_workers(1, timeout=worker_timeout)
            except (TimeoutError, OSError) as exc:
                raise BatchError(
                    f"the Dask scheduler at {address} has no workers (waited "
                    f"{worker_timeout:g} s): start one with `dask worker {address}` ({exc})"
                ) from None
        futures = client.map(run_job, [job for _, job in to_send], pure=False)
        index = {future.key: i for future, (i, _) in zip(futures, to_send, strict=True)}
        for future in dask_as_completed(futures):
            i = index[future.key]
            try:
                row = future.result()
            except Exception as exc:
                hint = " (is robocell installed on the workers?)" * isinstance(exc, ImportError)
                row = error_row(jobs[i], f"dask: {type(exc).__name__}: {exc}{hint}")
            rows[i] = row
            say(row)
    finally:
        client.close()
    return [r for r in rows if r is not None]

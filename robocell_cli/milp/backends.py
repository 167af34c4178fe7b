"""MILP backends: a small Protocol, a registry, and OR-Tools MathOpt implementations.

Two MILP solvers that ship with OR-Tools, reached through ``ortools.math_opt``:

- ``scip``  (GSCIP): the default.  On the small example cells both solve every MILP in
  under 0.15 s (HiGHS about twice as fast in total, docs/model.md), but on cells of
  real-line size SCIP is 2-4x faster and solves much denser collision sets to optimality
  (docs/benchmarks.md): that decides.  Honours ``--threads``.
- ``highs`` (HiGHS): deterministic; MathOpt rejects any thread setting, so none is
  passed and ``--threads`` does not apply.

CP-SAT is not offered: through MathOpt it returned wrong answers on these MILPs labelled
optimal (time MILPs reported infeasible or stuck at the bound on tau, energies 0.1-0.5 %
above the optimum), its handling of continuous variables being approximate.

Every backend is deterministic by default: one thread and a fixed random seed.  The energy
data of a model (the objective, and the rows of its movement energies) reaches the solver
rounded to :data:`SOLVER_SIGNIFICANT_BITS` significant bits (:func:`solver_numbers`), so that
a cell gives the same answer on every processor (docs/model.md, "Same answer on every
processor").

Solvers are silent and interruptible (docs/reliability.md): while one runs, file descriptors
1 and 2 point at ``/dev/null`` (:func:`silenced_output`; HiGHS prints to stdout from C++
on large models whatever its options say), and the solve runs in a helper thread while the
calling thread waits, so that a signal (Ctrl-C, or SIGTERM turned into an exception by the
CLI) reaches Python at once: the solver is then stopped through MathOpt's interrupter and
:class:`SolveInterrupted` raised, carrying the best solution found so far.
"""

from __future__ import annotations

import contextlib
import datetime
import math
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from robocell_cli.errors import BackendError as BackendError
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.result import SolveResult, SolveStatus


@dataclass(frozen=True)
class SolveOptions:
    """Limits and tolerances of a solve.

    Attributes
    ----------
    time_limit
        Wall-clock limit, s (``None``: no limit).
    relative_gap
        Stop when the relative gap is below this (default 1e-6).
    threads
        Solver threads (1: deterministic). Ignored by ``highs``.
    seed
        Random seed.
    deadline
        ``time.perf_counter()`` by which a run of many solves must end (``None``: none);
        each solve gets the time left, at most ``time_limit``
        (:meth:`seconds_for_a_solve`).
    """

    time_limit: float | None = 60.0
    relative_gap: float = 1e-6
    threads: int = 1
    seed: int = 0
    deadline: float | None = None

    def seconds_for_a_solve(self) -> float | None:
        """The time limit of the next solve, s: ``time_limit``, cut to the time left
        before ``deadline`` (at least :data:`LEAST_SOLVE_SECONDS`, so that a solve
        started just before it still reads its model and reports)."""
        if self.deadline is None:
            return self.time_limit
        left = max(self.deadline - time.perf_counter(), LEAST_SOLVE_SECONDS)
        return left if self.time_limit is None else min(self.time_limit, left)

    def out_of_time(self) -> bool:
        """Whether the ``deadline`` has passed."""
        return self.deadline is not None and time.perf_counter() >= self.deadline


LEAST_SOLVE_SECONDS = 0.01
"""Shortest time limit a solve is given, s."""


class Backend(Protocol):
    """A MILP solver.

    Every backend takes the solve's :class:`SolveHooks` (interrupt, progress, hint, bound
    overrides, node limit): a backend that cannot honour one must still accept it, so that
    no caller has to know which backend it has (a registered backend that dropped the
    interrupt would run on after Ctrl-C).
    """

    name: str

    def solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None = None
    ) -> SolveResult:
        """Solve ``model`` within ``options``, with ``hooks`` (``None``: none)."""
        ...


class SolveInterrupted(KeyboardInterrupt):
    """A solve stopped by a signal or Ctrl-C (a ``KeyboardInterrupt``, so that nothing that
    catches ``Exception`` swallows it).

    Attributes
    ----------
    result
        The solve's outcome when it stopped: the best solution found so far (status
        ``feasible``), or ``no_solution``.
    """

    def __init__(self, result: SolveResult) -> None:
        super().__init__("the solve was interrupted")
        self.result = result


_STOP_SIGNALS = {signal.SIGINT, signal.SIGTERM}

INTERRUPT_GRACE_S = 0.5
"""How long an interrupted solve is given to stop before it is left behind, s."""

_running: set[object] = set()


_stop_signal: int | None = None


def request_stop(signum: int) -> None:
    """Record that the process was asked to stop by signal ``signum`` (from a handler).

    A running solve checks the record every 50 ms and stops, even if the exception the
    handler raised was swallowed (a signal handled while a finaliser runs: Python prints
    and ignores the exception); every later solve is refused the same way.
    """
    global _stop_signal
    _stop_signal = signum


_defer_depth = 0


def stop_deferred() -> bool:
    """Whether a signal handler should only record the stop (:func:`request_stop`) and
    return: true inside a solve, which checks the record at safe points.  Raising an
    exception from a handler while native code calls back into Python (OR-Tools' import,
    its protocol buffers) prints a traceback there instead of unwinding cleanly."""
    return _defer_depth > 0


def _check_stop() -> None:
    if _stop_signal is not None:
        raise KeyboardInterrupt


@contextlib.contextmanager
def _deferring_stops() -> Iterator[None]:
    global _defer_depth
    _defer_depth += 1
    try:
        _check_stop()
        yield
        _check_stop()  # a stop requested while the solve ended
    finally:
        _defer_depth -= 1


def stop_signal() -> int | None:
    """The signal recorded by :func:`request_stop`, or ``None``."""
    return _stop_signal


def solves_running() -> bool:
    """Whether a solver thread is still running (e.g. one left behind by an interrupt)."""
    return bool(_running)


_silence_lock = threading.Lock()
_silence_depth = 0
_saved_fds: list[int] = []


@contextlib.contextmanager
def silenced_output() -> Iterator[None]:
    """Point file descriptors 1 and 2 at ``/dev/null`` for the duration, then restore them.

    Solver libraries write from C/C++ straight to the descriptors, past ``sys.stdout``; only
    redirecting the descriptors silences them.  Nested and concurrent uses (threads) share
    one redirection, undone when the last one ends.
    """
    global _silence_depth
    with _silence_lock:
        if _silence_depth == 0:
            for stream in (sys.stdout, sys.stderr):
                with contextlib.suppress(Exception):
                    stream.flush()
            try:
                saved = [os.dup(1), os.dup(2)]
            except OSError:  # no descriptor 1 or 2 to silence
                saved = []
            if saved:
                devnull = os.open(os.devnull, os.O_WRONLY)
                os.dup2(devnull, 1)
                os.dup2(devnull, 2)
                os.close(devnull)
            _saved_fds[:] = saved
        _silence_depth += 1
    try:
        yield
    finally:
        with _silence_lock:
            _silence_depth -= 1
            if _silence_depth == 0 and _saved_fds:
                out, err = _saved_fds
                os.dup2(out, 1)
                os.dup2(err, 2)
                os.close(out)
                os.close(err)
                _saved_fds.clear()


def write_stderr(text: str) -> None:
    """Write ``text`` to standard error, even while :func:`silenced_output` points
    descriptor 2 at ``/dev/null`` (a progress line reported from inside a solve goes to
    the saved descriptor, the real stderr).

    Where ``sys.stderr`` is not descriptor 2 (a test's captured stream) it is written as
    usual.
    """
    with _silence_lock:
        try:
            real = sys.stderr.fileno() == 2
        except (AttributeError, OSError, ValueError):
            real = False
        if real and _saved_fds:
            sys.stderr.flush()
            os.write(_saved_fds[1], text.encode(sys.stderr.encoding or "utf-8", "replace"))
            return
    sys.stderr.write(text)
    sys.stderr.flush()


def _run_interruptibly(
    solve: Callable[[Any], Any], interrupter: Any
) -> tuple[Any, BaseException | None]:
    """Run ``solve(interrupter)`` in a helper thread, silenced, while this thread waits.

    Returns ``(result, None)``; if this thread is interrupted (``KeyboardInterrupt`` or any
    other exception raised by a signal handler) the solver is stopped through
    ``interrupter`` and ``(result or None, the exception)`` returned once it has stopped.
    """
    box: dict[str, Any] = {}
    _running.add(thread_key := object())
    done = threading.Event()  # waited on, not Thread.join: an interrupted join can mark a
    # live thread as finished (CPython issue 90882)

    def work() -> None:
        # signals go to the waiting thread, which runs Python's handlers
        signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        try:
            box["result"] = solve(interrupter)
        except BaseException as exc:
            box["error"] = exc
        finally:
            _running.discard(thread_key)
            done.set()

    thread = threading.Thread(target=work, name="robocell-milp-solve", daemon=True)
    stopped: BaseException | None = None
    with silenced_output():
        try:
            _check_stop()
            thread.start()
            while not done.wait(0.05):
                _check_stop()
        except BaseException as exc:  # Ctrl-C or a signal handler's exception
            stopped = exc
            interrupter.interrupt()
            # SCIP stops within milliseconds; HiGHS (through MathOpt) ignores the
            # interrupter and runs on until its time limit: it is left behind, and the CLI
            # ends the process without waiting for it (solves_running)
            done.wait(INTERRUPT_GRACE_S)
    if stopped is None and "error" in box:
        raise box["error"]
    return box.get("result"), stopped


class Interrupt:
    """A thread-safe switch that stops every solve it is passed to (via :class:`SolveHooks`).

    ``interrupt()`` may be called from any thread; a solve started after it returns at once
    (status ``feasible`` or ``no_solution``), one running returns its best solution so far.
    """

    def __init__(self) -> None:
        self._flag = threading.Event()
        self._lock = threading.Lock()
        self._attached: list[Any] = []

    def interrupt(self) -> None:
        """Stop the attached solves and every later one."""
        with self._lock:
            self._flag.set()
            for solver_interrupter in self._attached:
                solver_interrupter.interrupt()

    @property
    def is_set(self) -> bool:
        """Whether :meth:`interrupt` was called."""
        return self._flag.is_set()

    def linked(self) -> Interrupt:
        """A new switch that this one also sets (now, if set already); setting it leaves
        this one alone (e.g. to stop one part of a run early)."""
        child = Interrupt()
        self._attach(child)
        return child

    def _attach(self, solver_interrupter: Any) -> None:
        with self._lock:
            self._attached.append(solver_interrupter)
            if self._flag.is_set():
                solver_interrupter.interrupt()

    def _detach(self, solver_interrupter: Any) -> None:
        with self._lock:
            self._attached.remove(solver_interrupter)


NATIVE_NOISE = ("SCIPcatchEvent does not support", "gscip_event_handler.cc")
"""Lines OR-Tools 9.15's SCIP wrapper prints to fd 2 whenever a solve has an interrupter or a
callback (a harmless failed event registration), filtered by :func:`quiet_native_noise`."""


@contextmanager
def quiet_native_noise(patterns: Sequence[str] = NATIVE_NOISE) -> Iterator[None]:
    """Drop the lines of the process's fd 2 that contain one of ``patterns`` while inside.

    The solvers write from C++ straight to file descriptor 2, past ``sys.stderr``; this
    points fd 2 at a pipe and forwards every other line to the original stderr, in order.
    Process-wide: meant for a CLI run, not for use in a library that shares the process.
    """
    import os

    try:
        original = os.dup(2)
    except OSError:  # no fd 2 at all: nothing to filter
        yield
        return
    read_end, write_end = os.pipe()
    os.dup2(write_end, 2)
    os.close(write_end)

    def forward() -> None:
        with os.fdopen(read_end, "rb") as pipe:
            for line in pipe:
                if not any(p.encode() in line for p in patterns):
                    os.write(original, line)

    thread = threading.Thread(target=forward, name="stderr-filter", daemon=True)
    thread.start()
    try:
        yield
    finally:
        sys.stderr.flush()
        os.dup2(original, 2)  # closes the pipe's last write end: the forwarder ends
        thread.join(timeout=5.0)
        os.close(original)


ProgressHook = Callable[[float, float], None]
"""Called during a solve with (objective of the best solution, best bound); NaN if none."""


@dataclass
class SolveHooks:
    """Optional extras of a :class:`MathOptBackend` solve (used by the anytime solve).

    Attributes
    ----------
    hint
        A value for every variable of the model (e.g. the incumbent): the solver starts
        from it where it supports hints (SCIP, HiGHS).
    bounds
        Variable index -> (lb, ub) replacing the model's bounds for this solve (e.g. binaries
        fixed at the incumbent's values), without copying the model.
    node_limit
        Branch-and-bound node limit: a deterministic work limit (``None``: none).
    on_progress
        Called with (best objective, best bound) whenever either changes during the solve
        (SCIP only; HiGHS reports nothing until it ends).
    interrupt
        Stops the solve from another thread.
    """

    hint: Sequence[float] | None = None
    bounds: dict[int, tuple[float, float]] = field(default_factory=dict)
    node_limit: int | None = None
    on_progress: ProgressHook | None = None
    interrupt: Interrupt | None = None


class MathOptBackend:
    """A solver reached through OR-Tools MathOpt."""

    def __init__(self, name: str, solver_type: str, supports_threads: bool = True) -> None:
        self.name = name
        self._solver_type = solver_type
        self._supports_threads = supports_threads

    def solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None = None
    ) -> SolveResult:
        """Translate and solve; map MathOpt's termination onto :class:`SolveStatus`.

        Raises
        ------
        SolveInterrupted
            On Ctrl-C or a stop request (:func:`request_stop`) in this thread.
        BackendError
            If the solver fails.
        """
        with _deferring_stops():
            return self._solve(model, options, hooks)

    def _solve(
        self, model: LinearModel, options: SolveOptions, hooks: SolveHooks | None
    ) -> SolveResult:
        from ortools.math_opt.python import mathopt  # lazy: 0.3 s import

        hooks = hooks or SolveHooks()
        _check_stop()
        m = mathopt.Model.from_model_proto(_model_proto(model, hooks.bounds))
        xs = list(m.variables())  # in the order of their ids: the model's indices
        _check_stop()

        params = mathopt.SolveParameters(
            relative_gap_tolerance=options.relative_gap,
            random_seed=options.seed,
            enable_output=False,
        )
        seconds = options.seconds_for_a_solve()
        if seconds is not None:
            params.time_limit = datetime.timedelta(seconds=seconds)
        if self._supports_threads:
            params.threads = options.threads
        if self._solver_type == "GSCIP":
            # SCIP would otherwise take over SIGINT and SIGTERM while it solves and swallow
            # them; robocell stops it through the interrupter instead
            params.gscip.bool_params["misc/catchctrlc"] = False
        solver_type = getattr(mathopt.SolverType, self._solver_type)
        extra = _hook_arguments(mathopt, xs, hooks, params, self._solver_type == "GSCIP")
        started = time.perf_counter()
        from ortools.util.python.solve_interrupter import SolveInterrupter

        try:
            interrupter = extra.get("interrupter") or SolveInterrupter()
            others = {k: v for k, v in extra.items() if k != "interrupter"}
            result, stopped = _run_interruptibly(
                lambda stop: mathopt.solve(
                    m, solver_type, params=params, interrupter=stop, **others
                ),
                interrupter,
            )
        except Exception as exc:  # MathOpt hides the real message in __context__
            cause = exc.__context__ or exc
            raise BackendError(f"{self.name}: {cause}") from None
        finally:
            if hooks.interrupt is not None and "interrupter" in extra:
                hooks.interrupt._detach(extra["interrupter"])
        elapsed = time.perf_counter() - started
        if stopped is not None:
            partial = (
                self._result(result, xs, elapsed, mathopt)
                if result is not None
                else SolveResult(SolveStatus.NO_SOLUTION, solver=self.name, message="interrupted")
            )
            raise SolveInterrupted(partial) from stopped
        return self._result(result, xs, elapsed, mathopt)

    def _result(self, result: Any, xs: list[Any], elapsed: float, mathopt: Any) -> SolveResult:
        """The :class:`SolveResult` of MathOpt's ``result``."""

        reason = result.termination.reason
        has_solution = result.has_primal_feasible_solution()
        R = mathopt.TerminationReason
        if reason == R.OPTIMAL:
            status = SolveStatus.OPTIMAL
        elif reason in (R.INFEASIBLE, R.INFEASIBLE_OR_UNBOUNDED):
            status = SolveStatus.INFEASIBLE
        elif has_solution:
            status = SolveStatus.FEASIBLE
        elif reason in (R.NO_SOLUTION_FOUND, R.FEASIBLE):
            status = SolveStatus.NO_SOLUTION
        else:
            status = SolveStatus.ERROR
        values: list[float] = []
        objective_value = math.nan
        if has_solution and status.has_solution:
            solution = result.variable_values()
            values = [float(solution[x]) for x in xs]
            objective_value = float(result.objective_value())
        try:
            bound = float(result.best_objective_bound())
        except Exception:  # not every termination carries a bound
            bound = math.nan
        return SolveResult(
            status=status,
            objective=objective_value,
            bound=bound,
            solve_seconds=elapsed,
            solver=self.name,
            values=values,
            message=f"{reason.name.lower()}"
            + (f" ({result.termination.detail})" if result.termination.detail else ""),
        )


SOLVER_SIGNIFICANT_BITS = 30
"""Significant bits of the energy data a solver is given: the objective's coefficients and
constant, and the coefficients and bounds of every row that holds a movement energy
(the tangents, eq. 3.37).  A relative rounding of at most 2**-30 (about 9e-10).

Why: a physics cell's energy data is computed with BLAS (least-squares fits, convex
envelopes, the estimator), whose kernels differ by processor (AVX-512 on Intel, AVX2 on
AMD), so the same cell gives energy coefficients that differ by up to 4e-12 relative
(median 1e-14; measured on the physics cells' MILPs under two OpenBLAS kernels of one
machine).  SCIP's choice among equally good schedules follows those last bits, and the
loop's next simulation then finds other collisions: the answers differed by 0.02 %.
Rounded to a grid of 1e-9 to 2e-9 relative (over 200 times the largest difference seen) the
numbers are the same under both kernels, and so were the six physics runs' documents.
The time structure (durations, windows, the cycle time) is left exact: it is the same on
every processor, and rounding it would break the tightness of the energy MILP at the time
optimum.  1e-9 of an energy is far below every tolerance that reads one (the checker's
1e-6, the tangents' 0.1 %)."""


def solver_numbers(values: Sequence[float]) -> list[float]:
    """``values`` rounded to :data:`SOLVER_SIGNIFICANT_BITS` significant bits (to nearest,
    ties to even; zero and infinities unchanged).

    Exact IEEE operations only (frexp, a power-of-two scaling, rint, ldexp), so the result
    is the same on every processor for the same input.
    """
    array = np.asarray(values, dtype=float)
    if array.size == 0:
        return []
    finite = np.isfinite(array)
    mantissa, exponent = np.frexp(np.where(finite, array, 0.0))
    scale = float(1 << SOLVER_SIGNIFICANT_BITS)
    rounded = np.ldexp(np.rint(mantissa * scale) / scale, exponent)
    out: list[float] = np.where(finite, rounded, array).tolist()
    return out


def _model_proto(model: LinearModel, bounds: dict[int, tuple[float, float]]) -> Any:
    """MathOpt's ``ModelProto`` of ``model``, with ``bounds`` replacing variables' bounds.

    Built as flat arrays (C++-backed repeated fields) rather than through MathOpt's Python
    model, whose per-term objects took ten times as long (1.1 s against 0.11 s for the
    24,783 rows of a 12-robot master): the anytime solve translates a model for every
    neighbourhood.  Variable and row ids are the model's indices; zero coefficients are
    left out; the energy data is rounded (:data:`SOLVER_SIGNIFICANT_BITS`).
    """
    from ortools.math_opt import model_pb2  # lazy, with mathopt

    proto = model_pb2.ModelProto(name=model.name)
    variables = proto.variables
    variables.ids.extend(range(len(model.variables)))
    lower, upper = [], []
    for index, v in enumerate(model.variables):
        lb, ub = bounds.get(index, (v.lb, v.ub))
        lower.append(lb)
        upper.append(ub)
    variables.lower_bounds.extend(lower)
    variables.upper_bounds.extend(upper)
    variables.integers.extend([v.integer for v in model.variables])
    variables.names.extend([v.name for v in model.variables])
    rows = proto.linear_constraints
    rows.ids.extend(range(len(model.constraints)))
    energy = {i for i, v in enumerate(model.variables) if v.energy}
    lower_rows = [c.lb for c in model.constraints]
    upper_rows = [c.ub for c in model.constraints]
    row_ids: list[int] = []
    column_ids: list[int] = []
    coefficients: list[float] = []
    energy_rows: list[int] = []
    energy_terms: list[int] = []  # positions in ``coefficients`` of the energy rows' terms
    for r, c in enumerate(model.constraints):
        # the matrix is row-major with ascending columns within a row
        terms = sorted((i, k) for i, k in c.terms.items() if k)
        held = bool(energy) and any(i in energy for i, _ in terms)
        if held:
            energy_rows.append(r)
        for i, k in terms:
            if held:
                energy_terms.append(len(coefficients))
            row_ids.append(r)
            column_ids.append(i)
            coefficients.append(k)
    # the energy data rounded in one pass (one call per row cost 10 us a row)
    for r, lb, ub in zip(
        energy_rows,
        solver_numbers([lower_rows[r] for r in energy_rows]),
        solver_numbers([upper_rows[r] for r in energy_rows]),
        strict=True,
    ):
        lower_rows[r], upper_rows[r] = lb, ub
    for at, k in zip(
        energy_terms, solver_numbers([coefficients[at] for at in energy_terms]), strict=True
    ):
        coefficients[at] = k
    rows.lower_bounds.extend(lower_rows)
    rows.upper_bounds.extend(upper_rows)
    rows.names.extend([c.name for c in model.constraints])
    matrix = proto.linear_constraint_matrix
    matrix.row_ids.extend(row_ids)
    matrix.column_ids.extend(column_ids)
    matrix.coefficients.extend(coefficients)
    objective = proto.objective
    objective.maximize = model.sense == "max"
    objective.offset = solver_numbers([model.objective.constant])[0]
    terms = sorted((i, k) for i, k in model.objective.terms.items() if k)
    objective.linear_coefficients.ids.extend([i for i, _ in terms])
    objective.linear_coefficients.values.extend(solver_numbers([k for _, k in terms]))
    return proto


def _hook_arguments(
    mathopt: Any, xs: list[Any], hooks: SolveHooks, params: Any, callbacks: bool
) -> dict[str, Any]:
    """MathOpt's keyword arguments for the hooks (hint, interrupter, progress callback)."""
    extra: dict[str, Any] = {}
    if hooks.node_limit is not None:
        params.node_limit = hooks.node_limit
    if hooks.hint is not None:
        hint = mathopt.SolutionHint(
            variable_values={x: float(value) for x, value in zip(xs, hooks.hint, strict=True)}
        )
        extra["model_params"] = mathopt.ModelSolveParameters(solution_hints=[hint])
    if hooks.interrupt is not None:
        from ortools.util.python.solve_interrupter import SolveInterrupter

        interrupter = SolveInterrupter()
        hooks.interrupt._attach(interrupter)
        extra["interrupter"] = interrupter
    if hooks.on_progress is not None and callbacks:
        report = hooks.on_progress
        last: list[tuple[float, float]] = []

        def callback(data: Any) -> Any:
            stats = data.mip_stats
            now = (float(stats.primal_bound), float(stats.dual_bound))
            if not last or now != last[-1]:
                last[:] = [now]
                report(*(x if math.isfinite(x) else math.nan for x in now))
            return mathopt.CallbackResult()

        extra["callback_reg"] = mathopt.CallbackRegistration(
            events={mathopt.Event.MIP_NODE},
            mip_node_filter=mathopt.SparseVectorFilter(filtered_items=set()),
        )
        extra["cb"] = callback
    return extra


_BACKENDS: dict[str, Callable[[], Backend]] = {
    "scip": lambda: MathOptBackend("scip", "GSCIP"),
    "highs": lambda: MathOptBackend("highs", "HIGHS", supports_threads=False),
}

DEFAULT_BACKEND = "scip"


def register_backend(name: str, factory: Callable[[], Backend]) -> None:
    """Make a backend selectable by name."""
    _BACKENDS[name] = factory


def backend_names() -> list[str]:
    """Registered backend names."""
    return sorted(_BACKENDS)


def get_backend(name: str) -> Backend:
    """The backend called ``name``; :class:`BackendError` listing the known ones."""
    try:
        return _BACKENDS[name]()
    except KeyError:
        raise BackendError(
            f"unknown solver {name!r}; choose one of {', '.join(backend_names())}"
        ) from None

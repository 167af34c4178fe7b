"""The one place that turns robocell's errors into ``error: ...`` lines and exit codes.

Every command runs inside :func:`reported_errors` (or is decorated with
:func:`handles_errors`): a :class:`~robocell_cli.errors.RobocellError` becomes its message
on stderr and its exit code (0 success, 1 failed, 2 bad input or options), never a
traceback.  Option names in messages are shown as the CLI's flags.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import wraps
from typing import TYPE_CHECKING, Any, NoReturn, ParamSpec, TypeVar

import typer

if TYPE_CHECKING:
    from rich.console import Console

from robocell_cli.errors import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    BackendError,
    EnergyDataError,
    EstimatorError,
    EstimatorModelError,
    InputError,
    OptionsError,
    RobocellError,
    SimulatorError,
)
from robocell_cli.io import INPUT_LIMIT_PHRASE, InputTooLargeError

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAILED",
    "EXIT_OK",
    "LazyConsole",
    "UsageError",
    "fail",
    "flag",
    "handles_errors",
    "messages",
    "reported_errors",
]

P = ParamSpec("P")
R = TypeVar("R")


class LazyConsole:
    """A :class:`rich.console.Console` created (and rich imported) when first used, so
    that commands that print nothing through it start without rich.

    ``width``, if given, is asked for the width at every use (``None``: the terminal's), so
    that a ``COLUMNS`` set after the console was made (a test's runner) still applies.
    """

    def __init__(self, width: Callable[[], int | None] | None = None, **options: Any) -> None:
        self._options = options
        self._width = width
        self._console: Any = None

    @property
    def console(self) -> Console:
        """The console itself (created now if it was not)."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(**self._options)
        if self._width is not None:
            width = self._width()
            if width is not None:
                self._console.width = width
        return self._console

    def __getattr__(self, name: str) -> Any:
        return getattr(self.console, name)


# user strings (cell, robot, vertex, zone names) are printed literally: no rich markup, no
# emoji codes (``C2:M:`` must not become an emoji)
stderr = LazyConsole(stderr=True, highlight=False, soft_wrap=True, markup=False, emoji=False)
"""The console for messages (errors, warnings, progress)."""

_FLAGS = {"simulator_options": "--simulator-option"}
"""Options whose flag is not ``--`` plus the name with dashes."""

INPUT_LIMIT_FLAG = "--max-input-mib"
"""The global option that raises the input size limit (cli/app.py)."""

NO_SOLUTION_ADVICE = "raise --time-limit or loosen --gap"
"""What to try when the solver found no schedule within its limits."""


class UsageError(OptionsError):
    """A bad command-line value or combination, its message written with the flags."""

    def __init__(self, message: str) -> None:
        super().__init__(OptionsError.literal(message))


def flag(name: str) -> str:
    """The command-line flag of option ``name`` (``time_limit`` -> ``--time-limit``)."""
    return _FLAGS.get(name, "--" + name.replace("_", "-"))


def with_input_limit_advice(line: str) -> str:
    """``line`` with the option that raises the input limit, if it reports that limit."""
    if INPUT_LIMIT_PHRASE not in line:
        return line
    return f"{line}; raise it with `robocell {INPUT_LIMIT_FLAG} MIB COMMAND ...`"


def messages(exc: RobocellError, file: object | None = None) -> list[str]:
    """The lines reporting ``exc``; ``file`` (the input being worked on) names it."""
    where = f"{file}: " if file is not None else ""
    if isinstance(exc, OptionsError):
        return exc.render({name: flag(name) for name in exc.names}).splitlines()
    if isinstance(exc, InputTooLargeError):
        return [with_input_limit_advice(line) for line in str(exc).splitlines()]
    if isinstance(exc, InputError):
        return str(exc).splitlines()
    if isinstance(exc, EnergyDataError):
        return [f"{where}energy data: {p}" for p in exc.problems]
    if isinstance(exc, SimulatorError):  # an answer over the input limit says how to raise it
        lines = f"{where}simulator: {exc}".splitlines()
        return [with_input_limit_advice(line) for line in lines]
    if isinstance(exc, EstimatorModelError | BackendError) or exc.exit_code == EXIT_BAD_INPUT:
        return str(exc).splitlines()
    if isinstance(exc, EstimatorError):
        return [f"{where}estimator: {exc}"]
    return [f"{where}{line}" for line in str(exc).splitlines()]


def fail(message: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    """Print ``error: MESSAGE`` (each line) to stderr and exit with ``code``."""
    for line in message.splitlines() or [""]:
        stderr.print(f"error: {line}", markup=False)
    raise typer.Exit(code)


EXIT_INTERRUPTED = 130
"""Interrupted by Ctrl-C (SIGINT): 128 + 2."""
EXIT_TERMINATED = 143
"""Stopped by SIGTERM: 128 + 15."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread as Ctrl-C raises ``KeyboardInterrupt``."""


def _on_signal(signum: int, frame: object) -> None:
    from robocell_cli.milp.backends import request_stop, stop_deferred

    request_stop(signum)
    if stop_deferred():  # in a solve: it stops at its next check (within 50 ms)
        return
    raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def install_signal_handlers() -> None:
    """Handle SIGTERM like SIGINT: an exception that unwinds the program.

    Unwinding stops a running solver through its interrupter, kills a ``command``
    simulator's program, stops ``batch`` workers and leaves output files untouched (they are
    written atomically at the end); :func:`reported_errors` then prints one line.  The
    signal is also recorded (``milp.backends.request_stop``), so that a solve stops even
    when the exception is lost (raised inside a finaliser, where Python ignores it).
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, _on_signal)
        signal.signal(signal.SIGTERM, _on_signal)


def _by_sigterm(exc: BaseException | None) -> bool:
    seen = 0
    while exc is not None and seen < 10:
        if isinstance(exc, Terminated):
            return True
        exc = exc.__cause__ or exc.__context__
        seen += 1
    return False


def exit_interrupted(exc: BaseException) -> NoReturn:
    """One line and exit 130 (Ctrl-C) or 143 (SIGTERM)."""
    from robocell_cli.milp.backends import stop_signal

    if stop_signal() == signal.SIGTERM or _by_sigterm(exc):
        fail("interrupted by SIGTERM", EXIT_TERMINATED)
    fail("interrupted by Ctrl-C (SIGINT)", EXIT_INTERRUPTED)


@contextmanager
def reported_errors(file: object | None = None) -> Iterator[None]:
    """Turn robocell's errors into messages and exit codes (no tracebacks); Ctrl-C and
    SIGTERM into one line and exit 130 or 143."""
    try:
        yield
    except KeyboardInterrupt as exc:
        exit_interrupted(exc)
    except RobocellError as exc:
        from robocell_cli.milp.backends import stop_signal

        if stop_signal() is not None:
            exit_interrupted(exc)
        fail("\n".join(messages(exc, file)), exc.exit_code)
    except Exception as exc:
        from robocell_cli.milp.backends import stop_signal

        # a signal can surface as another exception (an import interrupted midway
        # becomes an ImportError): once a stop was requested, report the stop
        if stop_signal() is not None and not isinstance(exc, typer.Exit):
            exit_interrupted(exc)
        raise


def handles_errors(func: Callable[P, R]) -> Callable[P, R]:
    """Decorator form of :func:`reported_errors` for a command."""

    @wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        with reported_errors():
            return func(*args, **kwargs)

    return wrapper

"""Shared CLI plumbing: option types, consoles, KEY=VALUE options (errors: cli/errors.py)."""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable, Iterable
from typing import Annotated, Any

import typer

from robocell_cli.cli.errors import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    LazyConsole,
    UsageError,
    fail,
    handles_errors,
    reported_errors,
    stderr,
)

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAILED",
    "EXIT_OK",
    "PROGRESS_SECONDS_VARIABLE",
    "JsonFlag",
    "ProgressLines",
    "SimulatorOptions",
    "StudyQuiet",
    "UsageError",
    "check_outputs",
    "echo_json",
    "echo_line",
    "fail",
    "handles_errors",
    "is_interactive",
    "parse_key_values",
    "plot_option_check",
    "plural",
    "reported_errors",
    "require_robot_models",
    "stderr",
    "stdout",
]

SimulatorOptions = Annotated[
    list[str] | None,
    typer.Option(
        "--simulator-option",
        "-S",
        metavar="KEY=VALUE",
        help="KEY=VALUE option for the simulator (e.g. program=./sim.py); repeatable.",
    ),
]
JsonFlag = Annotated[bool, typer.Option("--json", help="Machine output on stdout.")]
StudyQuiet = Annotated[
    bool,
    typer.Option(
        "--quiet", "-q", help="No progress on stderr, no tables on stdout (only --json or files)."
    ),
]
"""``-q`` of the studies (experiment, pareto)."""

REDIRECTED_WIDTH = 140
"""Width of the results written to a file or a pipe, unless ``COLUMNS`` says otherwise."""


def results_width() -> int | None:
    """The width results are laid out for: the terminal's (``None``) when stdout is one,
    else ``COLUMNS`` if set, else :data:`REDIRECTED_WIDTH`."""
    if sys.stdout.isatty():
        return None
    columns = os.environ.get("COLUMNS", "")
    return int(columns) if columns.isdigit() and int(columns) > 0 else REDIRECTED_WIDTH


stdout = LazyConsole(
    highlight=False,
    soft_wrap=True,
    markup=False,
    emoji=False,
    width=results_width,
)
"""The console for results (tables, reports); rich is imported when it first prints."""


def plural(n: int, word: str, many: str | None = None) -> str:
    """``n`` and ``word`` in the right number: ``1 vertex``, ``2 vertices`` (``many``), or
    ``word`` + ``s``."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


def echo_line(text: str) -> None:
    """One line of plain text on stdout (no rich: a command that only prints lines, such as
    ``validate``, never imports it)."""
    sys.stdout.write(text + "\n")


def parse_key_values(items: list[str] | None, option: str) -> dict[str, str]:
    """``["a=1", "b=x y"]`` -> ``{"a": "1", "b": "x y"}``; UsageError naming ``option``."""
    out: dict[str, str] = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"{option} expects KEY=VALUE, got {item!r}")
        out[key.strip()] = value
    return out


def check_outputs(
    *options: tuple[str, object | None], inputs: Iterable[object | None] = ()
) -> None:
    """Refuse, before any work, output paths that cannot be written (exit 2): paths that
    are not writable, an output that is one of the command's ``inputs`` (it would replace
    it), and two options naming one file.

    ``options`` are ``(option name, path or None)`` pairs, e.g. ``("--out", out)``;
    ``inputs`` are the command's input files, which no output may be (``io.same_file``).
    """
    from robocell_cli.io import check_not_an_input, check_output_path, same_file

    sources = [str(path) for path in inputs if path is not None]
    given = [(option, str(path)) for option, path in options if path is not None]
    for k, (option, path) in enumerate(given):
        check_output_path(path, option)
        check_not_an_input(path, sources, option)
        for other, earlier in given[:k]:
            if same_file(path, earlier):
                raise UsageError(f"{other} and {option} name the same file {path!r}")


def require_robot_models(cell: Any, path: object, what: str) -> None:
    """UsageError (exit 2) when ``cell`` has no robot models, which the estimator needs."""
    if not any(robot.model is not None for robot in cell.robots):
        raise UsageError(
            f"{path}: this cell has no robot models; {what} needs them (give each robot a "
            "model: preset or parameters, docs/cell-format.md), or use measured energy"
        )


def is_interactive() -> bool:
    """Whether stderr is a terminal: progress (written to stderr) displays only then,
    whatever stdout is (a file, a pipe, JSON for another program)."""
    return sys.stderr.isatty()


PROGRESS_SECONDS_VARIABLE = "ROBOCELL_PROGRESS_SECONDS"
"""Environment variable: the seconds between two progress lines in a log (default 5)."""
DEFAULT_PROGRESS_SECONDS = 5.0


def progress_seconds() -> float:
    """The seconds between two progress lines when stderr is not a terminal: the
    ``ROBOCELL_PROGRESS_SECONDS`` environment variable if it is a number >= 0, else 5."""
    try:
        seconds = float(os.environ.get(PROGRESS_SECONDS_VARIABLE, DEFAULT_PROGRESS_SECONDS))
    except ValueError:
        return DEFAULT_PROGRESS_SECONDS
    return seconds if seconds >= 0 else DEFAULT_PROGRESS_SECONDS


class ProgressLines:
    """Progress as plain lines on stderr, for a terminal and for a log alike.

    On a terminal every line is shown.  When stderr is not a terminal (a log file, a CI
    job) a line is shown at most every :func:`progress_seconds` seconds (the first one at
    once, the others dropped in between), as plain text: no live display, no control
    characters.  With ``quiet`` nothing is shown.

    Parameters
    ----------
    quiet
        ``-q`` was given.
    interactive
        Whether stderr is a terminal (default :func:`is_interactive`).
    clock
        Seconds of a monotonic clock (a test's own clock).
    """

    def __init__(
        self,
        quiet: bool,
        interactive: bool | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.shown = not quiet
        terminal = is_interactive() if interactive is None else interactive
        self._every = 0.0 if terminal else progress_seconds()
        self._clock = clock
        self._last: float | None = None
        self._lock = threading.Lock()  # the anytime solve reports from its solving threads

    def __call__(self, line: str) -> None:
        """Show ``line`` unless quiet or too soon after the previous one (in a log)."""
        if not self.shown:
            return
        with self._lock:
            now = self._clock()
            if self._last is not None and now - self._last < self._every:
                return
            self._last = now
            # plain text, without rich: the line as it is, and no rich to import for it;
            # to the real stderr also from inside a solve, whose output is silenced
            from robocell_cli.milp.backends import write_stderr

            write_stderr(line + "\n")


def echo_json(text: str) -> None:
    """Write machine output to stdout unchanged."""
    sys.stdout.write(text if text.endswith("\n") else text + "\n")
    sys.stdout.flush()


def plot_option_check(path: object) -> None:
    """Reject a --plot path that is neither .png nor .svg before any work is done."""
    if path is not None and str(path).lower().rsplit(".", 1)[-1] not in ("png", "svg"):
        raise UsageError(f"--plot FILE must end in .png or .svg, got {str(path)!r}")

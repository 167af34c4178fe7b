"""robocell's errors: one hierarchy, each class with the exit code the CLI gives it.

Every error robocell expects (bad input, missing energy data, a failing simulator, solver
or estimator) is a :class:`RobocellError`.  The library raises them with messages that
name the file, vertex or option and what is wrong, never a command-line flag; the CLI maps
them to ``error: ...`` lines and exit codes in one place (:mod:`robocell_cli.cli.errors`).

Exit codes: 0 success; 1 no schedule exists or none was found, a check failed, a simulator
or the estimator failed; 2 bad input or options.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

EXIT_OK = 0
"""Success."""
EXIT_FAILED = 1
"""No schedule exists or none was found; a check found violations; a regression; a
simulator or the estimator failed."""
EXIT_BAD_INPUT = 2
"""Bad input or options."""


class RobocellError(Exception):
    """Base of every error robocell expects; :attr:`exit_code` is what the CLI exits with."""

    exit_code: ClassVar[int] = EXIT_FAILED


@dataclass(frozen=True)
class Problem:
    """One problem in an input file: where (file, line, column, path in the document), what."""

    file: str
    line: int | None
    column: int | None
    path: str
    message: str

    def __str__(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        return f"{where}: {self.path + ': ' if self.path else ''}{self.message}"


class InputError(RobocellError):
    """Bad input: one or more problems, each reported on its own line (exit 2)."""

    exit_code = EXIT_BAD_INPUT

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))

    @classmethod
    def at(cls, file: object, message: str, line: int | None = None) -> InputError:
        """One problem with a whole file (or one line of it)."""
        return cls([Problem(str(file), line, None, "", message)])


class OptionsError(RobocellError, ValueError):
    """A bad option value or combination (exit 2).

    ``template`` names options as ``{name}`` fields (``"give {cycle} or {relax}, not
    both"``); ``str()`` shows the option names as they are in Python, and :meth:`render`
    lets the CLI show them as its flags.
    """

    exit_code = EXIT_BAD_INPUT

    def __init__(self, template: str, *names: str) -> None:
        self.template = template
        self.names = names
        super().__init__(self.render({}))

    @staticmethod
    def literal(text: object) -> str:
        """``text`` as part of a template (its braces escaped)."""
        return str(text).replace("{", "{{").replace("}", "}}")

    def render(self, spelling: Mapping[str, str]) -> str:
        """The message with each option called as ``spelling`` says (default: its name)."""
        return self.template.format(**{n: spelling.get(n, n) for n in self.names})


class EnergyDataError(RobocellError):
    """The cell lacks what the energy MILP needs; ``problems`` lists each vertex's gap."""

    exit_code = EXIT_BAD_INPUT

    def __init__(self, problems: list[str]) -> None:
        self.problems = problems
        super().__init__("\n".join(problems))


class NoScheduleError(RobocellError):
    """No schedule exists for what was asked, or none was found within the limits.

    Attributes
    ----------
    shortest_cycle : float or None
        The shortest cycle time at which a schedule does exist, s, where it was worked out
        (e.g. with every movement's speed free, when a uniform speed has none).
    """

    def __init__(self, message: str, shortest_cycle: float | None = None) -> None:
        super().__init__(message)
        self.shortest_cycle = shortest_cycle


class SimulatorError(RobocellError):
    """A simulator failed or answered something unusable; the message says which and why."""


class BackendError(RobocellError):
    """A MILP backend could not be used (unknown name, bad option, solver failure)."""

    exit_code = EXIT_BAD_INPUT


class EstimatorError(RobocellError):
    """The estimator cannot estimate a cell; the message says which vertex and why."""


class EstimatorModelError(EstimatorError, ValueError):
    """An estimator model (JSON) is invalid; the message names the file and the problem."""

    exit_code = EXIT_BAD_INPUT


class DatasetError(EstimatorError, ValueError):
    """An estimator training data set (CSV) is unusable; the message says why."""

    exit_code = EXIT_BAD_INPUT


class BatchError(RobocellError):
    """A batch could not be run at all (Dask missing, scheduler unreachable)."""

    exit_code = EXIT_BAD_INPUT

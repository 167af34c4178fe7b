"""The choices of the CLI's options, as types that ``--help`` lists and shell completion knows.

typer turns a ``Literal`` annotation into a choice: ``--help`` shows ``<energy|time>``,
completion offers the values and a bad value exits 2 with ``Invalid value for '--objective':
'x' is not one of 'energy', 'time'.``  The fixed choices are the ``Literal`` types of
:mod:`robocell_cli.solve.options`; the solvers and simulators are the registered names, read
when a command that takes them is built.  The values stay plain strings, so the public API
(:class:`~robocell_cli.solve.options.OptimiseOptions`) is unchanged and validates them again.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

import typer

from robocell_cli.milp.backends import backend_names
from robocell_cli.simulators import available
from robocell_cli.solve.options import (
    CutsMode,
    EnergyChoice,
    ExperimentEnergy,
    Objective,
    TimeBaseline,
)

__all__ = [
    "CutsMode",
    "EnergyChoice",
    "ExperimentEnergy",
    "Objective",
    "SimulatorChoice",
    "SimulatorName",
    "SolverChoice",
    "SolverName",
    "TimeBaseline",
    "TimeLimit",
]

if TYPE_CHECKING:
    SolverChoice = str
    SimulatorChoice = str
else:
    # Literal of the names known now (a tuple subscript is the Literal of its items)
    SolverChoice = Literal[tuple(backend_names())]
    SimulatorChoice = Literal[("auto", *available())]

SIMULATOR_HELP = (
    "Simulator: auto (physics for cells with robot models, else replay) or a registered one."
)

SimulatorName = Annotated[SimulatorChoice, typer.Option("--simulator", help=SIMULATOR_HELP)]

SolverName = Annotated[SolverChoice, typer.Option("--solver", help="MILP backend.")]
"""``--solver`` of the commands that optimise (default: ``OptimiseOptions().solver``)."""

TimeLimit = Annotated[
    float | None,
    typer.Option("--time-limit", help="Time limit of each optimisation (its whole run), s."),
]
"""``--time-limit`` of the studies (default: ``OptimiseOptions().time_limit``)."""

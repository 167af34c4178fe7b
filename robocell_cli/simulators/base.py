"""The simulator registry: built-in simulators and the ``robocell.simulators`` entry points.

Implementations register under a name (:func:`register`); third-party packages register
through the ``robocell.simulators`` entry-point group, whose entries point at a factory
``(options: dict[str, str]) -> Simulator``.  The protocol itself and the data it exchanges
are in :mod:`robocell_cli.solve.simulator` (re-exported here).  Built-in factories import
their module only when used, so a heavy simulator costs nothing unless chosen.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from robocell_cli.solve.simulator import (
    Collision,
    Measurement,
    PathFault,
    RunOutcome,
    SimulatedVertex,
    SimulationResult,
    Simulator,
    SimulatorError,
)

__all__ = [
    "ENTRY_POINT_GROUP",
    "Collision",
    "Measurement",
    "PathFault",
    "RunOutcome",
    "SimulatedVertex",
    "SimulationResult",
    "Simulator",
    "SimulatorError",
    "available",
    "create",
    "default_for",
    "register",
]

if TYPE_CHECKING:
    from importlib.metadata import EntryPoints

    from robocell_cli.cell.model import Cell

ENTRY_POINT_GROUP = "robocell.simulators"

SimulatorFactory = Callable[[dict[str, str]], Simulator]


def _builtin(module: str) -> SimulatorFactory:
    def factory(options: dict[str, str]) -> Simulator:
        mod: Any = importlib.import_module(f"robocell_cli.simulators.{module}")
        return mod.factory(options)

    return factory


_REGISTRY: dict[str, SimulatorFactory] = {
    name: _builtin(name) for name in ("replay", "command", "physics")
}


def entry_points(group: str) -> EntryPoints:
    """The entry points of ``group``: :func:`importlib.metadata.entry_points`, imported only
    when a simulator name is not built in (start-up)."""
    from importlib import metadata

    return metadata.entry_points(group=group)


def register(name: str, factory: SimulatorFactory) -> None:
    """Register a simulator factory under ``name``."""
    _REGISTRY[name] = factory


def available() -> list[str]:
    """Names of the registered and entry-point simulators."""
    names = set(_REGISTRY)
    names.update(ep.name for ep in entry_points(group=ENTRY_POINT_GROUP))
    return sorted(names)


def default_for(cell: Cell) -> str:
    """``physics`` for cells with robot models, else ``replay`` (cells with measured data)."""
    return "physics" if any(robot.model is not None for robot in cell.robots) else "replay"


def create(name: str, options: dict[str, str] | None = None) -> Simulator:
    """Instantiate the simulator called ``name``.

    Raises
    ------
    SimulatorError
        If no simulator has that name (the message lists the known ones).
    """
    options = options or {}
    if name in _REGISTRY:
        return _REGISTRY[name](options)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name == name:
            factory = ep.load()
            sim = factory(options)
            if not isinstance(sim, Simulator):
                raise SimulatorError(f"entry point {name!r} did not return a Simulator")
            return sim
    raise SimulatorError(f"unknown simulator {name!r}; known: {', '.join(available())}")

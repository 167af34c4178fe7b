"""Reading a schedule JSON file (as ``Result.to_dict`` or ``Schedule.to_json`` write it).

The document is validated as a whole before a :class:`Schedule` is built from it: strict
types (``"5"`` is no duration), no unknown keys at any level, every problem located by
its JSON path (``robots[1].vertices[0].movement``), as cells are (docs/cell-format.md).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from robocell_cli.cell.load import dotted_path, pydantic_message
from robocell_cli.errors import InputError, Problem
from robocell_cli.io import read_json
from robocell_cli.schedule.model import Schedule

_Number = Annotated[float, Field(allow_inf_nan=False)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class _Vertex(_Strict):
    """A scheduled vertex (:class:`~robocell_cli.schedule.model.ScheduledVertex`)."""

    name: str
    start: _Number
    prior_wait: _Number
    movement: _Number
    post_wait: _Number
    complementary_wait: _Number
    speed: _Number | None = None
    energy: _Number | None = None
    movement_energy: _Number | None = None
    energy_source: str | None = None
    idle_mode: str | None = None
    position: str | None = None
    path: str | None = None
    successor: str | None = None


class _Robot(_Strict):
    """One robot's cycle (:class:`~robocell_cli.schedule.model.RobotSchedule`)."""

    name: str
    kind: Literal["robot", "entity"] = "robot"
    cycle_start: _Number = 0.0
    initial_wait: _Number = 0.0
    vertices: list[_Vertex]
    energy: _Number | None = None


class _Energy(_Strict):
    milp: _Number | None = None
    evaluated: _Number | None = None
    simulated: _Number | None = None


class _Check(_Strict):
    ok: bool
    energy: _Number | None = None
    violations: list[str] = []


class _CycleBasis(_Strict):
    basis: str
    rederived: list[str] = []


class _Document(_Strict):
    """A schedule document: the schedule and what a result states about it
    (``Result.to_dict``, with ``anytime`` from ``optimise --anytime``).  The solve's own
    records (iterations, collisions, the anytime history) are kept as given."""

    cell: str
    cycle_time: _Number
    robots: list[_Robot]
    resolutions: list[list[str]] = []
    objective: Literal["energy", "time"] | None = None
    status: str | None = None
    energy: _Energy | None = None
    gap: _Number | None = None
    bound: _Number | None = None
    solver: str | None = None
    solve_seconds: _Number | None = None
    solver_message: str | None = None
    units: dict[str, str] | None = None
    collisions: list[dict[str, Any]] = []
    check: _Check | None = None
    shortest_feasible_cycle_time: _Number | None = None
    shortest_cycle_proven: bool | None = None
    notes: list[str] = []
    conflicting_constraints: list[str] = []
    cycle_time_basis: _CycleBasis | None = None
    resolved: list[str] = []
    iterations: list[dict[str, Any]] = []
    stopped: str | None = None
    simulated_cycle_time: _Number | None = None
    anytime: dict[str, Any] | None = None


def load_schedule(path: str | Path) -> Schedule:
    """Read a schedule JSON file.

    Raises
    ------
    InputError
        If the file is unreadable, not JSON (or nested deeper than
        :data:`~robocell_cli.io.MAX_JSON_DEPTH`), not a schedule or holds none; a document
        that breaks the format gives one problem per violation, located by its JSON path.
    """
    data = read_json(path)
    if not isinstance(data, dict) or "robots" not in data or "cycle_time" not in data:
        raise InputError.at(path, "not a schedule: expected an object with cycle_time and robots")
    if data["cycle_time"] is None or not data["robots"]:
        raise InputError.at(path, f"holds no schedule (status {data.get('status')!r})")
    try:
        _Document.model_validate(data)
    except ValidationError as exc:
        raise InputError(
            [
                Problem(str(path), None, None, dotted_path(tuple(err["loc"])), _message(err))
                for err in exc.errors()
            ]
        ) from None
    try:
        return Schedule.from_dict(data)
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError.at(path, f"not a schedule: {exc}") from None


def _message(err: Any) -> str:
    # the cells' hint for unknown keys points at the cell schema, not a schedule's keys
    if err["type"] == "extra_forbidden":
        return "unknown key (check its spelling)"
    return pydantic_message(err)

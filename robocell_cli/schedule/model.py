"""Schedules: what every vertex does in one cycle, independent of how it was found.

A schedule is produced by the MILPs, checked by :mod:`robocell_cli.solve.checker`, run by the
simulators and written as JSON.  Times are seconds within one cycle of length
``cycle_time``; a vertex's phases are (thesis section 2.1, model notes)::

    N (prior wait)  [start - prior_wait, start]
    M (movement)    [start, start + movement]
    W (post-wait and complementary wait)
                    [start + movement, start + movement + post_wait + complementary_wait]

Each robot's dummy vertex (its cycle start) is given by ``cycle_start`` and
``initial_wait`` (the dummy's post-wait, phase W ``[cycle_start, cycle_start+initial_wait]``).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from robocell_cli.cell.graph import WHOLE_PHASE, CellGraph, Choice, Resolution, Window
from robocell_cli.cell.model import Phase


@dataclass(frozen=True)
class ScheduledVertex:
    """One vertex in a schedule. Durations in s, energy in J, speed in %."""

    name: str
    start: float
    prior_wait: float
    movement: float
    post_wait: float
    complementary_wait: float
    speed: float | None = None
    energy: float | None = None
    """Energy of the vertex in J: movement plus its waits (None where unknown)."""
    movement_energy: float | None = None
    energy_source: str | None = None
    idle_mode: str | None = None
    """Power-saving mode of the W phase (None: motors on)."""
    position: str | None = None
    """Chosen position (robots with alternatives; None otherwise)."""
    path: str | None = None
    """Label of the chosen path into the vertex (robots with alternatives)."""
    successor: str | None = None
    """The vertex done next (robots with alternatives; the closing vertex's successor is
    the first of the next cycle)."""

    def interval(self, phase: Phase) -> tuple[float, float]:
        """The phase's time interval (s), not wrapped into the cycle."""
        if phase == "N":
            return self.start - self.prior_wait, self.start
        if phase == "M":
            return self.start, self.start + self.movement
        end = self.start + self.movement
        return end, end + self.post_wait + self.complementary_wait

    @property
    def end(self) -> float:
        """End of the W phase, s."""
        return self.interval("W")[1]


@dataclass(frozen=True)
class RobotSchedule:
    """One robot's (or entity's) cycle in a schedule."""

    name: str
    kind: str
    cycle_start: float
    initial_wait: float
    vertices: tuple[ScheduledVertex, ...]
    energy: float | None = None


@dataclass(frozen=True)
class Schedule:
    """A whole cell's cycle.

    Immutable: :meth:`with_speeds` and :func:`dataclasses.replace` derive changed copies.

    Attributes
    ----------
    cell
        Cell name.
    cycle_time
        omega, s.
    robots
        Per robot, in cell order.
    resolutions
        Collision resolutions the schedule claims to respect, as
        ``[vertex, phase, vertex, phase]`` name lists (:func:`resolution_entry`), with each
        side's alternative (``position:NAME``, ``path:LABEL`` or ``""``) where one is
        conditional, and then each side's window (``"0.25..0.6"``) where one is a part of
        its phase (a fractional cut).
    """

    cell: str
    cycle_time: float
    robots: tuple[RobotSchedule, ...]
    resolutions: tuple[tuple[str, ...], ...] = ()
    _index: dict[str, ScheduledVertex] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        # the fields are frozen; the name index is derived from them once
        self._index.update((v.name, v) for robot in self.robots for v in robot.vertices)

    def vertex(self, name: str) -> ScheduledVertex:
        """The scheduled vertex called ``name``."""
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"vertex {name!r} not in the schedule") from None

    def with_speeds(self, speeds: Mapping[str, float | None]) -> Schedule:
        """A copy with the joint-speed limits (%) of the vertices named in ``speeds``."""
        robots = tuple(
            replace(
                robot,
                vertices=tuple(
                    replace(v, speed=speeds[v.name]) if v.name in speeds else v
                    for v in robot.vertices
                ),
            )
            for robot in self.robots
        )
        return replace(self, robots=robots)

    def phase_interval(self, graph: CellGraph, index: int, phase: Phase) -> tuple[float, float]:
        """Interval of a phase of graph vertex ``index`` (dummies included), s."""
        gv = graph.vertices[index]
        if gv.is_dummy:
            robot = self.robots[gv.robot]
            if phase == "W":
                return robot.cycle_start, robot.cycle_start + robot.initial_wait
            return robot.cycle_start, robot.cycle_start
        return self.vertex(gv.name).interval(phase)

    def chose(self, graph: CellGraph, index: int, choice: Choice) -> bool:
        """Whether this schedule chose alternative ``choice`` of graph vertex ``index``
        (always true for ``()``: a zone side without an alternative)."""
        if not choice:
            return True
        kind, k = choice
        gv = graph.vertices[index]
        sv = self.vertex(gv.name)
        if kind == "position":
            return sv.position == gv.positions[k].name
        return sv.path == gv.paths[k].label

    def chosen_resolution(
        self, graph: CellGraph, first: str, first_phase: Phase, second: str, second_phase: Phase
    ) -> Resolution:
        """The resolution of a collision between two phases in this schedule.

        A declared zone on these phases whose alternatives the schedule chose, if any; else
        each side of a robot with alternatives is conditioned on what was chosen there (the
        path for N and M, the position for W), so the cut binds only for those choices.
        """
        res = graph.resolution(first, first_phase, second, second_phase)
        for zone in graph.collision_zones:
            same = (zone.first, zone.first_phase, zone.second, zone.second_phase) == (
                res.first,
                res.first_phase,
                res.second,
                res.second_phase,
            )
            swapped = (zone.second, zone.second_phase, zone.first, zone.first_phase) == (
                res.first,
                res.first_phase,
                res.second,
                res.second_phase,
            )
            if (same or swapped) and (
                self.chose(graph, zone.first, zone.first_choice)
                and self.chose(graph, zone.second, zone.second_choice)
            ):
                return zone
        return Resolution(
            res.first,
            res.first_phase,
            res.second,
            res.second_phase,
            self._made_choice(graph, res.first, res.first_phase),
            self._made_choice(graph, res.second, res.second_phase),
        )

    def _made_choice(self, graph: CellGraph, index: int, phase: Phase) -> Choice:
        gv = graph.vertices[index]
        if not gv.chooses:
            return ()
        sv = self.vertex(gv.name)
        if phase == "W":
            return ("position", gv.position(sv.position or "").index)
        return ("path", gv.path(sv.path or "").index)

    def resolution_objects(self, graph: CellGraph) -> list[Resolution]:
        """:attr:`resolutions` as graph resolutions.

        An entry is ``[vertex, phase, vertex, phase]``, optionally followed by each side's
        alternative, ``position:NAME``, ``path:LABEL`` or ``""`` (robots with alternatives),
        and then each side's window ``LO..HI`` (a fractional cut; absent: whole phases).
        """
        out = []
        for entry in self.resolutions:
            a, pa, b, pb = entry[:4]
            res = graph.resolution(a, pa, b, pb)  # type: ignore[arg-type]
            if len(entry) >= 6:
                windows = (
                    (parse_window(entry[6]), parse_window(entry[7]))
                    if len(entry) == 8
                    else (WHOLE_PHASE, WHOLE_PHASE)
                )
                res = Resolution(
                    res.first,
                    res.first_phase,
                    res.second,
                    res.second_phase,
                    _parse_choice(graph, res.first, entry[4]),
                    _parse_choice(graph, res.second, entry[5]),
                    *windows,
                )
            out.append(res)
        return out

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "cell": self.cell,
            "cycle_time": self.cycle_time,
            "robots": [
                {**asdict(robot), "vertices": [_vertex_dict(v) for v in robot.vertices]}
                for robot in self.robots
            ],
            "resolutions": [list(r) for r in self.resolutions],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Schedule:
        """Inverse of :meth:`to_dict`; ``KeyError``/``TypeError`` on a malformed dict."""
        robots = [
            RobotSchedule(
                name=r["name"],
                kind=r.get("kind", "robot"),
                cycle_start=float(r.get("cycle_start", 0.0)),
                initial_wait=float(r.get("initial_wait", 0.0)),
                vertices=tuple(ScheduledVertex(**v) for v in r["vertices"]),
                energy=r.get("energy"),
            )
            for r in data["robots"]
        ]
        return cls(
            cell=data["cell"],
            cycle_time=float(data["cycle_time"]),
            robots=tuple(robots),
            resolutions=tuple(_resolution(x) for x in data.get("resolutions", [])),
        )

    def to_json(self) -> str:
        """Indented JSON text."""
        return json.dumps(self.to_dict(), indent=2)


def choice_text(graph: CellGraph, index: int, choice: Choice) -> str:
    """``position:NAME``, ``path:LABEL`` or ``""``: a resolution side's alternative."""
    if not choice:
        return ""
    kind, k = choice
    v = graph.vertices[index]
    return f"position:{v.positions[k].name}" if kind == "position" else f"path:{v.paths[k].label}"


def window_text(window: Window) -> str:
    """``"0.25..0.6"``: a resolution side's window as written in a schedule (exact floats)."""
    return f"{window[0]!r}..{window[1]!r}"


def parse_window(text: str) -> Window:
    """Inverse of :func:`window_text`; ``ValueError`` naming the text if malformed."""
    lo, sep, hi = text.partition("..")
    try:
        if not sep:
            raise ValueError
        window = (float(lo), float(hi))
    except ValueError:
        raise ValueError(f"a phase window is written 'LO..HI', got {text!r}") from None
    if not 0.0 <= window[0] <= window[1] <= 1.0:
        raise ValueError(f"a phase window needs 0 <= LO <= HI <= 1, got {text!r}")
    return window


def resolution_entry(graph: CellGraph, res: Resolution) -> tuple[str, ...]:
    """A resolution as a schedule lists it: four names; six with the sides' alternatives
    where one is conditional; eight with the sides' windows where one is a part of its
    phase (old schedules, whole phases, read and write exactly as before)."""
    entry = [
        graph.vertices[res.first].name,
        res.first_phase,
        graph.vertices[res.second].name,
        res.second_phase,
    ]
    if res.first_choice or res.second_choice or not res.whole:
        entry += [
            choice_text(graph, res.first, res.first_choice),
            choice_text(graph, res.second, res.second_choice),
        ]
    if not res.whole:
        entry += [window_text(res.first_window), window_text(res.second_window)]
    return tuple(entry)


def _parse_choice(graph: CellGraph, index: int, text: str) -> Choice:
    if not text:
        return ()
    kind, _, name = text.partition(":")
    v = graph.vertices[index]
    if kind == "position":
        return ("position", v.position(name).index)
    if kind == "path":
        return ("path", v.path(name).index)
    raise KeyError(f"unknown alternative {text!r} (expected position:NAME or path:LABEL)")


CHOICE_KEYS = ("position", "path", "successor")
"""A scheduled vertex's alternatives; written only for robots with alternatives."""


def _vertex_dict(v: ScheduledVertex) -> dict[str, Any]:
    """A vertex as JSON: without the alternatives' keys where there are none, so schedules
    of cells without alternatives read exactly as before."""
    out = asdict(v)
    if all(out[k] is None for k in CHOICE_KEYS):
        for k in CHOICE_KEYS:
            del out[k]
    return out


def _resolution(names: Any) -> tuple[str, ...]:
    """A resolution entry: four names, six with each side's alternative, eight with each
    side's window as well."""
    entry = tuple(str(x) for x in names)
    if len(entry) not in (4, 6, 8):
        raise TypeError(f"a resolution has 4, 6 or 8 entries, got {len(entry)}")
    if len(entry) == 8:
        parse_window(entry[6])
        parse_window(entry[7])
    return entry

"""The cell description: pydantic v2 models of the YAML format.

Every model forbids unknown keys, so a typo in a cell file is an error rather than a
silently ignored setting.  Field constraints hold single values; the one model-level
validator on :class:`Cell` checks cross-references (names, links, collision zones, cycles
of links that no cycle time can satisfy).

Units are SI throughout: durations in seconds (s), energy in joules (J), power in watts (W),
joint-speed limits in percent of the robot's maximum joint speed, joint positions in degrees,
base positions in metres.  The thesis's symbols are given in each field's description.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Iterator, Sequence
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    Strict,
    field_validator,
    model_validator,
)

from robocell_cli.physics.robot_parameters import PRESET_NAMES, PresetName, RobotParameters

Phase = Literal["N", "M", "W"]
"""Operation phase of a vertex: N prior wait, M movement, W post-wait and complementary wait."""

LinkType = Literal[
    "finish_to_start",
    "start_to_start",
    "end_to_start",
    "start_to_end",
    "end_to_end",
    "leave_to_start",
    "leave_to_end",
    "start_to_leave",
    "end_to_leave",
    "leave_to_leave",
]
"""How a link relates its two vertices (see :class:`Link`)."""

NAME_PATTERN = r"^[A-Za-z0-9_][A-Za-z0-9_.\- ]*$"
"""Names of robots and vertices: letters, digits, ``_ . -`` and spaces (no ``:``, which
separates a vertex from a phase in the ``VERTEX:PHASE`` shorthand)."""

# The ranges below are what a robotic cell can physically mean AND what the MILP solvers
# take: SCIP and HiGHS refuse coefficients beyond 1e20 and lose precision well before, so
# every product of a time, a power and an energy coefficient is kept at most about 1e14.
MAX_SECONDS = 1e6
"""Longest time the format accepts (durations, waits, offsets, the safety gap, the cycle
time), s: 11.6 days, far beyond any cell's cycle (seconds to hours); it keeps a power
times a time within MAX_WATTS * MAX_SECONDS = 1e12 J."""

MIN_DURATION_S = 1e-3
"""Shortest positive duration (movements, samples, the cycle time), s: a robot controller
interpolates every 1-12 ms, so no movement is shorter; it keeps a profile's 1/t terms and
tangent slopes within MAX_JOULES / MIN_DURATION_S (1e12 W per term)."""

MAX_WATTS = 1e6
"""Largest power, W: 1 MW, a hundred times what the largest industrial robot draws."""

MAX_JOULES = 1e9
"""Largest movement energy, J (a sample's, or a term |q_k| t^k of an energy profile over the
vertex's durations): 278 kWh, a million times a heavy robot's movement; with
MIN_DURATION_S the tangent cuts' slopes stay below 13 terms x 6 x 1e12 W, about 1e14."""

MAX_PROFILE_COEFFICIENT = 1e15
"""Largest |q_k| of an energy profile, J s^-k: enough for any degree over the allowed
durations, and small enough that every term |q_k| t^k stays a finite float for t in
[MIN_DURATION_S, MAX_SECONDS] (at most 1e15 x 1e36), so the term check cannot overflow."""

Name = Annotated[str, Field(min_length=1, max_length=200, pattern=NAME_PATTERN)]
Seconds = Annotated[float, Field(ge=0, le=MAX_SECONDS, allow_inf_nan=False)]
PositiveSeconds = Annotated[float, Field(ge=MIN_DURATION_S, le=MAX_SECONDS, allow_inf_nan=False)]
Watts = Annotated[float, Field(ge=0, le=MAX_WATTS, allow_inf_nan=False)]
Joules = Annotated[float, Field(ge=0, le=MAX_JOULES, allow_inf_nan=False)]
ProfileCoefficient = Annotated[
    float,
    Field(ge=-MAX_PROFILE_COEFFICIENT, le=MAX_PROFILE_COEFFICIENT, allow_inf_nan=False),
]
SpeedPercent = Annotated[float, Field(gt=0, le=100, allow_inf_nan=False)]


class CellCrossReferenceError(Exception):
    """Raised by :meth:`Cell.check_references` with every cross-rule violation found.

    It is deliberately not a ``ValueError``: pydantic then lets it through unchanged, and it
    keeps the exact location of each problem (``links[2].to``), which a ``ValueError`` raised
    from a model validator would lose.

    Attributes
    ----------
    problems
        ``(location, message)`` pairs; a location is a tuple of keys and list indices.
    """

    def __init__(self, problems: list[tuple[tuple[str | int, ...], str]]) -> None:
        self.problems = problems
        super().__init__("; ".join(f"{_dotted(loc)}: {msg}" for loc, msg in problems))


def _dotted(loc: tuple[str | int, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


class StrictModel(BaseModel):
    """Base of every model of the format: unknown keys are errors, types are strict, and
    models are immutable (derive changed cells with ``model_copy``).

    Strict types (pydantic strict mode): a number must be a YAML number (``"5"`` and
    ``yes`` are not seconds), a boolean a YAML boolean (``1`` is not ``true``), a string a
    string.  Integers are accepted where a float is expected.
    """

    model_config = ConfigDict(
        extra="forbid", populate_by_name=True, strict=True, frozen=True, defer_build=True
    )


class Operation(StrictModel):
    """One Process Simulate operation grouped into a vertex.

    A plain string in YAML is shorthand for ``{name: STRING}``.
    """

    name: Annotated[str, Field(min_length=1, description="Operation name in Process Simulate.")]
    point: str | None = Field(default=None, description="Location (point) the robot approaches.")
    zone: Literal["fine", "coarse"] = Field(
        default="fine",
        description="How the point is approached: fine stops at it, coarse blends past it.",
    )
    joints: list[float] | None = Field(
        default=None,
        min_length=1,
        max_length=12,
        description="Joint positions at the point, degrees (used by the physics simulator).",
    )

    @model_validator(mode="before")
    @classmethod
    def _from_string(cls, data: Any) -> Any:
        return {"name": data} if isinstance(data, str) else data


class DurationBounds(StrictModel):
    """Movement duration bounds of a vertex, seconds.

    ``min`` is the duration at the highest joint-speed limit (thesis: dm_min, underlined dm),
    ``max`` the duration at the lowest one (dm_max, overlined dm).
    """

    min: PositiveSeconds = Field(description="dm_min: duration at the max speed limit, s.")
    max: PositiveSeconds = Field(description="dm_max: duration at the min speed limit, s.")

    @model_validator(mode="after")
    def _ordered(self) -> DurationBounds:
        if self.min > self.max:
            raise ValueError(f"min ({self.min} s) must not exceed max ({self.max} s)")
        return self


class Sample(StrictModel):
    """One measurement of a vertex's movement at a joint-speed limit."""

    speed: SpeedPercent = Field(description="Joint-speed limit, % of max joint speed.")
    duration: PositiveSeconds = Field(description="Measured movement duration, s.")
    energy: Joules | None = Field(
        default=None, description="Measured movement energy, J (absent: not measurable)."
    )


class WaitPower(StrictModel):
    """Power drawn while the robot waits at a vertex's poses, watts."""

    before: Watts = Field(description="P_N: power during the prior wait (start pose), W.")
    after: Watts = Field(description="P_W: power during post-wait and complementary wait, W.")


def _check_samples(samples: list[Sample] | None) -> list[Sample] | None:
    """Sample rules shared by vertices and paths: distinct speeds, durations falling as the
    speed rises, energy for every sample or none."""
    if samples is None:
        return None
    speeds = [s.speed for s in samples]
    if len(set(speeds)) != len(speeds):
        raise ValueError(f"speed limits must be distinct, got {speeds}")
    ordered = sorted(samples, key=lambda s: s.speed)
    for slow, fast in itertools.pairwise(ordered):
        if fast.duration >= slow.duration:
            raise ValueError(
                f"duration must fall as speed rises: {fast.duration} s at {fast.speed} % "
                f"is not below {slow.duration} s at {slow.speed} %"
            )
    measured = [s.energy is not None for s in samples]
    if any(measured) and not all(measured):
        raise ValueError("give energy for every sample or for none")
    return samples


def _check_profile(profile: dict[int, float] | None) -> dict[int, float] | None:
    """Energy-profile rules shared by vertices and paths (each coefficient's range is its
    type's, :data:`ProfileCoefficient`)."""
    if profile is not None:
        if not profile:
            raise ValueError("give at least one degree -> coefficient")
        for degree in profile:
            if abs(degree) > 6:
                raise ValueError(f"degree {degree} outside the allowed -6..6")
    return profile


class Position(StrictModel):
    """One alternative position (robot configuration, point) at which a vertex's work is done.

    The vertex's W phase (post-wait and complementary wait) happens at the chosen position,
    so its waiting and idle-mode powers are the position's.  Exactly one position of each
    vertex is chosen per cycle (Bukata et al. 2017: a static activity's location).
    """

    name: Name = Field(description="Position name, unique in its vertex.")
    point: str | None = Field(default=None, description="Point or configuration, free text.")
    wait_power: Watts | None = Field(
        default=None,
        description="Power while waiting at this position, W (the vertex's P_W when chosen, "
        "and P_N of a prior wait before a path leaving it).",
    )
    idle_power: dict[str, Watts | None] | None = Field(
        default=None,
        description="Power per idle mode of the robot while waiting here, W, overriding the "
        "mode's default; null forbids the mode here.",
    )
    joints: list[float] | None = Field(
        default=None,
        min_length=1,
        max_length=12,
        description="Joint positions of the robot at this position, degrees (the physics "
        "simulator's end pose of the vertex's movement when chosen; absent: the last "
        "operation's joints).",
    )


class Path(StrictModel):
    """One alternative movement into a vertex: from a position of the operation before it
    to a position of this one, with its own duration bounds and energy profile.

    A vertex's paths also give its allowed predecessors (the order graph): the robot may do
    this vertex right after ``from`` only if some path leaves ``from``.
    """

    name: Name | None = Field(
        default=None, description="Path name, unique in its vertex (needed to name it in zones)."
    )
    from_: str = Field(alias="from", description="The vertex done just before (same robot).")
    from_position: str | None = Field(
        default=None,
        description="Position of `from` the path leaves (needed when `from` has two or more).",
    )
    to_position: str | None = Field(
        default=None,
        description="Position of this vertex the path reaches (needed when it has two or more).",
    )
    movement: DurationBounds | None = Field(default=None, description="Duration bounds, s.")
    samples: list[Sample] | None = Field(default=None, min_length=1)
    energy_profile: dict[Annotated[int, Strict(False)], ProfileCoefficient] | None = Field(
        default=None, description="E(d) as a Laurent polynomial, degree -> coefficient."
    )
    via: list[Operation] | None = Field(
        default=None,
        min_length=1,
        description="Via-points of the path, each with joints (degrees) and zone, for the "
        "physics simulator: the movement goes from the pose where `from` ends through them "
        "to the chosen position's pose (absent: the vertex's operations before its last).",
    )

    @field_validator("samples")
    @classmethod
    def _samples_consistent(cls, samples: list[Sample] | None) -> list[Sample] | None:
        return _check_samples(samples)

    @field_validator("energy_profile")
    @classmethod
    def _profile_finite(cls, profile: dict[int, float] | None) -> dict[int, float] | None:
        return _check_profile(profile)

    @property
    def measured(self) -> bool:
        """Whether the path carries duration data."""
        return self.movement is not None or self.samples is not None

    @property
    def has_energy_data(self) -> bool:
        """Whether the path carries energy data."""
        return self.energy_profile is not None or any(
            s.energy is not None for s in self.samples or []
        )


class Vertex(StrictModel):
    """A vertex: a non-empty ordered group of operations of one robot (thesis section 2.1)."""

    name: Name = Field(description="Vertex name, unique in the cell.")
    operations: list[Operation] = Field(
        default_factory=list,
        description="Ordered Process Simulate operations the vertex groups (the last is fine).",
    )
    movement: DurationBounds | None = Field(
        default=None,
        description="Duration bounds, s; if absent they follow from the samples at the "
        "cell's speed_limits.",
    )
    samples: list[Sample] | None = Field(
        default=None,
        min_length=1,
        description="Measured (speed %, duration s, energy J) samples.",
    )
    # degree keys may be written as strings too ("-1"), as JSON requires
    energy_profile: dict[Annotated[int, Strict(False)], ProfileCoefficient] | None = Field(
        default=None,
        description="Energy profile E(d) as a Laurent polynomial, degree -> coefficient "
        "(J s^-degree); if absent it is fitted to the samples.",
    )
    post_wait: Seconds = Field(default=0.0, description="dw_min: minimal post-wait, s.")
    prior_wait: bool = Field(
        default=False, description="Whether a prior wait dn is allowed (v in V_priorwait)."
    )
    wait_power: WaitPower | None = Field(
        default=None, description="Waiting powers P_N and P_W, W (needed for energy)."
    )
    max_stay: Seconds | None = Field(
        default=None,
        description="Upper bound on post-wait plus complementary wait (dw + dc), s.",
    )
    idle_power: dict[str, Watts | None] | None = Field(
        default=None,
        description="Power per idle mode of the robot while waiting after the movement here, "
        "W, overriding the mode's default; null forbids the mode here.",
    )
    positions: list[Position] | None = Field(
        default=None,
        min_length=1,
        description="Alternative positions of the vertex's work; exactly one is chosen.",
    )
    paths: list[Path] | None = Field(
        default=None,
        min_length=1,
        description="Alternative movements into the vertex (and so its allowed predecessors); "
        "exactly one is chosen. Absent: one path from the vertex before it in the list, "
        "given by `movement`, `samples` and `energy_profile`.",
    )

    @field_validator("samples")
    @classmethod
    def _samples_consistent(cls, samples: list[Sample] | None) -> list[Sample] | None:
        return _check_samples(samples)

    @field_validator("energy_profile")
    @classmethod
    def _profile_finite(cls, profile: dict[int, float] | None) -> dict[int, float] | None:
        return _check_profile(profile)

    @property
    def measured(self) -> bool:
        """Whether the vertex carries duration data (bounds or samples, or on every path)."""
        if self.paths is not None:
            return all(p.measured for p in self.paths)
        return self.movement is not None or self.samples is not None

    @property
    def has_energy_data(self) -> bool:
        """Whether the vertex carries energy data (a polynomial or samples with energy)."""
        if self.paths is not None:
            return all(p.has_energy_data for p in self.paths)
        return self.energy_profile is not None or any(
            s.energy is not None for s in self.samples or []
        )

    @property
    def has_alternatives(self) -> bool:
        """Whether the vertex declares positions or paths (Bukata's alternatives)."""
        return self.positions is not None or self.paths is not None

    def position_index(self, name: str | None) -> int | None:
        """Index of position ``name`` (the only one for ``None``); ``None`` if unknown."""
        positions = self.positions or []
        if name is None:
            return 0 if len(positions) <= 1 else None
        for k, p in enumerate(positions):
            if p.name == name:
                return k
        return None

    def path_label(self, index: int) -> str:
        """Label of path ``index``: its name, or ``FROM->VERTEX#k`` (k from 1) if unnamed."""
        assert self.paths is not None
        path = self.paths[index]
        return path.name or f"{path.from_}->{self.name}#{index + 1}"

    def movement_data(self, label: str | None) -> Vertex | Path:
        """What describes the movement into the vertex: the path labelled ``label`` when
        the vertex has paths (``KeyError`` if none is), else the vertex itself."""
        if self.paths is None:
            return self
        for k in range(len(self.paths)):
            if self.path_label(k) == label:
                return self.paths[k]
        raise KeyError(f"vertex {self.name!r} has no path {label!r}")

    def path_index(self, name: str) -> int | None:
        """Index of the path called ``name``; ``None`` if there is none."""
        for k, p in enumerate(self.paths or []):
            if p.name == name:
                return k
        return None


class BasePose(StrictModel):
    """Where a robot stands in the cell: position in metres, rotation about z in degrees."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    yaw: float = Field(default=0.0, description="Rotation about the vertical axis, degrees.")


class RobotModelRef(StrictModel):
    """Physical robot model for the physics simulator: a preset or inline parameters.

    Both are validated here, at load time, field by field (an error names the exact field
    of the file); the physics numerics are not imported for that.
    """

    preset: PresetName | None = Field(
        default=None, description=f"Preset id: {', '.join(PRESET_NAMES)}."
    )
    parameters: RobotParameters | None = Field(
        default=None,
        description="Inline robot parameters: a preset with fields replaced, or a complete "
        "spec (see docs/physics.md).",
    )
    payload: Annotated[float, Field(ge=0)] = Field(
        default=0.0, description="Payload carried at the flange, kg."
    )

    @model_validator(mode="after")
    def _one_source(self) -> RobotModelRef:
        if (self.preset is None) == (self.parameters is None):
            raise ValueError("give exactly one of preset or parameters")
        return self


class IdleMode(StrictModel):
    """A power-saving mode a robot may enter while waiting (e.g. brakes, bus power off)."""

    name: Name
    min_idle: Seconds = Field(description="Shortest idle time in which the mode pays, s.")
    power: Watts = Field(description="Power drawn while idle in this mode, W.")


class Robot(StrictModel):
    """A robot, or a non-robotic entity (turntable, conveyor) that has no post-wait."""

    name: Name
    kind: Literal["robot", "entity"] = "robot"
    vertices: list[Vertex] = Field(min_length=1, description="The cycle, in order.")
    model: RobotModelRef | None = None
    base: BasePose | None = None
    home: list[float] | None = Field(
        default=None, description="Joint positions at the cycle start, degrees."
    )
    idle_modes: list[IdleMode] = Field(
        default_factory=list, description="Optional power-saving modes while waiting."
    )

    def idle_mode_power(
        self, vertex: Vertex, mode: str, position: Position | None = None
    ) -> float | None:
        """Power (W) of idle ``mode`` while waiting after ``vertex`` (at ``position``, whose
        ``idle_power`` overrides the vertex's); ``None`` if forbidden there or unknown."""
        for m in self.idle_modes:
            if m.name == mode:
                overrides = dict(vertex.idle_power or {})
                if position is not None:
                    overrides.update(position.idle_power or {})
                return overrides.get(mode, m.power)
        return None

    @property
    def has_alternatives(self) -> bool:
        """Whether any vertex declares positions or paths (a free order or choices)."""
        return any(v.has_alternatives for v in self.vertices)


class PhaseRef(StrictModel):
    """A phase of a vertex. ``"VERTEX:PHASE"`` is shorthand for ``{vertex, phase}``.

    With ``position`` or ``path`` the phase counts only when that alternative of the vertex
    is chosen (a zone then applies only when both of its sides' choices are made).
    """

    vertex: str
    phase: Phase
    position: str | None = Field(
        default=None, description="Only when this position of the vertex is chosen."
    )
    path: str | None = Field(
        default=None, description="Only when this path into the vertex is chosen."
    )

    @model_validator(mode="after")
    def _one_choice(self) -> PhaseRef:
        if self.position is not None and self.path is not None:
            raise ValueError("name a position or a path, not both")
        return self

    @model_validator(mode="before")
    @classmethod
    def _from_string(cls, data: Any) -> Any:
        if isinstance(data, str):
            vertex, sep, phase = data.rpartition(":")
            if not sep:
                raise ValueError(f"expected VERTEX:PHASE (phase N, M or W), got {data!r}")
            return {"vertex": vertex.strip(), "phase": phase.strip()}
        return data


class CollisionZone(StrictModel):
    """Two phases of vertices of different robots that occupy the same space.

    They are the simulators' ground truth; the MILP gets them as resolutions only when a
    simulation finds them colliding (or all up front with ``--cuts all``).
    """

    between: tuple[PhaseRef, PhaseRef] = Field(strict=False)  # a YAML list of two phases


class PositionRef(StrictModel):
    """A position of a vertex."""

    vertex: str
    position: str


class CompatiblePositions(StrictModel):
    """An allowed pair of positions of two vertices (a handover: where one robot puts the
    part, the other must take it).  Once a pair of vertices appears in any entry, only the
    listed pairs of their positions may be chosen together."""

    between: tuple[PositionRef, PositionRef] = Field(strict=False)  # a YAML list of two


class Link(StrictModel):
    """A precedence between vertices of different robots (thesis: link (i, j) in L).

    ``finish_to_start`` (the thesis's link, eq. 3.9/3.10): j's prior wait may start
    ``offset`` s after i finished (its movement, plus its post-wait when i is robotic).
    The other types relate two events, each the ``start`` or the ``end`` of a vertex's
    movement: ``start_to_start`` means j's movement starts at least ``offset`` s after i's
    movement starts; ``end_to_start``, ``start_to_end`` and ``end_to_end`` likewise (the
    Bukata datasets' time lags between activity starts map onto these).
    A ``leave`` event is the end of the vertex's W phase, when the robot leaves it (the start
    of the next movement, whichever comes next).
    With ``height`` h, i's event is h cycles earlier: ``event_j >= event_i + offset - h*omega``.
    """

    from_: str = Field(alias="from")
    to: str
    offset: Seconds = Field(default=0.0, description="o_ij: time lag, s.")
    height: Annotated[int, Field(ge=0, le=1000)] = Field(
        default=0, description="Cycles between i and j (0: same cycle)."
    )
    type: LinkType = "finish_to_start"


class SpeedRange(StrictModel):
    """Joint-speed limits a vertex may be given, % of max joint speed."""

    min: SpeedPercent = 10.0
    max: SpeedPercent = 100.0

    @model_validator(mode="after")
    def _ordered(self) -> SpeedRange:
        if self.min > self.max:
            raise ValueError(f"min ({self.min} %) must not exceed max ({self.max} %)")
        return self


class Cell(StrictModel):
    """A robotic cell: robots and entities repeating one cycle, links and collision zones."""

    name: Name
    description: str = ""
    cycle_time: PositiveSeconds | None = Field(
        default=None,
        description="The cell's production cycle time, s (for reference; an optimisation "
        "takes its cycle time from its options, cycle or relax, or the time optimum).",
    )
    speed_limits: SpeedRange = Field(default_factory=SpeedRange)
    safety_gap: Seconds = Field(
        default=0.0, description="epsilon: minimal gap between two colliding phases, s."
    )
    cycles: Literal["anchored", "free"] = Field(
        default="anchored",
        description="anchored: every cycle starts at 0 (Process Simulate); free: each "
        "robot's cycle may be shifted (fully cyclic).",
    )
    profile_degrees: list[Annotated[int, Field(ge=-6, le=6)]] = Field(
        default_factory=lambda: [-1, 0, 1],
        min_length=1,
        description="Degrees of the Laurent polynomial fitted to samples (distinct, -6..6).",
    )

    @field_validator("profile_degrees")
    @classmethod
    def _distinct_degrees(cls, degrees: list[int]) -> list[int]:
        if len(set(degrees)) != len(degrees):
            raise ValueError(f"degrees must be distinct, got {degrees}")
        return degrees

    robots: list[Robot] = Field(min_length=1)
    links: list[Link] = Field(default_factory=list)
    collision_zones: list[CollisionZone] = Field(default_factory=list)
    compatible_positions: list[CompatiblePositions] = Field(
        default_factory=list,
        description="Allowed position pairs of two vertices (handovers); see CompatiblePositions.",
    )

    _vertex_by_name: dict[str, Vertex] | None = PrivateAttr(default=None)

    # -- lookups -------------------------------------------------------------------------

    def iter_vertices(self) -> Iterator[tuple[int, int, Robot, Vertex]]:
        """Yield ``(robot_index, vertex_index, robot, vertex)`` in cell order."""
        for r, robot in enumerate(self.robots):
            for v, vertex in enumerate(robot.vertices):
                yield r, v, robot, vertex

    def vertex_robot(self) -> dict[str, Robot]:
        """Map vertex name -> owning robot."""
        return {vertex.name: robot for _, _, robot, vertex in self.iter_vertices()}

    def find_vertex(self, name: str) -> Vertex:
        """The vertex called ``name``; ``KeyError`` if there is none."""
        if self._vertex_by_name is None:
            # built on first use: lookups by name are on every hot path (O(1), not O(V))
            self._vertex_by_name = {v.name: v for _, _, _, v in self.iter_vertices()}
        return self._vertex_by_name[name]

    def unmeasured_vertices(self) -> list[str]:
        """Vertices without durations, which a simulator with robot models must measure."""
        return [v.name for _, _, _, v in self.iter_vertices() if not v.measured]

    def duration_bounds(self, vertex: Vertex | Path) -> tuple[float, float]:
        """(dm_min, dm_max) in s of a vertex (or of one of its paths), from ``movement`` or
        the samples at the limits; over all paths for a vertex with ``paths``."""
        if isinstance(vertex, Vertex) and vertex.paths is not None:
            bounds = [self.duration_bounds(p) for p in vertex.paths]
            return min(b[0] for b in bounds), max(b[1] for b in bounds)
        if vertex.movement is not None:
            return vertex.movement.min, vertex.movement.max
        if vertex.samples is None:
            what = vertex.name if isinstance(vertex, Vertex) else f"path {vertex.name or ''}"
            raise ValueError(
                f"vertex {what!r} has no durations yet: a simulator must measure it first"
            )
        by_speed = {s.speed: s.duration for s in vertex.samples}
        return by_speed[self.speed_limits.max], by_speed[self.speed_limits.min]

    # -- the one cross-reference validator ----------------------------------------------

    @model_validator(mode="after")
    def check_references(self) -> Cell:
        """Check names, references, and cycles of links no cycle time can satisfy."""
        problems: list[tuple[tuple[str | int, ...], str]] = []
        robot_of: dict[str, int] = {}
        seen_robots: dict[str, int] = {}
        for r, robot in enumerate(self.robots):
            if robot.name in seen_robots:
                problems.append(
                    (
                        ("robots", r, "name"),
                        f"robot name {robot.name!r} already used by "
                        f"robots[{seen_robots[robot.name]}]",
                    )
                )
            seen_robots.setdefault(robot.name, r)
            for v, vertex in enumerate(robot.vertices):
                loc: tuple[str | int, ...] = ("robots", r, "vertices", v)
                if vertex.name in robot_of:
                    problems.append(
                        (
                            (*loc, "name"),
                            f"vertex name {vertex.name!r} already used in robot "
                            f"{self.robots[robot_of[vertex.name]].name!r}; names must be unique "
                            "in the cell",
                        )
                    )
                robot_of.setdefault(vertex.name, r)
                problems.extend(self._vertex_problems(robot, vertex, loc))
            if robot.has_alternatives:
                problems.extend(self._alternative_problems(r, robot))

        for k, link in enumerate(self.links):
            ends = []
            for key, name in (("from", link.from_), ("to", link.to)):
                if name not in robot_of:
                    problems.append((("links", k, key), f"unknown vertex {name!r}"))
                else:
                    ends.append(robot_of[name])
            if len(ends) == 2 and ends[0] == ends[1]:
                problems.append(
                    (
                        ("links", k),
                        f"a link joins vertices of different robots; {link.from_!r} "
                        f"and {link.to!r} both belong to {self.robots[ends[0]].name!r}",
                    )
                )

        for k, zone in enumerate(self.collision_zones):
            owners = []
            for side, ref in enumerate(zone.between):
                if ref.vertex not in robot_of:
                    problems.append(
                        (
                            ("collision_zones", k, "between", side, "vertex"),
                            f"unknown vertex {ref.vertex!r}",
                        )
                    )
                else:
                    owners.append(robot_of[ref.vertex])
            if len(owners) == 2 and owners[0] == owners[1]:
                problems.append(
                    (
                        ("collision_zones", k),
                        "a collision zone pairs vertices of two different "
                        f"robots; both belong to {self.robots[owners[0]].name!r}",
                    )
                )
            for side, ref in enumerate(zone.between):
                if ref.vertex in robot_of:
                    problems.extend(
                        self._choice_problems(ref, ("collision_zones", k, "between", side))
                    )

        for k, pair in enumerate(self.compatible_positions):
            for side, pref in enumerate(pair.between):
                where: tuple[str | int, ...] = ("compatible_positions", k, "between", side)
                if pref.vertex not in robot_of:
                    problems.append(((*where, "vertex"), f"unknown vertex {pref.vertex!r}"))
                    continue
                vertex = self.find_vertex(pref.vertex)
                if vertex.positions is None or vertex.position_index(pref.position) is None:
                    problems.append(
                        (
                            (*where, "position"),
                            f"vertex {pref.vertex!r} has no position {pref.position!r} "
                            f"(its positions: {_position_names(vertex)})",
                        )
                    )
            if pair.between[0].vertex == pair.between[1].vertex:
                problems.append(
                    (("compatible_positions", k), "the two positions must be of two vertices")
                )

        if not problems:
            cycle = self._zero_height_cycle()
            if cycle:
                problems.append(
                    (
                        ("links",),
                        "these vertices form a cycle of precedences within one "
                        "cycle (height 0) that no cycle time can satisfy: " + " -> ".join(cycle),
                    )
                )
        if problems:
            raise CellCrossReferenceError(problems)
        return self

    def _choice_problems(
        self, ref: PhaseRef, where: tuple[str | int, ...]
    ) -> list[tuple[tuple[str | int, ...], str]]:
        """A zone side naming a position or path the vertex does not have."""
        vertex = self.find_vertex(ref.vertex)
        if ref.position is not None and (
            vertex.positions is None or vertex.position_index(ref.position) is None
        ):
            return [
                (
                    (*where, "position"),
                    f"vertex {ref.vertex!r} has no position {ref.position!r} "
                    f"(its positions: {_position_names(vertex)})",
                )
            ]
        if ref.path is not None and vertex.path_index(ref.path) is None:
            names = [p.name for p in vertex.paths or [] if p.name is not None]
            return [
                (
                    (*where, "path"),
                    f"vertex {ref.vertex!r} has no path named {ref.path!r} "
                    f"(its named paths: {names or 'none'})",
                )
            ]
        return []

    def _alternative_problems(
        self, r: int, robot: Robot
    ) -> list[tuple[tuple[str | int, ...], str]]:
        """Positions, paths and the order graph of a robot with alternatives.

        Every path must join known positions of two vertices of the robot, every position
        must be reached and left by some path, and the order graph (the paths' ``from``)
        must hold a cycle through every vertex that closes at the robot's last vertex.
        """
        problems: list[tuple[tuple[str | int, ...], str]] = []
        names = {v.name: k for k, v in enumerate(robot.vertices)}
        reached: set[tuple[str, int]] = set()
        left: set[tuple[str, int]] = set()
        successors: dict[int, set[int]] = {k: set() for k in range(len(robot.vertices))}
        for k, vertex in enumerate(robot.vertices):
            loc: tuple[str | int, ...] = ("robots", r, "vertices", k)
            seen = set()
            for q, position in enumerate(vertex.positions or []):
                if position.joints is not None:
                    problems.extend(
                        _position_joint_problems(vertex, position, (*loc, "positions", q))
                    )
                if position.name in seen:
                    problems.append(
                        (
                            (*loc, "positions", q, "name"),
                            f"position name {position.name!r} used twice in {vertex.name!r}",
                        )
                    )
                seen.add(position.name)
            if vertex.positions is not None and vertex.wait_power is not None:
                problems.append(
                    (
                        (*loc, "wait_power"),
                        "a vertex with positions gives its waiting power per position "
                        "(positions[].wait_power), not wait_power",
                    )
                )
            if vertex.paths is None:
                before = robot.vertices[k - 1]
                if len(before.positions or []) > 1 or len(vertex.positions or []) > 1:
                    problems.append(
                        (
                            loc,
                            f"give paths: the movement from {before.name!r} into "
                            f"{vertex.name!r} joins a vertex with several positions, so "
                            "each path must say which positions it joins",
                        )
                    )
                    continue
                successors[k - 1 if k > 0 else len(robot.vertices) - 1].add(k)
                left.add((before.name, 0))
                reached.add((vertex.name, 0))
                continue
            for key in ("movement", "samples", "energy_profile"):
                if getattr(vertex, key) is not None:
                    problems.append(
                        (
                            (*loc, key),
                            f"a vertex with paths gives {key} per path (paths[].{key})",
                        )
                    )
            path_names: set[str] = set()
            for t, path in enumerate(vertex.paths):
                ploc = (*loc, "paths", t)
                if path.name is not None:
                    if path.name in path_names:
                        problems.append(
                            (
                                (*ploc, "name"),
                                f"path name {path.name!r} used twice in {vertex.name!r}",
                            )
                        )
                    path_names.add(path.name)
                if not path.measured and not _path_poses_known(robot, vertex, path):
                    problems.append(
                        (
                            ploc,
                            "give movement: {min, max} (s) or samples, or a robot model and "
                            "joints for every operation (and via-point) so that a simulator "
                            "can measure it",
                        )
                    )
                problems.extend(_pose_problems(vertex, path.via or [], (*ploc, "via")))
                if path.movement is None and path.samples is not None:
                    speeds = {s.speed for s in path.samples}
                    if not {self.speed_limits.min, self.speed_limits.max} <= speeds:
                        problems.append(
                            (
                                (*ploc, "samples"),
                                "without movement bounds the samples must include the "
                                "cell's speed_limits",
                            )
                        )
                if path.from_ not in names:
                    problems.append(
                        (
                            (*ploc, "from"),
                            f"unknown vertex {path.from_!r}: a path starts at a vertex of "
                            f"the same robot ({robot.name!r})",
                        )
                    )
                    continue
                if path.from_ == vertex.name and len(robot.vertices) > 1:
                    problems.append(((*ploc, "from"), "a path cannot start at its own vertex"))
                    continue
                source = robot.vertices[names[path.from_]]
                ends = []
                for key, owner, pos in (
                    ("from_position", source, path.from_position),
                    ("to_position", vertex, path.to_position),
                ):
                    if pos is not None and owner.positions is None:
                        problems.append(
                            (
                                (*ploc, key),
                                f"vertex {owner.name!r} has no positions; leave {key} out",
                            )
                        )
                        continue
                    index = owner.position_index(pos)
                    if index is None:
                        what = (
                            f"has no position {pos!r}"
                            if pos is not None
                            else "has several positions; say which one"
                        )
                        problems.append(
                            (
                                (*ploc, key),
                                f"vertex {owner.name!r} {what} (its positions: "
                                f"{_position_names(owner)})",
                            )
                        )
                        continue
                    ends.append(index)
                if len(ends) == 2:
                    left.add((source.name, ends[0]))
                    reached.add((vertex.name, ends[1]))
                    successors[names[path.from_]].add(k)
        if problems:
            return problems
        for k, vertex in enumerate(robot.vertices):
            for q, position in enumerate(vertex.positions or []):
                missing = [
                    what
                    for what, found in (("reaches", reached), ("leaves", left))
                    if (vertex.name, q) not in found
                ]
                if missing:
                    problems.append(
                        (
                            ("robots", r, "vertices", k, "positions", q),
                            f"no path {' or '.join(missing)} position {position.name!r} of "
                            f"{vertex.name!r}",
                        )
                    )
        if not problems:
            vertex_names = [v.name for v in robot.vertices]
            reason = _order_graph_obstacle(successors, vertex_names)
            if reason is not None or not _has_closing_tour(successors, len(robot.vertices)):
                problems.append(
                    (
                        ("robots", r, "vertices"),
                        f"the order graph of robot {robot.name!r} (its paths' `from`) has no "
                        "cycle that visits every vertex once and closes at its last vertex "
                        f"{robot.vertices[-1].name!r}" + (f": {reason}" if reason else ""),
                    )
                )
        return problems

    def _vertex_problems(
        self, robot: Robot, vertex: Vertex, loc: tuple[str | int, ...]
    ) -> list[tuple[tuple[str | int, ...], str]]:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        if (
            vertex.paths is None
            and not vertex.measured
            and (
                robot.model is None
                or not vertex.operations
                or any(op.joints is None for op in vertex.operations)
            )
        ):
            problems.append(
                (
                    loc,
                    "give movement: {min, max} (s) or samples, or a robot model and "
                    "joints for every operation so that a simulator can measure it",
                )
            )
        if robot.kind == "entity" and vertex.post_wait > 0:
            problems.append(
                (
                    (*loc, "post_wait"),
                    f"{robot.name!r} is an entity; entities have no post-wait (allowed: 0)",
                )
            )
        if vertex.movement is None and vertex.samples is not None:
            speeds = {s.speed for s in vertex.samples}
            missing = [s for s in (self.speed_limits.min, self.speed_limits.max) if s not in speeds]
            if missing:
                problems.append(
                    (
                        (*loc, "samples"),
                        "without movement bounds the samples must include the "
                        f"cell's speed_limits; missing {', '.join(f'{m:g} %' for m in missing)}",
                    )
                )
        if vertex.idle_power:
            modes = {m.name for m in robot.idle_modes}
            for mode in vertex.idle_power:
                if mode not in modes:
                    problems.append(
                        (
                            (*loc, "idle_power", mode),
                            f"unknown idle mode {mode!r}; robot "
                            f"{robot.name!r} has {sorted(modes) or 'none'}",
                        )
                    )
        problems.extend(_profile_term_problems(vertex, loc))
        for t, path in enumerate(vertex.paths or []):
            problems.extend(_profile_term_problems(path, (*loc, "paths", t)))
        if vertex.max_stay is not None and vertex.max_stay < vertex.post_wait:
            problems.append(
                (
                    (*loc, "max_stay"),
                    f"max_stay ({vertex.max_stay} s) is below post_wait ({vertex.post_wait} s)",
                )
            )
        return problems

    def _zero_height_cycle(self) -> list[str]:
        """Vertices on a cycle of height-0 precedences of positive length, or ``[]``.

        Every precedence within one cycle is a difference constraint between movement
        events (a vertex's movement start S and end E): ``S -> E`` by dm_min, ``E -> S`` of
        the next vertex by dw_min, and each height-0 link by its offset (plus the tail's
        minimal post-wait for finish-to-start).  A directed cycle of positive total length
        would force an event after itself: no cycle time can satisfy it.  Found by
        Bellman-Ford on longest paths.
        """
        arcs: list[tuple[tuple[str, str], tuple[str, str], float]] = []
        post_wait: dict[str, float] = {}
        for robot in self.robots:
            for vertex in robot.vertices:
                # an unmeasured movement still lasts > 0 s: a tiny positive length keeps
                # cycles through it detectable
                dm_min = self.duration_bounds(vertex)[0] if vertex.measured else 1e-6
                arcs.append(((vertex.name, "start"), (vertex.name, "end"), dm_min))
                post_wait[vertex.name] = vertex.post_wait
            if robot.has_alternatives:
                # the order is a choice: only the arcs every order has are certain
                continue
            for a, b in itertools.pairwise(robot.vertices):
                arcs.append(((a.name, "end"), (b.name, "start"), a.post_wait))
        for link in self.links:
            if link.height != 0:
                continue
            if link.type == "finish_to_start":
                arcs.append(
                    ((link.from_, "end"), (link.to, "start"), post_wait[link.from_] + link.offset)
                )
            else:
                first, _, second = link.type.partition("_to_")
                arcs.append(((link.from_, first), (link.to, second), link.offset))
        for robot in self.robots:
            for vertex in robot.vertices:
                # leaving a vertex comes at least its minimal post-wait after its movement
                arcs.append(((vertex.name, "end"), (vertex.name, "leave"), vertex.post_wait))
        nodes = {n for arc in arcs for n in arc[:2]}
        dist = dict.fromkeys(nodes, 0.0)
        parent: dict[tuple[str, str], tuple[str, str]] = {}
        changed: tuple[str, str] | None = None
        for _ in range(len(nodes)):
            changed = None
            for tail, head, weight in arcs:
                if dist[tail] + weight > dist[head] + 1e-9:
                    dist[head] = dist[tail] + weight
                    parent[head] = tail
                    changed = head
            if changed is None:
                return []
        # walk back far enough to be on the cycle, then collect it
        node = changed
        assert node is not None
        for _ in range(len(nodes)):
            node = parent[node]
        cycle = [node]
        cur = parent[node]
        while cur != node:
            cycle.append(cur)
            cur = parent[cur]
        names: list[str] = []
        for name, _ in reversed(cycle):
            if not names or names[-1] != name:
                names.append(name)
        if len(names) > 1 and names[-1] == names[0]:
            names.pop()
        # start the report at the vertex that comes first in the cell
        order = {v.name: k for k, (_, _, _, v) in enumerate(self.iter_vertices())}
        begin = min(range(len(names)), key=lambda k: order[names[k]])
        names = names[begin:] + names[:begin]
        return [*names, names[0]]


def _profile_term_problems(
    movement: Vertex | Path, loc: tuple[str | int, ...]
) -> list[tuple[tuple[str | int, ...], str]]:
    """Each term ``q_k t^k`` of an energy profile at most :data:`MAX_JOULES` in magnitude
    over the movement's durations (its bounds, else the span of its samples; unknown until
    a simulator measures it, then only the coefficients' own range applies)."""
    if movement.energy_profile is None:
        return []
    if movement.movement is not None:
        lo, hi = movement.movement.min, movement.movement.max
    elif movement.samples is not None:
        durations = [s.duration for s in movement.samples]
        lo, hi = min(durations), max(durations)
    else:
        return []
    problems: list[tuple[tuple[str | int, ...], str]] = []
    for degree, coefficient in movement.energy_profile.items():
        # |t^k| is largest at one end of [lo, hi] for every k
        largest = abs(coefficient) * max(lo**degree, hi**degree)
        if largest > MAX_JOULES:
            problems.append(
                (
                    (*loc, "energy_profile", degree),
                    f"the term {coefficient:g} t^{degree} reaches {largest:.3g} J on the "
                    f"durations [{lo:g}, {hi:g}] s; a movement energy is at most "
                    f"{MAX_JOULES:g} J",
                )
            )
    return problems


def _joint_count(vertex: Vertex) -> int | None:
    """Number of joint values of the vertex's operations (the first that gives joints)."""
    for op in vertex.operations:
        if op.joints is not None:
            return len(op.joints)
    return None


def _path_poses_known(robot: Robot, vertex: Vertex, path: Path) -> bool:
    """Whether a simulator can measure ``path`` from poses: the robot has a model, the
    vertex's operations give joints and so does every via-point of the path."""
    return (
        robot.model is not None
        and bool(vertex.operations)
        and all(op.joints is not None for op in vertex.operations)
        and all(op.joints is not None for op in path.via or [])
    )


def _pose_problems(
    vertex: Vertex, via: list[Operation], loc: tuple[str | int, ...]
) -> list[tuple[tuple[str | int, ...], str]]:
    """Via-points of a path: each gives joints, as many as the vertex's operations."""
    problems: list[tuple[tuple[str | int, ...], str]] = []
    count = _joint_count(vertex)
    for k, op in enumerate(via):
        if op.joints is None:
            problems.append(((*loc, k, "joints"), "a via-point gives its joints (degrees)"))
        elif count is not None and len(op.joints) != count:
            problems.append(
                (
                    (*loc, k, "joints"),
                    f"{len(op.joints)} joint values; the operations of {vertex.name!r} "
                    f"give {count}",
                )
            )
    return problems


def _position_joint_problems(
    vertex: Vertex, position: Position, loc: tuple[str | int, ...]
) -> list[tuple[tuple[str | int, ...], str]]:
    """A position's joints: only where the vertex has a pose, with as many values."""
    assert position.joints is not None
    count = _joint_count(vertex)
    if count is None:
        return [
            (
                (*loc, "joints"),
                f"vertex {vertex.name!r} has no joint pose (its operations give no joints); "
                "leave joints out or give the operations' joints",
            )
        ]
    if len(position.joints) != count:
        return [
            (
                (*loc, "joints"),
                f"{len(position.joints)} joint values; the operations of {vertex.name!r} "
                f"give {count}",
            )
        ]
    return []


def _position_names(vertex: Vertex) -> str:
    return ", ".join(repr(p.name) for p in vertex.positions or []) or "none"


MAX_TOUR_CHECK = 20
"""Robots with more vertices than this skip the exact tour check (bitmask dynamic program,
2^n states); the necessary conditions of :func:`_order_graph_obstacle` hold for every size,
and the MILP reports an order that passes them but has no tour as infeasible."""

_NAMES_SHOWN = 8
"""Vertex names an order-graph message lists before ``and N more``."""


def _listed(names: Sequence[str]) -> str:
    shown = ", ".join(repr(n) for n in names[:_NAMES_SHOWN])
    more = len(names) - _NAMES_SHOWN
    return shown + (f" and {more} more" if more > 0 else "")


def _order_graph_obstacle(successors: dict[int, set[int]], names: Sequence[str]) -> str | None:
    """Why no cycle can visit every vertex once, from necessary conditions, or ``None``.

    Fast for any number of vertices (linear, and a bipartite matching), so that a free
    order too large for the exact check (:data:`MAX_TOUR_CHECK`) is still refused at load
    in the common cases, naming the vertices that cannot be placed:

    - every vertex needs a vertex that may follow it and one it may follow;
    - every vertex must be reachable from every other (strong connectivity);
    - every vertex needs a successor of its own: ``S`` vertices whose allowed successors
      are fewer than ``S`` cannot all be followed (Hall's condition for a cycle cover).
    """
    count = len(names)
    if count == 1:
        return None
    others = {k: successors.get(k, set()) - {k} for k in range(count)}
    predecessors: dict[int, set[int]] = {k: set() for k in range(count)}
    for tail, heads in others.items():
        for head in heads:
            predecessors[head].add(tail)
    dead_ends = [names[k] for k in range(count) if not others[k]]
    if dead_ends:
        return f"no vertex may follow {_listed(dead_ends)} (no path starts there)"
    unreached = [names[k] for k in range(count) if not predecessors[k]]
    if unreached:
        return f"{_listed(unreached)} may follow no vertex (no path leads into them)"
    trapped = _closed_part(others, count)
    if trapped is not None:
        rest = [names[k] for k in range(count) if k not in trapped]
        return (
            f"no path leads from {_listed([names[k] for k in sorted(trapped)])} back to "
            f"{_listed(rest)}"
        )
    crowded = _hall_violation(others, count)
    if crowded is not None:
        group, followers = crowded
        return (
            f"{_listed([names[k] for k in group])} may only be followed by "
            f"{_listed([names[k] for k in followers])}: {len(group)} vertices, "
            f"{len(followers)} successor(s)"
        )
    return None


def _closed_part(successors: dict[int, set[int]], count: int) -> set[int] | None:
    """A set of vertices, not all, that no edge leaves, or ``None`` if the graph is
    strongly connected.

    The vertices reachable from vertex 0 are such a set unless they are all; else those
    that reach vertex 0 (searched backwards) leave out the ones that cannot return, and
    the set reachable from one of those is closed."""

    def reach(start: int, edges: dict[int, set[int]]) -> set[int]:
        seen, stack = {start}, [start]
        while stack:
            for nxt in edges[stack.pop()]:
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        return seen

    forward = reach(0, successors)
    if len(forward) < count:
        return forward
    backward_edges: dict[int, set[int]] = {k: set() for k in range(count)}
    for tail, heads in successors.items():
        for head in heads:
            backward_edges[head].add(tail)
    backward = reach(0, backward_edges)
    if len(backward) == count:
        return None
    # a vertex that cannot return to 0: everything it reaches cannot either
    return reach(min(set(range(count)) - backward), successors)


def _hall_violation(
    successors: dict[int, set[int]], count: int
) -> tuple[list[int], list[int]] | None:
    """Vertices that cannot all have distinct successors, with those successors, or
    ``None`` when every vertex can be given its own (a cycle cover exists).

    A maximum matching of vertices to successors by augmenting paths, each searched
    breadth-first (no recursion, whatever the robot's size); from a vertex left
    unmatched, the vertices its alternating paths reach have one successor fewer than
    they are."""
    owner: dict[int, int] = {}  # successor -> the vertex it follows in the matching
    matched: dict[int, int] = {}  # vertex -> its successor in the matching
    for vertex in range(count):
        reached_from: dict[int, int] = {}  # successor -> the vertex it was reached from
        group, queue, free = {vertex}, deque([vertex]), None
        while queue and free is None:
            tail = queue.popleft()
            for head in sorted(successors[tail]):
                if head in reached_from:
                    continue
                reached_from[head] = tail
                if head not in owner:
                    free = head
                    break
                if owner[head] not in group:
                    group.add(owner[head])
                    queue.append(owner[head])
        if free is None:  # every successor reached is taken by a vertex of the group
            return sorted(group), sorted(reached_from)
        head = free
        while True:  # flip the path: each vertex on it takes the successor it reached
            tail = reached_from[head]
            previous = matched.get(tail)
            owner[head], matched[tail] = tail, head
            if tail == vertex or previous is None:
                break
            head = previous
    return None


def _has_closing_tour(successors: dict[int, set[int]], count: int) -> bool:
    """Whether a directed cycle visits all ``count`` vertices once (vertex ``count - 1``,
    the closing one, included): a Hamiltonian cycle, by dynamic programming over subsets."""
    if count == 1:
        return True
    if count > MAX_TOUR_CHECK:
        return True
    start = count - 1
    full = (1 << count) - 1
    # reach[mask] = set of vertices at which a path from start visiting mask can end
    frontier: dict[int, set[int]] = {1 << start: {start}}
    for _ in range(count - 1):
        nxt: dict[int, set[int]] = {}
        for mask, ends in frontier.items():
            for end in ends:
                for head in successors.get(end, ()):
                    if not mask & (1 << head):
                        nxt.setdefault(mask | (1 << head), set()).add(head)
        frontier = nxt
    return any(start in successors.get(end, ()) for end in frontier.get(full, ()))

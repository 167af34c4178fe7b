"""The cell description: pydantic v2 models of the YAML format.

Every model forbids unknown keys, so a typo in a cell file is an error rather than a
silently ignored setting.  Field constraints hold single values; the one model-level
validator on :class:`Cell` checks cross-references (names, links, collision zones, cycles
of links that no cycle time can satisfy) with the rules of :mod:`robocell_cli.cell.validate`.

Units are SI throughout: durations in seconds (s), energy in joules (J), power in watts (W),
joint-speed limits in percent of the robot's maximum joint speed, joint positions in degrees,
base positions in metres.  The thesis's symbols are given in each field's description.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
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

from robocell_cli.physics.hardware import ControllerAngle, Drives, Obstacle, UrdfSource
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
    """Physical robot model for the physics simulator: a preset, inline parameters, or a URDF
    with its drives.

    All are validated here, at load time, field by field (an error names the exact field
    of the file); the physics numerics are not imported for that, and a URDF is read with
    the standard library (:mod:`robocell_cli.physics.hardware`).
    """

    preset: PresetName | None = Field(
        default=None, description=f"Preset id: {', '.join(PRESET_NAMES)}."
    )
    parameters: RobotParameters | None = Field(
        default=None,
        description="Inline robot parameters: a preset with fields replaced, or a complete "
        "spec (see docs/physics.md).",
    )
    urdf: UrdfSource | None = Field(
        default=None, description="A URDF robot (see docs/cell-format.md, URDF robots)."
    )
    drives: Drives | None = Field(
        default=None, description="The drive train of a URDF robot: a preset's or given."
    )
    controller_angles: dict[str, ControllerAngle] | None = Field(
        default=None,
        description="Per URDF joint: urdf angle = sign * controller value + offset_deg "
        "(default sign 1, offset 0).",
    )
    payload: Annotated[float, Field(ge=0)] = Field(
        default=0.0, description="Payload carried at the flange (a URDF robot: at its TCP), kg."
    )

    @model_validator(mode="after")
    def _one_source(self) -> RobotModelRef:
        sources = [self.preset, self.parameters, self.urdf]
        if sum(source is not None for source in sources) != 1:
            raise ValueError("give exactly one of preset, parameters or urdf")
        if self.urdf is None:
            if self.drives is not None or self.controller_angles is not None:
                raise ValueError("drives and controller_angles belong to a urdf model")
            return self
        if self.drives is None:
            raise ValueError("a urdf model needs its drives: {preset: ...} or the values")
        joints = self.urdf.joint_names
        problems = self.drives.problems(len(joints), _urdf_has_speeds(self.urdf, joints))
        for name in self.controller_angles or {}:
            if name not in joints:
                problems.append(
                    f"controller_angles: {name!r} is not an actuated joint ({', '.join(joints)})"
                )
        if problems:
            raise ValueError("; ".join(problems))
        return self

    @property
    def n_joints(self) -> int | None:
        """The actuated joints of a URDF model (``None``: a built-in 6-axis model)."""
        return len(self.urdf.joint_names) if self.urdf is not None else None


def _urdf_has_speeds(urdf: UrdfSource, joints: tuple[str, ...]) -> bool:
    """Whether the URDF gives a positive velocity limit for every actuated joint."""
    return all(urdf.outline.velocity_limits.get(name, 0.0) > 0.0 for name in joints)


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
    obstacles: list[Obstacle] = Field(
        default_factory=list,
        description="Fixed boxes and meshes robots must not touch (physics simulator).",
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
        """Check names, references, and cycles of links no cycle time can satisfy.

        The rules are in :mod:`robocell_cli.cell.validate`; every problem they find is
        reported at once.

        Raises
        ------
        CellCrossReferenceError
            With every located problem, when there is one.
        """
        # imported here: validate.py imports the models of this module
        from robocell_cli.cell.validate import cross_reference_problems

        problems = cross_reference_problems(self)
        if problems:
            raise CellCrossReferenceError(problems)
        return self

"""The graph G = (V, E ∪ L, CR) of thesis section 2.1, derived once from a validated cell.

It is the only thing the MILP builders, the schedule and the checker consume.  Vertices are
numbered; each robot's implicit dummy vertex comes first in its cycle::

    dummy_r -> v1 -> ... -> vk -> dummy_r      (the closing edge vk -> dummy_r has h = 1)

The dummy has no movement and no complementary wait; it may have a post-wait (it starts the
cycle at 0 in anchored cells).  While in it the robot stands where its last vertex ended, so
its waiting power is that vertex's ``wait_power.after``.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

from robocell_cli.cell.model import Cell, Phase, Robot, Vertex

FREE_SHIFT_CYCLES = 2
"""Least number of cycles by which a robot's cycle start may be shifted against the first
robot's in free-phase cells (see :attr:`CellGraph.shift_cycles`)."""

DUMMY_SUFFIX = ":start"
"""A dummy vertex is named ``ROBOT:start`` (``:`` cannot occur in user names)."""


@dataclass(frozen=True)
class GraphPosition:
    """One alternative position of a vertex: its name and waiting power there (W)."""

    index: int
    name: str
    power: float | None


@dataclass(frozen=True)
class GraphPath:
    """One alternative movement into a vertex (Bukata's movement of a dynamic activity).

    Attributes
    ----------
    index
        Position in the head vertex's :attr:`GraphVertex.paths`.
    label
        The path's name, or ``FROM->TO#k`` for an unnamed one (unique in the vertex).
    tail
        Graph index of the vertex done just before (the predecessor chosen with this path).
    tail_position, head_position
        Indices of the positions it leaves (of ``tail``) and reaches (of the head).
    dm_min, dm_max
        Duration bounds, s.
    """

    index: int
    label: str
    tail: int
    tail_position: int
    head_position: int
    dm_min: float
    dm_max: float


Choice = tuple[str, int] | tuple[()]
"""An alternative of a vertex: ``("position", k)``, ``("path", k)``, or ``()`` for none."""


@dataclass(frozen=True)
class GraphVertex:
    """A vertex with the constants the MILPs need (thesis symbols in brackets).

    Attributes
    ----------
    index
        Position in :attr:`CellGraph.vertices`.
    name
        Vertex name (``ROBOT:start`` for a dummy).
    robot
        Index of the owning robot or entity.
    is_dummy, is_entity
        Dummy vertex (V_dummy) / vertex of a non-robotic entity (no post-wait).
    dm_min, dm_max
        Movement duration bounds, s (dm_min, dm_max); 0 for a dummy.
    dw_min
        Minimal post-wait, s (dw_min).
    prior_wait
        Whether a prior wait is allowed (v in V_priorwait).
    power_before, power_after
        Waiting powers P_N and P_W, W; ``None`` where the cell gives none.
    max_stay
        Upper bound on post-wait + complementary wait, s, or ``None``.
    """

    index: int
    name: str
    robot: int
    is_dummy: bool
    is_entity: bool
    dm_min: float
    dm_max: float
    dw_min: float
    prior_wait: bool
    power_before: float | None
    power_after: float | None
    max_stay: float | None = None
    positions: tuple[GraphPosition, ...] = ()
    """Its positions, at least one for a real vertex (one implicit position at its
    ``wait_power.after`` when the cell declares none); empty for a dummy."""
    paths: tuple[GraphPath, ...] = ()
    """The paths into it, at least one for a real vertex (one implicit path from the vertex
    before it in the list when the cell declares none); empty for a dummy."""
    chooses: bool = False
    """Whether its robot chooses positions, paths or its order (the MILPs' selections)."""

    def path(self, label: str | None) -> GraphPath:
        """The path labelled ``label`` (``None``: the vertex's one path, as a schedule of a
        robot that does not choose names none); ``KeyError`` if there is none."""
        if label is None and len(self.paths) == 1:
            return self.paths[0]
        for p in self.paths:
            if p.label == label:
                return p
        raise KeyError(f"vertex {self.name!r} has no path {label!r}")

    def position(self, name: str | None) -> GraphPosition:
        """The position called ``name`` (``None``: the vertex's one position); ``KeyError``
        if there is none."""
        if name is None and len(self.positions) == 1:
            return self.positions[0]
        for p in self.positions:
            if p.name == name:
                return p
        raise KeyError(f"vertex {self.name!r} has no position {name!r}")


@dataclass(frozen=True)
class Edge:
    """Consecutive vertices of one robot; ``height`` is h_ij (1 on the closing edge)."""

    tail: int
    head: int
    height: int


@dataclass(frozen=True)
class GraphLink:
    """A link (i, j) in L with offset o_ij (s), height (cycles) and type."""

    tail: int
    head: int
    offset: float
    height: int
    type: str
    tail_is_entity: bool


Window = tuple[float, float]
"""``(f_lo, f_hi)``: a part of a phase as fractions of its duration, ``0 <= f_lo <= f_hi <= 1``."""

WHOLE_PHASE: Window = (0.0, 1.0)
"""The window of a whole phase (a declared zone's, and every cut before fractional cuts)."""


@dataclass(frozen=True, order=True)
class Resolution:
    """A collision resolution (v_i, op_i, v_j, op_j): those two phases must not overlap.

    ``first_choice``/``second_choice`` make a side conditional on an alternative of its
    vertex (a position or a path); the resolution then binds only when both are chosen.
    ``first_window``/``second_window`` narrow a side to the part of its phase in which the
    robots touched (docs/model.md, fractional collision cuts): the part
    ``[a + f_lo*(b - a), a + f_hi*(b - a)]`` of the phase ``[a, b]``; the whole phase
    ``(0, 1)`` by default, the thesis's resolution.
    """

    first: int
    first_phase: Phase
    second: int
    second_phase: Phase
    first_choice: Choice = ()
    second_choice: Choice = ()
    first_window: Window = WHOLE_PHASE
    second_window: Window = WHOLE_PHASE

    def __post_init__(self) -> None:
        for lo, hi in (self.first_window, self.second_window):
            if not 0.0 <= lo <= hi <= 1.0:
                raise ValueError(f"a phase window needs 0 <= f_lo <= f_hi <= 1, got {lo}, {hi}")

    @property
    def whole(self) -> bool:
        """Whether both sides are whole phases (the thesis's resolution)."""
        return self.first_window == WHOLE_PHASE and self.second_window == WHOLE_PHASE

    def pair(self) -> Resolution:
        """The same two phases (and alternatives), whole: the identity of the phase pair."""
        return Resolution(
            self.first,
            self.first_phase,
            self.second,
            self.second_phase,
            self.first_choice,
            self.second_choice,
        )

    def normalised(self) -> Resolution:
        """The same resolution with the lower vertex index first (for de-duplication)."""
        if (self.second, self.second_phase, self.second_choice) < (
            self.first,
            self.first_phase,
            self.first_choice,
        ):
            return Resolution(
                self.second,
                self.second_phase,
                self.first,
                self.first_phase,
                self.second_choice,
                self.first_choice,
                self.second_window,
                self.first_window,
            )
        return self


def canonical_cuts(resolutions: Iterable[Resolution]) -> list[Resolution]:
    """``resolutions`` normalised, without duplicates, in one fixed order (sorted).

    The MILP builders add collision rows in this order and the loop reports its cuts in it,
    so a set of cuts gives the same model (and the same schedule) however the simulations
    that found them were ordered.
    """
    return sorted({r.normalised() for r in resolutions})


@dataclass(frozen=True)
class RobotCycle:
    """One robot's or entity's cycle: its dummy and its real vertices in order."""

    index: int
    name: str
    kind: str
    dummy: int
    vertices: tuple[int, ...]
    alternative: bool = False
    """Whether the robot chooses positions, paths or its order (Bukata's alternatives)."""

    @property
    def cycle(self) -> tuple[int, ...]:
        """Dummy followed by the real vertices."""
        return (self.dummy, *self.vertices)


@dataclass(frozen=True)
class CellGraph:
    """The graph of a cell (V, E, L, collision zones) with the lookups the MILPs use."""

    cell: Cell
    vertices: tuple[GraphVertex, ...]
    edges: tuple[Edge, ...]
    links: tuple[GraphLink, ...]
    robots: tuple[RobotCycle, ...]
    collision_zones: tuple[Resolution, ...]

    @property
    def safety_gap(self) -> float:
        """epsilon, s."""
        return self.cell.safety_gap

    @property
    def anchored(self) -> bool:
        """Whether every robot's dummy starts at 0 (thesis) rather than anywhere (free)."""
        return self.cell.cycles == "anchored"

    @cached_property
    def shift_cycles(self) -> int:
        """K: in free-phase cells each robot's cycle starts within [-K*omega, K*omega].

        The first robot's cycle starts at 0 (shifting all robots alike changes nothing).
        Links chain robots' shifts, each link by at most (height + 1) cycles, so a chain
        through every robot needs at most ``robots * (max height + 1)`` cycles.
        """
        max_height = max((link.height for link in self.links), default=0)
        return max(FREE_SHIFT_CYCLES, len(self.robots) * (max_height + 1))

    @cached_property
    def _by_name(self) -> dict[str, int]:
        return {v.name: v.index for v in self.vertices}

    def index(self, name: str) -> int:
        """Index of the vertex called ``name``; ``KeyError`` naming it if unknown."""
        try:
            return self._by_name[name]
        except KeyError:
            raise KeyError(f"unknown vertex {name!r}") from None

    @property
    def real_vertices(self) -> tuple[GraphVertex, ...]:
        """All non-dummy vertices."""
        return tuple(v for v in self.vertices if not v.is_dummy)

    def resolution(self, a: str, phase_a: Phase, b: str, phase_b: Phase) -> Resolution:
        """A resolution from vertex names."""
        return Resolution(self.index(a), phase_a, self.index(b), phase_b)

    @property
    def has_alternatives(self) -> bool:
        """Whether any robot chooses positions, paths or its order."""
        return any(r.alternative for r in self.robots)

    def choice_label(self, index: int, choice: Choice) -> str:
        """``@POSITION``, ``~PATH`` or ``""`` for a side's alternative."""
        if not choice:
            return ""
        kind, k = choice
        v = self.vertices[index]
        return f"@{v.positions[k].name}" if kind == "position" else f"~{v.paths[k].label}"

    def describe(self, res: Resolution) -> str:
        """``B2:M x C2:W`` (``B2@upper:W`` when a side names a position,
        ``B2:M[0.25-0.6]`` when a side is a part of its phase)."""
        first = self.vertices[res.first].name + self.choice_label(res.first, res.first_choice)
        second = self.vertices[res.second].name + self.choice_label(res.second, res.second_choice)
        first += f":{res.first_phase}{window_label(res.first_window)}"
        second += f":{res.second_phase}{window_label(res.second_window)}"
        return f"{first} x {second}"


def window_label(window: Window) -> str:
    """``[0.25-0.6]`` for a part of a phase, ``""`` for the whole phase."""
    if window == WHOLE_PHASE:
        return ""
    return f"[{window[0]:.4g}-{window[1]:.4g}]"


def _positions(vertex: Vertex) -> tuple[GraphPosition, ...]:
    """A vertex's positions; one implicit position (its ``wait_power.after``) if none."""
    if vertex.positions is None:
        power = vertex.wait_power.after if vertex.wait_power else None
        return (GraphPosition(0, vertex.name, power),)
    return tuple(GraphPosition(k, p.name, p.wait_power) for k, p in enumerate(vertex.positions))


def _paths(cell: Cell, robot: Robot, k: int, first_index: int) -> tuple[GraphPath, ...]:
    """The paths into vertex ``k`` of ``robot``; one implicit path from the vertex before it
    in the list (cyclically) if it declares none.  ``first_index``: graph index of the
    robot's first real vertex."""
    vertex = robot.vertices[k]
    names = {v.name: n for n, v in enumerate(robot.vertices)}
    if vertex.paths is None:
        before = k - 1 if k > 0 else len(robot.vertices) - 1
        dm_min, dm_max = cell.duration_bounds(vertex)
        label = f"{robot.vertices[before].name}->{vertex.name}"
        return (GraphPath(0, label, first_index + before, 0, 0, dm_min, dm_max),)
    out = []
    for t, path in enumerate(vertex.paths):
        source = robot.vertices[names[path.from_]]
        dm_min, dm_max = cell.duration_bounds(path)
        label = vertex.path_label(t)
        out.append(
            GraphPath(
                t,
                label,
                first_index + names[path.from_],
                source.position_index(path.from_position) or 0,
                vertex.position_index(path.to_position) or 0,
                dm_min,
                dm_max,
            )
        )
    return tuple(out)


def build_graph(cell: Cell) -> CellGraph:
    """Derive the graph of a validated cell: dummies, edges with h, links, collision zones.

    Every real vertex carries its positions and paths (one implicit each where the cell
    declares none).  For a robot with alternatives the edges are those of its list order
    (one valid order need not be it; the MILPs choose the order from the vertices' paths).
    """
    vertices: list[GraphVertex] = []
    edges: list[Edge] = []
    robots: list[RobotCycle] = []
    for r, robot in enumerate(cell.robots):
        last = robot.vertices[-1]
        alternative = robot.has_alternatives
        last_power = last.wait_power.after if last.wait_power else None
        if last.positions is not None and len(last.positions) == 1:
            last_power = last.positions[0].wait_power
        dummy = GraphVertex(
            index=len(vertices),
            name=robot.name + DUMMY_SUFFIX,
            robot=r,
            is_dummy=True,
            is_entity=robot.kind == "entity",
            dm_min=0.0,
            dm_max=0.0,
            dw_min=0.0,
            prior_wait=False,
            power_before=last_power,
            power_after=last_power,
        )
        vertices.append(dummy)
        real: list[int] = []
        first_index = len(vertices)
        for k, vertex in enumerate(robot.vertices):
            dm_min, dm_max = cell.duration_bounds(vertex)
            positions = _positions(vertex)
            paths = _paths(cell, robot, k, first_index)
            power_before = vertex.wait_power.before if vertex.wait_power else None
            power_after = vertex.wait_power.after if vertex.wait_power else None
            if len(positions) == 1 and vertex.positions is not None:
                power_after = positions[0].power
            real.append(len(vertices))
            vertices.append(
                GraphVertex(
                    index=len(vertices),
                    name=vertex.name,
                    robot=r,
                    is_dummy=False,
                    is_entity=robot.kind == "entity",
                    dm_min=dm_min,
                    dm_max=dm_max,
                    dw_min=vertex.post_wait,
                    prior_wait=vertex.prior_wait,
                    power_before=power_before,
                    power_after=power_after,
                    max_stay=vertex.max_stay,
                    positions=positions,
                    paths=paths,
                    chooses=alternative,
                )
            )
        chain = [dummy.index, *real]
        for a, b in itertools.pairwise(chain):
            edges.append(Edge(a, b, 0))
        edges.append(Edge(chain[-1], dummy.index, 1))
        robots.append(RobotCycle(r, robot.name, robot.kind, dummy.index, tuple(real), alternative))

    by_name = {v.name: v.index for v in vertices}
    links = tuple(
        GraphLink(
            tail=by_name[link.from_],
            head=by_name[link.to],
            offset=link.offset,
            height=link.height,
            type=link.type,
            tail_is_entity=vertices[by_name[link.from_]].is_entity,
        )
        for link in cell.links
    )
    zones = tuple(
        Resolution(
            by_name[z.between[0].vertex],
            z.between[0].phase,
            by_name[z.between[1].vertex],
            z.between[1].phase,
            _choice(cell, z.between[0].vertex, z.between[0].position, z.between[0].path),
            _choice(cell, z.between[1].vertex, z.between[1].position, z.between[1].path),
        )
        for z in cell.collision_zones
    )
    return CellGraph(cell, tuple(vertices), tuple(edges), links, tuple(robots), zones)


def _choice(cell: Cell, vertex: str, position: str | None, path: str | None) -> Choice:
    """The alternative a zone side names (validated to exist), or ``()``."""
    v = cell.find_vertex(vertex)
    if position is not None:
        index = v.position_index(position)
        assert index is not None
        return ("position", index)
    if path is not None:
        index = v.path_index(path)
        assert index is not None
        return ("path", index)
    return ()


def compatible_position_pairs(
    graph: CellGraph,
) -> dict[tuple[int, int], set[tuple[int, int]]]:
    """Allowed position pairs per pair of vertices (graph indices, lower index first)."""
    out: dict[tuple[int, int], set[tuple[int, int]]] = {}
    for pair in graph.cell.compatible_positions:
        a, b = pair.between
        ia, ib = graph.index(a.vertex), graph.index(b.vertex)
        pa = graph.cell.find_vertex(a.vertex).position_index(a.position)
        pb = graph.cell.find_vertex(b.vertex).position_index(b.position)
        assert pa is not None and pb is not None
        if ia > ib:
            ia, ib, pa, pb = ib, ia, pb, pa
        out.setdefault((ia, ib), set()).add((pa, pb))
    return out

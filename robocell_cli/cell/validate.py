"""The cell's cross-reference and graph checks, one function per rule.

:meth:`Cell.check_references <robocell_cli.cell.model.Cell.check_references>`, the one
model-level validator of a cell, runs :func:`cross_reference_problems`; the field
constraints of single values stay on the models of :mod:`robocell_cli.cell.model`.  Every
rule returns its located problems, ``(location, message)`` pairs in which a location is a
tuple of keys and list indices (``("links", 2, "to")``), and the empty list when it holds.
"""

from __future__ import annotations

import itertools

from robocell_cli.cell.model import (
    MAX_JOULES,
    Cell,
    Operation,
    Path,
    PhaseRef,
    Position,
    Robot,
    Vertex,
)
from robocell_cli.cell.order_graph import has_closing_tour, order_graph_obstacle

Location = tuple[str | int, ...]
"""Where a problem is: keys and list indices from the top of the cell."""

Problem = tuple[Location, str]
"""A located problem: ``(location, message)``."""


def cross_reference_problems(cell: Cell) -> list[Problem]:
    """Every cross-reference problem of ``cell``, each rule in turn.

    Per robot its name, then each vertex's name and own rules, then its alternatives;
    then the links, the collision zones and the compatible positions.  The cycle of
    height-0 precedences is looked for only when nothing else is wrong (it needs known
    names and durations).

    Parameters
    ----------
    cell
        The cell, its fields already validated.

    Returns
    -------
    list of (location, message)
        The problems in that order; empty for a valid cell.
    """
    first_use = first_vertex_uses(cell)
    robot_of = {name: r for name, (r, _) in first_use.items()}
    problems: list[Problem] = []
    for r, robot in enumerate(cell.robots):
        problems.extend(robot_name_problems(cell, r))
        for v in range(len(robot.vertices)):
            problems.extend(vertex_name_problems(cell, r, v, first_use))
            problems.extend(vertex_problems(cell, r, v))
        if robot.has_alternatives:
            problems.extend(alternative_problems(cell, r))
        problems.extend(joint_count_problems(cell, r))
    problems.extend(obstacle_problems(cell))
    problems.extend(link_problems(cell, robot_of))
    problems.extend(zone_problems(cell, robot_of))
    problems.extend(compatible_position_problems(cell, robot_of))
    if not problems:
        problems.extend(zero_height_cycle_problems(cell))
    return problems


def joint_count_problems(cell: Cell, r: int) -> list[Problem]:
    """Every joint list of a URDF robot (home, operations, positions, via-points) has one
    value per actuated joint (the built-in 6-axis models check theirs when simulated)."""
    robot = cell.robots[r]
    n = robot.model.n_joints if robot.model is not None else None
    if n is None:
        return []
    lists: list[tuple[Location, list[float] | None]] = [(("robots", r, "home"), robot.home)]
    for v, vertex in enumerate(robot.vertices):
        where: Location = ("robots", r, "vertices", v)
        lists += [
            ((*where, "operations", k, "joints"), op.joints)
            for k, op in enumerate(vertex.operations)
        ]
        lists += [
            ((*where, "positions", k, "joints"), p.joints)
            for k, p in enumerate(vertex.positions or [])
        ]
        for k, path in enumerate(vertex.paths or []):
            lists += [
                ((*where, "paths", k, "via", j, "joints"), op.joints)
                for j, op in enumerate(path.via or [])
            ]
    return [
        (loc, f"{len(values)} joint values; the robot's URDF model has {n} actuated joints")
        for loc, values in lists
        if values is not None and len(values) != n
    ]


def obstacle_problems(cell: Cell) -> list[Problem]:
    """Obstacle names are unique and differ from the robots' names."""
    problems: list[Problem] = []
    seen: dict[str, int] = {}
    robots = {robot.name for robot in cell.robots}
    for k, obstacle in enumerate(cell.obstacles):
        loc: Location = ("obstacles", k, "name")
        if obstacle.name in seen:
            problems.append(
                (
                    loc,
                    f"obstacle name {obstacle.name!r} already used by "
                    f"obstacles[{seen[obstacle.name]}]",
                )
            )
        elif obstacle.name in robots:
            problems.append((loc, f"obstacle name {obstacle.name!r} is a robot's name"))
        seen.setdefault(obstacle.name, k)
    return problems


def first_vertex_uses(cell: Cell) -> dict[str, tuple[int, int]]:
    """Where each vertex name is first used: ``(robot index, vertex index)``."""
    first: dict[str, tuple[int, int]] = {}
    for r, v, _, vertex in cell.iter_vertices():
        first.setdefault(vertex.name, (r, v))
    return first


def robot_name_problems(cell: Cell, r: int) -> list[Problem]:
    """Robot ``r`` is not named like an earlier robot."""
    name = cell.robots[r].name
    first = next(k for k, robot in enumerate(cell.robots) if robot.name == name)
    if first == r:
        return []
    return [(("robots", r, "name"), f"robot name {name!r} already used by robots[{first}]")]


def vertex_name_problems(
    cell: Cell, r: int, v: int, first_use: dict[str, tuple[int, int]]
) -> list[Problem]:
    """Vertex ``v`` of robot ``r`` is not named like an earlier vertex of the cell.

    ``first_use`` is :func:`first_vertex_uses` of the cell.
    """
    name = cell.robots[r].vertices[v].name
    if first_use[name] == (r, v):
        return []
    return [
        (
            ("robots", r, "vertices", v, "name"),
            f"vertex name {name!r} already used in robot "
            f"{cell.robots[first_use[name][0]].name!r}; names must be unique in the cell",
        )
    ]


def vertex_problems(cell: Cell, r: int, v: int) -> list[Problem]:
    """Vertex ``v`` of robot ``r`` on its own is measurable, in range and fits its robot.

    It has durations or poses a simulator can measure, no post-wait if its robot is an
    entity, samples at the cell's speed limits, idle modes of its robot, energy-profile
    terms within range, and a ``max_stay`` not below its post-wait.
    """
    robot = cell.robots[r]
    vertex = robot.vertices[v]
    loc: Location = ("robots", r, "vertices", v)
    problems: list[Problem] = []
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
        missing = [s for s in (cell.speed_limits.min, cell.speed_limits.max) if s not in speeds]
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


def alternative_problems(cell: Cell, r: int) -> list[Problem]:
    """Robot ``r``'s positions, paths and order graph (a robot with alternatives).

    Every path must join known positions of two vertices of the robot, every position
    must be reached and left by some path, and the order graph (the paths' ``from``)
    must hold a cycle through every vertex that closes at the robot's last vertex.
    """
    robot = cell.robots[r]
    problems: list[Problem] = []
    names = {v.name: k for k, v in enumerate(robot.vertices)}
    reached: set[tuple[str, int]] = set()
    left: set[tuple[str, int]] = set()
    successors: dict[int, set[int]] = {k: set() for k in range(len(robot.vertices))}
    for k, vertex in enumerate(robot.vertices):
        loc: Location = ("robots", r, "vertices", k)
        seen = set()
        for q, position in enumerate(vertex.positions or []):
            if position.joints is not None:
                problems.extend(_position_joint_problems(vertex, position, (*loc, "positions", q)))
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
                if not {cell.speed_limits.min, cell.speed_limits.max} <= speeds:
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
        reason = order_graph_obstacle(successors, vertex_names)
        if reason is not None or not has_closing_tour(successors, len(robot.vertices)):
            problems.append(
                (
                    ("robots", r, "vertices"),
                    f"the order graph of robot {robot.name!r} (its paths' `from`) has no "
                    "cycle that visits every vertex once and closes at its last vertex "
                    f"{robot.vertices[-1].name!r}" + (f": {reason}" if reason else ""),
                )
            )
    return problems


def link_problems(cell: Cell, robot_of: dict[str, int]) -> list[Problem]:
    """Each link joins two known vertices of two different robots.

    ``robot_of`` maps a vertex name to the index of its robot (the first to use it).
    """
    problems: list[Problem] = []
    for k, link in enumerate(cell.links):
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
                    f"and {link.to!r} both belong to {cell.robots[ends[0]].name!r}",
                )
            )
    return problems


def zone_problems(cell: Cell, robot_of: dict[str, int]) -> list[Problem]:
    """Each collision zone pairs known vertices of two different robots.

    A side that names a position or a path names one of its vertex's.  ``robot_of`` maps
    a vertex name to the index of its robot (the first to use it).
    """
    problems: list[Problem] = []
    for k, zone in enumerate(cell.collision_zones):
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
                    f"robots; both belong to {cell.robots[owners[0]].name!r}",
                )
            )
        for side, ref in enumerate(zone.between):
            if ref.vertex in robot_of:
                problems.extend(
                    _choice_problems(cell, ref, ("collision_zones", k, "between", side))
                )
    return problems


def _choice_problems(cell: Cell, ref: PhaseRef, where: Location) -> list[Problem]:
    """A zone side naming a position or path the vertex does not have."""
    vertex = cell.find_vertex(ref.vertex)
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


def compatible_position_problems(cell: Cell, robot_of: dict[str, int]) -> list[Problem]:
    """Each pair of compatible positions names known positions of two different vertices.

    ``robot_of`` maps a vertex name to the index of its robot (the first to use it).
    """
    problems: list[Problem] = []
    for k, pair in enumerate(cell.compatible_positions):
        for side, pref in enumerate(pair.between):
            where: Location = ("compatible_positions", k, "between", side)
            if pref.vertex not in robot_of:
                problems.append(((*where, "vertex"), f"unknown vertex {pref.vertex!r}"))
                continue
            vertex = cell.find_vertex(pref.vertex)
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
    return problems


def zero_height_cycle_problems(cell: Cell) -> list[Problem]:
    """No cycle of precedences within one cycle (height 0) has positive length.

    It needs known vertex names and durations: run it on a cell without other problems.
    """
    cycle = zero_height_cycle(cell)
    if not cycle:
        return []
    return [
        (
            ("links",),
            "these vertices form a cycle of precedences within one "
            "cycle (height 0) that no cycle time can satisfy: " + " -> ".join(cycle),
        )
    ]


def zero_height_cycle(cell: Cell) -> list[str]:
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
    for robot in cell.robots:
        for vertex in robot.vertices:
            # an unmeasured movement still lasts > 0 s: a tiny positive length keeps
            # cycles through it detectable
            dm_min = cell.duration_bounds(vertex)[0] if vertex.measured else 1e-6
            arcs.append(((vertex.name, "start"), (vertex.name, "end"), dm_min))
            post_wait[vertex.name] = vertex.post_wait
        if robot.has_alternatives:
            # the order is a choice: only the arcs every order has are certain
            continue
        for a, b in itertools.pairwise(robot.vertices):
            arcs.append(((a.name, "end"), (b.name, "start"), a.post_wait))
    for link in cell.links:
        if link.height != 0:
            continue
        if link.type == "finish_to_start":
            arcs.append(
                ((link.from_, "end"), (link.to, "start"), post_wait[link.from_] + link.offset)
            )
        else:
            first, _, second = link.type.partition("_to_")
            arcs.append(((link.from_, first), (link.to, second), link.offset))
    for robot in cell.robots:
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
    order = {v.name: k for k, (_, _, _, v) in enumerate(cell.iter_vertices())}
    begin = min(range(len(names)), key=lambda k: order[names[k]])
    names = names[begin:] + names[:begin]
    return [*names, names[0]]


def _profile_term_problems(movement: Vertex | Path, loc: Location) -> list[Problem]:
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
    problems: list[Problem] = []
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


def _pose_problems(vertex: Vertex, via: list[Operation], loc: Location) -> list[Problem]:
    """Via-points of a path: each gives joints, as many as the vertex's operations."""
    problems: list[Problem] = []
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


def _position_joint_problems(vertex: Vertex, position: Position, loc: Location) -> list[Problem]:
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

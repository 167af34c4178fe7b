"""An independent checker: feasibility and energy recomputed from a schedule alone.

It takes a cell and a schedule, nothing from any solver, and verifies what the thesis's
constraints demand: each robot's chain closes at omega (3.2/3.28), duration bounds
(3.5/3.31), minimal post-waits (3.6/3.32), prior waits only where allowed (3.7/3.33),
cycle starts (3.8/3.34), links with offset and height (3.9/3.10, 3.35/3.36), stay limits,
and that the phases of every collision resolution it is given (or, for a fractional cut,
the parts of them in its windows, docs/model.md FC1-FC3) do not overlap, cyclically,
with the safety gap epsilon.  It recomputes the energy from the energy data it is given
(those a result was optimised with), by default the cell's measured profiles.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from robocell_cli.cell.graph import (
    CellGraph,
    Resolution,
    build_graph,
    compatible_position_pairs,
)
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import VertexEnergy, speed_map, try_measured_energy
from robocell_cli.energy.speed_map import SPEED_STEP
from robocell_cli.schedule import Schedule, ScheduledVertex
from robocell_cli.schedule.energy import evaluate
from robocell_cli.schedule.timeline import (
    link_events,
    phases_overlap,
    resolution_intervals,
    time_tolerance,
)


@dataclass(frozen=True)
class Violation:
    """One violated rule: which, where, and by how much."""

    rule: str
    where: str
    message: str

    def __str__(self) -> str:
        return f"{self.rule} at {self.where}: {self.message}"


@dataclass
class CheckReport:
    """The checker's verdict and its recomputed energy (J)."""

    violations: list[Violation] = field(default_factory=list)
    energy: float | None = None
    checked_resolutions: int = 0

    @property
    def ok(self) -> bool:
        """Whether no rule is violated."""
        return not self.violations


def resolutions_to_check(
    graph: CellGraph, schedule: Schedule, listed_only: bool = False
) -> list[Resolution]:
    """The collision resolutions a check covers: every declared zone and every resolution
    the schedule lists (cells checked by simulation declare none: their zones are the
    collisions simulation found, which the schedule lists), or only the listed ones."""
    listed = schedule.resolution_objects(graph)
    return list(listed) if listed_only else list(dict.fromkeys([*graph.collision_zones, *listed]))


def check_schedule(
    cell: Cell,
    schedule: Schedule,
    resolutions: Iterable[Resolution] | None = None,
    tolerance: float | None = None,
    graph: CellGraph | None = None,
    energy: Mapping[int, VertexEnergy] | None = None,
) -> CheckReport:
    """Check ``schedule`` against ``cell``.

    Parameters
    ----------
    resolutions
        Collision resolutions to verify; default: those the schedule lists.
    tolerance
        Absolute time tolerance, s (default :func:`~robocell_cli.schedule.timeline.time_tolerance`).
    graph
        The cell's graph, if already derived (it is derived from ``cell`` otherwise).
    energy
        The energy data to recompute the energy with, per vertex of ``graph`` (e.g. a
        result's :attr:`~robocell_cli.solve.result.Result.energy_model`); default: the
        cell's measured profiles.
    """
    if graph is None or graph.cell is not cell:
        graph = build_graph(cell)
    report = CheckReport()
    omega = schedule.cycle_time
    tol = time_tolerance(omega) if tolerance is None else tolerance
    bad = report.violations

    if not (omega > 0 and math.isfinite(omega)):
        bad.append(Violation("cycle_time", "schedule", f"must be positive, got {omega}"))
        return report
    bad.extend(structure_violations(graph, schedule))
    if bad:
        return report

    orders = _check_choices(graph, schedule, bad)
    if bad:
        return report
    _check_chains(graph, schedule, tol, bad, orders)
    _check_vertices(graph, schedule, tol, bad)
    _check_links(graph, schedule, tol, bad)
    res = list(schedule.resolution_objects(graph) if resolutions is None else resolutions)
    report.checked_resolutions = len(res)
    for r in res:
        if not (
            schedule.chose(graph, r.first, r.first_choice)
            and schedule.chose(graph, r.second, r.second_choice)
        ):
            continue  # a side's alternative is not chosen: the zone does not apply
        a, b = resolution_intervals(graph, schedule, r)
        if phases_overlap(a, b, omega, graph.safety_gap, tol):
            bad.append(
                Violation(
                    "collision",
                    graph.describe(r),
                    f"[{a[0]:.6g}, {a[1]:.6g}] s and [{b[0]:.6g}, {b[1]:.6g}] s overlap within "
                    f"the cycle of {omega:.6g} s (gap {graph.safety_gap:g} s required)",
                )
            )
    report.energy = recompute_energy(graph, schedule, energy)
    return report


def structure_violations(graph: CellGraph, schedule: Schedule) -> list[Violation]:
    """Whether ``schedule`` is one of this cell's: the same robots and vertices, in order."""
    if [r.name for r in schedule.robots] != [r.name for r in graph.robots]:
        return [
            Violation(
                "structure",
                "robots",
                f"robots {[r.name for r in schedule.robots]} differ from the cell's "
                f"{[r.name for r in graph.robots]}",
            )
        ]
    bad = []
    for robot, rs in zip(graph.robots, schedule.robots, strict=True):
        names = [graph.vertices[i].name for i in robot.vertices]
        if [v.name for v in rs.vertices] != names:
            bad.append(Violation("structure", robot.name, f"vertices must be {names} in order"))
    return bad


def _check_choices(
    graph: CellGraph, schedule: Schedule, bad: list[Violation]
) -> dict[int, list[int]]:
    """Verify the alternatives each robot chose; return each robot's order (graph indices).

    For a robot with alternatives: every vertex names one of its positions and paths and a
    successor; the chosen path leaves the vertex whose successor it is, from that vertex's
    chosen position, and reaches this vertex's chosen position; the successors form one
    cycle through every vertex; compatible positions hold.  Other robots keep their list
    order and must name no alternatives.
    """
    orders: dict[int, list[int]] = {}
    for robot, rs in zip(graph.robots, schedule.robots, strict=True):
        if not robot.alternative:
            orders[robot.index] = list(robot.vertices)
            for v in rs.vertices:
                if v.position is not None or v.path is not None or v.successor is not None:
                    bad.append(
                        Violation("choice", v.name, "its robot has no alternatives to choose")
                    )
            continue
        successor: dict[int, int] = {}
        by_name = {graph.vertices[i].name: i for i in robot.vertices}
        for i, v in zip(robot.vertices, rs.vertices, strict=True):
            gv = graph.vertices[i]
            names = [p.name for p in gv.positions]
            labels = [p.label for p in gv.paths]
            if v.position not in names:
                bad.append(Violation("choice", v.name, f"position {v.position!r} not in {names}"))
            if v.path not in labels:
                bad.append(Violation("choice", v.name, f"path {v.path!r} not in {labels}"))
            if v.successor not in by_name:
                bad.append(
                    Violation("choice", v.name, f"successor {v.successor!r} is not of its robot")
                )
            else:
                successor[i] = by_name[v.successor]
        if bad:
            continue
        for i, v in zip(robot.vertices, rs.vertices, strict=True):
            gv = graph.vertices[i]
            path = gv.path(v.path or "")
            tail = graph.vertices[path.tail]
            tail_position = schedule.vertex(tail.name).position
            if successor[path.tail] != i:
                bad.append(
                    Violation(
                        "order",
                        v.name,
                        f"path {path.label!r} comes from {tail.name!r}, whose successor is "
                        f"{graph.vertices[successor[path.tail]].name!r}",
                    )
                )
            elif tail.positions[path.tail_position].name != tail_position:
                bad.append(
                    Violation(
                        "order",
                        v.name,
                        f"path {path.label!r} leaves position "
                        f"{tail.positions[path.tail_position].name!r} of {tail.name!r}, which "
                        f"chose {tail_position!r}",
                    )
                )
            elif gv.positions[path.head_position].name != v.position:
                bad.append(
                    Violation(
                        "order",
                        v.name,
                        f"path {path.label!r} reaches position "
                        f"{gv.positions[path.head_position].name!r}, not the chosen "
                        f"{v.position!r}",
                    )
                )
        closing = robot.vertices[-1]
        order: list[int] = []
        current = successor.get(closing, closing)
        while current not in order and len(order) <= len(robot.vertices):
            order.append(current)
            if current == closing:
                break
            current = successor[current]
        if order[-1] != closing or len(order) != len(robot.vertices):
            bad.append(
                Violation(
                    "order",
                    robot.name,
                    "the successors do not form one cycle through every vertex closing at "
                    f"{graph.vertices[closing].name!r}: "
                    + " -> ".join(graph.vertices[i].name for i in order),
                )
            )
        orders[robot.index] = order
    for (a, b), allowed in compatible_position_pairs(graph).items():
        va, vb = graph.vertices[a], graph.vertices[b]
        pa, pb = schedule.vertex(va.name).position, schedule.vertex(vb.name).position
        pairs = {(va.positions[p].name, vb.positions[q].name) for p, q in allowed}
        if (pa, pb) not in pairs:
            bad.append(
                Violation(
                    "compatible_positions",
                    f"{va.name}/{vb.name}",
                    f"positions {pa!r} and {pb!r} are not an allowed pair",
                )
            )
    return orders


def _check_chains(
    graph: CellGraph,
    schedule: Schedule,
    tol: float,
    bad: list[Violation],
    orders: dict[int, list[int]],
) -> None:
    omega = schedule.cycle_time
    for robot, rs in zip(graph.robots, schedule.robots, strict=True):
        if graph.anchored and abs(rs.cycle_start) > tol:
            bad.append(
                Violation(
                    "cycle_start",
                    rs.name,
                    f"anchored cycles start at 0 s, got {rs.cycle_start:.6g} s",
                )
            )
        if not graph.anchored:
            span = graph.shift_cycles * omega
            if not -span - tol <= rs.cycle_start <= span + tol:
                bad.append(
                    Violation(
                        "cycle_start",
                        rs.name,
                        f"{rs.cycle_start:.6g} s is outside [-{span:.6g}, {span:.6g}] s",
                    )
                )
            if rs.initial_wait > tol:
                bad.append(
                    Violation("initial_wait", rs.name, "free-phase cycles have no initial wait")
                )
        if rs.initial_wait < -tol:
            bad.append(Violation("initial_wait", rs.name, "must not be negative"))
        ready = rs.cycle_start + rs.initial_wait
        for i in orders[robot.index]:
            v = schedule.vertex(graph.vertices[i].name)
            begin = v.start - v.prior_wait
            if abs(begin - ready) > tol:
                bad.append(
                    Violation(
                        "chain",
                        v.name,
                        f"starts its prior wait at {begin:.6g} s, but the robot is free at "
                        f"{ready:.6g} s (eq. 3.28)",
                    )
                )
            ready = v.end
        closing = rs.cycle_start + omega
        if abs(ready - closing) > tol:
            bad.append(
                Violation(
                    "cycle",
                    rs.name,
                    f"the cycle ends at {ready:.6g} s, not at cycle start + omega = "
                    f"{closing:.6g} s (eq. 3.28, h = 1)",
                )
            )


def _check_vertices(graph: CellGraph, schedule: Schedule, tol: float, bad: list[Violation]) -> None:
    for robot, rs in zip(graph.robots, schedule.robots, strict=True):
        for i, v in zip(robot.vertices, rs.vertices, strict=True):
            gv = graph.vertices[i]
            for label, value in (
                ("prior_wait", v.prior_wait),
                ("post_wait", v.post_wait),
                ("complementary_wait", v.complementary_wait),
            ):
                if value < -tol:
                    bad.append(Violation(label, v.name, f"negative: {value:.6g} s"))
            dm_min, dm_max = gv.dm_min, gv.dm_max
            if gv.chooses:
                path = gv.path(v.path or "")
                dm_min, dm_max = path.dm_min, path.dm_max
            if not dm_min - tol <= v.movement <= dm_max + tol:
                bad.append(
                    Violation(
                        "duration",
                        v.name,
                        f"{v.movement:.6g} s outside [{dm_min:g}, {dm_max:g}] s (eq. 3.31)",
                    )
                )
            if v.post_wait < gv.dw_min - tol:
                bad.append(
                    Violation(
                        "post_wait",
                        v.name,
                        f"{v.post_wait:.6g} s below the minimum {gv.dw_min:g} s (eq. 3.32)",
                    )
                )
            if gv.is_entity and v.post_wait > tol:
                bad.append(Violation("post_wait", v.name, "entities have no post-wait"))
            if not gv.prior_wait and v.prior_wait > tol:
                bad.append(
                    Violation(
                        "prior_wait",
                        v.name,
                        f"{v.prior_wait:.6g} s but no prior wait is allowed (eq. 3.33)",
                    )
                )
            stay = v.post_wait + v.complementary_wait
            if v.idle_mode is not None:
                _check_idle_mode(graph, robot.index, v, stay, tol, bad)
            if gv.max_stay is not None and stay > gv.max_stay + tol:
                bad.append(
                    Violation(
                        "max_stay",
                        v.name,
                        f"stays {stay:.6g} s after its movement, more than {gv.max_stay:g} s",
                    )
                )


def _check_idle_mode(
    graph: CellGraph, robot: int, v: ScheduledVertex, stay: float, tol: float, bad: list[Violation]
) -> None:
    cell_robot = graph.cell.robots[robot]
    modes = {m.name: m for m in cell_robot.idle_modes}
    mode = modes.get(v.idle_mode or "")
    vertex = graph.cell.find_vertex(v.name)
    position = None
    if vertex.positions is not None and v.position is not None:
        index = vertex.position_index(v.position)
        position = vertex.positions[index] if index is not None else None
    if mode is None or cell_robot.idle_mode_power(vertex, mode.name, position) is None:
        bad.append(Violation("idle_mode", v.name, f"mode {v.idle_mode!r} is not allowed here"))
    elif stay < mode.min_idle - tol:
        bad.append(
            Violation(
                "idle_mode",
                v.name,
                f"idles {stay:.6g} s in {mode.name!r}, which needs at least {mode.min_idle:g} s",
            )
        )


def _check_links(graph: CellGraph, schedule: Schedule, tol: float, bad: list[Violation]) -> None:
    omega = schedule.cycle_time
    for k, link in enumerate(graph.links):
        tail = schedule.vertex(graph.vertices[link.tail].name)
        head = schedule.vertex(graph.vertices[link.head].name)
        (earliest, _), (actual, _) = link_events(link, tail, head)
        earliest += link.offset - link.height * omega
        if actual < earliest - tol:
            bad.append(
                Violation(
                    "link",
                    f"links[{k}] {tail.name}->{head.name}",
                    f"{head.name} at {actual:.6g} s, earlier than {earliest:.6g} s allowed "
                    f"(offset {link.offset:g} s, height {link.height}; eq. 3.35/3.36)",
                )
            )


def recompute_energy(
    graph: CellGraph, schedule: Schedule, energy: Mapping[int, VertexEnergy] | None = None
) -> float | None:
    """Energy per cycle (J) from ``energy`` (default: the cell's measured profiles) at the
    schedule's durations and waits (:func:`robocell_cli.schedule.energy.evaluate`).

    ``None`` when no energy data is given and the cell does not have them.
    """
    if energy is None:
        energy = try_measured_energy(graph)
    if energy is None:
        return None
    return evaluate(graph, schedule, energy).total


FIGURE_RTOL = 1e-6
"""Relative tolerance between a figure a schedule document states and its recomputation."""

FIGURE_ATOL_J = 1e-6
"""Absolute tolerance of the same comparison, J."""

MEASURED_SOURCES = ("profile", "fit")
"""Energy sources the checker recomputes (from the cell's polynomials or samples)."""


def _stated_speed_violations(cell: Cell, schedule: Schedule) -> tuple[list[Violation], int]:
    """Compare each vertex's stated ``speed`` (%) with the speed limit of its duration.

    The MILP states the exact speed of the duration (rounded to 1e-6 %); the loop rounds
    it up to the next :data:`~robocell_cli.energy.speed_map.SPEED_STEP`, so that the
    movement is never slower than scheduled.  Accepted: ``[exact, exact + SPEED_STEP]``
    widened by :data:`FIGURE_RTOL` and 1e-6 %; a vertex without a speed map must state
    the cell's top speed limit.

    Returns
    -------
    (violations, speeds checked)
    """
    bad: list[Violation] = []
    checked = 0
    for robot in schedule.robots:
        for sv in robot.vertices:
            if sv.speed is None:
                continue
            checked += 1
            mapping = speed_map(cell, cell.find_vertex(sv.name).movement_data(sv.path))
            if mapping is None:
                low = high = cell.speed_limits.max
            else:
                lo, hi = mapping.duration_range
                low = float(mapping.speed(min(max(sv.movement, lo), hi)))
                high = min(low + SPEED_STEP, max(mapping.speed_range))
            margin = FIGURE_RTOL * abs(high) + 1e-6
            if not low - margin <= sv.speed <= high + margin:
                bad.append(
                    Violation(
                        "stated figure",
                        f"robots.{robot.name}.vertices.{sv.name}.speed",
                        f"states {sv.speed:.9g} %, the movement of {sv.movement:.9g} s "
                        f"takes a speed limit in [{low:.9g}, {high:.9g}] %",
                    )
                )
    return bad, checked


def _differs(stated: float, recomputed: float) -> bool:
    return not math.isclose(stated, recomputed, rel_tol=FIGURE_RTOL, abs_tol=FIGURE_ATOL_J)


def _number(value: object) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def check_stated_figures(
    graph: CellGraph, schedule: Schedule, document: Mapping[str, Any]
) -> tuple[list[Violation], int]:
    """Compare every energy a schedule document states with its recomputation.

    A schedule must not certify itself: ``energy.evaluated``, ``check.energy``, each
    robot's ``energy`` and each vertex's ``energy`` and ``movement_energy`` are recomputed
    from the cell's profiles at the schedule's durations (:func:`recompute_energy`) and
    must agree within :data:`FIGURE_RTOL` (relative) or :data:`FIGURE_ATOL_J`; each
    vertex's ``speed`` must be the joint-speed limit of its duration
    (:func:`_stated_speed_violations`); ``energy.milp``, the linearised
    figure, must lie between the evaluated energy less the tangents' linearisation errors
    (eq. 3.37) and the evaluated energy.  Vertices whose energy came from the estimator are
    not recomputed (nor, then, the totals).

    Returns
    -------
    (violations, figures checked)
    """
    bad, checked = _stated_speed_violations(graph.cell, schedule)
    measured = try_measured_energy(graph)
    if measured is None:
        return bad, checked
    evaluated = evaluate(graph, schedule, measured)
    sources = {
        str(v.get("name")): v.get("energy_source")
        for r in document.get("robots") or []
        if isinstance(r, Mapping)
        for v in r.get("vertices") or []
        if isinstance(v, Mapping)
    }
    all_measured = all(s is None or s in MEASURED_SOURCES for s in sources.values())

    def compare(where: str, stated_value: object, recomputed: float) -> None:
        nonlocal checked
        stated = _number(stated_value)
        if stated_value is None:
            return
        checked += 1
        if stated is None:
            bad.append(Violation("stated figure", where, f"not a number: {stated_value!r}"))
        elif _differs(stated, recomputed):
            bad.append(
                Violation(
                    "stated figure",
                    where,
                    f"states {stated:.9g} J, recomputed {recomputed:.9g} J "
                    f"(tolerance {FIGURE_RTOL:g} relative)",
                )
            )

    for r in document.get("robots") or []:
        if not isinstance(r, Mapping):
            continue
        robot = str(r.get("name"))
        robot_measured = True
        for v in r.get("vertices") or []:
            if not isinstance(v, Mapping):
                continue
            name = str(v.get("name"))
            if v.get("energy_source") not in (None, *MEASURED_SOURCES):
                robot_measured = False
                continue
            if name in evaluated.vertices:
                draw, vertex_total = evaluated.vertices[name]
                where = f"robots.{robot}.vertices.{name}"
                compare(f"{where}.energy", v.get("energy"), vertex_total)
                compare(f"{where}.movement_energy", v.get("movement_energy"), draw.movement_energy)
        if robot_measured and robot in evaluated.robots:
            compare(f"robots.{robot}.energy", r.get("energy"), evaluated.robots[robot])
    energy = document.get("energy")
    energy = energy if isinstance(energy, Mapping) else {}
    check = document.get("check")
    check = check if isinstance(check, Mapping) else {}
    if all_measured:
        compare("energy.evaluated", energy.get("evaluated"), evaluated.total)
        compare("check.energy", check.get("energy"), evaluated.total)
        milp = energy.get("milp")
        if milp is not None:
            checked += 1
            value = _number(milp)
            slack = sum(measured[i].linearisation_error for i in measured)
            low = evaluated.total - slack
            high = evaluated.total
            margin = FIGURE_RTOL * abs(evaluated.total) + FIGURE_ATOL_J
            if value is None or not (low - margin <= value <= high + margin):
                bad.append(
                    Violation(
                        "stated figure",
                        "energy.milp",
                        f"states {milp!r} J; the linearised energy of this schedule lies in "
                        f"[{low:.9g}, {high:.9g}] J (evaluated energy less the tangents' "
                        "linearisation errors, eq. 3.37)",
                    )
                )
    return bad, checked

"""The energy of a schedule and its power over one cycle (J, W, s).

One rule, used by the schedule reader (:mod:`robocell_cli.milp.extract`), the checker, the
replay simulator and the plots: a vertex draws its movement energy E(dm) during M, P_N
during its prior wait (N) and P_W during its post- and complementary waits (W; the power of
the power-saving idle mode the schedule picks there), and a robot draws its last vertex's
P_W (motors on) during the dummy's initial wait (thesis eq. 2.4-2.7, 3.26).  The cycle's
energy is the sum over robots, and it is the integral of :func:`power_curve`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from robocell_cli.cell.graph import CellGraph
from robocell_cli.energy.sources import (
    IdleOption,
    VertexEnergy,
    idle_option,
    idle_options,
    position_idle_options,
)
from robocell_cli.schedule.model import Schedule, ScheduledVertex
from robocell_cli.schedule.timeline import cycle_of, time_tolerance, wrap

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class VertexDraw:
    """What one scheduled vertex draws.

    Attributes
    ----------
    movement_energy
        E(dm) at the vertex's movement duration, J.
    power_before
        P_N during the prior wait, W.
    power_after
        P_W during the post- and complementary waits, in the idle state chosen, W.
    """

    movement_energy: float
    power_before: float
    power_after: float


def vertex_energy(sv: ScheduledVertex, draw: VertexDraw) -> float:
    """Energy of a vertex over its phases N, M and W, J."""
    return (
        draw.movement_energy
        + draw.power_before * sv.prior_wait
        + draw.power_after * (sv.post_wait + sv.complementary_wait)
    )


def wait_energy(sv: ScheduledVertex, draw: VertexDraw) -> float:
    """Energy of a vertex's waits (N and W, without the movement), J."""
    return draw.power_before * sv.prior_wait + draw.power_after * (
        sv.post_wait + sv.complementary_wait
    )


def robot_energy(
    initial_wait: float, vertex_energies: Sequence[float | None], resting_power: float | None
) -> float | None:
    """A robot's energy per cycle: its vertices' energies plus its initial wait at
    ``resting_power`` (the last vertex's P_W), J; ``None`` if any part is unknown."""
    if resting_power is None:
        return None
    total = 0.0
    for e in vertex_energies:
        if e is None:
            return None
        total += e
    return total + resting_power * initial_wait


def total_energy(schedule: Schedule) -> float | None:
    """Energy of a schedule per cycle, J: the sum of its robots' (``None`` if one is unknown)."""
    total = 0.0
    for robot in schedule.robots:
        if robot.energy is None:
            return None
        total += robot.energy
    return total


def idle_power(ve: VertexEnergy, options: Sequence[IdleOption] | None, mode: str | None) -> float:
    """P_W of a vertex in idle ``mode`` (motors on for ``None``), W.

    A mode the vertex does not allow (the checker reports it) draws the motors-on P_W.
    """
    if mode is None or options is None:
        return ve.power_after
    try:
        return idle_option(list(options), mode).power
    except KeyError:
        return ve.power_after


def measured_draw(
    ve: VertexEnergy, sv: ScheduledVertex, options: Sequence[IdleOption] | None
) -> VertexDraw:
    """What ``sv`` draws by the energy model ``ve`` (its profile and waiting powers)."""
    return VertexDraw(
        movement_energy=float(ve.profile(sv.movement)),
        power_before=ve.power_before,
        power_after=idle_power(ve, options, sv.idle_mode),
    )


def chosen_draw(
    graph: CellGraph,
    index: int,
    ve: VertexEnergy,
    sv: ScheduledVertex,
    idle: Mapping[int, Sequence[IdleOption]],
    position_idle: Mapping[tuple[int, int], Sequence[IdleOption]],
) -> VertexDraw:
    """What ``sv`` (graph vertex ``index``) draws, by its chosen path and position when its
    robot has alternatives: the path's profile, P_N at the path's start position (or the
    vertex's ``wait_power.before``), P_W at the chosen position (or of its idle mode).

    Raises
    ------
    KeyError
        If a vertex of a robot with alternatives names no known path or position.
    """
    gv = graph.vertices[index]
    if not gv.chooses:
        return measured_draw(ve, sv, idle.get(index))
    path = gv.path(sv.path or "")
    position = gv.position(sv.position or "")
    before = gv.power_before
    if before is None:
        before = graph.vertices[path.tail].positions[path.tail_position].power or 0.0
    after = float(position.power or 0.0)
    options = position_idle.get((index, position.index))
    if sv.idle_mode is not None and options:
        with contextlib.suppress(KeyError):  # the checker reports a mode not allowed here
            after = idle_option(list(options), sv.idle_mode).power
    return VertexDraw(
        movement_energy=float(ve.movement_profile(path.index)(sv.movement)),
        power_before=float(before),
        power_after=after,
    )


def resting_power(
    graph: CellGraph, robot: int, schedule: Schedule, energy: Mapping[int, VertexEnergy]
) -> float:
    """Power of robot ``robot`` during its initial wait, W: its last vertex's P_W, at the
    position chosen there when the robot has alternatives."""
    rc = graph.robots[robot]
    last = graph.vertices[rc.vertices[-1]]
    if last.chooses:
        name = schedule.robots[robot].vertices[-1].position or ""
        return float(last.position(name).power or 0.0)
    return energy[last.index].power_after


@dataclass(frozen=True)
class ScheduleEnergy:
    """A schedule's energy by an energy model (J).

    Attributes
    ----------
    vertices
        Per vertex name, its draw and its energy over N, M and W.
    robots
        Per robot name, its energy per cycle.
    total
        The cell's energy per cycle.
    """

    vertices: dict[str, tuple[VertexDraw, float]]
    robots: dict[str, float]
    total: float


def evaluate(
    graph: CellGraph, schedule: Schedule, energy: Mapping[int, VertexEnergy]
) -> ScheduleEnergy:
    """The schedule's energy by ``energy`` (per graph vertex index, every real vertex).

    Raises
    ------
    KeyError
        If a vertex of the graph has no energy model or is not in the schedule.
    """
    idle = idle_options(graph, dict(energy))
    position_idle = position_idle_options(graph)
    vertices: dict[str, tuple[VertexDraw, float]] = {}
    robots: dict[str, float] = {}
    for rc, rs in zip(graph.robots, schedule.robots, strict=True):
        energies: list[float | None] = []
        for i, sv in zip(rc.vertices, rs.vertices, strict=True):
            draw = chosen_draw(graph, i, energy[i], sv, idle, position_idle)
            e = vertex_energy(sv, draw)
            vertices[sv.name] = (draw, e)
            energies.append(e)
        resting = resting_power(graph, rc.index, schedule, energy)
        robot = robot_energy(rs.initial_wait, energies, resting)
        assert robot is not None  # every part is known
        robots[rs.name] = robot
    total = 0.0
    for e in robots.values():
        total += e
    return ScheduleEnergy(vertices=vertices, robots=robots, total=total)


@dataclass(frozen=True)
class PowerCurve:
    """Piecewise-constant power of a cell over one cycle.

    Attributes
    ----------
    times
        Breakpoints from 0 to the cycle time, s, ascending (K + 1 values).
    robots
        Per robot name, its power on each of the K intervals, W.
    total
        The cell's power on each interval, W (sum over robots).
    """

    times: FloatArray
    robots: dict[str, FloatArray]
    total: FloatArray

    def energy(self, robot: str | None = None) -> float:
        """Integral of the power over the cycle (J): the cell's, or one robot's."""
        values = self.total if robot is None else self.robots[robot]
        return float(np.sum(values * np.diff(self.times)))


def power_segments(
    graph: CellGraph,
    schedule: Schedule,
    energy: Mapping[int, VertexEnergy],
    robot: int,
) -> list[tuple[float, float, float]]:
    """``(start, end, power W)`` of robot ``robot``'s phases, unwrapped (s).

    P_N during prior waits, the average movement power E(dm)/dm during movements, P_W (of
    the idle mode chosen) during post- and complementary waits, and the last vertex's P_W
    during the initial wait.

    Raises
    ------
    ValueError
        If a vertex is scheduled in an idle mode its robot does not have.
    """
    idle = idle_options(graph, dict(energy))
    position_idle = position_idle_options(graph)
    rc = graph.robots[robot]
    rs = schedule.robots[robot]
    resting = resting_power(graph, robot, schedule, energy)
    segments = [(rs.cycle_start, rs.cycle_start + rs.initial_wait, resting)]
    for i, sv in zip(rc.vertices, rs.vertices, strict=True):
        if sv.idle_mode is not None and i not in idle and not rc.alternative:
            raise ValueError(f"vertex {sv.name!r} has idle mode {sv.idle_mode!r} but no modes")
        draw = chosen_draw(graph, i, energy[i], sv, idle, position_idle)
        m_end = sv.start + sv.movement
        segments.append((sv.start - sv.prior_wait, sv.start, draw.power_before))
        if sv.movement > 0.0:
            segments.append((sv.start, m_end, draw.movement_energy / sv.movement))
        segments.append((m_end, m_end + sv.post_wait + sv.complementary_wait, draw.power_after))
    return segments


def power_curve(
    graph: CellGraph, schedule: Schedule, energy: Mapping[int, VertexEnergy]
) -> PowerCurve:
    """The cell's power over one cycle, per robot.

    Parameters
    ----------
    graph : CellGraph
        The cell's graph.
    schedule : Schedule
        The schedule; its robots in the graph's order.
    energy : mapping of int to VertexEnergy
        Energy of every real vertex (profiles and waiting powers).

    Returns
    -------
    PowerCurve
        Its integral equals :func:`evaluate`'s total (profiles at the chosen durations plus
        the waits at their powers) up to the time tolerance times the power: breakpoints
        within :func:`~robocell_cli.schedule.timeline.time_tolerance` of each other are one.

    Raises
    ------
    ValueError
        If the cycle time is not positive, the robots do not match or a vertex has no
        energy.
    """
    omega = cycle_of(graph, schedule)
    missing = [v.name for v in graph.real_vertices if v.index not in energy]
    if missing:
        raise ValueError(f"no energy for vertex(es) {', '.join(missing)}")
    per_robot: list[list[tuple[float, float, float]]] = []
    breaks = {0.0, omega}
    for r in range(len(graph.robots)):
        pieces = []
        for start, end, watts in power_segments(graph, schedule, energy, r):
            for x0, x1 in wrap(start, end, omega):
                pieces.append((x0, x1, watts))
                breaks.update((x0, x1))
        per_robot.append(pieces)
    # breakpoints closer than the time tolerance are one instant: two robots' phases that
    # meet there (up to float noise) would otherwise leave a sliver of an interval, drawn
    # as a spike of the total that no robot's power shows
    tol = time_tolerance(omega)
    clusters: list[list[float]] = []
    for x in sorted(breaks):
        if clusters and x - clusters[-1][0] <= tol:
            clusters[-1].append(x)
        else:
            clusters.append([x])
    kept = [omega if c[-1] == omega else c[0] for c in clusters]  # 0 and omega stay
    snapped = {x: k for k, c in enumerate(clusters) for x in c}
    times = np.array(kept, dtype=np.float64)
    robots: dict[str, FloatArray] = {}
    for rc, pieces in zip(graph.robots, per_robot, strict=True):
        values = np.zeros(times.size - 1, dtype=np.float64)
        for x0, x1, watts in pieces:
            values[snapped[x0] : snapped[x1]] += watts
        robots[rc.name] = values
    total = np.sum(np.array(list(robots.values())), axis=0)
    return PowerCurve(times=times, robots=robots, total=total)

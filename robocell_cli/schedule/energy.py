"""The energy of a schedule and its power over one cycle (J, W, s).

One rule, used by the schedule reader (:mod:`robocell_cli.milp.extract`), the checker, the
replay simulator and the plots: a vertex draws its movement energy E(dm) during M, P_N
during its prior wait (N) and P_W during its post- and complementary waits (W; the power of
the power-saving idle mode the schedule picks there), and a robot draws its last vertex's
P_W (motors on) during the dummy's initial wait (thesis eq. 2.4-2.7, 3.26).  The cycle's
energy is the sum over robots, and it is the integral of :func:`power_curve`.
"""

from __future__ import annotations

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


def idle_power(
    ve: VertexEnergy, position: int, options: Sequence[IdleOption] | None, mode: str | None
) -> float:
    """P_W of a vertex at ``position`` (index) in idle ``mode`` (motors on for ``None``), W.

    A mode the vertex does not allow there (the checker reports it) draws the motors-on P_W.
    """
    motors_on = ve.position_powers[position]
    if mode is None or not options:
        return motors_on
    try:
        return idle_option(list(options), mode).power
    except KeyError:
        return motors_on


def chosen_draw(
    graph: CellGraph,
    index: int,
    ve: VertexEnergy,
    sv: ScheduledVertex,
    idle: Mapping[tuple[int, int], Sequence[IdleOption]],
) -> VertexDraw:
    """What ``sv`` (graph vertex ``index``) draws by the energy model ``ve``, along the path
    and at the position it takes (its one path and position unless its robot chooses): the
    path's profile at ``sv.movement``, the path's P_N, the position's P_W (or its idle
    mode's, ``idle`` by (vertex, position) from
    :func:`~robocell_cli.energy.sources.idle_options`).

    Raises
    ------
    KeyError
        If ``sv`` names no path or position the vertex has.
    """
    gv = graph.vertices[index]
    path = gv.path(sv.path)
    position = gv.position(sv.position).index
    return VertexDraw(
        movement_energy=float(ve.movement_profile(path.index)(sv.movement)),
        power_before=ve.paths[path.index].power_before,
        power_after=idle_power(ve, position, idle.get((index, position)), sv.idle_mode),
    )


def resting_power(
    graph: CellGraph, robot: int, closing: ScheduledVertex, energy: Mapping[int, VertexEnergy]
) -> float:
    """Power of robot ``robot`` during its initial wait, W: P_W (motors on) of its last
    vertex at the position ``closing`` (that vertex in the schedule) takes."""
    last = graph.vertices[graph.robots[robot].vertices[-1]]
    return energy[last.index].position_powers[last.position(closing.position).index]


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
    idle = idle_options(graph, energy)
    vertices: dict[str, tuple[VertexDraw, float]] = {}
    robots: dict[str, float] = {}
    for rc, rs in zip(graph.robots, schedule.robots, strict=True):
        energies: list[float | None] = []
        for i, sv in zip(rc.vertices, rs.vertices, strict=True):
            draw = chosen_draw(graph, i, energy[i], sv, idle)
            e = vertex_energy(sv, draw)
            vertices[sv.name] = (draw, e)
            energies.append(e)
        resting = resting_power(graph, rc.index, rs.vertices[-1], energy)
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
    during the initial wait (one rule with :func:`evaluate`: :func:`chosen_draw`).
    """
    idle = idle_options(graph, energy)
    rc = graph.robots[robot]
    rs = schedule.robots[robot]
    resting = resting_power(graph, robot, rs.vertices[-1], energy)
    segments = [(rs.cycle_start, rs.cycle_start + rs.initial_wait, resting)]
    for i, sv in zip(rc.vertices, rs.vertices, strict=True):
        draw = chosen_draw(graph, i, energy[i], sv, idle)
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

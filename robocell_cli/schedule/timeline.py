"""The timeline of a schedule: phase intervals, the cyclic wrap and periodic overlaps.

Every rule about *when* something happens in a cycle lives here, with one time tolerance
(:func:`time_tolerance`), so the checker, the replay simulator, the loop and the plots agree:

- the phases N, M, W of a vertex are :meth:`ScheduledVertex.interval
  <robocell_cli.schedule.model.ScheduledVertex.interval>` (a dummy's, the robot's cycle start
  and initial wait: :meth:`Schedule.phase_interval
  <robocell_cli.schedule.model.Schedule.phase_interval>`); :func:`robot_bars` splits them
  into the pieces a Gantt chart draws;
- a vertex as a simulator runs it (its simulated movement, the W phase filling the rest):
  :func:`as_run`; as a collision-zone check sees it (a movement the speed limit's
  0.01 % quantisation shortened ends as scheduled): :func:`as_run_for_zones`;
- the two events a link ties together: :func:`link_events` (eq. 3.35/3.36);
- an interval folded into one cycle ``[0, omega)``: :func:`wrap`, :func:`wrap_point`;
- whether two phases repeated every omega come closer than a gap (the MILP's disjunction
  (3.14)-(3.22)): :func:`phases_overlap`, by the shifts that would separate them,
  :func:`separating_shifts`; where two non-empty phases overlap in time:
  :func:`periodic_overlap`; the declared zones a schedule violates: :func:`zones_too_close`;
- the part of a phase a fractional collision cut keeps apart: :func:`phase_part`,
  :func:`resolution_intervals`.

Times in s.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass, replace

from robocell_cli.cell.graph import (
    DUMMY_SUFFIX,
    WHOLE_PHASE,
    CellGraph,
    GraphLink,
    Resolution,
    Window,
)
from robocell_cli.schedule.model import Schedule, ScheduledVertex

Interval = tuple[float, float]
"""``(start, end)`` in s."""


def time_tolerance(cycle_time: float) -> float:
    """The one absolute time tolerance, s: 1e-6 of the cycle time, at least 1e-6 s.

    Solver round-off is far below it; anything a person could see is far above it.
    """
    return max(1e-6, 1e-6 * abs(cycle_time))


def cycle_of(graph: CellGraph, schedule: Schedule) -> float:
    """The schedule's cycle time omega (s), checked to be drawable against ``graph``.

    Raises
    ------
    ValueError
        If the cycle time is not positive and finite or the schedule's robots are not the
        graph's in number.
    """
    omega = float(schedule.cycle_time)
    if not (math.isfinite(omega) and omega > 0.0):
        raise ValueError(f"the schedule's cycle time must be positive, got {omega!r} s")
    if len(schedule.robots) != len(graph.robots):
        raise ValueError(
            f"the schedule has {len(schedule.robots)} robots but the cell "
            f"{graph.cell.name!r} has {len(graph.robots)}"
        )
    return omega


def wrap(start: float, end: float, omega: float, tol: float | None = None) -> list[Interval]:
    """The interval ``[start, end]`` (s) folded into the cycle ``[0, omega]``, as pieces.

    Empty intervals (up to ``tol``, default :func:`time_tolerance`) give no piece; an interval
    running past the cycle's end continues from 0.
    """
    tol = time_tolerance(omega) if tol is None else tol
    remaining = end - start
    if remaining <= tol:
        return []
    cursor = start % omega
    if cursor > omega - tol:
        cursor = 0.0
    pieces = []
    while remaining > tol:
        stop = min(omega, cursor + remaining)
        pieces.append((cursor, stop))
        remaining -= stop - cursor
        cursor = 0.0
    return pieces


def wrap_point(x: float, omega: float, closing: bool, tol: float | None = None) -> float:
    """A time folded into the cycle: into ``(0, omega]`` for ends, ``[0, omega)`` for starts."""
    tol = time_tolerance(omega) if tol is None else tol
    folded = x % omega
    if folded > omega - tol:
        folded = 0.0
    if closing and folded < tol and x > tol:
        folded = omega
    return folded


def separating_shifts(
    a: Interval, b: Interval, omega: float, gap: float, tol: float
) -> tuple[int, int]:
    """The shifts k (whole cycles) that keep two phases, repeated every omega, ``gap`` apart.

    ``b``'s k-th occurrence ``[b_0 + k*omega, b_1 + k*omega]`` fits between ``a``'s end plus
    the gap and ``a``'s next start minus the gap for every integer ``lo <= k <= hi``
    (within ``tol`` s); none when ``lo > hi``.  This is the order variable of the MILP's
    disjunction (3.14)-(3.22); as there, an empty phase (length 0, e.g. no prior wait) is an
    instant at which the robot is in that pose, and it must not fall inside the other phase.
    """
    len_b = max(b[1] - b[0], 0.0)
    lo = a[1] + gap - b[0]
    hi = a[0] + omega - len_b - gap - b[0]
    slack = tol / omega
    return math.ceil(lo / omega - slack), math.floor(hi / omega + slack)


def phases_overlap(a: Interval, b: Interval, omega: float, gap: float, tol: float) -> bool:
    """Whether two phase intervals, repeated every omega, come closer than ``gap``: no shift
    separates them (:func:`separating_shifts`)."""
    lo, hi = separating_shifts(a, b, omega, gap, tol)
    return lo > hi


def phase_part(interval: Interval, window: Window) -> Interval:
    """The part of a phase ``[a, b]`` in a window of fractions of its duration,
    ``[a + f_lo*(b - a), a + f_hi*(b - a)]`` (docs/model.md FC1); the phase itself for the
    whole window."""
    if window == WHOLE_PHASE:
        return interval
    a, b = interval
    return a + window[0] * (b - a), a + window[1] * (b - a)


def resolution_intervals(
    graph: CellGraph, schedule: Schedule, res: Resolution
) -> tuple[Interval, Interval]:
    """The two intervals a resolution keeps apart in ``schedule``: each side's phase, or
    its part in the side's window (:func:`phase_part`)."""
    return (
        phase_part(schedule.phase_interval(graph, res.first, res.first_phase), res.first_window),
        phase_part(schedule.phase_interval(graph, res.second, res.second_phase), res.second_window),
    )


def zones_too_close(
    graph: CellGraph, schedule: Schedule, known: Collection[Resolution] = ()
) -> list[Resolution]:
    """The cell's declared collision zones, not in ``known``, whose two phases come closer
    than the safety gap in ``schedule`` (:func:`phases_overlap`), normalised; a zone naming
    alternatives counts only where the schedule chose them."""
    omega = schedule.cycle_time
    tol = time_tolerance(omega)
    out = []
    for zone in graph.collision_zones:
        res = zone.normalised()
        if res in known:
            continue
        if not (
            schedule.chose(graph, res.first, res.first_choice)
            and schedule.chose(graph, res.second, res.second_choice)
        ):
            continue  # a zone on an alternative the schedule did not choose
        a = schedule.phase_interval(graph, res.first, res.first_phase)
        b = schedule.phase_interval(graph, res.second, res.second_phase)
        if phases_overlap(a, b, omega, graph.safety_gap, tol):
            out.append(res)
    return out


def periodic_overlap(
    a: Interval, b: Interval, omega: float, tol: float | None = None
) -> Interval | None:
    """The first overlap in time of two intervals repeated every ``omega`` s, within [0, omega).

    ``None`` when they do not overlap by more than ``tol`` (default :func:`time_tolerance`),
    and for an empty interval (the replay simulator's notion of a collision: two robots in
    the zone at the same time for a while).
    """
    tol = time_tolerance(omega) if tol is None else tol
    if a[1] - a[0] <= tol or b[1] - b[0] <= tol:
        return None
    base = a[0] % omega
    a0, a1 = base, base + (a[1] - a[0])
    shift = (b[0] - a[0]) % omega
    for k in (-1, 0, 1):
        b0 = a0 + shift + k * omega
        b1 = b0 + (b[1] - b[0])
        lo, hi = max(a0, b0), min(a1, b1)
        if hi - lo > tol:
            return lo % omega, lo % omega + (hi - lo)
    return None


def as_run(sv: ScheduledVertex, duration: float) -> ScheduledVertex:
    """``sv`` as a simulator runs it: the movement takes ``duration`` s from its start and
    the W phase fills the rest up to the scheduled end (none if the movement overruns it)."""
    return replace(
        sv,
        movement=duration,
        post_wait=max(sv.end - sv.start - duration, 0.0),
        complementary_wait=0.0,
    )


def as_run_for_zones(
    sv: ScheduledVertex, duration: float, resolution: float, omega: float
) -> ScheduledVertex:
    """``sv`` as a collision-zone check sees it run with a ``duration`` s movement.

    The interpolation phase realises a scheduled movement with a speed limit on a 0.01 %
    grid, rounded up, so the run ends early by less than ``resolution`` s (the bound
    :meth:`SpeedDurationMap.duration_resolution
    <robocell_cli.energy.speed_map.SpeedDurationMap.duration_resolution>` derives at the
    limit run; 0 for a fixed duration).  Everything else starts as scheduled, so that
    shortening moves one boundary only: the start of the vertex's own W phase.  A zone the
    MILP made touch exactly there would overlap by the rounding alone, so a movement
    ending early by no more than ``resolution`` (plus :func:`time_tolerance`) ends as
    scheduled here; a shorter or longer one is the run's (:func:`as_run`), so any overlap
    longer than the rounding can cause is still found.  Energies use :func:`as_run`.
    """
    early = sv.movement - duration
    if 0.0 < early <= resolution + time_tolerance(omega):
        duration = sv.movement
    return as_run(sv, duration)


def _event(v: ScheduledVertex, which: str) -> float:
    if which == "start":
        return v.start
    if which == "end":
        return v.start + v.movement
    return v.end  # "leave": the end of the W phase


def link_events(
    link: GraphLink, tail: ScheduledVertex, head: ScheduledVertex
) -> tuple[tuple[float, bool], tuple[float, bool]]:
    """``((tail time, is an end), (head time, is an end))`` of a link's two events, s.

    For the thesis's ``finish_to_start`` link (eq. 3.35/3.36): the end of the tail's
    movement plus, for a robot, its post-wait, and the start of the head's prior wait; for
    the other types the named start or end of each movement.  The link holds when the head's
    time is at least the tail's plus ``offset - height * omega``.
    """
    if link.type == "finish_to_start":
        finished = tail.start + tail.movement + (0.0 if link.tail_is_entity else tail.post_wait)
        return (finished, True), (head.start - head.prior_wait, False)
    first, _, second = link.type.partition("_to_")
    return (_event(tail, first), first != "start"), (_event(head, second), second != "start")


BAR_KINDS = ("prior_wait", "movement", "post_wait", "complementary_wait", "initial_wait")
"""Pieces of a robot's cycle: a vertex's phases N, M, W (W split into post-wait and
complementary wait), and the dummy's initial wait."""


@dataclass(frozen=True)
class Bar:
    """One piece of a robot's cycle, not wrapped into the cycle (s).

    Attributes
    ----------
    kind
        One of :data:`BAR_KINDS`.
    vertex
        The vertex's name (``ROBOT:start`` for the initial wait).
    start, end
        Unwrapped times, s.
    idle
        Whether the piece is spent in a power-saving idle mode.
    """

    kind: str
    vertex: str
    start: float
    end: float
    idle: bool = False


def robot_bars(schedule: Schedule, robot: int) -> list[Bar]:
    """The pieces of robot ``robot``'s cycle: its initial wait, then N, M, post-wait and
    complementary wait of each vertex in order (unwrapped, s)."""
    rs = schedule.robots[robot]
    out = [
        Bar(
            "initial_wait", rs.name + DUMMY_SUFFIX, rs.cycle_start, rs.cycle_start + rs.initial_wait
        )
    ]
    for sv in rs.vertices:
        m_end = sv.start + sv.movement
        idle = sv.idle_mode is not None
        out.append(Bar("prior_wait", sv.name, sv.start - sv.prior_wait, sv.start))
        out.append(Bar("movement", sv.name, sv.start, m_end))
        out.append(Bar("post_wait", sv.name, m_end, m_end + sv.post_wait, idle))
        w_end = m_end + sv.post_wait + sv.complementary_wait
        out.append(Bar("complementary_wait", sv.name, m_end + sv.post_wait, w_end, idle))
    return out

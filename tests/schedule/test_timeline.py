"""The timeline: tolerance, cyclic wrap, link events and a vertex as a simulator runs it.

The overlap rules themselves are tested where they were first specified, tests/solve/test_checker.py
(``phases_overlap``) and tests/simulators/test_replay.py (``periodic_overlap``).  Times in s,
exact where the arithmetic is exact in binary floating point, else to 1e-12 s.
"""

from __future__ import annotations

import pytest

from robocell_cli.cell.graph import GraphLink
from robocell_cli.schedule import RobotSchedule, Schedule, ScheduledVertex
from robocell_cli.schedule.timeline import (
    as_run,
    as_run_for_zones,
    link_events,
    robot_bars,
    time_tolerance,
    wrap,
    wrap_point,
)


def test_time_tolerance_is_a_millionth_of_the_cycle_at_least_a_microsecond() -> None:
    assert time_tolerance(10.0) == pytest.approx(1e-5, rel=1e-12)
    assert time_tolerance(0.5) == 1e-6


@pytest.mark.parametrize(
    ("start", "end", "pieces"),
    [
        (1.0, 3.0, [(1.0, 3.0)]),
        (9.0, 12.0, [(9.0, 10.0), (0.0, 2.0)]),  # past the cycle's end: continues from 0
        (-2.0, 1.0, [(8.0, 10.0), (0.0, 1.0)]),  # before 0: free-phase cycles
        (4.0, 4.0, []),  # empty
        (10.0, 11.0, [(0.0, 1.0)]),  # a whole cycle later
    ],
)
def test_wrap_folds_into_the_cycle(start: float, end: float, pieces: list) -> None:
    got = wrap(start, end, 10.0)
    assert len(got) == len(pieces)
    for piece, expected in zip(got, pieces, strict=True):
        assert piece == pytest.approx(expected, abs=1e-12)


def test_wrap_point_puts_ends_at_the_cycle_end_and_starts_at_0() -> None:
    assert wrap_point(10.0, 10.0, closing=True) == 10.0
    assert wrap_point(10.0, 10.0, closing=False) == 0.0
    assert wrap_point(13.0, 10.0, closing=False) == pytest.approx(3.0, abs=1e-12)


def _v(name: str, start: float, prior: float, movement: float, post: float) -> ScheduledVertex:
    return ScheduledVertex(name, start, prior, movement, post, 1.0)


@pytest.mark.parametrize(
    ("kind", "entity", "expected"),
    [
        # tail a: movement [1, 3], post-wait 0.5; head b: prior wait [4.5, 5], movement [5, 7]
        ("finish_to_start", False, ((3.5, True), (4.5, False))),
        ("finish_to_start", True, ((3.0, True), (4.5, False))),  # an entity has no post-wait
        ("start_to_start", False, ((1.0, False), (5.0, False))),
        ("end_to_end", False, ((3.0, True), (7.0, True))),
        ("start_to_end", False, ((1.0, False), (7.0, True))),
    ],
)
def test_link_events(kind: str, entity: bool, expected: tuple) -> None:
    link = GraphLink(0, 1, 0.0, 0, kind, entity)
    assert link_events(link, _v("a", 1.0, 0.0, 2.0, 0.5), _v("b", 5.0, 0.5, 2.0, 0.0)) == expected


def test_as_run_fills_the_slot_with_the_w_phase() -> None:
    """Scheduled: movement [1, 4], W [4, 6].  Run in 2 s: W [3, 6]; in 6 s: no W."""
    sv = _v("a", 1.0, 0.0, 3.0, 1.0)
    assert sv.end == 6.0
    ran = as_run(sv, 2.0)
    assert (ran.interval("M"), ran.interval("W")) == ((1.0, 3.0), (3.0, 6.0))
    over = as_run(sv, 6.0)
    assert over.interval("W") == (7.0, 7.0)


@pytest.mark.parametrize(
    ("duration", "resolution", "w_start"),
    [
        (2.9999, 2e-4, 4.0),  # 0.1 ms early, within the speed resolution: as scheduled
        (2.9999, 5e-5, 3.9999),  # 0.1 ms early, more than the resolution explains
        (2.0, 2e-4, 3.0),  # 1 s early: the run's
        (3.0001, 2e-4, 4.0001),  # late: the run's (rounding never makes a movement longer)
        (3.0, 0.0, 4.0),
        # within the time tolerance (1e-6 of the 10 s cycle) beyond the resolution
        (3.0 - 2e-4 - 5e-6, 2e-4, 4.0),
        (3.0 - 2e-4 - 2e-5, 2e-4, 4.0 - 2e-4 - 2e-5),
    ],
)
def test_as_run_for_zones_holds_what_rounding_moved(
    duration: float, resolution: float, w_start: float
) -> None:
    """Scheduled: movement [1, 4], W [4, 6], cycle 10 s; the W phase a zone check sees."""
    sv = _v("a", 1.0, 0.0, 3.0, 1.0)
    held = as_run_for_zones(sv, duration, resolution, 10.0)
    assert held.interval("W") == pytest.approx((w_start, 6.0), abs=1e-12)
    assert held.interval("M") == pytest.approx((1.0, w_start), abs=1e-12)


def test_robot_bars_cover_the_cycle() -> None:
    """Initial wait [0, 1], then a: N [1, 1.5], M [1.5, 3], post [3, 3.5], compl. [3.5, 4.5]."""
    a = _v("a", 1.5, 0.5, 1.5, 0.5)
    schedule = Schedule("c", 4.5, [RobotSchedule("R", "robot", 0.0, 1.0, [a])])
    bars = robot_bars(schedule, 0)
    assert [(b.kind, b.start, b.end) for b in bars] == [
        ("initial_wait", 0.0, 1.0),
        ("prior_wait", 1.0, 1.5),
        ("movement", 1.5, 3.0),
        ("post_wait", 3.0, 3.5),
        ("complementary_wait", 3.5, 4.5),
    ]
    assert bars[0].vertex == "R:start"

"""The replay simulator: interpolation of the cell's samples and collisions from zones."""

from __future__ import annotations

import pytest

from robocell_cli.cell.load import load_cell
from robocell_cli.schedule import RobotSchedule, Schedule, ScheduledVertex
from robocell_cli.schedule.timeline import periodic_overlap
from robocell_cli.simulators import available, create
from robocell_cli.simulators.base import SimulatorError
from robocell_cli.simulators.replay import ReplaySimulator
from tests.conftest import FIXTURES, example


def test_measure_interpolates_samples() -> None:
    """L-pick: samples (55 %, 3.73 s, 4691.6 J) and (77.5 %, 2.743 s, 4915.3 J).

    At 66.25 %: 1/speed halfway in 1/speed is not 66.25 %; at the sample speeds the values
    are exact, and between them the duration is linear in 1/speed:
    d(60) = 3.73 + (1/60 - 1/55)/(1/77.5 - 1/55) * (2.743 - 3.73).
    """
    cell = load_cell(example("turntable-handover"))
    sim = ReplaySimulator()
    m = sim.measure(cell, "L-pick", 55.0)
    assert (m.duration, m.energy) == pytest.approx((3.73, 4691.6), abs=1e-9)
    frac = (1 / 60 - 1 / 55) / (1 / 77.5 - 1 / 55)
    d60 = 3.73 + frac * (2.743 - 3.73)
    m = sim.measure(cell, "L-pick", 60.0)
    assert m.duration == pytest.approx(d60, rel=1e-12)
    e60 = 4691.6 + (d60 - 3.73) / (2.743 - 3.73) * (4915.3 - 4691.6)
    assert m.energy == pytest.approx(e60, rel=1e-12)
    assert (m.power_before, m.power_after) == (520, 560)
    with pytest.raises(SimulatorError, match="not 5 %"):
        sim.measure(cell, "L-pick", 5.0)


@pytest.mark.parametrize(
    ("a", "b", "omega", "expected"),
    [
        ((0, 2), (1, 3), 10, (1, 2)),
        ((0, 2), (2, 3), 10, None),
        ((9, 11), (0.5, 1.5), 10, (0.5, 1.0)),  # a wraps onto [0, 1] of the next cycle
        ((1, 1), (0, 5), 10, None),
    ],
)
def test_periodic_overlap(a: tuple, b: tuple, omega: float, expected: tuple | None) -> None:
    hit = periodic_overlap(a, b, omega)
    if expected is None:
        assert hit is None
    else:
        assert hit == pytest.approx(expected)


def test_registry() -> None:
    assert "replay" in available()
    assert create("replay").name == "replay"
    with pytest.raises(SimulatorError, match="unknown simulator 'nope'"):
        create("nope")


def test_entry_point_simulators_are_found(monkeypatch: pytest.MonkeyPatch) -> None:
    """A third-party package's ``robocell.simulators`` entry point is listed and created."""
    from importlib.metadata import EntryPoint

    from robocell_cli.simulators import base

    ep = EntryPoint("thirdparty", "robocell_cli.simulators.replay:factory", base.ENTRY_POINT_GROUP)
    monkeypatch.setattr(base, "entry_points", lambda group: [ep] if group == ep.group else [])
    assert "thirdparty" in available()
    assert create("thirdparty").name == "replay"


def test_unmeasured_vertex_is_a_clear_error() -> None:
    cell = load_cell(example("physics-turntable"))
    with pytest.raises(SimulatorError, match="carries no samples or movement bounds"):
        ReplaySimulator().measure(cell, "L-place", 100.0)


@pytest.mark.parametrize(("speed", "expected"), [(100.0, None), (10.0, (2.0, 3.0))])
def test_zones_are_checked_with_the_replayed_movement(
    speed: float, expected: tuple[float, float] | None
) -> None:
    """a's movement is scheduled for 3 s on [0, 3] s, b's on [2, 3] s (zone a:M x b:M).  At
    100 % a replays in dm_min = 1 s, on [0, 1] s: no collision; at 10 % in dm_max = 3 s,
    colliding on [2, 3] s.  The W phase fills the rest of a's slot either way."""
    from robocell_cli.cell.model import Cell
    from robocell_cli.schedule import RobotSchedule, Schedule, ScheduledVertex

    cell = Cell.model_validate(
        {
            "name": "replayed",
            "robots": [
                {"name": "R1", "vertices": [{"name": "a", "movement": {"min": 1, "max": 3}}]},
                {"name": "R2", "vertices": [{"name": "b", "movement": {"min": 1, "max": 3}}]},
            ],
            "collision_zones": [{"between": ["a:M", "b:M"]}],
        }
    )
    a = ScheduledVertex("a", 0.0, 0.0, 3.0, 0.0, 3.0, speed=speed)
    b = ScheduledVertex("b", 2.0, 0.0, 1.0, 0.0, 3.0, speed=100.0)
    schedule = Schedule(
        "replayed",
        6.0,
        [RobotSchedule("R1", "robot", 0.0, 0.0, [a]), RobotSchedule("R2", "robot", 0.0, 2.0, [b])],
    )
    assert schedule.vertex("a") is a  # a schedule already looked into (the loop's are)
    run = ReplaySimulator().run(cell, schedule)
    assert [v.duration for v in run.vertices] == pytest.approx([3.0 if speed == 10.0 else 1.0, 1.0])
    if expected is None:
        assert run.collisions == ()
    else:
        (hit,) = run.collisions
        assert (hit.start, hit.end) == pytest.approx(expected, abs=1e-12)


def _touching_schedule(r1v0_movement: float, r1v0_speed: float) -> Schedule:
    """The rounding-touch cell at 2.1 s: R0 moves on [0, 1.5] s and waits in r0v2's W phase
    [1.5, 2.1] s; r1v0 moves from 1.5 s for ``r1v0_movement`` s at ``r1v0_speed`` %, its W
    phase filling the rest of its slot up to 2.1 s."""
    r0 = [
        ScheduledVertex("r0v0", 0.0, 0.0, 0.5, 0.0, 0.0, speed=100.0),
        ScheduledVertex("r0v1", 0.5, 0.0, 0.5, 0.0, 0.0, speed=100.0),
        ScheduledVertex("r0v2", 1.0, 0.0, 0.5, 0.0, 0.6, speed=100.0),
    ]
    r1v0 = ScheduledVertex(
        "r1v0", 1.5, 0.0, r1v0_movement, 0.0, 0.6 - r1v0_movement, speed=r1v0_speed
    )
    return Schedule(
        "rounding-touch",
        2.1,
        [
            RobotSchedule("R0", "robot", 0.0, 0.0, r0),
            RobotSchedule("R1", "robot", 0.0, 1.5, [r1v0]),
        ],
    )


# r1v0's duration at v %: d(v) = 0.5 - S/100 + S/v with S = 0.25 s / (1/10 - 1/100) (its
# bounds 0.5 s at 100 % and 0.75 s at 10 %, linear in 1/v); the 0.01 % quantisation can
# shorten a scheduled duration by less than d(v - 0.01) - d(v) = S 0.01 / (v (v - 0.01)),
# 5.9e-5 s at 21.74 % (derivation in docs/simulators.md).
_S = 0.25 / (1 / 10 - 1 / 100)


def _d(v: float) -> float:
    return 0.5 - _S / 100 + _S / v


@pytest.mark.parametrize(
    ("movement", "speed", "expected"),
    [
        # 0.6 s is 21.739 %, rounded up to 21.74 %: the movement ends 5.1 us early, the
        # rounding's; the W phases touch at 2.1 s as scheduled, no collision
        (0.6, 21.74, None),
        # a real overlap of 10 ms: r1v0 scheduled to end at 2.09 s (23.585 %, rounded up to
        # 23.59 %) is in its W phase on [2.09, 2.1] s with r0v2; found, as scheduled
        (0.59, 23.59, (2.09, 2.1)),
        # 22 % is faster than rounding 0.6 s can make it (1.5 ms early, the bound is
        # 5.7e-5 s): the early W phase [1.5 + d(22), 2.1] s is a collision
        (0.6, 22.0, (1.5 + _d(22.0), 2.1)),
    ],
)
def test_speed_rounding_is_no_collision_but_a_real_overlap_is(
    movement: float, speed: float, expected: tuple[float, float] | None
) -> None:
    cell = load_cell(FIXTURES / "valid" / "rounding-touch.yaml")
    run = ReplaySimulator().run(cell, _touching_schedule(movement, speed))
    replayed = {v.name: v.duration for v in run.vertices}["r1v0"]
    assert replayed == pytest.approx(_d(speed), abs=1e-12)
    assert replayed < movement  # the movement ends early in every case
    if expected is None:
        assert run.collisions == ()
    else:
        (hit,) = run.collisions
        assert {(hit.first, hit.first_phase), (hit.second, hit.second_phase)} == {
            ("r0v2", "W"),
            ("r1v0", "W"),
        }
        assert (hit.start, hit.end) == pytest.approx(expected, abs=1e-9)


def test_speed_rounding_leaves_the_energy_as_run() -> None:
    """The collision check holds a rounded movement's end to the schedule; the energy is
    still the run's: r1v0 E(d) = 200/d + 50 d at the replayed d(21.74 %) and 100 W for the
    0.6 s - d it waits (hand derivation; R0 and the initial wait as in test_loop.py)."""
    cell = load_cell(FIXTURES / "valid" / "rounding-touch.yaml")
    run = ReplaySimulator().run(cell, _touching_schedule(0.6, 21.74))
    d = _d(21.74)
    r1 = 200.0 / d + 50.0 * d + 100.0 * (0.6 - d) + 100.0 * 1.5
    assert run.energy == pytest.approx(1275.0 + 60.0 + r1, rel=1e-12)


@pytest.mark.slow
def test_an_anytime_schedule_of_a_generated_cell_replays_collision_free() -> None:
    """Repro 2: ``robocell generate --robots 5 --seed 3``, then ``robocell optimise CELL
    --anytime --time-limit 90`` reported the collision R2-q1t1:W x R3-q1t4:M on
    [0.33766, 0.33970] s of its best schedule (kept in tests/fixtures/schedules), a zone
    the schedule makes touch at 0.33976 s.  The independent checker accepts the schedule
    with every declared zone; its speed limits are the interpolation phase's; the replayed
    movements end up to 2.26 ms early (12.66 % and 16.64 % are slow limits, where a 0.01 %
    step is worth milliseconds), each within its derived bound: no collision."""
    from dataclasses import replace

    from robocell_cli.cell.graph import build_graph
    from robocell_cli.energy.sources import speed_map
    from robocell_cli.generator import GeneratorParameters, generate_cell
    from robocell_cli.schedule.json_io import load_schedule
    from robocell_cli.solve.checker import check_schedule
    from robocell_cli.solve.loop import interpolate_speeds

    cell = generate_cell(replace(GeneratorParameters(), robots=5), 3)
    schedule = load_schedule(FIXTURES / "schedules" / "generated-R5-3-anytime.json")
    report = check_schedule(cell, schedule, build_graph(cell).collision_zones)
    assert report.ok, report.violations
    assert interpolate_speeds(cell, schedule) == schedule
    run = ReplaySimulator().run(cell, schedule)
    assert run.collisions == ()
    replayed = {v.name: v.duration for v in run.vertices}
    early = []
    for robot in schedule.robots:
        for v in robot.vertices:
            mapping = speed_map(cell, cell.find_vertex(v.name).movement_data(v.path))
            assert mapping is not None and v.speed is not None
            shortened = v.movement - replayed[v.name]
            assert -1e-12 <= shortened <= mapping.duration_resolution(v.speed) + 1e-9
            early.append(shortened)
    assert 2.2e-3 < max(early) < 2.3e-3

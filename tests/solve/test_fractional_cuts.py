"""Fractional collision cuts (docs/model.md FC1-FC3): a cut keeps apart only the parts of two
phases in which the robots touched.

The tiny cell: robots R and S, one movement each (a and b, 4 s fixed), safety gap 0.1 s,
anchored cycles (both cycles start at 0).  Hand derivation of the time optimum:

* no cut: both move at once, omega = 4 s;
* whole-phase cut a:M x b:M: one moves after the other, with the gap on both sides of
  the cycle: omega = 4 + 4 + 2*0.1 = 8.2 s;
* fractional cut a:M[0.5-1] x b:M[0-0.5]: a's second half [s_a + 2, s_a + 4] and b's first
  half [s_b, s_b + 2] apart by 0.1 s.  Order "b's half first": s_b + 2 + 0.1 <= s_a + 2,
  i.e. s_a >= s_b + 0.1, and cyclically s_a + 4 + 0.1 <= s_b + omega; with s_b = 0 the
  least is s_a = 0.1, omega = max(s_a + 4, s_a + 4.1) = 4.2 s.  The other order (a's half
  first, s_a + 4.1 <= s_b) needs omega >= s_b + 4 >= 8.1 s.  So omega = 4.2 s.

Tolerance 1e-6 s: the solvers' feasibility tolerance on a cycle of about 10 s.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from robocell_cli.cell.graph import WHOLE_PHASE, CellGraph, Resolution
from robocell_cli.cell.model import Cell
from robocell_cli.physics.motion import simulate_motion
from robocell_cli.physics.robots import preset
from robocell_cli.schedule import Schedule
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.cuts import CONTACT_MARGIN, MAX_CUTS_PER_PAIR, contact_window, learn_cut
from robocell_cli.solve.loop import run_loop
from robocell_cli.solve.optimise import optimise_energy, optimise_time
from robocell_cli.solve.simulator import Collision, SimulationResult
from tests.milp.helpers import cell, graph, vertex

TOL = 1e-6


def _tiny() -> Cell:
    return cell({"R": [vertex("a", 4)], "S": [vertex("b", 4)]}, safety_gap=0.1)


def _cut(g: CellGraph, a_window: tuple[float, float], b_window: tuple[float, float]) -> Resolution:
    res = g.resolution("a", "M", "b", "M")
    return replace(res, first_window=a_window, second_window=b_window)


def test_whole_phase_cut_is_unchanged_and_fractions_default_to_it() -> None:
    g = graph({"R": [vertex("a", 4)], "S": [vertex("b", 4)]})
    res = g.resolution("a", "M", "b", "M")
    assert res.first_window == res.second_window == WHOLE_PHASE and res.whole
    assert g.describe(res) == "a:M x b:M"
    part = _cut(g, (0.5, 1.0), (0.0, 0.5))
    assert not part.whole and part.pair() == res
    assert g.describe(part) == "a:M[0.5-1] x b:M[0-0.5]"
    # normalising swaps the windows with their sides
    swapped = Resolution(part.second, "M", part.first, "M", (), (), (0.0, 0.5), (0.5, 1.0))
    assert swapped.normalised() == part
    with pytest.raises(ValueError, match="phase window"):
        replace(res, first_window=(0.6, 0.5))


def test_time_optimum_whole_against_fractional_cut(solver: str) -> None:
    """Hand derivation in the module docstring: 4, 8.2 and 4.2 s."""
    g = graph({"R": [vertex("a", 4)], "S": [vertex("b", 4)]}, safety_gap=0.1)
    assert optimise_time(g, (), solver=solver).cycle_time == pytest.approx(4.0, abs=TOL)
    whole = optimise_time(g, [g.resolution("a", "M", "b", "M")], solver=solver)
    assert whole.cycle_time == pytest.approx(8.2, abs=TOL)
    part = _cut(g, (0.5, 1.0), (0.0, 0.5))
    found = optimise_time(g, [part], solver=solver)
    assert found.cycle_time == pytest.approx(4.2, abs=TOL)
    assert found.check is not None and found.check.ok, found.check.violations
    schedule = found.schedule
    assert schedule is not None
    start_a = schedule.vertex("a").start
    start_b = schedule.vertex("b").start
    # b's first half ends 0.1 s before a's second half starts
    assert (start_a + 2.0) - (start_b + 2.0) == pytest.approx(0.1, abs=TOL)
    # the schedule lists the cut with its windows, and the checker reads them back
    assert schedule.resolution_objects(g) == [part]


def test_energy_at_a_cycle_only_the_fractional_cut_allows(solver: str) -> None:
    """omega = 6 s: the whole-phase cut needs 8.2 s (infeasible); the fractional cut needs
    4.2 s.  Energy (hand): each movement E(4) = 1000/4 + 50 + 100*4 = 700 J (the profile
    {-1: 1000, 0: 50, 1: 100}), each robot waits 6 - 4 = 2 s at 500 W (its post-wait and
    its cycle-start wait, both at the end pose's P_W): 2*(700 + 1000) = 3400 J."""
    g = graph({"R": [vertex("a", 4)], "S": [vertex("b", 4)]}, safety_gap=0.1)
    whole = optimise_energy(g, 6.0, [g.resolution("a", "M", "b", "M")], solver=solver)
    assert whole.schedule is None and whole.status.value == "infeasible"
    part = optimise_energy(g, 6.0, [_cut(g, (0.5, 1.0), (0.0, 0.5))], solver=solver)
    assert part.schedule is not None and part.check is not None and part.check.ok
    assert part.energy.milp == pytest.approx(3400.0, rel=1e-6)
    assert part.check.energy == pytest.approx(3400.0, rel=1e-6)


def _schedule(g: CellGraph, start_a: float, start_b: float, omega: float) -> Schedule:
    """a and b (4 s) at the given starts, the rest of each cycle waiting."""
    from robocell_cli.schedule.model import RobotSchedule, ScheduledVertex

    def robot(name: str, v: str, start: float) -> RobotSchedule:
        sv = ScheduledVertex(v, start, 0.0, 4.0, omega - 4.0 - start, 0.0)
        return RobotSchedule(name, "robot", 0.0, start, (sv,))

    return Schedule("tiny", omega, (robot("R", "a", start_a), robot("S", "b", start_b)))


def test_checker_verifies_the_windows_from_the_schedule() -> None:
    """omega 4.2 s: s_a = 0.1, s_b = 0 respects a:M[0.5-1] x b:M[0-0.5] (a's half [2.1,
    4.1], b's [0, 2]: 0.1 s apart); s_a = s_b = 0 does not (they touch at 2 s); the
    whole-phase cut is violated by both."""
    tiny = _tiny()
    g = graph({"R": [vertex("a", 4)], "S": [vertex("b", 4)]}, safety_gap=0.1)
    part = _cut(g, (0.5, 1.0), (0.0, 0.5))
    whole = part.pair()
    good = _schedule(g, 0.1, 0.0, 4.2)
    assert check_schedule(tiny, good, [part]).ok
    assert not check_schedule(tiny, good, [whole]).ok
    bad = _schedule(g, 0.0, 0.0, 4.2)
    report = check_schedule(tiny, bad, [part])
    assert [v.rule for v in report.violations] == ["collision"]
    assert report.violations[0].where == "a:M[0.5-1] x b:M[0-0.5]"
    # 0.05 s short of the gap: rejected as well (a's half [2.05, 4.05], b's [0, 2])
    assert not check_schedule(tiny, _schedule(g, 0.05, 0.0, 4.2), [part]).ok


def test_fractional_resolutions_round_trip_through_json() -> None:
    g = graph({"R": [vertex("a", 4)], "S": [vertex("b", 4)]}, safety_gap=0.1)
    part = _cut(g, (0.4567, 0.9), (0.0, 0.1234))
    found = optimise_time(g, [part])
    assert found.schedule is not None
    text = found.schedule.to_json()
    entry = json.loads(text)["resolutions"][0]
    assert entry == ["a", "M", "b", "M", "", "", "0.4567..0.9", "0.0..0.1234"]
    back = Schedule.from_dict(json.loads(text))
    assert back.resolution_objects(g) == [part]
    # an old schedule (four names) reads as the whole-phase cut
    old = json.loads(text)
    old["resolutions"] = [["a", "M", "b", "M"]]
    assert Schedule.from_dict(old).resolution_objects(g) == [part.pair()]
    old["resolutions"] = [["a", "M", "b", "M", "", "", "0.5", "0..1"]]
    with pytest.raises(ValueError, match=r"LO\.\.HI"):
        Schedule.from_dict(old)


def test_contact_window_fractions() -> None:
    """A 4 s movement from 1 s touching on [2, 3] s: fractions [0.25, 0.5], widened by the
    margin; contact times given one cycle later map to the same window; a contact just
    before the start clamps to 0."""
    m = CONTACT_MARGIN
    assert contact_window(1.0, 4.0, (2.0, 3.0), 10.0) == pytest.approx((0.25 - m, 0.5 + m))
    assert contact_window(1.0, 4.0, (12.0, 13.0), 10.0) == pytest.approx((0.25 - m, 0.5 + m))
    assert contact_window(9.0, 4.0, (0.0, 1.0), 10.0) == pytest.approx((0.25 - m, 0.5 + m))
    assert contact_window(1.0, 4.0, (0.99, 1.5), 10.0) == pytest.approx((0.0, 0.125 + m))
    assert contact_window(1.0, 0.0, (1.0, 1.0), 10.0) == WHOLE_PHASE


def test_learn_cut_adds_merges_and_falls_back() -> None:
    g = graph({"R": [vertex("a", 4)], "S": [vertex("b", 4)]})
    first = _cut(g, (0.2, 0.4), (0.5, 0.7))
    assert learn_cut(first, []) == [(first, set())]
    # windows meeting on both sides: one cut over the hull
    wider = _cut(g, (0.3, 0.5), (0.6, 0.8))
    assert learn_cut(wider, [first]) == [(_cut(g, (0.2, 0.5), (0.5, 0.8)), {first})]
    # apart on one side: another cut of the same pair
    other = _cut(g, (0.8, 0.9), (0.5, 0.7))
    assert learn_cut(other, [first]) == [(other, set())]
    # inside a known cut (touching where it keeps the robots apart): the whole phases
    inside = _cut(g, (0.25, 0.3), (0.55, 0.6))
    assert learn_cut(inside, [first]) == [(first.pair(), {first})]
    # ... unless the cut was learned from the same simulation: then it covers the contact
    assert learn_cut(inside, [first], fresh={first}) == []
    # the whole-phase cut known: nothing new
    assert learn_cut(other, [first.pair()]) == []
    # too many cuts of one pair: the whole phases
    many = [_cut(g, (0.1 * k, 0.1 * k + 0.05), (0.0, 0.1)) for k in range(MAX_CUTS_PER_PAIR)]
    assert learn_cut(other, many) == [(first.pair(), set(many))]


class _ContactSimulator(ReplaySimulator):
    """Replay, plus a contact rule: a and b touch while a is within one of its parts of its
    movement and b within the matching part of its own (boxes of fractions), sampled
    every 1 ms; each stretch of contact is one collision."""

    name = "contact"
    BOXES: tuple[tuple[tuple[float, float], tuple[float, float]], ...] = (((0.5, 0.8), (0.6, 0.9)),)

    def run(self, c: Cell, schedule: Schedule) -> SimulationResult:
        outcome = super().run(c, schedule)
        omega = schedule.cycle_time
        times = np.arange(0.0, omega, 1e-3)

        def inside(name: str, part: tuple[float, float]) -> np.ndarray:
            sv = schedule.vertex(name)
            share = np.mod(times - sv.start, omega) / sv.movement
            return (share >= part[0]) & (share <= part[1])

        collisions = []
        for a_part, b_part in self.BOXES:
            touching = inside("a", a_part) & inside("b", b_part)
            edges = np.flatnonzero(np.diff(np.concatenate(([0], touching.astype(int), [0]))))
            for first, after in zip(edges[::2], edges[1::2], strict=True):
                t0, t1 = float(times[first]), float(times[after - 1])
                collisions.append(Collision("a", "M", "b", "M", t0, t1))
        return replace(outcome, collisions=tuple(collisions))


def test_loop_learns_a_fractional_cut_and_ends_below_the_whole_phase_cycle(
    solver: str,
) -> None:
    """The first time optimum (no cut) moves a and b together: they touch on [2.4, 3.2] s
    (a at 0.6-0.8, b at 0.6-0.8 of their movements).  The cut then keeps a's and b's parts
    [0.6 - m, 0.8 + m] apart by the 0.1 s gap: |s_a - s_b| >= 4*(0.2 + 2m) + 0.1, so
    omega = 4 + 0.96 + 0.1 = 5.06 s (m = 0.02), below the whole-phase cut's 8.2 s, and the
    schedule is free of contact (a's [2, 3.2] against b's [3.46, 4.66])."""
    looped = run_loop(_tiny(), _ContactSimulator(), objective="time", solver=solver)
    assert looped.stop_reason == "collision-free"
    expected = 4.0 + 4.0 * (0.2 + 2 * CONTACT_MARGIN) + 0.1
    assert looped.cycle_time == pytest.approx(expected, abs=TOL)
    (cut,) = looped.resolutions
    assert cut.first_window == pytest.approx((0.6 - CONTACT_MARGIN, 0.8 + CONTACT_MARGIN))
    assert cut.second_window == pytest.approx((0.6 - CONTACT_MARGIN, 0.8 + CONTACT_MARGIN))
    assert looped.schedule is not None
    assert check_schedule(_tiny(), looped.schedule).ok


def test_physics_path_position_is_a_function_of_the_fraction() -> None:
    """The physics simulator's override is a time scaling of one path, so at equal
    fractions of the movement the poses agree at any two speed limits (1e-9 rad: rounding);
    that is what lets a cut name a part of a movement by fractions."""
    robot = preset("kr240-r2900")
    start = (0.0, -90.0, 90.0, 0.0, 45.0, 0.0)
    points = [(30.0, -80.0, 100.0, 10.0, 30.0, 20.0), (60.0, -60.0, 80.0, 0.0, 50.0, 0.0)]
    slow = simulate_motion(robot, start, points, 23.0, measures_energy=False).trajectory
    fast = simulate_motion(robot, start, points, 100.0, measures_energy=False).trajectory
    shares = np.linspace(0.0, 1.0, 101)
    np.testing.assert_allclose(
        slow.sample(shares * slow.duration_s).q, fast.sample(shares * fast.duration_s).q, atol=1e-9
    )
    assert slow.duration_s == pytest.approx(fast.duration_s * 100.0 / 23.0, rel=1e-12)


class _TwoBoxes(_ContactSimulator):
    BOXES = (((0.5, 0.6), (0.5, 0.6)), ((0.2, 0.35), (0.3, 0.5)))


def test_loop_cuts_one_pair_several_times(solver: str) -> None:
    """Two contact boxes of the same pair.  The first time optimum (a and b together,
    fa = fb) touches in both: fa = fb in [0.5, 0.6] and in [0.3, 0.35], so the loop cuts the
    pair twice, windows [0.48, 0.62] and [0.28, 0.37] on both sides (m = 0.02).  The first
    needs |s_b - s_a| >= 4*0.14 + 0.1 = 0.66 s, the second 4*0.09 + 0.1 = 0.46 s, so
    omega >= 4.66 s.  At s_b = s_a + 0.66 neither box touches (fb = fa - 0.165); at
    s_b = s_a - 0.66 the second box does (fa in [0.2, 0.335], fb = fa + 0.165), and that
    contact's windows meet the second cut's on both sides: it widens into a:M[0.18-0.37] x
    b:M[0.28-0.52], which needs s_b - s_a >= 0.46 or <= -1.46 s, so again 4.66 s.  Either
    way the loop ends collision-free at 4.66 s with two cuts of the pair (hand derivation;
    which order the solver picks first decides only whether a cut is widened)."""
    # the stub samples contact every 1 ms (2.5e-4 of a movement) and windows are rounded
    # outwards to 1e-4: fractions within 1e-3, the cycle within 4 s * 2e-3
    frac, secs = 1e-3, 8e-3
    looped = run_loop(_tiny(), _TwoBoxes(), objective="time", solver=solver)
    assert looped.stop_reason == "collision-free"
    assert looped.cycle_time == pytest.approx(4.66, abs=secs)
    assert looped.iterations[0].collisions_found == 2 and looped.iterations[0].cuts_added == 2
    assert len(looped.resolutions) == 2
    assert {r.pair() for r in looped.resolutions} == {looped.resolutions[0].pair()}
    windows = sorted(r.first_window for r in looped.resolutions)
    assert windows[1] == pytest.approx((0.48, 0.62), abs=frac)
    assert windows[0] in (
        pytest.approx((0.28, 0.37), abs=frac),
        pytest.approx((0.18, 0.37), abs=frac),
    )
    added = sum(it.cuts_added for it in looped.iterations)
    replaced = sum(it.cuts_replaced for it in looped.iterations)
    assert len(looped.resolutions) == added - replaced
    assert looped.schedule is not None
    assert check_schedule(_tiny(), looped.schedule).ok

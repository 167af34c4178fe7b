"""The simulate-optimise-resolve loop with the replay simulator."""

from __future__ import annotations

from pathlib import Path

import pytest

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.energy.sources import speed_map
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.loop import initial_speeds, run_loop
from tests.conftest import EXAMPLE_CELLS, FIXTURES, example


@pytest.mark.parametrize("path", EXAMPLE_CELLS, ids=lambda p: p.stem)
def test_every_example_ends_collision_free(path: Path, solver: str) -> None:
    cell = load_cell(path)
    looped = run_loop(cell, ReplaySimulator(), solver=solver)
    assert looped.stop_reason == "collision-free" and not looped.collisions
    schedule = looped.schedule
    assert schedule is not None
    # the checker, given every declared zone, accepts the final schedule
    report = check_schedule(cell, schedule, build_graph(cell).collision_zones)
    assert report.ok, report.violations


def test_first_solution_collides_then_resolved(solver: str) -> None:
    """Figure 2.1: the first time MILP (no cuts) gives omega = 10 s with B2 and C2 moving
    together on [7, 9] s; one cut later omega = 12 s (hand derivation in test_time.py)."""
    looped = run_loop(
        load_cell(example("figure-2-1")), ReplaySimulator(), objective="time", solver=solver
    )
    first, second = looped.iterations[:2]
    assert first.cycle_time == pytest.approx(10.0, abs=1e-6)
    assert (first.collisions_found, first.cuts_added) == (1, 1)
    assert second.cycle_time == pytest.approx(12.0, abs=1e-6)
    assert second.collisions_found == 0
    assert len(looped.iterations) >= 2


@pytest.mark.parametrize("name", ["figure-2-1", "body-welding", "turntable-handover"])
def test_lazy_and_all_cuts_reach_the_same_energy(name: str, solver: str) -> None:
    cell = load_cell(example(name))
    lazy = run_loop(cell, ReplaySimulator(), relax=5.0, solver=solver)
    every = run_loop(cell, ReplaySimulator(), relax=5.0, cuts="all", solver=solver)
    assert lazy.energy.milp == pytest.approx(every.energy.milp, rel=1e-5)
    assert len(every.iterations) <= len(lazy.iterations)


def test_iteration_limit_is_reported(solver: str) -> None:
    looped = run_loop(
        load_cell(example("body-welding")), ReplaySimulator(), max_iterations=1, solver=solver
    )
    assert looped.stop_reason == "iteration limit" and looped.collisions


def test_interpolation_never_exceeds_scheduled_duration(solver: str) -> None:
    cell = load_cell(example("turntable-handover"))
    looped = run_loop(cell, ReplaySimulator(), relax=10.0, solver=solver)
    sim = {v.name: v.duration for v in looped.simulation.vertices}  # type: ignore[union-attr]
    for robot in looped.schedule.robots:  # type: ignore[union-attr]
        for v in robot.vertices:
            assert sim[v.name] <= v.movement + 1e-9
            # 0.01 % steps: short of the scheduled value by no more than the duration one
            # step slower takes longer (SpeedDurationMap.duration_resolution), plus 1e-9 s
            mapping = speed_map(cell, cell.find_vertex(v.name).movement_data(v.path))
            bound = 0.0 if mapping is None else mapping.duration_resolution(v.speed or 100.0)
            assert v.movement - sim[v.name] <= bound + 1e-9
            assert bound < 1e-3 * v.movement


def test_initial_speeds_are_the_thesis_five() -> None:
    assert initial_speeds(load_cell(example("body-welding"))) == [10, 32.5, 55, 77.5, 100]


def test_a_zone_the_milp_makes_touch_survives_the_speed_rounding(solver: str) -> None:
    """rounding-touch: at 2.1 s (the time optimum 2.0 s relaxed by 5 %) the energy MILP
    gives r1v0 the whole window [1.5, 2.1] s (E = 200/d + 50 d falls on [0.5, 0.75] s), so
    r1v0's W phase is the instant 2.1 s, touching the end of r0v2's W phase [1.5, 2.1] s
    once the cut is known.  Hand derivation of the energy: R0 3 x E(0.5 s) = 1275 J and
    0.6 s of waiting at 100 W = 60 J; R1 E(0.6 s) = 363.33 J and 1.5 s at 100 W = 150 J;
    1848.33 J in all.  The speed limit of 0.6 s is 21.739 % (d = 0.4722 + 2.7778 s%/v from
    the bounds at 100 % and 10 %), rounded up to 21.74 %: the replayed movement ends
    5.1 us early, which is the rounding's, not a collision."""
    cell = load_cell(FIXTURES / "valid" / "rounding-touch.yaml")
    looped = run_loop(cell, ReplaySimulator(), relax=5.0, solver=solver)
    assert looped.stop_reason == "collision-free" and not looped.collisions
    assert looped.cycle_time == pytest.approx(2.1, abs=1e-6)
    assert looped.energy.milp == pytest.approx(1275.0 + 60.0 + 200.0 / 0.6 + 30.0 + 150.0, rel=1e-6)
    schedule = looped.schedule
    assert schedule is not None and looped.simulation is not None
    r0v2, r1v0 = schedule.vertex("r0v2"), schedule.vertex("r1v0")
    # the situation of the bug: the two W phases touch, and the rounding is there
    assert r0v2.end == pytest.approx(r1v0.start + r1v0.movement, abs=1e-6)
    assert r1v0.movement == pytest.approx(0.6, abs=1e-6) and r1v0.speed == 21.74
    slope = 0.25 / (1 / 10 - 1 / 100)  # s %, d = 0.5 - slope/100 + slope/v
    replayed = {v.name: v.duration for v in looped.simulation.vertices}["r1v0"]
    assert replayed == pytest.approx(0.5 - slope / 100 + slope / 21.74, abs=1e-12)
    assert 5.0e-6 < r1v0.movement - replayed < 5.2e-6
    report = check_schedule(cell, schedule, build_graph(cell).collision_zones)
    assert report.ok, report.violations


@pytest.mark.parametrize("rounds", [0, -3])
def test_fewer_than_one_round_is_an_options_error(rounds: int) -> None:
    """Issue 23, item 5: ``run_loop(max_iterations=0)`` raised UnboundLocalError."""
    from robocell_cli.errors import OptionsError

    cell = load_cell(example("figure-2-1"))
    with pytest.raises(OptionsError, match="max_iterations must be at least 1"):
        run_loop(cell, ReplaySimulator(), max_iterations=rounds)


def test_the_time_limit_is_the_whole_run_s() -> None:
    """Issue 23, item 2: ``time_limit`` bounds the whole loop, not each MILP.  body-welding
    needs a second time round (its first schedule has 6 collisions); with a simulator that
    takes 0.6 s a run and a 0.5-s limit, the loop stops after the first round with
    ``time limit`` and the collisions it found; with 60 s it ends collision-free."""
    import time

    import robocell_cli as rc
    from robocell_cli.solve.result import StopReason

    class SlowReplay(ReplaySimulator):
        def run(self, cell, schedule):  # type: ignore[no-untyped-def]
            time.sleep(0.6)
            return super().run(cell, schedule)

    cell = load_cell(example("body-welding"))
    stopped = rc.optimise(cell, rc.OptimiseOptions(time_limit=0.5), simulator=SlowReplay())
    assert stopped.stop_reason == StopReason.TIME_LIMIT == "time limit"
    assert len(stopped.iterations) == 1 and len(stopped.collisions) == 6
    assert stopped.failure_reasons() == ["time limit: 6 collision(s) remain after 1 iteration(s)"]
    done = rc.optimise(cell, rc.OptimiseOptions(time_limit=60.0), simulator=SlowReplay())
    assert done.stop_reason == StopReason.COLLISION_FREE and len(done.iterations) == 3


def test_a_solve_gets_the_time_left_of_the_run() -> None:
    import time

    from robocell_cli.milp.backends import LEAST_SOLVE_SECONDS, SolveOptions

    assert SolveOptions(time_limit=60.0).seconds_for_a_solve() == 60.0
    soon = SolveOptions(time_limit=60.0, deadline=time.perf_counter() + 5.0)
    left = soon.seconds_for_a_solve()
    assert left is not None and 4.0 < left <= 5.0 and not soon.out_of_time()
    past = SolveOptions(time_limit=60.0, deadline=time.perf_counter() - 1.0)
    assert past.seconds_for_a_solve() == LEAST_SOLVE_SECONDS and past.out_of_time()
    assert SolveOptions(time_limit=None, deadline=time.perf_counter() + 5.0).seconds_for_a_solve()

"""The physics example cells (``cells/physics-*.yaml``): real geometric conflicts that the
simulate-optimise-resolve loop resolves with the built-in ``physics`` simulator.

The cells carry robot models, base poses and joint targets only; the initial simulations
measure every robot vertex, and the simulator finds the contacts itself (no declared
collision zones).  Each cell's loop runs once per module (about 2-10 s a cell).

Tolerances: 1e-9 (m, s) is floating-point rounding; everything else is exact.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from robocell_cli import simulators
from robocell_cli.cell.graph import DUMMY_SUFFIX, build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import speed_map
from robocell_cli.physics.kinematics import BasePose, tcp_positions
from robocell_cli.simulators.physics import PhysicsSimulator
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.loop import complete_measurements, run_loop
from robocell_cli.solve.optimise import at_uniform_speed, optimise_time
from robocell_cli.solve.result import Result
from tests.conftest import example

PHYSICS_CELLS = ("physics-two-robots", "physics-three-robots", "physics-turntable")

#: Robots with a physics model in each cell, and the vertex-count range the cell is made for.
SHAPE = {
    "physics-two-robots": (("left", "right"), (20, 20)),
    "physics-three-robots": (("rear", "front", "right"), (20, 60)),
    "physics-turntable": (("loader", "welder"), (12, 12)),
}

MIN_TCP_HEIGHT_M = 0.3
"""Every joint target keeps the tool centre point at least this high above the floor, m."""


@dataclass
class Solved:
    """A cell, its measured version, the simulator that measured it and the loop's outcome."""

    cell: Cell
    measured: Cell
    sim: PhysicsSimulator
    looped: Result


@pytest.fixture(scope="module", params=PHYSICS_CELLS)
def solved(request: pytest.FixtureRequest) -> Solved:
    path: Path = example(request.param)
    cell = load_cell(path)
    sim = simulators.create("physics")
    assert isinstance(sim, PhysicsSimulator)
    looped = run_loop(cell, sim)  # energy objective at the collision-free time optimum
    return Solved(cell, complete_measurements(cell, sim), sim, looped)


@pytest.mark.parametrize("name", PHYSICS_CELLS)
def test_cell_is_valid_and_left_to_the_simulator(name: str) -> None:
    cell = load_cell(example(name))  # validates (InputError otherwise)
    physical, (lo, hi) = SHAPE[name]
    sim = PhysicsSimulator()
    assert tuple(r.name for r in cell.robots if sim.has_model(r)) == physical
    assert not cell.collision_zones  # the simulator finds the contacts itself
    robot_vertices = [v.name for r in cell.robots if sim.has_model(r) for v in r.vertices]
    assert lo <= len(robot_vertices) <= hi
    # every robot vertex is left to the initial simulations (no movement, no samples)
    assert sorted(cell.unmeasured_vertices()) == sorted(robot_vertices)


@pytest.mark.parametrize("name", PHYSICS_CELLS)
def test_joint_targets_are_reachable_and_above_the_floor(name: str) -> None:
    cell = load_cell(example(name))
    sim = PhysicsSimulator()
    for robot in cell.robots:
        if not sim.has_model(robot):
            continue
        model = sim.robot_model(robot)
        limits = np.array([j.position_limits_deg for j in model.joints])
        assert robot.base is not None and robot.home is not None
        poses = [robot.home] + [op.joints for v in robot.vertices for op in v.operations]
        q = np.array(poses, dtype=float)
        assert q.shape[1] == 6
        assert np.all(q >= limits[:, 0]) and np.all(q <= limits[:, 1]), robot.name
        base = BasePose(robot.base.x, robot.base.y, robot.base.z, robot.base.yaw)
        tcp = base.to_cell(tcp_positions(model, np.radians(q)))
        assert tcp[:, 2].min() >= MIN_TCP_HEIGHT_M - 1e-9, robot.name


@pytest.mark.slow
def test_full_speed_collides(solved: Solved) -> None:
    """``robocell simulate CELL``: every movement at 100 %, collisions ignored."""
    graph = at_uniform_speed(build_graph(solved.measured), 100.0)
    plan = optimise_time(graph).schedule
    assert plan is not None
    plan = plan.with_speeds({v.name: 100.0 for robot in plan.robots for v in robot.vertices})
    outcome = solved.sim.run(solved.measured, plan)
    assert outcome.collisions
    # only robots with models take part in the collision check
    physical = {v.name for r in solved.cell.robots if solved.sim.has_model(r) for v in r.vertices}
    for c in outcome.collisions:
        assert {c.first, c.second} <= physical | {r.name + DUMMY_SUFFIX for r in solved.cell.robots}


@pytest.mark.slow
def test_loop_resolves_the_conflicts(solved: Solved) -> None:
    looped = solved.looped
    assert looped.stop_reason == "collision-free" and not looped.collisions
    assert len(looped.iterations) >= 2
    first = looped.iterations[0]
    assert first.objective == "time" and first.collisions_found > 0 and first.cuts_added > 0
    # the cuts came from the simulator: one resolution per cut added, less those a wider
    # cut replaced (fractional cuts merged, docs/model.md)
    added = sum(it.cuts_added for it in looped.iterations)
    assert len(looped.resolutions) == added - sum(it.cuts_replaced for it in looped.iterations)
    # the final optimisation is the energy one at the collision-free time optimum
    assert looped.objective == "energy"
    last_time = [it for it in looped.iterations if it.objective == "time"][-1]
    assert last_time.collisions_found == 0
    # (lengthened by at most 1e-3 relative where the time optimum is infeasible for the
    # energy MILP by the solvers' tolerance, loop._tolerance_margin)
    assert last_time.cycle_time is not None and looped.cycle_time is not None
    assert last_time.cycle_time <= looped.cycle_time <= last_time.cycle_time * (1 + 1e-3)
    # cuts only constrain: the resolved cycle is no shorter than the first (unresolved) one
    assert first.cycle_time is not None and looped.cycle_time is not None
    assert looped.cycle_time >= first.cycle_time - 1e-9


@pytest.mark.slow
def test_final_schedule_passes_the_checker(solved: Solved) -> None:
    schedule = solved.looped.schedule
    assert schedule is not None
    report = check_schedule(solved.measured, schedule, solved.looped.resolutions)
    assert report.ok, report.violations


@pytest.mark.slow
def test_final_schedule_has_no_contacts_in_a_fresh_simulation(solved: Solved) -> None:
    """Independently of the loop: a new simulator runs the final schedule without contacts."""
    schedule = solved.looped.schedule
    assert schedule is not None
    fresh = PhysicsSimulator()
    outcome = fresh.run(solved.measured, schedule)
    assert outcome.collisions == ()
    assert outcome.energy is not None and outcome.energy > 0.0
    # nothing runs over: the simulated cycle is the scheduled one
    assert outcome.cycle_time == pytest.approx(schedule.cycle_time, abs=1e-9)


@pytest.mark.slow
def test_loop_schedule_runs_within_the_speed_rounding(solved: Solved) -> None:
    """The physics run of the final schedule ends each movement early by no more than the
    0.01 % speed rounding can (SpeedDurationMap.duration_resolution of the profiles the
    MILP planned with), and never late by more than 1e-9 s: the physics simulator sees the
    replay's rounding situation (docs/physics.md, "Collisions and speed rounding")."""
    schedule, graph = solved.looped.schedule, solved.looped.graph
    assert schedule is not None and graph is not None
    planned = graph.cell  # the cell the final MILP planned with (refined samples included)
    outcome = PhysicsSimulator().run(planned, schedule)
    ran = {v.name: v.duration for v in outcome.vertices}
    for robot in schedule.robots:
        for v in robot.vertices:
            vertex = planned.find_vertex(v.name)
            if not vertex.samples and not vertex.paths:
                continue  # a replayed entity
            mapping = speed_map(planned, vertex.movement_data(v.path))
            assert mapping is not None and v.speed is not None
            early = v.movement - ran[v.name]
            assert -1e-9 <= early <= mapping.duration_resolution(v.speed) + 1e-9, v.name


# -- done when (issue 15): no other way beats optimise's answer in simulation -------------

BEAT_TOLERANCE = 0.005
"""An alternative may simulate at most this share below optimise's answer (0.5 %)."""

UNIFORM_SPEEDS_PCT = tuple(float(v) for v in range(10, 101, 5))


def _simulated(cell: Cell, sim: PhysicsSimulator, schedule: object) -> float | None:
    """Simulated energy of a schedule, ``None`` if it collides (not a valid alternative)."""
    from robocell_cli.schedule import Schedule
    from robocell_cli.solve.loop import interpolate_speeds

    assert isinstance(schedule, Schedule)
    outcome = sim.run(cell, interpolate_speeds(cell, schedule))
    return None if outcome.collisions else outcome.energy


@pytest.mark.slow
@pytest.mark.parametrize("name", PHYSICS_CELLS)
def test_no_other_schedule_simulates_lower_than_optimise(name: str) -> None:
    """At the protocol's cycle times (the collision-free time optimum and 15 % above it), the
    estimator pipeline, every uniform speed limit (10-100 % in 5 % steps) and the fastest
    schedule simulate no lower than optimise's answer less 0.5 % (collision-free ones;
    a colliding alternative is not a schedule the cell could run).

    With whole-phase collision cuts this failed on physics-two-robots and physics-turntable
    at the time optimum (each pipeline learned cuts from the colliding schedules it met,
    and optimise's excluded the estimator's collision-free, cheaper schedule); fractional
    cuts (docs/model.md FC1-FC3) keep apart only the parts in which the robots touched."""
    from robocell_cli.estimator import estimated_energy_source
    from robocell_cli.solve.optimise import fastest_at_cycle, relaxed

    sim = PhysicsSimulator()
    cell = complete_measurements(load_cell(example(name)), sim)
    timed = run_loop(cell, sim, "time")
    assert timed.stop_reason == "collision-free" and timed.cycle_time is not None
    omega = timed.cycle_time
    estimated = estimated_energy_source(sim)(cell)
    # at the time optimum: optimise's default (the cycle derived again where the energy
    # schedules reveal collisions that make it infeasible, as on physics-three-robots)
    at_optimum = run_loop(cell, sim, "energy")
    failures: list[tuple[float, float, dict[str, float]]] = []
    for answer in (
        at_optimum,
        run_loop(
            cell, sim, "energy", cycle=relaxed(omega, 15.0), initial_resolutions=timed.resolutions
        ),
    ):
        assert answer.stop_reason == "collision-free"
        assert answer.simulation is not None and answer.simulation.energy is not None
        best = answer.simulation.energy
        # the alternatives run at the cycle the answer ran (a time optimum may have been
        # lengthened by the solvers' tolerance) and respect every collision it knows
        assert answer.cycle_time is not None
        cycle = answer.cycle_time
        resolutions = answer.resolutions
        graph = build_graph(cell)
        alternatives: dict[str, float | None] = {}
        # the estimator pipeline as `robocell experiment` runs it: from the time loop's cuts
        other = run_loop(
            cell,
            sim,
            "energy",
            cycle=cycle,
            initial_resolutions=timed.resolutions,
            energy=estimated,
        )
        if other.stop_reason == "collision-free" and other.simulation is not None:
            alternatives["estimator"] = other.simulation.energy
        fastest = fastest_at_cycle(graph, cycle, resolutions)
        if fastest.schedule is not None:
            alternatives["fastest"] = _simulated(cell, sim, fastest.schedule)
        for speed in UNIFORM_SPEEDS_PCT:
            uniform = fastest_at_cycle(at_uniform_speed(graph, speed), cycle, resolutions)
            if uniform.schedule is not None:
                alternatives[f"uniform {speed:g} %"] = _simulated(cell, sim, uniform.schedule)
        found = {k: v for k, v in alternatives.items() if v is not None}
        assert found, "no alternative schedule to compare with"
        beaten = {k: v for k, v in found.items() if v < best * (1 - BEAT_TOLERANCE)}
        if beaten:
            failures.append((cycle, best, beaten))
    assert not failures, (name, failures)


@pytest.mark.slow
def test_simulated_energy_of_the_answer_is_the_milps_within_half_a_percent(
    solved: Solved,
) -> None:
    """The loop measured where the optimum is: a fresh simulation of the final schedule
    is within 0.5 % of the MILP's energy, or the loop says why not (iteration limit)."""
    looped = solved.looped
    schedule = looped.schedule
    assert schedule is not None and looped.graph is not None
    milp = looped.solve.objective
    fresh = PhysicsSimulator().run(looped.graph.cell, schedule)
    assert fresh.energy is not None and milp is not None
    gap = (fresh.energy - milp) / milp
    last = looped.iterations[-1]
    assert last.prediction_gap == pytest.approx(gap, abs=1e-9)
    checks = [n for n in looped.notes if n.startswith("energy check: ")]
    assert len(checks) == 1
    if checks[0].startswith("energy check: simulated within"):
        assert abs(gap) <= 0.005
    else:
        assert checks[0].startswith("energy check: iteration limit")
    # every refinement round added samples, recorded on the iteration that prompted it
    refined = [it for it in looped.iterations if it.samples_added]
    assert all(it.objective == "energy" for it in refined)

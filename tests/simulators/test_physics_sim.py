"""The ``physics`` simulator on small cells with robot models.

Tolerances: 1e-12 (absolute or relative) is floating-point rounding of an exact
expression; any other tolerance is explained next to its assertion.
"""

from __future__ import annotations

import copy
from typing import Any

import pytest
from pydantic import ValidationError

from robocell_cli.cell.model import Cell
from robocell_cli.physics.energy import holding_power_w
from robocell_cli.physics.motion import simulate_motion
from robocell_cli.physics.robots import preset
from robocell_cli.physics.trajectory import ViaPoint
from robocell_cli.schedule import RobotSchedule, Schedule, ScheduledVertex
from robocell_cli.simulators.base import Simulator, SimulatorError
from robocell_cli.simulators.physics import PhysicsSimulator, factory
from robocell_cli.simulators.replay import ReplaySimulator

HOME = [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]
# forearm horizontal, upper arm 30 deg above horizontal: the tool tip is ~3.0 m ahead of
# the base at 1.2 m height; at HOME it is ~2.0 m ahead at 1.8 m
REACH = [0.0, -30.0, 30.0, 0.0, 0.0, 0.0]
PAYLOAD = 50.0
BOUNDS = {"min": 1.0, "max": 30.0}  # the cell format needs bounds; physics measures its own


def robot(name: str, x: float, yaw: float) -> dict[str, Any]:
    """A KR 210 at (x, 0) turned by ``yaw`` that reaches forward and comes back home."""
    return {
        "name": name,
        "model": {"preset": "kr210-r2700", "payload": PAYLOAD},
        "base": {"x": x, "y": 0.0, "yaw": yaw},
        "home": HOME,
        "vertices": [
            {
                "name": f"{name}-reach",
                "operations": [
                    {
                        "name": f"{name}-via",
                        "joints": [20.0, -60.0, 60.0, 0.0, 0.0, 0.0],
                        "zone": "coarse",
                    },
                    {"name": f"{name}-front", "joints": REACH},
                ],
                "movement": BOUNDS,
            },
            {
                "name": f"{name}-home",
                "operations": [{"name": f"{name}-back", "joints": HOME}],
                "movement": BOUNDS,
            },
        ],
    }


def two_robot_cell(distance: float = 5.2) -> dict[str, Any]:
    """Two robots facing each other ``distance`` m apart: both reaching collide, one
    reaching and one at home do not."""
    return {
        "name": "facing",
        "cycle_time": 20.0,
        "robots": [robot("left", 0.0, 0.0), robot("right", distance, 180.0)],
    }


def cell_of(data: dict[str, Any]) -> Cell:
    return Cell.model_validate(data)


def schedule(right_reach_start: float, speed: float = 100.0) -> Schedule:
    """left reaches at 0.5 and returns at 6.5; right reaches at ``right_reach_start`` and
    returns 6 s later; cycle 20 s, everything else is waiting."""

    def robot_schedule(name: str, start: float) -> RobotSchedule:
        reach = ScheduledVertex(
            name=f"{name}-reach",
            start=start,
            prior_wait=0.0,
            movement=3.0,
            post_wait=3.0,
            complementary_wait=0.0,
            speed=speed,
        )
        home = ScheduledVertex(
            name=f"{name}-home",
            start=start + 6.0,
            prior_wait=0.0,
            movement=3.0,
            post_wait=0.0,
            complementary_wait=20.0 - start - 9.0,
            speed=speed,
        )
        return RobotSchedule(name, "robot", 0.0, start, [reach, home])

    return Schedule(
        "facing",
        20.0,
        [robot_schedule("left", 0.5), robot_schedule("right", right_reach_start)],
    )


def test_is_a_simulator_and_options_are_checked() -> None:
    assert isinstance(factory({}), Simulator)
    sim = factory({"controller": "default", "dt": "0.01", "collision_dt": "0.05"})
    assert (sim.controller, sim.dt_s, sim.collision_dt_s) == ("default", 0.01, 0.05)
    with pytest.raises(SimulatorError, match="unknown option"):
        factory({"speed": "1"})
    with pytest.raises(SimulatorError, match="dt must be a number"):
        factory({"dt": "fast"})
    with pytest.raises(SimulatorError, match="controller must be one of krc, default"):
        factory({"controller": "abb"})


def test_measure_equals_the_physics_api() -> None:
    cell = cell_of(two_robot_cell())
    sim = PhysicsSimulator()
    m = sim.measure(cell, "left-reach", 55.0)
    model = preset("kr210-r2700")
    points = [ViaPoint((20.0, -60.0, 60.0, 0.0, 0.0, 0.0), "coarse"), ViaPoint(tuple(REACH))]
    direct = simulate_motion(model, HOME, points, 55.0, payload_kg=PAYLOAD)
    assert m.duration == direct.duration_s
    assert m.energy == direct.energy_j
    assert m.power_before == pytest.approx(
        holding_power_w(model, HOME, payload_kg=PAYLOAD, payload_com_m=model.tool_tcp_m), rel=1e-12
    )
    assert m.power_after == pytest.approx(
        holding_power_w(model, REACH, payload_kg=PAYLOAD, payload_com_m=model.tool_tcp_m), rel=1e-12
    )
    assert m.features["tcp_path_length_m"] > 0.0
    # the second vertex starts where the first ended
    back = sim.measure(cell, "left-home", 55.0)
    direct_back = simulate_motion(model, REACH, [HOME], 55.0, payload_kg=PAYLOAD)
    assert back.duration == direct_back.duration_s
    assert sim.measures_energy(cell)


def test_default_controller_measures_no_energy() -> None:
    cell = cell_of(two_robot_cell())
    sim = PhysicsSimulator(controller="default")
    m = sim.measure(cell, "left-reach", 100.0)
    assert (m.energy, m.power_before, m.power_after) == (None, None, None)
    assert m.duration > 0.0
    assert not sim.measures_energy(cell)
    outcome = sim.run(cell, schedule(10.0))
    assert outcome.energy is None


def test_bad_movements_are_simulator_errors() -> None:
    data = two_robot_cell()
    no_joints = copy.deepcopy(data)
    del no_joints["robots"][0]["vertices"][0]["operations"][1]["joints"]
    with pytest.raises(SimulatorError, match="'left-front' of vertex 'left-reach' has no joints"):
        PhysicsSimulator().measure(cell_of(no_joints), "left-reach", 50.0)
    outside = copy.deepcopy(data)
    outside["robots"][0]["vertices"][0]["operations"][1]["joints"] = [0, 10, 0, 0, 0, 0]
    with pytest.raises(SimulatorError, match="A2 = 10 deg is outside its limits"):
        PhysicsSimulator().measure(cell_of(outside), "left-reach", 50.0)
    short = copy.deepcopy(data)
    short["robots"][0]["home"] = [0.0, -90.0]
    with pytest.raises(SimulatorError, match="home of robot 'left' has 2 joint values"):
        PhysicsSimulator().measure(cell_of(short), "left-reach", 50.0)
    bad_model = copy.deepcopy(data)
    bad_model["robots"][0]["model"] = {"parameters": {"preset": "kr210-r2700", "wings": 2}}
    # a bad robot model is refused when the cell is loaded, before any simulator runs
    with pytest.raises(ValidationError, match=r"model\.parameters\.wings\n  Extra inputs"):
        cell_of(bad_model)
    with pytest.raises(SimulatorError, match="no vertex 'nope'"):
        PhysicsSimulator().measure(cell_of(data), "nope", 50.0)


def test_inline_parameters_model() -> None:
    data = two_robot_cell()
    data["robots"][0]["model"] = {
        "parameters": {"preset": "kr210-r2700", "standby_power_w": 300.0},
        "payload": PAYLOAD,
    }
    cell = cell_of(data)
    sim = PhysicsSimulator()
    low = sim.measure(cell, "left-reach", 100.0)
    normal = sim.measure(cell, "right-reach", 100.0)  # same move mirrored, preset standby
    # the same motion (the robots mirror each other in the cell, not in joint space)
    assert low.duration == normal.duration
    # 220 W less standby over the movement (520 W preset, 300 W inline)
    assert normal.energy is not None and low.energy is not None
    # the trapezoid rule integrates a constant exactly: rounding only (1e-9 of a difference)
    assert normal.energy - low.energy == pytest.approx(220.0 * low.duration, rel=1e-9)


def test_run_energy_is_movements_plus_waits() -> None:
    cell = cell_of(two_robot_cell())
    sim = PhysicsSimulator()
    plan = schedule(10.0)
    outcome = sim.run(cell, plan)
    model = preset("kr210-r2700")
    expected = 0.0
    for rs in plan.robots:
        expected += (
            holding_power_w(model, HOME, payload_kg=PAYLOAD, payload_com_m=model.tool_tcp_m)
            * rs.initial_wait
        )
        for sv in rs.vertices:
            m = sim.measure(cell, sv.name, 100.0)
            assert m.energy is not None and m.power_after is not None
            expected += m.energy + m.power_after * (sv.end - sv.start - m.duration)
    assert outcome.energy == pytest.approx(expected, rel=1e-12)
    assert outcome.cycle_time == 20.0
    assert [v.name for v in outcome.vertices] == [
        "left-reach",
        "left-home",
        "right-reach",
        "right-home",
    ]
    # left reaches during [0.5, 6.5], right during [10, 16]: never both in front
    assert outcome.collisions == ()


def test_run_finds_the_collision_when_both_reach() -> None:
    cell = cell_of(two_robot_cell())
    outcome = PhysicsSimulator().run(cell, schedule(2.0))
    assert outcome.collisions
    pairs = {(c.first, c.first_phase, c.second, c.second_phase) for c in outcome.collisions}
    # left waits in front (left-reach W) while right arrives and waits there
    assert ("left-reach", "W", "right-reach", "M") in pairs
    assert ("left-reach", "W", "right-reach", "W") in pairs
    for c in outcome.collisions:
        assert 0.0 <= c.start < c.end <= 2 * 20.0
    # far enough apart, the same schedule is collision-free
    apart = PhysicsSimulator().run(cell_of(two_robot_cell(distance=8.0)), schedule(2.0))
    assert apart.collisions == ()


def test_entities_are_replayed() -> None:
    data = two_robot_cell()
    data["robots"].append(
        {
            "name": "table",
            "kind": "entity",
            "vertices": [
                {
                    "name": "turn",
                    "samples": [
                        {"speed": 10.0, "duration": 8.0, "energy": 900.0},
                        {"speed": 100.0, "duration": 2.0, "energy": 400.0},
                    ],
                    "wait_power": {"before": 100.0, "after": 100.0},
                }
            ],
        }
    )
    cell = cell_of(data)
    sim = PhysicsSimulator()
    assert sim.measure(cell, "turn", 55.0) == ReplaySimulator().measure(cell, "turn", 55.0)
    assert sim.measures_energy(cell)


def test_idle_modes_are_simulated_with_the_models_powers_and_minimal_times() -> None:
    # the KR 210 model's brakes mode: 247 W from 2 s of idling on (docs/physics.md); the
    # cell's power for it (999 W) is used by the MILP only, the simulator takes the model's
    data = two_robot_cell()
    for r in data["robots"]:
        r["idle_modes"] = [{"name": "brakes", "min_idle": 2.0, "power": 999.0}]
    cell = cell_of(data)
    model = preset("kr210-r2700")
    brakes = model.idle_mode("brakes")
    assert brakes is not None and (brakes.power_w, brakes.min_idle_s) == (247.0, 2.0)
    sim = PhysicsSimulator()
    doc = schedule(10.0).to_dict()  # schedules are immutable: edit the document
    for rs in doc["robots"]:
        for sv in rs["vertices"]:
            sv["idle_mode"] = "brakes"
        # the reach waits only 1.5 s after its movement: too short for the brakes
        reach = rs["vertices"][0]
        reach["movement"] = sim.measure(cell, reach["name"], 100.0).duration + 1.5
        reach["post_wait"] = 0.0
    plan = Schedule.from_dict(doc)
    outcome = sim.run(cell, plan)
    expected = 0.0
    modes_used = 0
    for rs in plan.robots:
        hold = holding_power_w(model, HOME, payload_kg=PAYLOAD, payload_com_m=model.tool_tcp_m)
        expected += hold * rs.initial_wait
        for sv in rs.vertices:
            m = sim.measure(cell, sv.name, 100.0)
            assert m.energy is not None and m.power_after is not None
            idle = sv.end - sv.start - m.duration
            # shorter than the minimal idle time: the robot stays motors-on
            power = brakes.power_w if idle >= brakes.min_idle_s else m.power_after
            modes_used += idle >= brakes.min_idle_s
            expected += m.energy + power * idle
    assert modes_used == 2  # the two home movements' long waits
    assert outcome.energy == pytest.approx(expected, rel=1e-12)

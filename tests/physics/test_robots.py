"""Robot models, presets and dict input.

Tolerances: 1e-12 (absolute or relative) is floating-point rounding of an exact
expression; any other tolerance is explained next to its assertion.
"""

from __future__ import annotations

import dataclasses

import pytest

from robocell_cli.physics.robots import (
    PRESET_NAMES,
    RobotModel,
    preset,
    preset_spec,
    resolve_robot_model,
    robot_model_from_dict,
)

NOMINAL = {
    "kr90-r3700": (90.0, 3.7),
    "kr210-r2700": (210.0, 2.7),
    "kr300-r2500": (300.0, 2.5),
    "kr240-r2900": (240.0, 2.9),
}


def test_preset_ids_are_the_four_thesis_robots() -> None:
    assert set(PRESET_NAMES) == set(NOMINAL)


@pytest.mark.parametrize("name", sorted(NOMINAL))
def test_preset_payload_and_reach(name: str) -> None:
    robot = preset(name)
    payload, reach = NOMINAL[name]
    assert robot.payload_kg == payload
    # reach from the geometry (A1 axis to wrist centre, arm stretched) within 1 % of the
    # data-sheet reach in the robot's name
    assert robot.reach_m == pytest.approx(reach, rel=0.01)


@pytest.mark.parametrize("name", sorted(NOMINAL))
def test_preset_total_mass_is_the_spec_mass(name: str) -> None:
    robot = preset(name)
    spec = preset_spec(name)
    # moving links + base = data-sheet total mass (shares sum to 1), to rounding
    assert robot.moving_mass_kg + robot.base_mass_kg == pytest.approx(spec.total_mass_kg, rel=1e-12)


def test_kr210_joint_speeds_are_the_public_values() -> None:
    # dependency notes: KR 210 R2700 extra 123/115/112/179/172/219 deg/s
    speeds = [j.max_speed_deg_s for j in preset("kr210-r2700").joints]
    assert speeds == [123.0, 115.0, 112.0, 179.0, 172.0, 219.0]


def test_unknown_preset_lists_the_known_ones() -> None:
    with pytest.raises(ValueError, match="known presets: kr90-r3700, kr210-r2700"):
        preset("kr1000")


def test_model_is_frozen() -> None:
    robot = preset("kr210-r2700")
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.standby_power_w = 0.0  # type: ignore[misc]


def test_dict_with_preset_and_override() -> None:
    robot = robot_model_from_dict(
        {"preset": "kr210-r2700", "name": "my-robot", "standby_power_w": 400}
    )
    assert robot.name == "my-robot"
    assert robot.standby_power_w == 400.0
    assert robot.joints == preset("kr210-r2700").joints


def test_dict_full_spec_builds_the_same_model_as_the_preset() -> None:
    spec = preset_spec("kr300-r2500")
    data = dataclasses.asdict(spec)
    robot = robot_model_from_dict(data)
    assert robot == preset("kr300-r2500")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"preset": "kr210-r2700", "colour": "orange"}, "colour: unknown key; known: preset"),
        (
            {"preset": "kr210-r2700", "max_speed_deg_s": [1, 2, 3]},
            "max_speed_deg_s: List should have at least 6 items",
        ),
        (
            {"preset": "kr210-r2700", "max_speed_deg_s": [1] * 7},
            "max_speed_deg_s: List should have at most 6 items",
        ),
        (
            {"preset": "kr210-r2700", "standby_power_w": "lots"},
            "standby_power_w: Input should be a valid number, got 'lots'",
        ),
        ({"preset": "kr210-r2700", "standby_power_w": True}, "should be a valid number"),
        ({"preset": "kr210-r2700", "standby_power_w": float("nan")}, "finite number"),
        ({"preset": "kr210-r2700", "standby_power_w": None}, "leave the key out"),
        (
            {"preset": "kr210-r2700", "standby_power_w": -1},
            "standby_power_w: Input should be greater than or equal to 0, got -1",
        ),
        ({"preset": "kr210-r2700", "regeneration_efficiency": 2}, "less than or equal to 1"),
        ({"preset": "kr210-r2700", "supply_efficiency": 0}, "supply_efficiency: .* greater than 0"),
        ({"preset": "kr210-r2700", "total_mass_kg": 0}, "total_mass_kg: .* greater than 0"),
        ({"preset": "kr210-r2700", "gear_ratio": [0, 1, 1, 1, 1, 1]}, r"gear_ratio\[0\]: "),
        (
            {"preset": "kr210-r2700", "position_limits_deg": [[10, -10]] + [[-1, 1]] * 5},
            r"position_limits_deg\[0\]: lower limit must be below the upper one",
        ),
        (
            {"preset": "kr210-r2700", "link_mass_fractions": [0.5] * 7},
            "link_mass_fractions: the shares must sum to 1, got 3.500000",
        ),
        ({"preset": "kr210-r2700", "tool_tcp_m": [0.1, 0.2]}, "tool_tcp_m: List should"),
        ({"preset": "nope"}, "preset: Input should be 'kr90-r3700', 'kr210-r2700'"),
        ({"name": "x", "payload_kg": 10}, "missing field.*base_height_m"),
        ("kr210-r2700", "must be a mapping"),
    ],
)
def test_dict_errors_name_the_field(data: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        robot_model_from_dict(data)  # type: ignore[arg-type]


def test_resolve_accepts_name_dict_and_model() -> None:
    robot = preset("kr240-r2900")
    assert resolve_robot_model("kr240-r2900") is robot
    assert resolve_robot_model(robot) is robot
    assert isinstance(resolve_robot_model({"preset": "kr240-r2900"}), RobotModel)

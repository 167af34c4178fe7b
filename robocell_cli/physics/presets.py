"""The four robot presets, as data: per-robot values from public descriptions and the
drive-train values shared by the KR QUANTEC-like family (assumed and calibrated against the
measured Skoda robots, ``docs/physics.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from robocell_cli.physics.kuka_like import build_kuka_like_robot
from robocell_cli.physics.model import KukaLikeSpec, RobotModel, Six
from robocell_cli.physics.robot_parameters import PRESET_NAMES, PresetName


def _six(values: Sequence[float]) -> Six:
    return (
        float(values[0]),
        float(values[1]),
        float(values[2]),
        float(values[3]),
        float(values[4]),
        float(values[5]),
    )


_MOTOR_MAX_SPEED_RAD_S = 3500.0 * 2.0 * math.pi / 60.0  # plausible servo motor top speed


def _gear_ratios(max_speed_deg_s: Six) -> Six:
    """Gear ratios that put each joint's top speed at the motor's top speed (3500 rpm)."""
    return _six([_MOTOR_MAX_SPEED_RAD_S / math.radians(v) for v in max_speed_deg_s])


def _scaled(values: Sequence[float], factor: float) -> Six:
    return _six([round(v * factor, 9) for v in values])


def _quantec_spec(
    *,
    name: str,
    payload_kg: float,
    nominal_reach_m: float,
    base_height_m: float,
    shoulder_offset_m: float,
    upper_arm_m: float,
    elbow_offset_m: float,
    forearm_m: float,
    wrist_m: float,
    total_mass_kg: float,
    max_speed_deg_s: Six,
    a3_limits_deg: tuple[float, float],
    a5_limit_deg: float,
    drive_scale: float,
    standby_power_w: float,
    brake_power_w: float,
    bus_off_power_w: float,
    link_mass_fractions: tuple[float, float, float, float, float, float, float] = (
        0.20,
        0.33,
        0.22,
        0.17,
        0.045,
        0.023,
        0.012,
    ),
) -> KukaLikeSpec:
    """A KR QUANTEC-like spec; drive values are assumed and calibrated (docs/physics.md)."""
    # time to top speed at the acceleration limit: 0.45 s main axes, 0.3 s wrist axes
    time_to_top_speed = (0.45, 0.45, 0.45, 0.3, 0.3, 0.3)
    acceleration = _six([v / t for v, t in zip(max_speed_deg_s, time_to_top_speed, strict=True)])
    # jerk: full acceleration reached in 0.25 s
    jerk = _scaled(acceleration, 1.0 / 0.25)
    return KukaLikeSpec(
        name=name,
        payload_kg=payload_kg,
        nominal_reach_m=nominal_reach_m,
        base_height_m=base_height_m,
        shoulder_offset_m=shoulder_offset_m,
        upper_arm_m=upper_arm_m,
        elbow_offset_m=elbow_offset_m,
        forearm_m=forearm_m,
        wrist_m=wrist_m,
        total_mass_kg=total_mass_kg,
        position_limits_deg=(
            (-185.0, 185.0),
            (-140.0, -5.0),
            a3_limits_deg,
            (-350.0, 350.0),
            (-a5_limit_deg, a5_limit_deg),
            (-350.0, 350.0),
        ),
        max_speed_deg_s=max_speed_deg_s,
        max_acceleration_deg_s2=acceleration,
        max_jerk_deg_s3=jerk,
        gear_ratio=_gear_ratios(max_speed_deg_s),
        torque_constant_nm_per_a=(2.2, 2.2, 2.2, 1.3, 1.3, 1.3),
        winding_resistance_ohm=(1.2, 1.2, 1.2, 3.0, 3.0, 3.0),
        rotor_inertia_kg_m2=_scaled((0.0060, 0.0060, 0.0045, 0.0012, 0.0012, 0.0008), drive_scale),
        viscous_friction_nm_s_per_rad=_scaled((210.0, 210.0, 150.0, 36.0, 36.0, 18.0), drive_scale),
        coulomb_friction_nm=_scaled((180.0, 200.0, 140.0, 36.0, 36.0, 18.0), drive_scale),
        iron_loss_at_top_speed_w=_scaled((800.0, 800.0, 800.0, 240.0, 240.0, 160.0), drive_scale),
        inverter_loss_v=6.0,
        supply_efficiency=0.92,
        standby_power_w=standby_power_w,
        regeneration_efficiency=0.0,
        counterbalance_fraction=0.85,
        link_mass_fractions=link_mass_fractions,
        brake_power_w=brake_power_w,
        brake_min_idle_s=2.0,
        bus_off_power_w=bus_off_power_w,
        bus_off_min_idle_s=25.0,
        payload_gyration_radius_m=0.3,
    )


#: Per-preset values (public descriptions and data sheets, see docs/physics.md); the
#: drive-train values the presets share are in :func:`_quantec_spec`.
PRESET_DATA: dict[PresetName, dict[str, Any]] = {
    "kr90-r3700": dict(
        payload_kg=90.0,
        nominal_reach_m=3.7,
        base_height_m=0.675,
        shoulder_offset_m=0.35,
        upper_arm_m=1.35,
        elbow_offset_m=-0.041,
        forearm_m=2.0,
        wrist_m=0.215,
        total_mass_kg=1200.0,
        max_speed_deg_s=(123.0, 115.0, 112.0, 179.0, 172.0, 219.0),
        a3_limits_deg=(-120.0, 155.0),
        a5_limit_deg=125.0,
        drive_scale=0.9,
        standby_power_w=600.0,
        brake_power_w=218.0,
        bus_off_power_w=153.0,
        # long, light arms: more of the mass in the base and the rotating column
        link_mass_fractions=(0.23, 0.37, 0.19, 0.14, 0.04, 0.02, 0.01),
    ),
    "kr210-r2700": dict(
        payload_kg=210.0,
        nominal_reach_m=2.7,
        base_height_m=0.675,
        shoulder_offset_m=0.35,
        upper_arm_m=1.15,
        elbow_offset_m=-0.041,
        forearm_m=1.2,
        wrist_m=0.215,
        total_mass_kg=1068.0,
        max_speed_deg_s=(123.0, 115.0, 112.0, 179.0, 172.0, 219.0),
        a3_limits_deg=(-120.0, 155.0),
        a5_limit_deg=125.0,
        drive_scale=1.0,
        standby_power_w=520.0,
        brake_power_w=247.0,
        bus_off_power_w=172.0,
    ),
    "kr300-r2500": dict(
        payload_kg=300.0,
        nominal_reach_m=2.5,
        base_height_m=0.645,
        shoulder_offset_m=0.33,
        upper_arm_m=1.15,
        elbow_offset_m=-0.115,
        forearm_m=1.01,
        wrist_m=0.24,
        total_mass_kg=1120.0,
        max_speed_deg_s=(105.0, 101.0, 107.0, 140.0, 113.0, 180.0),
        a3_limits_deg=(-120.0, 168.0),
        a5_limit_deg=122.5,
        drive_scale=1.15,
        standby_power_w=530.0,
        brake_power_w=264.0,
        bus_off_power_w=185.0,
    ),
    "kr240-r2900": dict(
        payload_kg=240.0,
        nominal_reach_m=2.9,
        base_height_m=0.645,
        shoulder_offset_m=0.33,
        upper_arm_m=1.35,
        elbow_offset_m=-0.115,
        forearm_m=1.22,
        wrist_m=0.24,
        total_mass_kg=1200.0,
        max_speed_deg_s=(103.0, 94.0, 100.0, 170.0, 129.0, 206.0),
        a3_limits_deg=(-120.0, 168.0),
        a5_limit_deg=122.5,
        drive_scale=1.1,
        standby_power_w=525.0,
        brake_power_w=255.0,
        bus_off_power_w=178.0,
    ),
}

#: Keyed by the names of :data:`~robocell_cli.physics.robot_parameters.PresetName` (the cell
#: format's list), in its order; a name without data fails at import.
_PRESETS: dict[str, KukaLikeSpec] = {
    name: _quantec_spec(name=name, **PRESET_DATA[name]) for name in PRESET_NAMES
}


def preset_spec(name: str) -> KukaLikeSpec:
    """The compact spec of preset ``name``.

    Raises
    ------
    ValueError
        If there is no such preset; the message lists the known ones.
    """
    try:
        return _PRESETS[name]
    except KeyError:
        raise ValueError(
            f"unknown robot preset {name!r}; known presets: {', '.join(PRESET_NAMES)}"
        ) from None


_PRESET_CACHE: dict[str, RobotModel] = {}


def preset(name: str) -> RobotModel:
    """The robot model of preset ``name`` (``kr90-r3700``, ``kr210-r2700``, ...).

    Raises
    ------
    ValueError
        If there is no such preset; the message lists the known ones.
    """
    if name not in _PRESET_CACHE:
        _PRESET_CACHE[name] = build_kuka_like_robot(preset_spec(name))
    return _PRESET_CACHE[name]

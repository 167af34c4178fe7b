"""The :class:`~robocell_cli.physics.model.RobotModel` of a cell's URDF robot.

The URDF (through Pinocchio, :mod:`robocell_cli.physics.urdf`) gives the kinematics, the
inertials and the collision geometry; the cell's ``drives`` give what a URDF does not hold:
the drive train of every joint (gear ratio, motor constant, winding resistance, rotor inertia,
friction, iron loss), the acceleration and jerk limits, the controller's standby, loss and
idle-mode powers.  Joint speed limits are the drives' where given, else the URDF's velocity
limits, else the preset's.  A URDF robot has no A2 balancer model (the URDF has none): its
drives carry the whole gravity torque.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

from robocell_cli.physics.hardware import PER_JOINT_DRIVE_FIELDS, DataSheetMass, Drives, UrdfSource
from robocell_cli.physics.model import BRAKES, BUS_OFF, IdleModeSpec, JointSpec, RobotModel
from robocell_cli.physics.presets import preset_spec

#: Joint position limit (deg) written for a continuous joint (the planner needs a number).
CONTINUOUS_LIMIT_DEG = 1e6

_SCALARS: dict[str, float] = {
    "regeneration_efficiency": 0.0,
    "inverter_loss_v": 0.0,
    "supply_efficiency": 1.0,
    "brake_power_w": 0.0,
    "brake_min_idle_s": 2.0,
    "bus_off_power_w": 0.0,
    "bus_off_min_idle_s": 25.0,
    "payload_gyration_radius_m": 0.0,
}
"""Drive scalars with their defaults (a preset's value replaces the default)."""


class UrdfMassWarning(UserWarning):
    """A URDF robot's link masses look like placeholders or are implausible for its payload
    (say which mass model it uses; a data sheet's moving mass replaces them)."""


def _per_joint(drives: Drives, name: str, n_joints: int, preset: Any) -> list[float] | None:
    given = getattr(drives, name)
    if given is not None:
        return [float(v) for v in given]
    if preset is not None and n_joints == 6:
        return [float(v) for v in getattr(preset, name)]
    if name == "iron_loss_at_top_speed_w":
        return [0.0] * n_joints
    return None


def _scalar(drives: Drives, name: str, preset: Any) -> float:
    given = getattr(drives, name)
    if given is not None:
        return float(given)
    if preset is not None:
        return float(getattr(preset, name))
    return _SCALARS[name]


def urdf_robot_model(name: str, source: UrdfSource, drives: Drives) -> RobotModel:
    """The robot model of a URDF robot ``name`` with its ``drives``.

    Raises
    ------
    robocell_cli.physics.urdf.UrdfUnavailable
        Without the optional extra ``robocell[urdf]``.
    robocell_cli.physics.urdf.UrdfError
        If Pinocchio cannot build the URDF, or the drives lack a value the URDF does not
        give (a joint without velocity limit).
    """
    from robocell_cli.physics.urdf import UrdfError
    from robocell_cli.physics.urdf.arm import load_arm
    from robocell_cli.physics.urdf.mass import MassModel

    inertials = source.inertials
    mass = (
        MassModel(
            kind="data_sheet",
            total_moving_mass_kg=inertials.total_moving_mass_kg,
            fractions=inertials.fractions,
        )
        if isinstance(inertials, DataSheetMass)
        else MassModel(kind="urdf")
    )
    arm = load_arm(
        source.urdf_path,
        packages=source.package_dirs,
        joints=source.joint_names,
        tcp_frame=source.tcp.frame,
        tcp_offset_m=(source.tcp.offset_m[0], source.tcp.offset_m[1], source.tcp.offset_m[2]),
        collision=source.collision,
        mass=mass,
    )
    n = arm.n_joints
    preset = preset_spec(drives.preset) if drives.preset is not None else None
    from robocell_cli.physics.urdf.mass import plausibility_warnings

    rated = float(preset.payload_kg) if preset is not None else None
    for message in plausibility_warnings(arm, rated_payload_kg=rated):
        warnings.warn(f"robot {name!r}: {message}", UrdfMassWarning, stacklevel=2)
    values: dict[str, list[float]] = {}
    for field_name in PER_JOINT_DRIVE_FIELDS:
        column = _per_joint(drives, field_name, n, preset)
        if field_name == "max_speed_deg_s" and drives.max_speed_deg_s is None:
            urdf_speeds = [math.degrees(float(v)) for v in arm.velocity_limits_rad_s]
            if all(math.isfinite(v) and v > 0.0 for v in urdf_speeds):
                column = urdf_speeds
        if column is None:
            raise UrdfError(
                f"robot {name!r}: {source.urdf_path.name} gives no {field_name} and the "
                "drives do not either"
            )
        values[field_name] = column
    joints = []
    for i, joint_name in enumerate(arm.joint_names):
        lower, upper = (math.degrees(float(v)) for v in arm.position_limits_rad[i])
        joints.append(
            JointSpec(
                name=joint_name,
                origin_m=(0.0, 0.0, 0.0),  # information only: the URDF holds the chain
                axis=(0.0, 0.0, 1.0),
                position_limits_deg=(
                    max(lower, -CONTINUOUS_LIMIT_DEG),
                    min(upper, CONTINUOUS_LIMIT_DEG),
                ),
                **{field_name: column[i] for field_name, column in values.items()},
            )
        )
    brake = (_scalar(drives, "brake_power_w", preset), _scalar(drives, "brake_min_idle_s", preset))
    bus_off = (
        _scalar(drives, "bus_off_power_w", preset),
        _scalar(drives, "bus_off_min_idle_s", preset),
    )
    standby = drives.standby_power_w
    if standby is None:
        assert preset is not None, "validated drives have a standby power or a preset"
        standby = preset.standby_power_w
    return RobotModel(
        name=name,
        payload_kg=float(preset.payload_kg) if preset is not None else 0.0,
        nominal_reach_m=float(preset.nominal_reach_m) if preset is not None else 0.0,
        joints=tuple(joints),
        links=(),
        base_capsules=(),
        base_mass_kg=0.0,
        # the payload sits at the TCP, which the rigid body places (frame and offset)
        tool_tcp_m=(0.0, 0.0, 0.0),
        tool_capsules=(),
        standby_power_w=float(standby),
        regeneration_efficiency=_scalar(drives, "regeneration_efficiency", preset),
        inverter_loss_v=_scalar(drives, "inverter_loss_v", preset),
        supply_efficiency=_scalar(drives, "supply_efficiency", preset),
        idle_modes=tuple(
            IdleModeSpec(mode, power, min_idle)
            for mode, (power, min_idle) in ((BRAKES, brake), (BUS_OFF, bus_off))
            if power > 0.0
        ),
        payload_gyration_radius_m=_scalar(drives, "payload_gyration_radius_m", preset),
        rigid_body=arm,
    )

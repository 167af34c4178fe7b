"""High-level API: simulate a movement like a robot controller would.

:func:`simulate_motion` plans the movement (:mod:`trajectory`), samples it at a fixed
step, and returns its duration, kinematic features and, for an energy-measuring
controller (``measures_energy=True``, like KUKA KRC), its energy, power trace and the
holding power at both ends.  A default controller (``measures_energy=False``) reports
durations and features only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.energy import PowerTrace, holding_power_w, power_trace, trapezoid_j
from robocell_cli.physics.kinematics import tcp_positions
from robocell_cli.physics.model import RobotModel
from robocell_cli.physics.trajectory import (
    ProfileKind,
    Trajectory,
    TrajectorySample,
    ViaPoint,
    as_via_points,
    plan_motion,
)

FloatArray = NDArray[np.float64]

#: Integration / sampling step, s.  Against 0.25 ms the energy differs by < 0.002 %
#: (docs/physics.md); tests/physics/test_energy.py allows 0.05 % against 0.5 ms.
DEFAULT_DT_S = 0.004

#: The five joint-speed limits at which the thesis samples every vertex, %.
STANDARD_SPEED_LIMITS_PCT: tuple[float, ...] = (10.0, 32.5, 55.0, 77.5, 100.0)

PerJoint = tuple[float, ...]
"""One value per joint (six for the built-in arms)."""


def _six(values: ArrayLike) -> PerJoint:
    return tuple(float(v) for v in np.asarray(values, dtype=float).reshape(-1))


@dataclass(frozen=True)
class KinematicFeatures:
    """Kinematic features of one simulated movement (inputs of a data-driven estimator).

    Per-joint tuples are in joint order A1..A6, rad units; averages are time averages over
    the movement.  Jerk is the finite difference of the sampled acceleration at the
    sampling step (what a controller sampling at that step would see).

    Attributes
    ----------
    duration_s
        Movement duration.
    tcp_path_length_m
        Length of the path the TCP travels.
    tcp_via_distance_m
        Sum of straight-line TCP distances start -> point 1 -> ... -> last point.
    joint_displacement_rad
        Distance each joint travels (integral of |qd|).
    max_abs_speed_rad_s, avg_abs_speed_rad_s
    max_abs_acceleration_rad_s2, avg_abs_acceleration_rad_s2
    max_abs_jerk_rad_s3, avg_abs_jerk_rad_s3
    """

    duration_s: float
    tcp_path_length_m: float
    tcp_via_distance_m: float
    joint_displacement_rad: PerJoint
    max_abs_speed_rad_s: PerJoint
    avg_abs_speed_rad_s: PerJoint
    max_abs_acceleration_rad_s2: PerJoint
    avg_abs_acceleration_rad_s2: PerJoint
    max_abs_jerk_rad_s3: PerJoint
    avg_abs_jerk_rad_s3: PerJoint

    def as_dict(self) -> dict[str, float]:
        """Flat ``name -> value`` mapping, per-joint values as ``<name>_a<k>``."""
        out: dict[str, float] = {
            "duration_s": self.duration_s,
            "tcp_path_length_m": self.tcp_path_length_m,
            "tcp_via_distance_m": self.tcp_via_distance_m,
        }
        per_joint = (
            "joint_displacement_rad",
            "max_abs_speed_rad_s",
            "avg_abs_speed_rad_s",
            "max_abs_acceleration_rad_s2",
            "avg_abs_acceleration_rad_s2",
            "max_abs_jerk_rad_s3",
            "avg_abs_jerk_rad_s3",
        )
        for name in per_joint:
            for k, value in enumerate(getattr(self, name), start=1):
                out[f"{name}_a{k}"] = value
        return out


@dataclass(frozen=True)
class MotionResult:
    """One movement simulated at one joint-speed limit.

    Attributes
    ----------
    robot
        Robot id.
    speed_limit_pct
        Joint-speed limit, %.
    duration_s
        Movement duration, s.
    energy_j
        Grid energy over the movement, J; ``None`` for a default controller.
    power
        The power trace; ``None`` for a default controller.
    holding_power_start_w, holding_power_end_w
        Waiting power at the start and end pose, W; ``None`` for a default controller.
    features
        Kinematic features.
    trajectory
        The planned motion.
    """

    robot: str
    speed_limit_pct: float
    duration_s: float
    energy_j: float | None
    power: PowerTrace | None
    holding_power_start_w: float | None
    holding_power_end_w: float | None
    features: KinematicFeatures
    trajectory: Trajectory


def _time_average(values: FloatArray, t: FloatArray) -> FloatArray:
    duration = float(t[-1] - t[0])
    if duration <= 0.0:
        return np.zeros(values.shape[1])
    return np.asarray(
        np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(t)[:, None], axis=0) / duration
    )


def kinematic_features(
    robot: RobotModel,
    trajectory: Trajectory,
    sample: TrajectorySample,
    via_points_deg: Sequence[Sequence[float]],
) -> KinematicFeatures:
    """Features of a sampled movement (see :class:`KinematicFeatures`).

    Parameters
    ----------
    robot
        The robot model (for the TCP).
    trajectory
        The planned motion.
    sample
        A uniform sampling of it.
    via_points_deg
        Start pose followed by the via points, deg.
    """
    t = sample.t
    tcp = tcp_positions(robot, sample.q)
    path = float(np.sum(np.linalg.norm(np.diff(tcp, axis=0), axis=1)))
    via_tcp = tcp_positions(robot, np.radians(np.asarray(via_points_deg, dtype=float)))
    via_distance = float(np.sum(np.linalg.norm(np.diff(via_tcp, axis=0), axis=1)))
    speed = np.abs(sample.qd)
    accel = np.abs(sample.qdd)
    if t.size >= 2 and t[-1] > t[0]:
        jerk = np.abs(np.gradient(sample.qdd, t, axis=0))
    else:
        jerk = np.zeros_like(accel)
    return KinematicFeatures(
        duration_s=trajectory.duration_s,
        tcp_path_length_m=path,
        tcp_via_distance_m=via_distance,
        joint_displacement_rad=_six(_time_average(speed, t) * trajectory.duration_s),
        max_abs_speed_rad_s=_six(speed.max(axis=0)),
        avg_abs_speed_rad_s=_six(_time_average(speed, t)),
        max_abs_acceleration_rad_s2=_six(accel.max(axis=0)),
        avg_abs_acceleration_rad_s2=_six(_time_average(accel, t)),
        max_abs_jerk_rad_s3=_six(jerk.max(axis=0)),
        avg_abs_jerk_rad_s3=_six(_time_average(jerk, t)),
    )


def simulate_motion(
    robot: RobotModel,
    start_q_deg: Sequence[float],
    points: Sequence[ViaPoint | Sequence[float]],
    speed_limit_pct: float,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike | None = None,
    payload_inertia_kg_m2: ArrayLike | None = None,
    measures_energy: bool = True,
    profile: ProfileKind = "jerk_limited",
    dt_s: float = DEFAULT_DT_S,
) -> MotionResult:
    """Simulate one movement at one joint-speed limit.

    Parameters
    ----------
    robot
        The robot model.
    start_q_deg
        Start pose (at rest), deg.
    points
        Via points (:class:`ViaPoint` or six numbers = fine point).
    speed_limit_pct
        Joint-speed limit, % of maximum joint speed, in (0, 100].
    payload_kg, payload_com_m, payload_inertia_kg_m2
        Payload mass, its centre of mass in the flange frame (m; ``None``: at the TCP)
        and its inertia about that point (3 x 3, kg m^2; ``None``: from the robot's
        ``payload_gyration_radius_m``).
    measures_energy
        ``True``: an energy-measuring controller (energy, power, holding powers);
        ``False``: a default controller (duration and features only).
    profile
        ``jerk_limited`` (default) or ``trapezoidal``.
    dt_s
        Sampling / integration step, s.

    Returns
    -------
    MotionResult
        Duration, energy (or ``None``), power trace, features.

    Raises
    ------
    ValueError
        As :func:`~robocell_cli.physics.trajectory.plan_motion`, or on a bad ``dt_s`` or
        a negative payload.
    """
    if payload_kg < 0.0:
        raise ValueError(f"payload_kg must be >= 0, got {payload_kg}")
    via = as_via_points(points)
    com = robot.tool_tcp_m if payload_com_m is None else payload_com_m
    inertia = (
        robot.payload_inertia_kg_m2(payload_kg)
        if payload_inertia_kg_m2 is None
        else payload_inertia_kg_m2
    )
    trajectory = plan_motion(robot, start_q_deg, via, speed_limit_pct, profile=profile)
    sample = trajectory.sample_uniform(dt_s)
    poses = [tuple(start_q_deg), *(p.joints_deg for p in via)]
    features = kinematic_features(robot, trajectory, sample, poses)
    energy: float | None = None
    trace: PowerTrace | None = None
    hold_start: float | None = None
    hold_end: float | None = None
    if measures_energy:
        fine = trajectory.sample(trajectory.integration_times(dt_s))
        trace = power_trace(
            robot,
            fine.t,
            fine.q,
            fine.qd,
            fine.qdd,
            payload_kg=payload_kg,
            payload_com_m=com,
            payload_inertia_kg_m2=inertia,
        )
        energy = trapezoid_j(trace.grid_power_w, trace.time_s)
        hold_start = holding_power_w(robot, start_q_deg, payload_kg=payload_kg, payload_com_m=com)
        hold_end = holding_power_w(
            robot, via[-1].joints_deg, payload_kg=payload_kg, payload_com_m=com
        )
    return MotionResult(
        robot=robot.name,
        speed_limit_pct=float(speed_limit_pct),
        duration_s=trajectory.duration_s,
        energy_j=energy,
        power=trace,
        holding_power_start_w=hold_start,
        holding_power_end_w=hold_end,
        features=features,
        trajectory=trajectory,
    )


def simulate_speed_limits(
    robot: RobotModel,
    start_q_deg: Sequence[float],
    points: Sequence[ViaPoint | Sequence[float]],
    speed_limits_pct: Sequence[float] = STANDARD_SPEED_LIMITS_PCT,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike | None = None,
    payload_inertia_kg_m2: ArrayLike | None = None,
    measures_energy: bool = True,
    profile: ProfileKind = "jerk_limited",
    dt_s: float = DEFAULT_DT_S,
) -> tuple[MotionResult, ...]:
    """:func:`simulate_motion` at each of ``speed_limits_pct`` (default: the thesis's five).

    The other arguments are those of :func:`simulate_motion`.
    """
    return tuple(
        simulate_motion(
            robot,
            start_q_deg,
            points,
            limit,
            payload_kg=payload_kg,
            payload_com_m=payload_com_m,
            payload_inertia_kg_m2=payload_inertia_kg_m2,
            measures_energy=measures_energy,
            profile=profile,
            dt_s=dt_s,
        )
        for limit in speed_limits_pct
    )

"""Electrical power of a robot along a motion, and its holding (waiting) power.

Per axis ``i`` (joint-side drive torque ``tau_i`` from :func:`dynamics.drive_torques`,
i.e. rigid-body dynamics + rotor inertia + friction - balancer, and motor speed
``w_i = r_i qd_i``)::

    I_i     = tau_i / (r_i * kt_i)                 motor torque-producing current
    P_cu,i  = R_i * I_i**2                         copper loss
    P_inv,i = u_inv * |I_i|                        inverter conduction + switching loss
    P_fe,i  = P_fe0,i (|w_i| / w_top,i + (w_i / w_top,i)**2) / 2      motor iron loss
    P_ax,i  = tau_i * qd_i + P_cu,i + P_inv,i + P_fe,i   power the axis draws from the bus

All axes hang on one DC bus, so braking axes feed accelerating ones; the bus draws
``P_bus = sum_i P_ax,i``.  The power supply delivers it with efficiency ``eta_s``; what
the bus cannot use (``P_bus < 0``) goes to the brake resistor, except the share ``eta``
(``regeneration_efficiency``) returned to the grid::

    P_grid = P_standby + max(P_bus, 0) / eta_s + eta * min(P_bus, 0)

Energy is the trapezoid-rule integral of ``P_grid`` over the motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.dynamics import (
    counterbalance_torques,
    drive_torques,
    friction_torques,
    gravity_torques,
)
from robocell_cli.physics.kinematics import as_pose_array
from robocell_cli.physics.model import STANDARD_GRAVITY_M_S2, RobotModel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PowerTrace:
    """Power flows at N sample times (W).

    Attributes
    ----------
    time_s
        ``(N,)`` sample times.
    grid_power_w
        ``(N,)`` electrical input from the grid (standby included).
    bus_power_w
        ``(N,)`` net power the axes draw from the DC bus (negative: braking surplus).
    brake_resistor_power_w
        ``(N,)`` surplus burnt in the brake resistor.
    axis_mechanical_power_w
        ``(N, 6)`` ``tau_i * qd_i`` (drive torque times joint speed).
    axis_copper_loss_w
        ``(N, 6)`` ``R_i I_i**2``.
    axis_inverter_loss_w
        ``(N, 6)`` ``u_inv |I_i|``.
    axis_iron_loss_w
        ``(N, 6)`` motor iron losses.
    friction_power_w
        ``(N, 6)`` power lost in joint friction (>= 0).
    standby_power_w
        Constant standby power included in ``grid_power_w``.
    """

    time_s: FloatArray
    grid_power_w: FloatArray
    bus_power_w: FloatArray
    brake_resistor_power_w: FloatArray
    axis_mechanical_power_w: FloatArray
    axis_copper_loss_w: FloatArray
    axis_inverter_loss_w: FloatArray
    axis_iron_loss_w: FloatArray
    friction_power_w: FloatArray
    standby_power_w: float

    def energy_j(self) -> float:
        """Grid energy over the trace (trapezoid rule), J."""
        return trapezoid_j(self.grid_power_w, self.time_s)


def trapezoid_j(power_w: ArrayLike, time_s: ArrayLike) -> float:
    """Trapezoid-rule integral of ``power_w`` over ``time_s`` (0 for fewer than 2 samples)."""
    p = np.asarray(power_w, dtype=float)
    t = np.asarray(time_s, dtype=float)
    if t.size < 2:
        return 0.0
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)))


def _motor_currents(robot: RobotModel, tau: FloatArray) -> FloatArray:
    per_amp = np.array([j.gear_ratio * j.torque_constant_nm_per_a for j in robot.joints])
    return tau / per_amp


def _copper_losses(robot: RobotModel, tau: FloatArray) -> FloatArray:
    resistance = np.array([j.winding_resistance_ohm for j in robot.joints])
    return resistance * _motor_currents(robot, tau) ** 2


def _inverter_losses(robot: RobotModel, tau: FloatArray) -> FloatArray:
    return robot.inverter_loss_v * np.abs(_motor_currents(robot, tau))


def _iron_losses(robot: RobotModel, qd: FloatArray) -> FloatArray:
    """Hysteresis (linear in the motor speed) and eddy-current (quadratic) losses, half
    each at the joint's top speed."""
    at_top = np.array([j.iron_loss_at_top_speed_w for j in robot.joints])
    share = np.abs(qd) / robot.max_speed_rad_s
    return 0.5 * at_top * (share + share**2)


def _grid_power(robot: RobotModel, bus_w: FloatArray) -> FloatArray:
    eta = robot.regeneration_efficiency
    drawn = np.maximum(bus_w, 0.0) / robot.supply_efficiency
    return robot.standby_power_w + drawn + eta * np.minimum(bus_w, 0.0)


def power_trace(
    robot: RobotModel,
    time_s: ArrayLike,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
    payload_inertia_kg_m2: ArrayLike | None = None,
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
) -> PowerTrace:
    """Electrical power along sampled joint motion.

    Parameters
    ----------
    robot
        The robot model (drives, standby power, regeneration share).
    time_s
        ``(N,)`` sample times, s.
    q, qd, qdd
        ``(N, 6)`` joint positions, velocities, accelerations (rad units).
    payload_kg, payload_com_m, payload_inertia_kg_m2
        Payload mass, centre of mass in the flange frame and inertia about it
        (``None``: a point mass).
    gravity_m_s2
        Gravity (0 switches it off).

    Returns
    -------
    PowerTrace
        The power flows per sample.
    """
    q_arr = as_pose_array(q, robot.n_joints)
    qd_arr = as_pose_array(qd, robot.n_joints)
    tau = drive_torques(
        robot,
        q_arr,
        qd_arr,
        qdd,
        payload_kg=payload_kg,
        payload_com_m=payload_com_m,
        payload_inertia_kg_m2=payload_inertia_kg_m2,
        gravity_m_s2=gravity_m_s2,
    )
    mechanical = tau * qd_arr
    copper = _copper_losses(robot, tau)
    inverter = _inverter_losses(robot, tau)
    iron = _iron_losses(robot, qd_arr)
    friction = friction_torques(robot, qd_arr) * qd_arr
    bus = np.sum(mechanical + copper + inverter + iron, axis=1)
    surplus = np.maximum(-bus, 0.0)
    eta = robot.regeneration_efficiency
    grid = _grid_power(robot, bus)
    return PowerTrace(
        time_s=np.asarray(time_s, dtype=float),
        grid_power_w=grid,
        bus_power_w=bus,
        brake_resistor_power_w=(1.0 - eta) * surplus,
        axis_mechanical_power_w=mechanical,
        axis_copper_loss_w=copper,
        axis_inverter_loss_w=inverter,
        axis_iron_loss_w=iron,
        friction_power_w=friction,
        standby_power_w=robot.standby_power_w,
    )


def holding_torques(
    robot: RobotModel,
    q_deg: ArrayLike,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
) -> FloatArray:
    """``(N, 6)`` joint-side torques the drives apply to hold ``q_deg`` still, N m."""
    q = np.radians(as_pose_array(q_deg, robot.n_joints))
    return gravity_torques(
        robot, q, payload_kg=payload_kg, payload_com_m=payload_com_m
    ) - counterbalance_torques(robot, q)


def holding_power_w(
    robot: RobotModel,
    q_deg: ArrayLike,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
) -> float:
    """Grid power while the robot waits at ``q_deg`` with motors on, W.

    Standby power plus the copper and inverter losses of holding the gravity torques
    (less what the balancer carries), through the power supply; at standstill friction,
    iron losses and mechanical power are zero.

    Parameters
    ----------
    robot
        The robot model.
    q_deg
        The pose, six joint angles in degrees.
    payload_kg, payload_com_m
        Payload held at the flange.

    Returns
    -------
    float
        Power, W.
    """
    tau = holding_torques(robot, q_deg, payload_kg=payload_kg, payload_com_m=payload_com_m)
    if tau.shape[0] != 1:
        raise ValueError("holding_power_w takes one pose; use holding_torques for many")
    bus = np.sum(_copper_losses(robot, tau) + _inverter_losses(robot, tau), axis=1)
    return float(_grid_power(robot, bus)[0])

"""Inverse dynamics: a vectorised recursive Newton-Euler pass and the drive torques.

All quantities are in the robot frame (its z axis up), SI units, angles in radians.  The
functions take ``(N, 6)`` arrays of joint positions, velocities and accelerations and
handle all N samples at once: the only Python loop runs over the six joints.

Recursive Newton-Euler (RNEA), forward pass (link ``i`` at joint origin ``p_i``, axis
``z_i`` in the robot frame, base acceleration ``a_0 = -g`` to include gravity)::

    w_i  = w_{i-1} + z_i qd_i
    dw_i = dw_{i-1} + z_i qdd_i + w_{i-1} x (z_i qd_i)
    a_i  = a_{i-1} + dw_{i-1} x r_i + w_{i-1} x (w_{i-1} x r_i),   r_i = p_i - p_{i-1}
    ac_i = a_i + dw_i x c_i + w_i x (w_i x c_i),                    c_i = com_i - p_i
    F_i  = m_i ac_i,     N_i = I_i dw_i + w_i x (I_i w_i)

backward pass (forces and moments about ``p_i`` that link ``i-1`` exerts on link ``i``)::

    f_i = F_i + f_{i+1}
    n_i = N_i + n_{i+1} + c_i x F_i + (p_{i+1} - p_i) x f_{i+1}
    tau_i = n_i . z_i
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.kinematics import as_pose_array, axis_rotations
from robocell_cli.physics.model import N_JOINTS, STANDARD_GRAVITY_M_S2, RobotModel

FloatArray = NDArray[np.float64]

#: Speed (rad/s) over which the Coulomb friction torque rises to its full value
#: (``tanh(qd / COULOMB_SMOOTHING_RAD_S)``); makes friction zero at standstill.
COULOMB_SMOOTHING_RAD_S = 0.01


def _inertia_matrix(values: tuple[float, float, float, float, float, float]) -> FloatArray:
    ixx, iyy, izz, ixy, ixz, iyz = values
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)


def link_inertials(
    robot: RobotModel,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
    payload_inertia_kg_m2: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Masses ``(6,)``, centres of mass ``(6, 3)`` and COM inertias ``(6, 3, 3)`` per link.

    A payload of mass ``payload_kg`` with its centre of mass at ``payload_com_m`` in the
    flange (link 6) frame and the inertia ``payload_inertia_kg_m2`` (3 x 3, about its own
    centre of mass, flange axes; ``None``: a point mass) is merged into link 6 (combined
    COM, parallel-axis theorem).

    Raises
    ------
    ValueError
        If ``payload_kg`` is negative.
    """
    if payload_kg < 0.0:
        raise ValueError(f"payload_kg must be >= 0, got {payload_kg}")
    masses = np.array([link.mass_kg for link in robot.links], dtype=float)
    coms = np.array([link.com_m for link in robot.links], dtype=float)
    inertias = np.array([_inertia_matrix(link.inertia_kg_m2) for link in robot.links])
    if payload_kg > 0.0:
        point = np.asarray(payload_com_m, dtype=float).reshape(3)
        m6, c6 = masses[-1], coms[-1]
        total = m6 + payload_kg
        com = (m6 * c6 + payload_kg * point) / total

        def shift(mass: float, d: FloatArray) -> FloatArray:
            return mass * (float(d @ d) * np.eye(3) - np.outer(d, d))

        own = (
            np.zeros((3, 3))
            if payload_inertia_kg_m2 is None
            else np.asarray(payload_inertia_kg_m2, dtype=float).reshape(3, 3)
        )
        inertias[-1] = inertias[-1] + shift(m6, c6 - com) + own + shift(payload_kg, point - com)
        masses[-1] = total
        coms[-1] = com
    return masses, coms, inertias


def inverse_dynamics(
    robot: RobotModel,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
    payload_inertia_kg_m2: ArrayLike | None = None,
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
) -> FloatArray:
    """Rigid-body joint torques (links and payload; no drives, friction or balancer).

    Parameters
    ----------
    robot
        The robot model.
    q, qd, qdd
        ``(N, 6)`` joint positions (rad), velocities (rad/s), accelerations (rad/s^2).
    payload_kg, payload_com_m, payload_inertia_kg_m2
        Payload mass, its centre of mass in the flange frame (m) and its inertia about
        that point (3 x 3, kg m^2; ``None``: a point mass).
    gravity_m_s2
        Gravitational acceleration along -z of the robot frame (0 to switch it off).

    Returns
    -------
    numpy.ndarray
        ``(N, 6)`` torques each joint must apply, N m.
    """
    q_arr = as_pose_array(q, robot.n_joints)
    qd_arr = as_pose_array(qd, robot.n_joints)
    qdd_arr = as_pose_array(qdd, robot.n_joints)
    if not q_arr.shape == qd_arr.shape == qdd_arr.shape:
        raise ValueError(
            f"q, qd and qdd must have the same shape, got {q_arr.shape}, {qd_arr.shape}, "
            f"{qdd_arr.shape}"
        )
    if robot.rigid_body is not None:
        com = np.asarray(payload_com_m, dtype=float).reshape(3)
        return robot.rigid_body.inverse_dynamics(
            q_arr,
            qd_arr,
            qdd_arr,
            payload_kg=payload_kg,
            payload_com_m=(float(com[0]), float(com[1]), float(com[2])),
            payload_inertia_kg_m2=(
                None
                if payload_inertia_kg_m2 is None
                else np.asarray(payload_inertia_kg_m2, dtype=float)
            ),
            gravity_m_s2=gravity_m_s2,
        )
    n = q_arr.shape[0]
    masses, coms_local, inertias_local = link_inertials(
        robot, payload_kg, payload_com_m, payload_inertia_kg_m2
    )
    axes = robot.joint_axes
    offsets = robot.joint_origins_m

    rot = np.broadcast_to(np.eye(3), (n, 3, 3))
    pos = np.zeros((n, 3))
    omega = np.zeros((n, 3))
    alpha = np.zeros((n, 3))
    accel = np.zeros((n, 3))
    accel[:, 2] = gravity_m_s2  # base accelerating upwards == gravity acting downwards

    origins = np.empty((N_JOINTS, n, 3))
    z_axes = np.empty((N_JOINTS, n, 3))
    com_arms = np.empty((N_JOINTS, n, 3))
    forces = np.empty((N_JOINTS, n, 3))
    moments = np.empty((N_JOINTS, n, 3))

    for i in range(N_JOINTS):
        r = rot @ offsets[i]
        accel = accel + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
        pos = pos + r
        z = rot @ axes[i]
        rot = rot @ axis_rotations(axes[i], q_arr[:, i])
        spin = z * qd_arr[:, i, None]
        alpha = alpha + z * qdd_arr[:, i, None] + np.cross(omega, spin)
        omega = omega + spin
        c = rot @ coms_local[i]
        accel_com = accel + np.cross(alpha, c) + np.cross(omega, np.cross(omega, c))
        # inertia in the robot frame applied as R (I (R^T v)) to avoid forming R I R^T
        omega_local = np.einsum("nji,nj->ni", rot, omega)
        alpha_local = np.einsum("nji,nj->ni", rot, alpha)
        i_omega = np.einsum("nij,nj->ni", rot, omega_local @ inertias_local[i].T)
        i_alpha = np.einsum("nij,nj->ni", rot, alpha_local @ inertias_local[i].T)
        origins[i] = pos
        z_axes[i] = z
        com_arms[i] = c
        forces[i] = masses[i] * accel_com
        moments[i] = i_alpha + np.cross(omega, i_omega)

    tau = np.empty((n, N_JOINTS))
    force_next = np.zeros((n, 3))
    moment_next = np.zeros((n, 3))
    origin_next = origins[-1]
    for i in reversed(range(N_JOINTS)):
        moment = (
            moments[i]
            + moment_next
            + np.cross(com_arms[i], forces[i])
            + np.cross(origin_next - origins[i], force_next)
        )
        force_next = forces[i] + force_next
        moment_next = moment
        origin_next = origins[i]
        tau[:, i] = np.einsum("ni,ni->n", moment, z_axes[i])
    return tau


def gravity_torques(
    robot: RobotModel,
    q: ArrayLike,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
) -> FloatArray:
    """``(N, n)`` rigid-body torques that hold the arm still at ``q`` (no balancer), N m."""
    q_arr = as_pose_array(q, robot.n_joints)
    zeros = np.zeros_like(q_arr)
    return inverse_dynamics(
        robot,
        q_arr,
        zeros,
        zeros,
        payload_kg=payload_kg,
        payload_com_m=payload_com_m,
        gravity_m_s2=gravity_m_s2,
    )


def counterbalance_torques(robot: RobotModel, q: ArrayLike) -> FloatArray:
    """``(N, 6)`` torques carried by the A2 balancer (zero on the other joints), N m.

    The balancer acts like a spring on A2 whose torque depends on q2 only,
    ``c cos(q2) + s sin(q2)`` with ``(c, s) = robot.counterbalance_a2_coefficients_nm``;
    the drives supply the rest of the gravity torque.
    """
    q_arr = as_pose_array(q, robot.n_joints)
    c, s = robot.counterbalance_a2_coefficients_nm
    out = np.zeros_like(q_arr)
    if c or s:  # a balancer on A2: the built-in 6-axis arms only
        out[:, 1] = c * np.cos(q_arr[:, 1]) + s * np.sin(q_arr[:, 1])
    return out


def friction_torques(robot: RobotModel, qd: ArrayLike) -> FloatArray:
    """``(N, 6)`` joint-side friction torques ``b qd + tau_c tanh(qd / eps)``, N m."""
    qd_arr = as_pose_array(qd, robot.n_joints)
    viscous = np.array([j.viscous_friction_nm_s_per_rad for j in robot.joints])
    coulomb = np.array([j.coulomb_friction_nm for j in robot.joints])
    return viscous * qd_arr + coulomb * np.tanh(qd_arr / COULOMB_SMOOTHING_RAD_S)


def rotor_inertia_torques(robot: RobotModel, qdd: ArrayLike) -> FloatArray:
    """``(N, 6)`` joint-side torques accelerating the motor rotors, ``J_m r^2 qdd``, N m."""
    qdd_arr = as_pose_array(qdd, robot.n_joints)
    reflected = np.array([j.rotor_inertia_kg_m2 * j.gear_ratio**2 for j in robot.joints])
    return reflected * qdd_arr


def drive_torques(
    robot: RobotModel,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    payload_kg: float = 0.0,
    payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
    payload_inertia_kg_m2: ArrayLike | None = None,
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
) -> FloatArray:
    """``(N, 6)`` joint-side torques the motors must supply through their gears, N m.

    rigid-body dynamics + rotor inertia + friction - balancer.
    """
    rigid = inverse_dynamics(
        robot,
        q,
        qd,
        qdd,
        payload_kg=payload_kg,
        payload_com_m=payload_com_m,
        payload_inertia_kg_m2=payload_inertia_kg_m2,
        gravity_m_s2=gravity_m_s2,
    )
    return (
        rigid
        + rotor_inertia_torques(robot, qdd)
        + friction_torques(robot, qd)
        - counterbalance_torques(robot, q)
    )

"""Forward kinematics of the serial chain, vectorised over samples.

The chain is a product of rotations about fixed joint axes: link ``i``'s frame sits at
joint ``i``'s origin, and

    R_i = R_{i-1} @ Rot(u_i, q_i),    p_i = p_{i-1} + R_{i-1} @ o_i,

with ``o_i`` the joint origin in the parent frame and ``u_i`` the joint axis (both from
:class:`~robocell_cli.physics.model.JointSpec`).  At q = 0 every frame is parallel to the
robot frame.  Everything here takes joint angles in radians as an ``(N, 6)`` array (a
single pose ``(6,)`` is accepted and treated as N = 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.model import N_JOINTS, RobotModel

FloatArray = NDArray[np.float64]


def as_pose_array(q: ArrayLike, n_joints: int = N_JOINTS) -> FloatArray:
    """``q`` as a float ``(N, n_joints)`` array (a single pose becomes N = 1).

    Raises
    ------
    ValueError
        If the last dimension is not ``n_joints`` or a value is not finite.
    """
    arr = np.asarray(q, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n_joints:
        raise ValueError(f"joint poses must have shape (N, {n_joints}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("joint poses must be finite")
    return arr


def skew(axis: ArrayLike) -> FloatArray:
    """The 3x3 cross-product matrix of ``axis``."""
    x, y, z = np.asarray(axis, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def axis_rotations(axis: ArrayLike, angles: ArrayLike) -> FloatArray:
    """Rotation matrices about one unit ``axis`` by each of ``angles`` (rad): ``(N, 3, 3)``.

    Rodrigues' formula ``I + sin(a) K + (1 - cos(a)) K^2`` with ``K = skew(axis)``.
    """
    theta = np.asarray(angles, dtype=float).reshape(-1)
    k = skew(axis)
    k2 = k @ k
    return (
        np.eye(3)[None, :, :]
        + np.sin(theta)[:, None, None] * k[None, :, :]
        + (1.0 - np.cos(theta))[:, None, None] * k2[None, :, :]
    )


@dataclass(frozen=True)
class LinkFrames:
    """Poses of the six link frames for N samples, in the robot frame.

    Attributes
    ----------
    rotations
        ``(N, 6, 3, 3)`` rotation of link ``i`` (columns: link axes in the robot frame).
    origins_m
        ``(N, 6, 3)`` origin of link ``i`` (= position of joint ``i``), m.
    tcp_m
        ``(N, 3)`` tool centre point, m.
    """

    rotations: FloatArray
    origins_m: FloatArray
    tcp_m: FloatArray

    @property
    def flange_m(self) -> FloatArray:
        """``(N, 3)`` flange position (origin of link 6), m."""
        return self.origins_m[:, -1, :]


def link_frames(robot: RobotModel, q_rad: ArrayLike) -> LinkFrames:
    """Forward kinematics of every link frame for every sample.

    Parameters
    ----------
    robot
        The robot model.
    q_rad
        ``(N, 6)`` or ``(6,)`` joint angles, rad.

    Returns
    -------
    LinkFrames
        Rotations, origins and the TCP, in the robot frame.
    """
    q = as_pose_array(q_rad)
    n = q.shape[0]
    axes = robot.joint_axes
    offsets = robot.joint_origins_m
    rotations = np.empty((n, N_JOINTS, 3, 3))
    origins = np.empty((n, N_JOINTS, 3))
    rot = np.broadcast_to(np.eye(3), (n, 3, 3))
    pos = np.zeros((n, 3))
    for i in range(N_JOINTS):
        pos = pos + rot @ offsets[i]
        rot = rot @ axis_rotations(axes[i], q[:, i])
        rotations[:, i] = rot
        origins[:, i] = pos
    tcp = origins[:, -1] + rotations[:, -1] @ np.asarray(robot.tool_tcp_m, dtype=float)
    return LinkFrames(rotations=rotations, origins_m=origins, tcp_m=tcp)


def tcp_positions(robot: RobotModel, q_rad: ArrayLike) -> FloatArray:
    """``(N, 3)`` tool centre point positions in the robot frame, m."""
    if robot.rigid_body is not None:
        return robot.rigid_body.tcp_positions(as_pose_array(q_rad, robot.n_joints))
    return link_frames(robot, q_rad).tcp_m


def com_positions(robot: RobotModel, q_rad: ArrayLike) -> FloatArray:
    """``(N, 6, 3)`` link centres of mass in the robot frame, m."""
    frames = link_frames(robot, q_rad)
    coms = np.array([link.com_m for link in robot.links], dtype=float)  # (6, 3)
    return frames.origins_m + np.einsum("nkij,kj->nki", frames.rotations, coms)


@dataclass(frozen=True)
class BasePose:
    """Placement of a robot's base in the cell: position (m) and yaw about +z (deg)."""

    x_m: float = 0.0
    y_m: float = 0.0
    z_m: float = 0.0
    yaw_deg: float = 0.0

    @property
    def rotation(self) -> FloatArray:
        """3x3 rotation of the robot frame in the cell frame."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    @property
    def translation(self) -> FloatArray:
        """Position of the robot frame's origin in the cell frame, m."""
        return np.array([self.x_m, self.y_m, self.z_m])

    def to_cell(self, points_m: ArrayLike) -> FloatArray:
        """Map points (``(..., 3)``) from the robot frame to the cell frame."""
        pts = np.asarray(points_m, dtype=float)
        return pts @ self.rotation.T + self.translation

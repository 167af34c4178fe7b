"""Write a built-in :class:`~robocell_cli.physics.model.RobotModel` as a URDF with STL meshes.

This is test data of our own: the URDF reproduces the built-in model's kinematics and
inertials exactly, so the URDF path (Pinocchio) can be checked against the built-in
dynamics.  The collision meshes are boxes around each body's capsules (their bounding box in
the body's frame), written as binary STL by this module (NumPy and :mod:`struct` only; no
Pinocchio needed).

Layout written under ``directory``::

    <package>/urdf/<model.name>.urdf
    <package>/meshes/base_link.stl, link1.stl, ..., link6.stl

and the meshes are referenced as ``package://<package>/meshes/<link>.stl``.

With ``rotated_origins=True`` every link frame is turned by a fixed rotation ``R_i`` away
from the built-in (all-parallel) frame: the joint origins then carry non-zero ``rpy`` and the
axes, inertials, collision origins and the next joint's origin are expressed in the turned
frames.  The kinematics and dynamics are the same; only the frames' description changes.
"""

from __future__ import annotations

import math
import struct
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
from numpy.typing import NDArray

from robocell_cli.physics.model import Capsule, RobotModel

FloatArray = NDArray[np.float64]

BASE_LINK = "base_link"
TCP_LINK = "tool0"

#: Turned link frames of the ``rotated_origins`` export, as (roll, pitch, yaw) in rad per
#: moving link; arbitrary but away from the rpy singularity (pitch = +-90 deg).
_LINK_FRAME_RPY_RAD: tuple[tuple[float, float, float], ...] = (
    (0.3, -0.2, 0.7),
    (-0.9, 0.4, 0.1),
    (1.2, 0.25, -0.6),
    (0.05, -0.7, 1.9),
    (-2.1, 0.6, 0.35),
    (0.8, 1.1, -1.3),
)


def rpy_to_matrix(rpy_rad: tuple[float, float, float]) -> FloatArray:
    """The URDF rotation ``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` of ``(roll, pitch, yaw)``."""
    roll, pitch, yaw = rpy_rad
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return rz @ ry @ rx


def matrix_to_rpy(rotation: FloatArray) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` of a rotation matrix (inverse of :func:`rpy_to_matrix`).

    Exact away from pitch = +-90 deg, where roll and yaw are not separable.
    """
    r = np.asarray(rotation, dtype=float)
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    roll = math.atan2(r[2, 1], r[2, 2])
    yaw = math.atan2(r[1, 0], r[0, 0])
    return (roll, pitch, yaw)


def box_stl_bytes(lower_m: FloatArray, upper_m: FloatArray) -> bytes:
    """Binary STL of the axis-aligned box ``lower_m``-``upper_m`` (12 outward triangles)."""
    lo = np.asarray(lower_m, dtype=float)
    hi = np.asarray(upper_m, dtype=float)
    corners = np.array(
        [[(hi if (k >> axis) & 1 else lo)[axis] for axis in range(3)] for k in range(8)]
    )
    # corner k has axis a at its upper bound where bit a of k is set; faces as corner cycles
    faces = (
        (0, 2, 6, 4),  # x = lo
        (1, 5, 7, 3),
        (0, 4, 5, 1),
        (2, 3, 7, 6),
        (0, 1, 3, 2),
        (4, 6, 7, 5),
    )
    triangles = []
    for a, b, c, d in faces:
        triangles.append((a, b, c))
        triangles.append((a, c, d))
    chunks = [b"robocell box".ljust(80, b"\0"), struct.pack("<I", len(triangles))]
    centre = 0.5 * (lo + hi)
    for tri in triangles:
        v0, v1, v2 = corners[list(tri)]
        normal = np.cross(v1 - v0, v2 - v0)
        if float(normal @ (v0 - centre)) < 0.0:  # keep every normal pointing outward
            v1, v2 = v2, v1
            normal = -normal
        length = float(np.linalg.norm(normal))
        normal = normal / length if length > 0.0 else normal
        chunks.append(struct.pack("<12fH", *normal, *v0, *v1, *v2, 0))
    return b"".join(chunks)


def capsules_bounding_box(capsules: tuple[Capsule, ...]) -> tuple[FloatArray, FloatArray] | None:
    """Lower and upper corner of the axis-aligned box around ``capsules`` (None if none)."""
    if not capsules:
        return None
    points = np.array([p for cap in capsules for p in (cap.start_m, cap.end_m)], dtype=float)
    radii = np.repeat([cap.radius_m for cap in capsules], 2)[:, None]
    return (points - radii).min(axis=0), (points + radii).max(axis=0)


def _num(value: float) -> str:
    # repr keeps every bit of a float, so the URDF reproduces the model exactly
    return repr(float(value)) if value != 0.0 else "0"


def _vec(values: FloatArray | tuple[float, ...]) -> str:
    return " ".join(_num(v) for v in values)


def _origin(xyz: FloatArray, rotation: FloatArray) -> str:
    rpy = matrix_to_rpy(rotation)
    if np.allclose(rotation, np.eye(3), rtol=0.0, atol=0.0):
        rpy = (0.0, 0.0, 0.0)
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>'


def _geometry_xml(mesh_uri: str, rotation_in_link: FloatArray) -> str:
    # the STL's vertices are in the built-in (parallel) frame; turn them into the link frame
    origin = _origin(np.zeros(3), rotation_in_link)
    mesh = f"<geometry><mesh filename={quoteattr(mesh_uri)}/></geometry>"
    return f"    <visual>{origin}{mesh}</visual>\n    <collision>{origin}{mesh}</collision>\n"


def write_urdf(
    model: RobotModel,
    directory: Path,
    *,
    package: str = "robocell_test_robot",
    rotated_origins: bool = False,
) -> Path:
    """Write ``model`` as ``directory/<package>/urdf/<model.name>.urdf`` with STL box meshes.

    Parameters
    ----------
    model
        The built-in robot model (six revolute joints A1..A6).
    directory
        Where the package directory is created (it may exist).
    package
        ROS package name: the meshes are ``package://<package>/meshes/<link>.stl``.
    rotated_origins
        Describe the same robot with every link frame turned by a fixed rotation (non-zero
        ``rpy`` on the joint origins), to exercise rotated frames in the URDF reader.

    Returns
    -------
    pathlib.Path
        The URDF file.

    Notes
    -----
    Links: ``base_link`` (fixed; the base capsules' box; no inertial since the base is not
    part of the dynamics), ``link1`` ... ``link6`` (the model's inertials; ``link6`` carries
    the tool capsules' box) and ``tool0`` fixed at ``model.tool_tcp_m`` on the flange, its
    axes parallel to the built-in flange frame.  Joint limits: ``position_limits_deg`` and
    ``max_speed_deg_s`` converted to rad; no effort limit is known, so none is written
    (``effort="0"``).
    """
    root = Path(directory) / package
    (root / "urdf").mkdir(parents=True, exist_ok=True)
    (root / "meshes").mkdir(parents=True, exist_ok=True)

    n_links = len(model.links)
    # rotation of each URDF link frame relative to the built-in link frame (index 0: base)
    turns = [np.eye(3)]
    for i in range(n_links):
        turns.append(rpy_to_matrix(_LINK_FRAME_RPY_RAD[i]) if rotated_origins else np.eye(3))

    body_capsules: list[tuple[str, tuple[Capsule, ...]]] = [(BASE_LINK, model.base_capsules)]
    for k, link in enumerate(model.links):
        capsules = link.capsules + (model.tool_capsules if k == n_links - 1 else ())
        body_capsules.append((link.name, capsules))

    lines = ['<?xml version="1.0"?>', f"<robot name={quoteattr(model.name)}>"]
    for k, (link_name, capsules) in enumerate(body_capsules):
        lines.append(f"  <link name={quoteattr(link_name)}>")
        turn = turns[k]
        if k > 0:
            spec = model.links[k - 1]
            ixx, iyy, izz, ixy, ixz, iyz = spec.inertia_kg_m2
            inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
            turned = turn.T @ inertia @ turn
            com = turn.T @ np.asarray(spec.com_m, dtype=float)
            lines.append(
                "    <inertial>"
                f'<origin xyz="{_vec(com)}" rpy="0 0 0"/>'
                f'<mass value="{_num(spec.mass_kg)}"/>'
                f'<inertia ixx="{_num(turned[0, 0])}" ixy="{_num(turned[0, 1])}" '
                f'ixz="{_num(turned[0, 2])}" iyy="{_num(turned[1, 1])}" '
                f'iyz="{_num(turned[1, 2])}" izz="{_num(turned[2, 2])}"/>'
                "</inertial>"
            )
        box = capsules_bounding_box(capsules)
        if box is not None:
            (root / "meshes" / f"{link_name}.stl").write_bytes(box_stl_bytes(*box))
            lines.append(
                _geometry_xml(f"package://{package}/meshes/{link_name}.stl", turn.T).rstrip("\n")
            )
        lines.append("  </link>")
    lines.append(f"  <link name={quoteattr(TCP_LINK)}/>")

    parent = BASE_LINK
    for i, joint in enumerate(model.joints):
        child = model.links[i].name
        xyz = turns[i].T @ np.asarray(joint.origin_m, dtype=float)
        axis = turns[i + 1].T @ np.asarray(joint.axis, dtype=float)
        axis = axis / np.linalg.norm(axis)
        lower, upper = (math.radians(v) for v in joint.position_limits_deg)
        lines.append(
            f'  <joint name={quoteattr(joint.name)} type="revolute">'
            f"<parent link={quoteattr(parent)}/><child link={quoteattr(child)}/>"
            f"{_origin(xyz, turns[i].T @ turns[i + 1])}"
            f'<axis xyz="{_vec(axis)}"/>'
            f'<limit lower="{_num(lower)}" upper="{_num(upper)}" effort="0" '
            f'velocity="{_num(math.radians(joint.max_speed_deg_s))}"/>'
            "</joint>"
        )
        parent = child
    tcp = turns[-1].T @ np.asarray(model.tool_tcp_m, dtype=float)
    lines.append(
        f'  <joint name={quoteattr(TCP_LINK + "_joint")} type="fixed">'
        f"<parent link={quoteattr(parent)}/><child link={quoteattr(TCP_LINK)}/>"
        f"{_origin(tcp, turns[-1].T)}</joint>"
    )
    lines.append("</robot>")
    urdf_file = root / "urdf" / f"{model.name}.urdf"
    urdf_file.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return urdf_file

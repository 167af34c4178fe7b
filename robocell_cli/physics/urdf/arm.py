"""A robot arm from a URDF: rigid-body dynamics, kinematics and collision geometry.

:func:`load_arm` reads a URDF with Pinocchio (dynamics, kinematics) and its collision
meshes with coal, and returns a :class:`UrdfArm` whose methods work on ``(N, n)`` arrays of
joint values like the built-in model's functions (:mod:`robocell_cli.physics.dynamics`,
:mod:`robocell_cli.physics.kinematics`).

Conventions
-----------
* Everything is in the robot frame: the frame of the URDF's root link, gravity along its -z.
* Joint values in controller order (``UrdfArm.joint_names``): rad for revolute and
  continuous joints, m for prismatic ones (the ``_rad`` names then mean m).
* Joints of the URDF that are not actuated are locked at 0.
* The TCP is a URDF frame plus an offset in that frame; a payload hangs at the TCP.
* Collision meshes are replaced by their convex hulls (``collision="hulls"``, computed once
  with qhull through coal) unless the exact meshes are asked for.

Before Pinocchio sees the file, every ``<collision>`` mesh is resolved here
(``package://name/...`` through the ``packages`` mapping, relative paths against the URDF's
directory) and checked to exist, so a missing mesh is reported with the link, the URI and
the resolved path rather than as a parser message.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.kinematics import axis_rotations
from robocell_cli.physics.model import STANDARD_GRAVITY_M_S2
from robocell_cli.physics.urdf import UrdfError, require
from robocell_cli.physics.urdf.mass import LinkInertial, MassModel, apply_mass_model, read_inertial
from robocell_cli.physics.urdf_outline import UrdfOutlineError, resolve_uri

FloatArray = NDArray[np.float64]

_ACTUATED_TYPES = ("revolute", "continuous", "prismatic")

#: From this many samples on, the NumPy forward kinematics beat Pinocchio's per sample.
_NUMPY_KINEMATICS_MIN_SAMPLES = 16


# ---------------------------------------------------------------------------------------
# reading the XML
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _UrdfJoint:
    name: str
    kind: str
    parent: str
    child: str
    element: ET.Element


@dataclass(frozen=True)
class _ChainJoint:
    """One joint of the reduced model for the NumPy forward kinematics."""

    parent: int  # parent joint id (0: the root frame)
    placement: FloatArray  # 4x4 joint frame at q = 0 in the parent joint's frame
    axis: FloatArray  # unit axis in the joint frame
    revolute: bool  # else prismatic
    column: int  # index of its value in controller order


def _parse(urdf_file: Path) -> ET.Element:
    try:
        root = ET.parse(urdf_file).getroot()
    except FileNotFoundError:
        raise UrdfError(f"{urdf_file}: no such URDF file") from None
    except ET.ParseError as exc:
        raise UrdfError(f"{urdf_file}: not valid XML: {exc}") from None
    if root.tag != "robot":
        raise UrdfError(f"{urdf_file}: the root element is <{root.tag}>, not <robot>")
    return root


def _link_reference(joint: ET.Element, tag: str) -> str:
    element = joint.find(tag)
    return "" if element is None else element.get("link", "")


def resolve_mesh_uri(uri: str, urdf_file: Path, packages: Mapping[str, Path]) -> Path:
    """The file a URDF mesh URI refers to (:func:`~robocell_cli.physics.urdf_outline.resolve_uri`,
    the one rule; the cell format checks meshes with it too).

    Raises
    ------
    UrdfError
        If the URI names a package that is not in ``packages``, or another scheme.
    """
    try:
        return resolve_uri(uri, urdf_file, packages)
    except UrdfOutlineError as exc:
        raise UrdfError(f"{urdf_file}: {exc}") from None


def _resolve_collision_meshes(
    links: Mapping[str, ET.Element], urdf_file: Path, packages: Mapping[str, Path]
) -> None:
    """Replace every collision mesh URI by its absolute path, checking the file exists."""
    for link_name, link in links.items():
        for mesh in link.findall("collision/geometry/mesh"):
            uri = mesh.get("filename", "")
            path = resolve_mesh_uri(uri, urdf_file, packages)
            if not path.is_file():
                raise UrdfError(
                    f"{urdf_file}: link {link_name!r}: collision mesh {uri!r} not found "
                    f"(resolved to {path})"
                )
            mesh.set("filename", str(path.resolve()))
    # visual meshes are not loaded; drop them so Pinocchio never looks for them
    for link in links.values():
        for visual in link.findall("visual"):
            link.remove(visual)


def _descendants(link: str, joints: Sequence[_UrdfJoint]) -> list[str]:
    children: dict[str, list[str]] = {}
    for joint in joints:
        children.setdefault(joint.parent, []).append(joint.child)
    found: list[str] = []
    stack = [link]
    while stack:
        current = stack.pop()
        found.append(current)
        stack.extend(reversed(children.get(current, [])))
    return found


def _limits(joint: _UrdfJoint, urdf_file: Path) -> tuple[float, float, float, float]:
    """(lower, upper, velocity, effort) of a joint; inf / nan where the URDF gives none."""
    limit = joint.element.find("limit")

    def value(key: str) -> float | None:
        text = None if limit is None else limit.get(key)
        if text is None:
            return None
        try:
            return float(text)
        except ValueError:
            raise UrdfError(
                f"{urdf_file}: joint {joint.name!r}: limit {key}={text!r} is not a number"
            ) from None

    lower, upper = value("lower"), value("upper")
    if joint.kind == "continuous" or lower is None or upper is None or lower >= upper:
        lower, upper = -math.inf, math.inf
    velocity, effort = value("velocity"), value("effort")
    return (
        lower,
        upper,
        velocity if velocity else math.nan,
        effort if effort else math.nan,
    )


# ---------------------------------------------------------------------------------------
# the arm
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class UrdfArm:
    """A URDF arm loaded by :func:`load_arm` (read-only; hashable by identity).

    Attributes
    ----------
    name
        The URDF's robot name.
    urdf_file
        The URDF file.
    joint_names
        The actuated joints in controller order.
    position_limits_rad
        ``(n, 2)`` lower and upper limits from the URDF (continuous: -inf, inf).
    velocity_limits_rad_s
        ``(n,)`` the URDF's ``velocity`` limits (nan where absent or 0).
    effort_limits_nm
        ``(n,)`` the URDF's ``effort`` limits (nan where absent or 0).
    link_masses_kg
        Mass of every URDF link with an inertial (after the mass model), kg.
    moving_mass_kg
        Mass of everything the actuated joints move, kg.
    mass_source
        Where the masses come from: ``URDF inertials`` or ``data sheet: ... kg moving``.
    moving_link_inertials
        Inertial of each moving link (None: the link has none), after the mass model.
    links_with_geometry
        Links that have a visual or collision element in the URDF.
    tcp_frame
        The URDF frame the TCP is attached to.
    tcp_offset_m
        TCP position in that frame, m.
    collision
        ``hulls`` (convex hulls of the meshes) or ``meshes`` (exact meshes).
    geometry_names
        Name of each collision geometry (Pinocchio's: ``<link>_<k>``).
    geometry_links
        The URDF link of each collision geometry.
    collision_geometries
        coal geometry of each collision geometry (hull or mesh, as ``collision`` says).
    mesh_geometries
        The exact geometries (meshes as BVH models, primitives as they are).
    self_collision_pairs
        Geometry index pairs checked for self collision (see :func:`load_arm`).
    """

    name: str
    urdf_file: Path
    joint_names: tuple[str, ...]
    position_limits_rad: FloatArray
    velocity_limits_rad_s: FloatArray
    effort_limits_nm: FloatArray
    link_masses_kg: dict[str, float]
    moving_mass_kg: float
    mass_source: str
    moving_link_inertials: dict[str, LinkInertial | None]
    links_with_geometry: frozenset[str]
    tcp_frame: str
    tcp_offset_m: tuple[float, float, float]
    collision: Literal["hulls", "meshes"]
    geometry_names: tuple[str, ...]
    geometry_links: tuple[str, ...]
    collision_geometries: tuple[Any, ...] = field(repr=False)
    mesh_geometries: tuple[Any, ...] = field(repr=False)
    self_collision_pairs: tuple[tuple[int, int], ...]
    _model: Any = field(repr=False)
    _data: Any = field(repr=False)
    _geometry_model: Any = field(repr=False)
    _geometry_data: Any = field(repr=False)
    _q_index: tuple[int, ...] = field(repr=False)  # first configuration index per joint
    _q_size: tuple[int, ...] = field(repr=False)  # 1, or 2 for a continuous joint (cos, sin)
    _v_index: tuple[int, ...] = field(repr=False)
    _chain: tuple[_ChainJoint, ...] | None = field(repr=False)  # None: Pinocchio's kinematics
    _geometry_local: FloatArray = field(repr=False)  # (G, 4, 4) in their parent joint frames
    _geometry_joints: tuple[int, ...] = field(repr=False)
    _tcp_joint: int = field(repr=False)
    _tcp_placement: Any = field(repr=False)  # pinocchio.SE3 of the TCP in its joint's frame
    _payload_models: dict[tuple[float, ...], tuple[Any, Any]] = field(
        default_factory=dict, repr=False
    )

    @property
    def n_joints(self) -> int:
        """Number of actuated joints."""
        return len(self.joint_names)

    # -- configurations ------------------------------------------------------------------
    def _poses(self, q: ArrayLike, what: str = "q_rad") -> FloatArray:
        arr = np.asarray(q, dtype=float)
        if arr.ndim == 1:
            arr = arr[None, :]
        if arr.ndim != 2 or arr.shape[1] != self.n_joints:
            raise ValueError(f"{what} must have shape (N, {self.n_joints}), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{what} must be finite")
        return arr

    def _configurations(self, q_rad: FloatArray) -> FloatArray:
        """``(N, nq)`` Pinocchio configurations (continuous joints as cos, sin)."""
        config = np.zeros((q_rad.shape[0], self._model.nq))
        for k, (index, size) in enumerate(zip(self._q_index, self._q_size, strict=True)):
            if size == 1:
                config[:, index] = q_rad[:, k]
            else:
                config[:, index] = np.cos(q_rad[:, k])
                config[:, index + 1] = np.sin(q_rad[:, k])
        return config

    def _tangent(self, values: FloatArray) -> FloatArray:
        """``(N, nv)`` velocity-space vectors from controller-order ``(N, n)`` values."""
        out = np.zeros((values.shape[0], self._model.nv))
        out[:, list(self._v_index)] = values
        return out

    # -- dynamics -------------------------------------------------------------------------
    def _payload_model(
        self,
        payload_kg: float,
        payload_com_m: ArrayLike,
        payload_inertia_kg_m2: ArrayLike | None,
    ) -> tuple[Any, Any]:
        """The model (and its data) with the payload attached at the TCP; cached."""
        if payload_kg < 0.0:
            raise ValueError(f"payload_kg must be >= 0, got {payload_kg}")
        com = np.asarray(payload_com_m, dtype=float).reshape(3)
        own = (
            np.zeros((3, 3))
            if payload_inertia_kg_m2 is None
            else np.asarray(payload_inertia_kg_m2, dtype=float).reshape(3, 3)
        )
        if payload_kg == 0.0 and not own.any():
            return self._model, self._data
        key = (payload_kg, *com, *own.reshape(-1))
        cached = self._payload_models.get(key)
        if cached is None:
            pin, _ = require()
            model = self._model.copy()
            payload = pin.Inertia(payload_kg, com, own)
            model.inertias[self._tcp_joint] = model.inertias[
                self._tcp_joint
            ] + self._tcp_placement.act(payload)
            cached = (model, model.createData())
            self._payload_models[key] = cached
        return cached

    def inverse_dynamics(
        self,
        q_rad: ArrayLike,
        qd_rad_s: ArrayLike,
        qdd_rad_s2: ArrayLike,
        *,
        payload_kg: float = 0.0,
        payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
        payload_inertia_kg_m2: ArrayLike | None = None,
        gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
    ) -> FloatArray:
        """Rigid-body joint torques (links and payload; no drives or friction), RNEA.

        Parameters
        ----------
        q_rad, qd_rad_s, qdd_rad_s2
            ``(N, n)`` joint positions, velocities and accelerations, controller order.
        payload_kg, payload_com_m, payload_inertia_kg_m2
            Payload mass, its centre of mass in the TCP frame (m) and its inertia about
            that point in TCP axes (3 x 3, kg m^2; ``None``: a point mass).
        gravity_m_s2
            Gravitational acceleration along -z of the robot frame (0 switches it off).

        Returns
        -------
        numpy.ndarray
            ``(N, n)`` joint torques (N m; N for prismatic joints).
        """
        pin, _ = require()
        q = self._poses(q_rad)
        qd = self._poses(qd_rad_s, "qd_rad_s")
        qdd = self._poses(qdd_rad_s2, "qdd_rad_s2")
        if not q.shape == qd.shape == qdd.shape:
            raise ValueError(
                f"q, qd and qdd must have the same shape, got {q.shape}, {qd.shape}, {qdd.shape}"
            )
        model, data = self._payload_model(payload_kg, payload_com_m, payload_inertia_kg_m2)
        model.gravity.linear = np.array([0.0, 0.0, -gravity_m_s2])
        config = self._configurations(q)
        velocity = self._tangent(qd)
        acceleration = self._tangent(qdd)
        tau = np.empty((q.shape[0], model.nv))
        for k in range(q.shape[0]):
            tau[k] = pin.rnea(model, data, config[k], velocity[k], acceleration[k])
        return tau[:, list(self._v_index)]

    def gravity_torques(
        self,
        q_rad: ArrayLike,
        *,
        payload_kg: float = 0.0,
        payload_com_m: ArrayLike = (0.0, 0.0, 0.0),
        gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
    ) -> FloatArray:
        """``(N, n)`` torques that hold the arm still at ``q_rad``, N m."""
        q = self._poses(q_rad)
        zeros = np.zeros_like(q)
        return self.inverse_dynamics(
            q,
            zeros,
            zeros,
            payload_kg=payload_kg,
            payload_com_m=payload_com_m,
            gravity_m_s2=gravity_m_s2,
        )

    # -- kinematics -----------------------------------------------------------------------
    def joint_transforms(self, q_rad: ArrayLike) -> FloatArray:
        """``(N, J, 4, 4)`` placements of the model's joint frames in the robot frame.

        Index 0 is the root frame; ``J - 1`` is the number of actuated joints (Pinocchio's
        joint order).  Computed with NumPy for all samples at once (revolute and prismatic
        joints; Pinocchio's kinematics per sample otherwise, and for a few samples, where
        NumPy's per-call overhead dominates).
        """
        q = self._poses(q_rad)
        if self._chain is None or q.shape[0] < _NUMPY_KINEMATICS_MIN_SAMPLES:
            return self._pinocchio_joint_transforms(q)
        n_samples = q.shape[0]
        frames = np.empty((n_samples, len(self._chain) + 1, 4, 4))
        frames[:, 0] = np.eye(4)
        for j, joint in enumerate(self._chain, start=1):
            motion = np.zeros((n_samples, 4, 4))
            motion[:, 3, 3] = 1.0
            if joint.revolute:
                motion[:, :3, :3] = axis_rotations(joint.axis, q[:, joint.column])
            else:
                motion[:, :3, :3] = np.eye(3)
                motion[:, :3, 3] = joint.axis * q[:, joint.column, None]
            frames[:, j] = frames[:, joint.parent] @ joint.placement @ motion
        return frames

    def _pinocchio_joint_transforms(self, q: FloatArray) -> FloatArray:
        pin, _ = require()
        config = self._configurations(q)
        frames = np.empty((q.shape[0], self._model.njoints, 4, 4))
        for k in range(q.shape[0]):
            pin.forwardKinematics(self._model, self._data, config[k])
            for j in range(self._model.njoints):
                frames[k, j] = self._data.oMi[j].homogeneous
        return frames

    def tcp_positions(self, q_rad: ArrayLike) -> FloatArray:
        """``(N, 3)`` TCP positions in the robot (URDF root) frame, m."""
        frames = self.joint_transforms(q_rad)[:, self._tcp_joint]
        offset = np.asarray(self._tcp_placement.translation, dtype=float)
        return np.asarray(frames[:, :3, :3] @ offset + frames[:, :3, 3])

    def geometry_placements(self, q_rad: ArrayLike) -> FloatArray:
        """``(N, G, 4, 4)`` transforms of the collision geometries in the robot frame."""
        frames = self.joint_transforms(q_rad)[:, list(self._geometry_joints)]
        return np.asarray(frames @ self._geometry_local)


# ---------------------------------------------------------------------------------------
# loading
# ---------------------------------------------------------------------------------------


@contextmanager
def _native_stderr_captured() -> Iterator[list[str]]:
    """Collect what native code (urdfdom, assimp) writes to file descriptor 2 meanwhile.

    The list is filled when the block ends.  urdfdom reports the reason a URDF does not
    parse only there; Pinocchio's exception just says the model is invalid.
    """
    captured: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield captured
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            captured.append(sink.read().decode("utf-8", errors="replace"))


def _build(pin: Any, xml: str, urdf_file: Path, *, geometry: bool) -> tuple[Any, Any]:
    """Pinocchio model (and collision geometry model) of a URDF text, or a UrdfError."""
    failure: Exception | None = None
    model = geometry_model = None
    with _native_stderr_captured() as native_log:
        try:
            model = pin.buildModelFromXML(xml)
            if geometry:
                geometry_model = pin.buildGeomFromUrdfString(model, xml, pin.GeometryType.COLLISION)
        except Exception as exc:  # Pinocchio raises ValueError or RuntimeError
            failure = exc
    if failure is not None:
        details = [
            line.strip().removeprefix("Error:").strip()
            for line in "".join(native_log).splitlines()
            if line.strip() and not line.strip().startswith("at line")
        ]
        reason = f" ({'; '.join(details)})" if details else ""
        raise UrdfError(f"{urdf_file}: Pinocchio could not read the URDF: {failure}{reason}")
    return model, geometry_model


def _numpy_chain(
    pin: Any, model: Any, actuated_names: Sequence[str]
) -> tuple[_ChainJoint, ...] | None:
    """The reduced model's joints for :meth:`UrdfArm.joint_transforms` (None: a joint that is
    neither a revolute nor a prismatic joint about a fixed axis, e.g. a helical one)."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    chain = []
    for j in range(1, model.njoints):
        if model.joints[j].nv != 1:
            return None
        # the motion subspace, (linear, angular); constant for revolute and prismatic joints
        subspace = np.asarray(data.joints[j].S, dtype=float).reshape(6)
        linear, angular = subspace[:3], subspace[3:]
        revolute = bool(np.allclose(linear, 0.0, atol=1e-12))
        if not revolute and not np.allclose(angular, 0.0, atol=1e-12):
            return None
        axis = angular if revolute else linear
        chain.append(
            _ChainJoint(
                parent=int(model.parents[j]),
                placement=_read_only(model.jointPlacements[j].homogeneous),
                axis=_read_only(axis / np.linalg.norm(axis)),
                revolute=revolute,
                column=list(actuated_names).index(str(model.names[j])),
            )
        )
    return tuple(chain)


def _read_only(values: FloatArray) -> FloatArray:
    out = np.array(values, dtype=float)
    out.setflags(write=False)
    return out


def convex_hull(geometry: Any) -> Any:
    """The convex hull (a coal ``Convex``) of a mesh (BVH model); other geometries as given.

    The hull is computed once (qhull) and kept on the mesh object (``geometry.convex``).
    """
    _, coal = require()
    if not isinstance(geometry, coal.BVHModelBase):
        return geometry
    if geometry.convex is None:
        try:
            geometry.buildConvexHull(False, "Qt")
        except Exception:  # coal built without qhull: the vertices as a convex set
            geometry.buildConvexRepresentation(False)
    return geometry.convex


def _select_joints(
    model: Any, joints: Sequence[str] | None, urdf_joints: Mapping[str, _UrdfJoint], urdf: Path
) -> list[int]:
    """Pinocchio joint ids of the actuated joints, in controller order."""
    movable = [
        name for name in list(model.names)[1:] if model.joints[model.getJointId(name)].nv == 1
    ]
    if joints is None:
        return [model.getJointId(name) for name in movable]
    unknown = [name for name in joints if name not in movable]
    if unknown:
        raise UrdfError(
            f"{urdf}: joints not among the URDF's movable joints: {', '.join(unknown)}; "
            f"the URDF's joints: {', '.join(movable) or '(none)'}"
            + (
                f" (fixed: {', '.join(n for n, j in urdf_joints.items() if j.kind == 'fixed')})"
                if any(j.kind == "fixed" for j in urdf_joints.values())
                else ""
            )
        )
    if len(set(joints)) != len(joints):
        raise UrdfError(f"{urdf}: a joint is listed twice in {list(joints)}")
    return [model.getJointId(name) for name in joints]


def _self_collision_pairs(
    model: Any, geometry_model: Any, geometries: Sequence[Any], placements: FloatArray
) -> tuple[tuple[int, int], ...]:
    """Geometry pairs that can collide: other bodies, not adjacent, apart at q = 0."""
    _, coal = require()
    request = coal.CollisionRequest()
    pairs: list[tuple[int, int]] = []
    objects = geometry_model.geometryObjects
    for i in range(len(geometries)):
        for j in range(i + 1, len(geometries)):
            body_i, body_j = objects[i].parentJoint, objects[j].parentJoint
            if (
                body_i == body_j
                or model.parents[body_i] == body_j
                or model.parents[body_j] == body_i
            ):
                continue
            result = coal.CollisionResult()
            touching = coal.collide(
                geometries[i],
                coal.Transform3s(placements[i, :3, :3], placements[i, :3, 3]),
                geometries[j],
                coal.Transform3s(placements[j, :3, :3], placements[j, :3, 3]),
                request,
                result,
            )
            if not touching:
                pairs.append((i, j))
    return tuple(pairs)


def load_arm(
    urdf_file: Path,
    *,
    packages: Mapping[str, Path] | None = None,
    joints: Sequence[str] | None = None,
    tcp_frame: str | None = None,
    tcp_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    collision: Literal["hulls", "meshes"] = "hulls",
    mass: MassModel | None = None,
) -> UrdfArm:
    """Load a robot arm from a URDF file.

    Parameters
    ----------
    urdf_file
        The URDF.
    packages
        ROS package name -> its directory, for ``package://name/...`` mesh URIs (relative
        mesh paths resolve against the URDF's directory).
    joints
        The actuated joints in controller order (default: every revolute, continuous and
        prismatic joint, in the model's depth-first order).  The others are locked at 0.
    tcp_frame
        URDF link or frame the TCP is fixed to (default: the last link of the chain, i.e.
        the model's last body frame).
    tcp_offset_m
        TCP position in ``tcp_frame``, m.
    collision
        ``"hulls"``: every collision mesh replaced by its convex hull (fast); primitives
        (box, cylinder, sphere) kept.  ``"meshes"``: the exact meshes (slower).
    mass
        How link masses are taken (default ``MassModel()``: the URDF's inertials).

    Returns
    -------
    UrdfArm
        The arm.  Its ``self_collision_pairs`` are the geometry pairs not excluded by the
        usual "disabled collisions" rules of an SRDF generator: two geometries of the same
        rigid body (links welded by fixed or locked joints count as one), of adjacent
        bodies (one body's joint is the parent of the other's), and pairs already in
        contact at q = 0.

    Raises
    ------
    UrdfError
        The file does not parse; a collision mesh is missing or names an unknown package;
        a joint or the TCP frame is not in the URDF; the mass model does not fit.
    UrdfUnavailable
        Pinocchio or coal is not installed.
    """
    if collision not in ("hulls", "meshes"):
        raise ValueError(f"collision must be 'hulls' or 'meshes', got {collision!r}")
    pin, _ = require()
    urdf_file = Path(urdf_file)
    packages = dict(packages or {})
    mass_model = mass or MassModel()
    root = _parse(urdf_file)
    links = {link.get("name", ""): link for link in root.findall("link")}
    urdf_joints = {
        j.get("name", ""): _UrdfJoint(
            name=j.get("name", ""),
            kind=j.get("type", ""),
            parent=_link_reference(j, "parent"),
            child=_link_reference(j, "child"),
            element=j,
        )
        for j in root.findall("joint")
    }
    links_with_geometry = frozenset(
        name
        for name, link in links.items()
        if link.find("collision") is not None or link.find("visual") is not None
    )
    _resolve_collision_meshes(links, urdf_file, packages)

    full_model, _ = _build(pin, ET.tostring(root, encoding="unicode"), urdf_file, geometry=False)
    actuated = _select_joints(full_model, joints, urdf_joints, urdf_file)
    actuated_names = [str(full_model.names[j]) for j in actuated]
    for name in actuated_names:
        if urdf_joints[name].kind not in _ACTUATED_TYPES:
            raise UrdfError(
                f"{urdf_file}: joint {name!r} is of type {urdf_joints[name].kind!r}; "
                f"actuated joints must be {', '.join(_ACTUATED_TYPES)}"
            )

    # masses: rescale in the XML, then build the final model from it
    joint_list = list(urdf_joints.values())
    moving: list[str] = []
    for name in actuated_names:
        for link_name in _descendants(urdf_joints[name].child, joint_list):
            if link_name not in moving and link_name in links:
                moving.append(link_name)
    apply_mass_model(mass_model, links, moving, urdf_file, links_with_geometry)
    full_model, full_geometry = _build(
        pin, ET.tostring(root, encoding="unicode"), urdf_file, geometry=True
    )
    locked = [
        j for j in range(1, full_model.njoints) if str(full_model.names[j]) not in actuated_names
    ]
    if locked:
        model, geometry_model = pin.buildReducedModel(
            full_model, full_geometry, locked, pin.neutral(full_model)
        )
    else:
        model, geometry_model = full_model, full_geometry
    model.gravity.linear = np.array([0.0, 0.0, -STANDARD_GRAVITY_M_S2])

    joint_ids = [model.getJointId(name) for name in actuated_names]
    q_index = tuple(int(model.joints[j].idx_q) for j in joint_ids)
    q_size = tuple(int(model.joints[j].nq) for j in joint_ids)
    v_index = tuple(int(model.joints[j].idx_v) for j in joint_ids)

    chain = _numpy_chain(pin, model, actuated_names)

    frame_names = [str(frame.name) for frame in model.frames]
    if tcp_frame is None:
        bodies = [f for f in model.frames if f.type == pin.FrameType.BODY]
        tcp_frame = str(bodies[-1].name)
    if not model.existFrame(tcp_frame):
        raise UrdfError(
            f"{urdf_file}: TCP frame {tcp_frame!r} is not in the URDF; its frames: "
            f"{', '.join(frame_names)}"
        )
    frame = model.frames[model.getFrameId(tcp_frame)]
    tcp_placement = frame.placement * pin.SE3(np.eye(3), np.asarray(tcp_offset_m, dtype=float))

    limits = np.array([_limits(urdf_joints[name], urdf_file) for name in actuated_names])
    limits = limits.reshape(len(actuated_names), 4)
    position_limits, velocity_limits, effort_limits = (
        _read_only(limits[:, :2]),
        _read_only(limits[:, 2]),
        _read_only(limits[:, 3]),
    )
    link_masses = {}
    moving_inertials: dict[str, LinkInertial | None] = {}
    for name, link in links.items():
        inertial = read_inertial(link, urdf_file)
        if inertial is not None:
            link_masses[name] = inertial.mass_kg
        if name in moving:
            moving_inertials[name] = inertial

    objects = list(geometry_model.geometryObjects)
    mesh_geometries = tuple(obj.geometry for obj in objects)
    collision_geometries = (
        tuple(convex_hull(geometry) for geometry in mesh_geometries)
        if collision == "hulls"
        else mesh_geometries
    )
    for geometry in collision_geometries:
        geometry.computeLocalAABB()

    arm = UrdfArm(
        name=str(root.get("name", urdf_file.stem)),
        urdf_file=urdf_file,
        joint_names=tuple(actuated_names),
        position_limits_rad=position_limits,
        velocity_limits_rad_s=velocity_limits,
        effort_limits_nm=effort_limits,
        link_masses_kg=link_masses,
        moving_mass_kg=float(sum(model.inertias[j].mass for j in range(1, model.njoints))),
        mass_source=mass_model.source,
        moving_link_inertials=moving_inertials,
        links_with_geometry=links_with_geometry,
        tcp_frame=tcp_frame,
        tcp_offset_m=(float(tcp_offset_m[0]), float(tcp_offset_m[1]), float(tcp_offset_m[2])),
        collision=collision,
        geometry_names=tuple(str(obj.name) for obj in objects),
        geometry_links=tuple(str(model.frames[obj.parentFrame].name) for obj in objects),
        collision_geometries=collision_geometries,
        mesh_geometries=mesh_geometries,
        self_collision_pairs=(),
        _model=model,
        _data=model.createData(),
        _geometry_model=geometry_model,
        _geometry_data=pin.GeometryData(geometry_model),
        _q_index=q_index,
        _q_size=q_size,
        _v_index=v_index,
        _chain=chain,
        _geometry_local=_read_only(
            np.array([obj.placement.homogeneous for obj in objects], dtype=float).reshape(-1, 4, 4)
        ),
        _geometry_joints=tuple(int(obj.parentJoint) for obj in objects),
        _tcp_joint=int(frame.parentJoint),
        _tcp_placement=tcp_placement,
    )
    at_zero = arm.geometry_placements(np.zeros(arm.n_joints))[0]
    pairs = _self_collision_pairs(model, geometry_model, collision_geometries, at_zero)
    object.__setattr__(arm, "self_collision_pairs", pairs)
    return arm

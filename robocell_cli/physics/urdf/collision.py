"""Collision checks with coal over sampled poses: URDF arms, capsule robots and obstacles.

A :class:`CollisionBody` is one placed robot: its collision geometries and, for ``(N, n)``
joint poses, their ``(N, G, 4, 4)`` placements in the cell frame.  :class:`UrdfBody` wraps a
:class:`~robocell_cli.physics.urdf.arm.UrdfArm` at a base transform; :class:`CapsuleBody`
wraps the built-in capsule robots (:func:`robocell_cli.physics.collision.robot_capsules`)
as ``coal.Capsule`` geometries, so both kinds of robot can be checked against each other.

Every check runs in three stages, since most samples are far apart: an axis-aligned
bounding-box test of every geometry pair (NumPy, all samples at once), ``coal.collide``
with the clearance as security margin on the pairs whose boxes come closer than the
clearance, and ``coal.distance`` only on the pairs ``collide`` reports in contact.  The
result per sample is the smallest such surface distance, ``+inf`` where no pair is closer
than the clearance, so ``distance < clearance_m`` marks a contact.

Distances are signed for convex geometries (hulls, primitives, capsules): a penetration is
negative.  coal cannot measure how deep two meshes (BVH models) interpenetrate; there the
distance of their convex hulls, which is <= 0 whenever the meshes touch, is reported.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.collision import PlacedRobot, robot_capsules
from robocell_cli.physics.kinematics import BasePose
from robocell_cli.physics.urdf import UrdfError, require
from robocell_cli.physics.urdf.arm import UrdfArm, convex_hull
from robocell_cli.physics.urdf.export import rpy_to_matrix

FloatArray = NDArray[np.float64]
CapsuleFunction = Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]

_SEGMENT_EPS_M = 1e-12


# ---------------------------------------------------------------------------------------
# obstacles
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Obstacle:
    """A fixed obstacle in the cell.

    Attributes
    ----------
    name
        Obstacle name.
    geometry
        ``"box"`` or ``"mesh"``.
    size_m
        Full extents (x, y, z) of a box, m.
    mesh_file
        STL, DAE or OBJ file of a mesh obstacle (its convex hull is used), in m.
    pose
        (x, y, z, roll, pitch, yaw) of the obstacle's frame in the cell frame, m and rad
        (URDF convention: ``Rz(yaw) Ry(pitch) Rx(roll)``); a box is centred on it.
    """

    name: str
    geometry: Literal["box", "mesh"]
    size_m: tuple[float, float, float] | None = None
    mesh_file: Path | None = None
    pose: tuple[float, float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    @property
    def transform(self) -> FloatArray:
        """4x4 placement of the obstacle in the cell frame."""
        x, y, z, roll, pitch, yaw = self.pose
        out = np.eye(4)
        out[:3, :3] = rpy_to_matrix((roll, pitch, yaw))
        out[:3, 3] = (x, y, z)
        return out


def load_obstacle_geometry(obstacle: Obstacle) -> Any:
    """The coal geometry of an obstacle: a ``coal.Box``, or the convex hull of its mesh.

    Raises
    ------
    UrdfError
        If the mesh file is missing or cannot be read, or a box has no positive size.
    """
    _, coal = require()
    if obstacle.geometry == "box":
        size = obstacle.size_m
        if size is None or not all(math.isfinite(s) and s > 0.0 for s in size):
            raise UrdfError(f"obstacle {obstacle.name!r}: a box needs size_m > 0, got {size}")
        return coal.Box(float(size[0]), float(size[1]), float(size[2]))
    if obstacle.geometry != "mesh":
        raise UrdfError(
            f"obstacle {obstacle.name!r}: geometry must be 'box' or 'mesh', "
            f"got {obstacle.geometry!r}"
        )
    path = obstacle.mesh_file
    if path is None or not Path(path).is_file():
        raise UrdfError(f"obstacle {obstacle.name!r}: mesh file {path} not found")
    try:
        mesh = coal.MeshLoader().load(str(path), np.ones(3))
        return convex_hull(mesh)
    except Exception as exc:  # coal raises RuntimeError/ValueError from assimp
        raise UrdfError(f"obstacle {obstacle.name!r}: cannot read mesh {path}: {exc}") from None


# ---------------------------------------------------------------------------------------
# bodies
# ---------------------------------------------------------------------------------------


class CollisionBody(Protocol):
    """One placed robot for the coal checks."""

    @property
    def geometry_names(self) -> tuple[str, ...]:
        """Name of each geometry."""
        ...

    @property
    def geometries(self) -> tuple[Any, ...]:
        """coal geometries the checks use."""
        ...

    @property
    def exact_geometries(self) -> tuple[Any, ...]:
        """The exact geometries (meshes where the body has them; else ``geometries``)."""
        ...

    @property
    def hull_geometries(self) -> tuple[Any, ...]:
        """Convex geometries (hulls of meshes) for signed distances."""
        ...

    def placements(self, q_rad: ArrayLike) -> FloatArray:
        """``(N, G, 4, 4)`` placements of the geometries in the cell frame."""
        ...


def base_transform(base: BasePose) -> FloatArray:
    """4x4 placement of a robot frame in the cell frame from a :class:`BasePose`."""
    out = np.eye(4)
    out[:3, :3] = base.rotation
    out[:3, 3] = base.translation
    return out


def _hulls(geometries: Sequence[Any]) -> tuple[Any, ...]:
    return tuple(convex_hull(geometry) for geometry in geometries)


@dataclass(frozen=True, eq=False)
class UrdfBody:
    """A URDF arm placed in the cell by a 4x4 transform of its root frame.

    Attributes
    ----------
    arm
        The arm.
    base_transform_4x4
        Placement of the arm's root frame in the cell frame (default: identity).
    """

    arm: UrdfArm
    base_transform_4x4: FloatArray = field(default_factory=lambda: np.eye(4))

    @classmethod
    def placed(cls, arm: UrdfArm, base: BasePose) -> UrdfBody:
        """The arm at a :class:`BasePose` (x, y, z, yaw)."""
        return cls(arm, base_transform(base))

    @property
    def geometry_names(self) -> tuple[str, ...]:
        """The arm's collision geometry names."""
        return self.arm.geometry_names

    @property
    def geometries(self) -> tuple[Any, ...]:
        """The arm's collision geometries (hulls or meshes, as loaded)."""
        return self.arm.collision_geometries

    @property
    def exact_geometries(self) -> tuple[Any, ...]:
        """The arm's exact meshes and primitives."""
        return self.arm.mesh_geometries

    @cached_property
    def hull_geometries(self) -> tuple[Any, ...]:
        """Convex hulls of the arm's meshes (primitives as they are)."""
        return _hulls(self.arm.mesh_geometries)

    def placements(self, q_rad: ArrayLike) -> FloatArray:
        """``(N, G, 4, 4)`` cell-frame placements of the arm's geometries."""
        local = self.arm.geometry_placements(q_rad)
        return np.asarray(np.einsum("ij,ngjk->ngik", self.base_transform_4x4, local))


class CapsuleBody:
    """A built-in capsule robot as coal capsules.

    Parameters
    ----------
    capsules_fn
        ``(N, n) q_rad -> (starts (N, C, 3), ends (N, C, 3), radii (C,))`` in the cell
        frame, like :func:`robocell_cli.physics.collision.robot_capsules`.
    n_joints
        Number of joints (to evaluate the segment lengths at q = 0; they are rigid).
    """

    def __init__(self, capsules_fn: CapsuleFunction, n_joints: int = 6) -> None:
        _, coal = require()
        self._capsules_fn = capsules_fn
        starts, ends, radii = capsules_fn(np.zeros((1, n_joints)))
        lengths = np.linalg.norm(ends[0] - starts[0], axis=-1)
        # coal.Capsule(radius, length): a capsule along z, centred, 2 halfLength = length
        self._geometries = tuple(
            coal.Capsule(float(r), float(length)) for r, length in zip(radii, lengths, strict=True)
        )
        for geometry in self._geometries:
            geometry.computeLocalAABB()
        self._names = tuple(f"capsule_{k}" for k in range(len(self._geometries)))

    @classmethod
    def of(cls, robot: PlacedRobot) -> CapsuleBody:
        """The capsules of a placed built-in robot."""
        return cls(lambda q: robot_capsules(robot, q), len(robot.model.joints))

    @property
    def geometry_names(self) -> tuple[str, ...]:
        """``capsule_0`` ... in the order of ``robot_capsules``."""
        return self._names

    @property
    def geometries(self) -> tuple[Any, ...]:
        """The coal capsules."""
        return self._geometries

    @property
    def exact_geometries(self) -> tuple[Any, ...]:
        """The coal capsules (they are exact)."""
        return self._geometries

    @property
    def hull_geometries(self) -> tuple[Any, ...]:
        """The coal capsules (they are convex)."""
        return self._geometries

    def placements(self, q_rad: ArrayLike) -> FloatArray:
        """``(N, C, 4, 4)``: each capsule's midpoint, its z axis along the segment."""
        starts, ends, _ = self._capsules_fn(np.asarray(q_rad, dtype=float))
        direction = ends - starts
        length = np.linalg.norm(direction, axis=-1, keepdims=True)
        z = np.where(length > _SEGMENT_EPS_M, direction / np.maximum(length, 1e-300), 0.0)
        z[..., 2] = np.where(length[..., 0] > _SEGMENT_EPS_M, z[..., 2], 1.0)
        # any unit vector not parallel to z gives the x axis
        helper = np.zeros_like(z)
        use_x = np.abs(z[..., 0]) < 0.9
        helper[..., 0] = use_x
        helper[..., 1] = ~use_x
        x = np.cross(helper, z)
        x /= np.linalg.norm(x, axis=-1, keepdims=True)
        y = np.cross(z, x)
        out = np.zeros((*starts.shape[:2], 4, 4))
        out[..., :3, 0] = x
        out[..., :3, 1] = y
        out[..., :3, 2] = z
        out[..., :3, 3] = 0.5 * (starts + ends)
        out[..., 3, 3] = 1.0
        return out


# ---------------------------------------------------------------------------------------
# the checks
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Side:
    """Geometries of one side of a check with their placements and world AABBs."""

    geometries: tuple[Any, ...]
    exact: tuple[Any, ...]
    hulls: tuple[Any, ...]
    placements: FloatArray  # (N, G, 4, 4)

    @cached_property
    def boxes(self) -> tuple[FloatArray, FloatArray]:
        """World AABB ``(lower (N, G, 3), upper (N, G, 3))`` of every geometry."""
        lower = np.array([g.aabb_local.min_ for g in self.geometries], dtype=float)
        upper = np.array([g.aabb_local.max_ for g in self.geometries], dtype=float)
        centre, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
        rot = self.placements[..., :3, :3]
        world_centre = np.einsum("ngij,gj->ngi", rot, centre) + self.placements[..., :3, 3]
        world_half = np.einsum("ngij,gj->ngi", np.abs(rot), half)
        return world_centre - world_half, world_centre + world_half


def _side(body: CollisionBody, q_rad: ArrayLike) -> _Side:
    return _Side(
        body.geometries, body.exact_geometries, body.hull_geometries, body.placements(q_rad)
    )


@lru_cache(maxsize=256)
def _obstacle_geometry(obstacle: Obstacle) -> Any:
    # loaded (and its hull computed) once per obstacle, not once per check
    geometry = load_obstacle_geometry(obstacle)
    geometry.computeLocalAABB()
    return geometry


def _obstacle_side(obstacles: Sequence[Obstacle], n_samples: int) -> _Side:
    geometries = tuple(_obstacle_geometry(ob) for ob in obstacles)
    transforms = np.array([ob.transform for ob in obstacles], dtype=float).reshape(-1, 4, 4)
    placements = np.broadcast_to(transforms, (n_samples, *transforms.shape))
    return _Side(geometries, geometries, geometries, placements)


def _closest(
    a: _Side,
    b: _Side,
    pairs: NDArray[np.int_],
    clearance_m: float,
    confirm_with_meshes: bool,
) -> tuple[FloatArray, NDArray[np.int_]]:
    """Per sample, the smallest distance of ``pairs`` below the clearance (+inf: none) and
    the index into ``pairs`` of the pair that has it (-1: none)."""
    _, coal = require()
    n_samples = a.placements.shape[0]
    distances = np.full(n_samples, np.inf)
    which = np.full(n_samples, -1, dtype=int)
    if pairs.size == 0 or n_samples == 0:
        return distances, which
    lower_a, upper_a = a.boxes
    lower_b, upper_b = b.boxes
    ia, ib = pairs[:, 0], pairs[:, 1]
    near = np.all(
        (lower_a[:, ia] - clearance_m <= upper_b[:, ib])
        & (lower_b[:, ib] - clearance_m <= upper_a[:, ia]),
        axis=-1,
    )  # (N, P)
    request = coal.CollisionRequest()
    request.security_margin = clearance_m
    distance_request = coal.DistanceRequest()

    def transform(side: _Side, sample: int, index: int) -> Any:
        placement = side.placements[sample, index]
        return coal.Transform3s(placement[:3, :3], placement[:3, 3])

    def measure(geometry_a: Any, t_a: Any, geometry_b: Any, t_b: Any) -> float:
        return float(
            coal.distance(geometry_a, t_a, geometry_b, t_b, distance_request, coal.DistanceResult())
        )

    for sample, p in zip(*np.nonzero(near), strict=True):
        i, j = int(ia[p]), int(ib[p])
        t_a, t_b = transform(a, sample, i), transform(b, sample, j)
        if not coal.collide(
            a.geometries[i], t_a, b.geometries[j], t_b, request, coal.CollisionResult()
        ):
            continue
        geometry_a, geometry_b = a.geometries[i], b.geometries[j]
        if confirm_with_meshes and (a.exact[i] is not geometry_a or b.exact[j] is not geometry_b):
            geometry_a, geometry_b = a.exact[i], b.exact[j]
            exact_result = coal.CollisionResult()
            if not coal.collide(geometry_a, t_a, geometry_b, t_b, request, exact_result):
                continue  # the hulls touch, the meshes do not
        distance = measure(geometry_a, t_a, geometry_b, t_b)
        meshes = isinstance(geometry_a, coal.BVHModelBase) or isinstance(
            geometry_b, coal.BVHModelBase
        )
        if distance <= 0.0 and meshes:  # a mesh pair measures no depth: take the hulls'
            distance = min(distance, measure(a.hulls[i], t_a, b.hulls[j], t_b))
        if distance < clearance_m and distance < distances[sample]:
            distances[sample] = distance
            which[sample] = p
    return distances, which


def _all_pairs(count_a: int, count_b: int) -> NDArray[np.int_]:
    grid = np.indices((count_a, count_b)).reshape(2, -1).T
    return np.asarray(grid, dtype=int)


def _pose_count(q_rad: ArrayLike) -> int:
    arr = np.asarray(q_rad, dtype=float)
    return 1 if arr.ndim == 1 else int(arr.shape[0])


def pair_distances(
    body_a: CollisionBody,
    q_a_rad: ArrayLike,
    body_b: CollisionBody,
    q_b_rad: ArrayLike,
    *,
    clearance_m: float = 0.0,
    confirm_with_meshes: bool = False,
) -> FloatArray:
    """``(N,)`` smallest surface distance between two bodies where below the clearance.

    Parameters
    ----------
    body_a, body_b
        The two placed robots.
    q_a_rad, q_b_rad
        ``(N, n_a)`` and ``(N, n_b)`` joint poses at the same N sample times.
    clearance_m
        Safety margin, m.
    confirm_with_meshes
        Re-check a hull contact with the exact meshes (of a URDF arm) and drop it if the
        meshes are apart by the clearance.

    Returns
    -------
    numpy.ndarray
        The distance (negative: penetration) where some geometry pair is closer than
        ``clearance_m``, ``+inf`` elsewhere.
    """
    if _pose_count(q_a_rad) != _pose_count(q_b_rad):
        raise ValueError(
            f"both bodies need poses at the same samples, got {_pose_count(q_a_rad)} and "
            f"{_pose_count(q_b_rad)}"
        )
    a, b = _side(body_a, q_a_rad), _side(body_b, q_b_rad)
    pairs = _all_pairs(len(a.geometries), len(b.geometries))
    return _closest(a, b, pairs, clearance_m, confirm_with_meshes)[0]


def obstacle_distances(
    body: CollisionBody,
    q_rad: ArrayLike,
    obstacles: Sequence[Obstacle],
    *,
    clearance_m: float = 0.0,
    confirm_with_meshes: bool = False,
) -> tuple[FloatArray, NDArray[np.int_]]:
    """Smallest distance from a body to any obstacle, where below the clearance.

    Parameters
    ----------
    body
        The placed robot.
    q_rad
        ``(N, n)`` joint poses.
    obstacles
        The obstacles; each one's geometry is loaded once and cached (by the obstacle's
        value, so a mesh file changed on disk is not reread).
    clearance_m, confirm_with_meshes
        As in :func:`pair_distances`.

    Returns
    -------
    tuple
        ``(N,)`` distances (``+inf`` where no obstacle is closer than ``clearance_m``) and
        ``(N,)`` index of the obstacle at that distance (-1 where none).
    """
    a = _side(body, q_rad)
    b = _obstacle_side(obstacles, a.placements.shape[0])
    pairs = _all_pairs(len(a.geometries), len(b.geometries))
    distances, which = _closest(a, b, pairs, clearance_m, confirm_with_meshes)
    obstacle = np.where(which >= 0, pairs[np.maximum(which, 0), 1], -1)
    return distances, np.asarray(obstacle, dtype=int)


def self_distances(
    body: UrdfBody,
    q_rad: ArrayLike,
    *,
    clearance_m: float = 0.0,
    confirm_with_meshes: bool = False,
) -> FloatArray:
    """``(N,)`` smallest distance of the arm's ``self_collision_pairs`` below the clearance.

    ``+inf`` where no pair is closer than ``clearance_m``.
    """
    side = _side(body, q_rad)
    pairs = np.asarray(body.arm.self_collision_pairs, dtype=int).reshape(-1, 2)
    return _closest(side, side, pairs, clearance_m, confirm_with_meshes)[0]

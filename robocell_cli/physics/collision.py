"""Inter-robot collision checking with capsules, over a time-sampled cycle.

Every robot body (fixed base, the six links, the tool) is a set of capsules: a segment
swept by a ball.  Two capsules are apart by ``|c_a - c_b| - r_a - r_b`` with ``c_a, c_b``
the closest points of their segments, computed for all samples and capsule pairs at once
(:func:`segment_distances`, the clamped closest-point method of Ericson, *Real-Time
Collision Detection*, 5.1.9).

:func:`check_collisions` takes, per robot, its placement, its joint poses at common
sample times and a label per sample (e.g. ``(vertex, phase)``), and returns every contact
between two different robots (surface distance below the clearance margin), merged over
consecutive samples that carry the same pair of labels into intervals; an interval that
runs over the end of the cycle into its start is merged across the wrap.  Self-collision
is not checked.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.kinematics import BasePose, as_pose_array, link_frames
from robocell_cli.physics.model import RobotModel

FloatArray = NDArray[np.float64]

#: A contact needs a distance below ``clearance - CONTACT_TOLERANCE_M``: capsules that
#: touch exactly (distance 0 up to rounding) do not collide at clearance 0.
CONTACT_TOLERANCE_M = 1e-9

_EPS = 1e-12


def segment_distances(p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike) -> FloatArray:
    """Distances between segments ``p0-p1`` and ``q0-q1`` (arrays ``(..., 3)``, broadcast).

    Degenerate segments (points) are handled.

    Returns
    -------
    numpy.ndarray
        Distances, shape of the broadcast leading dimensions.
    """
    a0 = np.asarray(p0, dtype=float)
    b0 = np.asarray(q0, dtype=float)
    d1 = np.asarray(p1, dtype=float) - a0
    d2 = np.asarray(q1, dtype=float) - b0
    r = a0 - b0
    a = np.einsum("...i,...i->...", d1, d1)
    e = np.einsum("...i,...i->...", d2, d2)
    f = np.einsum("...i,...i->...", d2, r)
    c = np.einsum("...i,...i->...", d1, r)
    b = np.einsum("...i,...i->...", d1, d2)
    a, e, f, c, b = np.broadcast_arrays(a, e, f, c, b)
    seg1_point = a <= _EPS
    seg2_point = e <= _EPS
    safe_a = np.where(seg1_point, 1.0, a)
    safe_e = np.where(seg2_point, 1.0, e)
    denom = a * e - b * b
    general = ~seg1_point & ~seg2_point
    s = np.where(
        general & (denom > _EPS * np.maximum(a * e, _EPS)),
        np.clip((b * f - c * e) / np.where(denom > 0.0, denom, 1.0), 0.0, 1.0),
        0.0,
    )
    t = (b * s + f) / safe_e
    # t outside [0, 1]: clamp it and recompute s for the clamped end
    s = np.where(general & (t < 0.0), np.clip(-c / safe_a, 0.0, 1.0), s)
    s = np.where(general & (t > 1.0), np.clip((b - c) / safe_a, 0.0, 1.0), s)
    t = np.clip(t, 0.0, 1.0)
    # degenerate cases
    s = np.where(seg1_point, 0.0, s)
    t = np.where(seg1_point & ~seg2_point, np.clip(f / safe_e, 0.0, 1.0), t)
    s = np.where(~seg1_point & seg2_point, np.clip(-c / safe_a, 0.0, 1.0), s)
    t = np.where(seg2_point, 0.0, t)
    closest1 = a0 + d1 * s[..., None]
    closest2 = b0 + d2 * t[..., None]
    return np.asarray(np.linalg.norm(closest1 - closest2, axis=-1))


@dataclass(frozen=True)
class PlacedRobot:
    """A robot model placed in the cell.

    Attributes
    ----------
    name
        Robot name in the cell.
    model
        Its model.
    base
        Base pose in the cell frame.
    """

    name: str
    model: RobotModel
    base: BasePose = field(default_factory=BasePose)


def robot_capsules(
    robot: PlacedRobot, q_rad: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Capsules of a placed robot in the cell frame for N poses.

    Parameters
    ----------
    robot
        The placed robot.
    q_rad
        ``(N, 6)`` joint angles, rad.

    Returns
    -------
    tuple
        ``starts (N, C, 3)``, ``ends (N, C, 3)``, ``radii (C,)``: the base, link and tool
        capsules in that order.
    """
    q = as_pose_array(q_rad)
    n = q.shape[0]
    model = robot.model
    frames = link_frames(model, q)
    starts: list[FloatArray] = []
    ends: list[FloatArray] = []
    radii: list[float] = []
    for cap in model.base_capsules:
        starts.append(np.broadcast_to(np.asarray(cap.start_m, dtype=float), (n, 3)))
        ends.append(np.broadcast_to(np.asarray(cap.end_m, dtype=float), (n, 3)))
        radii.append(cap.radius_m)
    bodies = [(k, link.capsules) for k, link in enumerate(model.links)]
    bodies.append((len(model.links) - 1, model.tool_capsules))
    for k, capsules in bodies:
        rot = frames.rotations[:, k]
        origin = frames.origins_m[:, k]
        for cap in capsules:
            starts.append(origin + rot @ np.asarray(cap.start_m, dtype=float))
            ends.append(origin + rot @ np.asarray(cap.end_m, dtype=float))
            radii.append(cap.radius_m)
    start_arr = robot.base.to_cell(np.stack(starts, axis=1))
    end_arr = robot.base.to_cell(np.stack(ends, axis=1))
    return start_arr, end_arr, np.asarray(radii, dtype=float)


def robot_distances(
    first: PlacedRobot, q_first_rad: ArrayLike, second: PlacedRobot, q_second_rad: ArrayLike
) -> FloatArray:
    """``(N,)`` smallest surface distance between two placed robots at N paired poses, m."""
    s1, e1, r1 = robot_capsules(first, q_first_rad)
    s2, e2, r2 = robot_capsules(second, q_second_rad)
    dist = segment_distances(
        s1[:, :, None, :], e1[:, :, None, :], s2[:, None, :, :], e2[:, None, :, :]
    )
    surface = dist - r1[None, :, None] - r2[None, None, :]
    return np.asarray(surface.reshape(surface.shape[0], -1).min(axis=1))


@dataclass(frozen=True)
class RobotTimeline:
    """A placed robot's joint poses over the sample times of one cycle.

    Attributes
    ----------
    robot
        The placed robot.
    joints_deg
        ``(T, 6)`` poses at the sample times (deg), or a function of the ``(T,)`` times
        returning them.
    labels
        One label per sample time (e.g. ``(vertex, phase)``); reported with contacts.
    """

    robot: PlacedRobot
    joints_deg: Any
    labels: Sequence[Hashable]

    def poses_rad(self, times_s: FloatArray) -> FloatArray:
        """``(T, n)`` poses in rad at ``times_s``."""
        source = self.joints_deg
        values = source(times_s) if callable(source) else source
        q = as_pose_array(values, self.robot.model.n_joints)
        if q.shape[0] != times_s.shape[0]:
            raise ValueError(
                f"robot {self.robot.name!r}: {q.shape[0]} poses for {times_s.shape[0]} sample times"
            )
        return np.radians(q)


@dataclass(frozen=True)
class Contact:
    """Two robots closer than the clearance over ``[t_start, t_end]`` (sample times, s).

    ``t_end`` may exceed the cycle time when the contact wraps around the cycle's end
    (it then continues from time 0 up to ``t_end - cycle_time``).

    Attributes
    ----------
    robot_a, robot_b
        Robot names (in the order given to :func:`check_collisions`).
    label_a, label_b
        Their labels during the contact.
    t_start, t_end
        First and last sample time in contact.
    min_distance_m
        Smallest surface distance during the contact (negative: penetration).
    """

    robot_a: str
    robot_b: str
    label_a: Hashable
    label_b: Hashable
    t_start: float
    t_end: float
    min_distance_m: float

    def as_tuple(self) -> tuple[Hashable, Hashable, float, float]:
        """``(label_a, label_b, t_start, t_end)``."""
        return (self.label_a, self.label_b, self.t_start, self.t_end)


def contact_runs(
    flags: NDArray[np.bool_], keys: Sequence[tuple[Hashable, Hashable]]
) -> list[tuple[int, int]]:
    """Maximal runs ``[i, j]`` of consecutive True flags with equal keys."""
    runs: list[tuple[int, int]] = []
    start: int | None = None
    for i, flag in enumerate(flags):
        if start is not None and (not flag or keys[i] != keys[start]):
            runs.append((start, i - 1))
            start = None
        if flag and start is None:
            start = i
    if start is not None:
        runs.append((start, len(flags) - 1))
    return runs


def check_collisions(
    timelines: Sequence[RobotTimeline],
    times_s: ArrayLike,
    *,
    cycle_time_s: float,
    clearance_m: float = 0.0,
    distance: Callable[[PlacedRobot, FloatArray, PlacedRobot, FloatArray], FloatArray]
    | None = None,
) -> list[Contact]:
    """Contacts between different robots over one sampled cycle.

    Parameters
    ----------
    timelines
        Per robot: placement, poses at ``times_s`` and a label per sample.
    times_s
        ``(T,)`` increasing sample times within ``[0, cycle_time_s)``.
    cycle_time_s
        Cycle length; a contact in progress at the last sample that also holds (with the
        same labels) at the first one is merged across the wrap.
    clearance_m
        Safety margin: robots closer than this are in contact (default 0: only
        interpenetration counts).
    distance
        Surface distances of two placed robots at paired poses (default
        :func:`robot_distances`, the capsules; :class:`robocell_cli.physics.scene.Scene`
        gives coal's).

    Returns
    -------
    list of Contact
        Sorted by start time, then robot names.

    Raises
    ------
    ValueError
        On duplicate robot names, mismatched lengths, unsorted times or times outside the
        cycle.
    """
    times = np.asarray(times_s, dtype=float).reshape(-1)
    if times.size == 0:
        return []
    if not cycle_time_s > 0.0:
        raise ValueError(f"cycle_time_s must be > 0, got {cycle_time_s}")
    if np.any(np.diff(times) <= 0.0):
        raise ValueError("sample times must be strictly increasing")
    if times[0] < 0.0 or times[-1] >= cycle_time_s:
        raise ValueError(f"sample times must lie within [0, {cycle_time_s}) s")
    names = [tl.robot.name for tl in timelines]
    if len(set(names)) != len(names):
        raise ValueError(f"robot names must be unique, got {names}")
    poses = []
    for tl in timelines:
        if len(tl.labels) != times.size:
            raise ValueError(
                f"robot {tl.robot.name!r}: {len(tl.labels)} labels for {times.size} samples"
            )
        poses.append(tl.poses_rad(times))
    threshold = clearance_m - CONTACT_TOLERANCE_M
    measure = robot_distances if distance is None else distance
    contacts: list[Contact] = []
    for i in range(len(timelines)):
        for j in range(i + 1, len(timelines)):
            a, b = timelines[i], timelines[j]
            gap = measure(a.robot, poses[i], b.robot, poses[j])
            flags = gap < threshold
            if not np.any(flags):
                continue
            keys = [(la, lb) for la, lb in zip(a.labels, b.labels, strict=True)]
            runs = contact_runs(flags, keys)
            wraps = (
                len(runs) > 1
                and runs[0][0] == 0
                and runs[-1][1] == times.size - 1
                and keys[0] == keys[-1]
            )
            merged: list[tuple[float, float, float, tuple[Hashable, Hashable]]] = []
            for start, stop in runs:
                merged.append(
                    (
                        float(times[start]),
                        float(times[stop]),
                        float(gap[start : stop + 1].min()),
                        keys[start],
                    )
                )
            if wraps:
                first, last = merged[0], merged[-1]
                merged = [
                    *merged[1:-1],
                    (last[0], first[1] + cycle_time_s, min(first[2], last[2]), last[3]),
                ]
            for t_start, t_end, d_min, key in merged:
                label_a, label_b = key
                contacts.append(
                    Contact(a.robot.name, b.robot.name, label_a, label_b, t_start, t_end, d_min)
                )
    contacts.sort(key=lambda c: (c.t_start, c.robot_a, c.robot_b))
    return contacts

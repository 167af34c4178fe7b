"""Synchronised joint-space (PTP) motion through via points, with blends at coarse points.

Model (see ``docs/physics.md`` for the derivation)
--------------------------------------------------
A movement starts at rest at a start pose and visits via points, each ``fine`` (stop
exactly there) or ``coarse`` (pass nearby without stopping).  The points are split at
fine points into *chains* that start and end at rest.

Inside a chain with points ``w_0 .. w_n``, segment ``k`` (``w_{k-1} -> w_k``) has the
constant joint velocity ``v_k = (w_k - w_{k-1}) / T_k``: all axes are synchronised and the
segment time is set by the leading axis at the speed limit,
``T_k = max_i |w_k,i - w_{k-1},i| / (p * vmax_i)`` with ``p`` the joint-speed limit as a
fraction.  At every point ``k`` the velocity changes from ``v_k`` to ``v_{k+1}``
(``v_0 = v_{n+1} = 0``) in a *blend* of duration ``Tb_k`` centred on the time at which the
straight segments meet there.  In the blend every joint's velocity follows the same
normalised smooth step ``s(tau)``:

* ``trapezoidal``: ``s(tau) = tau`` (constant acceleration, a parabolic blend);
* ``jerk_limited``: trapezoidal acceleration with ramps over a share ``rho`` of the blend
  on each side (constant jerk in the ramps), ``rho`` chosen to make the blend shortest.

``Tb_k`` is the shortest time in which every joint makes its velocity change within its
acceleration (and jerk) limit.  The plan is made at 100 %; a lower joint-speed limit
(program override) ``p`` time-scales it as a controller does: velocities x ``p``,
accelerations x ``p**2``, jerks x ``p**3``, every time / ``p`` (:func:`override_time_scale`).
A rest-to-rest single segment thus gives the usual trapezoidal (or jerk-limited
"S") profile with duration ``L / v + v / a``.  Because ``s`` is point-symmetric the blend
meets both straight segments tangentially; a coarse point is missed by at most
``|v_{k+1} - v_k| * Tb_k / 8`` per joint.  Where blends on both ends of a segment would
overlap, the segment is slowed down (its ``T_k`` increased) until they fit.

The whole motion is ``q(t) = q_start + sum_k dv_k * I_k(t)`` with ``I_k`` the integral of
blend ``k``'s step, so sampling is one vectorised expression over (samples x blends).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robocell_cli.physics.model import N_JOINTS, RobotModel

FloatArray = NDArray[np.float64]
Zone = Literal["fine", "coarse"]
ProfileKind = Literal["trapezoidal", "jerk_limited"]
PROFILES: tuple[ProfileKind, ...] = ("trapezoidal", "jerk_limited")

#: Offset (s) of the samples placed on either side of a breakpoint for integration.
BREAKPOINT_OFFSET_S = 1e-9

#: Tolerance (deg) on joint position limits when validating via points.
LIMIT_TOLERANCE_DEG = 1e-9


@dataclass(frozen=True)
class ViaPoint:
    """A point of a movement: joint positions (deg) and how to approach them.

    Attributes
    ----------
    joints_deg
        The six joint positions, deg.
    zone
        ``fine``: stop exactly at the point; ``coarse``: blend past it without stopping.
    """

    joints_deg: tuple[float, ...]
    zone: Zone = "fine"

    def __post_init__(self) -> None:
        # accept any sequence of numbers; store a tuple of floats (hashable)
        object.__setattr__(self, "joints_deg", tuple(float(v) for v in self.joints_deg))
        if not self.joints_deg:
            raise ValueError(
                f"a via point needs joint positions ({N_JOINTS} for a built-in arm), got none"
            )
        if not all(math.isfinite(v) for v in self.joints_deg):
            raise ValueError(f"via point joint positions must be finite: {self.joints_deg}")
        if self.zone not in ("fine", "coarse"):
            raise ValueError(f"zone must be 'fine' or 'coarse', got {self.zone!r}")


def as_via_points(points: Sequence[ViaPoint | Sequence[float]]) -> tuple[ViaPoint, ...]:
    """Normalise points: a plain sequence of six numbers is a ``fine`` point."""
    out: list[ViaPoint] = []
    for k, p in enumerate(points):
        if isinstance(p, ViaPoint):
            out.append(p)
            continue
        try:
            values = tuple(float(v) for v in p)
        except (TypeError, ValueError):
            raise ValueError(f"via point {k}: expected ViaPoint or 6 numbers, got {p!r}") from None
        out.append(ViaPoint(values))
    return tuple(out)


# ---------------------------------------------------------------------------------------
# the normalised blend shape
# ---------------------------------------------------------------------------------------


def _half_shape(
    u: FloatArray, rho: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Shape functions for ``u`` in [0, 1/2] (distance from the nearer blend end).

    Returns (g, s, S, g') with g the normalised acceleration (integral 1 over the blend),
    s its integral (velocity step), S the integral of s, g' the normalised jerk.
    """
    h = 1.0 / (1.0 - rho)
    safe_rho = np.where(rho > 0.0, rho, 1.0)
    in_ramp = u < rho
    g = np.where(in_ramp, h * u / safe_rho, h)
    s = np.where(in_ramp, h * u**2 / (2.0 * safe_rho), h * (u - rho / 2.0))
    big_s = np.where(
        in_ramp,
        h * u**3 / (6.0 * safe_rho),
        h * rho**2 / 6.0 + h * (u**2 - rho * u) / 2.0,
    )
    dg = np.where(in_ramp, h / safe_rho, 0.0)
    return g, s, big_s, dg


def blend_shape(
    tau: ArrayLike, rho: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Normalised blend shape at ``tau`` in [0, 1] with ramp share ``rho`` in [0, 1/2].

    Returns
    -------
    tuple
        ``(g, s, S, dg)``: acceleration shape (integral 1), velocity step (0 -> 1), its
        integral (``S(1) = 1/2``) and the jerk shape, each broadcast to ``tau``'s shape.
    """
    t = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    r = np.broadcast_to(np.asarray(rho, dtype=float), t.shape)
    first_half = t <= 0.5
    u = np.where(first_half, t, 1.0 - t)
    g, s, big_s, dg = _half_shape(u, r)
    s_full = np.where(first_half, s, 1.0 - s)
    big_s_full = np.where(first_half, big_s, t - 0.5 + big_s)
    dg_full = np.where(first_half, dg, -dg)
    return g, s_full, big_s_full, dg_full


def _blend_time(
    dv: FloatArray, accel: FloatArray, jerk: FloatArray, profile: ProfileKind
) -> tuple[float, float]:
    """Shortest blend for the velocity change ``dv`` (per joint): (duration, rho).

    For a shape with ramp share rho the peak acceleration is ``|dv| h / Tb`` and the peak
    jerk ``|dv| h / (rho Tb^2)`` with ``h = 1 / (1 - rho)``; the leading joint sets
    ``A = max |dv|/a`` and ``B = max |dv|/j``, and ``rho = B / (A^2 + B)`` (capped at 1/2)
    makes both limits active at once, which minimises ``Tb``.
    """
    a_term = float(np.max(np.abs(dv) / accel))
    if a_term == 0.0:
        return 0.0, 0.0
    if profile == "trapezoidal":
        return a_term, 0.0
    b_term = float(np.max(np.abs(dv) / jerk))
    rho = min(0.5, b_term / (a_term**2 + b_term))
    duration = max(a_term / (1.0 - rho), math.sqrt(b_term / (rho * (1.0 - rho))))
    return duration, rho


# ---------------------------------------------------------------------------------------
# the trajectory
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrajectorySample:
    """Joint positions (rad), velocities (rad/s), accelerations (rad/s^2) and jerks
    (rad/s^3) at N times: each ``(N, 6)``."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    jerk: FloatArray


@dataclass(frozen=True)
class Trajectory:
    """A planned synchronised joint motion (immutable; sample it with :meth:`sample`).

    Attributes
    ----------
    start_q_rad
        ``(6,)`` start pose.
    end_q_rad
        ``(6,)`` end pose (the last via point).
    blend_starts_s, blend_durations_s
        ``(K,)`` start and duration of each velocity blend.
    blend_velocity_changes
        ``(K, 6)`` velocity change of each blend, rad/s.
    blend_ramp_shares
        ``(K,)`` jerk-ramp share rho of each blend (0 for trapezoidal).
    via_times_s
        ``(P,)`` per via point: for a fine point the time the robot comes to rest there,
        for a coarse point the centre of its blend (where it passes closest).
    duration_s
        Total duration, s.
    speed_limit_pct
        Joint-speed limit the motion was planned at, %.
    profile
        ``trapezoidal`` or ``jerk_limited``.
    """

    start_q_rad: FloatArray
    end_q_rad: FloatArray
    blend_starts_s: FloatArray
    blend_durations_s: FloatArray
    blend_velocity_changes: FloatArray
    blend_ramp_shares: FloatArray
    via_times_s: FloatArray
    duration_s: float
    speed_limit_pct: float
    profile: ProfileKind

    @property
    def duration(self) -> float:
        """Total duration, s (alias of ``duration_s``)."""
        return self.duration_s

    def sample(self, t: ArrayLike) -> TrajectorySample:
        """Evaluate the motion at times ``t`` (s; clipped to ``[0, duration]``).

        Parameters
        ----------
        t
            Scalar or 1-D array of times.

        Returns
        -------
        TrajectorySample
            q, qd, qdd, jerk as ``(N, 6)`` arrays in rad units.
        """
        times = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration_s)
        n = times.shape[0]
        if self.blend_durations_s.size == 0:
            joints = self.start_q_rad.shape[0]
            q = np.broadcast_to(self.start_q_rad, (n, joints)).copy()
            zeros = np.zeros((n, joints))
            return TrajectorySample(times, q, zeros, zeros.copy(), zeros.copy())
        durations = self.blend_durations_s[None, :]
        starts = self.blend_starts_s[None, :]
        elapsed = times[:, None] - starts
        tau = elapsed / durations
        g, s, big_s, dg = blend_shape(tau, self.blend_ramp_shares[None, :])
        # half-open windows [start, start + duration): where two blends touch, acceleration
        # and jerk are those of the later one (right-continuous), never the sum of both
        # (blends follow each other in time; a blend's window also ends where the next
        # one starts, so that the time scaling's rounding never makes two overlap)
        ends = np.minimum(
            self.blend_starts_s + self.blend_durations_s,
            np.append(self.blend_starts_s[1:], np.inf),
        )[None, :]
        inside = (times[:, None] >= starts) & (times[:, None] < ends)
        integral = durations * big_s + np.maximum(elapsed - durations, 0.0)
        dv = self.blend_velocity_changes
        q = self.start_q_rad[None, :] + integral @ dv
        qd = s @ dv
        qdd = np.where(inside, g / durations, 0.0) @ dv
        jerk = np.where(inside, dg / durations**2, 0.0) @ dv
        return TrajectorySample(times, q, qd, qdd, jerk)

    @property
    def breakpoints_s(self) -> FloatArray:
        """Sorted start and end times of every blend, where the motion is only piecewise
        smooth (for the trapezoidal profile the acceleration jumps there)."""
        ends = self.blend_starts_s + self.blend_durations_s
        return np.unique(np.concatenate([self.blend_starts_s, ends]))

    def integration_times(self, dt_s: float) -> FloatArray:
        """Uniform times at step ``dt_s`` plus both one-sided neighbours (+-1 ns) of every
        breakpoint, so that the trapezoid rule integrates each smooth piece separately.
        """
        grid = uniform_times(self.duration_s, dt_s)
        points = self.breakpoints_s
        sides = np.concatenate([points - BREAKPOINT_OFFSET_S, points + BREAKPOINT_OFFSET_S])
        sides = sides[(sides > 0.0) & (sides < self.duration_s)]
        return np.unique(np.concatenate([grid, sides]))

    def sample_uniform(self, dt_s: float) -> TrajectorySample:
        """Sample at a fixed step: ``ceil(duration / dt)`` equal intervals covering
        ``[0, duration]`` exactly (the step is at most ``dt_s``).

        Raises
        ------
        ValueError
            If ``dt_s`` is not positive.
        """
        return self.sample(uniform_times(self.duration_s, dt_s))


def uniform_times(duration_s: float, dt_s: float) -> FloatArray:
    """Times ``0 .. duration`` in ``ceil(duration / dt)`` equal steps (at least one).

    Raises
    ------
    ValueError
        If ``dt_s`` is not positive.
    """
    if not dt_s > 0.0:
        raise ValueError(f"dt_s must be > 0, got {dt_s}")
    steps = max(1, math.ceil(duration_s / dt_s - 1e-9))
    return np.linspace(0.0, duration_s, steps + 1)


def _check_limits(robot: RobotModel, q_deg: tuple[float, ...], what: str) -> None:
    if len(q_deg) != robot.n_joints:
        raise ValueError(
            f"{what}: {len(q_deg)} joint positions; robot {robot.name!r} has "
            f"{robot.n_joints} joints"
        )
    for value, joint in zip(q_deg, robot.joints, strict=True):
        lo, hi = joint.position_limits_deg
        if value < lo - LIMIT_TOLERANCE_DEG or value > hi + LIMIT_TOLERANCE_DEG:
            raise ValueError(
                f"{what}: {joint.name} = {value:g} deg is outside its limits [{lo:g}, {hi:g}] "
                f"of robot {robot.name!r}"
            )


def _chains(
    start_deg: tuple[float, ...], points: tuple[ViaPoint, ...]
) -> tuple[list[FloatArray], list[tuple[int, int]]]:
    """Split into rest-to-rest chains (arrays of waypoints in rad, first = chain start).

    Repeated points are merged (a merged point is fine if either was); the last point is
    treated as fine.

    Returns
    -------
    tuple
        The chains and, per via point, ``(chain index, waypoint index)`` of where it is
        reached (``(-1, 0)``: at the start pose).
    """
    chains: list[FloatArray] = []
    refs: list[tuple[int, int]] = []
    current = [np.radians(np.asarray(start_deg, dtype=float))]
    current_ref = (-1, 0)
    for k, point in enumerate(points):
        q = np.radians(np.asarray(point.joints_deg, dtype=float))
        fine = point.zone == "fine" or k == len(points) - 1
        if np.allclose(q, current[-1], rtol=0.0, atol=1e-12):
            refs.append(current_ref)
            if fine and len(current) > 1:
                chains.append(np.array(current))
                current = [current[-1]]
            continue
        current.append(q)
        current_ref = (len(chains), len(current) - 1)
        refs.append(current_ref)
        if fine:
            chains.append(np.array(current))
            current = [q]
    if len(current) > 1:
        chains.append(np.array(current))
    return chains, refs


def _plan_chain(
    waypoints: FloatArray,
    speed_limit: FloatArray,
    accel: FloatArray,
    jerk: FloatArray,
    profile: ProfileKind,
) -> tuple[FloatArray, FloatArray, list[tuple[float, float]]]:
    """Segment times, segment velocities and blends (duration, rho) of one chain."""
    deltas = np.diff(waypoints, axis=0)  # (n, 6)
    n_seg = deltas.shape[0]
    times = np.max(np.abs(deltas) / speed_limit[None, :], axis=1)

    def blends_for(seg_times: FloatArray) -> tuple[FloatArray, list[tuple[float, float]]]:
        vel = deltas / seg_times[:, None]
        rest = np.zeros(deltas.shape[1])
        padded = np.vstack([rest, vel, rest])
        return vel, [
            _blend_time(padded[k + 1] - padded[k], accel, jerk, profile) for k in range(n_seg + 1)
        ]

    def overlap(seg_times: FloatArray, k: int) -> float:
        _, blends = blends_for(seg_times)
        return 0.5 * (blends[k][0] + blends[k + 1][0]) - seg_times[k]

    for _sweep in range(100):
        changed = False
        for k in range(n_seg):
            if overlap(times, k) <= 1e-12:
                continue
            # bisection for the segment time at which its two blends just fit
            lo, hi = times[k], max(2.0 * times[k], 1e-6)
            trial = times.copy()
            trial[k] = hi
            while overlap(trial, k) > 0.0:
                hi *= 2.0
                trial[k] = hi
            for _ in range(80):
                mid = 0.5 * (lo + hi)
                trial[k] = mid
                if overlap(trial, k) > 0.0:
                    lo = mid
                else:
                    hi = mid
            times[k] = hi * (1.0 + 1e-12)  # a hair of cruise so the blends never overlap
            changed = True
        if not changed:
            break
    velocities, blends = blends_for(times)
    return times, velocities, blends


def plan_motion(
    robot: RobotModel,
    start_q_deg: Sequence[float],
    points: Sequence[ViaPoint | Sequence[float]],
    speed_limit_pct: float,
    *,
    profile: ProfileKind = "jerk_limited",
) -> Trajectory:
    """Plan a synchronised PTP movement from ``start_q_deg`` through ``points``.

    Parameters
    ----------
    robot
        The robot model (limits).
    start_q_deg
        Start pose, deg (the robot is at rest there).
    points
        Via points (:class:`ViaPoint`, or six numbers for a fine point).  The last point
        is always approached ``fine``.
    speed_limit_pct
        Joint-speed limit (program override) in % of each joint's maximum speed, in
        (0, 100].  Applied as a controller applies its override: the 100 % motion is
        time-scaled (velocities x p, accelerations x p^2, jerks x p^3, see
        :func:`override_time_scale`).
    profile
        ``jerk_limited`` (default) or ``trapezoidal``.

    Returns
    -------
    Trajectory
        The motion; ``duration`` and ``sample(t)``.

    Raises
    ------
    ValueError
        On a speed limit outside (0, 100], an unknown profile, a pose of the wrong size
        or outside the joint limits.
    """
    try:
        limit = float(speed_limit_pct)
    except (TypeError, ValueError):
        raise ValueError(f"speed_limit_pct must be a number, got {speed_limit_pct!r}") from None
    if not 0.0 < limit <= 100.0:
        raise ValueError(f"speed_limit_pct must be within (0, 100], got {speed_limit_pct!r}")
    if profile not in PROFILES:
        raise ValueError(f"profile must be one of {', '.join(PROFILES)}, got {profile!r}")
    start = ViaPoint(tuple(float(v) for v in start_q_deg)).joints_deg
    via = as_via_points(points)
    if not via:
        raise ValueError("a movement needs at least one via point")
    _check_limits(robot, start, "start pose")
    for k, point in enumerate(via):
        _check_limits(robot, point.joints_deg, f"via point {k}")

    # plan at 100 %, then scale time by 1 / override (see override_scaling)
    speed = robot.max_speed_rad_s
    accel = robot.max_acceleration_rad_s2
    jerk = robot.max_jerk_rad_s3
    starts: list[float] = []
    durations: list[float] = []
    changes: list[FloatArray] = []
    shares: list[float] = []
    clock = 0.0
    chains, refs = _chains(start, via)
    arrival: list[list[float]] = []  # per chain, per waypoint: when it is reached
    for chain in chains:
        seg_times, velocities, blends = _plan_chain(chain, speed, accel, jerk, profile)
        rest = np.zeros(len(start))
        padded = np.vstack([rest, velocities, rest])
        chain_arrival = [clock]
        centre = clock + 0.5 * blends[0][0]
        for k, (blend_duration, rho) in enumerate(blends):
            if k > 0:
                centre += seg_times[k - 1]
                chain_arrival.append(centre)
            if blend_duration > 0.0:
                # the chain's first blend starts exactly where the previous chain ended
                starts.append(clock if k == 0 else centre - 0.5 * blend_duration)
                durations.append(blend_duration)
                changes.append(padded[k + 1] - padded[k])
                shares.append(rho)
        # end exactly where the last blend ends (the same float sample() computes)
        clock = starts[-1] + durations[-1] if blends[-1][0] > 0.0 else centre
        chain_arrival[-1] = clock  # the chain's last point is fine: reached at rest
        arrival.append(chain_arrival)
    via_times = [0.0 if c < 0 else arrival[c][w] for c, w in refs]
    scale = override_time_scale(limit)
    return Trajectory(
        start_q_rad=np.radians(np.asarray(start, dtype=float)),
        end_q_rad=np.radians(np.asarray(via[-1].joints_deg, dtype=float)),
        blend_starts_s=np.asarray(starts, dtype=float) / scale,
        blend_durations_s=np.asarray(durations, dtype=float) / scale,
        blend_velocity_changes=np.asarray(changes, dtype=float).reshape(-1, len(start)) * scale,
        blend_ramp_shares=np.asarray(shares, dtype=float),
        via_times_s=np.asarray(via_times, dtype=float) / scale,
        duration_s=float(clock) / scale,
        speed_limit_pct=limit,
        profile=profile,
    )


def override_time_scale(speed_limit_pct: float) -> float:
    """Time-scale factor ``k = p / 100`` of a program override of ``p`` %.

    An industrial controller applies its program override as a time scaling of the
    planned 100 % motion (Hollerbach 1984, "Dynamic scaling of manipulator
    trajectories"; see ``docs/physics.md``): the path, the blends at coarse points and the
    synchronisation of the axes stay, every time runs ``1 / k`` times slower, velocities
    scale by ``k``, accelerations by ``k**2`` and jerks by ``k**3``.  Durations are thus
    ``d(100 %) / k``: non-increasing in the override for every movement.
    """
    return float(speed_limit_pct) / 100.0

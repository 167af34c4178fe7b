"""Synchronised PTP trajectories: limits, synchronisation, durations, blends."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from robocell_cli.physics.robots import preset
from robocell_cli.physics.trajectory import (
    ProfileKind,
    Trajectory,
    ViaPoint,
    blend_shape,
    plan_motion,
    uniform_times,
)

ROBOT = preset("kr210-r2700")
HOME = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)
SLACK = 1.0 + 1e-9  # limits hold up to floating-point rounding


def _random_moves(count: int, seed: int) -> list[tuple[tuple[float, ...], list[ViaPoint]]]:
    rng = np.random.default_rng(seed)
    lo = np.degrees(ROBOT.lower_limits_rad)
    hi = np.degrees(ROBOT.upper_limits_rad)
    inner_lo, inner_hi = lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)
    moves = []
    for _ in range(count):
        start = tuple(float(v) for v in rng.uniform(inner_lo, inner_hi))
        points = [
            ViaPoint(
                tuple(float(v) for v in rng.uniform(inner_lo, inner_hi)),
                "coarse" if rng.random() < 0.5 else "fine",
            )
            for _ in range(int(rng.integers(1, 5)))
        ]
        moves.append((start, points))
    return moves


def dense_times(traj: Trajectory) -> np.ndarray:
    """A 10 ms grid plus 201 samples inside every blend (where qdd and jerk are nonzero)."""
    blends = [
        np.linspace(start, start + length, 201)
        for start, length in zip(traj.blend_starts_s, traj.blend_durations_s, strict=True)
    ]
    return np.unique(np.concatenate([uniform_times(traj.duration, 0.01), *blends]))


@pytest.mark.parametrize("profile", ["trapezoidal", "jerk_limited"])
@pytest.mark.parametrize("limit", [3.0, 10.0, 55.0, 100.0])
def test_limits_hold_and_ends_are_exact(profile: ProfileKind, limit: float) -> None:
    for start, points in _random_moves(25, seed=int(limit)):
        traj = plan_motion(ROBOT, start, points, limit, profile=profile)
        s = traj.sample(dense_times(traj))
        assert np.all(np.abs(s.qd) <= ROBOT.max_speed_rad_s * limit / 100.0 * SLACK)
        k = limit / 100.0  # override: accelerations x k^2, jerks x k^3
        assert np.all(np.abs(s.qdd) <= ROBOT.max_acceleration_rad_s2 * k**2 * SLACK)
        if profile == "jerk_limited":
            assert np.all(np.abs(s.jerk) <= ROBOT.max_jerk_rad_s3 * k**3 * SLACK)
        # at rest at both ends, exactly at start and end pose (1e-9 rad: rounding)
        np.testing.assert_allclose(s.q[0], np.radians(start), atol=1e-9)
        np.testing.assert_allclose(s.q[-1], np.radians(points[-1].joints_deg), atol=1e-9)
        np.testing.assert_allclose(s.qd[[0, -1]], 0.0, atol=1e-9)
        # fine points are reached exactly, at rest, at their via times
        for k, point in enumerate(points):
            if point.zone == "fine":
                at = traj.sample(traj.via_times_s[k])
                np.testing.assert_allclose(at.q[0], np.radians(point.joints_deg), atol=1e-9)
                np.testing.assert_allclose(at.qd[0], 0.0, atol=1e-9)


@pytest.mark.parametrize("profile", ["trapezoidal", "jerk_limited"])
def test_single_segment_axes_are_synchronised(profile: ProfileKind) -> None:
    start = (-40.0, -100.0, 60.0, 30.0, -20.0, 10.0)
    end = (80.0, -50.0, 110.0, -60.0, 40.0, 200.0)
    traj = plan_motion(ROBOT, start, [end], 70.0, profile=profile)
    s = traj.sample_uniform(0.005)
    delta = np.radians(np.subtract(end, start))
    # every joint follows the same normalised profile: q(t) = start + delta * sigma(t)
    sigma = (s.q - np.radians(start)) / delta
    np.testing.assert_allclose(sigma, sigma[:, :1].repeat(6, axis=1), atol=1e-12)
    # the override time-scales the 100 % motion: peak speeds are 0.7 x those at 100 %
    full = plan_motion(ROBOT, start, [end], 100.0, profile=profile)
    peak_full = np.max(np.abs(full.sample_uniform(0.005 * 0.7).qd), axis=0)
    peak = np.max(np.abs(s.qd), axis=0)
    np.testing.assert_allclose(peak, 0.7 * peak_full, rtol=1e-9)  # same samples: rounding
    assert np.all(peak <= ROBOT.max_speed_rad_s * 0.7 * SLACK)


def test_trapezoid_duration_is_the_closed_form() -> None:
    # one joint, long move: T = L / v + v / a (cruise at v, ramps of v / a each side), with
    # the override k scaling v by k and a by k^2 (time scaling): T = T(100 %) / k
    start = (-90.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    end = (90.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    for limit in (20.0, 60.0, 100.0):
        k = limit / 100.0
        v = ROBOT.max_speed_rad_s[0] * k
        a = ROBOT.max_acceleration_rad_s2[0] * k**2
        traj = plan_motion(ROBOT, start, [end], limit, profile="trapezoidal")
        assert traj.duration == pytest.approx(math.pi / v + v / a, rel=1e-12)


def test_jerk_limited_duration_is_the_s_curve_closed_form() -> None:
    # rest-to-rest S-curve reaching a and v: T = L / v + v / a + a / j
    start = (-90.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    end = (90.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    v = ROBOT.max_speed_rad_s[0]
    a = ROBOT.max_acceleration_rad_s2[0]
    j = ROBOT.max_jerk_rad_s3[0]
    traj = plan_motion(ROBOT, start, [end], 100.0, profile="jerk_limited")
    # blends fit without slowing the segment: rounding only (1e-9)
    assert traj.duration == pytest.approx(math.pi / v + v / a + a / j, rel=1e-9)


def test_short_move_is_a_triangle_profile() -> None:
    # 2 deg on A1 never reaches top speed: T = 2 sqrt(L / a) for the trapezoidal profile
    # (bisection tolerance: 1e-9 relative)
    start = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    end = (2.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    a = ROBOT.max_acceleration_rad_s2[0]
    traj = plan_motion(ROBOT, start, [end], 100.0, profile="trapezoidal")
    assert traj.duration == pytest.approx(2.0 * math.sqrt(math.radians(2.0) / a), rel=1e-9)


@pytest.mark.parametrize("profile", ["trapezoidal", "jerk_limited"])
def test_duration_decreases_with_the_speed_limit(profile: ProfileKind) -> None:
    for start, points in _random_moves(10, seed=11):
        durations = [
            plan_motion(ROBOT, start, points, v, profile=profile).duration
            for v in (10.0, 32.5, 55.0, 77.5, 100.0)
        ]
        assert all(b < a for a, b in itertools.pairwise(durations))


def test_coarse_point_is_passed_without_stopping() -> None:
    start = (-90.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    mid = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    end = (90.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    coarse = plan_motion(ROBOT, start, [ViaPoint(mid, "coarse"), ViaPoint(end)], 100.0)
    fine = plan_motion(ROBOT, start, [ViaPoint(mid, "fine"), ViaPoint(end)], 100.0)
    at_mid = coarse.sample(coarse.via_times_s[0])
    # same direction on both sides: the blend keeps full speed through the point, so the
    # move equals the direct move; stopping there costs one extra ramp down and up
    assert abs(at_mid.qd[0, 0]) == pytest.approx(ROBOT.max_speed_rad_s[0], rel=1e-9)  # rounding
    direct = plan_motion(ROBOT, start, [end], 100.0)
    assert coarse.duration == pytest.approx(direct.duration, rel=1e-12)
    assert fine.duration > coarse.duration + 0.5


def test_coarse_corner_deviation_is_bounded() -> None:
    # a reversing corner on A1: the path misses the point by at most |dv| Tb / 8 per joint
    start = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    corner = (60.0, -60.0, 90.0, 0.0, 0.0, 0.0)
    end = (0.0, -30.0, 90.0, 0.0, 0.0, 0.0)
    traj = plan_motion(ROBOT, start, [ViaPoint(corner, "coarse"), ViaPoint(end)], 100.0)
    k = 1  # blend 0 starts the motion, blend 1 is the corner
    bound = np.abs(traj.blend_velocity_changes[k]) * traj.blend_durations_s[k] / 8.0
    at = traj.sample(traj.via_times_s[0]).q[0]
    assert np.all(np.abs(at - np.radians(corner)) <= bound * SLACK)
    assert np.abs(at - np.radians(corner))[0] > 0.0  # it is a blend, not a stop


def test_blend_shape_integrals() -> None:
    # s goes 0 -> 1, S(1) = 1/2 (point symmetry), g integrates to 1 (Simpson, 1e-9)
    tau = np.linspace(0.0, 1.0, 20001)
    for rho in (0.0, 0.1, 0.5):
        g, s, big_s, _ = blend_shape(tau, rho)
        assert s[0] == 0.0
        assert s[-1] == pytest.approx(1.0, abs=1e-12)
        assert big_s[-1] == pytest.approx(0.5, abs=1e-12)
        assert np.trapezoid(g, tau) == pytest.approx(1.0, abs=1e-6)


def test_repeated_points_and_zero_motion() -> None:
    traj = plan_motion(ROBOT, HOME, [HOME, HOME], 50.0)
    assert traj.duration == 0.0
    s = traj.sample([0.0, 1.0])
    np.testing.assert_allclose(s.q, np.radians([HOME, HOME]))


@pytest.mark.parametrize(
    ("limit", "points", "message"),
    [
        (0.0, [HOME], "speed_limit_pct must be within"),
        (100.5, [HOME], "speed_limit_pct must be within"),
        (50.0, [], "at least one via point"),
        (50.0, [(0.0, 0.0, 90.0, 0.0, 0.0, 0.0)], "A2 = 0 deg is outside its limits"),
        (50.0, [(0.0, -90.0, 90.0)], "3 joint positions; robot .* has 6 joints"),
    ],
)
def test_validation_errors(limit: float, points: list[tuple[float, ...]], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        plan_motion(ROBOT, HOME, points, limit)


def test_bad_zone_is_an_error() -> None:
    with pytest.raises(ValueError, match="zone"):
        ViaPoint(HOME, "approximate")  # type: ignore[arg-type]

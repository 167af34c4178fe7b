"""Convex energy profiles, their envelopes and tangent cuts (eq. 3.37), piecewise-linear
and estimator (eq. 4.8) profiles.

Expected values are derived by hand (shown in comments) or by a second method (finite
differences, scipy's null space, dense-grid evaluation); each tolerance is stated next to it.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robocell_cli.energy import (
    Cut,
    EnergyProfile,
    LaurentPolynomial,
    PiecewiseLinearProfile,
    PolynomialProfile,
    ProfileNotConvexWarning,
    default_tolerance,
    estimator_profile,
    make_profile,
)
from robocell_cli.energy.profiles import MAX_CUTS

# ------------------------------------------------------------------------------------------
# Convexity and make_profile
# ------------------------------------------------------------------------------------------


def test_convex_polynomial_is_returned_without_warning() -> None:
    # a > 0: f'' = 2a/t^3 > 0 on t > 0 whatever b and c.
    for c in (1.0, -3.0):
        poly = LaurentPolynomial({-1: 2.0, 0: 5.0, 1: c})
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            profile = make_profile(poly, (0.3, 3.0), name="v")
        assert isinstance(profile, PolynomialProfile)
        assert profile.is_convex
        assert isinstance(profile, EnergyProfile)


def test_concave_polynomial_envelope_is_the_chord() -> None:
    # f = -2/t + 10 + t is concave (f'' = -4/t^3 < 0), so the lower convex envelope of its
    # samples is the chord between the ends: f(0.5) = -4 + 10 + 0.5 = 6.5 and
    # f(4) = -0.5 + 10 + 4 = 13.5. Tolerance 1e-12 (rounding).
    poly = LaurentPolynomial({-1: -2.0, 0: 10.0, 1: 1.0})
    assert not PolynomialProfile(poly, (0.5, 4.0)).is_convex
    with pytest.warns(ProfileNotConvexWarning, match="vertex-7"):
        profile = make_profile(poly, (0.5, 4.0), name="vertex-7")
    assert isinstance(profile, PiecewiseLinearProfile)
    np.testing.assert_allclose(profile.breakpoints, [(0.5, 6.5), (4.0, 13.5)], rtol=1e-12)
    t = np.linspace(0.5, 4.0, 1001)
    assert np.all(profile(t) <= poly(t) + 1e-12)


def test_inflected_polynomial_envelope() -> None:
    # f = 1 + 6t^2 - t^3 on [0.5, 4]: f'' = 12 - 6t, convex for t < 2, concave after.
    # Exact convex envelope g: the line from (4, f(4) = 33) tangent to f at t0 solves
    # f(t0) + f'(t0)(4 - t0) = 33  <=>  t0^3 - 9 t0^2 + 24 t0 - 16 = (t0 - 1)(t0 - 4)^2 = 0,
    # so t0 = 1, f(1) = 6, f'(1) = 9: g = f on [0.5, 1] and g = 6 + 9 (t - 1) on [1, 4].
    poly = LaurentPolynomial({0: 1.0, 2: 6.0, 3: -1.0})
    lo, hi = 0.5, 4.0
    with pytest.warns(ProfileNotConvexWarning, match="not convex"):
        env = make_profile(poly, (lo, hi), name="inflected")
    assert isinstance(env, PiecewiseLinearProfile)
    bp = np.array(env.breakpoints)
    # Touches the polynomial at every hull point (rel 1e-12, rounding).
    np.testing.assert_allclose(bp[:, 1], poly(bp[:, 0]), rtol=1e-12)
    # At or below the polynomial at each of the 401 samples (1e-12 J rounding) ...
    samples = np.linspace(lo, hi, 401)
    assert np.all(env(samples) <= poly(samples) + 1e-12)
    # ... and between samples above it by at most the chord error max f'' h^2 / 8 on the
    # convex part: f'' <= 9 there, h = 3.5/400.
    dense = np.linspace(lo, hi, 20001)
    chord_bound = 9.0 * (3.5 / 400) ** 2 / 8
    assert np.max(env(dense) - poly(dense)) <= chord_bound
    # Close to the hand-derived envelope g: the sampled tangent point is within one grid
    # step of t0 = 1, so the bridge differs from g by O(h^2) ~ 1e-4 J at most.
    g = np.where(dense <= 1.0, poly(dense), 6.0 + 9.0 * (dense - 1.0))
    assert np.max(np.abs(env(dense) - g)) <= 1e-3
    assert abs(bp[-2, 0] - 1.0) <= 3.5 / 400
    np.testing.assert_allclose(bp[-1], (4.0, 33.0), rtol=1e-12)
    # The envelope's slopes are non-decreasing (convex).
    assert np.all(np.diff(env.slopes) >= -1e-9)


def test_non_convex_polynomial_profile_refuses_tangents() -> None:
    profile = PolynomialProfile(LaurentPolynomial({-1: -1.0, 0: 5.0}), (1.0, 2.0))
    with pytest.raises(ValueError, match="convex"):
        profile.tangent_cuts(0.01)


# ------------------------------------------------------------------------------------------
# Tangent cuts
# ------------------------------------------------------------------------------------------


def _term_scale(poly: LaurentPolynomial, t: np.ndarray) -> float:
    return float(np.max(sum(abs(q) * t**k for k, q in poly.coefficients.items())))


@settings(max_examples=60, deadline=None)
@given(
    a=st.floats(1e-2, 1e3),
    b=st.floats(-1e3, 1e3),
    c=st.floats(-1e2, 1e2),
    lo=st.floats(0.05, 5.0),
    ratio=st.floats(1.0, 20.0),
)
def test_tangent_error_bound_property(
    a: float, b: float, c: float, lo: float, ratio: float
) -> None:
    poly = LaurentPolynomial({-1: a, 0: b, 1: c})
    hi = lo * ratio
    profile = PolynomialProfile(poly, (lo, hi))
    assert profile.is_convex
    dense = np.linspace(lo, hi, 20001)
    f_dense = poly(dense)
    # Rounding of f(t) - cut(t): ~eps times the terms of f and of f'(t)*x, x/t <= ratio.
    rounding = 1e-12 * _term_scale(poly, dense) * (1 + ratio)
    counts = []
    for factor in (100.0, 10.0, 1.0):
        tol = factor * default_tolerance(profile)
        cuts = profile.tangent_cuts(tol)
        assert 1 <= len(cuts) <= MAX_CUTS
        assert profile.linearisation_error(cuts) <= tol * (1 + 1e-9)
        slopes = np.array([cut.slope for cut in cuts])
        offsets = np.array([cut.offset for cut in cuts])
        lines = offsets[None, :] + slopes[None, :] * dense[:, None]
        # Second method: a plain dense grid never sees a larger error.
        assert np.max(f_dense - lines.max(axis=1)) <= tol * (1 + 1e-9)
        # Every cut is a lower bound of f on the domain.
        assert np.max(lines - f_dense[:, None]) <= rounding
        counts.append(len(cuts))
    # Looser tolerance, no more cuts.
    assert counts[0] <= counts[1] <= counts[2]


def test_gap_between_two_tangents_of_a_over_t() -> None:
    # Tangent of a/t at t_i: y = 2a/t_i - a x / t_i^2. Two of them meet at the harmonic mean
    # x* = 2 t1 t2 / (t1 + t2), and the gap there is a (t1 - t2)^2 / (2 t1 t2 (t1 + t2)).
    # a = 3, t1 = 0.5, t2 = 2: x* = 0.8, gap = 3 * 2.25 / (2 * 1 * 2.5) = 1.35 J.
    a, t1, t2 = 3.0, 0.5, 2.0

    def hand_gap(u: float, v: float) -> float:
        return a * (u - v) ** 2 / (2 * u * v * (u + v))

    profile = PolynomialProfile(LaurentPolynomial({-1: a}), (t1, t2))
    cuts = profile.tangent_cuts(10.0)  # loose: only the two end tangents
    assert [cut.at for cut in cuts] == [t1, t2]
    # Tangent at 0.5: slope -a/t1^2 = -12 W, offset 2a/t1 = 12 J; thesis slope is +12.
    assert cuts[0].slope == pytest.approx(-12.0, rel=1e-15)
    assert cuts[0].offset == pytest.approx(12.0, rel=1e-15)
    assert cuts[0].thesis_slope == pytest.approx(12.0, rel=1e-15)
    assert cuts[0].thesis_offset == cuts[0].offset
    assert profile.linearisation_error(cuts) == pytest.approx(hand_gap(t1, t2), rel=1e-12)
    assert hand_gap(t1, t2) == pytest.approx(1.35, rel=1e-15)
    # Hand-made cuts give the same error.
    hand = [Cut(-a / t**2, 2 * a / t, t) for t in (t1, t2)]
    assert profile.linearisation_error(hand) == pytest.approx(1.35, rel=1e-12)
    # Tolerance 1 J < 1.35 J: one more tangent, at the worst point x* = 0.8; the remaining
    # gaps are hand_gap(0.5, 0.8) = 0.2596 J and hand_gap(0.8, 2) = 0.4821 J, both < 1 J.
    cuts = profile.tangent_cuts(1.0)
    assert [cut.at for cut in cuts] == pytest.approx([0.5, 0.8, 2.0], rel=1e-12)
    assert profile.linearisation_error(cuts) == pytest.approx(hand_gap(0.8, 2.0), rel=1e-9)


def test_fewer_cuts_for_looser_tolerance() -> None:
    profile = PolynomialProfile(LaurentPolynomial({-1: 2.0, 0: 3.0, 1: 0.5}), (0.5, 5.0))
    counts = [len(profile.tangent_cuts(tol)) for tol in (1.0, 0.1, 0.01, 0.001)]
    assert counts == sorted(counts)
    assert len(set(counts)) == len(counts)  # strictly more cuts for each tighter decade


def test_default_tolerance_by_hand() -> None:
    # f = 2/t + 3 + 0.5 t on [1, 4]: minimum at t = 2 (f = 5), maximum f(1) = f(4) = 5.5, so
    # default = 0.001 * 0.5 = 5e-4 J. A constant f = 7 J gets the floor 1e-9 * 7 + 1e-9 J.
    profile = PolynomialProfile(LaurentPolynomial({-1: 2.0, 0: 3.0, 1: 0.5}), (1.0, 4.0))
    assert default_tolerance(profile) == pytest.approx(5e-4, rel=1e-9)
    flat = PolynomialProfile(LaurentPolynomial({0: 7.0}), (1.0, 4.0))
    assert default_tolerance(flat) == pytest.approx(8e-9, rel=1e-9)
    # another share of the range scales it (0.01 * 0.5 J); the floor stays a floor
    assert default_tolerance(profile, 1e-2) == pytest.approx(5e-3, rel=1e-9)
    assert default_tolerance(flat, 1e-2) == pytest.approx(8e-9, rel=1e-9)
    cuts = flat.tangent_cuts()
    assert len(cuts) == 1
    assert flat.linearisation_error(cuts) == pytest.approx(0.0, abs=1e-12)


def test_zero_width_domain_gives_one_exact_cut() -> None:
    poly = LaurentPolynomial({-1: 2.0, 0: 3.0, 1: 0.5})
    profile = make_profile(poly, (1.5, 1.5))
    assert isinstance(profile, PolynomialProfile)
    cuts = profile.tangent_cuts(1e-6)
    assert len(cuts) == 1
    assert cuts[0].at == 1.5
    # f'(1.5) = -2/2.25 + 0.5; error is 0 up to rounding (1e-12 J).
    assert cuts[0].slope == pytest.approx(-2 / 2.25 + 0.5, rel=1e-12)
    assert profile.linearisation_error(cuts) == pytest.approx(0.0, abs=1e-12)


def test_tangent_cut_limits() -> None:
    profile = PolynomialProfile(LaurentPolynomial({-1: 1.0}), (0.05, 20.0))
    # About 12.6 / sqrt(8 tol) ~ 4e4 tangents would be needed for 1e-8 J.
    with pytest.raises(ValueError, match=str(MAX_CUTS)):
        profile.tangent_cuts(1e-8)
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="tolerance"):
            profile.tangent_cuts(bad)
    with pytest.raises(ValueError, match="at least one cut"):
        profile.linearisation_error([])


# ------------------------------------------------------------------------------------------
# PiecewiseLinearProfile
# ------------------------------------------------------------------------------------------

# Breakpoints (1, 5), (2, 3), (4, 3), (5, 6): slopes -2, 0, 3 W.
_PWL = [(1.0, 5.0), (2.0, 3.0), (4.0, 3.0), (5.0, 6.0)]


def test_piecewise_linear_evaluation_and_extension() -> None:
    profile = PiecewiseLinearProfile(_PWL)
    assert profile.domain == (1.0, 5.0)
    assert isinstance(profile, EnergyProfile)
    # Inside: f(1.5) = 5 - 2*0.5 = 4, f(3) = 3, f(4.5) = 3 + 3*0.5 = 4.5.
    # Extension: f(6) = 6 + 3*1 = 9, f(0) = 5 + 2*1 = 7. Exact in binary, tolerance 1e-15.
    t = np.array([1.5, 3.0, 4.5, 6.0, 0.0, 1.0, 5.0])
    np.testing.assert_allclose(profile(t), [4.0, 3.0, 4.5, 9.0, 7.0, 5.0, 6.0], atol=1e-15)
    assert profile(6.0) == pytest.approx(9.0, abs=1e-15)
    # Right-continuous derivative: at 2 the right segment (0), at 4 the right one (3).
    np.testing.assert_array_equal(
        profile.derivative(np.array([0.0, 1.0, 1.5, 2.0, 4.0, 5.0, 9.0])),
        [-2.0, -2.0, -2.0, 0.0, 3.0, 3.0, 3.0],
    )
    assert profile.left_slope == -2.0
    assert profile.right_slope == 3.0


def test_piecewise_linear_cuts_are_its_segments() -> None:
    profile = PiecewiseLinearProfile(_PWL)
    cuts = profile.tangent_cuts(1e-3)
    # Lines: y = 7 - 2t (offset 5 + 2*1), y = 3, y = 3t - 9 (offset 6 - 3*5).
    assert [(c.slope, c.offset, c.at) for c in cuts] == [
        (-2.0, 7.0, 1.0),
        (0.0, 3.0, 2.0),
        (3.0, -9.0, 4.0),
    ]
    assert profile.linearisation_error(cuts) == pytest.approx(0.0, abs=1e-12)
    # Without the flat segment: 7 - 2t = 3t - 9 at t = 3.2 where the lines give 0.6 J and
    # the profile 3 J: error 2.4 J.
    assert profile.linearisation_error([cuts[0], cuts[2]]) == pytest.approx(2.4, rel=1e-12)


def test_piecewise_linear_validation() -> None:
    # (2, 7) lies above the chord from (1, 5) to (3, 6) (5.5 at t = 2) by 1.5 J.
    with pytest.raises(ValueError, match=r"\(2 s, 7 J\)"):
        PiecewiseLinearProfile([(1.0, 5.0), (2.0, 7.0), (3.0, 6.0)])
    with pytest.raises(ValueError, match="strictly increase"):
        PiecewiseLinearProfile([(1.0, 5.0), (1.0, 4.0)])
    with pytest.raises(ValueError, match="two breakpoints"):
        PiecewiseLinearProfile([(1.0, 5.0)])
    with pytest.raises(ValueError, match="finite"):
        PiecewiseLinearProfile([(1.0, 5.0), (2.0, math.nan)])


# ------------------------------------------------------------------------------------------
# Estimator profile (4.8)
# ------------------------------------------------------------------------------------------


def test_estimator_profile_by_hand() -> None:
    # d_min = 1, d_max = 3: delta = 0.02, 2.5 delta = 0.05; d* = 2 gives the plateau
    # [1.95, 2.05] at E* = 6. Breakpoints (1, 10), (1.95, 6), (2.05, 6), (3, 8); slopes
    # -4/0.95, 0, 2/0.95 W. Tolerance 1e-12 (rounding).
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        profile = estimator_profile(1.0, 3.0, 10.0, 8.0, 6.0, 2.0)
    np.testing.assert_allclose(
        profile.breakpoints, [(1.0, 10.0), (1.95, 6.0), (2.05, 6.0), (3.0, 8.0)], rtol=1e-12
    )
    assert profile.right_slope == pytest.approx(2 / 0.95, rel=1e-12)  # waiting power, W
    assert profile.left_slope == pytest.approx(-4 / 0.95, rel=1e-12)
    assert profile.domain == (1.0, 3.0)
    # f(1.5) = 10 - (4/0.95) 0.5; beyond d_max: f(4) = 8 + 2/0.95.
    assert profile(1.5) == pytest.approx(10 - 2 / 0.95, rel=1e-12)
    assert profile(2.0) == pytest.approx(6.0, rel=1e-12)
    assert profile(4.0) == pytest.approx(8 + 2 / 0.95, rel=1e-12)


def test_estimator_profile_clips_the_plateau() -> None:
    # d* = 1.01: d1 = 0.96 is clipped to d_min = 1 and dropped (E_dmin wins there);
    # d2 = 1.06. Breakpoints (1, 10), (1.06, 6), (3, 8).
    profile = estimator_profile(1.0, 3.0, 10.0, 8.0, 6.0, 1.01)
    np.testing.assert_allclose(
        profile.breakpoints, [(1.0, 10.0), (1.06, 6.0), (3.0, 8.0)], rtol=1e-12
    )
    # d* = 3.5: the plateau [3.45, 3.55] lies beyond d_max: just the chord.
    profile = estimator_profile(1.0, 3.0, 10.0, 8.0, 6.0, 3.5)
    np.testing.assert_allclose(profile.breakpoints, [(1.0, 10.0), (3.0, 8.0)], rtol=1e-12)
    assert profile.right_slope == pytest.approx(-1.0, rel=1e-12)


def test_estimator_profile_non_convex_uses_envelope() -> None:
    # E* = 9 > E_dmax = 8: points (1, 10), (1.95, 9), (2.05, 9), (3, 8). (2.05, 9) is above
    # the chord from (1.95, 9) to (3, 8) (value 9 - 0.1/1.05 there), (1.95, 9) is below the
    # chord from (1, 10) to (3, 8) (value 9.05): hull (1, 10), (1.95, 9), (3, 8).
    with pytest.warns(ProfileNotConvexWarning, match="estimator"):
        profile = estimator_profile(1.0, 3.0, 10.0, 8.0, 9.0, 2.0)
    np.testing.assert_allclose(
        profile.breakpoints, [(1.0, 10.0), (1.95, 9.0), (3.0, 8.0)], rtol=1e-12
    )
    # E* = 12 above both ends: the chord.
    with pytest.warns(ProfileNotConvexWarning):
        profile = estimator_profile(1.0, 3.0, 10.0, 8.0, 12.0, 2.0)
    np.testing.assert_allclose(profile.breakpoints, [(1.0, 10.0), (3.0, 8.0)], rtol=1e-12)
    with pytest.raises(ValueError, match="d_min < d_max"):
        estimator_profile(2.0, 2.0, 1.0, 1.0, 1.0, 2.0)

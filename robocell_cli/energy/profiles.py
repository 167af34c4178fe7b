"""Convex energy profiles of vertex movements and their tangent cuts for the energy MILP.

Units are SI throughout: durations in s, energy in J, power (slopes) in W.

The energy MILP (thesis section 3.2.3) bounds the energy variable ``E_i`` from below by
tangent lines of the convex profile, eq. (3.37); :meth:`PolynomialProfile.tangent_cuts`
chooses the tangent points so that the linearisation error stays below an absolute tolerance
in J (:func:`default_tolerance`).  Profiles that are not convex are replaced by their lower
convex envelope, a :class:`PiecewiseLinearProfile` (:func:`make_profile`).  The estimator of
chapter 4 gives a piecewise-linear profile too, eq. (4.8) (:func:`estimator_profile`).
The polynomials themselves and their fit are in :mod:`robocell_cli.energy.laurent`; the
:class:`Cut` type and the geometry of lines and hulls in :mod:`robocell_cli.energy.cuts`
(re-exported here, so ``from robocell_cli.energy.profiles import Cut`` still works).
"""

from __future__ import annotations

import heapq
import math
import warnings
from collections.abc import Iterable, Sequence
from functools import cached_property
from typing import Protocol, overload, runtime_checkable

import numpy as np
import numpy.typing as npt

from robocell_cli.energy.cuts import Cut, envelope_breaks, lower_hull, tangent_cut
from robocell_cli.energy.laurent import FloatArray, LaurentPolynomial

__all__ = [
    "DEFAULT_TOLERANCE_FRACTION",
    "MAX_CUTS",
    "Cut",
    "EnergyProfile",
    "PiecewiseLinearProfile",
    "PolynomialProfile",
    "ProfileNotConvexWarning",
    "default_tolerance",
    "estimator_profile",
    "make_profile",
]

#: Largest number of tangent cuts :meth:`PolynomialProfile.tangent_cuts` generates.
MAX_CUTS = 200
#: Number of samples of the polynomial used to build its lower convex envelope.
ENVELOPE_SAMPLES = 401
#: Number of grid points used to check convexity.
_CONVEXITY_GRID = 401
DEFAULT_TOLERANCE_FRACTION = 1e-3
"""Tangent linearisation error allowed: 0.1 % of each profile's range on its domain."""

#: Number of grid points used by ``linearisation_error`` and ``default_tolerance``.
_ERROR_GRID = 2001
_EPS = float(np.finfo(np.float64).eps)


def _check_domain(domain: tuple[float, float]) -> tuple[float, float]:
    """Validate a duration domain ``(dm_min, dm_max)`` with ``0 < dm_min <= dm_max``."""
    try:
        lo, hi = (float(domain[0]), float(domain[1]))
    except (TypeError, ValueError, IndexError) as exc:
        raise ValueError(f"domain must be a pair (dm_min, dm_max), got {domain!r}") from exc
    if len(domain) != 2:
        raise ValueError(f"domain must be a pair (dm_min, dm_max), got {domain!r}")
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"domain must be finite, got ({lo}, {hi})")
    if not 0.0 < lo <= hi:
        raise ValueError(f"domain must satisfy 0 < dm_min <= dm_max (s), got ({lo}, {hi})")
    return lo, hi


def _check_tolerance(tolerance: float) -> float:
    tol = float(tolerance)
    if not (math.isfinite(tol) and tol > 0.0):
        raise ValueError(f"tolerance must be a positive finite energy (J), got {tolerance!r}")
    return tol


@runtime_checkable
class EnergyProfile(Protocol):
    """What the energy MILP needs from the energy profile of a vertex.

    Attributes
    ----------
    domain : tuple[float, float]
        ``(dm_min, dm_max)``: the movement durations (s) the MILP may choose, eq. (3.31).
    """

    @property
    def domain(self) -> tuple[float, float]: ...

    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: FloatArray) -> FloatArray: ...
    def __call__(self, t: float | FloatArray) -> float | FloatArray:
        """Energy (J) of the movement at duration ``t`` (s); vectorised."""
        ...

    @overload
    def derivative(self, t: float) -> float: ...
    @overload
    def derivative(self, t: FloatArray) -> FloatArray: ...
    def derivative(self, t: float | FloatArray) -> float | FloatArray:
        """``dE/dt`` (W) at ``t`` (s); vectorised."""
        ...

    def tangent_cuts(self, tolerance: float | None = None) -> list[Cut]:
        """Cuts whose maximum is within ``tolerance`` (J) of the profile on the domain."""
        ...

    def linearisation_error(self, cuts: Sequence[Cut]) -> float:
        """``max_{t in domain} f(t) - max_k cut_k(t)`` (J)."""
        ...


class _ProfileBase:
    """Shared implementation of :meth:`linearisation_error` for the concrete profiles."""

    @property
    def domain(self) -> tuple[float, float]:
        raise NotImplementedError

    def _values(self, t: FloatArray) -> FloatArray:
        raise NotImplementedError

    def _critical_points(self) -> FloatArray:
        """Points of the domain where the error might peak off the grid (e.g. breakpoints)."""
        return np.empty(0)

    def _check_points(self, cuts: Sequence[Cut]) -> FloatArray:
        lo, hi = self.domain
        parts = [np.linspace(lo, hi, _ERROR_GRID if hi > lo else 1), self._critical_points()]
        if cuts:
            parts.append(envelope_breaks(cuts))
            parts.append(np.array([c.at for c in cuts]))
        points = np.concatenate(parts)
        # sorted, not deduplicated: np.unique would import numpy.ma (start-up), and
        # duplicates do not change the maximum linearisation_error takes over these points
        return np.sort(points[(points >= lo) & (points <= hi)])

    def linearisation_error(self, cuts: Sequence[Cut]) -> float:
        """Largest amount (J) by which the profile exceeds the maximum of the cuts.

        Computes ``max_{t in domain} f(t) - max_k cut_k(t)`` on a grid of 2001 points plus the
        breakpoints of the cuts' upper envelope, the cuts' touching points and the profile's
        own breakpoints inside the domain. For tangents of a convex profile the maximum is
        attained at an envelope breakpoint or at a domain end, so the value is exact up to
        rounding; for piecewise-linear profiles it is exact too. A negative value means the
        cuts lie above the profile everywhere (they are not valid lower bounds).

        Parameters
        ----------
        cuts : sequence of Cut
            At least one cut.

        Returns
        -------
        float
            The linearisation error (J).
        """
        if not cuts:
            raise ValueError("linearisation_error needs at least one cut")
        points = self._check_points(cuts)
        slopes = np.array([c.slope for c in cuts])
        offsets = np.array([c.offset for c in cuts])
        envelope = np.max(offsets[None, :] + slopes[None, :] * points[:, None], axis=1)
        return float(np.max(self._values(points) - envelope))


class PolynomialProfile(_ProfileBase):
    """A Laurent-polynomial energy profile on the duration domain ``[dm_min, dm_max]``.

    Parameters
    ----------
    polynomial : LaurentPolynomial
        The profile ``f(t)`` (J) of the movement duration ``t`` (s).
    domain : tuple[float, float]
        ``(dm_min, dm_max)`` (s) with ``0 < dm_min <= dm_max``.

    Raises
    ------
    ValueError
        If the domain is invalid or the polynomial is not finite on it.

    Notes
    -----
    The constructor accepts non-convex polynomials (see :attr:`is_convex`); only
    :meth:`tangent_cuts` requires convexity. Use :func:`make_profile` to obtain a convex
    profile in all cases.
    """

    def __init__(self, polynomial: LaurentPolynomial, domain: tuple[float, float]) -> None:
        self._polynomial = polynomial
        self._domain = _check_domain(domain)
        if not np.all(np.isfinite(self._values(self._grid(_CONVEXITY_GRID)))):
            raise ValueError(f"polynomial {polynomial} is not finite on the domain {domain}")

    def __repr__(self) -> str:
        return f"PolynomialProfile({self._polynomial!r}, domain={self._domain})"

    @property
    def polynomial(self) -> LaurentPolynomial:
        """The Laurent polynomial ``f``."""
        return self._polynomial

    @property
    def domain(self) -> tuple[float, float]:
        """``(dm_min, dm_max)`` (s)."""
        return self._domain

    def _grid(self, n: int) -> FloatArray:
        lo, hi = self._domain
        return np.linspace(lo, hi, n if hi > lo else 1)

    def _values(self, t: FloatArray) -> FloatArray:
        return self._polynomial(np.asarray(t, dtype=np.float64))

    def _critical_points(self) -> FloatArray:
        return self._polynomial.differentiate().real_roots(*self._domain)

    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: FloatArray) -> FloatArray: ...
    def __call__(self, t: float | FloatArray) -> float | FloatArray:
        """Energy ``f(t)`` (J) at duration ``t`` (s); vectorised."""
        return self._polynomial(t)

    @overload
    def derivative(self, t: float) -> float: ...
    @overload
    def derivative(self, t: FloatArray) -> FloatArray: ...
    def derivative(self, t: float | FloatArray) -> float | FloatArray:
        """``f'(t)`` (W) at duration ``t`` (s); vectorised."""
        return self._polynomial.derivative(t)

    @cached_property
    def min_second_derivative(self) -> tuple[float, float]:
        """``(min f'', argmin)`` over the domain (W/s, s).

        Evaluated on a 401-point grid, at the domain ends and at the real roots of ``f'''``
        in the domain (where ``f''`` has its interior extrema), so it is exact up to rounding.
        """
        lo, hi = self._domain
        points = np.concatenate(
            [self._grid(_CONVEXITY_GRID), self._polynomial.differentiate(3).real_roots(lo, hi)]
        )
        values = self._polynomial.second_derivative(points)
        i = int(np.argmin(values))
        return float(values[i]), float(points[i])

    @cached_property
    def numerical_noise(self) -> float:
        """Bound (J) on the rounding error of ``f(t) - cut(t)`` for tangent cuts on the domain.

        ``32 eps (1 + max|k| * dm_max / dm_min) max_t sum_k |q_k| t**k``: a tangent at ``t``
        evaluated at ``x`` involves ``f'(t) x``, whose terms are at most ``max|k| x / t`` times
        those of ``f``.
        """
        lo, hi = self._domain
        kmax = max((abs(k) for k in self._polynomial.degrees), default=0)
        scale = float(np.max(self._polynomial.term_magnitude(self._grid(_CONVEXITY_GRID))))
        return 32.0 * _EPS * (1.0 + kmax * hi / lo) * scale

    @cached_property
    def is_convex(self) -> bool:
        """Whether ``f'' >= -tiny`` on the whole domain.

        ``tiny = 1e-10 * S / w**2`` with ``w`` the domain width and ``S`` the largest term
        magnitude ``sum_k |q_k| t**k`` on the domain: a concavity that small bends ``f`` away
        from its chords by at most about ``1e-11 * S`` J, far below any meaningful tolerance.
        A domain of zero width is convex.
        """
        lo, hi = self._domain
        if hi == lo:
            return True
        scale = float(np.max(self._polynomial.term_magnitude(self._grid(_CONVEXITY_GRID))))
        tiny = 1e-10 * scale / (hi - lo) ** 2
        return self.min_second_derivative[0] >= -tiny

    def tangent_cuts(self, tolerance: float | None = None) -> list[Cut]:
        """Tangent lines of ``f`` whose maximum is within ``tolerance`` (J) of ``f``.

        Starts with tangents at both ends of the domain. Between two adjacent tangents of a
        convex function the largest gap ``f - max(cut_1, cut_2)`` is at their intersection;
        the interval with the largest gap is split by a tangent at that point until every gap
        is at most ``tolerance`` (less a rounding margin :attr:`numerical_noise`). Always
        splitting the worst interval first makes the tangent points for a looser tolerance a
        subset of those for a tighter one, so the count never grows when the tolerance grows.

        Parameters
        ----------
        tolerance : float, optional
            Absolute linearisation error allowed (J); default :func:`default_tolerance`.

        Returns
        -------
        list of Cut
            Sorted by tangent point; ``linearisation_error(cuts) <= tolerance``. A domain of
            zero width gives the single tangent at that duration (error 0 up to rounding).

        Raises
        ------
        ValueError
            If the profile is not convex on the domain, the tolerance is not positive or is
            below the numerical resolution of the profile, or more than :data:`MAX_CUTS` cuts
            would be needed.
        """
        tol = default_tolerance(self) if tolerance is None else _check_tolerance(tolerance)
        if not self.is_convex:
            value, at = self.min_second_derivative
            raise ValueError(
                f"tangent cuts need a convex profile, but f = {self._polynomial} has "
                f"f''({at:.6g} s) = {value:.6g} W/s on {self._domain}; use make_profile() for "
                "its lower convex envelope"
            )
        lo, hi = self._domain
        f = self._polynomial
        if hi == lo:
            return [tangent_cut(f, lo)]
        noise = self.numerical_noise
        target = tol - noise
        if target <= noise:
            raise ValueError(
                f"tolerance {tol:.3g} J is below the numerical resolution (~{noise:.3g} J) of "
                f"the profile {f}"
            )

        def gap(c1: Cut, c2: Cut) -> tuple[float, float]:
            """Worst gap (J) between adjacent tangents and where it is (s)."""
            if c1.slope < c2.slope:
                x = min(max((c2.offset - c1.offset) / (c1.slope - c2.slope), c1.at), c2.at)
            else:  # f is linear between the two tangent points
                x = 0.5 * (c1.at + c2.at)
            return f(x) - max(c1(x), c2(x)), x

        cuts = {lo: tangent_cut(f, lo), hi: tangent_cut(f, hi)}
        g, x = gap(cuts[lo], cuts[hi])
        heap: list[tuple[float, float, float, float]] = [(-g, x, lo, hi)]
        while heap:
            neg_gap, x, left, right = heapq.heappop(heap)
            if -neg_gap <= target:
                break
            if len(cuts) >= MAX_CUTS:
                raise ValueError(
                    f"more than {MAX_CUTS} tangent cuts needed for tolerance {tol:.3g} J on "
                    f"{self._domain} for f = {f} (gap still {-neg_gap:.3g} J); use a larger "
                    "tolerance"
                )
            cuts[x] = tangent_cut(f, x)
            for a, b in ((left, x), (x, right)):
                g, y = gap(cuts[a], cuts[b])
                heapq.heappush(heap, (-g, y, a, b))
        ordered = [cuts[t] for t in sorted(cuts)]
        unique = [ordered[0]]
        for cut in ordered[1:]:
            if (cut.slope, cut.offset) != (unique[-1].slope, unique[-1].offset):
                unique.append(cut)
        return unique


class PiecewiseLinearProfile(_ProfileBase):
    """A convex piecewise-linear energy profile through ``(duration, energy)`` breakpoints.

    Beyond its last breakpoint the profile continues with the slope of its last segment and
    before its first breakpoint with the slope of its first segment; this is how the
    estimator profile (4.8) extends to infinity. The domain is ``(first, last)`` duration.

    Parameters
    ----------
    breakpoints : sequence of (float, float)
        At least two ``(duration s, energy J)`` pairs with strictly increasing, positive
        durations, finite values, and non-decreasing segment slopes (convexity).

    Raises
    ------
    ValueError
        If a value is not finite, durations are not positive and strictly increasing, there
        are fewer than two breakpoints, or the profile is not convex (naming the breakpoint
        that lies above the chord of its neighbours).
    """

    def __init__(self, breakpoints: Iterable[tuple[float, float]] | FloatArray) -> None:
        try:
            points = np.asarray(
                breakpoints if isinstance(breakpoints, np.ndarray) else list(breakpoints),
                dtype=np.float64,
            )
        except (TypeError, ValueError) as exc:
            raise ValueError(f"breakpoints must be (duration, energy) pairs: {exc}") from exc
        if points.ndim != 2 or points.shape[1] != 2:
            raise ValueError(
                f"breakpoints must be (duration, energy) pairs, got shape {points.shape}"
            )
        if points.shape[0] < 2:
            raise ValueError(f"need at least two breakpoints, got {points.shape[0]}")
        if not np.all(np.isfinite(points)):
            raise ValueError(f"breakpoints must be finite, got {points.tolist()}")
        t, e = points[:, 0].copy(), points[:, 1].copy()
        if t[0] <= 0.0:
            raise ValueError(f"breakpoint durations must be positive (s), got {t[0]}")
        steps = np.flatnonzero(np.diff(t) <= 0.0)
        if steps.size:
            i = int(steps[0])
            raise ValueError(
                "breakpoint durations must strictly increase: "
                f"({t[i]:.6g}, {e[i]:.6g}) is followed by ({t[i + 1]:.6g}, {e[i + 1]:.6g})"
            )
        slopes = np.diff(e) / np.diff(t)
        allowed = 1e-12 * float(np.max(np.abs(e))) + 1e-15
        for k in range(1, t.size - 1):
            # Height of breakpoint k above the chord of its neighbours.
            chord = e[k - 1] + (e[k + 1] - e[k - 1]) * (t[k] - t[k - 1]) / (t[k + 1] - t[k - 1])
            if e[k] - chord > allowed:
                raise ValueError(
                    f"piecewise-linear profile is not convex: breakpoint ({t[k]:.6g} s, "
                    f"{e[k]:.6g} J) lies {e[k] - chord:.3g} J above the chord of its "
                    f"neighbours (slopes {slopes[k - 1]:.6g} W then {slopes[k]:.6g} W)"
                )
        self._t = t
        self._e = e
        self._slopes = slopes
        for arr in (self._t, self._e, self._slopes):
            arr.setflags(write=False)

    def __repr__(self) -> str:
        return f"PiecewiseLinearProfile({self.breakpoints!r})"

    @property
    def breakpoints(self) -> tuple[tuple[float, float], ...]:
        """The ``(duration s, energy J)`` breakpoints."""
        return tuple((float(a), float(b)) for a, b in zip(self._t, self._e, strict=True))

    @property
    def durations(self) -> FloatArray:
        """Breakpoint durations (s), read-only."""
        return self._t

    @property
    def energies(self) -> FloatArray:
        """Breakpoint energies (J), read-only."""
        return self._e

    @property
    def slopes(self) -> FloatArray:
        """Segment slopes (W), non-decreasing, read-only."""
        return self._slopes

    @property
    def left_slope(self) -> float:
        """Slope of the first segment (W), also used before the first breakpoint."""
        return float(self._slopes[0])

    @property
    def right_slope(self) -> float:
        """Slope of the last segment (W), also used after the last breakpoint.

        For the estimator profile (4.8) this is the waiting power (section 4.5).
        """
        return float(self._slopes[-1])

    @property
    def domain(self) -> tuple[float, float]:
        """``(first, last)`` breakpoint duration (s)."""
        return float(self._t[0]), float(self._t[-1])

    def _segment(self, t: FloatArray) -> npt.NDArray[np.intp]:
        index = np.searchsorted(self._t, t, side="right") - 1
        return np.clip(index, 0, self._slopes.size - 1)

    def _values(self, t: FloatArray) -> FloatArray:
        arr = np.asarray(t, dtype=np.float64)
        k = self._segment(arr)
        return self._e[k] + self._slopes[k] * (arr - self._t[k])

    def _critical_points(self) -> FloatArray:
        return self._t

    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: FloatArray) -> FloatArray: ...
    def __call__(self, t: float | FloatArray) -> float | FloatArray:
        """Energy (J) at duration ``t`` (s), extended linearly outside the breakpoints."""
        values = self._values(np.asarray(t, dtype=np.float64))
        return float(values) if np.ndim(t) == 0 else values

    @overload
    def derivative(self, t: float) -> float: ...
    @overload
    def derivative(self, t: FloatArray) -> FloatArray: ...
    def derivative(self, t: float | FloatArray) -> float | FloatArray:
        """Slope (W) of the segment containing ``t``; right-continuous at breakpoints."""
        slopes = self._slopes[self._segment(np.asarray(t, dtype=np.float64))]
        return float(slopes) if np.ndim(t) == 0 else slopes

    def tangent_cuts(self, tolerance: float | None = None) -> list[Cut]:
        """The lines of the segments, one cut each (linearisation error 0).

        Parameters
        ----------
        tolerance : float, optional
            Validated (must be positive) but not needed: the cuts are exact.

        Returns
        -------
        list of Cut
            ``Cut(slope_k, e_k - slope_k * t_k, at=t_k)`` for each segment ``k`` starting at
            breakpoint ``(t_k, e_k)``; collinear neighbouring segments give one cut.
        """
        if tolerance is not None:
            _check_tolerance(tolerance)
        cuts: list[Cut] = []
        for k, slope in enumerate(self._slopes):
            cut = Cut(
                slope=float(slope), offset=float(self._e[k] - slope * self._t[k]), at=self._t[k]
            )
            if (
                cuts
                and math.isclose(cut.slope, cuts[-1].slope, rel_tol=1e-12, abs_tol=1e-15)
                and math.isclose(cut.offset, cuts[-1].offset, rel_tol=1e-12, abs_tol=1e-12)
            ):
                continue
            cuts.append(cut)
        return cuts


class ProfileNotConvexWarning(UserWarning):
    """An energy profile was not convex and was replaced by its lower convex envelope."""


def make_profile(
    polynomial: LaurentPolynomial,
    domain: tuple[float, float],
    name: str | None = None,
) -> PolynomialProfile | PiecewiseLinearProfile:
    """Return a convex energy profile for ``polynomial`` on ``domain``.

    If the polynomial is convex on the domain (:attr:`PolynomialProfile.is_convex`) this is
    the :class:`PolynomialProfile` itself. Otherwise the polynomial is sampled at 401 evenly
    spaced durations of the domain and the lower convex hull of those samples becomes a
    :class:`PiecewiseLinearProfile`; a :class:`ProfileNotConvexWarning` says so. The envelope
    equals the polynomial at its breakpoints (hull samples) and is at most the polynomial at
    every sample; between two adjacent samples on a convex stretch it is the chord, which
    may exceed the polynomial by at most ``max f'' * h**2 / 8`` with ``h = width / 400``.

    Parameters
    ----------
    polynomial : LaurentPolynomial
        The fitted profile (J over s).
    domain : tuple[float, float]
        ``(dm_min, dm_max)`` (s).
    name : str, optional
        Name of the vertex or profile, used in the warning.

    Returns
    -------
    PolynomialProfile or PiecewiseLinearProfile
        A convex profile with the same domain.
    """
    profile = PolynomialProfile(polynomial, domain)
    if profile.is_convex:
        return profile
    lo, hi = profile.domain
    t = np.linspace(lo, hi, ENVELOPE_SAMPLES)
    e = polynomial(t)
    hull = lower_hull(t, e)
    envelope = PiecewiseLinearProfile(list(zip(t[hull].tolist(), e[hull].tolist(), strict=True)))
    value, at = profile.min_second_derivative
    gap = float(np.max(e - envelope(t)))
    label = f"energy profile {name!r}" if name else "energy profile"
    warnings.warn(
        f"{label} f = {polynomial} is not convex on [{lo:.6g}, {hi:.6g}] s "
        f"(f''({at:.6g} s) = {value:.6g} W/s); using its lower convex envelope over "
        f"{ENVELOPE_SAMPLES} samples instead ({len(hull)} breakpoints, up to {gap:.6g} J "
        "below the polynomial)",
        ProfileNotConvexWarning,
        stacklevel=2,
    )
    return envelope


def default_tolerance(
    profile: EnergyProfile, fraction: float = DEFAULT_TOLERANCE_FRACTION
) -> float:
    """Default linearisation tolerance (J) for a profile.

    ``fraction * (max f - min f)`` over the domain (by default 0.1 % of the profile's
    range), but at least ``1e-9 * max|f| + 1e-9`` J so that a flat profile still gets a
    positive tolerance.

    Parameters
    ----------
    profile : EnergyProfile
        Any profile; its values are taken on a 2001-point grid of the domain plus its
        breakpoints or stationary points when known.
    fraction : float
        The share of the profile's range allowed (:data:`DEFAULT_TOLERANCE_FRACTION`).

    Returns
    -------
    float
        The tolerance (J).
    """
    lo, hi = profile.domain
    points = np.linspace(lo, hi, _ERROR_GRID if hi > lo else 1)
    if isinstance(profile, _ProfileBase):
        points = np.concatenate([points, profile._critical_points()])
    values = np.asarray(profile(points), dtype=np.float64)
    spread = float(np.max(values) - np.min(values))
    floor = 1e-9 * float(np.max(np.abs(values))) + 1e-9
    return max(fraction * spread, floor)


def estimator_profile(
    d_min: float,
    d_max: float,
    e_dmin: float,
    e_dmax: float,
    e_star: float,
    d_star: float,
    *,
    name: str | None = None,
) -> PiecewiseLinearProfile:
    """The estimator's energy profile, thesis eq. (4.8).

    With ``delta = (d_max - d_min) / 100`` the profile is constant ``E*`` on
    ``[d1, d2] = [d* - 2.5 delta, d* + 2.5 delta]`` and joined by straight lines to
    ``(d_min, E_dmin)`` and ``(d_max, E_dmax)``; the last segment extends to infinity (and the
    first one to the left). The breakpoints are therefore

        ``(d_min, E_dmin), (d1, E*), (d2, E*), (d_max, E_dmax)``.

    Clipping: ``d1`` and ``d2`` are clipped into ``[d_min, d_max]``; a plateau end that then
    coincides with ``d_min`` or ``d_max`` is dropped (the measured end value wins), so a
    plateau lying entirely outside the interval leaves just the chord from ``(d_min, E_dmin)``
    to ``(d_max, E_dmax)``.

    Convexity: the breakpoints are convex exactly when ``E* <= E_dmin`` and
    ``E* <= E_dmax``. Otherwise (e.g. an estimated ``E*`` above an end value) the profile is
    the lower convex envelope (lower convex hull) of the breakpoints, and a
    :class:`ProfileNotConvexWarning` is emitted.

    Example, by hand: ``d_min = 1, d_max = 3, E_dmin = 10, E_dmax = 8, E* = 6, d* = 2`` gives
    ``delta = 0.02``, ``2.5 delta = 0.05``, breakpoints ``(1, 10), (1.95, 6), (2.05, 6),
    (3, 8)``, slopes ``-4/0.95, 0, 2/0.95`` W and waiting power ``right_slope = 2/0.95`` W.

    Parameters
    ----------
    d_min, d_max : float
        Fastest and slowest movement durations (s), ``0 < d_min < d_max``.
    e_dmin, e_dmax : float
        Estimated energies at ``d_min`` and ``d_max`` (J).
    e_star : float
        Estimated minimal energy ``E*`` (J).
    d_star : float
        Estimated duration of the minimal energy ``d*`` (s).
    name : str, optional
        Name used in the warning.

    Returns
    -------
    PiecewiseLinearProfile
        Domain ``(d_min, d_max)``; :attr:`PiecewiseLinearProfile.right_slope` is the waiting
        power (W).

    Raises
    ------
    ValueError
        If a value is not finite or not ``0 < d_min < d_max``.
    """
    values = {
        "d_min": d_min,
        "d_max": d_max,
        "e_dmin": e_dmin,
        "e_dmax": e_dmax,
        "e_star": e_star,
        "d_star": d_star,
    }
    for key, value in values.items():
        if not math.isfinite(float(value)):
            raise ValueError(f"{key} must be finite, got {value!r}")
    if not 0.0 < d_min < d_max:
        raise ValueError(f"need 0 < d_min < d_max (s), got d_min={d_min}, d_max={d_max}")
    delta = (d_max - d_min) / 100.0
    d1 = min(max(d_star - 2.5 * delta, d_min), d_max)
    d2 = min(max(d_star + 2.5 * delta, d_min), d_max)
    points = [(float(d_min), float(e_dmin))]
    for d in (d1, d2):
        if d_min < d < d_max and d > points[-1][0]:
            points.append((float(d), float(e_star)))
    points.append((float(d_max), float(e_dmax)))
    t = np.array([p[0] for p in points])
    e = np.array([p[1] for p in points])
    hull = lower_hull(t, e)
    if len(hull) < len(points):
        label = f"estimator profile {name!r}" if name else "estimator profile"
        warnings.warn(
            f"{label} is not convex (E* = {e_star:.6g} J, E_dmin = {e_dmin:.6g} J, "
            f"E_dmax = {e_dmax:.6g} J); using the lower convex envelope of its breakpoints",
            ProfileNotConvexWarning,
            stacklevel=2,
        )
    return PiecewiseLinearProfile([points[i] for i in hull])

"""Tangent cuts of energy profiles and the geometry of lines they rest on.

A :class:`Cut` is one linear lower bound ``E >= offset + slope * dm`` of the energy MILP,
eq. (3.37); :func:`tangent_cut` is the tangent of a Laurent polynomial as a cut,
:func:`envelope_breaks` where the upper envelope of several cuts changes line, and
:func:`lower_hull` the lower convex hull of sampled points (the convex envelope of a
profile that is not convex).  The profiles that choose the cuts are in
:mod:`robocell_cli.energy.profiles`, which re-exports :class:`Cut`.

Units are SI: durations in s, energy in J, slopes in W.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import overload

import numpy as np

from robocell_cli.energy.laurent import FloatArray, LaurentPolynomial

__all__ = ["Cut", "envelope_breaks", "lower_hull", "tangent_cut"]


def lower_hull(t: FloatArray, e: FloatArray) -> list[int]:
    """Indices of the lower convex hull of points sorted by strictly increasing ``t``.

    Collinear interior points are dropped (Andrew's monotone chain, lower half).
    """
    hull: list[int] = []
    for i in range(t.size):
        while len(hull) >= 2:
            j, k = hull[-2], hull[-1]
            cross = (t[k] - t[j]) * (e[i] - e[j]) - (e[k] - e[j]) * (t[i] - t[j])
            if cross <= 0.0:  # k lies on or above the segment j -> i
                hull.pop()
            else:
                break
        hull.append(i)
    return hull


@dataclass(frozen=True)
class Cut:
    """A linear lower bound ``E >= offset + slope * dm`` on the movement energy.

    Attributes
    ----------
    slope : float
        ``dE/dt`` of the line (W).
    offset : float
        Value of the line at ``t = 0`` (J).
    at : float
        Duration (s) where the line touches the profile: the tangent point of a smooth
        profile, or the left breakpoint of the segment of a piecewise-linear profile.

    Notes
    -----
    Sign convention. The cut is the line ``y = slope * t + offset`` (J; ``slope`` in W,
    ``offset`` in J) and stands for the MILP constraint ``E_i >= offset + slope * dm_i``.
    The thesis prints eq. (3.37) as ``offset_it <= E_i + slope_it * dm_i``, i.e.
    ``E_i >= offset_it - slope_it * dm_i``, so for (3.37) as printed:

    * ``offset_it = offset`` (:attr:`thesis_offset`),
    * ``slope_it = -slope`` (:attr:`thesis_slope`).

    (The thesis's text writes a tangent as ``y = slope_it x + offset_it``, i.e. with this
    class's sign; the printed (3.37) is only right with the slope negated, as above.) For a
    tangent of a decreasing profile (fast movements cost more) ``slope < 0`` and
    ``thesis_slope > 0``.
    """

    slope: float
    offset: float
    at: float

    def __post_init__(self) -> None:
        for name in ("slope", "offset", "at"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise ValueError(f"Cut.{name} must be finite, got {value!r}")
            object.__setattr__(self, name, value)

    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: FloatArray) -> FloatArray: ...
    def __call__(self, t: float | FloatArray) -> float | FloatArray:
        """Value ``offset + slope * t`` of the line (J) at ``t`` (s)."""
        if np.ndim(t) == 0:
            return self.offset + self.slope * float(t)
        return self.offset + self.slope * np.asarray(t, dtype=np.float64)

    @property
    def thesis_slope(self) -> float:
        """The thesis's ``slope_it`` of eq. (3.37): ``-slope`` (W)."""
        return -self.slope

    @property
    def thesis_offset(self) -> float:
        """The thesis's ``offset_it`` of eq. (3.37): ``offset`` (J)."""
        return self.offset


def tangent_cut(f: LaurentPolynomial, t: float) -> Cut:
    """The tangent of ``f`` at duration ``t`` (s) as a cut."""
    slope = f.derivative(t)
    return Cut(slope=slope, offset=f(t) - slope * t, at=t)


def envelope_breaks(cuts: Sequence[Cut]) -> FloatArray:
    """Breakpoints of the upper envelope ``max_k cut_k(t)`` over the real line, ascending."""
    slopes = np.array([c.slope for c in cuts])
    offsets = np.array([c.offset for c in cuts])
    order = np.lexsort((offsets, slopes))  # by slope, ties by offset
    hull: list[int] = []
    for i in order:
        if hull and slopes[hull[-1]] == slopes[i]:
            hull.pop()  # same slope, lower (or equal) offset: never above line i
        while len(hull) >= 2:
            a, b = hull[-2], hull[-1]
            # b is redundant if line i overtakes a no later than b does.
            if (offsets[a] - offsets[i]) * (slopes[b] - slopes[a]) <= (offsets[a] - offsets[b]) * (
                slopes[i] - slopes[a]
            ):
                hull.pop()
            else:
                break
        hull.append(int(i))
    breaks = [
        (offsets[a] - offsets[b]) / (slopes[b] - slopes[a]) for a, b in itertools.pairwise(hull)
    ]
    return np.asarray(breaks, dtype=np.float64)

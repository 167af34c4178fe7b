"""Joint-speed limit <-> movement duration (the interpolation phase, thesis section 4.5) and
energy interpolated between measured samples.

:class:`SpeedDurationMap` maps a joint-speed limit (%) to the duration of a movement and back;
:func:`interpolate_energy` interpolates measured energy over duration for replaying
simulations.  Units: %, s, J.
"""

from __future__ import annotations

import math
from typing import overload

import numpy as np
import numpy.typing as npt

from robocell_cli.energy.laurent import FloatArray, as_float_array

__all__ = ["SPEED_STEP", "SpeedDurationMap", "interpolate_energy"]

SPEED_STEP = 0.01
"""Joint-speed limit resolution of the interpolation phase, % (as in Process Simulate)."""

#: Relative slack (of the range) within which a value just outside a sampled range is clamped.
_RANGE_RTOL = 1e-9


def _range_check(values: FloatArray, lo: float, hi: float, what: str, unit: str) -> FloatArray:
    """Clip values within a tiny slack of ``[lo, hi]``; raise ``ValueError`` for the others."""
    slack = _RANGE_RTOL * max(hi - lo, abs(lo), abs(hi))
    flat = values.ravel()
    bad = np.flatnonzero(~np.isfinite(flat) | (flat < lo - slack) | (flat > hi + slack))
    if bad.size:
        raise ValueError(
            f"{what} {flat[bad[0]]:.6g} {unit} is outside the sampled range "
            f"[{lo:.6g}, {hi:.6g}] {unit}"
        )
    return np.clip(values, lo, hi)


class SpeedDurationMap:
    """Duration of a vertex movement as a function of the joint-speed limit, and back.

    Durations of point-to-point moves are close to linear in ``1/speed``, so the map
    interpolates duration piecewise-linearly against ``1/speed`` between the samples.
    :meth:`duration` and :meth:`speed` are exact inverses of each other (up to rounding)
    on the sampled range; outside it they raise ``ValueError``. Values within a relative
    ``1e-9`` of the range (solver round-off) are clamped onto it.

    Parameters
    ----------
    speeds_pct : array_like
        Joint-speed limits (%) in ``(0, 100]``, distinct, in any order.
    durations : array_like
        Measured durations (s) at those limits; positive, and strictly decreasing as the
        speed increases.

    Raises
    ------
    ValueError
        On a length mismatch, no samples, a speed outside ``(0, 100]``, a repeated speed, a
        non-positive duration, or durations that do not strictly decrease with the speed
        (naming the two offending samples).
    """

    def __init__(self, speeds_pct: npt.ArrayLike, durations: npt.ArrayLike) -> None:
        v = as_float_array(speeds_pct, "speeds_pct")
        d = as_float_array(durations, "durations")
        if v.size != d.size:
            raise ValueError(f"speeds_pct and durations differ in length: {v.size} != {d.size}")
        if v.size == 0:
            raise ValueError("need at least one (speed, duration) sample")
        bad = np.flatnonzero((v <= 0.0) | (v > 100.0))
        if bad.size:
            raise ValueError(f"speeds must be in (0, 100] %, got {v[bad[0]]}")
        bad = np.flatnonzero(d <= 0.0)
        if bad.size:
            raise ValueError(f"durations must be positive (s), got {d[bad[0]]}")
        order = np.argsort(v, kind="stable")
        v, d = v[order], d[order]
        for i in range(v.size - 1):
            if v[i + 1] == v[i]:
                raise ValueError(f"speed {v[i]:.6g} % is sampled twice")
            if d[i + 1] >= d[i]:
                raise ValueError(
                    "durations must strictly decrease as the speed increases: "
                    f"{v[i]:.6g} % -> {d[i]:.6g} s but {v[i + 1]:.6g} % -> {d[i + 1]:.6g} s"
                )
        self._speeds = v
        self._durations = d
        # Ascending inverse speed (descending speed) and the matching ascending durations.
        self._x = (1.0 / v)[::-1].copy()
        self._d = d[::-1].copy()
        for arr in (self._speeds, self._durations, self._x, self._d):
            arr.setflags(write=False)

    def __repr__(self) -> str:
        return f"SpeedDurationMap({self._speeds.tolist()}, {self._durations.tolist()})"

    @property
    def speeds_pct(self) -> FloatArray:
        """Sampled speed limits (%), ascending, read-only."""
        return self._speeds

    @property
    def durations(self) -> FloatArray:
        """Sampled durations (s) matching :attr:`speeds_pct` (descending), read-only."""
        return self._durations

    @property
    def speed_range(self) -> tuple[float, float]:
        """``(min, max)`` sampled speed (%)."""
        return float(self._speeds[0]), float(self._speeds[-1])

    @property
    def duration_range(self) -> tuple[float, float]:
        """``(min, max)`` sampled duration (s): ``(dm_min, dm_max)`` of eq. (3.31)."""
        return float(self._durations[-1]), float(self._durations[0])

    @overload
    def duration(self, speed_pct: float) -> float: ...
    @overload
    def duration(self, speed_pct: FloatArray) -> FloatArray: ...
    def duration(self, speed_pct: float | FloatArray) -> float | FloatArray:
        """Duration (s) of the movement at joint-speed limit ``speed_pct`` (%).

        Raises
        ------
        ValueError
            If a speed is outside the sampled speed range.
        """
        v = _range_check(
            np.atleast_1d(np.asarray(speed_pct, dtype=np.float64)),
            *self.speed_range,
            "speed",
            "%",
        )
        d = np.interp(1.0 / v, self._x, self._d)
        return float(d[0]) if np.ndim(speed_pct) == 0 else d.reshape(np.shape(speed_pct))

    @overload
    def speed(self, duration: float) -> float: ...
    @overload
    def speed(self, duration: FloatArray) -> FloatArray: ...
    def speed(self, duration: float | FloatArray) -> float | FloatArray:
        """Joint-speed limit (%) at which the movement takes ``duration`` (s).

        Raises
        ------
        ValueError
            If a duration is outside the sampled duration range.
        """
        d = _range_check(
            np.atleast_1d(np.asarray(duration, dtype=np.float64)),
            *self.duration_range,
            "duration",
            "s",
        )
        v = 1.0 / np.interp(d, self._d, self._x)
        return float(v[0]) if np.ndim(duration) == 0 else v.reshape(np.shape(duration))

    def speed_at_resolution(self, duration: float, step: float = SPEED_STEP) -> float:
        """Speed limit (%) for ``duration`` rounded up to the next multiple of ``step``.

        Process Simulate accepts speed limits in steps of 0.01 %. Rounding the exact speed
        :meth:`speed` up means the movement's duration at the returned limit never exceeds
        the requested ``duration``; the result is at most one ``step`` above the exact speed
        and capped at the largest sampled speed (which need not be a multiple of ``step``).

        Parameters
        ----------
        duration : float
            Requested duration (s), inside :attr:`duration_range`.
        step : float, default 0.01
            Speed resolution (%), positive.

        Returns
        -------
        float
            The speed limit (%), with ``duration(result) <= duration``.
        """
        step = _checked_step(step)
        exact = self.speed(float(duration))
        top = self.speed_range[1]
        digits = max(0, -math.floor(math.log10(step))) + 6
        k = math.ceil(exact / step - 1e-9)
        while True:
            candidate = round(k * step, digits)
            if candidate >= top:
                return top
            if self.duration(candidate) <= duration:
                return candidate
            k += 1

    def duration_resolution(self, speed_pct: float, step: float = SPEED_STEP) -> float:
        """How much shorter than requested a duration realised at ``speed_pct`` can be, s.

        :meth:`speed_at_resolution` returns the first limit v on the ``step`` grid (or the
        largest sampled speed) at or above the exact speed v* of the requested duration,
        so ``v - step < v* <= v``; the duration falls with the speed, hence
        ``0 <= d(v*) - d(v) <= d(v - step) - d(v)``, the value returned (with ``v - step``
        clamped to the slowest sampled speed).  Where d is linear in 1/v with slope S
        (s %), that is ``S step / (v (v - step))``.

        Raises
        ------
        ValueError
            If ``speed_pct`` is outside the sampled speed range or ``step`` is not positive.
        """
        step = _checked_step(step)
        lo = self.speed_range[0]
        return float(self.duration(max(float(speed_pct) - step, lo)) - self.duration(speed_pct))


def _checked_step(step: float) -> float:
    """A speed resolution (%), checked to be positive and finite."""
    step = float(step)
    if not (math.isfinite(step) and step > 0.0):
        raise ValueError(f"step must be a positive speed (%), got {step!r}")
    return step


@overload
def interpolate_energy(durations: npt.ArrayLike, energies: npt.ArrayLike, t: float) -> float: ...
@overload
def interpolate_energy(
    durations: npt.ArrayLike, energies: npt.ArrayLike, t: FloatArray
) -> FloatArray: ...
def interpolate_energy(
    durations: npt.ArrayLike, energies: npt.ArrayLike, t: float | FloatArray
) -> float | FloatArray:
    """Piecewise-linear interpolation of measured energy over duration.

    Parameters
    ----------
    durations : array_like
        Measured durations (s), distinct; sorted internally.
    energies : array_like
        Measured energies (J), same length.
    t : float or numpy.ndarray
        Duration(s) (s) to interpolate at, within the sampled range (values within a
        relative ``1e-9`` of it are clamped onto it).

    Returns
    -------
    float or numpy.ndarray
        Interpolated energy (J), same shape as ``t``.

    Raises
    ------
    ValueError
        On a length mismatch, no samples, a non-finite value, a repeated duration, or ``t``
        outside ``[min(durations), max(durations)]``.
    """
    d = as_float_array(durations, "durations")
    e = as_float_array(energies, "energies")
    if d.size != e.size:
        raise ValueError(f"durations and energies differ in length: {d.size} != {e.size}")
    if d.size == 0:
        raise ValueError("need at least one (duration, energy) sample")
    order = np.argsort(d, kind="stable")
    d, e = d[order], e[order]
    repeated = np.flatnonzero(np.diff(d) == 0.0)
    if repeated.size:
        raise ValueError(f"duration {d[repeated[0]]:.6g} s is sampled twice")
    query = _range_check(
        np.atleast_1d(np.asarray(t, dtype=np.float64)), float(d[0]), float(d[-1]), "duration", "s"
    )
    result = np.interp(query, d, e)
    return float(result[0]) if np.ndim(t) == 0 else result.reshape(np.shape(t))

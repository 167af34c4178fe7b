"""Joint-speed limit <-> duration maps and energy interpolation between samples.

Expected values are derived by hand (shown in comments) or by a second method (finite
differences, scipy's null space, dense-grid evaluation); each tolerance is stated next to it.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robocell_cli.energy import (
    SpeedDurationMap,
    interpolate_energy,
)

# ------------------------------------------------------------------------------------------
# SpeedDurationMap
# ------------------------------------------------------------------------------------------


def test_speed_duration_map_by_hand() -> None:
    # Durations 2 s at 50 % and 1 s at 100 %: linear in x = 1/speed through (0.02, 2) and
    # (0.01, 1), i.e. d = 100 x = 100/speed: 1.5 s at 200/3 %. Tolerance 1e-12.
    m = SpeedDurationMap([100.0, 50.0], [1.0, 2.0])
    assert m.speed_range == (50.0, 100.0)
    assert m.duration_range == (1.0, 2.0)
    assert m.duration(200 / 3) == pytest.approx(1.5, rel=1e-12)
    assert m.speed(1.5) == pytest.approx(200 / 3, rel=1e-12)
    np.testing.assert_allclose(m.duration(np.array([50.0, 80.0])), [2.0, 1.25], rtol=1e-12)
    # Rounded up to 0.01 %: 66.67 %, whose duration 100/66.67 = 1.49993 s <= 1.5 s.
    assert m.speed_at_resolution(1.5) == pytest.approx(66.67, abs=1e-9)
    assert m.speed_at_resolution(1.5, step=1.0) == pytest.approx(67.0, abs=1e-9)
    assert m.speed_at_resolution(1.0) == 100.0


def test_speed_duration_map_errors() -> None:
    with pytest.raises(ValueError, match=r"55 % -> 1.4 s but 77.5 % -> 1.5 s"):
        SpeedDurationMap([10, 32.5, 55, 77.5, 100], [5.0, 2.0, 1.4, 1.5, 1.0])
    with pytest.raises(ValueError, match=r"\(0, 100\]"):
        SpeedDurationMap([0.0, 50.0], [2.0, 1.0])
    with pytest.raises(ValueError, match=r"\(0, 100\]"):
        SpeedDurationMap([50.0, 120.0], [2.0, 1.0])
    with pytest.raises(ValueError, match="twice"):
        SpeedDurationMap([50.0, 50.0], [2.0, 1.0])
    m = SpeedDurationMap([10.0, 100.0], [5.0, 1.0])
    with pytest.raises(ValueError, match=r"outside the sampled range \[1, 5\] s"):
        m.speed(0.9)
    with pytest.raises(ValueError, match=r"outside the sampled range \[10, 100\] %"):
        m.duration(5.0)
    # Solver round-off just outside the range is clamped onto it.
    assert m.speed(5.0 * (1 + 1e-12)) == pytest.approx(10.0, rel=1e-12)


@st.composite
def _speed_maps(draw: st.DrawFn) -> SpeedDurationMap:
    tenths = draw(st.lists(st.integers(10, 1000), min_size=1, max_size=6, unique=True))
    speeds = np.sort(np.array(tenths, dtype=float) / 10.0)  # 1 % .. 100 %, >= 0.1 % apart
    fastest = draw(st.floats(0.05, 5.0))
    steps = draw(st.lists(st.floats(1e-3, 5.0), min_size=speeds.size, max_size=speeds.size))
    durations = fastest + np.cumsum(steps[::-1])[::-1] - steps[-1]  # decreasing in speed
    return SpeedDurationMap(speeds, durations)


@settings(max_examples=100, deadline=None)
@given(m=_speed_maps(), u=st.floats(0.0, 1.0))
def test_speed_duration_inverse_property(m: SpeedDurationMap, u: float) -> None:
    vmin, vmax = m.speed_range
    dmin, dmax = m.duration_range
    v = vmin + u * (vmax - vmin)
    d = dmin + u * (dmax - dmin)
    # Exact inverses up to rounding (rel 1e-9).
    assert m.speed(m.duration(v)) == pytest.approx(v, rel=1e-9)
    assert m.duration(m.speed(d)) == pytest.approx(d, rel=1e-9)


@settings(max_examples=100, deadline=None)
@given(m=_speed_maps(), u=st.floats(0.0, 1.0), step=st.sampled_from([0.01, 0.1, 1.0]))
def test_speed_at_resolution_property(m: SpeedDurationMap, u: float, step: float) -> None:
    dmin, dmax = m.duration_range
    d = dmin + u * (dmax - dmin)
    exact = m.speed(d)
    rounded = m.speed_at_resolution(d, step=step)
    assert m.duration(rounded) <= d  # never slower than requested (exact float comparison)
    assert exact - 1e-9 <= rounded < exact + step + 1e-9  # within one step, upwards
    if rounded != m.speed_range[1]:
        assert rounded / step == pytest.approx(round(rounded / step), abs=1e-6)  # a multiple
    else:
        assert rounded <= exact + step + 1e-9


# ------------------------------------------------------------------------------------------
# interpolate_energy
# ------------------------------------------------------------------------------------------


def test_interpolate_energy() -> None:
    # Samples (1, 10), (2, 6), (4, 7): E(1.5) = 8, E(3) = 6.5 (hand), exact in binary.
    assert interpolate_energy([1.0, 2.0, 4.0], [10.0, 6.0, 7.0], 1.5) == 8.0
    # Unsorted input is sorted by duration first.
    values = interpolate_energy([4.0, 1.0, 2.0], [7.0, 10.0, 6.0], np.array([3.0, 1.0, 4.0]))
    np.testing.assert_array_equal(values, [6.5, 10.0, 7.0])
    with pytest.raises(ValueError, match=r"outside the sampled range \[1, 4\] s"):
        interpolate_energy([1.0, 2.0, 4.0], [10.0, 6.0, 7.0], 4.5)
    with pytest.raises(ValueError, match="outside the sampled range"):
        interpolate_energy([1.0, 2.0, 4.0], [10.0, 6.0, 7.0], np.array([2.0, 0.5]))
    with pytest.raises(ValueError, match="twice"):
        interpolate_energy([1.0, 1.0, 4.0], [10.0, 6.0, 7.0], 2.0)
    with pytest.raises(ValueError, match="differ in length"):
        interpolate_energy([1.0, 2.0], [10.0], 1.5)


def test_duration_resolution_by_hand() -> None:
    # d = 100/speed (as above): at 66.67 % the 0.01 % below it, 66.66 %, takes
    # 100/66.66 - 100/66.67 = 2.2500e-4 s longer; at the slowest speed nothing is below it.
    m = SpeedDurationMap([100.0, 50.0], [1.0, 2.0])
    assert m.duration_resolution(66.67) == pytest.approx(100 / 66.66 - 100 / 66.67, rel=1e-9)
    assert m.duration_resolution(66.67, step=1.0) == pytest.approx(100 / 65.67 - 100 / 66.67)
    assert m.duration_resolution(50.0) == 0.0
    assert m.duration_resolution(50.005) == pytest.approx(100 / 50 - 100 / 50.005, rel=1e-9)


@settings(max_examples=100, deadline=None)
@given(m=_speed_maps(), u=st.floats(0.0, 1.0), step=st.sampled_from([0.01, 0.1, 1.0]))
def test_duration_resolution_bounds_the_rounding(
    m: SpeedDurationMap, u: float, step: float
) -> None:
    """The bound the replay simulator's collision check relies on: a duration realised at
    :meth:`speed_at_resolution` falls short of the requested one by no more than
    :meth:`duration_resolution` at the rounded speed (up to 1e-12 s of round-off)."""
    dmin, dmax = m.duration_range
    d = dmin + u * (dmax - dmin)
    rounded = m.speed_at_resolution(d, step=step)
    assert 0.0 <= d - m.duration(rounded) <= m.duration_resolution(rounded, step) + 1e-12

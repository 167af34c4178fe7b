"""Energy profiles of robot movements: Laurent-polynomial fits, convex profiles and tangent cuts.

Pure numpy; no solver and no pydantic. Units are SI: durations in s, energy in J, power in W.
Modules: :mod:`~robocell_cli.energy.laurent` (Laurent polynomials and their fit),
:mod:`~robocell_cli.energy.profiles` (convex profiles and choosing their tangent cuts),
:mod:`~robocell_cli.energy.cuts` (the cut type, envelopes and hulls of lines),
:mod:`~robocell_cli.energy.speed_map` (speed limit <-> duration, energy interpolation) and
:mod:`~robocell_cli.energy.sources` (the energy data of a cell).
"""

from robocell_cli.energy.laurent import FitResult, LaurentPolynomial, fit_laurent
from robocell_cli.energy.profiles import (
    Cut,
    EnergyProfile,
    PiecewiseLinearProfile,
    PolynomialProfile,
    ProfileNotConvexWarning,
    default_tolerance,
    estimator_profile,
    make_profile,
)
from robocell_cli.energy.speed_map import SpeedDurationMap, interpolate_energy

__all__ = [
    "Cut",
    "EnergyProfile",
    "FitResult",
    "LaurentPolynomial",
    "PiecewiseLinearProfile",
    "PolynomialProfile",
    "ProfileNotConvexWarning",
    "SpeedDurationMap",
    "default_tolerance",
    "estimator_profile",
    "fit_laurent",
    "interpolate_energy",
    "make_profile",
]

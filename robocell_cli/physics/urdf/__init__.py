"""URDF robots and obstacles (the optional extra ``robocell[urdf]``: Pinocchio and coal).

Importing this package does not import Pinocchio or coal: the modules that need them import
them inside their functions through :func:`require`, so the rest of robocell works without
the extra and a missing extra is reported as :class:`UrdfUnavailable` when it is used.

Modules
-------
:mod:`~robocell_cli.physics.urdf.arm`
    :func:`~robocell_cli.physics.urdf.arm.load_arm`: a URDF arm with rigid-body dynamics
    (Pinocchio), forward kinematics and collision geometry.
:mod:`~robocell_cli.physics.urdf.mass`
    :class:`~robocell_cli.physics.urdf.mass.MassModel` (URDF inertials or data-sheet
    masses) and :func:`~robocell_cli.physics.urdf.mass.plausibility_warnings`.
:mod:`~robocell_cli.physics.urdf.collision`
    coal-based distance checks of arms, capsule robots and obstacles over sampled poses.
:mod:`~robocell_cli.physics.urdf.export`
    :func:`~robocell_cli.physics.urdf.export.write_urdf`: a built-in model as URDF + STL.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["UrdfError", "UrdfUnavailable", "require"]

_MISSING_EXTRA = (
    "URDF robots and obstacles need the optional extra: pip install 'robocell[urdf]' "
    "(Pinocchio and coal)"
)


class UrdfUnavailable(ImportError):
    """Pinocchio or coal (the optional extra ``robocell[urdf]``) is not installed."""


class UrdfError(ValueError):
    """A problem with a URDF file or its meshes; the message names the file and the fault."""


def require() -> tuple[Any, Any]:
    """The ``(pinocchio, coal)`` modules, imported on first use.

    Raises
    ------
    UrdfUnavailable
        If either is not installed.
    """
    try:
        pinocchio = importlib.import_module("pinocchio")
        coal = importlib.import_module("coal")
    except ImportError as exc:
        raise UrdfUnavailable(_MISSING_EXTRA) from exc
    return pinocchio, coal

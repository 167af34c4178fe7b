"""Link masses of a URDF arm: taken from the URDF or rescaled to a data sheet, and checked.

Vendor URDFs are made for visualisation and motion planning; their inertials are often
placeholders (the same 2 kg on every link, unit inertias, missing ``<inertial>`` elements).
Energy figures depend on the masses directly, so :class:`MassModel` says where they come
from and :func:`plausibility_warnings` points at the usual placeholder patterns.

A :class:`MassModel` acts on the URDF's XML before Pinocchio reads it (see
:func:`apply_mass_model`): with ``kind="data_sheet"`` every moving link's mass is scaled,
and its inertia tensor with it (the centre of mass stays), so that the moving links add up
to the data sheet's moving mass.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from robocell_cli.physics.urdf import UrdfError

FloatArray = NDArray[np.float64]

#: Moving mass / rated payload of industrial arms lies roughly in this range.
PLAUSIBLE_MASS_TO_PAYLOAD_RATIO = (2.0, 10.0)

_FRACTION_SUM_TOLERANCE = 1e-9
_INERTIA_TOLERANCE = 1e-9


def format_kg(mass_kg: float) -> str:
    """``1,003`` for 1003.0, ``12.5`` for 12.5: thousands separated, no trailing zeros."""
    return f"{mass_kg:,.3f}".rstrip("0").rstrip(".")


@dataclass(frozen=True)
class MassModel:
    """Where the link masses of a URDF arm come from.

    Attributes
    ----------
    kind
        ``"urdf"``: the URDF's inertials as they are.  ``"data_sheet"``: each moving link's
        mass (and inertia tensor, proportionally; centre of mass kept) rescaled so that the
        moving links sum to ``total_moving_mass_kg``.
    total_moving_mass_kg
        The data sheet's moving mass (everything the joints move, without the base), kg.
    fractions
        Share of ``total_moving_mass_kg`` per URDF link name.  Links not named share the
        rest in proportion to their URDF masses; if every moving link is named, the shares
        must sum to 1.  ``None``: every link in proportion to its URDF mass.  A moving link
        with geometry but no or a zero-mass inertial needs a share (it becomes a point mass
        at its inertial origin, or at the link origin if it has no inertial); massless links
        without geometry (frames such as ``tool0``) stay massless.
    """

    kind: Literal["urdf", "data_sheet"] = "urdf"
    total_moving_mass_kg: float | None = None
    fractions: Mapping[str, float] | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("urdf", "data_sheet"):
            raise ValueError(f"MassModel kind must be 'urdf' or 'data_sheet', got {self.kind!r}")
        if self.kind == "urdf":
            if self.total_moving_mass_kg is not None or self.fractions is not None:
                raise ValueError("MassModel(kind='urdf') takes no total_moving_mass_kg/fractions")
            return
        total = self.total_moving_mass_kg
        if total is None or not math.isfinite(total) or total <= 0.0:
            raise ValueError(
                f"MassModel(kind='data_sheet') needs total_moving_mass_kg > 0, got {total}"
            )
        for link, share in (self.fractions or {}).items():
            if not (math.isfinite(share) and 0.0 <= share <= 1.0):
                raise ValueError(f"mass fraction of link {link!r} must lie in [0, 1], got {share}")

    @property
    def source(self) -> str:
        """Human-readable origin of the masses, e.g. ``data sheet: 1,003 kg moving``."""
        if self.kind == "urdf":
            return "URDF inertials"
        assert self.total_moving_mass_kg is not None
        return f"data sheet: {format_kg(self.total_moving_mass_kg)} kg moving"


@dataclass(frozen=True)
class LinkInertial:
    """A URDF link's inertial as read: mass, COM and inertia about the COM (inertial axes)."""

    mass_kg: float
    com_m: tuple[float, float, float]
    inertia_kg_m2: FloatArray


def _floats(
    text: str | None, count: int, default: float, what: str, urdf_file: Path
) -> list[float]:
    if text is None or not text.strip():
        return [default] * count
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        raise UrdfError(f"{urdf_file}: {what} is not a list of numbers: {text!r}") from None
    if len(values) != count:
        raise UrdfError(f"{urdf_file}: {what} needs {count} numbers, got {text!r}")
    return values


def _attribute(element: ET.Element, name: str, what: str, urdf_file: Path) -> float:
    text = element.get(name)
    if text is None:
        return 0.0
    try:
        return float(text)
    except ValueError:
        raise UrdfError(f"{urdf_file}: {what} {name}={text!r} is not a number") from None


_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def read_inertial(link: ET.Element, urdf_file: Path) -> LinkInertial | None:
    """The ``<inertial>`` of a URDF ``<link>`` element (None if it has none)."""
    inertial = link.find("inertial")
    if inertial is None:
        return None
    name = link.get("name", "?")
    mass_element = inertial.find("mass")
    mass = (
        0.0
        if mass_element is None
        else _attribute(mass_element, "value", f"link {name!r}: mass", urdf_file)
    )
    origin = inertial.find("origin")
    xyz = _floats(
        None if origin is None else origin.get("xyz"),
        3,
        0.0,
        f"link {name!r}: inertial xyz",
        urdf_file,
    )
    inertia = inertial.find("inertia")
    values = {
        key: (
            0.0
            if inertia is None
            else _attribute(inertia, key, f"link {name!r}: inertia", urdf_file)
        )
        for key in _INERTIA_KEYS
    }
    tensor = np.array(
        [
            [values["ixx"], values["ixy"], values["ixz"]],
            [values["ixy"], values["iyy"], values["iyz"]],
            [values["ixz"], values["iyz"], values["izz"]],
        ]
    )
    return LinkInertial(mass, (xyz[0], xyz[1], xyz[2]), tensor)


def _scale_inertial(link: ET.Element, new_mass_kg: float, urdf_file: Path) -> None:
    """Set a link's mass to ``new_mass_kg``, its inertia tensor scaled with it."""
    inertial = link.find("inertial")
    if inertial is None:  # a point mass at the link origin
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
    mass_element = inertial.find("mass")
    if mass_element is None:
        mass_element = ET.SubElement(inertial, "mass")
    old_mass = _attribute(mass_element, "value", f"link {link.get('name')!r}: mass", urdf_file)
    mass_element.set("value", repr(float(new_mass_kg)))
    inertia = inertial.find("inertia")
    if inertia is None:
        inertia = ET.SubElement(inertial, "inertia")
    factor = new_mass_kg / old_mass if old_mass > 0.0 else 0.0  # a new point mass: no inertia
    for key in _INERTIA_KEYS:
        value = _attribute(inertia, key, f"link {link.get('name')!r}: inertia", urdf_file)
        inertia.set(key, repr(value * factor))


def apply_mass_model(
    mass_model: MassModel,
    links: Mapping[str, ET.Element],
    moving_links: Sequence[str],
    urdf_file: Path,
    links_with_geometry: frozenset[str] = frozenset(),
) -> None:
    """Rescale the moving links' ``<inertial>`` elements in place as ``mass_model`` says.

    Parameters
    ----------
    mass_model
        The mass model (``kind="urdf"``: nothing changes).
    links
        The URDF's ``<link>`` elements by name (modified in place).
    moving_links
        Names of the links the actuated joints move.
    urdf_file
        For the messages.
    links_with_geometry
        Links with a visual or collision element.  A massless moving link without geometry
        (a frame such as ``tool0`` or ``flange``) stays massless; one with geometry needs a
        share in ``mass_model.fractions``.

    Raises
    ------
    UrdfError
        A share for a link that is not moving, shares over 1, or a moving link with geometry
        but without mass and without a share.
    """
    if mass_model.kind == "urdf":
        return
    assert mass_model.total_moving_mass_kg is not None
    total = mass_model.total_moving_mass_kg
    fractions = dict(mass_model.fractions or {})
    unknown = sorted(set(fractions) - set(moving_links))
    if unknown:
        raise UrdfError(
            f"{urdf_file}: mass fractions name links that the joints do not move: "
            f"{', '.join(unknown)}; moving links: {', '.join(moving_links)}"
        )
    urdf_masses = {}
    for name in moving_links:
        inertial = read_inertial(links[name], urdf_file)
        urdf_masses[name] = 0.0 if inertial is None else inertial.mass_kg
    frames = {
        name
        for name in moving_links
        if urdf_masses[name] <= 0.0 and name not in links_with_geometry and name not in fractions
    }
    rest = [name for name in moving_links if name not in fractions and name not in frames]
    rest_share = 1.0 - sum(fractions.values())
    if rest_share < -_FRACTION_SUM_TOLERANCE or (
        not rest and abs(rest_share) > _FRACTION_SUM_TOLERANCE
    ):
        raise UrdfError(
            f"{urdf_file}: the mass fractions sum to {1.0 - rest_share:.9g}; they must sum to "
            f"1 when every moving link is named, and to at most 1 otherwise"
        )
    massless = [name for name in rest if urdf_masses[name] <= 0.0]
    if massless:
        raise UrdfError(
            f"{urdf_file}: moving links without inertial or with zero mass cannot be scaled to "
            f"the data sheet: {', '.join(massless)}; give their share in MassModel.fractions"
        )
    rest_urdf_mass = sum(urdf_masses[name] for name in rest)
    new_masses = {name: share * total for name, share in fractions.items()}
    for name in rest:
        new_masses[name] = total * max(rest_share, 0.0) * urdf_masses[name] / rest_urdf_mass
    for name, new_mass in new_masses.items():
        _scale_inertial(links[name], new_mass, urdf_file)


class ArmMasses(Protocol):
    """What :func:`plausibility_warnings` reads of an arm (a
    :class:`~robocell_cli.physics.urdf.arm.UrdfArm`; a protocol so this module need not
    import the arm's)."""

    @property
    def urdf_file(self) -> Path:
        """The URDF file."""
        ...

    @property
    def mass_source(self) -> str:
        """Where the masses come from."""
        ...

    @property
    def moving_mass_kg(self) -> float:
        """Mass the joints move, kg."""
        ...

    @property
    def moving_link_inertials(self) -> Mapping[str, LinkInertial | None]:
        """Inertial of each moving link (None: none)."""
        ...

    @property
    def links_with_geometry(self) -> frozenset[str]:
        """Links with a visual or collision element."""
        ...


def _inertia_problem(inertia_kg_m2: FloatArray) -> str | None:
    """What is wrong with an inertia tensor physically (None: nothing)."""
    tensor = 0.5 * (inertia_kg_m2 + inertia_kg_m2.T)
    moments = np.asarray(np.linalg.eigvalsh(tensor), dtype=float)
    scale = max(float(np.abs(moments).max()), 1e-300)
    if moments[0] <= _INERTIA_TOLERANCE * scale:
        return f"is not positive definite (principal moments {_moments(moments)} kg m^2)"
    a, b, c = moments
    if a + b < c * (1.0 - _INERTIA_TOLERANCE):
        return (
            f"violates the triangle inequality (principal moments {_moments(moments)} kg m^2: "
            f"{a:.4g} + {b:.4g} < {c:.4g})"
        )
    return None


def _moments(moments: FloatArray) -> str:
    return ", ".join(f"{m:.4g}" for m in moments)


def plausibility_warnings(arm: ArmMasses, *, rated_payload_kg: float | None = None) -> list[str]:
    """Warnings about placeholder or implausible masses of a loaded arm, each with numbers.

    Checked: a moving link with geometry but no inertial or zero mass (links without
    geometry, such as ``tool0`` or ``flange`` frames, are skipped); every moving link of the
    same mass (a placeholder pattern); an inertia tensor that is not positive definite or
    violates the triangle inequality of its principal moments; and, given the rated
    payload, a moving mass outside 2-10 x the payload (the range of industrial arms).

    Parameters
    ----------
    arm
        The loaded arm (its masses after its :class:`MassModel`).
    rated_payload_kg
        The robot's rated payload; ``None``: the mass ratio is not checked.

    Returns
    -------
    list of str
        Empty if nothing looks wrong.
    """
    warnings: list[str] = []
    source = arm.mass_source
    massive: dict[str, float] = {}
    for name, inertial in arm.moving_link_inertials.items():
        if inertial is None or inertial.mass_kg <= 0.0:
            if name in arm.links_with_geometry:
                what = "no inertial" if inertial is None else f"mass {inertial.mass_kg:g} kg"
                warnings.append(
                    f"{arm.urdf_file}: moving link {name!r} has {what} ({source}); the "
                    "dynamics then ignore its mass"
                )
            continue
        massive[name] = inertial.mass_kg
        problem = _inertia_problem(inertial.inertia_kg_m2)
        if problem is not None:
            warnings.append(f"{arm.urdf_file}: the inertia of link {name!r} {problem}")
    masses = list(massive.values())
    if len(masses) >= 3 and max(masses) - min(masses) <= 1e-9 * max(masses):
        warnings.append(
            f"{arm.urdf_file}: all {len(masses)} moving links have the same mass "
            f"({masses[0]:g} kg each): a placeholder, not the real arm ({source}); use "
            "MassModel(kind='data_sheet', ...)"
        )
    if rated_payload_kg is not None and rated_payload_kg > 0.0:
        ratio = arm.moving_mass_kg / rated_payload_kg
        low, high = PLAUSIBLE_MASS_TO_PAYLOAD_RATIO
        if not low <= ratio <= high:
            warnings.append(
                f"{arm.urdf_file}: moving mass {format_kg(arm.moving_mass_kg)} kg is "
                f"{ratio:.3g} x the rated payload {format_kg(rated_payload_kg)} kg; industrial "
                f"arms move about {low:g}-{high:g} x their payload ({source})"
            )
    return warnings

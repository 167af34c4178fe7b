"""Test URDFs written in code: a 7-joint arm of boxes, and the kr210 export."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

#: Link i of the 7-joint arm: (mass kg, length along x m); its COM sits at 0.4 x length.
SEVEN_LINKS: tuple[tuple[float, float], ...] = (
    (12.0, 0.1),
    (9.0, 0.5),
    (6.0, 0.2),
    (5.0, 0.4),
    (3.0, 0.15),
    (2.0, 0.2),
    (1.0, 0.1),
)
#: Joint axes: A1 yaw, then pitch and roll alternating; the last joint is continuous.
SEVEN_AXES: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 1.0),
    (0.0, 1.0, 0.0),
    (1.0, 0.0, 0.0),
    (0.0, 1.0, 0.0),
    (1.0, 0.0, 0.0),
    (0.0, 1.0, 0.0),
    (1.0, 0.0, 0.0),
)
COM_SHARE = 0.4
BASE_HEIGHT_M = 0.3
BOX_SIDE_M = 0.08


@dataclass(frozen=True)
class SevenAxisOptions:
    """Variations of the 7-joint test arm."""

    masses_kg: Sequence[float] | None = None  # None: SEVEN_LINKS' masses
    without_inertial: frozenset[str] = frozenset()
    inertia_override: Mapping[str, tuple[float, float, float]] | None = None  # ixx, iyy, izz
    mesh_link: str | None = None  # this link's collision is a mesh file instead of a box
    mesh_uri: str = "meshes/link.stl"


def seven_axis_urdf(directory: Path, options: SevenAxisOptions = SevenAxisOptions()) -> Path:
    """Write the 7-joint arm (boxes along x, stretched along +x at q = 0)."""
    lines = ['<?xml version="1.0"?>', '<robot name="seven">', '  <link name="base_link"/>']
    masses = options.masses_kg or [m for m, _ in SEVEN_LINKS]
    for i, ((_, length), mass) in enumerate(zip(SEVEN_LINKS, masses, strict=True)):
        name = f"link{i + 1}"
        lines.append(f'  <link name="{name}">')
        if name not in options.without_inertial:
            side = BOX_SIDE_M
            ixx = mass * 2 * side**2 / 12
            iyy = izz = mass * (side**2 + length**2) / 12
            if options.inertia_override and name in options.inertia_override:
                ixx, iyy, izz = options.inertia_override[name]
            lines.append(
                f'    <inertial><origin xyz="{COM_SHARE * length} 0 0"/><mass value="{mass}"/>'
                f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/>'
                "</inertial>"
            )
        if name == options.mesh_link:
            geometry = f'<mesh filename="{options.mesh_uri}"/>'
        else:
            geometry = f'<box size="{length} {BOX_SIDE_M} {BOX_SIDE_M}"/>'
        lines.append(
            f'    <collision><origin xyz="{length / 2} 0 0"/><geometry>{geometry}</geometry>'
            "</collision>"
        )
        lines.append("  </link>")
    lines.append('  <link name="tool0"/>')
    parent, offset = "base_link", (0.0, 0.0, BASE_HEIGHT_M)
    for i, (_, length) in enumerate(SEVEN_LINKS):
        kind = "continuous" if i == 6 else "revolute"
        limit = (
            '<limit effort="50" velocity="3.0"/>'
            if kind == "continuous"
            else '<limit lower="-2.5" upper="2.5" effort="100"'
            + (' velocity="2.0"/>' if i != 3 else ' velocity="0"/>')
        )
        axis = " ".join(str(v) for v in SEVEN_AXES[i])
        lines.append(
            f'  <joint name="j{i + 1}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="link{i + 1}"/><origin xyz="{offset[0]} {offset[1]} {offset[2]}"/>'
            f'<axis xyz="{axis}"/>{limit}</joint>'
        )
        parent, offset = f"link{i + 1}", (length, 0.0, 0.0)
    lines.append(
        f'  <joint name="tool0_joint" type="fixed"><parent link="{parent}"/>'
        f'<child link="tool0"/><origin xyz="{offset[0]} 0 0"/></joint>'
    )
    lines.append("</robot>")
    path = directory / "seven.urdf"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def stretched_gravity_torque_nm(masses_kg: Sequence[float], gravity_m_s2: float) -> float:
    """Torque j2 (the first pitch joint, axis +y) applies at q = 0: -sum m g x, x from j2."""
    x_joint, torque = 0.0, 0.0
    for i, ((_, length), mass) in enumerate(zip(SEVEN_LINKS, masses_kg, strict=True)):
        if i >= 1:  # links outboard of j2, which sits at link1's end
            torque -= mass * gravity_m_s2 * (x_joint + COM_SHARE * length)
            x_joint += length
    return torque

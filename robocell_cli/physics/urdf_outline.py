"""What a URDF file declares, read with the standard library: joints, links, meshes, frames.

The cell format checks a robot's URDF at load time (its joints, its TCP frame, that every
collision mesh resolves to a file) without Pinocchio, so a cell with a wrong joint name or a
missing mesh is a located error even where the optional extra ``robocell[urdf]`` is not
installed.  The simulator itself parses the file with Pinocchio
(:mod:`robocell_cli.physics.urdf`).

URIs resolve as ROS does: ``package://NAME/rest`` against the directory given for package
``NAME``, ``file://`` and plain paths against the URDF's own directory.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import unquote

from robocell_cli.errors import InputError
from robocell_cli.io import read_text

MOVABLE_JOINT_TYPES = ("revolute", "continuous", "prismatic")
"""URDF joint types a controller moves (``fixed``, ``floating``, ``planar`` are not axes)."""

MAX_URDF_DEPTH = 64
"""Deepest XML nesting accepted in a URDF (a real one nests 4-5 levels)."""


class UrdfOutlineError(ValueError):
    """A URDF that cannot be read, or a URI in it that does not resolve."""


@dataclass(frozen=True)
class UrdfJoint:
    """One ``<joint>``: name, type, parent and child link."""

    name: str
    type: str
    parent: str
    child: str


@dataclass(frozen=True)
class UrdfOutline:
    """The parts of a URDF the cell format checks.

    Attributes
    ----------
    file
        The URDF file.
    joints
        Every joint, in file order.
    links
        Every link name, in file order.
    collision_meshes
        ``(link, uri)`` of every ``<collision>`` mesh.
    velocity_limits
        Each joint's ``<limit velocity>`` (rad/s or m/s) where it gives one.
    """

    file: Path
    joints: tuple[UrdfJoint, ...]
    links: tuple[str, ...]
    collision_meshes: tuple[tuple[str, str], ...]
    velocity_limits: dict[str, float]

    @property
    def movable_joints(self) -> tuple[str, ...]:
        """Names of the joints a controller moves, in file order."""
        return tuple(j.name for j in self.joints if j.type in MOVABLE_JOINT_TYPES)


def _depth(element: ElementTree.Element, limit: int) -> int:
    deepest = 1
    stack = [(element, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        if depth > limit:
            return depth
        stack.extend((child, depth + 1) for child in node)
    return deepest


def read_outline(file: Path) -> UrdfOutline:
    """Read the joints, links and collision meshes of the URDF ``file``.

    Raises
    ------
    UrdfOutlineError
        If the file is missing, not XML, nested too deep, or not a ``<robot>``.
    """
    if not file.is_file():
        raise UrdfOutlineError(f"URDF file {str(file)!r} does not exist")
    # a cell is validated again after its measurements and in every batch worker: read each
    # file once while it is unchanged
    stat = file.stat()
    key = (str(file.resolve()), stat.st_mtime_ns, stat.st_size)
    cached = _OUTLINES.get(key)
    if cached is not None:
        return cached
    outline = _read_outline(file)
    _OUTLINES[key] = outline
    return outline


_OUTLINES: dict[tuple[str, int, int], UrdfOutline] = {}
"""Outlines read, by (resolved path, modification time, size)."""


def _read_outline(file: Path) -> UrdfOutline:
    try:
        text = read_text(file)
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as exc:
        raise UrdfOutlineError(f"URDF file {str(file)!r} is not valid XML: {exc}") from None
    except InputError as exc:
        raise UrdfOutlineError(f"URDF file {str(file)!r} cannot be read: {exc}") from None
    if _depth(root, MAX_URDF_DEPTH) > MAX_URDF_DEPTH:
        raise UrdfOutlineError(f"URDF file {str(file)!r} nests deeper than {MAX_URDF_DEPTH} levels")
    if root.tag != "robot":
        raise UrdfOutlineError(
            f"URDF file {str(file)!r}: the root element is <{root.tag}>, not <robot>"
        )
    joints = []
    velocities: dict[str, float] = {}
    for element in root.findall("joint"):
        limit = element.find("limit")
        if limit is not None and limit.get("velocity") is not None:
            try:
                velocities[element.get("name", "")] = float(limit.get("velocity", ""))
            except ValueError:
                raise UrdfOutlineError(
                    f"URDF file {str(file)!r}: joint {element.get('name')!r} has a velocity "
                    f"limit {limit.get('velocity')!r} that is not a number"
                ) from None
        parent, child = element.find("parent"), element.find("child")
        joints.append(
            UrdfJoint(
                element.get("name", ""),
                element.get("type", ""),
                parent.get("link", "") if parent is not None else "",
                child.get("link", "") if child is not None else "",
            )
        )
    links = tuple(element.get("name", "") for element in root.findall("link"))
    meshes = []
    for link in root.findall("link"):
        for collision in link.findall("collision"):
            for mesh in collision.iter("mesh"):
                meshes.append((link.get("name", ""), mesh.get("filename", "")))
    return UrdfOutline(file, tuple(joints), links, tuple(meshes), velocities)


def resolve_uri(uri: str, urdf_file: Path, packages: Mapping[str, Path]) -> Path:
    """The file a mesh URI of ``urdf_file`` names: ``package://name/rest`` in
    ``packages[name]``, ``file:///abs`` that absolute path, a plain path relative to the
    URDF's directory (or absolute).

    Raises
    ------
    UrdfOutlineError
        For a ``package://`` name not among ``packages``, or another URI scheme.
    """
    if uri.startswith("package://"):
        name, _, rest = uri[len("package://") :].partition("/")
        if name not in packages:
            known = ", ".join(sorted(packages)) or "none"
            raise UrdfOutlineError(
                f"mesh {uri!r}: package {name!r} is not among the packages given ({known})"
            )
        return Path(packages[name]) / rest
    if uri.startswith("file://"):
        return Path(unquote(uri[len("file://") :]))
    if "://" in uri:
        raise UrdfOutlineError(f"mesh {uri!r}: only package:// and file:// URIs are read")
    path = Path(uri)
    return path if path.is_absolute() else urdf_file.parent / path


def missing_meshes(outline: UrdfOutline, packages: Mapping[str, Path]) -> list[str]:
    """One message per collision mesh of ``outline`` that does not resolve to a file."""
    problems = []
    for link, uri in outline.collision_meshes:
        try:
            path = resolve_uri(uri, outline.file, packages)
        except UrdfOutlineError as exc:
            problems.append(f"link {link!r}: {exc}")
            continue
        if not path.is_file():
            problems.append(
                f"link {link!r}: mesh {uri!r} resolves to {str(path)!r}, which is missing"
            )
    return problems

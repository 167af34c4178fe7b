"""write_urdf: the files it writes, its STL boxes and its rotated frames."""

from __future__ import annotations

import math
import struct
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from robocell_cli.physics.kinematics import BasePose
from robocell_cli.physics.urdf.collision import UrdfBody, pair_distances
from robocell_cli.physics.urdf.export import box_stl_bytes, matrix_to_rpy, rpy_to_matrix
from tests.physics.urdf.conftest import PACKAGE, Export

pinocchio = pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")
coal = pytest.importorskip("coal", reason="needs the optional extra robocell[urdf]")


def test_layout_and_mesh_references(kr210_export: Export) -> None:
    root = kr210_export.packages[PACKAGE]
    assert kr210_export.urdf_file == root / "urdf" / "kr210-r2700.urdf"
    tree = ET.parse(kr210_export.urdf_file).getroot()
    uris = {m.get("filename") for m in tree.iter("mesh")}
    names = ["base_link", *(f"link{k}" for k in range(1, 7))]
    assert uris == {f"package://{PACKAGE}/meshes/{name}.stl" for name in names}
    for name in names:
        assert (root / "meshes" / f"{name}.stl").is_file()
    joints = {j.get("name"): j.get("type") for j in tree.iter("joint")}
    assert joints == {**{f"A{k}": "revolute" for k in range(1, 7)}, "tool0_joint": "fixed"}


def test_stl_box_is_a_closed_outward_box(tmp_path: Path) -> None:
    lower, upper = np.array([-0.1, -0.2, 0.0]), np.array([0.3, 0.2, 0.5])
    data = box_stl_bytes(lower, upper)
    (count,) = struct.unpack_from("<I", data, 80)
    assert count == 12
    assert len(data) == 84 + 50 * 12
    centre = 0.5 * (lower + upper)
    for k in range(count):
        values = struct.unpack_from("<12f", data, 84 + 50 * k)
        normal, v0 = np.array(values[:3]), np.array(values[3:6])
        v1, v2 = np.array(values[6:9]), np.array(values[9:12])
        np.testing.assert_allclose(np.cross(v1 - v0, v2 - v0) @ normal > 0, True)
        assert normal @ (v0 - centre) > 0.0  # outward
    path = tmp_path / "box.stl"
    path.write_bytes(data)
    mesh = coal.MeshLoader().load(str(path), np.ones(3))
    assert (mesh.num_vertices, mesh.num_tris) == (8, 12)
    mesh.computeLocalAABB()
    np.testing.assert_allclose(mesh.aabb_local.min_, lower, atol=1e-7)
    np.testing.assert_allclose(mesh.aabb_local.max_, upper, atol=1e-7)


def test_rpy_round_trip() -> None:
    rpy = (0.4, -1.1, 2.7)
    rotation = rpy_to_matrix(rpy)
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(matrix_to_rpy(rotation), rpy, atol=1e-12)


def test_rotated_export_has_rotated_origins(kr210_rotated_export: Export) -> None:
    tree = ET.parse(kr210_rotated_export.urdf_file).getroot()
    for joint in tree.iter("joint"):
        origin = joint.find("origin")
        assert origin is not None
        assert any(abs(float(v)) > 0.01 for v in origin.get("rpy", "0 0 0").split())


def test_rotated_export_places_the_same_collision_boxes(
    kr210_export: Export, kr210_rotated_export: Export
) -> None:
    plain, rotated = kr210_export.load(), kr210_rotated_export.load()
    rng = np.random.default_rng(8)
    q = rng.uniform(-math.pi / 2, math.pi / 2, size=(12, 6))
    base = BasePose(x_m=2.6, y_m=0.5, yaw_deg=160.0)
    d_plain = pair_distances(UrdfBody(plain), q, UrdfBody.placed(plain, base), q, clearance_m=9.0)
    d_rotated = pair_distances(
        UrdfBody(rotated), q, UrdfBody.placed(rotated, base), q, clearance_m=9.0
    )
    np.testing.assert_allclose(d_rotated, d_plain, atol=1e-6)
    assert rotated.self_collision_pairs == plain.self_collision_pairs

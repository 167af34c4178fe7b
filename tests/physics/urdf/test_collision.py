"""coal collision checks: two exported arms, obstacles, capsule robots, self collision."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robocell_cli.physics.collision import PlacedRobot, robot_distances
from robocell_cli.physics.kinematics import BasePose
from robocell_cli.physics.urdf import UrdfError
from robocell_cli.physics.urdf.arm import UrdfArm, load_arm
from robocell_cli.physics.urdf.collision import (
    CapsuleBody,
    Obstacle,
    UrdfBody,
    load_obstacle_geometry,
    obstacle_distances,
    pair_distances,
    self_distances,
)
from robocell_cli.physics.urdf.export import box_stl_bytes
from tests.physics.urdf.conftest import Export
from tests.physics.urdf.helpers import SevenAxisOptions, seven_axis_urdf

pinocchio = pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")

FORWARD = np.radians([0.0, -40.0, 20.0, 0.0, 30.0, 0.0])  # reaching forward, TCP at x 2.8 m
HOME = np.radians([0.0, -90.0, 90.0, 0.0, 0.0, 0.0])
TURNED_AWAY = FORWARD + np.radians([90.0, 0.0, 0.0, 0.0, 0.0, 0.0])
FACING = 180.0  # yaw of the second robot, deg: facing the first


def _facing(arm: UrdfArm, distance_m: float) -> tuple[UrdfBody, UrdfBody]:
    return UrdfBody(arm), UrdfBody.placed(arm, BasePose(x_m=distance_m, yaw_deg=FACING))


def test_two_arms_collide_close_and_not_far(kr210_arm: UrdfArm) -> None:
    q = np.array([FORWARD])
    near_a, near_b = _facing(kr210_arm, 1.5)
    assert pair_distances(near_a, q, near_b, q)[0] < 0.0
    far_a, far_b = _facing(kr210_arm, 8.0)
    assert pair_distances(far_a, q, far_b, q)[0] == np.inf
    # a clearance larger than the gap reports the gap
    gap = pair_distances(far_a, q, far_b, q, clearance_m=5.0)[0]
    assert 0.0 < gap < 5.0


def test_box_obstacle_in_front(kr210_arm: UrdfArm) -> None:
    tcp = kr210_arm.tcp_positions(FORWARD)[0]
    pose = (float(tcp[0]), float(tcp[1]), float(tcp[2]), 0.0, 0.0, 0.0)
    box = Obstacle("box", "box", size_m=(0.6, 0.6, 0.6), pose=pose)
    other = Obstacle("far", "box", size_m=(1.0, 1.0, 1.0), pose=(-5.0, 0.0, 0.5, 0.0, 0.0, 0.0))
    body = UrdfBody(kr210_arm)
    distances, which = obstacle_distances(body, np.array([FORWARD, TURNED_AWAY]), [other, box])
    assert distances[0] < 0.0
    assert which.tolist() == [1, -1]
    assert distances[1] == np.inf


def test_mesh_obstacle_equals_box_obstacle(kr210_arm: UrdfArm, tmp_path: Path) -> None:
    stl = tmp_path / "box.stl"
    stl.write_bytes(box_stl_bytes(np.full(3, -0.3), np.full(3, 0.3)))
    tcp = kr210_arm.tcp_positions(FORWARD)[0]
    pose = (float(tcp[0]) + 0.5, float(tcp[1]), float(tcp[2]), 0.2, 0.1, 0.3)
    box = Obstacle("box", "box", size_m=(0.6, 0.6, 0.6), pose=pose)
    mesh = Obstacle("mesh", "mesh", mesh_file=stl, pose=pose)
    q = np.array([FORWARD, TURNED_AWAY, HOME])
    d_box, _ = obstacle_distances(UrdfBody(kr210_arm), q, [box], clearance_m=1.0)
    d_mesh, _ = obstacle_distances(UrdfBody(kr210_arm), q, [mesh], clearance_m=1.0)
    np.testing.assert_allclose(d_mesh, d_box, atol=1e-6)  # the STL is float32
    with pytest.raises(UrdfError, match="not found"):
        load_obstacle_geometry(Obstacle("gone", "mesh", mesh_file=tmp_path / "gone.stl"))
    with pytest.raises(UrdfError, match="size_m > 0"):
        load_obstacle_geometry(Obstacle("flat", "box", size_m=(1.0, 0.0, 1.0)))


def test_capsule_body_reproduces_the_built_in_capsule_distances(kr210_export: Export) -> None:
    model = kr210_export.model
    first = PlacedRobot("a", model)
    second = PlacedRobot("b", model, BasePose(x_m=3.2, y_m=0.4, yaw_deg=170.0))
    rng = np.random.default_rng(4)
    q_a = HOME + np.radians(rng.uniform(-40.0, 40.0, size=(20, 6)))
    q_b = HOME + np.radians(rng.uniform(-40.0, 40.0, size=(20, 6)))
    built_in = robot_distances(first, q_a, second, q_b)
    coal_distances = pair_distances(
        CapsuleBody.of(first), q_a, CapsuleBody.of(second), q_b, clearance_m=10.0
    )
    np.testing.assert_allclose(coal_distances, built_in, atol=1e-6)


def test_capsule_and_urdf_bodies_agree_on_contact(kr210_arm: UrdfArm, kr210_export: Export) -> None:
    model = kr210_export.model
    cases = [
        (1.5, FORWARD, FORWARD),
        (3.0, FORWARD, FORWARD),
        (3.0, HOME, HOME),
        (5.0, FORWARD, FORWARD),
        (8.0, HOME, FORWARD),
        (2.5, TURNED_AWAY, HOME),
    ]
    capsule_contact, urdf_contact, gaps = [], [], []
    for x, q_a, q_b in cases:
        base = BasePose(x_m=x, yaw_deg=FACING)
        a, b = PlacedRobot("a", model), PlacedRobot("b", model, base)
        gap = robot_distances(a, q_a, b, q_b)[0]
        gaps.append(gap)
        capsule_contact.append(
            pair_distances(CapsuleBody.of(a), q_a, CapsuleBody.of(b), q_b)[0] < 0.0
        )
        urdf_contact.append(
            pair_distances(UrdfBody(kr210_arm), q_a, UrdfBody.placed(kr210_arm, base), q_b)[0] < 0.0
        )
    assert min(abs(g) for g in gaps) > 0.2  # clearly separated or clearly in contact
    assert capsule_contact == urdf_contact
    assert True in urdf_contact and False in urdf_contact
    # mixed: the built-in capsule robot against the URDF arm
    base = BasePose(x_m=1.5, yaw_deg=FACING)
    mixed = pair_distances(
        UrdfBody(kr210_arm), FORWARD, CapsuleBody.of(PlacedRobot("b", model, base)), FORWARD
    )
    assert mixed[0] < 0.0


def test_self_collision_pairs_exclude_adjacent_links(kr210_arm: UrdfArm) -> None:
    links = kr210_arm.geometry_links
    assert links == ("base_link", "link1", "link2", "link3", "link4", "link5", "link6")
    chain = list(links)
    pairs = {(links[i], links[j]) for i, j in kr210_arm.self_collision_pairs}
    assert pairs, "some pairs remain to be checked"
    for first, second in pairs:
        assert abs(chain.index(first) - chain.index(second)) >= 2
    assert ("link2", "link5") in pairs  # the upper arm against the wrist


def test_self_collision_at_a_reasonable_pose_and_folded(kr210_arm: UrdfArm) -> None:
    body = UrdfBody(kr210_arm)
    folded = np.radians([0.0, -90.0, 150.0, 0.0, 0.0, 0.0])  # A3 folded back into the upper arm
    distances = self_distances(body, np.array([HOME, FORWARD, folded]))
    assert distances[0] == np.inf
    assert distances[1] == np.inf
    assert distances[2] < 0.0


def test_exact_meshes_and_confirmation(kr210_export: Export) -> None:
    meshes = kr210_export.load(collision="meshes")
    hulls = kr210_export.load()
    q = np.array([FORWARD, HOME])
    for distance in (1.5, 8.0):
        mesh_a, mesh_b = _facing(meshes, distance)
        hull_a, hull_b = _facing(hulls, distance)
        mesh_d = pair_distances(mesh_a, q, mesh_b, q)
        hull_d = pair_distances(hull_a, q, hull_b, q)
        confirmed = pair_distances(hull_a, q, hull_b, q, confirm_with_meshes=True)
        # box meshes are their own hulls: the same verdicts
        np.testing.assert_array_equal(mesh_d < 0.0, hull_d < 0.0)
        np.testing.assert_array_equal(confirmed < 0.0, hull_d < 0.0)
    folded = np.radians([[0.0, -90.0, 150.0, 0.0, 0.0, 0.0]])
    assert self_distances(UrdfBody(meshes), folded)[0] < 0.0


def test_geometry_placements_follow_the_links(kr210_arm: UrdfArm) -> None:
    placements = kr210_arm.geometry_placements(np.array([HOME, FORWARD]))
    assert placements.shape == (2, len(kr210_arm.geometry_names), 4, 4)
    np.testing.assert_allclose(placements[:, 0], np.broadcast_to(np.eye(4), (2, 4, 4)))
    np.testing.assert_allclose(placements[..., 3, :], np.broadcast_to([0, 0, 0, 1.0], (2, 7, 4)))


def _u_shaped_stl(path: Path) -> None:
    """A U of three boxes in the x-y plane, open towards +y: its hull covers the gap."""
    boxes = [
        ((-0.25, -0.05, -0.05), (0.25, 0.0, 0.05)),
        ((-0.25, 0.0, -0.05), (-0.2, 0.4, 0.05)),
        ((0.2, 0.0, -0.05), (0.25, 0.4, 0.05)),
    ]
    chunks = [box_stl_bytes(np.array(lo), np.array(hi)) for lo, hi in boxes]
    path.write_bytes(
        chunks[0][:80]
        + (12 * len(chunks)).to_bytes(4, "little")
        + b"".join(chunk[84:] for chunk in chunks)
    )


def test_hull_contact_confirmed_or_dropped_by_the_exact_mesh(tmp_path: Path) -> None:
    (tmp_path / "meshes").mkdir()
    _u_shaped_stl(tmp_path / "meshes" / "link.stl")
    urdf = seven_axis_urdf(tmp_path, SevenAxisOptions(mesh_link="link2"))
    hulls, meshes = load_arm(urdf), load_arm(urdf, collision="meshes")
    # link2's mesh centre sits at (0.35, 0, 0.3) at q = 0: a small box in the U's gap
    in_gap = Obstacle("in gap", "box", size_m=(0.1, 0.1, 0.1), pose=(0.35, 0.25, 0.3, 0, 0, 0))
    on_arm = Obstacle("on arm", "box", size_m=(0.1, 0.1, 0.1), pose=(0.15, 0.25, 0.3, 0, 0, 0))
    q = np.zeros((1, 7))
    assert obstacle_distances(UrdfBody(hulls), q, [in_gap])[0][0] < 0.0
    assert obstacle_distances(UrdfBody(meshes), q, [in_gap])[0][0] == np.inf
    confirmed, which = obstacle_distances(UrdfBody(hulls), q, [in_gap], confirm_with_meshes=True)
    assert confirmed[0] == np.inf and which[0] == -1
    # a real contact of the meshes stays, with the hulls' (negative) depth
    for arm in (hulls, meshes):
        depth = obstacle_distances(UrdfBody(arm), q, [on_arm], confirm_with_meshes=True)[0][0]
        assert depth < 0.0

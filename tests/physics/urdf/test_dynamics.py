"""UrdfArm dynamics and kinematics against a second method: the built-in model, by hand."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from robocell_cli.physics.dynamics import inverse_dynamics
from robocell_cli.physics.kinematics import tcp_positions
from robocell_cli.physics.model import STANDARD_GRAVITY_M_S2
from robocell_cli.physics.urdf.arm import UrdfArm, load_arm
from tests.physics.urdf.conftest import Export
from tests.physics.urdf.helpers import (
    SEVEN_LINKS,
    seven_axis_urdf,
    stretched_gravity_torque_nm,
)

pinocchio = pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")

N_SAMPLES = 50
RELATIVE_TOLERANCE = 1e-9


def _samples(seed: int = 7) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = rng.uniform(-math.pi, math.pi, size=(N_SAMPLES, 6))
    qd = rng.uniform(-2.0, 2.0, size=(N_SAMPLES, 6))
    qdd = rng.uniform(-5.0, 5.0, size=(N_SAMPLES, 6))
    return q, qd, qdd


def _assert_torques_close(actual: np.ndarray, expected: np.ndarray) -> None:
    # relative to each sample's largest torque: near-zero entries have only rounding left
    scale = np.abs(expected).max(axis=1, keepdims=True)
    assert np.all(np.abs(actual - expected) <= RELATIVE_TOLERANCE * scale)


@pytest.fixture(params=["plain", "rotated_origins"])
def export(
    request: pytest.FixtureRequest, kr210_export: Export, kr210_rotated_export: Export
) -> Export:
    return kr210_export if request.param == "plain" else kr210_rotated_export


def test_inverse_dynamics_equals_built_in_model_without_payload(export: Export) -> None:
    arm = export.load()
    q, qd, qdd = _samples()
    expected = inverse_dynamics(export.model, q, qd, qdd)
    _assert_torques_close(arm.inverse_dynamics(q, qd, qdd), expected)


def test_inverse_dynamics_equals_built_in_model_with_payload(export: Export) -> None:
    arm = export.load()
    q, qd, qdd = _samples(seed=11)
    com_in_tcp = np.array([0.05, -0.08, 0.12])
    inertia = np.array([[4.0, 0.3, -0.2], [0.3, 6.0, 0.1], [-0.2, 0.1, 5.0]])
    expected = inverse_dynamics(
        export.model,
        q,
        qd,
        qdd,
        payload_kg=150.0,
        payload_com_m=np.asarray(export.model.tool_tcp_m) + com_in_tcp,  # built-in: flange frame
        payload_inertia_kg_m2=inertia,
    )
    actual = arm.inverse_dynamics(
        q, qd, qdd, payload_kg=150.0, payload_com_m=com_in_tcp, payload_inertia_kg_m2=inertia
    )
    _assert_torques_close(actual, expected)


def test_tcp_positions_equal_built_in_kinematics(export: Export) -> None:
    arm = export.load()
    q, _, _ = _samples(seed=3)
    assert arm.tcp_frame == "tool0"
    np.testing.assert_allclose(arm.tcp_positions(q), tcp_positions(export.model, q), atol=1e-9)


def test_tcp_frame_with_offset_equals_the_tool_tcp(kr210_export: Export) -> None:
    arm = kr210_export.load(tcp_frame="link6", tcp_offset_m=kr210_export.model.tool_tcp_m)
    q, _, _ = _samples(seed=5)
    np.testing.assert_allclose(
        arm.tcp_positions(q), tcp_positions(kr210_export.model, q), atol=1e-9
    )


def test_gravity_torques_and_gravity_switch(kr210_export: Export) -> None:
    arm = kr210_export.load()
    q, _, _ = _samples(seed=9)
    model = kr210_export.model
    expected = inverse_dynamics(
        model, q, 0 * q, 0 * q, payload_kg=20.0, payload_com_m=model.tool_tcp_m
    )  # a point payload at the TCP; the built-in model places it in the flange frame
    _assert_torques_close(arm.gravity_torques(q, payload_kg=20.0), expected)
    assert np.all(arm.gravity_torques(q, gravity_m_s2=0.0) == 0.0)


def test_payload_models_are_cached(kr210_export: Export) -> None:
    arm = kr210_export.load()
    q, _, _ = _samples()
    first = arm.gravity_torques(q, payload_kg=10.0)
    again = arm.gravity_torques(q, payload_kg=10.0)
    assert len(arm._payload_models) == 1
    np.testing.assert_array_equal(first, again)


def test_limits_and_masses_from_the_urdf(kr210_export: Export) -> None:
    arm = kr210_export.load()
    model = kr210_export.model
    assert arm.joint_names == ("A1", "A2", "A3", "A4", "A5", "A6")
    assert arm.n_joints == 6
    np.testing.assert_allclose(arm.position_limits_rad[:, 0], model.lower_limits_rad)
    np.testing.assert_allclose(arm.position_limits_rad[:, 1], model.upper_limits_rad)
    np.testing.assert_allclose(arm.velocity_limits_rad_s, model.max_speed_rad_s)
    assert np.all(np.isnan(arm.effort_limits_nm))  # the export knows no effort limit
    assert arm.moving_mass_kg == pytest.approx(model.moving_mass_kg, rel=1e-12)
    assert arm.link_masses_kg == {link.name: link.mass_kg for link in model.links}
    assert arm.mass_source == "URDF inertials"


def _seven(tmp_path: Path) -> Path:
    return seven_axis_urdf(tmp_path)


def test_seven_joint_arm_gravity_torque_by_hand(tmp_path: Path) -> None:
    arm = load_arm(_seven(tmp_path))
    assert arm.n_joints == 7
    assert arm.joint_names == tuple(f"j{k}" for k in range(1, 8))
    masses = [m for m, _ in SEVEN_LINKS]
    tau = arm.gravity_torques(np.zeros(7))[0]
    expected = stretched_gravity_torque_nm(masses, STANDARD_GRAVITY_M_S2)
    assert tau[1] == pytest.approx(expected, rel=1e-9)
    assert arm.tcp_frame == "tool0"
    np.testing.assert_allclose(
        arm.tcp_positions(np.zeros(7))[0],
        [sum(length for _, length in SEVEN_LINKS), 0.0, 0.3],
        atol=1e-12,
    )


def test_seven_joint_limits_continuous_and_missing_velocity(tmp_path: Path) -> None:
    arm = load_arm(_seven(tmp_path))
    assert arm.position_limits_rad[6].tolist() == [-math.inf, math.inf]  # continuous
    assert arm.position_limits_rad[0].tolist() == [-2.5, 2.5]
    assert math.isnan(arm.velocity_limits_rad_s[3])  # velocity="0": unknown
    assert arm.velocity_limits_rad_s[6] == 3.0
    assert arm.effort_limits_nm.tolist() == [100.0] * 6 + [50.0]


def test_continuous_joint_angle_is_an_angle(tmp_path: Path) -> None:
    # j7 (continuous, about x along the last link) turning does not move the TCP on its axis
    arm = load_arm(_seven(tmp_path), tcp_frame="tool0", tcp_offset_m=(0.0, 0.1, 0.0))
    q = np.zeros((2, 7))
    q[1, 6] = math.pi / 2
    tcp = arm.tcp_positions(q)
    np.testing.assert_allclose(tcp[1] - tcp[0], [0.0, -0.1, 0.1], atol=1e-12)


def test_locked_joints_and_controller_order(tmp_path: Path) -> None:
    urdf = _seven(tmp_path)
    full = load_arm(urdf)
    rng = np.random.default_rng(2)
    q, qd, qdd = rng.normal(size=(3, 10, 7))
    q[:, 6] = qd[:, 6] = qdd[:, 6] = 0.0  # j7 locked at 0 in the reduced arm
    reduced = load_arm(urdf, joints=[f"j{k}" for k in range(1, 7)])
    assert reduced.n_joints == 6
    np.testing.assert_allclose(
        reduced.inverse_dynamics(q[:, :6], qd[:, :6], qdd[:, :6]),
        full.inverse_dynamics(q, qd, qdd)[:, :6],
        rtol=1e-12,
        atol=1e-9,
    )
    order = [6, 0, 3, 1, 2, 5, 4]
    permuted = load_arm(urdf, joints=[f"j{k + 1}" for k in order])
    assert permuted.joint_names == tuple(f"j{k + 1}" for k in order)
    np.testing.assert_allclose(
        permuted.inverse_dynamics(q[:, order], qd[:, order], qdd[:, order]),
        full.inverse_dynamics(q, qd, qdd)[:, order],
        rtol=1e-12,
        atol=1e-9,
    )
    np.testing.assert_allclose(permuted.tcp_positions(q[:, order]), full.tcp_positions(q))


def test_pose_shape_is_checked(kr210_arm: UrdfArm) -> None:
    with pytest.raises(ValueError, match=r"shape \(N, 6\)"):
        kr210_arm.tcp_positions(np.zeros((3, 7)))


@pytest.mark.parametrize("which", ["plain", "rotated", "seven"])
def test_numpy_kinematics_equal_pinocchio(
    which: str, kr210_export: Export, kr210_rotated_export: Export, tmp_path: Path
) -> None:
    if which == "seven":
        arm = load_arm(_seven(tmp_path))  # with a continuous joint
    else:
        arm = (kr210_export if which == "plain" else kr210_rotated_export).load()
    assert arm._chain is not None  # the vectorised path is taken
    q = np.random.default_rng(6).uniform(-4.0, 4.0, size=(25, arm.n_joints))
    np.testing.assert_allclose(
        arm.joint_transforms(q), arm._pinocchio_joint_transforms(q), rtol=0.0, atol=1e-12
    )
    # geometry placements against Pinocchio's own geometry update
    config = arm._configurations(q)
    expected = np.empty((q.shape[0], len(arm.geometry_names), 4, 4))
    for k in range(q.shape[0]):
        pinocchio.updateGeometryPlacements(
            arm._model, arm._data, arm._geometry_model, arm._geometry_data, config[k]
        )
        for g in range(len(arm.geometry_names)):
            expected[k, g] = arm._geometry_data.oMg[g].homogeneous
    np.testing.assert_allclose(arm.geometry_placements(q), expected, rtol=0.0, atol=1e-12)

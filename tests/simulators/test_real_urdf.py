"""A real support package: ROS-Industrial's KUKA KR 210 L150 URDF with its collision meshes
(tests/fixtures/urdf/kuka_kr210_support, Apache-2.0/BSD, see its NOTICE.md).

What it exercises that our own export does not: ROS's joint conventions (A1, A4, A6 turning
the other way, A2 and A3 offset by 90 deg from the controller's), non-convex meshes of
thousands of triangles, and inertials that sum to 3.3 t of moving links (the data sheet's
robot weighs about a third of that).

Tolerances: 1e-9 m for positions computed from the file's numbers by hand (rounding of a
sum of a few terms); others are explained where used.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from robocell_cli.cell.load import cell_from_dict
from tests.conftest import FIXTURES

pytest.importorskip(
    "pinocchio", reason="needs the optional extra robocell[urdf]: pip install 'robocell[urdf]'"
)

PACKAGE = FIXTURES / "urdf" / "kuka_kr210_support"
URDF = PACKAGE / "urdf" / "kr210l150.urdf"

#: From the controller's joint values (KUKA: A1 about -z, A2 = -90 deg upper arm vertical,
#: A3 = +90 deg forearm horizontal, A4 and A6 about -x) to the URDF's (all zero there).
CONTROLLER_ANGLES = {
    "joint_a1": {"sign": -1},
    "joint_a2": {"offset_deg": 90.0},
    "joint_a3": {"offset_deg": -90.0},
    "joint_a4": {"sign": -1},
    "joint_a6": {"sign": -1},
}
HOME = [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]  # controller: upper arm up, forearm forward


def _robot(name: str, x: float, yaw: float, vertices: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "name": name,
        "model": {
            "urdf": {
                "file": str(URDF),
                "packages": {"kuka_kr210_support": str(PACKAGE)},
                "tcp": {"frame": "tool0"},
                "inertials": {"total_moving_mass_kg": 1000.0},
            },
            "drives": {"preset": "kr210-r2700"},
            "controller_angles": CONTROLLER_ANGLES,
            "payload": 50.0,
        },
        "base": {"x": x, "y": 0.0, "yaw": yaw},
        "home": HOME,
        "vertices": vertices,
    }


def _cell(distance_m: float) -> dict[str, Any]:
    reach = [0.0, -50.0, 60.0, 0.0, 20.0, 0.0]  # forward and down over the middle
    moves = [
        {"name": "reach", "operations": [{"name": "over", "joints": reach}]},
        {"name": "back", "operations": [{"name": "home", "joints": HOME}]},
    ]
    return {
        "name": "real-kr210",
        "robots": [
            _robot("left", 0.0, 0.0, [{**v, "name": f"L-{v['name']}"} for v in moves]),
            _robot("right", distance_m, 180.0, [{**v, "name": f"R-{v['name']}"} for v in moves]),
        ],
    }


def _simulator() -> Any:
    from robocell_cli.simulators.physics import PhysicsSimulator

    return PhysicsSimulator()


def test_the_tcp_at_the_urdf_zero_pose_is_the_sum_of_the_files_origins() -> None:
    """Controller HOME maps to the URDF's zero pose, where every joint origin has rpy 0:
    the TCP is the sum of joint_a1..a6's and tool0's origins, read off the file by hand."""
    cell = cell_from_dict(_cell(6.0))
    model = _simulator().robot_model(cell.robots[0])
    assert model.rigid_body is not None
    pose = np.radians([_simulator()._pose(cell.robots[0], HOME, "home")])
    assert np.allclose(pose, 0.0, atol=1e-12)
    x = -0.00262 + 0.35277 - 9.8483e-05 + 0.95795 + 0.542 + 0.1925 + 0.0375
    y = 0.00097586 - 0.037476 - 0.1475 + 0.184
    z = 0.33099 + 0.4192 + 1.2499 - 0.055059 - 0.00023924
    tcp = model.rigid_body.tcp_positions(pose)[0]
    assert tcp == pytest.approx([x, y, z], abs=1e-9)


def test_controller_a1_positive_turns_clockwise_seen_from_above() -> None:
    """KUKA's A1 turns about -z, the URDF's joint_a1 about +z: with sign -1 a positive
    controller A1 of 30 deg turns the TCP by -30 deg about joint_a1's axis (1e-9 m)."""
    cell = cell_from_dict(_cell(6.0))
    sim = _simulator()
    body = sim.robot_model(cell.robots[0]).rigid_body
    assert body is not None
    home = np.radians([sim._pose(cell.robots[0], HOME, "home")])
    turned = np.radians([sim._pose(cell.robots[0], [30.0, *HOME[1:]], "turned")])
    # joint_a1's axis stands at its origin's (x, y) in the file
    cx, cy = -0.00262, 0.00097586
    x0, y0, _ = body.tcp_positions(home)[0]
    x1, y1, _ = body.tcp_positions(turned)[0]
    radius = math.hypot(x0 - cx, y0 - cy)
    angle = math.atan2(y0 - cy, x0 - cx) - math.radians(30.0)
    expected = (cx + radius * math.cos(angle), cy + radius * math.sin(angle))
    assert (x1, y1) == pytest.approx(expected, abs=1e-9)
    assert y1 < 0.0


def test_the_urdfs_placeholder_masses_are_warned_about_and_the_data_sheet_used() -> None:
    """The URDF's moving links sum to 3,306 kg, 15.7 x the preset's rated 210 kg: a warning
    names it; with 1,000 kg of moving links from a data sheet none is given and the arm's
    moving mass is exactly that (1e-12 relative)."""
    from robocell_cli.physics.urdf_robot import UrdfMassWarning

    data = _cell(6.0)
    as_is = {**data["robots"][0]}
    as_is["model"] = {**as_is["model"], "urdf": {**as_is["model"]["urdf"]}}
    del as_is["model"]["urdf"]["inertials"]
    with pytest.warns(UrdfMassWarning, match=r"3,306\.365 kg is 15\.7 x the rated payload"):
        _simulator().robot_model(cell_from_dict({**data, "robots": [as_is]}).robots[0])
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", UrdfMassWarning)
        model = _simulator().robot_model(cell_from_dict(data).robots[0])
    assert getattr(model.rigid_body, "moving_mass_kg", None) == pytest.approx(1000.0, rel=1e-12)


def test_halving_the_override_doubles_every_duration() -> None:
    """The controller's override is a time scaling (docs/physics.md): d(50 %) = 2 d(100 %),
    exactly up to rounding (1e-9 relative), on the real arm's limits; energies are positive."""
    cell = cell_from_dict(_cell(6.0))
    sim = _simulator()
    for name in ("L-reach", "L-back"):
        fast, slow = sim.measure(cell, name, 100.0), sim.measure(cell, name, 50.0)
        assert slow.duration == pytest.approx(2.0 * fast.duration, rel=1e-9)
        assert fast.energy is not None and fast.energy > 0.0


def test_two_real_arms_reaching_together_collide_close_and_not_far() -> None:
    """Both arms reach over the middle at full speed together (the baseline schedule): their
    meshes' hulls meet when they stand 5 m apart, never 9 m apart."""
    import robocell_cli as rc

    close = rc.simulate(cell_from_dict(_cell(5.0)), speed=100.0).result
    far = rc.simulate(cell_from_dict(_cell(9.0)), speed=100.0).result
    # in the baseline both make the same movement at the same time, mirrored
    assert "L-reach:M x R-reach:M" in {c.pair_label() for c in close.collisions}
    assert all(c.first[2:] == c.second[2:] for c in close.collisions)
    assert far.collisions == () and far.faults == ()


def test_the_real_package_resolves_its_meshes_and_the_visuals_are_not_needed(
    tmp_path: Path,
) -> None:
    """The package ships no visual meshes here (only collision ones are copied): the cell
    loads, since robocell reads collision geometry only; a missing collision mesh is an
    error naming the link."""
    import shutil

    from robocell_cli.cell.load import InputError

    assert not (PACKAGE / "meshes" / "kr210l150" / "visual").exists()
    cell_from_dict(_cell(6.0))
    copy = tmp_path / "kuka_kr210_support"
    shutil.copytree(PACKAGE, copy)
    (copy / "meshes" / "kr210l150" / "collision" / "link_2.stl").unlink()
    data = _cell(6.0)
    data["robots"][0]["model"]["urdf"]["packages"] = {"kuka_kr210_support": str(copy)}
    data["robots"][0]["model"]["urdf"]["file"] = str(copy / "urdf" / "kr210l150.urdf")
    with pytest.raises(InputError, match=r"link 'link_2': mesh .*link_2\.stl"):
        cell_from_dict(data)

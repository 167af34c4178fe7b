"""URDF robots and obstacles in the ``physics`` simulator (the optional extra robocell[urdf]).

The second method: the URDF of ``cells/urdf`` is robocell's own export of the built-in
``kr210-r2700`` preset, so a URDF robot with the preset's drives must measure what the preset
measures once the preset's A2 balancer is switched off (a URDF has none): the same planner
(durations equal to 1e-12 s) and the same rigid-body dynamics through Pinocchio instead of the
built-in recursion (energies and powers within 1e-9 relative: both are exact, only rounding
differs; the helper's tests see about 1e-15).

Tolerances: 1e-12 is rounding of an exact expression; others are explained where used.
"""

from __future__ import annotations

import copy
import math
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from robocell_cli.cell.load import InputError, cell_from_dict, load_cell
from robocell_cli.cli.app import app
from robocell_cli.simulators.physics import PhysicsSimulator
from tests.conftest import CELLS, example

pytest.importorskip(
    "pinocchio", reason="needs the optional extra robocell[urdf]: pip install 'robocell[urdf]'"
)

runner = CliRunner()
CELL = example("urdf-two-arms")


def _data() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(CELL.read_text())
    for robot in data["robots"]:
        urdf = robot["model"]["urdf"]
        urdf["file"] = str(CELLS / urdf["file"])
        urdf["packages"] = {k: str(CELLS / v) for k, v in urdf["packages"].items()}
    return data


def _as_preset(data: dict[str, Any]) -> dict[str, Any]:
    """The same cell with the built-in preset (its balancer off), capsules, no obstacles."""
    out = copy.deepcopy(data)
    for robot in out["robots"]:
        payload = robot["model"]["payload"]
        robot["model"] = {
            "parameters": {"preset": "kr210-r2700", "counterbalance_fraction": 0.0},
            "payload": payload,
        }
    out["obstacles"] = []
    return out


def test_a_urdf_robot_measures_what_the_same_built_in_robot_measures() -> None:
    urdf_cell = cell_from_dict(_data())
    preset_cell = cell_from_dict(_as_preset(_data()))
    sim = PhysicsSimulator()
    compared = 0
    for _, _, _, vertex in urdf_cell.iter_vertices():
        for speed in (100.0, 40.0):
            a = sim.measure(urdf_cell, vertex.name, speed)
            b = sim.measure(preset_cell, vertex.name, speed)
            assert a.duration == pytest.approx(b.duration, rel=1e-12, abs=1e-12)
            assert a.energy is not None and b.energy is not None
            assert a.energy == pytest.approx(b.energy, rel=1e-9)
            assert a.power_before == pytest.approx(b.power_before, rel=1e-9)
            assert a.power_after == pytest.approx(b.power_after, rel=1e-9)
            compared += 1
    assert compared == 12


def test_flipped_urdf_axis_with_controller_angles_measures_the_same(tmp_path: Path) -> None:
    """A URDF whose A1 turns the other way (axis +z) with ``controller_angles: {A1: {sign:
    -1}}`` is the same robot: every measurement equal (1e-9 relative)."""
    package = tmp_path / "robocell_kr210"
    shutil.copytree(CELLS / "urdf" / "robocell_kr210", package)
    urdf = package / "urdf" / "kr210-r2700.urdf"
    text = urdf.read_text()
    assert text.count('<axis xyz="0 0 -1.0"/>') == 1  # A1's
    urdf.write_text(text.replace('<axis xyz="0 0 -1.0"/>', '<axis xyz="0 0 1.0"/>'))
    data = _data()
    flipped = copy.deepcopy(data)
    for robot in flipped["robots"]:
        robot["model"]["urdf"] = {"file": str(urdf), "packages": {"robocell_kr210": str(package)}}
        robot["model"]["controller_angles"] = {"A1": {"sign": -1}}
    plain, turned = cell_from_dict(data), cell_from_dict(flipped)
    sim = PhysicsSimulator()
    for name in ("L-pick", "L-place", "U-place"):
        a, b = sim.measure(plain, name, 100.0), sim.measure(turned, name, 100.0)
        assert a.duration == pytest.approx(b.duration, rel=1e-12)
        assert a.energy == pytest.approx(b.energy, rel=1e-9)


def test_the_example_cell_optimises_collision_free_and_passes_the_checker() -> None:
    result = runner.invoke(app, ["optimise", str(CELL), "--json", "-q"])
    assert result.exit_code == 0, result.output
    doc = yaml.safe_load(result.stdout)
    assert doc["stopped"] == "collision-free"
    assert doc["check"]["ok"] is True
    # the two wrists meet over the fixture at full speed: the loop needed a cut
    assert len(doc["resolved"]) >= 1
    assert "faults" not in doc


def test_touching_an_obstacle_is_a_path_fault_not_a_cut(tmp_path: Path) -> None:
    """The fixture raised to z = 1.2 m is in the way of both release poses (TCP at 1.0 m):
    the simulation reports path faults naming the vertex and the obstacle, and the loop
    stops without a cut (exit 1, the fault in the message)."""
    data = _data()
    data["obstacles"][0]["pose"]["z"] = 0.85  # top at 1.2 m
    path = tmp_path / "blocked.yaml"
    path.write_text(yaml.safe_dump(data))
    result = runner.invoke(app, ["simulate", str(path), "--cycle", "20", "--json"])
    assert result.exit_code == 0, result.output
    doc = yaml.safe_load(result.stdout)
    faults = {(f["vertex"], f["obstacle"]) for f in doc["faults"]}
    assert ("L-place", "fixture") in faults
    assert ("U-pick", "fixture") in faults
    result = runner.invoke(app, ["optimise", str(path), "-q"])
    assert result.exit_code == 1
    assert "path fault" in result.output and "'fixture'" in result.output
    assert "no schedule can avoid" in result.output


def test_a_box_far_away_changes_nothing() -> None:
    """An obstacle out of reach (20 m away) gives no fault and the same energy (exactly:
    obstacles do not enter the measurements)."""
    data = _data()
    far = copy.deepcopy(data)
    far["obstacles"] = [{"name": "far", "box": [1.0, 1.0, 1.0], "pose": {"x": 20.0}}]
    sim = PhysicsSimulator()
    a = sim.measure(cell_from_dict(data), "L-place", 100.0)
    b = sim.measure(cell_from_dict(far), "L-place", 100.0)
    assert a == b


@pytest.mark.parametrize(
    ("edit", "where", "message"),
    [
        (
            lambda m: m["urdf"].update(file="missing.urdf"),
            "robots[0].model.urdf.file",
            "does not exist",
        ),
        (
            lambda m: m["urdf"].update(joints=["A1", "A2", "A3", "A4", "A5", "A7"]),
            "robots[0].model.urdf",
            "joint 'A7' is not a movable joint",
        ),
        (
            lambda m: m["urdf"].update(packages={}),
            "robots[0].model.urdf",
            "package 'robocell_kr210' is not among the packages given",
        ),
        (
            lambda m: m["urdf"].update(packages={"robocell_kr210": "nowhere"}),
            "robots[0].model.urdf.packages",
            "does not exist",
        ),
        (
            lambda m: m["urdf"].update(tcp={"frame": "flange9"}),
            "robots[0].model.urdf",
            "TCP frame 'flange9' is not a link",
        ),
        (lambda m: m.pop("drives"), "robots[0].model", "needs its drives"),
        (
            lambda m: m["drives"].update(gear_ratio=[100.0, 100.0]),
            "robots[0].model",
            "gear_ratio has 2 values; the robot has 6 joints",
        ),
        (
            lambda m: m.update(controller_angles={"J1": {"sign": -1}}),
            "robots[0].model",
            "'J1' is not an actuated joint",
        ),
        (lambda m: m.update(preset="kr210-r2700"), "robots[0].model", "exactly one of"),
    ],
)
def test_urdf_model_errors_are_located(tmp_path: Path, edit: Any, where: str, message: str) -> None:
    data: dict[str, Any] = yaml.safe_load(CELL.read_text())
    edit(data["robots"][0]["model"])
    path = CELL.parent / f".test-{tmp_path.name}.yaml"  # relative paths from cells/
    path.write_text(yaml.safe_dump(data))
    try:
        with pytest.raises(InputError) as info:
            load_cell(path)
    finally:
        path.unlink()
    problems = [(p.path, p.message) for p in info.value.problems]
    assert any(w == where and message in m for w, m in problems), problems


def test_a_missing_mesh_names_the_link_and_the_path(tmp_path: Path) -> None:
    package = tmp_path / "robocell_kr210"
    shutil.copytree(CELLS / "urdf" / "robocell_kr210", package)
    (package / "meshes" / "link3.stl").unlink()
    data = _data()
    data["robots"][0]["model"]["urdf"]["packages"] = {"robocell_kr210": str(package)}
    data["robots"][0]["model"]["urdf"]["file"] = str(package / "urdf" / "kr210-r2700.urdf")
    with pytest.raises(InputError, match=r"link 'link3': mesh .*link3.stl.* which is missing"):
        cell_from_dict(data)


def test_joint_lists_have_one_value_per_urdf_joint() -> None:
    data = _data()
    data["robots"][0]["home"] = [0.0, -90.0, 90.0, 0.0, 0.0]
    with pytest.raises(InputError) as info:
        cell_from_dict(data)
    assert [(p.path, p.message) for p in info.value.problems] == [
        ("robots[0].home", "5 joint values; the robot's URDF model has 6 actuated joints")
    ]


def test_obstacle_needs_one_shape_and_a_unique_name() -> None:
    data = _data()
    data["obstacles"].append({"name": "fixture", "box": [1.0, 1.0, 1.0]})
    data["obstacles"].append({"name": "both", "box": [1.0, 1.0, 1.0], "mesh": "x.stl"})
    with pytest.raises(InputError) as info:
        cell_from_dict(data)
    messages = " | ".join(f"{p.path}: {p.message}" for p in info.value.problems)
    assert "does not exist" in messages  # the mesh x.stl
    data["obstacles"].pop()
    with pytest.raises(InputError, match=r"obstacle name 'fixture' already used"):
        cell_from_dict(data)


def test_the_committed_urdf_is_the_export_of_the_preset(tmp_path: Path) -> None:
    """cells/urdf is what write_urdf makes of the kr210-r2700 preset, byte for byte."""
    from robocell_cli.physics.presets import preset
    from robocell_cli.physics.urdf.export import write_urdf

    write_urdf(preset("kr210-r2700"), tmp_path, package="robocell_kr210")
    ours = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file())
    committed = CELLS / "urdf"
    theirs = sorted(p.relative_to(committed) for p in committed.rglob("*") if p.is_file())
    assert ours == theirs
    for rel in ours:
        assert (tmp_path / rel).read_bytes() == (committed / rel).read_bytes(), rel


def test_paths_in_a_loaded_cell_are_absolute_so_it_validates_again() -> None:
    cell = load_cell(CELL)
    model = cell.robots[0].model
    assert model is not None and model.urdf is not None
    assert Path(model.urdf.file).is_absolute()
    again = cell_from_dict(cell.model_dump(mode="json", by_alias=True, exclude_defaults=True))
    assert again == cell
    assert math.isfinite(PhysicsSimulator().measure(again, "L-pick", 100.0).duration)


def test_placeholder_masses_are_warned_about_and_a_data_sheet_replaces_them(
    tmp_path: Path,
) -> None:
    """2 kg on every link (a placeholder pattern) warns; a data sheet's moving mass split
    by the preset's own link shares rescales masses and inertia tensors (centres of mass
    kept) back to the exported preset's, so the measurement is the plain URDF's (1e-9
    relative: rounding of the rescaling)."""
    import re

    from robocell_cli.physics.presets import preset
    from robocell_cli.physics.urdf_robot import UrdfMassWarning

    package = tmp_path / "robocell_kr210"
    shutil.copytree(CELLS / "urdf" / "robocell_kr210", package)
    urdf = package / "urdf" / "kr210-r2700.urdf"

    def placeholder(match: re.Match[str]) -> str:
        # 2 kg with the inertia tensor scaled alike: a consistent body a data sheet undoes
        block, factor = match.group(0), 2.0 / float(match.group(1))
        block = re.sub(r'<mass value="[^"]+"/>', '<mass value="2.0"/>', block)
        return re.sub(
            r'(i[xyz]{2})="([^"]+)"',
            lambda m: f'{m.group(1)}="{float(m.group(2)) * factor!r}"',
            block,
        )

    urdf.write_text(
        re.sub(r'<inertial>.*?<mass value="([^"]+)"/>.*?</inertial>', placeholder, urdf.read_text())
    )
    data = _data()
    for robot in data["robots"]:
        robot["model"]["urdf"] = {"file": str(urdf), "packages": {"robocell_kr210": str(package)}}
    with pytest.warns(UrdfMassWarning, match="same mass"):
        PhysicsSimulator().robot_model(cell_from_dict(data).robots[0])
    model = preset("kr210-r2700")
    total = sum(link.mass_kg for link in model.links)
    fractions = {link.name: link.mass_kg / total for link in model.links}
    assert set(fractions) == {f"link{k}" for k in range(1, 7)}
    for robot in data["robots"]:
        robot["model"]["urdf"]["inertials"] = {
            "total_moving_mass_kg": total,
            "fractions": fractions,
        }
    rescaled = cell_from_dict(data)
    sim = PhysicsSimulator()
    from robocell_cli.physics.urdf.arm import UrdfArm

    arm = sim.robot_model(rescaled.robots[0]).rigid_body
    assert isinstance(arm, UrdfArm)
    assert arm.moving_mass_kg == pytest.approx(total, rel=1e-12)
    plain = cell_from_dict(_data())
    for name in ("L-place", "U-pick"):
        a, b = sim.measure(rescaled, name, 100.0), sim.measure(plain, name, 100.0)
        assert a.energy == pytest.approx(b.energy, rel=1e-9)
        assert a.power_after == pytest.approx(b.power_after, rel=1e-9)


def _seven_axis_cell(directory: Path, drives: dict[str, Any]) -> dict[str, Any]:
    from tests.physics.urdf.helpers import seven_axis_urdf

    urdf = seven_axis_urdf(directory)
    stretched = [0.0] * 7
    lifted = [0.0, -30.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # j2 (axis +y) pitched 30 deg up
    seven = {"max_speed_deg_s": [120.0] * 7, **drives}
    return {
        "name": "seven-axis",
        "robots": [
            {
                "name": "seven",
                "model": {"urdf": {"file": str(urdf)}, "drives": seven},
                "home": stretched,
                "vertices": [
                    {"name": "lift", "operations": [{"name": "up", "joints": lifted}]},
                    {"name": "lower", "operations": [{"name": "down", "joints": stretched}]},
                ],
            }
        ],
    }


_PER_JOINT_ZERO = {
    name: [0.0] * 7
    for name in (
        "winding_resistance_ohm",
        "rotor_inertia_kg_m2",
        "viscous_friction_nm_s_per_rad",
        "coulomb_friction_nm",
    )
}


def test_a_seven_axis_arm_lifts_with_the_energy_of_its_potential(tmp_path: Path) -> None:
    """A 7-joint URDF with lossless drives (no copper, friction, rotor, standby losses; all
    braking energy returned): lifting the stretched arm by pitching j2 30 deg up takes
    exactly the potential energy gained, dE = tau_2(stretched) * sin(-30 deg) (the hand
    sum of m g x of the links outboard of j2, helpers.stretched_gravity_torque_nm), since
    the kinetic energy is zero at both ends.  Tolerance 1e-4 relative: the trapezoid rule
    over the 1-ms samples (its error is O(dt^2) of a smooth power)."""
    from tests.physics.urdf.helpers import SEVEN_LINKS, stretched_gravity_torque_nm

    drives = {
        "max_acceleration_deg_s2": [200.0] * 7,
        "max_jerk_deg_s3": [2000.0] * 7,
        "gear_ratio": [100.0] * 7,
        "torque_constant_nm_per_a": [1.0] * 7,
        **_PER_JOINT_ZERO,
        "standby_power_w": 0.0,
        "regeneration_efficiency": 1.0,
    }
    cell = cell_from_dict(_seven_axis_cell(tmp_path, drives))
    lift = PhysicsSimulator().measure(cell, "lift", 100.0)
    torque = stretched_gravity_torque_nm([m for m, _ in SEVEN_LINKS], 9.80665)
    expected = torque * math.sin(math.radians(-30.0))
    assert expected > 0.0
    assert lift.energy == pytest.approx(expected, rel=1e-4)
    lower = PhysicsSimulator().measure(cell, "lower", 100.0)
    assert lower.energy == pytest.approx(-expected, rel=1e-4)


def test_a_seven_axis_cell_optimises_and_passes_the_checker(tmp_path: Path) -> None:
    import robocell_cli as rc

    drives = {
        "max_acceleration_deg_s2": [200.0] * 7,
        "max_jerk_deg_s3": [2000.0] * 7,
        "gear_ratio": [100.0] * 7,
        "torque_constant_nm_per_a": [0.5] * 7,
        "winding_resistance_ohm": [1.0] * 7,
        "rotor_inertia_kg_m2": [1e-4] * 7,
        "viscous_friction_nm_s_per_rad": [0.5] * 7,
        "coulomb_friction_nm": [1.0] * 7,
        "standby_power_w": 150.0,
    }
    cell = cell_from_dict(_seven_axis_cell(tmp_path, drives))
    fastest = rc.optimise(cell, rc.OptimiseOptions(objective="time"))
    assert fastest.ok, fastest.failure_reasons()
    assert fastest.cycle_time is not None
    result = rc.optimise(cell, rc.OptimiseOptions(cycle=1.5 * fastest.cycle_time))
    assert result.ok, result.failure_reasons()
    assert result.schedule is not None
    assert rc.check(cell, result.schedule).ok
    assert result.energy.milp is not None and result.energy.milp > 0.0


def test_a_pose_that_folds_the_arm_into_itself_is_a_path_fault() -> None:
    """A3 folded back to 150 deg puts the forearm into the upper arm (the helper's collision
    test): simulating it reports a fault of the robot with itself, not a collision."""
    data = _data()
    data["robots"] = data["robots"][:1]
    data["links"] = []
    vertex = data["robots"][0]["vertices"][1]
    vertex["operations"][-1]["joints"] = [0.0, -90.0, 150.0, 0.0, 0.0, 0.0]
    import robocell_cli as rc

    run = rc.simulate(cell_from_dict(data), speed=100.0).result
    assert run.collisions == ()
    selves = [f for f in run.faults if f.obstacle is None]
    assert selves and {f.vertex for f in selves} <= {"L-place", "L-home"}
    assert all(f.label().endswith("x itself") for f in selves)


def test_alternatives_of_a_urdf_robot_measure_as_the_built_in_ones(tmp_path: Path) -> None:
    """cells/physics-two-positions.yaml with its KR 240 arms given as robocell's URDF export
    (and the preset's drives): each alternative path measures what the preset measures
    with its balancer off (durations 1e-12, energies 1e-9 relative), and the whole cell
    optimises to a checked, collision-free schedule through the coal geometry."""
    import robocell_cli as rc
    from robocell_cli.physics.presets import preset
    from robocell_cli.physics.urdf.export import write_urdf

    urdf = write_urdf(preset("kr240-r2900"), tmp_path, package="kr240")
    data: dict[str, Any] = yaml.safe_load(example("physics-two-positions").read_text())
    as_urdf, as_preset = copy.deepcopy(data), copy.deepcopy(data)
    for robot in as_urdf["robots"]:
        payload = robot["model"]["payload"]
        robot["model"] = {
            "urdf": {"file": str(urdf), "packages": {"kr240": str(tmp_path / "kr240")}},
            "drives": {"preset": "kr240-r2900"},
            "payload": payload,
        }
    for robot in as_preset["robots"]:
        robot["model"] = {
            "parameters": {"preset": "kr240-r2900", "counterbalance_fraction": 0.0},
            "payload": robot["model"]["payload"],
        }
    urdf_cell, preset_cell = cell_from_dict(as_urdf), cell_from_dict(as_preset)
    sim = PhysicsSimulator()
    measured = 0
    for _, _, _, vertex in urdf_cell.iter_vertices():
        for path in vertex.paths or []:
            assert path.name is not None
            a = sim.measure_path(urdf_cell, vertex.name, path.name, 100.0)
            b = sim.measure_path(preset_cell, vertex.name, path.name, 100.0)
            assert a.duration == pytest.approx(b.duration, rel=1e-12)
            assert a.energy == pytest.approx(b.energy, rel=1e-9)
            measured += 1
    assert measured == 4
    result = rc.optimise(urdf_cell, rc.OptimiseOptions(relax=10))
    assert result.ok, result.failure_reasons()
    assert result.schedule is not None and rc.check(urdf_cell, result.schedule).ok


def test_confirming_with_the_meshes_keeps_contacts_of_convex_meshes(tmp_path: Path) -> None:
    """The example's meshes are boxes, so their hulls are the meshes: confirming every hull
    contact with the exact meshes (``confirm_meshes=true``) finds the same faults and
    collisions, exactly; a value other than true/false is a clear error (exit 2)."""
    data = _data()
    data["obstacles"][0]["pose"]["z"] = 0.85  # the fixture in the way, as above
    path = tmp_path / "blocked.yaml"
    path.write_text(yaml.safe_dump(data))
    docs = []
    for extra in ([], ["-S", "confirm_meshes=true"]):
        result = runner.invoke(app, ["simulate", str(path), "--cycle", "20", "--json", *extra])
        assert result.exit_code == 0, result.output
        docs.append(yaml.safe_load(result.stdout))
    assert docs[0]["faults"] and docs[0]["faults"] == docs[1]["faults"]
    assert docs[0]["collisions"] == docs[1]["collisions"]
    bad = runner.invoke(app, ["simulate", str(path), "-S", "confirm_meshes=yes"])
    assert bad.exit_code == 2
    assert "confirm_meshes must be true or false" in bad.output


def test_validate_says_which_urdf_and_mass_model_each_robot_uses() -> None:
    result = runner.invoke(app, ["validate", str(CELL)])
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "3 obstacles" in text
    assert (
        "Robot 'loader': URDF kr210-r2700.urdf, 6 actuated joints (A1, A2, A3, A4, A5, A6), "
        "collision hulls, link masses from the URDF's inertials." in text
    )

"""Problems with a URDF or its meshes are UrdfErrors naming the file and the fault."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from robocell_cli.physics.urdf import UrdfError, UrdfUnavailable, require
from robocell_cli.physics.urdf.arm import load_arm, resolve_mesh_uri
from robocell_cli.physics.urdf.export import write_urdf
from tests.physics.urdf.conftest import PACKAGE, Export
from tests.physics.urdf.helpers import SevenAxisOptions, seven_axis_urdf

pinocchio = pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")


def _fresh_export(kr210_export: Export, directory: Path) -> tuple[Path, dict[str, Path]]:
    urdf = write_urdf(kr210_export.model, directory, package=PACKAGE)
    return urdf, {PACKAGE: directory / PACKAGE}


def test_missing_mesh_names_the_link_and_the_path(kr210_export: Export, tmp_path: Path) -> None:
    urdf, packages = _fresh_export(kr210_export, tmp_path)
    missing = tmp_path / PACKAGE / "meshes" / "link3.stl"
    missing.unlink()
    with pytest.raises(UrdfError) as error:
        load_arm(urdf, packages=packages)
    message = str(error.value)
    assert str(urdf) in message
    assert "'link3'" in message
    assert f"package://{PACKAGE}/meshes/link3.stl" in message
    assert str(missing) in message


def test_relative_mesh_path_resolves_against_the_urdf(tmp_path: Path) -> None:
    urdf = seven_axis_urdf(tmp_path, SevenAxisOptions(mesh_link="link2"))
    with pytest.raises(UrdfError, match=r"link 'link2'.*meshes/link\.stl"):
        load_arm(urdf)
    assert resolve_mesh_uri("meshes/link.stl", urdf, {}) == tmp_path / "meshes" / "link.stl"
    assert resolve_mesh_uri("file:///a/b.stl", urdf, {}) == Path("/a/b.stl")


def test_package_not_given(kr210_export: Export) -> None:
    with pytest.raises(UrdfError, match=rf"package '{PACKAGE}' is not among the packages given"):
        load_arm(kr210_export.urdf_file, packages={"other": Path("/x"), "another": Path("/y")})
    with pytest.raises(UrdfError, match=r"given \(another, other\)"):
        load_arm(kr210_export.urdf_file, packages={"other": Path("/x"), "another": Path("/y")})


def test_package_directory_need_not_carry_the_package_name(
    kr210_export: Export, tmp_path: Path
) -> None:
    moved = tmp_path / "somewhere_else"
    shutil.copytree(kr210_export.packages[PACKAGE], moved)
    arm = load_arm(moved / "urdf" / "kr210-r2700.urdf", packages={PACKAGE: moved})
    assert arm.n_joints == 6


def test_unknown_joint_lists_the_urdf_joints(kr210_export: Export) -> None:
    with pytest.raises(UrdfError) as error:
        kr210_export.load(joints=["A1", "A9"])
    message = str(error.value)
    assert "A9" in message
    assert "A1, A2, A3, A4, A5, A6" in message
    assert "tool0_joint" in message  # the fixed joints are named as such


def test_fixed_joint_cannot_be_actuated(kr210_export: Export) -> None:
    with pytest.raises(UrdfError, match="tool0_joint"):
        kr210_export.load(joints=["A1", "tool0_joint"])


def test_unknown_tcp_frame_lists_frames(kr210_export: Export) -> None:
    with pytest.raises(UrdfError, match=r"TCP frame 'flange' is not in the URDF.*tool0"):
        kr210_export.load(tcp_frame="flange")


def test_invalid_xml_and_invalid_urdf(tmp_path: Path) -> None:
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'>", encoding="utf-8")
    with pytest.raises(UrdfError, match="not valid XML"):
        load_arm(broken)
    no_velocity = tmp_path / "no_velocity.urdf"
    no_velocity.write_text(
        "<robot name='x'><link name='a'/><link name='b'/>"
        "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
        "<limit lower='0' upper='1' effort='1'/></joint></robot>",
        encoding="utf-8",
    )
    with pytest.raises(UrdfError, match=r"no_velocity\.urdf.*limit has no velocity"):
        load_arm(no_velocity)
    with pytest.raises(UrdfError, match="no such URDF file"):
        load_arm(tmp_path / "absent.urdf")
    with pytest.raises(UrdfError, match="not <robot>"):
        (tmp_path / "other.urdf").write_text("<sdf/>", encoding="utf-8")
        load_arm(tmp_path / "other.urdf")


def test_require_reports_the_missing_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    assert require()[0] is pinocchio
    monkeypatch.setitem(sys.modules, "pinocchio", None)  # import pinocchio now fails
    with pytest.raises(UrdfUnavailable, match=r"pip install 'robocell\[urdf\]'"):
        require()
    assert issubclass(UrdfUnavailable, ImportError)
    assert issubclass(UrdfError, ValueError)


def test_importing_the_package_does_not_import_pinocchio() -> None:
    code = (
        "import sys\n"
        "import robocell_cli.physics.urdf, robocell_cli.physics.urdf.arm\n"
        "import robocell_cli.physics.urdf.mass, robocell_cli.physics.urdf.collision\n"
        "import robocell_cli.physics.urdf.export\n"
        "print('pinocchio' in sys.modules, 'coal' in sys.modules)\n"
    )
    root = Path(__file__).resolve().parents[3]
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=root, capture_output=True, text=True, check=True
    )
    assert out.stdout.split() == ["False", "False"]


def test_collision_option_is_checked(kr210_export: Export) -> None:
    with pytest.raises(ValueError, match="collision must be 'hulls' or 'meshes'"):
        kr210_export.load(collision="spheres")

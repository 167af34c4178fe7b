"""MassModel: data-sheet rescaling; plausibility warnings on placeholder inertials."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robocell_cli.physics.urdf import UrdfError
from robocell_cli.physics.urdf.arm import UrdfArm, load_arm
from robocell_cli.physics.urdf.mass import MassModel, plausibility_warnings
from tests.physics.urdf.conftest import Export
from tests.physics.urdf.helpers import SevenAxisOptions, seven_axis_urdf

pinocchio = pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")

DATA_SHEET_MOVING_KG = 1003.0


def test_data_sheet_rescales_the_moving_mass_exactly(kr210_export: Export) -> None:
    urdf_arm = kr210_export.load()
    arm = kr210_export.load(
        mass=MassModel(kind="data_sheet", total_moving_mass_kg=DATA_SHEET_MOVING_KG)
    )
    assert arm.moving_mass_kg == pytest.approx(DATA_SHEET_MOVING_KG, rel=1e-12)
    assert sum(arm.link_masses_kg.values()) == pytest.approx(DATA_SHEET_MOVING_KG, rel=1e-12)
    assert arm.mass_source == "data sheet: 1,003 kg moving"
    # every link scaled by the same factor, COM kept: gravity torques scale with it
    ratio = DATA_SHEET_MOVING_KG / kr210_export.model.moving_mass_kg
    q = np.radians([[10.0, -60.0, 70.0, 20.0, 40.0, 0.0], [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]])
    np.testing.assert_allclose(
        arm.gravity_torques(q), ratio * urdf_arm.gravity_torques(q), rtol=1e-12, atol=1e-9
    )


def test_data_sheet_fractions(kr210_export: Export) -> None:
    fractions = {"link1": 0.4, "link6": 0.05}
    arm = kr210_export.load(
        mass=MassModel(kind="data_sheet", total_moving_mass_kg=1000.0, fractions=fractions)
    )
    masses = arm.link_masses_kg
    assert masses["link1"] == pytest.approx(400.0, rel=1e-12)
    assert masses["link6"] == pytest.approx(50.0, rel=1e-12)
    original = {link.name: link.mass_kg for link in kr210_export.model.links}
    rest = ["link2", "link3", "link4", "link5"]
    rest_urdf = sum(original[name] for name in rest)
    for name in rest:
        assert masses[name] == pytest.approx(550.0 * original[name] / rest_urdf, rel=1e-12)
    assert arm.moving_mass_kg == pytest.approx(1000.0, rel=1e-12)


def test_data_sheet_refuses_bad_fractions(kr210_export: Export) -> None:
    with pytest.raises(UrdfError, match="do not move: base_link"):
        kr210_export.load(
            mass=MassModel(
                kind="data_sheet", total_moving_mass_kg=900.0, fractions={"base_link": 0.1}
            )
        )
    all_links = {f"link{k}": 0.1 for k in range(1, 7)}
    with pytest.raises(UrdfError, match=r"sum to 0\.6"):
        kr210_export.load(
            mass=MassModel(kind="data_sheet", total_moving_mass_kg=900.0, fractions=all_links)
        )
    with pytest.raises(ValueError, match="total_moving_mass_kg > 0"):
        MassModel(kind="data_sheet")


def test_data_sheet_refuses_a_massless_link_without_a_share(tmp_path: Path) -> None:
    urdf = seven_axis_urdf(tmp_path, SevenAxisOptions(without_inertial=frozenset({"link4"})))
    with pytest.raises(UrdfError, match=r"zero mass cannot be scaled.*link4"):
        load_arm(urdf, mass=MassModel(kind="data_sheet", total_moving_mass_kg=50.0))
    arm = load_arm(
        urdf,
        mass=MassModel(kind="data_sheet", total_moving_mass_kg=50.0, fractions={"link4": 0.1}),
    )
    assert arm.link_masses_kg["link4"] == pytest.approx(5.0)
    assert arm.moving_mass_kg == pytest.approx(50.0, rel=1e-12)


def test_no_warnings_for_the_kr210_export(kr210_arm: UrdfArm, kr210_export: Export) -> None:
    assert plausibility_warnings(kr210_arm, rated_payload_kg=kr210_export.model.payload_kg) == []


def test_warns_when_every_link_weighs_2_kg(tmp_path: Path) -> None:
    arm = load_arm(seven_axis_urdf(tmp_path, SevenAxisOptions(masses_kg=[2.0] * 7)))
    warnings = plausibility_warnings(arm)
    assert len(warnings) == 1
    assert "all 7 moving links have the same mass (2 kg each)" in warnings[0]
    assert "URDF inertials" in warnings[0]


def test_warns_for_a_link_without_inertial(tmp_path: Path) -> None:
    urdf = seven_axis_urdf(tmp_path, SevenAxisOptions(without_inertial=frozenset({"link5"})))
    warnings = plausibility_warnings(load_arm(urdf))
    assert any("moving link 'link5' has no inertial" in w for w in warnings)
    # tool0 carries no geometry: a frame, not a link that lost its mass
    assert not any("tool0" in w for w in warnings)


def test_warns_for_impossible_inertia(tmp_path: Path) -> None:
    options = SevenAxisOptions(
        inertia_override={"link2": (0.01, 0.01, 0.05), "link3": (0.01, -0.02, 0.02)}
    )
    warnings = plausibility_warnings(load_arm(seven_axis_urdf(tmp_path, options)))
    assert any("'link2'" in w and "triangle inequality" in w for w in warnings)
    assert any("'link3'" in w and "not positive definite" in w for w in warnings)


def test_warns_about_the_mass_to_payload_ratio(kr210_arm: UrdfArm) -> None:
    warnings = plausibility_warnings(kr210_arm, rated_payload_kg=20.0)
    assert len(warnings) == 1
    assert "854.4 kg is 42.7 x the rated payload 20 kg" in warnings[0]

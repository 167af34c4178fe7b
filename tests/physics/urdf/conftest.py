"""Fixtures of the URDF tests: the kr210 preset exported with write_urdf, plain and rotated.

The urdf modules import Pinocchio only when used, so importing them here is safe without the
extra; the fixtures skip then.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from robocell_cli.physics.model import RobotModel
from robocell_cli.physics.presets import preset
from robocell_cli.physics.urdf.arm import UrdfArm, load_arm
from robocell_cli.physics.urdf.export import write_urdf

PACKAGE = "robocell_test_robot"
PRESET = "kr210-r2700"


@dataclass(frozen=True)
class Export:
    """A preset written as URDF: the model, the file and the package mapping."""

    model: RobotModel
    urdf_file: Path
    packages: dict[str, Path]

    def load(self, **options: Any) -> UrdfArm:
        return load_arm(self.urdf_file, packages=self.packages, **options)


def _export(directory: Path, rotated: bool) -> Export:
    model = preset(PRESET)
    urdf_file = write_urdf(model, directory, package=PACKAGE, rotated_origins=rotated)
    return Export(model, urdf_file, {PACKAGE: directory / PACKAGE})


@pytest.fixture(scope="session")
def kr210_export(tmp_path_factory: pytest.TempPathFactory) -> Export:
    pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")
    return _export(tmp_path_factory.mktemp("kr210"), rotated=False)


@pytest.fixture(scope="session")
def kr210_rotated_export(tmp_path_factory: pytest.TempPathFactory) -> Export:
    pytest.importorskip("pinocchio", reason="needs the optional extra robocell[urdf]")
    return _export(tmp_path_factory.mktemp("kr210_rotated"), rotated=True)


@pytest.fixture(scope="session")
def kr210_arm(kr210_export: Export) -> UrdfArm:
    return kr210_export.load()

"""Shared fixtures: paths to the example cells and to the named valid/invalid test cells."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.milp.backends import backend_names

ROOT = Path(__file__).resolve().parent.parent
CELLS = ROOT / "cells"
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SHARED_DATA = ROOT.parent / "shared" / "data"
"""The public datasets (Bukata et al.'s Škoda cell and generator instances, GPL), kept beside
the repository rather than in it: ``../shared/data``."""

ALL_EXAMPLE_CELLS = sorted(CELLS.glob("*.yaml"))
EXAMPLE_CELLS = [p for p in ALL_EXAMPLE_CELLS if not p.stem.startswith(("physics-", "urdf-"))]
"""Example cells that carry measured data (replay simulator)."""
URDF_CELLS = [p for p in ALL_EXAMPLE_CELLS if p.stem.startswith("urdf-")]
"""Example cells with URDF robots (physics simulator with the extra robocell[urdf])."""
PHYSICS_CELLS = [p for p in ALL_EXAMPLE_CELLS if p.stem.startswith("physics-")]
"""Example cells measured by the physics simulator."""
INVALID_CELLS = sorted((FIXTURES / "invalid").glob("*.yaml"))

settings.register_profile(
    "robocell",
    derandomize=True,
    deadline=None,
    print_blob=True,
    # the solver fixture is a constant string per parameter, safe to share between examples
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
settings.load_profile("robocell")
"""Hypothesis runs derandomised (the same examples every run) and without deadlines (solve
times vary with the machine's load); each test keeps its example count modest."""


def shared_data_skip_reason(relative: str) -> str:
    """Why a test that reads ``../shared/data/RELATIVE`` is skipped: where the data is
    expected."""
    return (
        f"needs ../shared/data/{relative} ({SHARED_DATA / relative}): the public datasets "
        "beside the repository"
    )


def requires_shared_data(*relative: str) -> pytest.MarkDecorator:
    """Skip a test unless every ``../shared/data/RELATIVE`` file or directory exists, saying
    where it is expected (``@requires_shared_data("bukata/SkodaRoboticCell-MotorsOnly.xml")``).
    """
    missing = [r for r in relative if not (SHARED_DATA / r).exists()]
    return pytest.mark.skipif(
        bool(missing), reason=shared_data_skip_reason(missing[0] if missing else relative[0])
    )


def example(name: str) -> Path:
    """Path of an example cell in cells/."""
    return CELLS / f"{name}.yaml"


@pytest.fixture
def figure_2_1() -> Cell:
    """The thesis's Figure 2.1 cell."""
    return load_cell(example("figure-2-1"))


@pytest.fixture
def two_robots_link() -> Cell:
    """A robot and a turntable entity with two links (one of height 1) and a zone."""
    return load_cell(FIXTURES / "valid" / "two-robots-link.yaml")


@pytest.fixture(params=backend_names())
def solver(request: pytest.FixtureRequest) -> str:
    """A MILP backend: every test that takes it runs once on each (scip and highs)."""
    return str(request.param)

"""`robocell check` trusts nothing the schedule says about itself (issue 14)."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS, EXAMPLE_CELLS

runner = CliRunner()
FIGURE = CELLS / "figure-2-1.yaml"


@pytest.fixture(scope="module")
def figure_document(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("honest") / "fig.json"
    result = runner.invoke(app, ["optimise", str(FIGURE), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    document: dict[str, Any] = json.loads(out.read_text())
    return document


def _check(tmp_path: Path, document: dict[str, Any], *extra: str) -> tuple[int, str]:
    path = tmp_path / "schedule.json"
    path.write_text(json.dumps(document))
    result = runner.invoke(app, ["check", str(FIGURE), str(path), *extra])
    return result.exit_code, result.output


def test_untouched_schedule_passes_with_every_figure_checked(
    tmp_path: Path, figure_document: dict[str, Any]
) -> None:
    code, output = _check(tmp_path, figure_document)
    assert code == 0, output
    # 5 vertices x (energy, movement_energy, speed) + 3 robot energies + evaluated,
    # check.energy, milp, simulated energy and cycle time
    assert "23 stated figures checked" in output


def _set(document: dict[str, Any], where: str, factor: float) -> None:
    node: Any = document
    *parts, last = where.split(".")
    for part in parts:
        node = node[int(part)] if part.isdigit() else node[part]
    key: Any = int(last) if last.isdigit() else last
    node[key] = node[key] * factor


@pytest.mark.parametrize(
    "where",
    [
        "energy.evaluated",
        "energy.simulated",
        "check.energy",
        "robots.0.energy",
        "robots.1.vertices.1.energy",
    ],
)
def test_every_stated_figure_is_compared(
    tmp_path: Path, figure_document: dict[str, Any], where: str
) -> None:
    """Each figure changed by 0.01 % (100x the stated 1e-6 tolerance) fails the check."""
    changed = copy.deepcopy(figure_document)
    _set(changed, where, 0.9999)
    code, output = _check(tmp_path, changed)
    assert code == 1, output
    assert "stated figure" in output


VERTICES = [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1)]
"""(robot, vertex) of each of figure-2-1's five vertices in a schedule document."""

STATED_FIGURES = [
    "energy.evaluated",
    "energy.milp",
    "energy.simulated",
    "check.energy",
    "simulated_cycle_time",
    *(f"robots.{r}.energy" for r in range(3)),
    *(
        f"robots.{r}.vertices.{v}.{key}"
        for r, v in VERTICES
        for key in ("energy", "movement_energy", "speed")
    ),
]
"""Every figure a schedule document of figure-2-1 states about its schedule (23, as the
check's summary counts them).  Not among them: the schedule itself (cycle time, starts,
waits, durations: what is checked against the cell's constraints) and the solve's own
record (gap, bound, solve_seconds, iterations), which says how it was found."""


def test_the_list_of_stated_figures_is_complete(figure_document: dict[str, Any]) -> None:
    def numbers(node: Any, path: str) -> list[str]:
        if isinstance(node, dict):
            return [n for k, v in node.items() for n in numbers(v, f"{path}.{k}".lstrip("."))]
        if isinstance(node, list):
            return [n for k, v in enumerate(node) for n in numbers(v, f"{path}.{k}")]
        is_number = isinstance(node, int | float) and not isinstance(node, bool)
        return [path] if is_number else []

    schedule_and_solve_record = {
        *("cycle_time", "start", "prior_wait", "movement", "post_wait"),
        *("complementary_wait", "cycle_start", "initial_wait"),
        *("gap", "bound", "solve_seconds"),
    }
    stated = [
        p
        for p in numbers(figure_document, "")
        if not p.startswith("iterations.") and p.rsplit(".", 1)[-1] not in schedule_and_solve_record
    ]
    assert sorted(stated) == sorted(STATED_FIGURES)


@pytest.mark.parametrize("where", STATED_FIGURES)
def test_halving_any_stated_figure_is_caught(
    tmp_path: Path, figure_document: dict[str, Any], where: str
) -> None:
    changed = copy.deepcopy(figure_document)
    _set(changed, where, 0.5)
    code, output = _check(tmp_path, changed)
    assert code == 1, output
    named = where.split(".")
    if named[0] == "robots":  # violations name robots and vertices by name
        robot = figure_document["robots"][int(named[1])]
        named[1] = robot["name"]
        if len(named) > 3:
            named[3] = robot["vertices"][int(named[3])]["name"]
    assert f"violated: stated figure at {'.'.join(named)}:" in output


@pytest.mark.parametrize("factor", [1.0001, 0.99])
def test_milp_figure_must_lie_in_the_linearisation_band(
    tmp_path: Path, figure_document: dict[str, Any], factor: float
) -> None:
    """The MILP's figure is a linearisation: it may not exceed the evaluated energy, nor fall
    below it by more than the tangents' errors (0.1 % of each profile's range)."""
    changed = copy.deepcopy(figure_document)
    changed["energy"]["milp"] = changed["energy"]["evaluated"] * factor
    code, output = _check(tmp_path, changed)
    assert code == 1, output
    assert "energy.milp" in output


def test_a_schedule_cannot_drop_a_real_collision_from_its_resolutions(tmp_path: Path) -> None:
    """The time optimum of the cell without its zone makes B2 and C2 collide (the thesis's
    first iteration, 10 s); listing no resolution must not make it pass: every declared
    zone is checked by default (--listed-only restores the old, trusting behaviour)."""
    from robocell_cli.cell.load import dump_cell, load_cell

    cell = load_cell(FIGURE)
    unzoned = tmp_path / "unzoned.yaml"
    unzoned.write_text(dump_cell(cell.model_copy(update={"collision_zones": []})))
    out = tmp_path / "colliding.json"
    result = runner.invoke(
        app, ["optimise", str(unzoned), "--objective", "time", "--out", str(out), "-q"]
    )
    assert result.exit_code == 0, result.output
    document = json.loads(out.read_text())
    assert document["cycle_time"] == pytest.approx(10.0) and document["resolutions"] == []
    document["cell"] = cell.name
    code, output = _check(tmp_path, document)
    assert code == 1, output
    assert "collision at B2:M" in output or "collision" in output
    code, output = _check(tmp_path, document, "--listed-only")
    assert code == 0, output


def test_schedule_of_another_cell_is_a_clean_error(
    tmp_path: Path, figure_document: dict[str, Any]
) -> None:
    path = tmp_path / "fig.json"
    path.write_text(json.dumps(figure_document))
    other = str(CELLS / "turntable-handover.yaml")
    for argv in (["check", other, str(path)], ["simulate", other, "--schedule", str(path)]):
        result = runner.invoke(app, argv)
        assert result.exit_code == 2, result.output
        assert "does not match the cell" in result.output
        assert "Traceback" not in result.output


@pytest.mark.parametrize("cell", EXAMPLE_CELLS, ids=lambda p: p.stem)
def test_optimise_output_passes_its_own_check(tmp_path: Path, cell: Path) -> None:
    out = tmp_path / "out.json"
    result = runner.invoke(app, ["optimise", str(cell), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    checked = runner.invoke(app, ["check", str(cell), str(out)])
    assert checked.exit_code == 0, checked.output


@pytest.mark.parametrize(
    "argv",
    [
        ["optimise", str(FIGURE), "--energy", "estimator"],
        ["estimator", "evaluate", str(FIGURE)],
    ],
)
def test_estimator_on_a_cell_without_robot_models_is_bad_input(argv: list[str]) -> None:
    result = runner.invoke(app, argv)
    assert result.exit_code == 2, result.output
    assert "this cell has no robot models" in result.output
    assert len(result.output.splitlines()) == 1


@pytest.mark.slow
def test_physics_cell_schedule_checks_against_the_cell_file(tmp_path: Path) -> None:
    """A physics cell gives only robot models and joints: check measures it the way optimise
    does, and checks the collision resolutions the schedule lists (the cell declares none),
    so deleting one that the schedule needs is caught."""
    cell = CELLS / "physics-two-robots.yaml"
    out = tmp_path / "p2.json"
    result = runner.invoke(app, ["optimise", str(cell), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    checked = runner.invoke(app, ["check", str(cell), str(out), "--json"])
    assert checked.exit_code == 0, checked.output
    report = json.loads(checked.stdout)
    document = json.loads(out.read_text())
    assert report["ok"]
    assert report["checked_resolutions"] == len(document["resolutions"]) > 0
    assert report["energy"] == pytest.approx(document["energy"]["evaluated"], rel=1e-9)

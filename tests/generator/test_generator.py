"""The cell generator: valid, seeded, feasible at its cycle time, solved and checked."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from robocell_cli.cell.graph import build_graph
from robocell_cli.generator import GeneratorParameters, generate_cell, parse_cfg, small
from robocell_cli.milp.backends import SolveOptions
from robocell_cli.milp.result import SolveStatus
from robocell_cli.solve.optimise import optimise_energy
from tests.conftest import SHARED_DATA, requires_shared_data

SHARED = SHARED_DATA / "bukata" / "generator"
TINY = GeneratorParameters(
    robots=2,
    points=(1, 2),
    sequences=(2, 2),
    sequence_length=(1, 1),
    collisions=(3, 5),
    static_prolongation=(0.0, 10.0),
)


def test_same_seed_same_cell() -> None:
    a, b = generate_cell(TINY, 7), generate_cell(TINY, 7)
    assert a.model_dump() == b.model_dump()
    assert a.model_dump() != generate_cell(TINY, 8).model_dump()


@pytest.mark.parametrize("solver", ["scip", "highs"])
def test_generated_cell_is_feasible_at_its_cycle_time(solver: str) -> None:
    """The cycle time is >= 1.1 times a feasible default choice's shortest cycle, so the
    energy MILP must find a schedule the checker accepts."""
    cell = generate_cell(TINY, 3, solver=solver)
    graph = build_graph(cell)
    assert graph.has_alternatives
    assert cell.cycle_time is not None
    outcome = optimise_energy(
        graph,
        cell.cycle_time,
        graph.collision_zones,
        solver=solver,
        options=SolveOptions(time_limit=60, threads=1),
    )
    assert outcome.status == SolveStatus.OPTIMAL
    assert outcome.check is not None and outcome.check.ok, outcome.check.violations


def test_structure_follows_the_parameters() -> None:
    cell = generate_cell(replace(TINY, robots=3), 1)
    assert [r.name for r in cell.robots] == ["R1", "R2", "R3"]
    for robot in cell.robots:
        names = [v.name for v in robot.vertices]
        assert names[0].endswith("-take") and names[-2:] == [
            f"{robot.name}-put",
            f"{robot.name}-home",
        ]
        assert len(names) == 2 + 3  # two sequences of one subtask, take, put, home
        for v in robot.vertices:
            assert 1 <= len(v.positions or []) <= 2
    assert len(cell.links) == 4  # two per table, two tables
    assert 3 <= len(cell.collision_zones) <= 5


def test_robot_count_is_checked() -> None:
    with pytest.raises(ValueError, match=r"2\.\.12"):
        small(13)


@requires_shared_data("bukata/generator/small_cells.cfg")
def test_parse_the_public_cfg() -> None:
    params = parse_cfg((SHARED / "small_cells.cfg").read_text())
    assert params.robots == 5
    assert params.degrees == (-1, 0, 1)
    assert len(params.mode_power) == 3


def test_cli_generate_writes_valid_cells(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from robocell_cli.cell.load import load_cell
    from robocell_cli.cli.app import app

    runner = CliRunner()
    result = runner.invoke(
        app, ["generate", "--robots", "2", "--seed", "3", "--count", "2", "-o", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    files = sorted(tmp_path.glob("*.yaml"))
    assert [f.name for f in files] == ["generated-R2-3.yaml", "generated-R2-4.yaml"]
    cell = load_cell(files[0])
    assert cell.model_dump() == generate_cell(small(2), 3).model_dump()
    bad = runner.invoke(app, ["generate", "--robots", "13", "-o", str(tmp_path)])
    assert bad.exit_code == 2 and "2..12" in bad.output
    cfg = tmp_path / "broken.cfg"
    cfg.write_text("# nothing useful\n5\n", encoding="utf-8")
    broken = runner.invoke(app, ["generate", "--config", str(cfg), "-o", str(tmp_path)])
    assert broken.exit_code == 2 and "broken.cfg" in broken.output


# short stays and one position per activity: little slack, so a longer cycle can be
# infeasible where a shorter one was not (seed 28: the dilated cycle time is such a one)
TIGHT = replace(
    TINY,
    robots=3,
    points=(1, 1),
    sequences=(1, 2),
    sequence_length=(1, 2),
    collisions=(8, 12),
    static_prolongation=(0.0, 3.0),
)


def test_cycle_time_is_one_the_default_choice_runs_at() -> None:
    """Feasibility is not monotone in the cycle time (module docstring).  For TIGHT seed 28
    the dilated cycle time (1.18 times the shortest) has no schedule for the default
    choice, so the generator takes a shorter one: the default choice (restricted by the
    anytime solve's own code, not the generator's) has a schedule at the cell's cycle time,
    within 1.2 times its shortest cycle, that the checker passes; at 1.2 times the
    shortest cycle it has none, though it has one at the shortest."""
    from robocell_cli.solve.anytime import default_choices
    from robocell_cli.solve.checker import check_schedule
    from robocell_cli.solve.greedy import restrict_to_choices
    from robocell_cli.solve.optimise import fastest_at_cycle, optimise_time

    cell = generate_cell(TIGHT, 28)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    choices = default_choices(graph)
    assert choices is not None
    restricted = restrict_to_choices(graph, choices)
    options = SolveOptions(time_limit=None, threads=1)
    shortest = optimise_time(restricted, restricted.collision_zones, options=options)
    assert shortest.cycle_time is not None and shortest.status == SolveStatus.OPTIMAL
    assert shortest.cycle_time <= cell.cycle_time <= 1.2 * shortest.cycle_time
    there = fastest_at_cycle(restricted, cell.cycle_time, restricted.collision_zones)
    assert there.schedule is not None
    report = check_schedule(cell, there.schedule, graph.collision_zones, graph=graph)
    assert report.ok, report.violations
    longer = fastest_at_cycle(restricted, 1.2 * shortest.cycle_time, restricted.collision_zones)
    assert longer.status == SolveStatus.INFEASIBLE

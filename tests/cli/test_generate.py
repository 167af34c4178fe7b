"""``robocell generate``: seed 179, validated and bounded ``.cfg`` values (issue 25, item 7)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.cli.app import app
from tests.conftest import ROOT

runner = CliRunner()

CFG_LINES = [
    "# a small set: every group on its own line, as in the Bukata generator's files",
    "2",  # 2: robots
    "50 100 40 40 15 15",  # 3: mode powers
    "0 0 0.5 1.3 20 35",  # 4: mode minimal idle times
    "0.5 2 0 12",  # 5: movement
    "250 350 0 60 60 85",  # 6: energy coefficients
    "-1 1",  # 7: degrees
    "0 5 0 40",  # 8: static
    "1 2",  # 9: points
    "1 2",  # 10: sequences
    "1 2",  # 11: sequence length
    "1.8 2.4",  # 12: vertex degree
    "100",  # 13: table handover probability
    "0",  # 14: robot handover probability
    "3 5",  # 15: collisions
    "1.10 1.20",  # 16: dilatation
]


def _cfg(tmp_path: Path, **lines: str) -> Path:
    """The small set with line N replaced by ``lines["line<N>"]``."""
    text = list(CFG_LINES)
    for key, value in lines.items():
        text[int(key.removeprefix("line")) - 1] = value
    path = tmp_path / "set.cfg"
    path.write_text("\n".join(text) + "\n")
    return path


def _default_choice_bounds(cell: Cell) -> list[tuple[float, float]]:
    """Per robot, its default choice's shortest and longest cycle, s, from the cell alone:
    each vertex's movement from its predecessor's first position to its own first, its
    post-wait and stay limit (none: unbounded)."""
    bounds = []
    for robot in cell.robots:
        shortest = longest = 0.0
        for k, vertex in enumerate(robot.vertices):
            before = robot.vertices[k - 1].name
            (path,) = [
                p
                for p in vertex.paths or []
                if p.from_ == before and p.from_position == "p1" and p.to_position == "p1"
            ]
            assert path.movement is not None
            shortest += path.movement.min + vertex.post_wait
            stay = float("inf") if vertex.max_stay is None else vertex.max_stay
            longest += path.movement.max + stay
        bounds.append((shortest, longest))
    return bounds


def test_two_robots_seed_179_generates_a_line_that_runs(tmp_path: Path) -> None:
    """Seed 179 drew stay limits under which R1 could not last as long as R2's shortest
    cycle (a RuntimeError before).  Now the cell is written, its cycle time lies within
    every robot's range, and the default choice (restricted by the anytime solve's own
    code) has a schedule at it that the checker passes."""
    from robocell_cli.milp.backends import SolveOptions
    from robocell_cli.solve.anytime import default_choices
    from robocell_cli.solve.checker import check_schedule
    from robocell_cli.solve.greedy import restrict_to_choices
    from robocell_cli.solve.optimise import fastest_at_cycle

    result = runner.invoke(app, ["generate", "--robots", "2", "--seed", "179", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    cell = load_cell(tmp_path / "generated-R2-179.yaml")
    assert cell.cycle_time is not None
    for shortest, longest in _default_choice_bounds(cell):
        assert shortest <= cell.cycle_time <= longest
    graph = build_graph(cell)
    choices = default_choices(graph)
    assert choices is not None
    restricted = restrict_to_choices(graph, choices)
    there = fastest_at_cycle(
        restricted,
        cell.cycle_time,
        restricted.collision_zones,
        options=SolveOptions(time_limit=None, threads=1),
    )
    assert there.schedule is not None
    report = check_schedule(cell, there.schedule, graph.collision_zones, graph=graph)
    assert report.ok, report.violations


@pytest.mark.parametrize(
    ("line", "value", "message"),
    [
        ("line16", "nan 1.2", "dilatation: not a finite number: 'nan'"),
        ("line16", "0.9 1.2", "dilatation: must be >= 1, got 0.9"),
        ("line5", "-1 2 0 12", "movement: movement_min must be > 0, got -1"),
        ("line8", "0 5 -3 40", "static: static_prolongation must be >= 0, got -3"),
        ("line3", "50 100 40", "mode_power: expected a multiple of 2 values, got 3"),
        ("line10", "1 x", "sequences: not a finite number: 'x'"),
        ("line9", "1 2.5", "points: must be integers, got 1 2.5"),
    ],
)
def test_bad_cfg_values_are_located_errors(
    tmp_path: Path, line: str, value: str, message: str
) -> None:
    cfg = _cfg(tmp_path, **{line: value})
    out = tmp_path / "out"
    result = runner.invoke(app, ["generate", "--config", str(cfg), "-o", str(out)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.stderr.splitlines() == [f"error: {cfg}:{line.removeprefix('line')}: {message}"]
    assert not out.exists()


def test_a_cfg_missing_lines_names_them(tmp_path: Path) -> None:
    cfg = tmp_path / "short.cfg"
    cfg.write_text("\n".join(CFG_LINES[:14]) + "\n")
    result = runner.invoke(app, ["generate", "--config", str(cfg), "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        f"error: {cfg}: expected 15 value lines, got 13 (missing: collisions, dilatation)"
    ]


@pytest.mark.parametrize(
    ("line", "value", "message"),
    [
        ("line15", "100000000 100000000", "collisions: must be at most 10000, got 1e+08"),
        ("line9", "1000 1000", "points: must be at most 10, got 1000"),
    ],
)
def test_cfg_beyond_the_generator_bounds_is_refused_at_once(
    tmp_path: Path, line: str, value: str, message: str
) -> None:
    """Before the bounds these ran for minutes; now the refusal comes before any drawing
    (a child process, so that a regression times out instead of hanging the tests)."""
    cfg = _cfg(tmp_path, **{line: value})
    out = str(tmp_path / "out")
    done = subprocess.run(
        [sys.executable, "-m", "robocell_cli", "generate", "--config", str(cfg), "-o", out],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [f"error: {cfg}:{line.removeprefix('line')}: {message}"]
    assert not (tmp_path / "out").exists()


def test_the_cfg_robot_count_is_replaced_by_the_option(tmp_path: Path) -> None:
    """The file's line says 30 robots; --robots 2 replaces it, so the set is usable."""
    cfg = _cfg(tmp_path, line2="30")
    result = runner.invoke(
        app, ["generate", "--config", str(cfg), "--robots", "2", "--seed", "3", "-o", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    assert len(load_cell(tmp_path / "generated-R2-3.yaml").robots) == 2


def test_an_existing_cell_is_refused_before_the_solves(tmp_path: Path) -> None:
    target = tmp_path / "generated-R2-3.yaml"
    target.write_text("old\n")
    result = runner.invoke(app, ["generate", "--robots", "2", "--seed", "3", "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        f"error: {target}: already exists; not replaced; give --force to replace it"
    ]
    assert target.read_text() == "old\n"

"""Ranges of the cell's numbers (docs/cell-format.md, Ranges): a value the solvers cannot
take is a located field error, not a traceback from ``optimise`` or a raw solver message."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from robocell_cli.cell.load import load_cell
from robocell_cli.cli.app import app
from tests.conftest import ALL_EXAMPLE_CELLS, FIXTURES, ROOT, example

runner = CliRunner()

Edit = Callable[[dict[str, Any]], None]


def _vertex(data: dict[str, Any], robot: int, vertex: int) -> dict[str, Any]:
    found: dict[str, Any] = data["robots"][robot]["vertices"][vertex]
    return found


def _write(tmp_path: Path, edit: Edit) -> Path:
    data = yaml.safe_load(example("figure-2-1").read_text())
    edit(data)
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


# Each value validated before and broke the solve: a traceback from optimise (exit 1), or
# SCIP's range message without file or place.
OUT_OF_RANGE: dict[str, tuple[Edit, str]] = {
    "duration 1e308": (
        lambda d: _vertex(d, 0, 0).update(movement={"min": 5.0, "max": 1e308}),
        "robots[0].vertices[0].movement.max",
    ),
    "duration 1e-300": (
        lambda d: _vertex(d, 0, 0).update(movement={"min": 1e-300, "max": 15.0}),
        "robots[0].vertices[0].movement.min",
    ),
    "profile coefficient 1e308": (
        lambda d: _vertex(d, 0, 0).update(energy_profile={-1: 1e308, 0: 400.0, 1: 450.0}),
        "robots[0].vertices[0].energy_profile[-1]",
    ),
    "profile term above 1e9 J on the durations": (
        # 1e12 / 5 s = 2e11 J: within the coefficients' range, not a movement's energy
        lambda d: _vertex(d, 0, 0).update(energy_profile={-1: 1e12, 0: 400.0, 1: 450.0}),
        "robots[0].vertices[0].energy_profile[-1]",
    ),
    "safety_gap 1e308": (
        lambda d: d.update(safety_gap=1e308),
        "safety_gap",
    ),
    "post_wait 1e308": (
        lambda d: _vertex(d, 1, 1).update(post_wait=1e308),
        "robots[1].vertices[1].post_wait",
    ),
    "power 1e308": (
        lambda d: _vertex(d, 1, 1).update(wait_power={"before": 1e308, "after": 500.0}),
        "robots[1].vertices[1].wait_power.before",
    ),
    "link offset 1e308": (
        lambda d: d["links"][0].update(offset=1e308),
        "links[0].offset",
    ),
    "sample energy 1e308": (
        lambda d: _vertex(d, 0, 0).update(
            samples=[
                {"speed": 10, "duration": 15.0, "energy": 1e308},
                {"speed": 100, "duration": 5.0, "energy": 1.0},
            ]
        ),
        "robots[0].vertices[0].samples[0].energy",
    ),
}


@pytest.mark.parametrize("case", list(OUT_OF_RANGE), ids=list(OUT_OF_RANGE))
def test_out_of_range_value_is_a_located_error_in_optimise(case: str, tmp_path: Path) -> None:
    edit, place = OUT_OF_RANGE[case]
    path = _write(tmp_path, edit)
    result = runner.invoke(app, ["optimise", str(path), "-q"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"error: {path}:"), lines
    assert f": {place}: " in lines[0], lines


def test_values_at_the_range_limits_optimise_and_check(tmp_path: Path) -> None:
    """The largest times and powers, the shortest movement and a profile term of 1e9 J at
    once: the solvers take them and the independent check passes."""

    def at_limits(d: dict[str, Any]) -> None:
        d.update(safety_gap=0.0)
        d["links"][0].update(offset=1e6)
        _vertex(d, 1, 1).update(post_wait=1e6, wait_power={"before": 1e6, "after": 1e6})
        # 1e6 / 1e-3 s = 1e9 J: the largest term allowed, at the shortest duration
        _vertex(d, 0, 0).update(
            movement={"min": 1e-3, "max": 1e6}, energy_profile={-1: 1e6, 0: 1e9, 1: 1e3}
        )

    path = _write(tmp_path, at_limits)
    result = runner.invoke(app, ["optimise", str(path), "-q"])
    assert result.exit_code == 0, result.output
    assert "independent check: passed" in result.stdout
    # the link offset and B2's post-wait alone make the cycle at least 2e6 s
    cycle = float(result.stdout.split("cycle time: ")[1].split(" s")[0].replace(",", ""))
    assert cycle >= 2e6


def test_just_beyond_a_limit_is_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, lambda d: d["links"][0].update(offset=1e6 * (1 + 1e-9)))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "links[0].offset: Input should be less than or equal to 1000000" in result.stderr


def test_every_example_and_valid_fixture_is_within_the_ranges() -> None:
    cells = [
        *ALL_EXAMPLE_CELLS,
        *sorted((ROOT / "examples").glob("*.yaml")),
        *sorted((FIXTURES / "valid").glob("*.yaml")),
    ]
    assert len(cells) >= len(ALL_EXAMPLE_CELLS) + 4
    for path in cells:
        load_cell(path)  # raises InputError with the place of any value out of range

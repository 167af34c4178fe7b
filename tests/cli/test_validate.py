"""`robocell validate`, `schema`, `--version` through typer's CliRunner and a subprocess."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli import __version__
from robocell_cli.cli.app import app
from tests.conftest import ALL_EXAMPLE_CELLS, FIXTURES, example

runner = CliRunner()


def test_validate_examples() -> None:
    result = runner.invoke(app, ["validate", *map(str, ALL_EXAMPLE_CELLS)])
    assert result.exit_code == 0, result.output
    assert result.output.count("valid cell") == len(ALL_EXAMPLE_CELLS)
    assert "3 robots (A, B, C), 5 vertices" in result.output


def test_validate_stops_at_first_invalid() -> None:
    bad = FIXTURES / "invalid" / "unknown-key.yaml"
    result = runner.invoke(app, ["validate", str(example("figure-2-1")), str(bad)])
    assert result.exit_code == 2
    assert "valid cell 'figure-2-1'" in result.stdout
    assert f"error: {bad}:8:9: robots[0].vertices[0].post_wiat: unknown key" in result.stderr
    assert "Traceback" not in result.output


@pytest.mark.parametrize(
    ("fixture", "line", "column", "path", "message"),
    [
        # line 8 is "        wings: 2": the unknown key starts in column 9
        (
            "robot-parameters-unknown-key",
            8,
            9,
            "wings",
            "unknown key (check its spelling; see `robocell schema` for the allowed keys)",
        ),
        # line 8 is '        standby_power_w: "450"': the string starts in column 26
        (
            "robot-parameters-string-number",
            8,
            26,
            "standby_power_w",
            "Input should be a valid number; got '450'",
        ),
        # line 8 is "        max_speed_deg_s: [100, ...]": the five-value list, column 26
        (
            "robot-parameters-wrong-length",
            8,
            26,
            "max_speed_deg_s",
            "List should have at least 6 items after validation, not 5",
        ),
        # line 8 is "        total_mass_kg: -1068": the value starts in column 24
        (
            "robot-parameters-negative-mass",
            8,
            24,
            "total_mass_kg",
            "Input should be greater than 0 (allowed: > 0.0); got -1068",
        ),
        # line 10 is "          - [-5, -140]": the A2 pair starts in column 13
        (
            "robot-parameters-limits-inverted",
            10,
            13,
            "position_limits_deg[1]",
            "lower limit must be below the upper one, got [-5.0, -140.0]",
        ),
    ],
)
def test_validate_locates_the_bad_robot_parameter(
    fixture: str, line: int, column: int, path: str, message: str
) -> None:
    """An error inside ``model.parameters`` names the exact field, its line and column."""
    bad = FIXTURES / "invalid" / f"{fixture}.yaml"
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2, result.output
    (error,) = result.stderr.strip().splitlines()
    assert error == f"error: {bad}:{line}:{column}: robots[0].model.parameters.{path}: {message}"
    assert "Traceback" not in result.output


def test_validate_truncated_typo_and_garbage(tmp_path: Path) -> None:
    text = example("turntable-handover").read_text()
    truncated = tmp_path / "truncated.yaml"
    truncated.write_text(text[: len(text) // 2 - 7])
    typo = tmp_path / "typo.yaml"
    typo.write_text(text.replace("post_wait:", "postwait:", 1))
    garbage = tmp_path / "garbage.yaml"
    garbage.write_bytes(bytes(range(256)) * 4)
    for path in (truncated, typo, garbage):
        result = runner.invoke(app, ["validate", str(path)])
        assert result.exit_code == 2, (path, result.output)
        lines = result.stderr.strip().splitlines()
        assert lines and all(line.startswith(f"error: {path}") for line in lines)
        assert "Traceback" not in result.output


def test_schema_is_json_schema(tmp_path: Path) -> None:
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["title"] == "Cell"
    assert "robots" in schema["required"]
    out = tmp_path / "schema.json"
    assert runner.invoke(app, ["schema", "--out", str(out)]).exit_code == 0
    assert json.loads(out.read_text()) == schema


def test_version() -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and __version__ in result.stdout


def test_installed_command_runs() -> None:
    exe = shutil.which("robocell") or str(Path(sys.executable).parent / "robocell")
    proc = subprocess.run(
        [exe, "validate", str(example("figure-2-1"))], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert "valid cell 'figure-2-1'" in proc.stdout
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "robocell_cli",
            "validate",
            str(FIXTURES / "invalid" / "no-robots.yaml"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr

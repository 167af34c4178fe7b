"""Summary lines count in the right number: check's "1 collision resolution",
validate's "1 vertex" (issue 14)."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS, FIXTURES

FIGURE = str(CELLS / "figure-2-1.yaml")


def test_one_collision_resolution_is_singular(tmp_path: Path) -> None:
    out = tmp_path / "s.json"
    optimised = CliRunner().invoke(app, ["optimise", FIGURE, "--out", str(out), "-q"])
    assert optimised.exit_code == 0, optimised.output
    checked = CliRunner().invoke(app, ["check", FIGURE, str(out)])
    assert checked.exit_code == 0, checked.output
    # Figure 2.1 declares one zone (B2:M x C2:M) and the schedule lists only that one
    match = re.search(
        r"\((\d+) collision resolution(s?) and (\d+) stated figure(s?) checked", checked.stdout
    )
    assert match is not None, checked.stdout
    assert match.group(1) == "1" and match.group(2) == ""
    assert int(match.group(3)) > 1 and match.group(4) == "s"


def test_validate_counts_one_vertex_in_the_singular() -> None:
    minimal = FIXTURES / "valid" / "minimal.yaml"
    result = CliRunner().invoke(app, ["validate", str(minimal)])
    assert result.exit_code == 0, result.output
    assert result.stdout == (
        f"{minimal}: valid cell 'minimal': 1 robot (R), 1 vertex (+1 implicit dummy), "
        "2 edges, 0 links, 0 collision zones; anchored cycles.\n"
    )

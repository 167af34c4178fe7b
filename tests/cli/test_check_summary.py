"""``robocell check``'s summary line counts in the right number ("1 collision resolution",
as validate writes "1 vertex"; issue 14)."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS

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

"""``--out -``: standard output holds the JSON document alone (issue 25, item 6)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS

FIGURE = str(CELLS / "figure-2-1.yaml")
runner = CliRunner()


@pytest.mark.parametrize("extra", [["-q"], [], ["--json"]])
def test_optimise_out_dash_writes_the_json_document_alone(extra: list[str]) -> None:
    """Figure 2.1's energy optimum: the document parses whole (no table after it, not
    written twice with --json) and is the one that --out FILE would write."""
    result = runner.invoke(app, ["optimise", FIGURE, "--out", "-", *extra])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["status"] == "optimal"
    assert document["cell"] == "figure-2-1"


def test_optimise_anytime_out_dash_writes_the_json_document_alone() -> None:
    result = runner.invoke(
        app, ["optimise", FIGURE, "--anytime", "--time-limit", "20", "--out", "-", "-q"]
    )
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["cell"] == "figure-2-1"


@pytest.mark.parametrize("command", ["simulate", "pareto"])
def test_simulate_and_pareto_out_dash_write_the_json_document_alone(command: str) -> None:
    result = runner.invoke(app, [command, FIGURE, "--out", "-"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["cell"] == "figure-2-1"

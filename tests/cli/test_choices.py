"""Option choices (issue 14): ``--help`` lists them, completion offers them, a bad value
exits 2 naming the option and the valid values; the public API still takes plain strings."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.milp.backends import backend_names
from robocell_cli.simulators import available
from robocell_cli.solve.options import OptimiseOptions
from tests.cli.test_completion import _complete


def _help(*command: str) -> str:
    result = CliRunner().invoke(app, [*command, "--help"], env={"COLUMNS": "300"})
    assert result.exit_code == 0, result.output
    return result.output


def _choices(text: str, option: str) -> list[str]:
    """The ``<a|b|c>`` choices shown beside ``option`` in a help text."""
    match = re.search(rf"{re.escape(option)}\s+(?:-\w\s+)?<([^>]*)>", text)
    assert match is not None, f"{option} not in help:\n{text}"
    return match.group(1).split("|")


def test_optimise_help_lists_every_choice() -> None:
    text = _help("optimise")
    assert _choices(text, "--objective") == ["energy", "time"]
    assert _choices(text, "--cuts") == ["lazy", "all"]
    assert _choices(text, "--energy") == ["auto", "measured", "estimator"]
    # the registered names, read from the registries (not a copy of them)
    assert _choices(text, "--solver") == backend_names()
    assert _choices(text, "--simulator") == ["auto", *available()]


@pytest.mark.parametrize("command", ["simulate", "pareto", "experiment"])
def test_simulator_choice_in_other_commands(command: str) -> None:
    assert _choices(_help(command), "--simulator") == ["auto", *available()]


@pytest.mark.parametrize("command", ["experiment", "generate", "pareto"])
def test_solver_choice_in_other_commands(command: str) -> None:
    """Every command with --solver lists the backends, as optimise does (issue 27)."""
    assert _choices(_help(command), "--solver") == backend_names()


def test_batch_help_lists_objective_and_solver() -> None:
    text = _help("batch")
    assert _choices(text, "--objective") == ["energy", "time"]
    assert _choices(text, "--solver") == backend_names()


@pytest.mark.parametrize(
    ("option", "valid"),
    [
        ("--objective", "'energy', 'time'"),
        ("--cuts", "'lazy', 'all'"),
        ("--energy", "'auto', 'measured', 'estimator'"),
        ("--solver", ", ".join(repr(n) for n in backend_names())),
        ("--simulator", ", ".join(repr(n) for n in ["auto", *available()])),
    ],
)
def test_bad_choice_exits_2_naming_option_and_choices(option: str, valid: str) -> None:
    # the cell does not exist: the choice is refused before the file is read
    result = CliRunner().invoke(
        app, ["optimise", "missing.yaml", option, "bogus"], env={"COLUMNS": "300"}
    )
    assert result.exit_code == 2
    text = " ".join(result.output.split())
    assert f"Invalid value for '{option}'" in text
    assert f"'bogus' is not one of {valid}" in text
    assert "Traceback" not in result.output


def test_completion_offers_the_choices() -> None:
    assert _complete("robocell optimise cell.yaml --objective ", 4) == ["energy", "time"]
    assert _complete("robocell optimise cell.yaml --cuts a", 4) == ["all"]


def test_public_api_still_takes_plain_strings() -> None:
    options = OptimiseOptions(objective="time", cuts="all", energy="measured", solver="highs")
    assert (options.objective, options.cuts, options.energy, options.solver) == (
        "time",
        "all",
        "measured",
        "highs",
    )

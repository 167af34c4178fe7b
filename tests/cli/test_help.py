"""``--help`` reads well (issue 27, item 7): docstrings reflowed to the terminal's width, and
every option's value shown as what it takes (``KEY=VALUE``, ``<float>``), not as a Python
type (``<list[str]>``)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app, reflowed
from tests.cli.test_flags import _every_command


def _help(*command: str, columns: int = 300) -> list[str]:
    result = CliRunner().invoke(app, [*command, "--help"], env={"COLUMNS": str(columns)})
    assert result.exit_code == 0, result.output
    return result.output.splitlines()


def test_a_docstring_paragraph_wraps_at_the_width_not_at_its_lines() -> None:
    # optimise's docstring breaks "shortest collision-free cycle" / "time." across lines
    lines = _help("optimise")
    (line,) = [line for line in lines if "Without --cycle or --relax" in line]
    assert "shortest collision-free cycle time." in line
    assert "2 on bad input." in line  # the paragraph's last line, joined to its first
    # at 80 columns it wraps where the width says, not where the docstring's lines end
    narrow = _help("optimise", columns=80)
    start = next(k for k, line in enumerate(narrow) if "Without --cycle" in line)
    assert narrow[start + 1].split()[:4] == ["collision-free", "cycle", "time.", "Each"]


def test_reflowed_joins_lines_and_keeps_paragraphs() -> None:
    text = "First line.\n\nA paragraph\n    broken here.\n\nAnother."
    assert reflowed(text) == "First line.\n\nA paragraph broken here.\n\nAnother."
    kept = "Intro.\n\n\b\nkept\nas is"
    assert reflowed(kept) == kept
    assert reflowed(None) is None


@pytest.mark.parametrize("command", _every_command(), ids=" ".join)
def test_no_option_shows_a_python_type(command: tuple[str, ...]) -> None:
    options = [line for line in _help(*command) if line.lstrip("│ *").startswith("-")]
    assert options, "no option rows found"
    assert [line for line in options if "list[" in line] == []


def test_simulator_options_take_key_value() -> None:
    for command in (("optimise",), ("simulate",), ("estimator", "evaluate")):
        (row,) = [line for line in _help(*command) if "--simulator-option" in line]
        assert row.split()[1:4] == ["--simulator-option", "-S", "KEY=VALUE"]


@pytest.mark.parametrize("command", _every_command(), ids=" ".join)
def test_no_argument_shows_a_python_type(command: tuple[str, ...]) -> None:
    """Arguments as options: no ``<list[Path]>``, and the usage line names each argument in
    capitals (``{CELL}...`` where many are taken), as its row in the arguments panel does."""
    lines = _help(*command)
    assert [line for line in lines if "list[" in line] == []
    (usage,) = [line for line in lines if "Usage:" in line]
    assert usage == usage.replace("{cell", "")  # no lower-case argument name


def test_many_cells_show_as_one_cell_repeated() -> None:
    for command in ("batch", "validate", "experiment"):
        lines = _help(command)
        (usage,) = [line for line in lines if "Usage:" in line]
        assert usage.split()[-1] == "{CELL}..."
        (row,) = [line for line in lines if "Cell files (YAML)" in line]
        assert row.split()[1:4] == ["*", "CELL", "<path>..."]

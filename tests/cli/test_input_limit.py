"""The input size limit from the command line: ``robocell --max-input-mib MIB COMMAND``
(issue 14: "refuse files over a documented size (an option raises it) before parsing").

The library's message names the limit only; the CLI adds the option that raises it.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.errors import OptionsError
from robocell_cli.io import (
    DEFAULT_MAX_BYTES,
    InputTooLargeError,
    current_input_limit,
    input_limit,
    read_text,
    set_input_limit,
)
from tests.conftest import CELLS

FIGURE = CELLS / "figure-2-1.yaml"


def _just_over_the_default_limit(tmp_path: Path) -> Path:
    """The Figure 2.1 cell padded with a comment to 10 bytes over 16 MiB: valid YAML."""
    text = FIGURE.read_bytes()
    padding = DEFAULT_MAX_BYTES + 10 - len(text) - 2
    path = tmp_path / "big.yaml"
    path.write_bytes(text + b"#" + b"x" * padding + b"\n")
    assert path.stat().st_size == DEFAULT_MAX_BYTES + 10
    return path


def test_a_file_just_over_the_limit_names_the_limit_and_the_option(tmp_path: Path) -> None:
    big = _just_over_the_default_limit(tmp_path)
    refused = CliRunner().invoke(app, ["validate", str(big)])
    assert refused.exit_code == 2
    assert refused.stdout == ""
    assert refused.stderr.splitlines() == [
        f"error: {big}: file of 16,777,226 bytes is larger than the input limit, 16 MiB "
        "(16,777,216 bytes); raise it with `robocell --max-input-mib MIB COMMAND ...`"
    ]
    raised = CliRunner().invoke(app, ["--max-input-mib", "17", "validate", str(big)])
    assert raised.exit_code == 0, raised.output
    assert "valid cell 'figure-2-1'" in raised.stdout
    # the limit applies to the one command only
    assert current_input_limit() == DEFAULT_MAX_BYTES


def test_the_option_also_lowers_the_limit_for_schedules(tmp_path: Path) -> None:
    """1 KiB (0.0009765625 MiB): the example cell (about 2 KB) is refused, by check too."""
    schedule = tmp_path / "s.json"
    schedule.write_text(json.dumps({"robots": []}))
    tiny = str(1 / 1024)
    result = CliRunner().invoke(app, ["--max-input-mib", tiny, "check", str(FIGURE), str(schedule)])
    assert result.exit_code == 2
    assert "larger than the input limit, 1,024 bytes; raise it with" in result.stderr


@pytest.mark.parametrize("value", ["0", "-1", "inf", "nan"])
def test_a_bad_limit_is_a_usage_error(value: str) -> None:
    result = CliRunner().invoke(app, ["--max-input-mib", value, "validate", str(FIGURE)])
    assert result.exit_code == 2
    assert "--max-input-mib" in result.stderr


def test_batch_workers_read_with_the_parents_limit(tmp_path: Path) -> None:
    """Pool workers (another process) refuse the cells at the lowered limit as well."""
    out = tmp_path / "rows.jsonl"
    cells = [str(FIGURE), str(CELLS / "body-welding.yaml")]
    result = CliRunner().invoke(
        app, ["--max-input-mib", str(1 / 1024), "batch", *cells, "--jobs", "2", "--jsonl", str(out)]
    )
    assert result.exit_code == 1, result.output
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["status"] for r in rows] == ["error", "error"]
    assert all("larger than the input limit, 1,024 bytes" in r["error"] for r in rows)
    # the rows are data (no flag in them); the CLI's error lines add the option
    assert all("--max-input-mib" not in r["error"] for r in rows)
    advice = "; raise it with `robocell --max-input-mib MIB COMMAND ...`"
    errors = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
    assert len(errors) == 2 and all(line.endswith(advice) for line in errors)


def test_library_message_names_no_flag(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("x" * 11)
    with pytest.raises(InputTooLargeError) as info:
        read_text(path, max_bytes=10)
    assert info.value.limit_bytes == 10
    assert "--" not in str(info.value) and "max_bytes" not in str(info.value)
    with input_limit(11):
        assert read_text(path) == "x" * 11
    assert current_input_limit() == DEFAULT_MAX_BYTES
    with pytest.raises(OptionsError):
        set_input_limit(0)

"""Float options that reach a solver or a timer: NaN, infinities, negative and huge values
exit 2 with one message naming the option, before any work (no traceback, no error row)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import example

runner = CliRunner()

CELL = str(example("figure-2-1"))

# (command and option, value, the message's start after "error: ")
CASES = [
    (["optimise", CELL, "--time-limit"], "inf", "--time-limit must be at most 1e+06 s, got inf"),
    (["optimise", CELL, "--time-limit"], "1e300", "--time-limit must be at most 1e+06 s"),
    (["optimise", CELL, "--time-limit"], "nan", "--time-limit must be positive, got nan"),
    (["optimise", CELL, "--time-limit"], "-1", "--time-limit must be positive, got -1.0"),
    (["optimise", CELL, "--anytime", "--time-limit"], "inf", "--time-limit must be at most"),
    (["batch", CELL, "--time-limit"], "inf", "--time-limit must be at most 1e+06 s, got inf"),
    (["experiment", CELL, "--time-limit"], "inf", "--time-limit must be at most"),
    (["optimise", CELL, "--gap"], "nan", "--gap must be in [0, 1), got nan"),
    (["optimise", CELL, "--gap"], "inf", "--gap must be in [0, 1), got inf"),
    (["optimise", CELL, "--gap"], "-0.1", "--gap must be in [0, 1), got -0.1"),
    (["optimise", CELL, "--cycle"], "nan", "--cycle must be a positive number of seconds"),
    (["optimise", CELL, "--cycle"], "-1", "--cycle must be a positive number of seconds"),
    (["optimise", CELL, "--cycle"], "inf", "--cycle must be at most 1e+09 s, got inf"),
    (["optimise", CELL, "--cycle"], "1e300", "--cycle must be at most 1e+09 s"),
    (["optimise", CELL, "--anytime", "--time-limit", "5", "--cycle"], "1e300", "--cycle must"),
    (["batch", CELL, "--cycle"], "inf", "--cycle must be at most 1e+09 s, got inf"),
    (["simulate", CELL, "--cycle"], "1e300", "--cycle must be at most 1e+09 s"),
    (["optimise", CELL, "--relax"], "nan", "--relax must be a non-negative percentage"),
    (["optimise", CELL, "--relax"], "-5", "--relax must be a non-negative percentage"),
    (["optimise", CELL, "--relax"], "inf", "--relax must be at most 10000 %, got inf"),
    (["batch", CELL, "--relax"], "inf", "--relax must be at most 10000 %"),
    (["experiment", CELL, "--relax"], "inf", "--relax must be at most 10000 %"),
    (["pareto", CELL, "--relax"], "inf", "--relax must be at most 10000 %"),
]


@pytest.mark.parametrize(
    ("command", "value", "message"), CASES, ids=[f"{c[0]} {c[-1]} {v}" for c, v, _ in CASES]
)
def test_bad_float_option_exits_2_naming_it(command: list[str], value: str, message: str) -> None:
    result = runner.invoke(app, [*command, value])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"error: {message}"), lines


def test_time_limit_at_its_bound_is_accepted() -> None:
    result = runner.invoke(app, ["optimise", CELL, "-q", "--time-limit", "1e6"])
    assert result.exit_code == 0, result.output
    assert "independent check: passed" in result.stdout

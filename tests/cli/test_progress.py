"""Progress in a log (issue 27, item 5): when stderr is not a terminal, plain lines at most
every ROBOCELL_PROGRESS_SECONDS (5 s by default); none with -q."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.cli.common import PROGRESS_SECONDS_VARIABLE, ProgressLines
from tests.conftest import example

FIGURE = str(example("figure-2-1"))
runner = CliRunner()  # stderr is not a terminal here, as in a log file


def _progress(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.startswith("[figure-2-1] ")]


def test_a_log_gets_plain_progress_lines(tmp_path: Path) -> None:
    out = tmp_path / "result.json"
    result = runner.invoke(app, ["optimise", FIGURE, "--out", str(out)])
    assert result.exit_code == 0, result.output
    lines = _progress(result.stderr)
    assert lines, result.stderr
    assert lines[0].startswith("[figure-2-1] time MILP: ")  # the first line at once
    assert "\x1b" not in result.stderr and "\r" not in result.stderr  # no live display
    # every line when the interval is 0: one per MILP of the loop (and the lines a solve
    # says of its incumbent and bound on the way, tests/solve/test_milp_progress.py)
    every = runner.invoke(app, ["optimise", FIGURE], env={PROGRESS_SECONDS_VARIABLE: "0"})
    milps = [line for line in _progress(every.stderr) if "collision(s)" in line]
    assert len(milps) == len(json.loads(out.read_text())["iterations"])


def test_the_anytime_solve_logs_incumbent_bound_and_gap() -> None:
    result = runner.invoke(
        app,
        ["optimise", FIGURE, "--anytime", "--time-limit", "20"],
        env={PROGRESS_SECONDS_VARIABLE: "0"},
    )
    assert result.exit_code == 0, result.output
    lines = _progress(result.stderr)
    assert lines
    # before the first schedule a bound alone (the relaxation without zones): energy "-"
    pattern = re.compile(r"^\[figure-2-1\] +[\d.]+ s  energy (?:.* J|-)  bound .*  gap .*  \(.+\)$")
    assert all(pattern.match(line) for line in lines), lines


@pytest.mark.parametrize("anytime", [[], ["--anytime", "--time-limit", "20"]])
def test_quiet_logs_nothing(anytime: list[str]) -> None:
    result = runner.invoke(
        app, ["optimise", FIGURE, "-q", *anytime], env={PROGRESS_SECONDS_VARIABLE: "0"}
    )
    assert result.exit_code == 0, result.output
    assert result.stderr == ""


def test_lines_are_spaced_by_the_interval(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(PROGRESS_SECONDS_VARIABLE, raising=False)
    now = [0.0]
    lines = ProgressLines(quiet=False, interactive=False, clock=lambda: now[0])
    for t in (0.0, 1.0, 4.9, 5.0, 7.0, 10.1):
        now[0] = t
        lines(f"at {t}")
    assert capsys.readouterr().err.splitlines() == ["at 0.0", "at 5.0", "at 10.1"]
    # on a terminal every line shows
    terminal = ProgressLines(quiet=False, interactive=True, clock=lambda: 0.0)
    terminal("a")
    terminal("b")
    assert capsys.readouterr().err.splitlines() == ["a", "b"]


def test_a_bad_interval_is_the_default(monkeypatch: pytest.MonkeyPatch) -> None:
    from robocell_cli.cli.common import progress_seconds

    for value, seconds in (("2.5", 2.5), ("0", 0.0), ("-1", 5.0), ("soon", 5.0)):
        monkeypatch.setenv(PROGRESS_SECONDS_VARIABLE, value)
        assert progress_seconds() == seconds

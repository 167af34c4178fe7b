"""Progress of one MILP solve in the loop: incumbent, bound and gap, at most once a second
(issue 27: a long single MILP showed nothing until it ended)."""

from __future__ import annotations

import math
import re

from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.solve.loop import MILP_PROGRESS_SECONDS, milp_progress, milp_progress_text
from tests.conftest import example


def test_energy_progress_says_best_bound_and_gap() -> None:
    """58,311.8 J against a bound of 58,000 J: gap (58,311.8 - 58,000) / 58,311.8 = 0.53 %."""
    text = milp_progress_text("energy", 58311.8, 58000.0)
    assert text == "energy MILP: best 58,311.8 J, bound 58,000.0 J, gap 0.53 %"


def test_time_progress_is_in_cycle_times() -> None:
    """The time MILP maximises tau = 1/omega: tau 1/12 is a 12-s cycle, a bound of 1/10 a
    10-s one, gap (12 - 10) / 12 = 16.67 %."""
    text = milp_progress_text("time", 1.0 / 12.0, 1.0 / 10.0)
    assert text == "time MILP: cycle 12.0000 s, bound 10.0000 s, gap 16.67 %"


def test_nothing_known_yet_is_a_dash() -> None:
    assert milp_progress_text("energy", math.nan, 50.0) == (
        "energy MILP: best -, bound 50.0 J, gap -"
    )
    assert milp_progress_text("time", math.nan, math.nan) == ("time MILP: cycle -, bound -, gap -")


def test_progress_is_said_at_most_once_a_second() -> None:
    """Reports at 0, 0.5, 1.0 and 2.5 s of a clock: said at 0, 1.0 and 2.5 s."""
    said: list[str] = []
    now = [0.0]
    report = milp_progress("energy", said.append, clock=lambda: now[0])
    for t, best in ((0.0, 100.0), (0.5, 99.0), (MILP_PROGRESS_SECONDS, 98.0), (2.5, 97.0)):
        now[0] = t
        report(best, 90.0)
    assert [line.split(",")[0] for line in said] == [
        "energy MILP: best 100.0 J",
        "energy MILP: best 98.0 J",
        "energy MILP: best 97.0 J",
    ]


def test_optimise_shows_milp_progress_and_quiet_shows_none() -> None:
    """figure-2-1 through the CLI (stderr not a terminal, lines every 0 s): the time MILP
    with the cut of B2 and C2 branches, and says its incumbent, bound and gap on the way
    (cycle times in s); with -q nothing is said."""
    runner = CliRunner(env={"ROBOCELL_PROGRESS_SECONDS": "0"})
    shown = runner.invoke(app, ["optimise", str(example("figure-2-1"))])
    assert shown.exit_code == 0, shown.output
    on_the_way = re.compile(r"^\[figure-2-1\] time MILP: cycle [\d.]+ s, bound [\d.]+ s, gap ")
    assert any(on_the_way.match(line) for line in shown.stderr.splitlines()), shown.stderr
    quiet = runner.invoke(app, ["optimise", str(example("figure-2-1")), "-q"])
    assert quiet.exit_code == 0
    assert "bound" not in quiet.stderr

"""Reading schedule documents: validated as a whole, strict, no unknown keys, every
problem located by file and JSON path; deep nesting refused (``robocell check``)."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from robocell_cli.errors import InputError
from robocell_cli.io import MAX_JSON_DEPTH
from robocell_cli.schedule import load_schedule
from tests.conftest import FIXTURES, example

runner = CliRunner()
FIGURE = str(example("figure-2-1"))


@pytest.fixture(scope="module")
def document(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("schedule") / "fig.json"
    result = runner.invoke(app, ["optimise", FIGURE, "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    loaded: dict[str, Any] = json.loads(out.read_text())
    return loaded


def _vertex(doc: dict[str, Any]) -> dict[str, Any]:
    found: dict[str, Any] = doc["robots"][1]["vertices"][0]
    return found


BROKEN: dict[str, tuple[Callable[[dict[str, Any]], None], str, str]] = {
    # before: TypeError traceback
    "movement as a string": (
        lambda d: _vertex(d).update(movement="5"),
        "robots[1].vertices[0].movement",
        "Input should be a valid number; got '5'",
    ),
    # before: "__init__() got an unexpected keyword argument" without a place
    "unknown vertex key": (
        lambda d: _vertex(d).update(movment=5.0),
        "robots[1].vertices[0].movment",
        "unknown key (check its spelling)",
    ),
    # before: accepted silently
    "unknown top-level key": (
        lambda d: d.update(cycle_tme=12.0),
        "cycle_tme",
        "unknown key (check its spelling)",
    ),
    "unknown energy key": (
        lambda d: d["energy"].update(simulatd=1.0),
        "energy.simulatd",
        "unknown key (check its spelling)",
    ),
    "boolean as a number": (
        lambda d: d["robots"][0].update(initial_wait=True),
        "robots[0].initial_wait",
        "Input should be a valid number; got True",
    ),
    "robot without vertices": (
        lambda d: d["robots"][2].pop("vertices"),
        "robots[2].vertices",
        "required key is missing",
    ),
}


@pytest.mark.parametrize("case", list(BROKEN), ids=list(BROKEN))
def test_a_broken_document_is_one_located_error_in_check(
    case: str, document: dict[str, Any], tmp_path: Path
) -> None:
    edit, place, message = BROKEN[case]
    changed = copy.deepcopy(document)
    edit(changed)
    path = tmp_path / "schedule.json"
    path.write_text(json.dumps(changed))
    result = runner.invoke(app, ["check", FIGURE, str(path)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and result.stdout == ""
    assert result.stderr.splitlines() == [f"error: {path}: {place}: {message}"]


def test_every_problem_is_reported_together(document: dict[str, Any], tmp_path: Path) -> None:
    changed = copy.deepcopy(document)
    _vertex(changed).update(movement="5", movment=5.0)
    changed.update(bogus=1)
    path = tmp_path / "schedule.json"
    path.write_text(json.dumps(changed))
    with pytest.raises(InputError) as info:
        load_schedule(path)
    assert sorted(p.path for p in info.value.problems) == [
        "bogus",
        "robots[1].vertices[0].movement",
        "robots[1].vertices[0].movment",
    ]


def test_documents_robocell_writes_still_load(document: dict[str, Any], tmp_path: Path) -> None:
    path = tmp_path / "fig.json"
    path.write_text(json.dumps(document))
    assert load_schedule(path).cycle_time == document["cycle_time"]
    # an anytime result (with its `anytime` record and alternatives' choices)
    anytime = load_schedule(FIXTURES / "schedules" / "generated-R5-3-anytime.json")
    assert anytime.cell == "generated-R5-3" and len(anytime.robots) == 5


@pytest.mark.parametrize("depth", [MAX_JSON_DEPTH + 1, 100_000])
def test_deep_nesting_is_refused_at_its_place(depth: int, tmp_path: Path) -> None:
    """100,000 levels gave a RecursionError traceback; anything deeper than the limit is
    refused where the limit is crossed."""
    path = tmp_path / "deep.json"
    head = '{"cycle_time": 1.0,\n "robots": '
    path.write_text(head + "[" * depth + "]" * depth + "}")
    result = runner.invoke(app, ["check", FIGURE, str(path)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    # line 2 is ' "robots": [[[...': the outer object is level 1, the first "[" (column
    # 12) level 2, so level MAX_JSON_DEPTH + 1 is MAX_JSON_DEPTH - 1 brackets further
    column = 12 + MAX_JSON_DEPTH - 1
    assert result.stderr.splitlines() == [
        f"error: {path}:2:{column}: nested deeper than {MAX_JSON_DEPTH} levels"
    ]


def test_nesting_at_the_limit_is_read(tmp_path: Path) -> None:
    path = tmp_path / "deep.json"
    inner = MAX_JSON_DEPTH - 1  # the outer object is one level
    path.write_text('{"a": ' + "[" * inner + "]" * inner + "}")
    with pytest.raises(InputError, match="not a schedule: expected an object"):
        load_schedule(path)

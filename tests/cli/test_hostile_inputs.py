"""Nothing a user can type gives a Python traceback (issue 25, "Done when").

Every command is run with a table of hostile arguments and files: each must end with the
exit code the docs give for it (2 for bad input or options, 1 where a command documents a
failure it reports as data, such as a batch row), say what is wrong on stderr (one
``error:`` line, or click's usage box for an option click itself refuses), and raise no
exception of its own.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import example

FIG = str(example("figure-2-1"))

HOSTILE_CELLS: dict[str, str | bytes] = {
    "binary.yaml": b"\x00\x01\xff\xfe not text",
    "empty.yaml": "",
    "list.yaml": "- a\n- b\n",
    "scalar.yaml": "42\n",
    "tabs.yaml": "name: x\nrobots:\n\t- name: R\n",
    "unclosed.yaml": "name: [x\n",
    "deep.yaml": "a: " + "[" * 200 + "]" * 200 + "\n",
    "nan-duration.yaml": (
        "name: n\nrobots:\n  - name: R\n    vertices:\n"
        "      - name: v\n        movement: {min: .nan, max: 2.0}\n"
    ),
    "huge-duration.yaml": (
        "name: h\nrobots:\n  - name: R\n    vertices:\n"
        "      - name: v\n        movement: {min: 1.0, max: 1.0e308}\n"
    ),
    "negative-wait.yaml": (
        "name: w\nrobots:\n  - name: R\n    vertices:\n"
        "      - name: v\n        movement: {min: 1.0, max: 2.0}\n        post_wait: -1\n"
    ),
    "typo.yaml": (
        "name: t\nrobots:\n  - name: R\n    vertices:\n"
        "      - name: v\n        movment: {min: 1.0, max: 2.0}\n"
    ),
    "no-robots.yaml": "name: e\nrobots: []\n",
    "duplicate-vertex.yaml": (
        "name: d\nrobots:\n  - name: R\n    vertices:\n"
        "      - name: v\n        movement: {min: 1.0, max: 2.0}\n"
        "      - name: v\n        movement: {min: 1.0, max: 2.0}\n"
    ),
    "long-name.yaml": (
        "name: "
        + "x" * 100_000
        + "\nrobots:\n  - name: R\n    vertices:\n"
        + "      - name: v\n        movement: {min: 1.0, max: 0.5}\n"
    ),
}
"""Cell files a hostile or careless user might give; every one is invalid."""

HOSTILE_SCHEDULES: dict[str, str | bytes] = {
    "binary.json": b"\x00\xff\xfe",
    "empty.json": "",
    "array.json": "[]\n",
    "string-number.json": '{"cycle_time": "12", "robots": []}\n',
    "deep.json": "[" * 100_000 + "]" * 100_000,
    "nan.json": '{"cycle_time": NaN, "robots": []}\n',
}
"""Schedule documents for ``check`` and ``simulate --schedule``; every one is invalid."""


def _files(tmp_path: Path, files: dict[str, str | bytes]) -> None:
    for name, content in files.items():
        target = tmp_path / name
        if isinstance(content, bytes):
            target.write_bytes(content)
        else:
            target.write_text(content)


def _cases() -> list[tuple[str, list[str], int]]:
    """(id, arguments, expected exit code); ``{tmp}`` is the test's directory."""
    cases: list[tuple[str, list[str], int]] = []
    for name in HOSTILE_CELLS:
        for command in (["validate"], ["optimise"], ["simulate"], ["experiment"], ["pareto"]):
            cases.append((f"{command[0]}-{name}", [*command, f"{{tmp}}/{name}"], 2))
    for name in HOSTILE_SCHEDULES:
        cases.append((f"check-{name}", ["check", FIG, f"{{tmp}}/{name}"], 2))
        cases.append(
            (f"simulate-schedule-{name}", ["simulate", FIG, "--schedule", f"{{tmp}}/{name}"], 2)
        )
    options = [
        ("cycle-negative", ["optimise", FIG, "--cycle", "-1"]),
        ("cycle-nan", ["optimise", FIG, "--cycle", "nan"]),
        ("cycle-inf", ["optimise", FIG, "--cycle", "inf"]),
        ("relax-nan", ["optimise", FIG, "--relax", "nan"]),
        ("relax-negative", ["optimise", FIG, "--relax", "-5"]),
        ("time-limit-inf", ["optimise", FIG, "--time-limit", "inf"]),
        ("time-limit-zero", ["optimise", FIG, "--time-limit", "0"]),
        ("gap-two", ["optimise", FIG, "--gap", "2"]),
        ("solver-unknown", ["optimise", FIG, "--solver", "cplex"]),
        ("objective-unknown", ["optimise", FIG, "--objective", "cost"]),
        ("out-directory", ["optimise", FIG, "--out", "{tmp}"]),
        ("out-missing-parent", ["optimise", FIG, "--out", "{tmp}/no/such/dir/x.json"]),
        ("plot-bad-suffix", ["optimise", FIG, "--plot", "{tmp}/x.gif"]),
        ("sim-option-no-equals", ["optimise", FIG, "--sim-option", "x"]),
        ("simulator-unknown", ["optimise", FIG, "--simulator", "nope"]),
        ("speed-zero", ["simulate", FIG, "--speed", "0"]),
        ("speed-huge", ["simulate", FIG, "--speed", "1e400"]),
        ("pareto-steps-zero", ["pareto", FIG, "--steps", "0"]),
        ("pareto-steps-float", ["pareto", FIG, "--steps", "1e9"]),
        ("batch-jobs-zero", ["batch", FIG, "--jobs", "0"]),
        ("batch-tolerance-nan", ["batch", FIG, "--expect", FIG, "--tolerance", "nan"]),
        ("batch-expect-binary", ["batch", FIG, "--expect", "{tmp}/binary.json"]),
        ("generate-robots-zero", ["generate", "--robots", "0", "--seed", "1", "--out", "{tmp}/g"]),
        ("generate-robots-many", ["generate", "--robots", "999", "--out", "{tmp}/g"]),
        ("import-binary", ["import", "bukata", "{tmp}/binary.yaml", "--out", "{tmp}/i"]),
        ("import-empty", ["import", "bukata", "{tmp}/empty.yaml", "--out", "{tmp}/i"]),
        ("import-missing", ["import", "bukata", "{tmp}/none.xml", "--out", "{tmp}/i"]),
        ("estimator-train-missing", ["estimator", "train", "{tmp}/none.csv"]),
        ("estimator-evaluate-binary", ["estimator", "evaluate", "{tmp}/binary.yaml"]),
        ("schema-out-directory", ["schema", "--out", "{tmp}"]),
        ("max-input-mib-zero", ["--max-input-mib", "0", "validate", FIG]),
        ("max-input-mib-nan", ["--max-input-mib", "nan", "validate", FIG]),
        ("unknown-command", ["frobnicate"]),
    ]
    cases += [(name, args, 2) for name, args in options]
    # batch reports a bad cell as a failed row (documented: exit 1, the other jobs go on)
    cases.append(("batch-binary-cell", ["batch", "{tmp}/binary.yaml"], 1))
    return cases


CASES = _cases()


@pytest.mark.parametrize(("args", "code"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_hostile_input_is_refused_with_a_message_and_no_traceback(
    args: list[str], code: int, tmp_path: Path
) -> None:
    _files(tmp_path, HOSTILE_CELLS)
    _files(tmp_path, HOSTILE_SCHEDULES)
    given = [a.replace("{tmp}", str(tmp_path)) for a in args]
    result = CliRunner().invoke(app, given)
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        f"{result.exception!r} escaped"
    )
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output
    said = _what_it_says(result.stderr)
    assert said, f"nothing on stderr: {result.output!r}"


def _what_it_says(stderr: str) -> str:
    """The message: the one ``error:`` line (first of the lines), or click's usage box
    for an option or command click refuses before robocell sees it."""
    lines = [line for line in stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("error:")]
    if errors:
        assert lines[0].startswith("error:"), lines
        return errors[0]
    assert lines and lines[0].startswith("Usage:"), lines
    return "\n".join(lines)

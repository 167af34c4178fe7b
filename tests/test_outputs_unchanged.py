"""Command output on the example cells is what it was before the API redesign.

The full comparison (every cell, experiment, pareto, batch) is
``benchmarks/compare_outputs.py``; this test repeats the fast part of it against the capture
in tests/fixtures/outputs (numbers within a relative 1e-9; wall-clock times dropped).
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from types import ModuleType

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app

ROOT = Path(__file__).resolve().parent.parent
CAPTURE = ROOT / "tests" / "fixtures" / "outputs"


def _compare_outputs() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "compare_outputs", ROOT / "benchmarks" / "compare_outputs.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    ("name", "args"),
    [
        ("optimise-figure-2-1", ["optimise", "cells/figure-2-1.yaml", "--json", "--quiet"]),
        (
            "optimise-figure-2-1-time",
            ["optimise", "cells/figure-2-1.yaml", "--json", "--objective", "time"],
        ),
        (
            "optimise-body-welding-relax",
            ["optimise", "cells/body-welding.yaml", "--json", "--relax", "15"],
        ),
        ("optimise-turntable-handover", ["optimise", "cells/turntable-handover.yaml", "--json"]),
    ],
)
def test_optimise_output_is_unchanged(
    name: str, args: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    compare = _compare_outputs()
    monkeypatch.chdir(ROOT)
    result = CliRunner().invoke(app, args)
    now = {"exit": result.exit_code, "output": compare._strip(json.loads(result.stdout))}
    before = json.loads((CAPTURE / f"{name}.json").read_text())
    # the capture ran with absolute cell paths; the documents do not contain them.  Keys
    # that later features add (new per-iteration figures, chosen alternatives, the basis
    # of the cycle time) are allowed; every figure that was there must be unchanged.
    changed = [d for d in compare.differences(before, now) if not d.endswith("only in after")]
    assert changed == []


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [
        "physics-turntable",
        "physics-two-robots",
        "physics-three-robots",
        "physics-turntable-estimator",
        "physics-two-robots-estimator",
        "physics-three-robots-estimator",
    ],
)
def test_physics_optimise_output_is_unchanged(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """The physics cells against their capture (re-captured with issue 15's physics, and
    again with fractional collision cuts: tests/fixtures/outputs/README.md)."""
    compare = _compare_outputs()
    monkeypatch.chdir(ROOT)
    cell = name.removesuffix("-estimator")
    args = ["optimise", f"cells/{cell}.yaml", "--json", "--quiet"]
    if name.endswith("-estimator"):
        args += ["--energy", "estimator"]
    result = CliRunner().invoke(app, args)
    now = {"exit": result.exit_code, "output": compare._strip(json.loads(result.stdout))}
    before = json.loads((CAPTURE / f"optimise-{name}.json").read_text())
    changed = [d for d in compare.differences(before, now) if not d.endswith("only in after")]
    assert changed == []

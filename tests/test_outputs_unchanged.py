"""Command output on the example cells is what it was before the API redesign.

The full comparison (every cell, experiment, pareto, batch) is
``benchmarks/compare_outputs.py``; this test repeats the fast part of it against the capture
in tests/fixtures/outputs (numbers within a relative 1e-9; wall-clock times dropped).
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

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


PHYSICS_RUNS = [
    "physics-turntable",
    "physics-two-robots",
    "physics-three-robots",
    "physics-turntable-estimator",
    "physics-two-robots-estimator",
    "physics-three-robots-estimator",
]


def _physics_args(name: str) -> list[str]:
    cell = name.removesuffix("-estimator")
    args = ["optimise", f"cells/{cell}.yaml", "--json", "--quiet"]
    if name.endswith("-estimator"):
        args += ["--energy", "estimator"]
    return args


def _physics_run(name: str, tmp_path: Path) -> tuple[dict[str, Any], list[str]]:
    """``optimise`` on a physics cell (as the capture ran it), and what differs in meaning
    from its capture; the schedule it wrote is checked by ``robocell check`` against every
    declared zone (exit 0)."""
    compare = _compare_outputs()
    out = tmp_path / f"{name}.json"
    result = CliRunner().invoke(app, [*_physics_args(name), "--out", str(out)])
    assert result.exit_code == 0, result.output
    doc = compare._strip(json.loads(out.read_text()))
    cell = f"cells/{name.removesuffix('-estimator')}.yaml"
    checked = CliRunner().invoke(app, ["check", cell, str(out), "--all-zones"])
    assert checked.exit_code == 0, checked.output
    now = {"exit": result.exit_code, "output": doc}
    before = json.loads((CAPTURE / f"optimise-{name}.json").read_text())
    changed = [
        d for d in compare.meaning_differences(before, now) if not d.endswith("only in after")
    ]
    return doc, changed


@pytest.mark.slow
@pytest.mark.parametrize("name", PHYSICS_RUNS)
def test_physics_optimise_output_means_the_same(
    name: str, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """The physics cells against their capture, by meaning (tests/fixtures/outputs/README.md:
    status, the checker's verdict, energies within 0.1 %, cycle times within one collision
    sample, the cuts as a set): the loop's path depends on the processor's floating point."""
    monkeypatch.chdir(ROOT)
    _, changed = _physics_run(name, tmp_path)
    assert changed == []


def _nudge_measurements(monkeypatch: pytest.MonkeyPatch, ulps: int, factor: float = 1.0) -> None:
    """The physics simulator's measured energies and powers moved by ``ulps`` units in the
    last place (what another processor's BLAS kernels do to them) and scaled by
    ``factor`` (a regression)."""
    import numpy as np

    from robocell_cli.simulators import physics

    measured = physics._measurement

    def nudged(value: float | None) -> float | None:
        if value is None:
            return None
        out = float(value) * factor
        for _ in range(ulps):
            out = float(np.nextafter(out, np.inf))
        return out

    def shifted(vertex: str, speed: float, result: Any) -> Any:
        m = measured(vertex, speed, result)
        return dataclasses.replace(
            m,
            energy=nudged(m.energy),
            power_before=nudged(m.power_before),
            power_after=nudged(m.power_after),
        )

    monkeypatch.setattr(physics, "_measurement", shifted)


@pytest.mark.slow
def test_physics_comparison_holds_under_last_bit_noise_and_catches_regressions(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """Issue 22, item 4: measured energies and powers moved by 3 ulps (a stand-in for the
    other processor) still mean the same as the capture; scaled by 1.01 (a changed energy
    model) they do not, and the energies are what the comparison names."""
    monkeypatch.chdir(ROOT)
    with monkeypatch.context() as patch:
        _nudge_measurements(patch, ulps=3)
        _, changed = _physics_run("physics-turntable", tmp_path)
    assert changed == []
    with monkeypatch.context() as patch:
        _nudge_measurements(patch, ulps=0, factor=1.01)
        _, changed = _physics_run("physics-turntable", tmp_path)
    assert any(d.startswith("/output/energy/milp") for d in changed), changed
    assert any(d.startswith("/output/energy/simulated") for d in changed), changed


@pytest.mark.slow
def test_physics_comparison_catches_a_lost_cut(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """A loop that loses one cut (it never learns the phase pair of the first collision it
    meets) is caught: its cuts differ from the capture's (on physics-turntable it still
    ends collision-free, around the lost pair by other cuts)."""
    from robocell_cli.solve import loop

    monkeypatch.chdir(ROOT)
    learned = loop.learn_cut
    lost: list[Any] = []

    def forgetful(cut: Any, current: Any, fresh: Any = ()) -> Any:
        lost[:] = lost or [cut.pair()]
        return [] if cut.pair() == lost[0] else learned(cut, current, fresh)

    monkeypatch.setattr(loop, "learn_cut", forgetful)
    compare = _compare_outputs()
    result = CliRunner().invoke(app, _physics_args("physics-turntable"))
    now = {"exit": result.exit_code, "output": compare._strip(json.loads(result.stdout))}
    before = json.loads((CAPTURE / "optimise-physics-turntable.json").read_text())
    changed = [
        d for d in compare.meaning_differences(before, now) if not d.endswith("only in after")
    ]
    assert any(d.startswith("/output/resolutions: ") for d in changed), changed


def _scaled(doc: Any, keys: set[str], factor: float) -> Any:
    """``doc`` with the numbers under ``keys`` (at any depth) multiplied by ``factor``."""
    if isinstance(doc, dict):
        return {
            k: v * factor if k in keys and isinstance(v, float) else _scaled(v, keys, factor)
            for k, v in doc.items()
        }
    if isinstance(doc, list):
        return [_scaled(v, keys, factor) for v in doc]
    return doc


def test_meaning_comparison_accepts_what_another_processor_changes() -> None:
    """Cuts in another order, energies 0.05 % and cycle times 0.01 s apart, windows one
    rounding step (1e-4) apart, other iterations and other figures in the notes: the same
    result (the tolerances of tests/fixtures/outputs/README.md)."""
    compare = _compare_outputs()
    before = json.loads((CAPTURE / "optimise-physics-turntable.json").read_text())
    after = json.loads(json.dumps(before))
    out = after["output"]
    out["resolutions"] = list(reversed(out["resolutions"]))
    out["resolved"] = list(reversed(out["resolved"]))
    fractional = next(r for r in out["resolutions"] if len(r) == 8)
    lo, hi = compare._window(fractional[6])
    fractional[6] = f"{lo:.4f}..{max(hi - 1e-4, lo):.4f}"
    out["iterations"] = out["iterations"][:3]
    out["notes"] = [n.replace("0", "1") for n in out["notes"]]
    after["output"] = _scaled(out, compare.ENERGY_KEYS, 1.0005)
    after["output"]["cycle_time"] += 0.01
    assert compare.meaning_differences(before, after) == []
    # and the exact comparison sees every one of those changes
    assert len(compare.differences(before, after)) > 10


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (lambda o: _scaled(o, {"milp"}, 1.01), "/output/energy/milp"),
        (lambda o: _scaled(o, {"simulated"}, 0.99), "/output/energy/simulated"),
        (lambda o: {**o, "cycle_time": o["cycle_time"] + 0.05}, "/output/cycle_time"),
        (lambda o: {**o, "resolutions": o["resolutions"][1:]}, "/output/resolutions: "),
        (lambda o: {**o, "status": "feasible"}, "/output/status"),
        (lambda o: {**o, "check": {**o["check"], "ok": False}}, "/output/check/ok"),
        (lambda o: {**o, "notes": ["energy check: iteration limit"]}, "/output/notes"),
        (
            lambda o: {
                **o,
                "resolutions": [
                    [*r[:6], "0.0..1.0", "0.0..1.0"] if len(r) == 8 else r for r in o["resolutions"]
                ],
            },
            "windows",
        ),
    ],
    ids=[
        "energy-1pct",
        "simulated-1pct",
        "cycle-0.05s",
        "lost-cut",
        "status",
        "check",
        "note",
        "window",
    ],
)
def test_meaning_comparison_catches_a_real_change(
    change: Callable[[dict[str, Any]], dict[str, Any]], expected: str
) -> None:
    """Energies 1 % off, a cycle 0.05 s off, a lost cut, a widened window, another status,
    a failed check, another kind of note: each is named."""
    compare = _compare_outputs()
    before = json.loads((CAPTURE / "optimise-physics-turntable.json").read_text())
    after = {"exit": before["exit"], "output": change(json.loads(json.dumps(before["output"])))}
    changed = compare.meaning_differences(before, after)
    assert any(expected in d for d in changed), changed


def _experiment_changed(factor: float) -> list[str]:
    compare = _compare_outputs()
    before = json.loads((CAPTURE / "experiment-physics-two-robots.json").read_text())
    keys = compare.ENERGY_KEYS | compare.KILOJOULE_KEYS
    after = {"exit": before["exit"], "output": _scaled(before["output"], keys, factor)}
    return list(compare.meaning_differences(before, after))


def test_meaning_comparison_reads_an_experiment_s_tables_as_energies() -> None:
    """An experiment's table energies (J and kJ) 0.05 % apart are the same result (their
    percentages move by well under 0.2 points); 1 % apart they are named."""
    assert _experiment_changed(1.0005) == []
    changed = _experiment_changed(1.01)
    assert any("milp_kJ" in d for d in changed) and any("energy_J" in d for d in changed)

"""Capture the JSON output of robocell's commands on cells/ and compare two captures.

Used to show that a refactoring leaves every command's output unchanged::

    python benchmarks/compare_outputs.py capture OUT_DIR     # with the code to compare
    python benchmarks/compare_outputs.py compare BEFORE_DIR AFTER_DIR

``capture`` runs ``robocell optimise CELL --json`` for every cells/*.yaml (plus the
estimator variant on the physics cells), ``robocell experiment --json`` and ``robocell batch
--jsonl`` on a few cells, with the ``robocell`` found on PATH (so PYTHONPATH picks the
code).  Volatile values (wall-clock times, paths of temporary files) are dropped before
saving.

Two comparisons (tests/fixtures/outputs/README.md says why each applies where):

- :func:`differences`: every value, numbers within a relative 1e-9.  For the replay cells,
  whose answers are exact and order-defined on every processor.
- :func:`meaning_differences`: what a physics cell's result means (status, the check, the
  energies and cycle time within tolerances derived from the loop, the cuts as a set), not
  the path the loop took to it.  ``compare`` uses it for files whose name holds
  ``physics`` and for ``batch.json``.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
VOLATILE = {"solve_seconds", "seconds", "wall_seconds", "elapsed", "elapsed_seconds"}
RELATIVE_TOLERANCE = 1e-9


def _commands() -> dict[str, list[str]]:
    cells = sorted((ROOT / "cells").glob("*.yaml"))
    commands: dict[str, list[str]] = {}
    for cell in cells:
        commands[f"optimise-{cell.stem}"] = ["optimise", str(cell), "--json", "--quiet"]
        if cell.stem.startswith("physics-"):
            commands[f"optimise-{cell.stem}-estimator"] = [
                "optimise",
                str(cell),
                "--json",
                "--quiet",
                "--energy",
                "estimator",
            ]
    commands["optimise-figure-2-1-time"] = [
        "optimise",
        str(ROOT / "cells/figure-2-1.yaml"),
        "--json",
        "--objective",
        "time",
    ]
    commands["optimise-body-welding-relax"] = [
        "optimise",
        str(ROOT / "cells/body-welding.yaml"),
        "--json",
        "--relax",
        "15",
    ]
    for name in ("figure-2-1", "turntable-handover", "physics-two-robots"):
        commands[f"experiment-{name}"] = ["experiment", str(ROOT / f"cells/{name}.yaml"), "--json"]
    commands["pareto-figure-2-1"] = [
        "pareto",
        str(ROOT / "cells/figure-2-1.yaml"),
        "--json",
        "--steps",
        "4",
    ]
    return commands


def _strip(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def _run(args: list[str]) -> dict[str, Any]:
    proc = subprocess.run(["robocell", *args], capture_output=True, text=True, cwd=ROOT)
    try:
        data: Any = json.loads(proc.stdout) if proc.stdout.strip() else None
    except json.JSONDecodeError:
        data = {"text": proc.stdout}
    return {"exit": proc.returncode, "output": _strip(data)}


def _batch(cells: list[str]) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "rows.jsonl"
        proc = subprocess.run(
            [
                "robocell",
                "batch",
                *cells,
                "--relax",
                "0",
                "--relax",
                "15",
                "--jsonl",
                str(out),
                "--quiet",
            ],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        rows = [json.loads(line) for line in out.read_text().splitlines()] if out.exists() else []
    return {"exit": proc.returncode, "output": _strip(rows)}


def capture(out_dir: Path) -> None:
    """Run every command and write one JSON file per command into ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for name, args in _commands().items():
        print(name, flush=True)
        (out_dir / f"{name}.json").write_text(json.dumps(_run(args), indent=1, sort_keys=True))
    print("batch", flush=True)
    batch = _batch(
        ["cells/figure-2-1.yaml", "cells/turntable-handover.yaml", "cells/physics-two-robots.yaml"]
    )
    (out_dir / "batch.json").write_text(json.dumps(batch, indent=1, sort_keys=True))


def _item_differences(
    before: list[Any], after: list[Any], where: str, compared: Callable[..., list[str]]
) -> list[str]:
    """Two lists item by item with ``compared`` (or their lengths, if they differ)."""
    if len(before) != len(after):
        return [f"{where}: {len(before)} items before, {len(after)} after"]
    return [
        d
        for i, (b, a) in enumerate(zip(before, after, strict=True))
        for d in compared(b, a, f"{where}[{i}]")
    ]


def differences(before: Any, after: Any, where: str = "") -> list[str]:
    """Every place where ``after`` differs from ``before`` (numbers within the tolerance)."""
    if isinstance(before, dict) and isinstance(after, dict):
        out: list[str] = []
        for key in sorted(set(before) | set(after)):
            if key not in before or key not in after:
                out.append(f"{where}/{key}: only in {'after' if key in after else 'before'}")
            else:
                out.extend(differences(before[key], after[key], f"{where}/{key}"))
        return out
    if isinstance(before, list) and isinstance(after, list):
        return _item_differences(before, after, where, differences)
    numbers = (int, float)
    if (
        isinstance(before, numbers)
        and isinstance(after, numbers)
        and not isinstance(before, bool)
        and not isinstance(after, bool)
    ):
        if math.isclose(before, after, rel_tol=RELATIVE_TOLERANCE, abs_tol=1e-9):
            return []
        return [f"{where}: {before!r} -> {after!r}"]
    return [] if before == after else [f"{where}: {before!r} -> {after!r}"]


ENERGY_RTOL = 1e-3
"""Relative tolerance of a physics cell's energies (0.1 %), see
tests/fixtures/outputs/README.md."""

CYCLE_ATOL_S = 0.02
"""Absolute tolerance of a physics cell's cycle times, s: one step of the physics
simulator's collision check (robocell_cli.simulators.physics.DEFAULT_COLLISION_DT_S)."""

WINDOW_ATOL = 1e-4 + 1e-9
"""Absolute tolerance of a fractional cut's window edges (fractions of a phase): one step
of their outward rounding (robocell_cli.solve.cuts.WINDOW_STEP_INVERSE)."""

ENERGY_KEYS = {
    "bound",
    "energy",
    "milp",
    "evaluated",
    "simulated",
    "energy_milp",
    "energy_evaluated",
    "energy_simulated",
    "milp_energy",
    "simulated_energy",
    "energy_J",
}
"""Keys whose numbers are energies (J)."""

KILOJOULE_KEYS = {"milp_kJ", "simulated_kJ"}
"""Keys whose numbers are energies in kJ (an experiment's tables): the same tolerance."""

PERCENT_KEYS = {"difference_pct", "decrease_pct"}
"""Keys whose numbers are percentages of one energy against another (an experiment's
tables): within :data:`PERCENT_ATOL` points."""

PERCENT_ATOL = 2 * 100 * ENERGY_RTOL
"""Absolute tolerance of those percentages, points: each of the two energies within
``ENERGY_RTOL`` moves their ratio by up to twice that."""

CYCLE_KEYS = {"cycle_time", "simulated_cycle_time"}
"""Keys whose numbers are cycle times (s)."""

PATH_KEYS = {"iterations"}
"""How the loop got there (its iterations), not what it found: not compared."""

WORDING_KEYS = {"notes", "basis", "cycle_basis", "rederived"}
"""Sentences that quote figures: compared with their numbers masked."""

_NUMBER = re.compile(r"[-+]?\d+(?:[.,]\d+)*(?:e[-+]?\d+)?%?")


def _masked(value: Any) -> Any:
    if isinstance(value, str):
        return _NUMBER.sub("#", value)
    if isinstance(value, list):
        return [_masked(v) for v in value]
    if isinstance(value, dict):
        return {k: _masked(v) for k, v in value.items()}
    return value


def _window(text: str) -> tuple[float, float]:
    lo, hi = text.split("..")
    return float(lo), float(hi)


def _cut_differences(before: list[Any], after: list[Any], where: str) -> list[str]:
    """Two lists of cuts ``[first, phase, second, phase, choice, choice, window, window]``
    (or their first four: whole phases, no alternatives) compared as sets: the same phase
    pairs, as many cuts of each, their windows' edges within :data:`WINDOW_ATOL` (the
    windows of one pair matched in sorted order)."""

    def grouped(cuts: list[Any]) -> dict[tuple[str, ...], list[tuple[float, ...]]]:
        out: dict[tuple[str, ...], list[tuple[float, ...]]] = {}
        for cut in cuts:
            # [first, phase, second, phase] alone: whole phases, no alternatives
            key = tuple(str(x) for x in [*cut[:6], "", ""][:6])
            windows = cut[6:8] if len(cut) >= 8 else ["0..1", "0..1"]
            out.setdefault(key, []).append((*_window(windows[0]), *_window(windows[1])))
        return {k: sorted(v) for k, v in out.items()}

    b, a = grouped(before), grouped(after)
    out = [f"{where}: cut {':'.join(k)} only in before" for k in sorted(set(b) - set(a))]
    out += [f"{where}: cut {':'.join(k)} only in after" for k in sorted(set(a) - set(b))]
    for key in sorted(set(a) & set(b)):
        if len(a[key]) != len(b[key]):
            out.append(
                f"{where}: {len(b[key])} cut(s) of {':'.join(key)} before, {len(a[key])} after"
            )
            continue
        for wb, wa in zip(b[key], a[key], strict=True):
            if any(abs(x - y) > WINDOW_ATOL for x, y in zip(wb, wa, strict=True)):
                out.append(f"{where}: cut {':'.join(key)} windows {wb} -> {wa}")
    return out


def meaning_differences(before: Any, after: Any, where: str = "") -> list[str]:
    """Where a physics cell's result differs in what it means (see the module docstring).

    Energies (:data:`ENERGY_KEYS`) within :data:`ENERGY_RTOL`, cycle times within
    :data:`CYCLE_ATOL_S`, the gap within :data:`ENERGY_RTOL` (absolute), ``resolutions`` as
    sets (:func:`_cut_differences`), ``resolved`` by count, sentences with their numbers
    masked, the schedule's robots by their names and vertices (its timings are one of
    many equally good schedules, and the checker's verdict says it is feasible); the
    loop's iterations are not compared.  Everything else as :func:`differences`.
    """
    if isinstance(before, dict) and isinstance(after, dict):
        out: list[str] = []
        for key in sorted(set(before) | set(after)):
            at = f"{where}/{key}"
            if key not in before or key not in after:
                out.append(f"{at}: only in {'after' if key in after else 'before'}")
                continue
            b, a = before[key], after[key]
            if key in PATH_KEYS:
                continue
            if key == "resolutions" and isinstance(b, list) and isinstance(a, list):
                out.extend(_cut_differences(b, a, at))
            elif key == "resolved" and isinstance(b, list) and isinstance(a, list):
                if len(b) != len(a):
                    out.append(f"{at}: {len(b)} cuts before, {len(a)} after")
            elif key in WORDING_KEYS:
                out.extend(differences(_masked(b), _masked(a), at))
            elif key == "robots" and isinstance(b, list) and isinstance(a, list):
                out.extend(differences(_robot_outline(b), _robot_outline(a), at))
            elif key in PERCENT_KEYS and _numbers(b, a):
                if abs(b - a) > PERCENT_ATOL:
                    out.append(f"{at}: {b!r} -> {a!r} (percentage, {PERCENT_ATOL:g} points)")
            elif key in ENERGY_KEYS | KILOJOULE_KEYS and _numbers(b, a):
                if not math.isclose(b, a, rel_tol=ENERGY_RTOL):
                    out.append(f"{at}: {b!r} -> {a!r} (energy, {ENERGY_RTOL:.1%})")
            elif key in CYCLE_KEYS and _numbers(b, a):
                if abs(b - a) > CYCLE_ATOL_S:
                    out.append(f"{at}: {b!r} -> {a!r} (cycle time, {CYCLE_ATOL_S} s)")
            elif key == "gap" and _numbers(b, a):
                if abs(b - a) > ENERGY_RTOL:
                    out.append(f"{at}: {b!r} -> {a!r} (gap)")
            else:
                out.extend(meaning_differences(b, a, at))
        return out
    if isinstance(before, list) and isinstance(after, list):
        return _item_differences(before, after, where, meaning_differences)
    return differences(before, after, where)


def _numbers(*values: Any) -> bool:
    return all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)


def _robot_outline(robots: list[Any]) -> list[Any]:
    """A schedule's robots by name, kind and vertex names (in their order)."""
    return [
        {
            "name": r.get("name"),
            "kind": r.get("kind"),
            "vertices": [v.get("name") for v in r.get("vertices", [])],
        }
        for r in robots
    ]


def physics_capture(name: str) -> bool:
    """Whether a capture file holds physics results (compared by meaning)."""
    return "physics" in name or name == "batch.json"


def compare(before_dir: Path, after_dir: Path) -> int:
    """Print the differences between two captures; the number of files that differ."""
    changed = 0
    for before in sorted(before_dir.glob("*.json")):
        after = after_dir / before.name
        if not after.exists():
            print(f"{before.name}: missing after")
            changed += 1
            continue
        compared = meaning_differences if physics_capture(before.name) else differences
        diffs = compared(json.loads(before.read_text()), json.loads(after.read_text()))
        if diffs:
            changed += 1
            print(f"{before.name}: {len(diffs)} difference(s)")
            for line in diffs[:20]:
                print(f"  {line}")
    print(f"{changed} file(s) differ")
    return changed


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "capture":
        capture(Path(sys.argv[2]))
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(1 if compare(Path(sys.argv[2]), Path(sys.argv[3])) else 0)
    else:
        sys.exit(__doc__)

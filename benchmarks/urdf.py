"""URDF robots (the extra robocell[urdf]): Pinocchio dynamics and coal collisions, timed.

    python benchmarks/urdf.py [--repeats 21]

Medians of ``--repeats`` runs (``time.perf_counter``), with the machine printed first:

- ``load_arm`` of cells/urdf's kr210-r2700 export;
- inverse dynamics of 1,500 samples: Pinocchio (``UrdfArm``) against the built-in NumPy
  recursion on the same robot (the ratio is the figure to compare between machines);
- the collision check of one 20-ms-sampled cycle of cells/urdf-two-arms.yaml (two arms, three
  boxes): ``PhysicsSimulator.run`` of its energy-optimal schedule, with coal, against the same
  schedule with the arms' capsules and no obstacles (the built-in numpy check);
- ``robocell optimise cells/urdf-two-arms.yaml`` end to end (measurements, loop, checker).

It measures and prints, nothing else; docs/physics.md quotes the figures.
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import yaml  # noqa: E402

import robocell_cli as rc  # noqa: E402
from robocell_cli.cell.load import cell_from_dict  # noqa: E402
from robocell_cli.physics.dynamics import inverse_dynamics  # noqa: E402
from robocell_cli.physics.presets import preset  # noqa: E402
from robocell_cli.physics.urdf.arm import load_arm  # noqa: E402
from robocell_cli.simulators.physics import PhysicsSimulator  # noqa: E402

CELLS = ROOT / "cells"
URDF = CELLS / "urdf" / "robocell_kr210" / "urdf" / "kr210-r2700.urdf"
PACKAGES = {"robocell_kr210": CELLS / "urdf" / "robocell_kr210"}


def median_s(run: Callable[[], Any], repeats: int) -> float:
    """Median wall time of ``run`` over ``repeats`` calls, s (after one warm-up call)."""
    run()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _cell_data() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load((CELLS / "urdf-two-arms.yaml").read_text())
    for robot in data["robots"]:
        urdf = robot["model"]["urdf"]
        urdf["file"] = str(CELLS / urdf["file"])
        urdf["packages"] = {k: str(CELLS / v) for k, v in urdf["packages"].items()}
    return data


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    repeats = args.repeats
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}; medians of {repeats} runs"
    )

    arm = load_arm(URDF, packages=PACKAGES, tcp_frame="tool0")
    print(f"load_arm: {median_s(lambda: load_arm(URDF, packages=PACKAGES), repeats) * 1e3:.1f} ms")

    rng = np.random.default_rng(0)
    q, qd, qdd = (rng.uniform(-1.0, 1.0, (1500, 6)) for _ in range(3))
    built_in = preset("kr210-r2700")
    pin_s = median_s(lambda: arm.inverse_dynamics(q, qd, qdd, payload_kg=20.0), repeats)
    ours_s = median_s(lambda: inverse_dynamics(built_in, q, qd, qdd, payload_kg=20.0), repeats)
    print(
        f"inverse dynamics, 1,500 samples: Pinocchio {pin_s * 1e3:.2f} ms, built-in "
        f"{ours_s * 1e3:.2f} ms (ratio {pin_s / ours_s:.2f})"
    )

    data = _cell_data()
    cell = cell_from_dict(data)
    result = rc.optimise(cell)
    assert result.schedule is not None, result.failure_reasons()
    capsules = copy.deepcopy(data)
    capsules["obstacles"] = []
    for robot in capsules["robots"]:
        robot["model"] = {
            "parameters": {"preset": "kr210-r2700", "counterbalance_fraction": 0.0},
            "payload": robot["model"]["payload"],
        }
    capsule_cell = cell_from_dict(capsules)
    schedule = result.schedule
    sim = PhysicsSimulator()
    sim.run(cell, schedule)
    sim.run(capsule_cell, schedule)  # measurements cached: the runs time the checks
    coal_s = median_s(lambda: sim.run(cell, schedule), repeats)
    numpy_s = median_s(lambda: sim.run(capsule_cell, schedule), repeats)
    samples = int(np.ceil(schedule.cycle_time / 0.02))
    print(
        f"run of one {schedule.cycle_time:.2f}-s cycle ({samples} samples): coal (meshes' "
        f"hulls, 3 boxes) {coal_s * 1e3:.1f} ms, capsules without obstacles "
        f"{numpy_s * 1e3:.1f} ms (ratio {coal_s / numpy_s:.2f})"
    )

    whole = median_s(lambda: rc.optimise(cell_from_dict(_cell_data())), min(repeats, 5))
    print(f"optimise urdf-two-arms end to end: {whole:.2f} s")


if __name__ == "__main__":
    main()

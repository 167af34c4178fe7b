"""Benchmark of the first schedule at the production cycle time (issue 24, item 1).

    python benchmarks/first_schedule.py [--files medium_cells_dev.xml.xz ...]
                                        [--time-limit 60] [--threads 2] [--json FILE]

Each instance of the field generator's files (``../shared/data/bukata/generator/``, read
compressed by ``robocell_cli.import_bukata``; never copied into the project) runs once, in a
fresh child process, through ``robocell_cli.solve.anytime.optimise_anytime`` at the
instance's production cycle time with ``--threads`` threads and one total time limit, as
``robocell optimise CELL --anytime --cycle T --time-limit S`` does.  The table gives the
time to the first schedule that passed the checker (the run accepts nothing else), its
energy (MILP objective) and the step that found it, the CP-SAT construction's own time
(from its note), and the best energy, bound and gap at the end.
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DATA = ROOT.parent / "shared" / "data" / "bukata" / "generator"
FILES = ("medium_cells_dev.xml.xz", "large_cells_dev.xml.xz")


def run_one(path: Path, index: int, time_limit: float, threads: int) -> dict[str, Any]:
    """One instance's anytime run at its production cycle time (in this process)."""
    from robocell_cli.cell.graph import build_graph
    from robocell_cli.importers import import_bukata
    from robocell_cli.solve.anytime import AnytimeOptions, optimise_anytime

    cell = import_bukata(path)[index]
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    outcome = optimise_anytime(
        graph, cell.cycle_time, options=AnytimeOptions(time_limit=time_limit, threads=threads)
    )
    result = outcome.outcome
    first = outcome.history[0] if outcome.history else None
    construction = next(
        (
            float(m.group(1))
            for n in outcome.notes
            if (m := re.match(r"first schedule: CP-SAT construction in ([0-9.]+) s", n))
        ),
        None,
    )
    return {
        "cell": cell.name,
        "robots": len(graph.robots),
        "cycle_time": cell.cycle_time,
        "first_seconds": outcome.first_feasible_seconds,
        "first_energy": first.energy if first is not None else None,
        "first_source": first.source if first is not None else None,
        "cpsat_seconds": construction,
        "energy": result.energy.milp,
        "bound": result.solve.bound if result.solve is not None else None,
        "checked": result.check.ok if result.check is not None else None,
        "stopped": str(outcome.stopped),
        "notes": [n for n in outcome.notes if "CP-SAT" in n],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", nargs="+", default=list(FILES))
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        row = run_one(Path(args.child[0]), int(args.child[1]), args.time_limit, args.threads)
        print(json.dumps(row))
        return
    rows = []
    for name in args.files:
        path = DATA / name
        from robocell_cli.importers import import_bukata

        for index in range(len(import_bukata(path))):
            command = [sys.executable, __file__, "--child", str(path), str(index)]
            command += ["--time-limit", str(args.time_limit), "--threads", str(args.threads)]
            done = subprocess.run(command, capture_output=True, text=True, check=True)
            row = json.loads(done.stdout.strip().splitlines()[-1])
            rows.append(row)
            print(_line(row), flush=True)
    if args.json:
        args.json.write_text(
            json.dumps({"machine": platform.processor() or platform.machine(), "rows": rows})
        )


def _line(row: dict[str, Any]) -> str:
    def number(x: float | None, digits: int = 1) -> str:
        return "-" if x is None else f"{x:,.{digits}f}"

    gap = None
    if row["energy"] is not None and row["bound"] is not None and row["energy"] > 0:
        gap = 100 * (row["energy"] - row["bound"]) / row["energy"]
    return (
        f"| {row['cell']} | {row['robots']} | {number(row['cycle_time'], 3)} | "
        f"{number(row['cpsat_seconds'])} | {number(row['first_seconds'])} | "
        f"{number(row['first_energy'])} | {number(row['energy'])} | {number(gap, 2)} | "
        f"{row['checked']} |"
    )


if __name__ == "__main__":
    main()

"""Benchmark of the anytime solve (issue 13): first feasible, energy, bound and gap over time.

    python benchmarks/anytime.py [--sizes S M L] [--seeds 1 2 3 4 5] [--time-limit 120]
                                 [--threads 2] [--snapshots 10 60 120] [--out FILE]
                                 [--json FILE] [--cache DIR]

Each cell runs once, in a fresh child process (so its memory peak is its own), through
``robocell_cli.solve.anytime.optimise_anytime`` with ``--threads`` threads and one total time
limit; the energy is minimised at the collision-free time optimum lengthened by 5 %.  From
the run's history the table gives, at each snapshot time, the best energy (MILP objective),
the best proven lower bound and the gap; plus the time to the first feasible schedule and
the child's peak resident memory.

Cells (``--cells generated``, the default): **alternatives cells** from robocell's generator
(``robocell_cli.generator.generate_cell``, seeded) following the field's parameter files
``../shared/data/bukata/generator/{small,medium,large}_cells.cfg`` (5, 8 and 12 robots), each
optimised at the cycle time the generator gives it (the default choice's shortest cycle
times the ``.cfg``'s dilatation), as in Bukata et al.'s benchmark.

``--cells stand-in``: the earlier **stand-ins** from ``benchmarks/generate.py`` (no
alternatives), at the collision-free time optimum lengthened by 5 %, sized like the ``.cfg``
sets' activity counts (a vertex is one static plus one dynamic activity) and collision
pairs, with one power-saving mode (brakes, 150 W, at least 1 s) on every robot so that idle-
mode binaries are part of the search:

- ``S``: 5 robots, 125 vertices (~250 activities), 150 zones;
- ``M``: 8 robots, 300 vertices (~600 activities), 400 zones;
- ``L``: 12 robots, 900 vertices (~1,800 activities), 1,500 zones.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SIZES: dict[str, tuple[int, int, int]] = {
    "S": (5, 125, 150),
    "M": (8, 300, 400),
    "L": (12, 900, 1500),
}
"""Size -> (robots, vertices in all, collision zones)."""

RELAX_PERCENT = 5.0

CFG = {"S": "small_cells.cfg", "M": "medium_cells.cfg", "L": "large_cells.cfg"}
"""Size -> the generator parameter file in ``../shared/data/bukata/generator/``."""

CFG_DIR = ROOT.parent / "shared" / "data" / "bukata" / "generator"


def stand_in(size: str, seed: int) -> dict[str, Any]:
    """The stand-in cell of a size and seed (see the module docstring)."""
    from benchmarks.generate import make_cell, split_vertices

    robots, vertices, zones = SIZES[size]
    data = make_cell(
        robots,
        split_vertices(robots, vertices),
        2 * robots,
        zones,
        seed,
        name=f"standin-{size}-{robots}r-{vertices}v-{zones}z-s{seed}",
    )
    for robot in data["robots"]:
        robot["idle_modes"] = [{"name": "brakes", "min_idle": 1.0, "power": 150.0}]
    return data


def generated_cell(size: str, seed: int, cache: Path | None = None) -> Any:
    """The generated alternatives cell of a size and seed (``Cell``).

    With ``cache`` a directory, the cell is read from ``<cache>/<name>.json`` when there, else
    generated and written there (generating a 12-robot cell solves its default choice's
    time MILP exactly, a minute or more; the cells are deterministic in the generator's code,
    so a cache is valid for one version of it only).
    """
    from robocell_cli.cell.model import Cell
    from robocell_cli.generator import generate_cell, parse_cfg

    name = f"{CFG[size].removesuffix('.cfg')}-s{seed}"
    path = None if cache is None else cache / f"{name}.json"
    if path is not None and path.is_file():
        return Cell.model_validate_json(path.read_text(encoding="utf-8"))
    params = parse_cfg((CFG_DIR / CFG[size]).read_text(encoding="utf-8"))
    cell = generate_cell(params, seed, name=name)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(cell.model_dump_json(), encoding="utf-8")
        tmp.replace(path)
    return cell


def run_one(
    size: str,
    seed: int,
    time_limit: float,
    threads: int,
    cells: str = "generated",
    cache: Path | None = None,
) -> dict[str, Any]:
    """One anytime run (in this process); JSON-ready figures."""
    from robocell_cli.cell.graph import build_graph
    from robocell_cli.cell.model import Cell
    from robocell_cli.milp.backends import quiet_native_noise
    from robocell_cli.solve.anytime import AnytimeOptions, optimise_anytime

    if cells == "generated":
        cell = generated_cell(size, seed, cache)
        cycle, relax = cell.cycle_time, None
    else:
        cell = Cell.model_validate(stand_in(size, seed))
        cycle, relax = None, RELAX_PERCENT
    graph = build_graph(cell)
    load_before = os.getloadavg()
    started = time.perf_counter()
    with quiet_native_noise():
        result = optimise_anytime(
            graph,
            cycle,
            relax,
            AnytimeOptions(time_limit=time_limit, threads=threads, seed=0),
        )
    wall = time.perf_counter() - started
    check = result.outcome.check
    return {
        "cell": cell.name,
        "size": size,
        "seed": seed,
        "robots": len(graph.robots),
        "vertices": len(graph.real_vertices),
        "zones": len(graph.collision_zones),
        "stopped": result.stopped,
        "cycle_time": result.outcome.cycle_time,
        "first_feasible": result.first_feasible_seconds,
        "energy": result.energy,
        "bound": result.bound,
        "gap": result.gap,
        "check_ok": bool(check and check.ok),
        "rounds": result.rounds,
        "improvements": result.improvements,
        "wall": wall,
        "history": [(p.seconds, p.energy, p.bound) for p in result.history],
        "max_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "load_before": load_before,
        "load_after": os.getloadavg(),
        "notes": result.notes,
    }


def at(history: list[list[float | None]], t: float) -> tuple[float | None, float | None]:
    """Best energy and bound known at ``t`` s (the last record at or before it)."""
    energy = bound = None
    for seconds, e, b in history:
        if seconds is not None and seconds <= t:
            energy, bound = e, b
    return energy, bound


def _fmt(x: float | None, digits: int = 1) -> str:
    return "-" if x is None else f"{x:,.{digits}f}"


def _gap(energy: float | None, bound: float | None) -> str:
    if energy is None or bound is None:
        return "-"
    return f"{100 * max(energy - bound, 0.0) / energy:.3f} %"


def table(rows: list[dict[str, Any]], snapshots: list[float]) -> str:
    """The Markdown table of the runs."""
    head = ["cell", "stopped", "first feasible s"]
    for t in snapshots:
        head += [f"energy @{t:g} s kJ", f"bound @{t:g} s kJ", f"gap @{t:g} s"]
    head += ["neighbourhoods (improving)", "checker", "peak MiB"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['cell']} | error: {r['error']} |" + " |" * (len(head) - 2))
            continue
        cells = [
            f"{r['size']} s{r['seed']} ({r['robots']}r, {r['vertices']}v, {r['zones']}z)",
            r["stopped"],
            _fmt(r["first_feasible"], 2),
        ]
        for t in snapshots:
            e, b = at(r["history"], t)
            cells += [
                _fmt(None if e is None else e / 1000.0, 2),
                _fmt(None if b is None else b / 1000.0, 2),
                _gap(e, b),
            ]
        cells += [
            f"{r['rounds']} ({r['improvements']})",
            "passed" if r["check_ok"] else "FAILED" if r["energy"] is not None else "-",
            _fmt(r["max_rss_mib"], 0),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def machine() -> str:
    """The machine and software, as Markdown lines."""
    import ortools

    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()
    return (
        f"CPU {cpu}, {os.cpu_count()} cores (shared with other work; load average at the "
        f"end {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}); Python {platform.python_version()}, "
        f"OR-Tools {ortools.__version__}; {platform.platform()}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", nargs="+", default=list(SIZES), choices=list(SIZES))
    parser.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3, 4, 5])
    parser.add_argument("--time-limit", type=float, default=120.0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--cells", choices=["generated", "stand-in"], default="generated")
    parser.add_argument("--snapshots", nargs="+", type=float, default=[10.0, 60.0, 120.0])
    parser.add_argument("--out", type=Path, default=None, help="Markdown file (default stdout)")
    parser.add_argument("--json", type=Path, default=None, help="raw results as JSON")
    parser.add_argument(
        "--cache",
        type=Path,
        default=None,
        help="directory of generated cells (read if there, else written; see generated_cell)",
    )
    parser.add_argument("--one", nargs=2, metavar=("SIZE", "SEED"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        if os.environ.get("ROBOCELL_ANYTIME_DEBUG"):
            import logging

            logging.basicConfig(level=logging.DEBUG, format="%(message)s")
        row = run_one(
            args.one[0], int(args.one[1]), args.time_limit, args.threads, args.cells, args.cache
        )
        sys.stdout.write(json.dumps(row) + "\n")
        return 0
    rows: list[dict[str, Any]] = []
    started = time.time()
    for size in args.sizes:
        for seed in args.seeds:
            cmd = [
                sys.executable,
                str(Path(__file__).resolve()),
                "--one",
                size,
                str(seed),
                "--time-limit",
                str(args.time_limit),
                "--threads",
                str(args.threads),
                "--cells",
                args.cells,
                *(["--cache", str(args.cache)] if args.cache is not None else []),
            ]
            done = subprocess.run(cmd, capture_output=True, text=True, check=False)
            if done.returncode != 0:
                tail = (done.stderr.strip().splitlines() or ["?"])[-1]
                rows.append({"cell": f"{size} s{seed}", "error": tail})
            else:
                rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
            print(f"{size} s{seed}: done", file=sys.stderr, flush=True)
            if args.json is not None:  # as it goes: a cut-short benchmark keeps its rows
                args.json.write_text(json.dumps(rows, indent=1), encoding="utf-8")
    text = (
        f"{table(rows, args.snapshots)}\n\nMachine: {machine()}.  Threads {args.threads}, "
        f"time limit {args.time_limit:g} s per run, whole benchmark "
        f"{time.time() - started:.0f} s.\n"
    )
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1), encoding="utf-8")
    if args.out is None:
        sys.stdout.write(text)
    else:
        args.out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""robocell benchmarks: cell load, MILP build and solve, the loop, the replay simulator, targets.

    python benchmarks/run.py [--quick] [--results benchmarks/results] [--time-limit 60]

The suite measures and writes data, nothing else: every raw number to ``results.json`` and the
same numbers as Markdown tables to ``tables.md`` (both in ``--results``), and log-log plots to
``docs/benchmarks-*.png`` (``--plots``).  The prose that reads these numbers is written by hand
in docs/benchmarks.md.  It calls robocell's public functions as a user would and changes
nothing in the package.

Every figure is the median over repeated runs (``time.perf_counter``); a measurement longer
than :data:`SLOW` s is not repeated (the tables say how many runs each median has).  Every MILP
has a solver time limit and every loop a wall-clock budget, and no sweep item starts after the
run's budget, so nothing hangs.  Cells come from :mod:`generate` (seeded: every run measures
the same cells).
"""

from __future__ import annotations

import argparse
import contextlib
import cProfile
import datetime
import json
import os
import platform
import pstats
import statistics
import sys
import tempfile
import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from generate import make_cell, split_vertices, to_yaml  # noqa: E402
from plots import write_plots  # noqa: E402
from tables import write_tables  # noqa: E402

from robocell_cli.cell.graph import build_graph  # noqa: E402
from robocell_cli.cell.load import load_cell  # noqa: E402
from robocell_cli.cell.model import Cell  # noqa: E402
from robocell_cli.energy.sources import EnergyModel, measured_energy  # noqa: E402
from robocell_cli.milp.backends import DEFAULT_BACKEND, SolveOptions, get_backend  # noqa: E402
from robocell_cli.milp.build import build_energy_milp, build_time_milp  # noqa: E402
from robocell_cli.milp.extract import cycle_time_of  # noqa: E402
from robocell_cli.simulators.replay import ReplaySimulator  # noqa: E402
from robocell_cli.solve.checker import check_schedule  # noqa: E402
from robocell_cli.solve.loop import run_loop  # noqa: E402
from robocell_cli.solve.result import Result  # noqa: E402

BACKENDS = ("scip", "highs")
RELAX = 1.05
"""The energy MILPs of the MILP tables run at the time optimum lengthened by 5 %."""
SLOW = 3.0
"""A measurement that takes longer than this (s) is not repeated."""


@dataclass(frozen=True)
class Spec:
    """A synthetic cell: robots, vertices per robot (or per-robot counts), links, zones."""

    robots: int
    vertices: int | tuple[int, ...]
    zones: int
    links: int | None = None
    seed: int = 1

    @property
    def total(self) -> int:
        return self.vertices * self.robots if isinstance(self.vertices, int) else sum(self.vertices)

    @property
    def label(self) -> str:
        return f"{self.robots}r x {self.total}v, {self.zones}z"

    def make(self) -> dict[str, Any]:
        links = 2 * self.robots if self.links is None else self.links
        return make_cell(self.robots, self.vertices, links, self.zones, self.seed)

    def keys(self) -> dict[str, Any]:
        return {
            "cell": self.label,
            "robots": self.robots,
            "vertices": self.total,
            "zones": self.zones,
            "seed": self.seed,
        }


@dataclass(frozen=True)
class Config:
    quick: bool
    time_limit: float
    sizes: list[Spec]
    """Growing cells (zones = vertices / 3) for load, MILPs, loops and replay."""
    density: list[Spec]
    """12 robots x 300 vertices, sparse to dense zones."""
    target_seeds: tuple[int, ...]
    loop_budget: float
    budget: float
    """Seconds (from the start of the run) after which no further sweep item is started."""


def config(quick: bool, time_limit: float | None) -> Config:
    growing = [(2, 5), (3, 8), (4, 12), (6, 16), (8, 20), (12, 25), (12, 50)]
    if quick:
        growing = growing[:6]
    return Config(
        quick=quick,
        time_limit=time_limit or (20.0 if quick else 60.0),
        sizes=[Spec(r, v, (r * v) // 3) for r, v in growing],
        density=[Spec(12, 25, z) for z in ((0, 100, 300) if quick else (0, 100, 300, 600))],
        target_seeds=(1,) if quick else (1, 2, 3),
        loop_budget=40.0 if quick else 120.0,
        budget=240.0 if quick else 900.0,
    )


def say(msg: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


@dataclass(frozen=True)
class Timing:
    median: float
    cpu: float
    runs: int


def measure(fn: Callable[[], Any], repeats: int, slow: float = SLOW) -> tuple[Timing, Any]:
    """Median wall and CPU time of ``fn`` over up to ``repeats`` runs (one if the first is slow)."""
    walls: list[float] = []
    cpus: list[float] = []
    result = None
    for _ in range(max(repeats, 1)):
        cpu0, wall0 = time.process_time(), time.perf_counter()
        result = fn()
        walls.append(time.perf_counter() - wall0)
        cpus.append(time.process_time() - cpu0)
        if walls[0] > slow:
            break
    return Timing(statistics.median(walls), statistics.median(cpus), len(walls)), result


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Silence C-level prints of the solvers (HiGHS writes to fd 1 now and then)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def loadavg() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def machine() -> dict[str, Any]:
    import numpy
    import ortools
    import pydantic
    import yaml

    cpu = "unknown"
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    mem = None
    with contextlib.suppress(OSError, ValueError, IndexError):
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                mem = round(int(line.split()[1]) / 1024 / 1024, 1)
    return {
        "cpu": cpu,
        "nproc": os.cpu_count(),
        "memory_gib": mem,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "ortools": ortools.__version__,
        "pydantic": pydantic.VERSION,
        "numpy": numpy.__version__,
        "pyyaml": yaml.__version__ + (" (libyaml)" if yaml.__with_libyaml__ else ""),
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "load_before": loadavg(),
    }


_CELLS: dict[Spec, Cell] = {}


def cell_of(spec: Spec) -> Cell:
    if spec not in _CELLS:
        _CELLS[spec] = Cell.model_validate(spec.make())
    return _CELLS[spec]


# -- measurements -----------------------------------------------------------------------------


def bench_load(spec: Spec, tmp: Path) -> dict[str, Any]:
    """load_cell, Cell.model_validate, build_graph and measured_energy of one cell."""
    data = spec.make()
    path = tmp / f"cell-{spec.robots}-{spec.total}-{spec.zones}.yaml"
    path.write_text(to_yaml(data), encoding="utf-8")
    t_load, cell = measure(lambda: load_cell(path), 3)
    t_validate, _ = measure(lambda: Cell.model_validate(data), 3)
    t_graph, graph = measure(lambda: build_graph(cell), 3)
    t_energy, _ = measure(lambda: measured_energy(graph), 3)
    say(f"load {spec.label}: {t_load.median:.3f} s")
    return {
        **spec.keys(),
        "kib": round(path.stat().st_size / 1024, 1),
        "load_s": t_load.median,
        "validate_s": t_validate.median,
        "graph_s": t_graph.median,
        "energy_s": t_energy.median,
        "runs": t_load.runs,
    }


def solve(cfg: Config, built: Any, backend: str, repeats: int) -> tuple[dict[str, Any], Any]:
    """One MILP on one backend: the backend's solve time and the rest of Backend.solve."""
    solver = get_backend(backend)
    results = []

    def once() -> Any:
        with quiet_stdout():
            result = solver.solve(built.model, SolveOptions(time_limit=cfg.time_limit))
        results.append(result)
        return result

    wall, result = measure(once, repeats)
    solve_s = statistics.median(r.solve_seconds for r in results)
    model = built.model
    return {
        "backend": backend,
        "variables": len(model.variables),
        "integers": model.integer_count,
        "rows": len(model.constraints),
        "status": result.status.value,
        "solve_s": solve_s,
        "translate_s": max(wall.median - solve_s, 0.0),
        "cpu_s": wall.cpu,
        "runs": wall.runs,
    }, result


def bench_milp(
    cfg: Config, spec: Spec, skip: dict[str, str], backends: tuple[str, ...] = BACKENDS
) -> list[dict[str, Any]]:
    """Both MILPs with every declared zone as a cut, per backend.

    A backend that is not optimal or needs more than a sixth of the time limit is skipped
    on the rest of the series (``skip``: backend -> why).
    """
    graph = build_graph(cell_of(spec))
    zones = graph.collision_zones
    rows: list[dict[str, Any]] = []
    t_build, built = measure(lambda: build_time_milp(graph, zones), 3)
    omegas: dict[str, float] = {}
    for backend in backends:
        row = {**spec.keys(), "milp": "time", "build_s": t_build.median}
        if backend in skip:
            rows.append({**row, "backend": backend, "status": "skipped", "why": skip[backend]})
            continue
        rec, result = solve(cfg, built, backend, 3)
        rows.append({**row, **rec})
        if result.status.has_solution:
            omegas[backend] = cycle_time_of(built, result)
        say(f"time MILP {spec.label} {backend}: {rec['status']} {rec['solve_s']:.3f} s")
    if not omegas:
        return rows
    omega = RELAX * (omegas.get("scip") or min(omegas.values()))
    energy = EnergyModel.measured(graph)
    t_build, built = measure(lambda: build_energy_milp(graph, omega, energy, zones), 3)
    for backend in backends:
        row = {**spec.keys(), "milp": "energy", "build_s": t_build.median, "cycle_s": omega}
        if backend in skip:
            rows.append({**row, "backend": backend, "status": "skipped", "why": skip[backend]})
            continue
        rec, _ = solve(cfg, built, backend, 3)
        rows.append({**row, **rec})
        say(f"energy MILP {spec.label} {backend}: {rec['status']} {rec['solve_s']:.3f} s")
    for row in rows:
        b = row["backend"]
        if b in skip or row["status"] == "skipped":
            continue
        if row["status"] != "optimal":
            skip[b] = f"not optimal within {cfg.time_limit:g} s at {spec.label}"
        elif row["solve_s"] > cfg.time_limit / 6:
            skip[b] = f"took {row['solve_s']:.0f} s (> limit / 6) at {spec.label}"
    return rows


class BudgetExceeded(Exception):
    pass


def loop_once(cfg: Config, cell: Cell, cuts: str, solver: str) -> Result:
    started = time.perf_counter()

    def progress(_message: str) -> None:
        if time.perf_counter() - started > cfg.loop_budget:
            raise BudgetExceeded

    with quiet_stdout():
        return run_loop(
            cell,
            ReplaySimulator(),
            cuts=cuts,  # type: ignore[arg-type]
            solver=solver,
            options=SolveOptions(time_limit=cfg.time_limit),
            progress=progress,
        )


def bench_loop(
    cfg: Config, spec: Spec, cuts: str, solver: str = "scip", repeats: int = 3
) -> tuple[dict[str, Any], Result | None]:
    """The whole simulate-optimise-resolve loop with the replay simulator."""
    cell = cell_of(spec)
    row: dict[str, Any] = {**spec.keys(), "cuts": cuts, "backend": solver}
    try:
        t, out = measure(lambda: loop_once(cfg, cell, cuts, solver), repeats, 1.0)
    except BudgetExceeded:
        say(f"loop {spec.label} {cuts} {solver}: over the {cfg.loop_budget:g} s budget")
        return {**row, "stopped": f"budget {cfg.loop_budget:g} s"}, None
    its = out.iterations
    schedule = out.schedule
    checked = None
    if schedule is not None and out.stop_reason == "collision-free":
        checked = check_schedule(cell, schedule, build_graph(cell).collision_zones).ok
    row.update(
        stopped=None if out.stop_reason is None else out.stop_reason.value,
        iterations=len(its),
        cuts_in_milp=len(out.resolutions),
        total_s=t.median,
        cpu_s=t.cpu,
        solver_s=sum(i.solve_seconds for i in its),
        all_optimal=all(i.status == "optimal" for i in its),
        cycle_s=out.cycle_time,
        energy_j=out.energy.milp,
        checker_all_zones=checked,
        runs=t.runs,
    )
    say(
        f"loop {spec.label} {cuts} {solver}: {out.stop_reason}, {len(its)} rounds, {t.median:.2f} s"
    )
    return row, out


def bench_replay(spec: Spec, out: Result) -> dict[str, Any]:
    """ReplaySimulator.run on a loop's final schedule, repeated for at least 1 s."""
    cell, schedule = cell_of(spec), out.schedule
    assert schedule is not None
    simulator = ReplaySimulator()
    times: list[float] = []
    started = time.perf_counter()
    while len(times) < 3 or (time.perf_counter() - started < 1.0 and len(times) < 2000):
        t0 = time.perf_counter()
        simulator.run(cell, schedule)
        times.append(time.perf_counter() - t0)
    per = statistics.median(times)
    return {**spec.keys(), "ms_per_run": 1000 * per, "runs_per_s": 1 / per, "runs": len(times)}


def target_small(cfg: Config) -> list[dict[str, Any]]:
    """6 robots and 46 vertices without zones: both MILPs per backend, and the whole loop."""
    rows = []
    for seed in cfg.target_seeds:
        readings: list[tuple[int | tuple[int, ...], str]] = [
            (tuple(split_vertices(6, 46)), "46 in total")
        ]
        if seed == cfg.target_seeds[0]:
            readings.append((46, "46 per robot"))
        for vertices, reading in readings:
            spec = Spec(6, vertices, 0, links=6, seed=seed)
            graph = build_graph(cell_of(spec))
            built = build_time_milp(graph)
            omega = None
            for backend in BACKENDS:
                rec, result = solve(cfg, built, backend, 5)
                rows.append({**spec.keys(), "reading": reading, "milp": "time", **rec})
                if backend == "scip":
                    omega = cycle_time_of(built, result)
            assert omega is not None
            ebuilt = build_energy_milp(graph, omega, EnergyModel.measured(graph))
            for backend in BACKENDS:
                rec, _ = solve(cfg, ebuilt, backend, 5)
                rows.append({**spec.keys(), "reading": reading, "milp": "energy", **rec})
            loop, _ = bench_loop(cfg, spec, "lazy")
            rows.append({**spec.keys(), "reading": reading, "milp": "loop", **loop})
            say(f"target 6 robots, {reading}, seed {seed} done")
    return rows


def target_large(cfg: Config) -> list[dict[str, Any]]:
    """12 robots, 300 vertices, 100 zones: the whole loop, lazy and all cuts, per backend."""
    rows = []
    for seed in cfg.target_seeds:
        spec = Spec(12, 25, 100, seed=seed)
        for cuts in ("lazy", "all"):
            for backend in BACKENDS:
                if cuts == "all" and seed != cfg.target_seeds[0]:
                    continue
                row, _ = bench_loop(cfg, spec, cuts, backend, repeats=1 if cfg.quick else 3)
                rows.append(row)
    return rows


_CATEGORIES = (
    ("solver (native, incl. MathOpt proto export)", ("ortools.math_opt.core.python.solver",)),
    ("OR-Tools MathOpt in Python (model translation)", ("ortools/",)),
    ("robocell", ("robocell_cli/",)),
)


def profile_loop(cfg: Config, spec: Spec) -> dict[str, Any]:
    """cProfile of one lazy loop (scip): own time by where the code lives, top functions."""
    cell = cell_of(spec)
    profiler = cProfile.Profile()
    started = time.perf_counter()
    profiler.enable()
    loop_once(cfg, cell, "lazy", "scip")
    profiler.disable()
    wall = time.perf_counter() - started
    stats = pstats.Stats(profiler)
    shares = dict.fromkeys([c for c, _ in _CATEGORIES] + ["other (numpy, pydantic, Python)"], 0.0)
    functions = []
    for (file, line, name), (_cc, calls, own, cumulative, _callers) in stats.stats.items():  # type: ignore[attr-defined]
        where = f"{file}:{line}({name})"
        category = next(
            (c for c, keys in _CATEGORIES if any(k in where for k in keys)),
            "other (numpy, pydantic, Python)",
        )
        shares[category] += own
        short = where.split("site-packages/")[-1].split(str(ROOT) + "/")[-1]
        functions.append(
            {"function": short, "calls": calls, "own_s": own, "cumulative_s": cumulative}
        )
    functions.sort(key=lambda f: f["own_s"], reverse=True)
    say(f"profile {spec.label}: {wall:.2f} s under cProfile")
    return {
        **spec.keys(),
        "wall_s": wall,
        "categories": [{"where": k, "own_s": v} for k, v in shares.items()],
        "top": functions[:15],
    }


# -- driver -------------------------------------------------------------------------------------


def run(cfg: Config) -> dict[str, Any]:
    started = time.perf_counter()
    deadline = started + cfg.budget
    results: dict[str, Any] = {
        "quick": cfg.quick,
        "time_limit_s": cfg.time_limit,
        "loop_budget_s": cfg.loop_budget,
        "budget_s": cfg.budget,
        "default_backend": DEFAULT_BACKEND,
        "seeds": list(cfg.target_seeds),
        "machine": machine(),
        "skipped": [],
    }

    def out_of_time(what: str) -> bool:
        if time.perf_counter() < deadline:
            return False
        results["skipped"].append(what)
        say(f"run budget of {cfg.budget:g} s used up: skipping {what}")
        return True

    # import and warm up the solvers outside every measurement
    with quiet_stdout():
        get_backend("scip").solve(
            build_time_milp(build_graph(cell_of(Spec(2, 5, 0)))).model, SolveOptions(time_limit=5)
        )
    with tempfile.TemporaryDirectory() as tmpdir:
        results["load"] = [bench_load(spec, Path(tmpdir)) for spec in cfg.sizes]
    results["target_small"] = target_small(cfg)
    results["target_large"] = target_large(cfg)
    results["profile"] = profile_loop(cfg, Spec(12, 25, 100))

    results["milp"], skip = [], {}
    for spec in cfg.sizes:
        if not out_of_time(f"MILPs of {spec.label}"):
            results["milp"] += bench_milp(cfg, spec, skip)
    results["loop"], results["replay"] = [], []
    for spec in cfg.sizes:
        for cuts in ("lazy", "all"):
            if out_of_time(f"loop of {spec.label}, cuts={cuts}"):
                continue
            row, out = bench_loop(cfg, spec, cuts, repeats=1 if spec.total >= 300 else 3)
            results["loop"].append(row)
            if cuts == "lazy" and out is not None and out.schedule is not None:
                results["replay"].append(bench_replay(spec, out))
    results["density_milp"], skip = [], {}
    for spec in cfg.density:
        if not out_of_time(f"MILPs of {spec.label}"):
            results["density_milp"] += bench_milp(cfg, spec, skip)
    results["density_loop"] = []
    for spec in cfg.density:
        for cuts in ("lazy", "all"):
            if not out_of_time(f"loop of {spec.label}, cuts={cuts}"):
                results["density_loop"].append(bench_loop(cfg, spec, cuts, repeats=1)[0])
    results["elapsed_s"] = time.perf_counter() - started
    results["machine"]["load_after"] = loadavg()
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="robocell benchmarks (results as data)")
    parser.add_argument("--quick", action="store_true", help="fewer, smaller cases (~2 min)")
    parser.add_argument(
        "--results",
        type=Path,
        default=ROOT / "benchmarks" / "results",
        help="folder for results.json and tables.md (default benchmarks/results)",
    )
    parser.add_argument(
        "--plots",
        type=Path,
        default=ROOT / "docs" / "benchmarks",
        help="plot files are PREFIX-load.png, -milp.png, -density.png, -loop.png "
        "(default docs/benchmarks)",
    )
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument(
        "--time-limit", type=float, default=None, help="solver limit per MILP, s (60, quick 20)"
    )
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    cfg = config(args.quick, args.time_limit)
    results = run(cfg)
    args.results.mkdir(parents=True, exist_ok=True)
    (args.results / "results.json").write_text(
        json.dumps(results, indent=1) + "\n", encoding="utf-8"
    )
    write_tables(results, args.results / "tables.md")
    pictures = [] if args.no_plots else write_plots(results, args.plots)
    say(
        f"wrote {args.results}/results.json, tables.md and {len(pictures)} plots "
        f"in {results['elapsed_s']:.0f} s"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""``robocell generate``: seeded cells with alternative positions, paths and orders."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Annotated

import typer

from robocell_cli.cli.choices import SolverChoice
from robocell_cli.cli.common import UsageError, handles_errors, stdout
from robocell_cli.cli.import_ import ForceFlag, check_cell_files, write_cells
from robocell_cli.errors import NoScheduleError
from robocell_cli.generator import (
    MAX_ROBOTS,
    MIN_ROBOTS,
    GeneratorParameters,
    default_name,
    generate_cell,
    load_cfg,
)


@handles_errors
def generate(
    robots: Annotated[int, typer.Option("--robots", "-r", help="Robots of the line, 2-12.")] = 5,
    seed: Annotated[int, typer.Option("--seed", help="Random seed (same seed, same cell).")] = 1,
    count: Annotated[int, typer.Option("--count", "-n", help="Cells, seeds SEED..")] = 1,
    config: Annotated[
        Path | None,
        typer.Option(
            "--config",
            help="Parameters from a generator .cfg file (its robot count is replaced by "
            "--robots); default: robocell's own set.",
        ),
    ] = None,
    out: Annotated[
        Path,
        typer.Option(
            "--out", "-o", help="Directory for the cell files (<name>.yaml); created if missing."
        ),
    ] = Path("."),
    force: ForceFlag = False,
    solver: Annotated[
        SolverChoice, typer.Option("--solver", help="MILP backend that sets the cycle time.")
    ] = "scip",
) -> None:
    """Generate robotic lines with alternatives (docs/cell-format.md, Alternatives).

    Each robot takes a part from the previous robot's table, does serial sequences of
    subtasks in any order, puts the part on the next table and returns home; every static
    activity has alternative positions, every succession alternative paths.  The cycle time
    is a dilatation of the shortest cycle of a default choice (robocell_cli/generator).
    Every cell file is written, or none: an existing one is replaced only with --force.
    """
    if count < 1:
        raise UsageError(f"--count must be >= 1, got {count}")
    if not MIN_ROBOTS <= robots <= MAX_ROBOTS:
        raise UsageError(f"--robots must be in {MIN_ROBOTS}..{MAX_ROBOTS}, got {robots}")
    if config is None:
        params = replace(GeneratorParameters(), robots=robots)
    else:
        params = load_cfg(config, robots=robots)
    seeds = range(seed, seed + count)
    inputs = () if config is None else (config,)
    # the names are known before the (slow) solves: refuse existing files first
    check_cell_files([default_name(params, s) for s in seeds], out, force=force, inputs=inputs)
    cells = []
    for s in seeds:
        try:
            cells.append(generate_cell(params, s, solver=solver))
        except NoScheduleError as exc:
            raise NoScheduleError(f"{exc}; try another --seed") from None
    paths = write_cells(cells, out, force=force, inputs=inputs)
    for cell, path in zip(cells, paths, strict=True):
        stdout.print(
            f"wrote {path}: cell {cell.name!r}, {len(cell.robots)} robots, "
            f"{sum(len(r.vertices) for r in cell.robots)} vertices, "
            f"{len(cell.collision_zones)} collision zones, cycle time {cell.cycle_time:g} s",
            markup=False,
        )

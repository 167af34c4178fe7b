"""``robocell pareto``: energy-optimal schedules across cycle times (the trade-off)."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import Annotated

import typer

from robocell_cli.cli.choices import SimulatorName, SolverName, TimeLimit
from robocell_cli.cli.common import (
    EXIT_FAILED,
    JsonFlag,
    ProgressLines,
    SimulatorOptions,
    StudyQuiet,
    UsageError,
    check_outputs,
    echo_json,
    fail,
    handles_errors,
    parse_key_values,
    plot_option_check,
    reported_errors,
    stderr,
)
from robocell_cli.cli.experiment import DEFAULTS, print_rows


@handles_errors
def pareto(
    cell: Annotated[Path, typer.Argument(help="Cell file (YAML).", show_default=False)],
    steps: Annotated[int, typer.Option("--steps", help="Number of cycle times.")] = 6,
    relax: Annotated[
        float, typer.Option("--relax", help="Longest cycle: the time optimum + PERCENT %.")
    ] = 30.0,
    simulator: SimulatorName = "auto",
    simulator_option: SimulatorOptions = None,
    as_json: JsonFlag = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write JSON to FILE.")] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Trade-off curve to FILE (.png/.svg).")
    ] = None,
    solver: SolverName = DEFAULTS.solver,
    time_limit: TimeLimit = DEFAULTS.time_limit,
    quiet: StudyQuiet = False,
) -> None:
    """Energy-optimal schedules across cycle times: the energy/cycle-time trade-off."""
    if steps < 2:
        raise UsageError(f"--steps must be at least 2, got {steps}")
    if not relax > 0:
        raise UsageError(f"--relax must be positive, got {relax}")
    from robocell_cli.solve.options import check_relax

    check_relax(relax)
    from robocell_cli import api
    from robocell_cli.cell.load import load_cell
    from robocell_cli.io import is_stdout, write_atomic
    from robocell_cli.solve.options import OptimiseOptions
    from robocell_cli.studies.experiment import pareto as sweep

    options = OptimiseOptions(solver=solver, time_limit=time_limit)

    plot_option_check(plot)
    check_outputs(("--out", out), ("--plot", plot), inputs=[cell])
    model = load_cell(cell)
    sim = api.make_simulator(
        model, simulator, parse_key_values(simulator_option, "--simulator-option")
    )
    lines = ProgressLines(quiet)

    def say(line: str) -> None:
        lines(f"[{model.name}] {line}")

    with reported_errors(file=cell):
        points = sweep(model, sim, steps, relax, options, progress=say if lines.shown else None)
    if not points:
        fail("no collision-free time optimum: nothing to sweep", EXIT_FAILED)
    rows = [asdict(p) for p in points]
    text = json.dumps(
        {"cell": model.name, "points": rows, "units": {"cycle_time": "s", "energy": "J"}}, indent=2
    )
    written = []
    if out is not None:
        write_atomic(out, text + "\n")
        if not is_stdout(out):
            written.append(out)
    if plot is not None:
        from robocell_cli.output import plots

        plots.save(
            plots.pareto(
                [
                    (p.cycle_time, p.simulated_energy)
                    for p in points
                    if p.simulated_energy is not None
                ],
                cell=model.name,
                energy="simulated energy",
            ),
            plot,
        )
        written.append(plot)
    if not quiet:
        for path in written:
            stderr.print(f"wrote {path}", markup=False)
    if is_stdout(out):  # stdout holds the JSON document alone
        return
    if as_json:
        echo_json(text)
        return
    if quiet:
        return
    print_rows(f"{model.name}: energy-optimal schedules by cycle time (s, J)", rows)

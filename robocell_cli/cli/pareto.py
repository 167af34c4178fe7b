"""``robocell pareto``: energy-optimal schedules across cycle times (the trade-off)."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import asdict, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from robocell_cli.cli.choices import SimulatorName, SolverName
from robocell_cli.cli.common import (
    EXIT_FAILED,
    JsonFlag,
    ProgressLines,
    SimulatorOptions,
    StudyQuiet,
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

if TYPE_CHECKING:
    from robocell_cli.cell.model import Cell
    from robocell_cli.solve.options import OptimiseOptions
    from robocell_cli.solve.simulator import Simulator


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
    time_limit: Annotated[
        float | None,
        typer.Option(
            "--time-limit",
            help="Time limit of each step's whole run, s (the sweep takes up to --steps times it).",
        ),
    ] = DEFAULTS.time_limit,
    cycle: Annotated[
        float | None,
        typer.Option(
            "--cycle",
            help="Start the sweep at this cycle time, s, instead of the time optimum "
            "(which is then not computed).",
        ),
    ] = None,
    anytime: Annotated[
        bool,
        typer.Option(
            "--anytime",
            help="Solve each step with the anytime solve (as optimise --anytime: for large "
            "cells; best schedule within --time-limit, with a bound and gap; collisions "
            "from the declared zones).",
        ),
    ] = False,
    quiet: StudyQuiet = False,
) -> None:
    """Energy-optimal schedules across cycle times: the energy/cycle-time trade-off.

    A step that finds no schedule is reported as such (status, and why); exit 1 when the
    time optimum the sweep starts from is not found.
    """
    from robocell_cli.solve.options import check_sweep

    check_sweep(steps, relax)
    from robocell_cli import api
    from robocell_cli.cell.load import load_cell
    from robocell_cli.io import is_stdout, write_atomic
    from robocell_cli.solve.options import OptimiseOptions
    from robocell_cli.studies.pareto import pareto as sweep

    # the values, and what the anytime method takes, are checked as every optimisation's
    # are (with --anytime the bound runs beside the search, as optimise --anytime does)
    options = OptimiseOptions(
        method="anytime" if anytime else "loop",
        solver=solver,
        time_limit=time_limit,
        cycle=cycle,
        threads=2 if anytime else DEFAULTS.threads,
    )

    plot_option_check(plot)
    check_outputs(("--out", out), ("--plot", plot), inputs=[cell])
    model = load_cell(cell)
    sim = api.make_simulator(
        model, simulator, parse_key_values(simulator_option, "--simulator-option")
    )
    lines = ProgressLines(quiet)

    def say(line: str) -> None:
        lines(f"[{model.name}] {line}")

    shown = say if lines.shown else None
    if anytime:
        rows = _anytime_rows(model, cell, sim, steps, relax, options, shown)
    else:
        with reported_errors(file=cell):
            points = sweep(
                model, sim, steps, relax, replace(options, cycle=None), progress=shown, cycle=cycle
            )
        if not points:
            fail("no collision-free time optimum: nothing to sweep", EXIT_FAILED)
        rows = [asdict(p) for p in points]
    for row in rows:
        if row["milp_energy"] is None:
            reason = f" ({row['failure']})" if row.get("failure") else ""
            stderr.print(
                f"warning: cycle {row['cycle_time']:.6g} s: {row['status']}{reason}",
                markup=False,
            )
    text = json.dumps(
        {"cell": model.name, "points": rows, "units": {"cycle_time": "s", "energy": "J"}}, indent=2
    )
    written = []
    if out is not None:
        write_atomic(out, text + "\n")
        if not is_stdout(out):
            written.append(out)
    if all(row["milp_energy"] is None for row in rows):
        if not quiet:
            for path in written:
                stderr.print(f"wrote {path}", markup=False)
        advice = "give a longer --cycle" + (" or raise --time-limit" if anytime else "")
        fail(f"no cycle time of the sweep has a schedule; {advice}", EXIT_FAILED)
    if plot is not None:
        from robocell_cli.output import plots

        # an anytime step proves a bound on the MILP energy, so that energy is drawn
        energy_key = "milp_energy" if anytime else "simulated_energy"
        plots.save(
            plots.pareto(
                [(p["cycle_time"], p[energy_key]) for p in rows if p[energy_key] is not None],
                cell=model.name,
                energy="MILP energy" if anytime else "simulated energy",
                bounds=[(p["cycle_time"], p["bound"]) for p in rows if p.get("bound") is not None],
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


def _anytime_rows(
    model: Cell,
    path: Path,
    sim: Simulator,
    steps: int,
    relax: float,
    options: OptimiseOptions,
    progress: Callable[[str], None] | None,
) -> list[dict[str, Any]]:
    """``pareto --anytime``: one anytime solve per step; exit 1 without a start, 130 or
    143 on Ctrl-C or SIGTERM (no output written)."""
    from robocell_cli.cli.optimise import exit_anytime_interrupted
    from robocell_cli.milp.backends import quiet_native_noise
    from robocell_cli.solve.anytime import AnytimeOptions
    from robocell_cli.studies.pareto import SweepInterrupted, pareto_anytime

    with reported_errors(file=path), quiet_native_noise():
        try:
            result = pareto_anytime(
                model,
                sim,
                steps,
                relax,
                AnytimeOptions.of(options),
                progress,
                cycle=options.cycle,
            )
        except SweepInterrupted as stopped:  # before reported_errors: it knows the signal
            exit_anytime_interrupted(stopped.stop_signal)
    if result.start is None:
        advice = "raise --time-limit or give --cycle S"
        fail(f"{result.failure}: nothing to sweep; {advice}", EXIT_FAILED)
    return [asdict(p) for p in result.points]

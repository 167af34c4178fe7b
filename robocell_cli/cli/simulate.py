"""``robocell simulate``: run a cell at a uniform speed limit, or a schedule, in a simulator."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import Annotated

import typer

from robocell_cli.cli.choices import SimulatorName
from robocell_cli.cli.common import (
    JsonFlag,
    SimulatorOptions,
    UsageError,
    check_outputs,
    echo_json,
    handles_errors,
    parse_key_values,
    plot_option_check,
    stdout,
)
from robocell_cli.errors import NoScheduleError
from robocell_cli.io import is_stdout, write_atomic


def no_schedule_advice(exc: NoScheduleError, cycle: float | None, cell_cycle: float | None) -> str:
    """What to try when no baseline schedule exists: ``--cycle S`` (a longer one if
    ``cycle`` was given), with the shortest cycle time a schedule has (each movement's speed
    free) and the cell's own cycle time, where known."""
    known = []
    if exc.shortest_cycle is not None:
        known.append(f"the shortest the links allow is {exc.shortest_cycle:.6g} s")
    if cell_cycle is not None:
        known.append(f"the cell's own cycle time is {cell_cycle:g} s")
    where = f" ({'; '.join(known)})" if known else ""
    if cycle is not None:
        return f"give a longer --cycle{where}"
    return (
        "give --cycle S to simulate the fastest schedule at a cycle time of S s, each "
        f"movement as fast as the links allow{where}"
    )


@handles_errors
def simulate(
    cell: Annotated[Path, typer.Argument(help="Cell file (YAML).", show_default=False)],
    speed: Annotated[
        float | None,
        typer.Option(
            "--speed",
            help="Uniform joint-speed limit, % (default 100); the cycle "
            "is the shortest the links allow, collisions ignored (thesis baseline).",
        ),
    ] = None,
    cycle: Annotated[
        float | None,
        typer.Option(
            "--cycle",
            help="Instead: the fastest schedule at this cycle time, s "
            "(movements as fast as the links allow, waits fill the cycle).",
        ),
    ] = None,
    schedule: Annotated[
        Path | None, typer.Option("--schedule", help="Simulate this schedule JSON instead.")
    ] = None,
    simulator: SimulatorName = "auto",
    simulator_option: SimulatorOptions = None,
    as_json: JsonFlag = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write JSON to FILE.")] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Gantt chart with collisions to FILE.")
    ] = None,
) -> None:
    """Simulate a cell and report energy (J), cycle time (s) and collisions."""
    from robocell_cli import api
    from robocell_cli.cell.load import load_cell
    from robocell_cli.schedule import load_schedule

    if sum(x is not None for x in (speed, schedule, cycle)) > 1:
        raise UsageError("give one of --speed, --cycle and --schedule")
    plot_option_check(plot)
    check_outputs(("--out", out), ("--plot", plot), inputs=[cell, schedule])
    model = load_cell(cell)
    plan = load_schedule(schedule) if schedule is not None else None
    if plan is not None:
        from robocell_cli.cell.graph import build_graph
        from robocell_cli.errors import InputError, Problem
        from robocell_cli.solve.checker import structure_violations

        mismatch = structure_violations(build_graph(model), plan)
        if mismatch:
            raise InputError(
                [Problem(str(schedule), None, None, "", f"does not match the cell: {mismatch[0]}")]
            )
    try:
        run = api.simulate(
            model,
            plan,
            speed=speed,
            cycle=cycle,
            simulator=simulator,
            simulator_options=parse_key_values(simulator_option, "--simulator-option"),
        )
    except NoScheduleError as exc:
        if plan is not None:
            raise
        raise NoScheduleError(
            f"{exc}; {no_schedule_advice(exc, cycle, model.cycle_time)}"
        ) from None
    model, outcome = run.cell, run.result
    doc = {
        "cell": model.name,
        "simulator": run.simulator,
        "speed": speed if schedule is None else None,
        "cycle_time": outcome.cycle_time,
        "energy": outcome.energy,
        "vertices": [asdict(v) for v in outcome.vertices],
        "collisions": [asdict(c) for c in outcome.collisions],
        "faults": [asdict(f) for f in outcome.faults],
        "units": {"time": "s", "energy": "J", "speed": "%"},
    }
    text = json.dumps(doc, indent=2)
    if plot is not None:
        from robocell_cli.cell.graph import build_graph
        from robocell_cli.output import plots

        plots.save(plots.gantt_chart(build_graph(model), run.schedule, outcome.collisions), plot)
    if out is not None:
        write_atomic(out, text + "\n")
    if is_stdout(out):  # stdout holds the JSON document alone
        return
    if as_json:
        echo_json(text)
        return
    from robocell_cli.output.tables import number

    energy = (
        "unknown (simulator cannot measure)"
        if outcome.energy is None
        else f"{number(outcome.energy, 1)} J"
    )
    stdout.print(
        f"{model.name} in {run.simulator}: cycle time "
        f"{number(outcome.cycle_time, 3, grouping=False)} s, "
        f"energy {energy}, {len(outcome.collisions)} collision(s)"
        + (f", {len(outcome.faults)} path fault(s)" if outcome.faults else ""),
        markup=False,
    )
    for f in outcome.faults:
        stdout.print(
            f"  path fault {f.label()} during "
            f"[{number(f.start, 3, grouping=False)}, {number(f.end, 3, grouping=False)}] s "
            "(no schedule avoids it: change the path or the obstacle)",
            markup=False,
        )
    for c in outcome.collisions:
        stdout.print(
            f"  collision {c.pair_label()} during "
            f"[{number(c.start, 3, grouping=False)}, {number(c.end, 3, grouping=False)}] s",
            markup=False,
        )

"""``robocell check``: a schedule checked against a cell, independently of any solver.

Nothing the schedule states about itself is trusted: every declared collision zone is
checked (not only the resolutions it lists), and every energy figure it states is compared
with its recomputation (docs/reliability.md).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from robocell_cli.cli.common import (
    EXIT_FAILED,
    JsonFlag,
    UsageError,
    echo_json,
    handles_errors,
    plural,
    stdout,
)

if TYPE_CHECKING:
    from robocell_cli.cell.model import Cell
    from robocell_cli.schedule import Schedule
    from robocell_cli.solve.checker import Violation


@handles_errors
def check(
    cell: Annotated[Path, typer.Argument(help="Cell file (YAML).", show_default=False)],
    schedule: Annotated[Path, typer.Argument(help="Schedule JSON.", show_default=False)],
    all_zones: Annotated[
        bool,
        typer.Option(
            "--all-zones",
            help="Check every declared collision zone (the default; kept for old scripts).",
        ),
    ] = False,
    listed_only: Annotated[
        bool,
        typer.Option(
            "--listed-only",
            help="Check only the collision resolutions the schedule lists, not every "
            "declared zone.",
        ),
    ] = False,
    as_json: JsonFlag = False,
) -> None:
    """Check a schedule against a cell independently of any solver (exit 1 on violations).

    Every declared collision zone is checked, and every energy the schedule states
    (evaluated, MILP, per robot, per vertex; simulated where the replay simulator can
    reproduce it) is compared with its recomputation.
    """
    from robocell_cli.api import measure_cell
    from robocell_cli.cell.graph import build_graph
    from robocell_cli.cell.load import load_cell
    from robocell_cli.errors import InputError
    from robocell_cli.io import read_json
    from robocell_cli.output.tables import number
    from robocell_cli.schedule import load_schedule
    from robocell_cli.solve.checker import (
        FIGURE_ATOL_J,
        FIGURE_RTOL,
        check_schedule,
        check_stated_figures,
        resolutions_to_check,
        structure_violations,
    )

    if all_zones and listed_only:
        raise UsageError("give --all-zones or --listed-only, not both")
    model = measure_cell(load_cell(cell))
    sched = load_schedule(schedule)
    document = read_json(schedule)
    graph = build_graph(model)
    mismatch = structure_violations(graph, sched)
    if mismatch:
        raise InputError.at(schedule, f"does not match the cell: {mismatch[0]}")
    resolutions = resolutions_to_check(graph, sched, listed_only)
    try:
        report = check_schedule(model, sched, resolutions, graph=graph)
        figures, checked_figures = check_stated_figures(graph, sched, document)
        simulated = _check_simulated(model, sched, document)
    except KeyError as exc:
        raise InputError.at(schedule, f"does not match the cell: {exc}") from None
    report.violations.extend(figures)
    if simulated is not None:
        checked_figures += 1 + (document.get("simulated_cycle_time") is not None)
        report.violations.extend(simulated)
    if as_json:
        echo_json(
            json.dumps(
                {
                    "ok": report.ok,
                    "energy": report.energy,
                    "checked_resolutions": report.checked_resolutions,
                    "checked_figures": checked_figures,
                    "figure_tolerance": {"relative": FIGURE_RTOL, "absolute_j": FIGURE_ATOL_J},
                    "violations": [str(v) for v in report.violations],
                },
                indent=2,
            )
        )
    else:
        for v in report.violations:
            stdout.print(f"violated: {v}", markup=False)
        if report.ok:
            energy = f"; energy {number(report.energy, 1)} J" if report.energy is not None else ""
            stdout.print(
                f"{schedule}: feasible for {model.name!r} "
                f"({plural(report.checked_resolutions, 'collision resolution')} and "
                f"{plural(checked_figures, 'stated figure')} checked{energy})",
                markup=False,
            )
    if not report.ok:
        raise typer.Exit(EXIT_FAILED)


def _check_simulated(
    cell: Cell, schedule: Schedule, document: dict[str, Any]
) -> list[Violation] | None:
    """Re-run the replay simulator where it applies and compare ``energy.simulated`` and
    ``simulated_cycle_time``.

    ``None`` when the energy is absent or only another simulator could reproduce it.
    """
    from robocell_cli import simulators
    from robocell_cli.errors import SimulatorError
    from robocell_cli.simulators.replay import ReplaySimulator
    from robocell_cli.solve.checker import FIGURE_ATOL_J, FIGURE_RTOL, Violation

    energy = document.get("energy") if isinstance(document, dict) else None
    stated = energy.get("simulated") if isinstance(energy, dict) else None
    if stated is None or simulators.default_for(cell) != "replay":
        return None
    try:
        replayed = ReplaySimulator().run(cell, schedule)
    except SimulatorError:
        return None
    if replayed.energy is None:
        return None
    bad = []
    stated_cycle = document.get("simulated_cycle_time")
    for where, value, recomputed, unit in (
        ("energy.simulated", stated, replayed.energy, "J"),
        ("simulated_cycle_time", stated_cycle, replayed.cycle_time, "s"),
    ):
        if where == "simulated_cycle_time" and value is None:
            continue
        if not isinstance(value, int | float) or not math.isclose(
            float(value), recomputed, rel_tol=FIGURE_RTOL, abs_tol=FIGURE_ATOL_J
        ):
            bad.append(
                Violation(
                    "stated figure",
                    where,
                    f"states {value!r} {unit}, the replay simulator gives {recomputed:.9g} {unit}",
                )
            )
    return bad

"""Results as JSON text and readable tables (display rounding only).

The JSON document of a result is :meth:`robocell_cli.solve.result.Result.to_dict`; the
anytime solve adds its part with :func:`anytime_document` and :func:`with_extra`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import asdict
from typing import TYPE_CHECKING, Any

from robocell_cli.output.tables import MISSING, Column, FittedTable, number, rich_table
from robocell_cli.schedule import Schedule, ScheduledVertex
from robocell_cli.solve.result import Result

if TYPE_CHECKING:
    from rich.console import Console
    from rich.text import Text as RichText

    from robocell_cli.solve.anytime import AnytimeOutcome
    from robocell_cli.solve.simulator import SimulationResult


def _num(x: float | None) -> float | None:
    if x is None or (isinstance(x, float) and (math.isnan(x) or math.isinf(x))):
        return None
    return x


def with_extra(doc: dict[str, Any], extra: dict[str, Any]) -> dict[str, Any]:
    """``doc`` (a result's JSON document) with a solve's own part merged in.

    ``extra["simulated"]`` (energy, cycle time) goes to ``energy.simulated`` and
    ``simulated_cycle_time``; ``extra["cell"]`` only fills a missing cell name; every other
    key is set as given.
    """
    extra = dict(extra)
    simulated = extra.pop("simulated", None)
    if doc["cell"] is not None:
        extra.pop("cell", None)
    doc.update(extra)
    if simulated is not None:
        doc["energy"]["simulated"] = simulated["energy"]
        doc["simulated_cycle_time"] = simulated["cycle_time"]
    return doc


def anytime_document(result: AnytimeOutcome, simulation: SimulationResult | None) -> dict[str, Any]:
    """The anytime solve's part of the JSON: why it stopped, first feasible, history."""
    return {
        "simulated": {
            "energy": _num(simulation.energy) if simulation else None,
            "cycle_time": _num(simulation.cycle_time) if simulation else None,
        },
        "cell": result.graph.cell.name,
        "stopped": result.stopped,
        "collisions": [asdict(c) for c in simulation.collisions] if simulation else [],
        "anytime": {
            "seconds": result.seconds,
            "first_feasible_seconds": result.first_feasible_seconds,
            "neighbourhoods": result.rounds,
            "improvements": result.improvements,
            "history": [
                {
                    "seconds": p.seconds,
                    "energy": _num(p.energy),
                    "bound": _num(p.bound),
                    "gap": _num(p.gap),
                    "source": p.source,
                }
                for p in result.history
            ],
        },
    }


def to_json(doc: dict[str, Any]) -> str:
    """Indented JSON (full precision)."""
    return json.dumps(doc, indent=2, allow_nan=False)


_SCHEDULE_COLUMNS = (
    Column("robot", "left"),
    Column("vertex", "left"),
    Column("start s"),
    Column("prior wait s"),
    Column("movement s"),
    Column("post-wait s"),
    Column("compl. wait s"),
    Column("speed %"),
    Column("energy J"),
)


_CHOICE_COLUMNS = (Column("position", "left"), Column("path", "left"))


def _in_cycle_order(vertices: Sequence[ScheduledVertex]) -> Sequence[ScheduledVertex]:
    """A robot's vertices in the chosen order (its last vertex closes the cycle); the list
    order if the schedule names no successors or they do not form one cycle."""
    if not vertices or any(v.successor is None for v in vertices):
        return vertices
    by_name = {v.name: v for v in vertices}
    order: list[ScheduledVertex] = []
    current = by_name.get(vertices[-1].successor or "")
    while current is not None and current not in order:
        order.append(current)
        current = by_name.get(current.successor or "")
    return order if len(order) == len(vertices) else vertices


def schedule_table(schedule: Schedule) -> FittedTable:
    """A table of the schedule, one row per vertex (display rounding only).

    Robots with alternatives list their vertices in the chosen order, with the chosen
    position and path (the path's label names the vertex before).  Wider than the console
    (many robots, alternatives, 80 columns), it is split into parts that each repeat the
    robot and vertex columns (:class:`~robocell_cli.output.tables.FittedTable`).
    """
    from rich.text import Text as RichText  # rich only when a table is printed (start-up)

    choices = any(v.position is not None for r in schedule.robots for v in r.vertices)
    extra = 2 if choices else 0
    rows: list[Sequence[str | RichText]] = []
    for robot in schedule.robots:
        first = True
        if robot.initial_wait > 0:
            rows.append(
                [
                    robot.name,
                    "(cycle start)",
                    number(robot.cycle_start, 3),
                    MISSING,
                    MISSING,
                    number(robot.initial_wait, 3),
                    MISSING,
                    MISSING,
                    MISSING,
                ]
                + [MISSING] * extra
            )
            first = False
        for v in _in_cycle_order(robot.vertices):
            row: list[str | RichText] = [
                robot.name if first else "",
                v.name,
                number(v.start, 3),
                number(v.prior_wait, 3),
                number(v.movement, 3),
                number(v.post_wait, 3),
                number(v.complementary_wait, 3),
                number(v.speed, 2),
                number(v.energy, 1),
            ]
            if choices:
                row += [v.position or MISSING, v.path or MISSING]
            rows.append(row)
            first = False
        total = RichText("total", style="bold")
        total_row: list[str | RichText] = [
            "",
            total,
            "",
            "",
            "",
            "",
            "",
            "",
            number(robot.energy, 1),
        ]
        rows.append(total_row + [""] * extra)
    title = f"{schedule.cell}: cycle time {number(schedule.cycle_time, 3, grouping=False)} s"
    columns = _SCHEDULE_COLUMNS + (_CHOICE_COLUMNS if choices else ())
    return rich_table(title, columns, rows, repeat=2)


def print_result(console: Console, result: Result) -> None:
    """Human-readable report of an optimisation."""
    if result.schedule is not None:
        console.print(schedule_table(result.schedule))
    r = result.solve
    lines = [
        f"objective: {result.objective}    status: {result.status.value}    "
        f"solver: {r.solver} ({number(r.solve_seconds, 3, grouping=False)} s, "
        f"gap {number(_num(r.gap), 6)})",
    ]
    if result.cycle_time is not None:
        basis = f" ({result.cycle_basis})" if result.cycle_basis is not None else ""
        lines.append(f"cycle time: {number(result.cycle_time, 3, grouping=False)} s{basis}")
    for why in result.cycle_rederived:
        lines.append(f"cycle time re-derived: {why}")
    if result.energy.milp is not None:
        lines.append(f"energy (MILP): {number(result.energy.milp, 1)} J")
    if result.energy.evaluated is not None:
        lines.append(
            f"energy (profiles at chosen durations): {number(result.energy.evaluated, 1)} J"
        )
    if result.check is not None:
        lines.append(
            "independent check: "
            + ("passed" if result.check.ok else f"{len(result.check.violations)} violation(s)")
        )
    for note in result.notes:
        lines.append(f"note: {note}")
    for line in lines:
        # word-wrapped at the width: a long note does not run past an 80-column terminal
        console.print(line, markup=False, highlight=False, soft_wrap=False)

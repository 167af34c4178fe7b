"""``robocell validate``: check cell files and summarise each."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from robocell_cli.cli.common import echo_line, handles_errors, plural

if TYPE_CHECKING:
    from robocell_cli.cell.model import Cell


def summary(path: Path, cell: Cell) -> str:
    """One paragraph describing a valid cell."""
    from robocell_cli.cell.graph import build_graph

    robots = [r for r in cell.robots if r.kind == "robot"]
    entities = [r for r in cell.robots if r.kind == "entity"]
    vertices = sum(len(r.vertices) for r in cell.robots)
    unmeasured = cell.unmeasured_vertices()

    parts = [
        f"{path}: valid cell {cell.name!r}:",
        plural(len(robots), "robot")
        + (f" and {plural(len(entities), 'entity', 'entities')}" if entities else "")
        + f" ({', '.join(r.name for r in cell.robots)}),",
        f"{plural(vertices, 'vertex', 'vertices')} "
        f"(+{plural(len(cell.robots), 'implicit dummy', 'implicit dummies')}),",
    ]
    if unmeasured:
        parts.append(f"{len(unmeasured)} to be measured by a simulator,")
    else:
        parts.append(f"{len(build_graph(cell).edges)} edges,")
    parts.append(
        f"{plural(len(cell.links), 'link')}, {plural(len(cell.collision_zones), 'collision zone')}"
        f"; {cell.cycles} cycles"
        + (f", production cycle time {cell.cycle_time:g} s" if cell.cycle_time else "")
        + (f", {plural(len(cell.obstacles), 'obstacle')}" if cell.obstacles else "")
        + "."
    )
    for robot in cell.robots:
        urdf = robot.model.urdf if robot.model is not None else None
        if urdf is None:
            continue
        masses = (
            "link masses from the URDF's inertials"
            if urdf.inertials == "urdf"
            else f"link masses from a data sheet ({urdf.inertials.total_moving_mass_kg:g} kg "
            "moving)"
        )
        parts.append(
            f"Robot {robot.name!r}: URDF {urdf.urdf_path.name}, "
            f"{plural(len(urdf.joint_names), 'actuated joint')} "
            f"({', '.join(urdf.joint_names)}), collision {urdf.collision}, {masses}."
        )
    return " ".join(parts)


@handles_errors
def validate(
    cells: Annotated[list[Path], typer.Argument(help="Cell files (YAML).", show_default=False)],
) -> None:
    """Validate cell files; print a summary of each, stop at the first invalid one (exit 2)."""
    from robocell_cli.cell.load import load_cell

    for path in cells:
        cell = load_cell(path)
        echo_line(summary(path, cell))

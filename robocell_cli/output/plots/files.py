"""Writing figures: PNG or SVG, atomically, without dates (:func:`save`), and the set of
figures of a schedule (:func:`write_schedule_plots`)."""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from pathlib import Path

from matplotlib.figure import Figure

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.energy.sources import VertexEnergy
from robocell_cli.io import write_atomic
from robocell_cli.output.plots.gantt import gantt_chart
from robocell_cli.output.plots.power import power_chart
from robocell_cli.output.plots.profiles import profile_pages
from robocell_cli.output.plots.result import drawable, result_energies
from robocell_cli.output.plots.style import style
from robocell_cli.schedule import Schedule
from robocell_cli.simulators.base import Collision
from robocell_cli.solve.result import Result

_SUFFIXES = (".png", ".svg")


def save(fig: Figure, path: str | Path) -> None:
    """Write a figure as PNG or SVG, chosen by the file extension, atomically.

    The figure is rendered into memory first, so a failure never leaves a partial file
    (the write itself goes through :func:`robocell_cli.io.write_atomic`).  No date or
    version is written into the file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or pathlib.Path
        Target file; its extension (``.png`` or ``.svg``, any case) selects the format.

    Raises
    ------
    ValueError
        If the extension is neither ``.png`` nor ``.svg``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in _SUFFIXES:
        raise ValueError(
            f"cannot save a plot as {path.name!r}: the extension must be one of "
            f"{', '.join(_SUFFIXES)}, got {path.suffix or 'none'!r}"
        )
    fmt = suffix[1:]
    metadata: dict[str, str | None] = (
        {"Date": None, "Creator": "robocell"} if fmt == "svg" else {"Software": "robocell"}
    )
    buffer = io.BytesIO()
    with style():
        fig.savefig(buffer, format=fmt, metadata=metadata)
    write_atomic(path, buffer.getvalue(), make_parents=True)


def schedule_plot_paths(path: str | Path) -> dict[str, Path]:
    """Where :func:`write_schedule_plots` writes: the Gantt at ``path``, the energy
    profiles and the power curve beside it (``NAME.profiles.EXT``, ``NAME.power.EXT``)."""
    p = Path(path)
    return {
        "gantt": p,
        "profiles": p.with_name(f"{p.stem}.profiles{p.suffix}"),
        "power": p.with_name(f"{p.stem}.power{p.suffix}"),
    }


def write_schedule_plots(
    path: str | Path,
    graph: CellGraph,
    schedule: Schedule,
    energies: Mapping[int, VertexEnergy] | None,
    collisions: Sequence[Collision] = (),
    resolutions: Sequence[Resolution] = (),
) -> list[Path]:
    """Gantt chart, and where energies are known, profiles and power curve; paths written.

    The profiles come in pages of :data:`~robocell_cli.output.plots.profiles.PANELS_PER_PAGE`
    panels: one page is ``NAME.profiles.EXT``, more are ``NAME.profiles-1.EXT``, ...
    """
    suffix = Path(path).suffix.lower()
    if suffix not in (".png", ".svg"):
        raise ValueError(f"plot file must end in .png or .svg, got {str(path)!r}")
    paths = schedule_plot_paths(path)
    save(gantt_chart(graph, schedule, collisions, resolutions), paths["gantt"])
    written = [paths["gantt"]]
    if energies:
        pages = profile_pages(energies, graph, schedule)
        for n, fig in enumerate(pages):
            target = paths["profiles"]
            if len(pages) > 1:  # NAME.profiles-1.EXT, NAME.profiles-2.EXT, ...
                target = target.with_name(f"{target.stem}-{n + 1}{target.suffix}")
            save(fig, target)
            written.append(target)
        save(power_chart(graph, schedule, energies), paths["power"])
        written.append(paths["power"])
    return written


def write_result_plots(path: str | Path, result: Result) -> list[Path]:
    """:func:`write_schedule_plots` of a result, drawn from what it carries: its graph,
    schedule, energy model (profiles and power), the collisions of its simulation and its
    collision resolutions; the paths written.  The same for a loop's and an anytime
    solve's result.

    Raises
    ------
    ValueError
        If the result has no schedule (or no graph) to draw, or ``path`` is not .png/.svg.
    """
    graph, schedule = drawable(result)
    return write_schedule_plots(
        path,
        graph,
        schedule,
        result_energies(result),
        result.collisions,
        list(result.resolutions),
    )

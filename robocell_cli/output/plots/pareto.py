"""Energy per cycle against cycle time: a sweep (:func:`pareto`) and an experiment's runs,
one panel per cell (:func:`runs`)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from robocell_cli.output.plots.style import BLUE, figure_axes, style, tag


def _finite(points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    ordered = sorted((float(t), float(e)) for t, e in points)
    for t, e in ordered:
        if not (math.isfinite(t) and math.isfinite(e)):
            raise ValueError(f"points must be finite (cycle time s, energy J), got ({t}, {e})")
    return ordered


def _coinciding(
    points: Sequence[tuple[str, float, float]],
) -> list[tuple[list[str], tuple[float, float]]]:
    """Runs grouped where their markers coincide (within 1 % of the panel's span on both
    axes), so that one label names them all instead of labels printed over each other."""
    ts = [t for _, t, _ in points]
    es = [e for _, _, e in points]
    dt = 0.01 * (max(ts) - min(ts) or 1.0)
    de = 0.01 * (max(es) - min(es) or 1.0)
    groups: list[tuple[list[str], tuple[float, float]]] = []
    for label, t, e in points:
        for labels, (gt, ge) in groups:
            if abs(t - gt) <= dt and abs(e - ge) <= de:
                labels.append(label)
                break
        else:
            groups.append(([label], (t, e)))
    return groups


def _axes(ax: Axes, energy: str) -> None:
    ax.set_xlabel("cycle time (s)")
    ax.set_ylabel(f"{energy} (J)")
    ax.grid(color="#DDDDDD", linewidth=0.6)
    ax.set_axisbelow(True)


def pareto(
    points: Sequence[tuple[float, float]],
    *,
    cell: str | None = None,
    energy: str = "energy",
    bounds: Sequence[tuple[float, float]] = (),
    ax: Axes | None = None,
) -> Figure:
    """Energy per cycle against cycle time, e.g. for a sweep of cycle times.

    A front is many results (a sweep's, e.g. :func:`robocell_cli.studies.pareto.pareto`'s
    points), not one, so it takes its points rather than a result.

    Parameters
    ----------
    points : sequence of (float, float)
        ``(cycle time s, energy J)`` pairs, in any order (drawn sorted by cycle time).
    cell : str, optional
        The cell's name, for the title.
    energy : str
        Which energy the points are (``simulated energy``, ``MILP energy``): the y axis
        and the title say it.
    bounds : sequence of (float, float)
        ``(cycle time s, proven lower bound J)`` of the same energy where a solve that did
        not prove its optimum gave one (an anytime sweep): drawn dashed, in the legend.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; ``None`` (default): a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        Markers joined by a line; ``cycle time (s)`` against ``ENERGY (J)``.  The new
        figure, or the one ``ax`` is on.

    Raises
    ------
    ValueError
        If a value is not finite.
    """
    ordered = _finite(points)
    with style():
        fig, ax = figure_axes(ax, (6.0, 4.0))
        (front,) = ax.plot(
            [p[0] for p in ordered],
            [p[1] for p in ordered],
            color=BLUE,
            marker="o",
            markersize=5,
            linewidth=1.4,
            label=tag("pareto"),
        )
        if bounds:
            below = _finite(bounds)
            (bound_line,) = ax.plot(
                [p[0] for p in below],
                [p[1] for p in below],
                color=BLUE,
                marker="v",
                markersize=4,
                linewidth=1.0,
                linestyle="--",
                alpha=0.7,
                label=tag("pareto-bound"),
            )
            ax.legend(
                [front, bound_line],
                [f"best {energy} found", f"proven lower bound of the {energy}"],
                loc="best",
                fontsize="small",
                frameon=False,
            )
        _axes(ax, energy)
        prefix = f"{cell}: " if cell else ""
        ax.set_title(f"{prefix}{energy} per cycle against cycle time")
    return fig


def runs(
    cells: Mapping[str, Sequence[tuple[str, float, float]]], *, energy: str = "energy"
) -> Figure:
    """The runs of an experiment, one panel per cell: each run a labelled marker.

    Runs of one cell are different schedules (full speed, the time optimum, the energy
    optima at two cycle times), not a curve, so they are not joined; cells have their
    own scales, so each has its panel.

    Parameters
    ----------
    cells : mapping of str to sequence of (str, float, float)
        Per cell name, its runs as ``(label, cycle time s, energy J)``.
    energy : str
        Which energy the points are, for the y axes and the title.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per cell (at most three a row), titled with the cell's name; the
        figure's title names the energy (and the cell, when there is one).

    Raises
    ------
    ValueError
        If there is no run or a value is not finite.
    """
    named = {name: list(points) for name, points in cells.items() if points}
    if not named:
        raise ValueError("no runs to plot")
    ncols = min(3, len(named))
    nrows = math.ceil(len(named) / ncols)
    # one panel: wide enough for a title naming the cell and for labels beside the markers
    width = 4.2 * ncols if len(named) > 1 else 7.0
    with style():
        fig = Figure(figsize=(width, 0.8 + 3.2 * nrows), layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=False)
        for n, (name, points) in enumerate(named.items()):
            ax: Axes = axes[n // ncols][n % ncols]
            _finite([(t, e) for _, t, e in points])
            for label, t, e in points:
                ax.plot(
                    [t], [e], color=BLUE, marker="o", markersize=5, label=tag("run", name, label)
                )
            ts = [t for _, t, _ in points]
            middle = 0.5 * (min(ts) + max(ts))
            for labels, (t, e) in _coinciding(points):
                # right of the panel's middle a label sits left of its marker, so it stays
                # inside the axes
                left = max(ts) > min(ts) and t > middle
                ax.annotate(
                    ", ".join(labels),
                    (t, e),
                    textcoords="offset points",
                    xytext=(-4, 3) if left else (4, 3),
                    ha="right" if left else "left",
                    fontsize=7,
                    label=tag("run-label", name, *labels),
                )
            ax.margins(x=0.15, y=0.12)
            _axes(ax, energy)
            ax.set_title(name, fontsize=9)
        for n in range(len(named), nrows * ncols):
            axes[n // ncols][n % ncols].remove()
        # one cell: its name in the title too (the panel's title repeats it)
        named_cell = f"{next(iter(named))}: " if len(named) == 1 else ""
        fig.suptitle(f"{named_cell}{energy} of every run against its cycle time")
    return fig

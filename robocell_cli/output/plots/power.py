"""The cell's power over one cycle, stacked per robot: of a result (:func:`power`) or of a
graph, a schedule and vertex energies (:func:`power_chart`).

The curve itself is :func:`robocell_cli.schedule.energy.power_curve`; this module draws it.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from robocell_cli.cell.graph import CellGraph
from robocell_cli.energy.sources import VertexEnergy
from robocell_cli.output.plots.result import drawable, required_energies
from robocell_cli.output.plots.style import (
    BLACK,
    ROBOT_COLOURS,
    figure_axes,
    legend_below,
    legend_beside,
    style,
    tag,
)
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.energy import FloatArray, power_curve
from robocell_cli.solve.result import Result

_HATCHES = ("", "///", "...", "xxx")
"""Hatches of the robots' areas: none for the first len(ROBOT_COLOURS) robots, then one per
round of the palette."""


def power(result: Result, ax: Axes | None = None) -> Figure:
    """The power over one cycle of a result's schedule (W), stacked per robot, with the
    cell's total: :func:`power_chart` of its graph, its schedule and the vertex energies of
    the energy model it was optimised with (:attr:`Result.energy_model
    <robocell_cli.solve.result.Result.energy_model>`), so the integral of the total is
    ``result.energy.evaluated``.

    Parameters
    ----------
    result : Result
        A result with a schedule and an energy model (:func:`robocell_cli.optimise`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (the legend goes right of them); ``None`` (default): a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on: the new one, or the one ``ax`` is on.

    Raises
    ------
    ValueError
        If the result has no schedule or no energy model.
    """
    graph, schedule = drawable(result)
    return power_chart(graph, schedule, required_energies(result, "power"), ax=ax)


def power_chart(
    graph: CellGraph,
    schedule: Schedule,
    energies: Mapping[int, VertexEnergy],
    *,
    ax: Axes | None = None,
) -> Figure:
    """The cell's power over one cycle (W), stacked per robot, with the cell's total.

    Each robot's power is piecewise constant: P_N during prior waits, P_W during post- and
    complementary waits (the idle mode's power where the schedule picks one) and during the
    dummy's initial wait (the last vertex's P_W), and the average movement power E(dm)/dm
    during movements.  The integral of the total over the
    cycle is the schedule's energy.

    Parameters
    ----------
    graph : CellGraph
        The cell's graph.
    schedule : Schedule
        The schedule.
    energies : mapping of int to VertexEnergy
        Energy of every real vertex.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (the legend goes right of them); ``None`` (default): a new
        figure with the legend below.

    Returns
    -------
    matplotlib.figure.Figure
        Stacked areas per robot and a black step line for the total; ``time (s)`` from 0
        to the cycle time against ``power (W)``.  The new figure, or the one ``ax`` is on.

    Raises
    ------
    ValueError
        As :func:`power_curve`.
    """
    curve = power_curve(graph, schedule, energies)
    omega = float(curve.times[-1])
    x = curve.times

    def extended(values: FloatArray) -> FloatArray:
        return np.append(values, values[-1]) if values.size else np.zeros(1)

    with style():
        given = ax is not None
        fig, ax = figure_axes(ax, (10.0, 4.2))
        lower = np.zeros(x.size - 1, dtype=np.float64)
        handles: list[Artist] = []
        labels: list[str] = []
        for k, (name, values) in enumerate(curve.robots.items()):
            upper = lower + values
            colour = ROBOT_COLOURS[k % len(ROBOT_COLOURS)]
            area = ax.fill_between(
                x,
                extended(lower),
                extended(upper),
                step="post",
                facecolor=colour,
                # an edge of the face's colour draws intervals narrower than a pixel too,
                # which the total's line always shows (else it seems to spike above them)
                edgecolor=colour,
                linewidth=0.4,
                # past the palette's colours a hatch tells robots of one colour apart
                hatch=_HATCHES[(k // len(ROBOT_COLOURS)) % len(_HATCHES)],
                alpha=0.75,
                label=tag("power", name),
            )
            handles.append(area)
            labels.append(f"{name} ({curve.energy(name):.6g} J)")
            lower = upper
        (line,) = ax.step(
            x,
            extended(curve.total),
            where="post",
            color=BLACK,
            linewidth=1.4,
            label=tag("power-total"),
        )
        handles.append(line)
        labels.append("cell total")
        ax.set_xlim(0.0, omega)
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("power (W)")
        ax.grid(color="#DDDDDD", linewidth=0.6)
        ax.set_axisbelow(True)
        ax.set_title(
            f"{schedule.cell}: power over one cycle of {omega:.6g} s, {curve.energy():.6g} J"
        )
        if given:
            legend_beside(ax, handles, labels)
        else:
            legend_below(fig, handles, labels, most=5)
    return fig

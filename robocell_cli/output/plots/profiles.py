"""The energy profiles of a cell's vertices, one small panel each: of a result
(:func:`profiles`) or of vertex energies and a graph (:func:`profile_grid`, in pages:
:func:`profile_pages`)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from robocell_cli.cell.graph import CellGraph
from robocell_cli.energy.sources import PathEnergy, VertexEnergy
from robocell_cli.output.plots.result import drawable, required_energies
from robocell_cli.output.plots.style import (
    BLACK,
    BLUE,
    GREY,
    VERMILLION,
    legend_below,
    padded,
    style,
    tag,
)
from robocell_cli.schedule import Schedule
from robocell_cli.solve.result import Result


def _cell_samples(graph: CellGraph) -> dict[str, list[tuple[float, float]]]:
    out: dict[str, list[tuple[float, float]]] = {}
    for gv in graph.real_vertices:
        vertex = graph.cell.find_vertex(gv.name)
        points = [
            (s.duration, float(s.energy)) for s in vertex.samples or [] if s.energy is not None
        ]
        if points:
            out[gv.name] = points
    return out


PANELS_PER_PAGE = 24
"""Panels on one page of :func:`profile_pages` (six rows of four: 1200 x 1500 px)."""


def profile_pages(
    energies: Mapping[int, VertexEnergy],
    graph: CellGraph,
    schedule: Schedule | None = None,
    samples: Mapping[str, list[tuple[float, float]]] | None = None,
    per_page: int = PANELS_PER_PAGE,
) -> list[Figure]:
    """:func:`profile_grid` in pages of at most ``per_page`` panels (in the graph's order), each
    titled ``page k of n``: a cell of 8 robots and 60 vertices is three pages of a readable
    size instead of one 5,100-px-tall figure.

    Raises
    ------
    ValueError
        If ``energies`` is empty or ``per_page`` is not positive.
    """
    if per_page < 1:
        raise ValueError(f"per_page must be positive, got {per_page}")
    order = sorted(energies)
    chunks = [order[k : k + per_page] for k in range(0, len(order), per_page)] or [[]]
    return [
        profile_grid(
            {i: energies[i] for i in chunk},
            graph,
            schedule,
            samples,
            page=(n + 1, len(chunks)) if len(chunks) > 1 else None,
        )
        for n, chunk in enumerate(chunks)
    ]


def profiles(result: Result, fig: Figure | None = None) -> Figure:
    """The energy profiles a result was optimised with, one panel per vertex:
    :func:`profile_grid` of the vertex energies of its energy model (:attr:`Result.energy_model
    <robocell_cli.solve.result.Result.energy_model>`), its graph and its schedule (the
    durations chosen), with the cell's samples.

    The panels need axes of their own, so this figure takes a whole figure, not an axes:
    ``fig``, e.g. ``matplotlib.pyplot.figure()``, must have no axes yet.  Every vertex is
    on it (a large cell's panels come in pages with :func:`profile_pages`, as
    ``optimise --plot`` writes them).

    Parameters
    ----------
    result : Result
        A result with a schedule and an energy model (:func:`robocell_cli.optimise`).
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into (given a constrained layout if it has no layout
        engine); ``None`` (default): a new figure sized for the panels.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.

    Raises
    ------
    ValueError
        If the result has no schedule or no energy model, or ``fig`` is not an empty
        figure (an axes, or a figure with axes).
    """
    graph, schedule = drawable(result)
    return profile_grid(required_energies(result, "profiles"), graph, schedule, fig=fig)


def _empty_figure(fig: object) -> Figure:
    """``fig``, checked to be a figure without axes, with a layout engine."""
    if not isinstance(fig, Figure):
        raise ValueError(
            "the profiles draw one panel per vertex, so they take an empty figure (fig=...), "
            f"not {type(fig).__name__}"
        )
    if fig.axes:
        raise ValueError(
            f"the profiles draw one panel per vertex into an empty figure; this one has "
            f"{len(fig.axes)} axes already"
        )
    if fig.get_layout_engine() is None:
        fig.set_layout_engine("constrained")  # room for the legend below the panels
    return fig


def profile_grid(
    energies: Mapping[int, VertexEnergy],
    graph: CellGraph,
    schedule: Schedule | None = None,
    samples: Mapping[str, list[tuple[float, float]]] | None = None,
    page: tuple[int, int] | None = None,
    *,
    fig: Figure | None = None,
) -> Figure:
    """A grid of small panels, one per vertex: its energy profile and what it rests on.

    Each panel shows the profile E(dm) over its domain ``[dm_min, dm_max]``, the measured
    samples, the tangent cuts of the energy MILP as thin lines, and the duration the
    schedule chose as a marker on the curve.  For a vertex with alternative paths the
    curve and cuts are those of the path the schedule chose (the first path without a
    schedule), the other paths' profiles drawn faintly behind it.

    Parameters
    ----------
    energies : mapping of int to VertexEnergy
        Per graph vertex index (e.g. :func:`robocell_cli.energy.sources.measured_energy`);
        one panel each, in the graph's order.
    graph : CellGraph
        The cell's graph.
    schedule : Schedule, optional
        Marks each vertex's scheduled movement duration.
    samples : mapping of str to list of (float, float), optional
        Per vertex name, measured ``(duration s, energy J)`` points.  ``None`` (default)
        takes the cell's samples that have energy; ``{}`` shows none.
    page : (int, int), optional
        ``(k, n)``: this is page k of n (said in the title; see :func:`profile_pages`).
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into (as :func:`profiles`); ``None`` (default): a new
        figure sized for the panels.

    Returns
    -------
    matplotlib.figure.Figure
        The panels, axes ``duration (s)`` and ``energy (J)``: the new figure or ``fig``.

    Raises
    ------
    ValueError
        If ``energies`` is empty, or ``fig`` is not an empty figure.
    KeyError
        If the schedule lacks a vertex of ``energies``.
    """
    if not energies:
        raise ValueError("no vertex energies to plot")
    if fig is not None:
        fig = _empty_figure(fig)
    points = _cell_samples(graph) if samples is None else samples
    order = sorted(energies)
    ncols = min(4, len(order))
    nrows = math.ceil(len(order) / ncols)
    with style():
        if fig is None:
            fig = Figure(figsize=(3.0 * ncols, 0.6 + 2.4 * nrows), layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=False)
        for n, index in enumerate(order):
            ve = energies[index]
            ax: Axes = axes[n // ncols][n % ncols]
            _profile_panel(ax, ve, points.get(ve.name, []), schedule)
        for n in range(len(order), nrows * ncols):
            axes[n // ncols][n % ncols].remove()
        of = f", page {page[0]} of {page[1]}" if page is not None else ""
        fig.suptitle(f"{graph.cell.name}: movement energy profiles{of}")
        handles = [
            Line2D([], [], color=BLUE, linewidth=1.5, label="profile E(dm)"),
            Line2D([], [], color=GREY, linewidth=0.6, label="tangent cuts"),
        ]
        if any(points.get(energies[i].name) for i in order):
            handles.append(
                Line2D(
                    [], [], color=BLACK, marker="o", linestyle="none", markersize=4, label="samples"
                )
            )
        if any(len(energies[i].paths) > 1 for i in order):
            handles.append(
                Line2D([], [], color=BLUE, alpha=0.25, linewidth=0.8, label="other paths")
            )
        if schedule is not None:
            handles.append(
                Line2D([], [], color=VERMILLION, marker="D", linestyle="none", label="chosen")
            )
        legend_below(fig, handles, most=len(handles))
    return fig


def _chosen_path(ve: VertexEnergy, schedule: Schedule | None) -> PathEnergy | None:
    """The path of an alternatives vertex the schedule chose (its first without one)."""
    if len(ve.paths) == 1:
        return None  # the vertex's one movement
    label = schedule.vertex(ve.name).path if schedule is not None else None
    return next((p for p in ve.paths if p.label == label), ve.paths[0])


def _profile_panel(
    ax: Axes, ve: VertexEnergy, points: Sequence[tuple[float, float]], schedule: Schedule | None
) -> None:
    path = _chosen_path(ve, schedule)
    profile = path.profile if path is not None else ve.profile
    cuts = path.cuts if path is not None else ve.cuts
    others = [p for p in ve.paths if p is not path] if path is not None else []
    lo, hi = profile.domain
    t = np.linspace(lo, hi, 200 if hi > lo else 1)
    e = np.asarray(profile(t), dtype=np.float64)
    xs = [lo, hi, *(p[0] for p in points)]
    ys = [float(np.min(e)), float(np.max(e)), *(p[1] for p in points)]
    chosen: tuple[float, float] | None = None
    if schedule is not None:
        dm = schedule.vertex(ve.name).movement
        chosen = (dm, float(profile(float(dm))))
        xs.append(chosen[0])
        ys.append(chosen[1])
    xlim = padded(min(xs), max(xs), 0.04)
    ylim = padded(min(ys), max(ys), 0.08)

    # the other paths faintly, behind, on the chosen one's axes (clipped to them)
    for other in others:
        o_lo, o_hi = other.profile.domain
        o_t = np.linspace(o_lo, o_hi, 100 if o_hi > o_lo else 1)
        ax.plot(
            o_t,
            np.asarray(other.profile(o_t), dtype=np.float64),
            color=BLUE,
            alpha=0.25,
            linewidth=0.8,
            label=tag("other-path", ve.name, other.label),
            zorder=1,
        )
    ax.plot(
        t,
        e,
        color=BLUE,
        linewidth=1.5,
        marker="o" if t.size == 1 else None,
        label=tag("curve", ve.name),
        zorder=3,
    )
    grid = np.array([lo, hi])
    for k, cut in enumerate(cuts):
        ax.plot(grid, cut(grid), color=GREY, linewidth=0.6, label=tag("cut", ve.name, k), zorder=2)
    if points:
        ax.plot(
            [p[0] for p in points],
            [p[1] for p in points],
            color=BLACK,
            marker="o",
            markersize=4,
            linestyle="none",
            label=tag("samples", ve.name),
            zorder=4,
        )
    if chosen is not None:
        ax.plot(
            [chosen[0]],
            [chosen[1]],
            color=VERMILLION,
            marker="D",
            markersize=6,
            linestyle="none",
            label=tag("chosen", ve.name),
            zorder=5,
        )
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    via = f" via {path.label}" if path is not None else ""
    more = f", +{len(others)} path{'s' if len(others) != 1 else ''}" if others else ""
    title = f"{ve.name}{via} ({len(cuts)} cuts{more})"
    if len(title) > 34:  # two lines rather than a title wider than its panel
        title = f"{ve.name}\n{via.strip()} ({len(cuts)} cuts{more})".replace("\n (", "\n(")
    ax.set_title(title, fontsize=9 if "\n" not in title else 8)
    ax.set_xlabel("duration (s)")
    ax.set_ylabel("energy (J)")
    ax.tick_params(labelsize=7)

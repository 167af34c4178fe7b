"""The Gantt chart of one cycle of a schedule: of a result (:func:`gantt`) or of a graph
and a schedule (:func:`gantt_chart`).

Where things are in time comes from :mod:`robocell_cli.schedule.timeline` (the pieces of each
robot's cycle, the cyclic wrap, the events of links); this module only draws them.
"""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Patch, Rectangle

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.output.plots.result import drawable
from robocell_cli.output.plots.style import (
    BLACK,
    BLUE,
    COLLISION,
    GREY,
    ORANGE,
    PURPLE,
    SKY,
    YELLOW,
    figure_axes,
    legend_below,
    legend_beside,
    style,
    tag,
)
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import (
    BAR_KINDS,
    cycle_of,
    link_events,
    resolution_intervals,
    robot_bars,
    wrap,
    wrap_point,
)
from robocell_cli.simulators.base import Collision
from robocell_cli.solve.result import Result

PHASE_COLOURS: dict[str, str] = {
    "prior_wait": SKY,
    "movement": BLUE,
    "post_wait": ORANGE,
    "complementary_wait": YELLOW,
    "initial_wait": GREY,
}
"""Face colour of each Gantt bar kind."""

PHASE_HATCHES: dict[str, str | None] = {
    "prior_wait": None,
    "movement": None,
    "post_wait": None,
    "complementary_wait": None,
    "initial_wait": "///",
}
"""Hatch of each Gantt bar kind (only the dummy's initial wait has one)."""

_LEGEND_NAMES = {
    "prior_wait": "prior wait (N)",
    "movement": "movement (M)",
    "post_wait": "post-wait (W)",
    "complementary_wait": "complementary wait (W)",
    "initial_wait": "initial wait (cycle start)",
}

_IDLE_HATCH = "xx"
"""Hatch of post- and complementary waits spent in a power-saving idle mode."""

_BAR_HEIGHT = 0.6
_LABEL_FONT_SIZE = 7.0


_LANE_HEIGHT = 0.32
"""Height of one lane of collision tags above the rows, in rows."""

_COLLISIONS_LISTED = 12
"""Collisions the legend describes (the rest are counted)."""


def _char_px(dpi: float) -> float:
    """Width of one character at the label font size, px (an upper estimate)."""
    return 0.62 * _LABEL_FONT_SIZE * dpi / 72.0


def _fits(text: str, width_s: float, px_per_s: float, dpi: float) -> bool:
    """Whether ``text`` at the label font size fits a bar ``width_s`` seconds wide."""
    return width_s * px_per_s >= len(text) * _char_px(dpi) + 4.0


def _without_robot(vertex: str, robot: str) -> str:
    """A vertex's name without its robot's name in front (``Robot 1-s20`` in row
    ``Robot 1`` is ``s20``): the row already says which robot it is."""
    if vertex.startswith(robot) and len(vertex) > len(robot):
        rest = vertex[len(robot) :].lstrip(" -_:/.")
        return rest or vertex
    return vertex


def gantt(result: Result, ax: Axes | None = None) -> Figure:
    """Gantt chart of one cycle of a result's schedule: :func:`gantt_chart` of its graph,
    its schedule, the collisions left in its final simulation
    (:attr:`Result.collisions <robocell_cli.solve.result.Result.collisions>`) and its
    collision resolutions.

    Parameters
    ----------
    result : Result
        A result with a schedule (:func:`robocell_cli.optimise`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (the legend goes right of them); ``None`` (default): a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on: the new one, or the one ``ax`` is on.

    Raises
    ------
    ValueError
        If the result has no schedule to draw.
    """
    graph, schedule = drawable(result)
    return gantt_chart(graph, schedule, result.collisions, result.resolutions, ax=ax)


def gantt_chart(
    graph: CellGraph,
    schedule: Schedule,
    collisions: Sequence[Collision] = (),
    resolutions: Sequence[Resolution] = (),
    *,
    ax: Axes | None = None,
) -> Figure:
    """Gantt chart of one cycle of a schedule.

    One row per robot or entity (cell order, top to bottom).  Every non-empty phase is a
    bar: prior wait (N), movement (M, with the vertex's name, and its chosen position as
    ``NAME@POSITION`` for robots with alternatives, where it fits; without the robot's
    name in front where only that fits), post-wait and
    complementary wait (W; cross-hatched where spent in a power-saving idle mode), and the
    dummy's initial wait (hatched).  Phases are folded into
    ``[0, omega)``: in free-phase cells a bar running past the cycle's end is split and
    continues at 0.  Links are arrows from the tail's event to the head's (for the thesis's
    ``finish_to_start`` link: from the end of the tail's movement, plus its post-wait for a
    robot, to the start of the head's prior wait).

    Parameters
    ----------
    graph : CellGraph
        The cell's graph (rows, links, vertex lookup).
    schedule : Schedule
        The schedule to draw; its robots in the graph's order.
    collisions : sequence of Collision, optional
        Collisions left, e.g. :attr:`robocell_cli.solve.result.Result.collisions`: red
        translucent spans over both robots' rows during ``[start, end]`` (s), each tagged
        ``C1``, ``C2``, ... in lanes above the rows (no two tags overlap) and described
        in the legend (phases and interval; the first 12, the rest counted).
    resolutions : sequence of Resolution, optional
        Resolved collisions (e.g. ``schedule.resolution_objects(graph)`` or
        :attr:`robocell_cli.solve.result.Result.resolutions`): dashed outlines around both
        phases of each (around the parts of them in a fractional cut's windows).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (the legend goes right of them; names are put on the bars that
        are wide enough in these axes); ``None`` (default): a new figure with the legend
        below.

    Returns
    -------
    matplotlib.figure.Figure
        The chart; x axis ``time (s)`` from 0 to the cycle time.  The new figure, or the
        one ``ax`` is on.

    Raises
    ------
    ValueError
        If the cycle time is not positive or the schedule's robots do not match the graph.
    KeyError
        If a collision names a vertex the graph does not have.
    """
    omega = cycle_of(graph, schedule)
    rows = len(graph.robots)
    with style():
        given = ax is not None
        fig, ax = figure_axes(ax, (10.0, 1.9 + 0.55 * rows))
        # the axes' width in pixels: of a new figure about 82 % of it (the rest is margins
        # and the robots' names), of given axes their extent now
        width_px = ax.get_window_extent().width if given else 0.82 * fig.get_figwidth() * fig.dpi
        px_per_s = width_px / omega
        half = _BAR_HEIGHT / 2.0

        any_idle = False
        for r in range(rows):
            for bar in robot_bars(schedule, r):
                kind, name, start, end, idle = bar.kind, bar.vertex, bar.start, bar.end, bar.idle
                pieces = wrap(start, end, omega)
                hatch = _IDLE_HATCH if idle else PHASE_HATCHES[kind]
                any_idle = any_idle or (idle and bool(pieces))
                for k, (x0, x1) in enumerate(pieces):
                    ax.add_patch(
                        Rectangle(
                            (x0, r - half),
                            x1 - x0,
                            _BAR_HEIGHT,
                            facecolor=PHASE_COLOURS[kind],
                            edgecolor="white" if hatch is None else "#555555",
                            hatch=hatch,
                            linewidth=0.6,
                            label=tag("bar", kind, name, k),
                            zorder=2,
                        )
                    )
                if kind == "movement" and pieces:
                    x0, x1 = max(pieces, key=lambda p: p[1] - p[0])
                    # robots with alternatives: the chosen position after the name
                    position = schedule.vertex(name).position
                    short = _without_robot(name, graph.robots[r].name)
                    candidates = [name, short]
                    if position is not None:
                        candidates = [f"{name}@{position}", f"{short}@{position}", *candidates]
                    text = next((c for c in candidates if _fits(c, x1 - x0, px_per_s, fig.dpi)), "")
                    if text:
                        ax.text(
                            (x0 + x1) / 2.0,
                            r,
                            text,
                            ha="center",
                            va="center",
                            fontsize=_LABEL_FONT_SIZE,
                            color="white",
                            label=tag("name", name),
                            zorder=3,
                        )

        for k, link in enumerate(graph.links):
            tail_gv, head_gv = graph.vertices[link.tail], graph.vertices[link.head]
            (t_x, t_end), (h_x, h_end) = link_events(
                link, schedule.vertex(tail_gv.name), schedule.vertex(head_gv.name)
            )
            down = head_gv.robot > tail_gv.robot
            sign = 1.0 if down else -1.0
            ax.add_patch(
                FancyArrowPatch(
                    (wrap_point(t_x, omega, t_end), tail_gv.robot + sign * half),
                    (wrap_point(h_x, omega, h_end), head_gv.robot - sign * half),
                    arrowstyle="-|>",
                    mutation_scale=10.0,
                    color=BLACK,
                    linewidth=1.0,
                    shrinkA=0.0,
                    shrinkB=0.0,
                    label=tag("link", k),
                    zorder=5,
                )
            )

        for k, res in enumerate(resolutions):
            parts = resolution_intervals(graph, schedule, res)
            sides = (("first", res.first, parts[0]), ("second", res.second, parts[1]))
            for side, index, (start, end) in sides:
                row = graph.vertices[index].robot
                for p, (x0, x1) in enumerate(wrap(start, end, omega)):
                    ax.add_patch(
                        Rectangle(
                            (x0, row - half - 0.08),
                            x1 - x0,
                            _BAR_HEIGHT + 0.16,
                            facecolor="none",
                            edgecolor=PURPLE,
                            linestyle="--",
                            linewidth=1.3,
                            label=tag("resolution", k, side, p),
                            zorder=4,
                        )
                    )

        # each collision's span carries a short tag (C1, C2, ...) in a band above the rows,
        # in lanes so that no two tags overlap; the legend below says what each one is
        lane_ends: list[float] = []
        for k, collision in enumerate(collisions):
            involved = (
                graph.vertices[graph.index(collision.first)].robot,
                graph.vertices[graph.index(collision.second)].robot,
            )
            lo, hi = min(involved) - 0.45, max(involved) + 0.45
            pieces = wrap(collision.start, collision.end, omega)
            if not pieces:  # an instant of contact
                x = wrap_point(collision.start, omega, False)
                pieces = [(x, x)]
            for p, (x0, x1) in enumerate(pieces):
                ax.add_patch(
                    Rectangle(
                        (x0, lo),
                        x1 - x0,
                        hi - lo,
                        facecolor=COLLISION,
                        alpha=0.3,
                        edgecolor=COLLISION,
                        linewidth=1.0,
                        label=tag("collision", k, p),
                        zorder=6,
                    )
                )
            x = pieces[0][0]
            text = f"C{k + 1}"
            width_s = (len(text) * _char_px(fig.dpi) + 6.0) / px_per_s
            lane = next((n for n, end in enumerate(lane_ends) if end <= x), len(lane_ends))
            if lane == len(lane_ends):
                lane_ends.append(0.0)
            lane_ends[lane] = x + width_s
            ax.text(
                x,
                -0.5 - (lane + 0.5) * _LANE_HEIGHT,
                text,
                ha="left",
                va="center",
                fontsize=_LABEL_FONT_SIZE,
                color=COLLISION,
                label=tag("collision-label", k),
                zorder=7,
            )

        ax.set_xlim(0.0, omega)
        ax.set_ylim(rows - 0.5, -0.5 - len(lane_ends) * _LANE_HEIGHT)
        ax.set_yticks(
            range(rows),
            [r.name + (" (entity)" if r.kind == "entity" else "") for r in graph.robots],
        )
        ax.set_xlabel("time (s)")
        ax.grid(axis="x", color="#DDDDDD", linewidth=0.6)
        ax.set_axisbelow(True)
        ax.set_title(f"{schedule.cell}: cycle time {omega:.6g} s")

        handles: list[Artist] = [
            Patch(
                facecolor=PHASE_COLOURS[kind],
                edgecolor="#555555",
                hatch=PHASE_HATCHES[kind],
                label=_LEGEND_NAMES[kind],
            )
            for kind in BAR_KINDS
        ]
        if any_idle:
            handles.append(
                Patch(facecolor="white", edgecolor="#555555", hatch=_IDLE_HATCH, label="idle mode")
            )
        if graph.links:
            handles.append(Line2D([], [], color=BLACK, marker=">", markersize=5, label="link"))
        if resolutions:
            handles.append(
                Patch(
                    facecolor="none", edgecolor=PURPLE, linestyle="--", label="resolved collision"
                )
            )
        if collisions:
            handles.append(Patch(facecolor=COLLISION, alpha=0.3, label="collision"))
            shown = collisions[:_COLLISIONS_LISTED]
            handles += [
                Patch(
                    visible=False,
                    label=f"C{k + 1}: {c.pair_label()}, {c.start:.4g}-{c.end:.4g} s",
                )
                for k, c in enumerate(shown)
            ]
            if len(collisions) > len(shown):
                more = len(collisions) - len(shown)
                handles.append(Patch(visible=False, label=f"and {more} more"))
        if given:
            legend_beside(ax, handles)
        else:
            legend_below(fig, handles)
    return fig

"""The look shared by every figure: rcParams, the colour palette and artist tags.

Figures are built and saved under matplotlib's default rcParams plus :data:`STYLE` (DejaVu
Sans, fixed DPI, a fixed SVG hash salt), so the user's matplotlibrc does not change them.
Colours come from the colour-blind-safe Okabe-Ito palette.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import matplotlib as mpl
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.typing import RcKeyType

STYLE: dict[RcKeyType, Any] = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "font.size": 9.0,
    "figure.dpi": 100.0,
    "savefig.dpi": 100.0,
    "savefig.facecolor": "white",
    "savefig.edgecolor": "white",
    "savefig.transparent": False,
    "savefig.bbox": None,
    "svg.hashsalt": "robocell",
    "svg.fonttype": "path",
    "svg.image_inline": True,
    "path.simplify": True,
    "hatch.linewidth": 0.8,
    "axes.grid": False,
}
"""rcParams on top of matplotlib's defaults while a figure is built or saved."""

TAG = "_robocell"
"""Prefix of the labels of tagged artists (see :func:`artist_tag`)."""

# Okabe-Ito palette (Okabe & Ito 2008), safe for the common colour-vision deficiencies.
BLUE = "#0072B2"
SKY = "#56B4E9"
ORANGE = "#E69F00"
YELLOW = "#F0E442"
GREEN = "#009E73"
VERMILLION = "#D55E00"
PURPLE = "#CC79A7"
GREY = "#BBBBBB"
BLACK = "#000000"
ROBOT_COLOURS = (BLUE, ORANGE, GREEN, PURPLE, SKY, VERMILLION, YELLOW, "#777777")
COLLISION = "#FF0000"


@contextmanager
def style() -> Iterator[None]:
    """matplotlib's default rcParams plus :data:`STYLE`, restored on exit."""
    with mpl.rc_context():
        mpl.rcdefaults()
        mpl.rcParams.update(STYLE)
        yield


def tag(*parts: object) -> str:
    return "|".join([TAG, *(str(p) for p in parts)])


def artist_tag(artist: Artist) -> tuple[str, ...] | None:
    """The tag of an artist drawn by this module, or ``None`` for any other artist.

    Tags (fields after the kind are strings):

    - Gantt: ``("bar", KIND, VERTEX, PIECE)`` with KIND in :data:`BAR_KINDS` (VERTEX is
      ``ROBOT:start`` for the initial wait; PIECE counts the pieces of a bar split at the
      cycle's end), ``("name", VERTEX)`` for a name on a movement bar, ``("link", K)``,
      ``("resolution", K, SIDE, PIECE)`` with SIDE ``first``/``second``,
      ``("collision", K, PIECE)`` and ``("collision-label", K)``.
    - Profiles: ``("curve", VERTEX)``, ``("samples", VERTEX)``, ``("cut", VERTEX, K)``,
      ``("chosen", VERTEX)``.
    - Power: ``("power", ROBOT)`` (a stacked area) and ``("power-total",)`` (step line).
    - Pareto: ``("pareto",)`` and ``("pareto-bound",)`` (the proven lower bounds).

    Parameters
    ----------
    artist : matplotlib.artist.Artist
        Any artist.

    Returns
    -------
    tuple of str or None
        The tag's fields after the ``_robocell`` prefix.
    """
    label = artist.get_label()
    if not isinstance(label, str):
        return None
    parts = label.split("|")
    if parts[0] != TAG:
        return None
    return tuple(parts[1:])


def padded(lo: float, hi: float, fraction: float) -> tuple[float, float]:
    span = hi - lo
    pad = fraction * span if span > 0 else max(abs(hi), 1.0) * fraction
    return lo - pad, hi + pad


def legend_below(
    fig: Figure, handles: Sequence[Artist], labels: Sequence[str] | None = None, most: int = 4
) -> Legend:
    """A legend under the axes in as many columns (at most ``most``) as fit the figure's
    width, so that no entry is cut off at its edges (long collision descriptions take
    fewer columns).  Widths are measured with the Agg renderer the figures are saved
    with."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    renderer = canvas.get_renderer()
    width = fig.get_figwidth() * fig.dpi
    texts = list(labels) if labels is not None else [str(h.get_label()) for h in handles]
    columns = max(1, min(most, len(handles)))
    while True:
        legend = fig.legend(
            handles, texts, loc="outside lower center", ncols=columns, frameon=False
        )
        if columns == 1 or legend.get_window_extent(renderer).width <= width:
            return legend
        legend.remove()
        columns -= 1


def root_figure(ax: Axes) -> Figure:
    """The figure an axes is on (the root figure of a subfigure's axes).

    Raises
    ------
    ValueError
        If the axes are on no figure.
    """
    fig = ax.get_figure(root=True)
    if not isinstance(fig, Figure):
        raise ValueError("cannot draw into axes that are on no figure")
    return fig


def figure_axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    """A new figure of ``figsize`` (in, constrained layout) and its one axes, or, given
    ``ax``, the figure it is on and ``ax`` itself.  Call inside :func:`style`."""
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        return fig, fig.add_subplot()
    return root_figure(ax), ax


def legend_beside(
    ax: Axes, handles: Sequence[Artist], labels: Sequence[str] | None = None
) -> Legend:
    """A legend of one column right of the axes, outside them: the legend of a figure
    drawn into axes the caller gave (another plot may be above or below them, so a legend
    below the figure would be shared).  A constrained layout makes room for it."""
    texts = list(labels) if labels is not None else [str(h.get_label()) for h in handles]
    return ax.legend(
        handles,
        texts,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        borderaxespad=0.0,
        fontsize="small",
        frameon=False,
    )

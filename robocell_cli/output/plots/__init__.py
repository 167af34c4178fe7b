"""Figures of cells, schedules and energy: Gantt charts, profiles, power and Pareto fronts.

One module per figure (:mod:`.gantt`, :mod:`.profiles`, :mod:`.power`, :mod:`.pareto`), the
shared look in :mod:`.style` and file output in :mod:`.files`.  No domain rule is computed
here: times come from :mod:`robocell_cli.schedule.timeline`, energies and power from
:mod:`robocell_cli.schedule.energy`.

The figures of a :class:`~robocell_cli.solve.result.Result` take it first and draw from
what it carries (its graph, schedule, energy model, simulation and resolutions; nothing
is recomputed with another model): :func:`gantt` ``(result, ax=None)`` and :func:`power`
``(result, ax=None)`` draw into the axes given, :func:`profiles` ``(result, fig=None)``
(a panel per vertex) into an empty figure given; each returns the figure drawn on.  The
same figures of pieces are :func:`gantt_chart`, :func:`power_chart`, :func:`profile_grid`
and :func:`profile_pages` (a graph, a schedule, vertex energies); :func:`pareto` and
:func:`runs` draw many results' figures (a sweep's points, an experiment's runs).  After
``import robocell_cli as rc`` this package is ``rc.plots`` (docs/api.md, "Plots").

Without axes or a figure given, every function builds a :class:`matplotlib.figure.Figure`
directly, without pyplot, so no backend or global figure manager is involved (PNG output
goes through the Agg canvas, SVG through matplotlib's SVG canvas).  :func:`save` writes a
figure as PNG or SVG, atomically.

Output is deterministic: figures are built and saved under matplotlib's default rcParams
plus a few fixed settings (:data:`STYLE`: DejaVu Sans, fixed DPI, a fixed SVG hash salt), so
the user's matplotlibrc does not change them, and no dates are written into the files.
The same input gives byte-identical SVG and PNG files.

Colours come from the colour-blind-safe Okabe-Ito palette.  Units are SI: time in s,
energy in J, power in W.

The artists that carry data are tagged for programs (and tests) that inspect a figure:
their label is ``_robocell|KIND|...`` (hidden from legends by the leading underscore), see
:func:`artist_tag`.
"""

from robocell_cli.output.plots.files import (
    save,
    schedule_plot_paths,
    write_result_plots,
    write_schedule_plots,
)
from robocell_cli.output.plots.gantt import PHASE_COLOURS, PHASE_HATCHES, gantt, gantt_chart
from robocell_cli.output.plots.pareto import pareto, runs
from robocell_cli.output.plots.power import power, power_chart
from robocell_cli.output.plots.profiles import (
    PANELS_PER_PAGE,
    profile_grid,
    profile_pages,
    profiles,
)
from robocell_cli.output.plots.style import STYLE, artist_tag
from robocell_cli.schedule.energy import PowerCurve, power_curve
from robocell_cli.schedule.timeline import BAR_KINDS

__all__ = [
    "BAR_KINDS",
    "PANELS_PER_PAGE",
    "PHASE_COLOURS",
    "PHASE_HATCHES",
    "STYLE",
    "PowerCurve",
    "artist_tag",
    "gantt",
    "gantt_chart",
    "pareto",
    "power",
    "power_chart",
    "power_curve",
    "profile_grid",
    "profile_pages",
    "profiles",
    "runs",
    "save",
    "schedule_plot_paths",
    "write_result_plots",
    "write_schedule_plots",
]

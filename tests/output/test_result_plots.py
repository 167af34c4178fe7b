"""Figures of a Result (issue 23, item 3): ``plots.gantt(result, ax=None)``,
``plots.power(result, ax=None)``, ``plots.profiles(result, fig=None)`` draw from what the
result carries, into the axes (or empty figure) given, and return the figure drawn on."""

from __future__ import annotations

import dataclasses
import io
import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

import robocell_cli as rc
from robocell_cli.output import plots
from tests.conftest import ROOT, example
from tests.output.test_plots import step_integral, tagged
from tests.test_api import IN_CODE

REL = 1e-9
"""Relative tolerance of drawn energies and powers against values derived by hand: the
solvers' optimum lies on a bound of the duration, so only rounding separates them."""


@pytest.fixture(scope="module", autouse=True)
def _agg() -> None:
    """pyplot without a display, as a library user's script on a server would run it."""
    plt.switch_backend("Agg")


@pytest.fixture(scope="module")
def tiny() -> rc.Result:
    """docs/api.md's cell built in code, at a 6 s cycle: one robot, one movement of
    E(d) = 100 + 400/d J on [2, 4] s, waiting at 50 W before and after.

    By hand: the cycle's energy 100 + 400/d + 50 (6 - d) J falls with d (its derivative
    -400/d**2 - 50 < 0), so the movement takes d = 4 s (E(4) = 200 J, 50 W on average)
    and the robot waits 2 s at 50 W: 50 W over the whole cycle, 300 J.
    """
    cell = rc.cell_from_dict(IN_CODE)
    return rc.optimise(cell, rc.OptimiseOptions(cycle=6.0))


@pytest.fixture(scope="module")
def fig21() -> rc.Result:
    """figure-2-1 at its time optimum lengthened by 15 % (13.8 s), collision zone resolved."""
    return rc.optimise(rc.load_cell(example("figure-2-1")), rc.OptimiseOptions(relax=15))


def test_plots_is_exported_as_rc_plots() -> None:
    assert rc.plots is plots
    assert "plots" in rc.__all__


def test_gantt_and_power_draw_into_the_axes_given(fig21: rc.Result) -> None:
    """The brief's example: two axes of one pyplot figure; nothing else is created."""
    assert fig21.schedule is not None and fig21.graph is not None
    fig, (a, b) = plt.subplots(2, figsize=(10, 8), layout="constrained")
    try:
        before = plt.get_fignums()
        assert rc.plots.gantt(fig21, ax=a) is fig
        assert rc.plots.power(fig21, ax=b) is fig
        assert plt.get_fignums() == before  # no new figure
        assert fig.axes == [a, b]
        # the Gantt on a, the power on b, neither on the other
        movements = {t[1] for t, _ in tagged(a, "bar") if t[0] == "movement"}
        assert movements == {v.name for rs in fig21.schedule.robots for v in rs.vertices}
        assert tagged(b, "bar") == [] and tagged(a, "power-total") == []
        assert len(tagged(a, "resolution")) == 2 * len(fig21.resolutions) > 0
        assert a.get_xlim() == b.get_xlim() == (0.0, fig21.schedule.cycle_time)
        assert a.get_title() == f"figure-2-1: cycle time {fig21.schedule.cycle_time:.6g} s"
        assert b.get_ylabel() == "power (W)"
        # each has its own legend beside its axes, none below the figure
        assert a.get_legend() is not None and b.get_legend() is not None
        assert fig.legends == []
        # the power's total equals the sum of the robots' areas on every interval, and
        # its integral is the evaluated energy of the result's own energy model
        (((), total),) = tagged(b, "power-total")
        areas = [area for _, area in tagged(b, "power")]
        assert len(areas) == len(fig21.schedule.robots)
        assert fig21.energy_model is not None
        curve = plots.power_curve(fig21.graph, fig21.schedule, fig21.energy_model.vertices)
        stacked = np.sum(np.array(list(curve.robots.values())), axis=0)
        drawn = np.asarray(total.get_ydata(), dtype=float)[:-1]
        assert np.allclose(drawn, stacked, rtol=1e-12)
        x = np.asarray(total.get_xdata(), dtype=float)
        assert x[0] == 0.0 and x[-1] == fig21.schedule.cycle_time
        assert fig21.energy.evaluated is not None
        assert step_integral(total) == pytest.approx(fig21.energy.evaluated, rel=REL)
        fig.savefig(io.BytesIO(), format="png")  # draws without error
    finally:
        plt.close(fig)


def test_without_axes_a_new_figure_is_returned(fig21: rc.Result) -> None:
    before = plt.get_fignums()
    gantt = rc.plots.gantt(fig21)
    power = rc.plots.power(fig21)
    assert plt.get_fignums() == before  # built without pyplot
    for fig in (gantt, power):
        assert isinstance(fig, Figure) and len(fig.axes) == 1 and len(fig.legends) == 1
    # the same drawing as the chart of the pieces the result carries
    assert fig21.graph is not None and fig21.schedule is not None
    assert fig21.energy_model is not None
    pieces = plots.gantt_chart(fig21.graph, fig21.schedule, fig21.collisions, fig21.resolutions)
    labels = sorted(str(p.get_label()) for p in gantt.axes[0].patches)
    assert labels == sorted(str(p.get_label()) for p in pieces.axes[0].patches)
    chart = plots.power_chart(fig21.graph, fig21.schedule, fig21.energy_model.vertices)
    (((), mine),) = tagged(power.axes[0], "power-total")
    (((), theirs),) = tagged(chart.axes[0], "power-total")
    assert np.array_equal(mine.get_ydata(), theirs.get_ydata())


def test_power_and_gantt_of_a_cell_worked_by_hand(tiny: rc.Result) -> None:
    """50 W over the whole 6 s cycle (300 J), the movement's bar 4 s wide (see ``tiny``)."""
    assert tiny.schedule is not None
    assert tiny.schedule.vertex("move").movement == pytest.approx(4.0, rel=REL)
    fig = plt.figure()
    try:
        a, b = fig.subplots(2)
        rc.plots.gantt(tiny, ax=a)
        rc.plots.power(tiny, ax=b)
        (((), total),) = tagged(b, "power-total")
        assert np.asarray(total.get_ydata(), dtype=float) == pytest.approx(50.0, rel=REL)
        x = np.asarray(total.get_xdata(), dtype=float)
        assert x[0] == 0.0 and x[-1] == pytest.approx(6.0, rel=REL)
        assert step_integral(total) == pytest.approx(300.0, rel=REL)
        bars = [r for t, r in tagged(a, "bar") if t[:2] == ("movement", "move")]
        assert bars and all(isinstance(r, Rectangle) for r in bars)
        assert sum(r.get_width() for r in bars) == pytest.approx(4.0, rel=REL)
    finally:
        plt.close(fig)


def test_profiles_take_an_empty_figure_not_axes(fig21: rc.Result) -> None:
    assert fig21.energy_model is not None
    vertices = fig21.energy_model.vertices
    own = rc.plots.profiles(fig21)
    assert len(own.axes) == len(vertices)
    chosen = {t[0] for ax in own.axes for t, _ in tagged(ax, "chosen")}
    assert chosen == {ve.name for ve in vertices.values()}
    fig = plt.figure(figsize=(12, 8))
    try:
        assert rc.plots.profiles(fig21, fig=fig) is fig
        assert len(fig.axes) == len(vertices) and len(fig.legends) == 1
        with pytest.raises(ValueError, match=r"has \d+ axes already"):
            rc.plots.profiles(fig21, fig=fig)
        with pytest.raises(ValueError, match=r"take an empty figure \(fig=\.\.\.\), not Axes"):
            rc.plots.profiles(fig21, fig.axes[0])  # type: ignore[arg-type]
    finally:
        plt.close(fig)


def test_a_result_without_schedule_or_energy_data_is_refused(fig21: rc.Result) -> None:
    empty = rc.Result("energy", fig21.solve, None, None)
    for draw in (rc.plots.gantt, rc.plots.power, rc.plots.profiles):
        with pytest.raises(ValueError, match="no schedule to draw"):
            draw(empty)
    timeless = dataclasses.replace(fig21, energy_model=None)
    assert isinstance(rc.plots.gantt(timeless), Figure)  # a Gantt needs no energies
    with pytest.raises(ValueError, match="no energy data to draw its power"):
        rc.plots.power(timeless)
    with pytest.raises(ValueError, match="no energy data to draw its profiles"):
        rc.plots.profiles(timeless)


def test_pareto_draws_into_the_axes_given() -> None:
    fig, ax = plt.subplots()
    try:
        other = ax.plot([0.0], [0.0])[0]  # a line of the caller's first
        bounds = [(12.0, 57000.0)]
        assert rc.plots.pareto([(14.0, 54000.0), (12.0, 58000.0)], bounds=bounds, ax=ax) is fig
        ((_, line),) = tagged(ax, "pareto")
        assert list(line.get_xdata()) == [12.0, 14.0]
        legend = ax.get_legend()
        assert legend is not None and other not in legend.legend_handles
        texts = [t.get_text() for t in legend.get_texts()]
        assert texts == ["best energy found", "proven lower bound of the energy"]
    finally:
        plt.close(fig)


def test_the_plots_example_of_the_api_docs_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """docs/api.md, "Plots": the listing runs as printed (in a scratch directory, the cell
    from the checkout) and writes its two files."""
    text = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    section = text.split("\n## Plots\n", 1)[1]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match is not None
    code = match.group(1).replace('"cells/', f'"{ROOT / "cells"}/')
    monkeypatch.chdir(tmp_path)
    before = plt.get_fignums()
    try:
        exec(compile(code, "docs/api.md", "exec"), {"__name__": "__docs__"})
    finally:
        for num in set(plt.get_fignums()) - set(before):
            plt.close(num)
    assert (tmp_path / "figure-2-1.png").read_bytes().startswith(b"\x89PNG")
    assert b"<svg" in (tmp_path / "gantt.svg").read_bytes()

"""Figures: structure of the Gantt chart, profiles, power and Pareto plots, and saving."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import matplotlib.image as mpimg
import numpy as np
import pytest
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Rectangle

from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import VertexEnergy, measured_energy
from robocell_cli.output import plots
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.energy import total_energy as schedule_energy
from robocell_cli.simulators.base import Collision
from robocell_cli.solve.optimise import optimise_energy, optimise_time
from tests.conftest import example

TOL = 1e-9


# --------------------------------------------------------------------------------------------
# Fixtures and helpers
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fig21() -> CellGraph:
    return build_graph(load_cell(example("figure-2-1")))


@pytest.fixture(scope="module")
def energies(fig21: CellGraph) -> dict[int, VertexEnergy]:
    return measured_energy(fig21)


@pytest.fixture(scope="module")
def energy_schedule(fig21: CellGraph) -> Schedule:
    """Figure 2.1 at 14 s with its collision zone resolved."""
    out = optimise_energy(fig21, 14.0, fig21.collision_zones)
    assert out.schedule is not None
    return out.schedule


@pytest.fixture(scope="module")
def fast_schedule(fig21: CellGraph) -> Schedule:
    """Figure 2.1's time optimum without cuts: 10 s, B2 and C2 collide on [7, 9] s."""
    out = optimise_time(fig21)
    assert out.schedule is not None
    return out.schedule


@pytest.fixture(scope="module")
def turntable() -> tuple[CellGraph, Schedule]:
    """A cell with an entity, three links and samples, at 110 % of its time optimum."""
    graph = build_graph(load_cell(example("turntable-handover")))
    fastest = optimise_time(graph, graph.collision_zones)
    assert fastest.cycle_time is not None
    out = optimise_energy(graph, fastest.cycle_time * 1.1, graph.collision_zones)
    assert out.schedule is not None
    return graph, out.schedule


def _artists(where: Figure | Axes) -> Iterator[Artist]:
    """The patches, lines, texts and collections of every axes of a figure, or of one axes."""
    for ax in where.axes if isinstance(where, Figure) else [where]:
        yield from ax.patches
        yield from ax.lines
        yield from ax.texts
        yield from ax.collections


def tagged(where: Figure | Axes, kind: str) -> list[tuple[tuple[str, ...], Any]]:
    """(tag fields after the kind, artist) of every artist tagged ``kind`` (of a figure or
    of one of its axes)."""
    out = []
    for artist in _artists(where):
        tag = plots.artist_tag(artist)
        if tag is not None and tag[0] == kind:
            out.append((tag[1:], artist))
    return out


def extent(rect: Rectangle) -> tuple[float, float]:
    return rect.get_x(), rect.get_x() + rect.get_width()


def expected_bars(schedule: Schedule) -> dict[tuple[str, str], tuple[float, float, int]]:
    """(kind, vertex) -> (start, end, row) of every non-empty phase, unwrapped."""
    out = {}
    for row, rs in enumerate(schedule.robots):
        if rs.initial_wait > 0:
            span = (rs.cycle_start, rs.cycle_start + rs.initial_wait)
            out["initial_wait", rs.name + ":start"] = (*span, row)
        for v in rs.vertices:
            m_end = v.start + v.movement
            phases = {
                "prior_wait": (v.start - v.prior_wait, v.start),
                "movement": (v.start, m_end),
                "post_wait": (m_end, m_end + v.post_wait),
                "complementary_wait": (
                    m_end + v.post_wait,
                    m_end + v.post_wait + v.complementary_wait,
                ),
            }
            for kind, (a, b) in phases.items():
                if b - a > TOL:
                    out[kind, v.name] = (a, b, row)
    return out


def shifted(schedule: Schedule, by: float) -> Schedule:
    """The schedule with every time moved ``by`` s later (a free-phase cycle)."""
    out = schedule.to_dict()
    for rs in out["robots"]:
        rs["cycle_start"] += by
        for v in rs["vertices"]:
            v["start"] += by
    return Schedule.from_dict(out)


def idle_cell() -> Cell:
    """One robot, a 2 s movement of 100 J, 500 W waiting, a 100 W brakes mode (>= 3 s)."""
    return Cell.model_validate(
        {
            "name": "idle",
            "robots": [
                {
                    "name": "R",
                    "vertices": [
                        {
                            "name": "v",
                            "movement": {"min": 2.0, "max": 2.0},
                            "energy_profile": {0: 100.0},
                            "wait_power": {"before": 500.0, "after": 500.0},
                        }
                    ],
                    "idle_modes": [{"name": "brakes", "min_idle": 3.0, "power": 100.0}],
                }
            ],
        }
    )


def total_line(fig: Figure) -> Line2D:
    (((), line),) = tagged(fig, "power-total")
    assert isinstance(line, Line2D)
    return line


def step_integral(line: Line2D) -> float:
    x = np.asarray(line.get_xdata(), dtype=float)
    y = np.asarray(line.get_ydata(), dtype=float)
    return float(np.sum(y[:-1] * np.diff(x)))


# --------------------------------------------------------------------------------------------
# Gantt
# --------------------------------------------------------------------------------------------


def test_gantt_one_bar_per_nonzero_phase_at_its_interval(
    fig21: CellGraph, energy_schedule: Schedule
) -> None:
    fig = plots.gantt_chart(fig21, energy_schedule)
    bars = tagged(fig, "bar")
    expected = expected_bars(energy_schedule)
    assert Counter(t[0] for t, _ in bars) == Counter(kind for kind, _ in expected)
    assert {(t[0], t[1]) for t, _ in bars} == set(expected)
    for (kind, name, piece), rect in bars:
        assert piece == "0"  # an anchored schedule inside [0, omega] splits nothing
        start, end, row = expected[kind, name]
        x0, x1 = extent(rect)
        assert x0 == pytest.approx(start, abs=TOL) and x1 == pytest.approx(end, abs=TOL)
        assert rect.get_y() + rect.get_height() / 2 == pytest.approx(row)
        assert rect.get_facecolor()[:3] == pytest.approx(
            Rectangle((0, 0), 1, 1, facecolor=plots.PHASE_COLOURS[kind]).get_facecolor()[:3]
        )


def test_gantt_labels_drop_the_robot_name_where_only_that_fits(tmp_path: Path) -> None:
    """Issue 27: Bukata-style names (``Robot 0-s7`` in row ``Robot 0``) do not fit the
    1-s bars of a 24-s cycle (34 px for 10-11 characters of 6 px), so no bar was labelled;
    now every bar is, as ``s1`` .. ``s24`` (the row names the robot)."""
    from robocell_cli.solve.optimise import optimise_time

    names = [f"Robot 0-s{k}" for k in range(1, 25)]
    vertices = "".join(
        f"      - name: {n}\n        movement: {{min: 1.0, max: 1.0}}\n" for n in names
    )
    path = tmp_path / "long-names.yaml"
    path.write_text(f"name: long-names\nrobots:\n  - name: Robot 0\n    vertices:\n{vertices}")
    graph = build_graph(load_cell(path))
    out = optimise_time(graph)
    assert out.schedule is not None and out.schedule.cycle_time == pytest.approx(24.0)
    fig = plots.gantt_chart(graph, out.schedule)
    shown = {fields[0]: text.get_text() for fields, text in tagged(fig, "name")}
    assert shown == {n: n.removeprefix("Robot 0-") for n in names}
    from robocell_cli.output.plots.gantt import _without_robot

    assert _without_robot("B1", "B") == "1" and _without_robot("A1", "Robot 0") == "A1"
    assert _without_robot("Robot 0", "Robot 0") == "Robot 0"


def test_gantt_axes_title_legend_and_names(fig21: CellGraph, energy_schedule: Schedule) -> None:
    fig = plots.gantt_chart(fig21, energy_schedule)
    (ax,) = fig.axes
    assert ax.get_xlabel() == "time (s)"
    assert ax.get_xlim() == pytest.approx((0.0, 14.0))
    assert "figure-2-1" in ax.get_title() and "14" in ax.get_title()
    assert [t.get_text() for t in ax.get_yticklabels()] == ["A", "B", "C"]
    legend_texts = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"movement (M)", "prior wait (N)", "initial wait (cycle start)", "link"} <= legend_texts
    # every movement is at least 3 s long: wide enough for its name
    names = {t[0] for t, _ in tagged(fig, "name")}
    assert names == {v.name for r in energy_schedule.robots for v in r.vertices}


def test_gantt_link_arrows(
    fig21: CellGraph, energy_schedule: Schedule, turntable: tuple[CellGraph, Schedule]
) -> None:
    for graph, schedule in ((fig21, energy_schedule), turntable):
        arrows = tagged(plots.gantt_chart(graph, schedule), "link")
        assert len(arrows) == len(graph.links) > 0
        assert all(isinstance(a, FancyArrowPatch) for _, a in arrows)
        assert sorted(t[0] for t, _ in arrows) == [str(k) for k in range(len(graph.links))]


def test_gantt_entity_rows(turntable: tuple[CellGraph, Schedule]) -> None:
    graph, schedule = turntable
    fig = plots.gantt_chart(graph, schedule)
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels == ["loader", "table (entity)", "welder"]
    assert len(tagged(fig, "bar")) == len(expected_bars(schedule))


def test_gantt_collision_spans(fig21: CellGraph, fast_schedule: Schedule) -> None:
    assert tagged(plots.gantt_chart(fig21, fast_schedule), "collision") == []
    collision = Collision("B2", "M", "C2", "M", 7.0, 9.0)
    fig = plots.gantt_chart(fig21, fast_schedule, [collision])
    ((tag, span),) = tagged(fig, "collision")
    assert tag == ("0", "0")
    assert extent(span) == pytest.approx((7.0, 9.0), abs=TOL)
    # over the rows of B (1) and C (2)
    assert span.get_y() < 0.7 and span.get_y() + span.get_height() > 2.3
    assert span.get_facecolor()[0] == pytest.approx(1.0) and span.get_alpha() == 0.3
    ((_, label),) = tagged(fig, "collision-label")
    assert label.get_text() == "C1"
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"collision", "C1: B2:M x C2:M, 7-9 s"} <= legend


def test_gantt_collision_tags_never_overlap_each_other_or_the_title() -> None:
    """Issue 27: body-welding at full speed has six collisions, four of them starting
    within 0.4 s of each other (11.5-11.9 s); drawn, no two tags overlap, none reaches the
    title, each is inside the axes, and the legend describes all six."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    import robocell_cli as rc

    run = rc.simulate(load_cell(example("body-welding")))
    collisions = run.result.collisions
    assert len(collisions) == 6
    fig = plots.gantt_chart(build_graph(run.cell), run.schedule, collisions)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    tags = [t.get_window_extent(renderer) for _, t in tagged(fig, "collision-label")]
    assert len(tags) == 6
    (ax,) = fig.axes
    title = ax.title.get_window_extent(renderer)
    inside = ax.get_window_extent(renderer)
    for n, box in enumerate(tags):
        assert not box.overlaps(title)
        assert inside.x0 <= box.x0 and box.x1 <= inside.x1 + 1.0
        assert inside.y0 <= box.y0 and box.y1 <= inside.y1
        for other in tags[n + 1 :]:
            assert not box.overlaps(other)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert sum(text.startswith("C") and ": " in text for text in legend) == 6


def test_gantt_collision_across_cycle_end_is_split(
    fig21: CellGraph, fast_schedule: Schedule
) -> None:
    fig = plots.gantt_chart(fig21, fast_schedule, [Collision("B2", "M", "C2", "M", 9.0, 11.0)])
    spans = sorted(extent(s) for _, s in tagged(fig, "collision"))
    assert spans == [pytest.approx((0.0, 1.0)), pytest.approx((9.0, 10.0))]


def test_gantt_resolutions_outline_both_phases(fig21: CellGraph, energy_schedule: Schedule) -> None:
    resolutions = energy_schedule.resolution_objects(fig21)
    assert len(resolutions) == 1
    fig = plots.gantt_chart(fig21, energy_schedule, resolutions=resolutions)
    outlines = {t[1]: r for t, r in tagged(fig, "resolution")}
    assert set(outlines) == {"first", "second"}
    res = resolutions[0]
    for side, index, phase in (
        ("first", res.first, res.first_phase),
        ("second", res.second, res.second_phase),
    ):
        interval = energy_schedule.phase_interval(fig21, index, phase)
        assert extent(outlines[side]) == pytest.approx(interval, abs=TOL)
        assert outlines[side].get_linestyle() == "--"
        assert not outlines[side].get_fill() or outlines[side].get_facecolor()[3] == 0
    assert "resolved collision" in {t.get_text() for t in fig.legends[0].get_texts()}


def test_gantt_free_phase_bars_wrap_into_the_cycle(
    fig21: CellGraph, energy_schedule: Schedule
) -> None:
    """Everything 5 s later: phases past 14 s continue at 0, lengths unchanged."""
    omega = energy_schedule.cycle_time
    moved = shifted(energy_schedule, 5.0)
    bars = tagged(plots.gantt_chart(fig21, moved), "bar")
    pieces: dict[tuple[str, str], list[tuple[float, float]]] = {}
    for (kind, name, _), rect in bars:
        x0, x1 = extent(rect)
        assert -TOL <= x0 <= x1 <= omega + TOL
        pieces.setdefault((kind, name), []).append((x0, x1))
    expected = expected_bars(moved)
    assert set(pieces) == set(expected)
    for key, (start, end, _) in expected.items():
        assert sum(b - a for a, b in pieces[key]) == pytest.approx(end - start, abs=TOL)
        folded = sorted(pieces[key])
        assert folded[-1][0] == pytest.approx(start % omega, abs=TOL)
        crosses = end > omega + TOL and start < omega
        assert len(folded) == (2 if crosses else 1)
    # B2 moves on [12.69, 15.84] s: [12.69, 14] and [0, 1.84]; C2 on [15.84, 19]: [1.84, 5]
    b2 = energy_schedule.vertex("B2")
    assert sorted(pieces["movement", "B2"]) == [
        pytest.approx((0.0, b2.start + b2.movement + 5.0 - omega), abs=TOL),
        pytest.approx((b2.start + 5.0, omega), abs=TOL),
    ]
    c2 = energy_schedule.vertex("C2")
    assert pieces["movement", "C2"] == [pytest.approx((c2.start + 5.0 - omega, 5.0), abs=TOL)]


def test_gantt_initial_wait_is_hatched(turntable: tuple[CellGraph, Schedule]) -> None:
    graph, schedule = turntable
    waits = tagged(plots.gantt_chart(graph, schedule), "bar")
    initial = [r for t, r in waits if t[0] == "initial_wait"]
    assert [r.get_hatch() for r in initial] == ["///", "///"]  # table and welder
    assert all(r.get_hatch() is None for t, r in waits if t[0] != "initial_wait")


def test_gantt_rejects_mismatched_schedule(fig21: CellGraph, energy_schedule: Schedule) -> None:
    broken = replace(energy_schedule, robots=energy_schedule.robots[:-1])
    with pytest.raises(ValueError, match="robots"):
        plots.gantt_chart(fig21, broken)


# --------------------------------------------------------------------------------------------
# Profiles
# --------------------------------------------------------------------------------------------


def test_profiles_panels_cuts_and_chosen(
    fig21: CellGraph, energies: dict[int, VertexEnergy], energy_schedule: Schedule
) -> None:
    fig = plots.profile_grid(energies, fig21, energy_schedule)
    assert len(fig.axes) == len(energies) == 5
    for ax in fig.axes:
        assert ax.get_xlabel() == "duration (s)" and ax.get_ylabel() == "energy (J)"
    curves = {t[0]: line for t, line in tagged(fig, "curve")}
    assert set(curves) == {ve.name for ve in energies.values()}
    cuts = Counter(t[0] for t, _ in tagged(fig, "cut"))
    chosen = {t[0]: line for t, line in tagged(fig, "chosen")}
    for ve in energies.values():
        lo, hi = ve.profile.domain
        x = np.asarray(curves[ve.name].get_xdata(), dtype=float)
        assert (x[0], x[-1]) == pytest.approx((lo, hi))
        assert cuts[ve.name] == len(ve.cuts)
        dm = energy_schedule.vertex(ve.name).movement
        assert list(chosen[ve.name].get_xdata()) == pytest.approx([dm])
        assert list(chosen[ve.name].get_ydata()) == pytest.approx([ve.profile(dm)])
    assert tagged(fig, "samples") == []  # the cell has polynomials, no samples


def test_profiles_draw_the_chosen_path_and_the_others_faintly() -> None:
    """Issue 27: on assembly-free-order the schedule takes S1 via ``S2-S1`` and S2 via
    ``S3-S2``, not their first paths; each panel's curve is the chosen path's profile (its
    points lie on it), the chosen marker sits on that curve, and the two other paths are
    drawn faintly."""
    import robocell_cli as rc

    result = rc.optimise(load_cell(example("assembly-free-order")))
    assert result.schedule is not None and result.graph is not None
    energies = result.energy_model.vertices
    fig = plots.profile_grid(energies, result.graph, result.schedule)
    curves = {name: line for (name,), line in tagged(fig, "curve")}
    marks = {name: line for (name,), line in tagged(fig, "chosen")}
    others = Counter(fields[0] for fields, _ in tagged(fig, "other-path"))
    chosen_not_first = 0
    for ve in energies.values():
        sv = result.schedule.vertex(ve.name)
        if sv.path is None:
            continue  # a vertex of a robot without alternatives: its one movement
        (path,) = [p for p in ve.paths if p.label == sv.path]
        chosen_not_first += path is not ve.paths[0]
        x = np.asarray(curves[ve.name].get_xdata(), dtype=float)
        y = np.asarray(curves[ve.name].get_ydata(), dtype=float)
        assert np.allclose(y, path.profile(x), rtol=1e-12)
        assert (x[0], x[-1]) == pytest.approx(path.profile.domain)
        (mx,), (my,) = marks[ve.name].get_xdata(), marks[ve.name].get_ydata()
        assert mx == pytest.approx(sv.movement) and my == pytest.approx(path.profile(mx))
        assert others[ve.name] == len(ve.paths) - 1
    assert chosen_not_first == 2  # S1 and S2; S3 and A-stand take their first paths


def test_profiles_come_in_pages_of_readable_size(tmp_path: Path) -> None:
    """Issue 27: a cell of 3 robots and 30 vertices is two pages of at most 24 panels (six
    rows of four, 12 x 15 in), titled ``page k of 2``, written as NAME.profiles-1.png and
    NAME.profiles-2.png; a small cell stays one NAME.profiles.png."""
    robots = "".join(
        f"  - name: R{r}\n    vertices:\n"
        + "".join(
            f"      - name: R{r}v{k}\n        movement: {{min: 1.0, max: 3.0}}\n"
            "        energy_profile: {-1: 500.0, 0: 100.0, 1: 50.0}\n"
            "        wait_power: {before: 400.0, after: 400.0}\n"
            for k in range(10)
        )
        for r in range(3)
    )
    path = tmp_path / "thirty.yaml"
    path.write_text(f"name: thirty\nrobots:\n{robots}")
    graph = build_graph(load_cell(path))
    energies = measured_energy(graph)
    out = optimise_energy(graph, 30.0, ())
    assert out.schedule is not None
    pages = plots.profile_pages(energies, graph, out.schedule)
    assert [len(tagged(fig, "curve")) for fig in pages] == [24, 6]
    assert [fig.get_suptitle() for fig in pages] == [
        "thirty: movement energy profiles, page 1 of 2",
        "thirty: movement energy profiles, page 2 of 2",
    ]
    assert all(fig.get_figheight() <= 15.0 and fig.get_figwidth() <= 12.0 for fig in pages)
    written = plots.write_schedule_plots(tmp_path / "t.png", graph, out.schedule, energies)
    assert [p.name for p in written] == [
        "t.png",
        "t.profiles-1.png",
        "t.profiles-2.png",
        "t.power.png",
    ]
    small = plots.write_schedule_plots(tmp_path / "f.png", *_fig21_plot_inputs())
    assert [p.name for p in small] == ["f.png", "f.profiles.png", "f.power.png"]


def _fig21_plot_inputs() -> tuple[CellGraph, Schedule, dict[int, VertexEnergy]]:
    graph = build_graph(load_cell(example("figure-2-1")))
    out = optimise_energy(graph, 14.0, graph.collision_zones)
    assert out.schedule is not None
    return graph, out.schedule, measured_energy(graph)


def test_profiles_samples(
    fig21: CellGraph, energies: dict[int, VertexEnergy], turntable: tuple[CellGraph, Schedule]
) -> None:
    given = {"B1": [(1.0, 5600.0), (2.0, 3500.0), (3.0, 3100.0)]}
    fig = plots.profile_grid(energies, fig21, samples=given)
    ((tag, line),) = tagged(fig, "samples")
    assert tag == ("B1",)
    assert list(line.get_xdata()) == [1.0, 2.0, 3.0]
    assert list(line.get_ydata()) == [5600.0, 3500.0, 3100.0]
    assert tagged(fig, "chosen") == []
    # by default the cell's own samples
    graph, schedule = turntable
    fig = plots.profile_grid(measured_energy(graph), graph, schedule)
    sampled = {t[0] for t, _ in tagged(fig, "samples")}
    cell_sampled = {
        v.name for r in graph.cell.robots for v in r.vertices if v.samples and v.samples[0].energy
    }
    assert sampled == cell_sampled and sampled


def test_profiles_needs_energies(fig21: CellGraph) -> None:
    with pytest.raises(ValueError, match="no vertex energies"):
        plots.profile_grid({}, fig21)


# --------------------------------------------------------------------------------------------
# Power
# --------------------------------------------------------------------------------------------


def test_power_integral_is_the_schedule_energy(
    fig21: CellGraph,
    energies: dict[int, VertexEnergy],
    energy_schedule: Schedule,
    fast_schedule: Schedule,
) -> None:
    for schedule in (energy_schedule, fast_schedule):
        total = schedule_energy(schedule)
        assert total is not None
        fig = plots.power_chart(fig21, schedule, energies)
        assert step_integral(total_line(fig)) == pytest.approx(total, rel=1e-9)
        curve = plots.power_curve(fig21, schedule, energies)
        assert curve.times[0] == 0.0 and curve.times[-1] == schedule.cycle_time
        for rs in schedule.robots:
            assert curve.energy(rs.name) == pytest.approx(rs.energy, rel=1e-9)
        (ax,) = fig.axes
        assert ax.get_xlabel() == "time (s)" and ax.get_ylabel() == "power (W)"
        assert len(tagged(fig, "power")) == len(schedule.robots)


def test_power_phases(
    fig21: CellGraph, energies: dict[int, VertexEnergy], energy_schedule: Schedule
) -> None:
    """Robot A: E(dm)/dm during A1's movement, then P_W (520 W) to the cycle's end."""
    curve = plots.power_curve(fig21, energy_schedule, energies)
    a1 = energy_schedule.vertex("A1")
    mid = np.searchsorted(curve.times, a1.movement / 2) - 1
    ve = energies[fig21.index("A1")]
    assert curve.robots["A"][mid] == pytest.approx(ve.profile(a1.movement) / a1.movement)
    assert curve.robots["A"][-1] == pytest.approx(520.0)
    assert np.sum(np.array(list(curve.robots.values())), axis=0) == pytest.approx(curve.total)


def test_power_total_has_no_sliver_where_phases_meet_up_to_float_noise() -> None:
    """Issue 27: figure-2-1 at +15 % (cycle 13.8 s) has a robot whose last phase ends at
    13.799999999999997 s, 3e-15 s before the cycle's end; that sliver was an interval of
    its own on which the drawn total dipped by 520 W (the robot's P_W), a spike that no
    stacked area shows.  Breakpoints within the time tolerance are one instant, the drawn
    total equals the sum of the areas on every interval, and the integral is unchanged
    (rel 1e-9)."""
    import robocell_cli as rc
    from robocell_cli.schedule.timeline import time_tolerance

    result = rc.optimise(load_cell(example("figure-2-1")), rc.OptimiseOptions(relax=15))
    assert result.schedule is not None and result.graph is not None
    energies = result.energy_model.vertices
    curve = plots.power_curve(result.graph, result.schedule, energies)
    assert np.min(np.diff(curve.times)) > time_tolerance(result.schedule.cycle_time)
    assert curve.times[-1] == result.schedule.cycle_time
    stacked = np.sum(np.array(list(curve.robots.values())), axis=0)
    assert np.array_equal(stacked, curve.total)
    fig = plots.power_chart(result.graph, result.schedule, energies)
    line = total_line(fig)
    drawn = np.asarray(line.get_ydata(), dtype=float)[:-1]
    assert np.allclose(drawn, stacked, rtol=1e-12)
    assert step_integral(line) == pytest.approx(result.energy.evaluated, rel=1e-9)


def test_power_free_phase_and_initial_wait(
    fig21: CellGraph,
    energies: dict[int, VertexEnergy],
    energy_schedule: Schedule,
    turntable: tuple[CellGraph, Schedule],
) -> None:
    moved = shifted(energy_schedule, 5.0)
    curve = plots.power_curve(fig21, moved, energies)
    assert curve.energy() == pytest.approx(schedule_energy(energy_schedule), rel=1e-9)
    graph, schedule = turntable  # table and welder start with an initial wait
    assert any(r.initial_wait > 0 for r in schedule.robots)
    fig = plots.power_chart(graph, schedule, measured_energy(graph))
    assert step_integral(total_line(fig)) == pytest.approx(schedule_energy(schedule), rel=1e-9)


def test_power_idle_mode() -> None:
    graph = build_graph(idle_cell())
    out = optimise_energy(graph, 6.0)
    assert out.schedule is not None and out.schedule.vertex("v").idle_mode == "brakes"
    energy = measured_energy(graph)
    fig = plots.power_chart(graph, out.schedule, energy)
    assert step_integral(total_line(fig)) == pytest.approx(100.0 + 4 * 100.0, rel=1e-9)
    chart = plots.gantt_chart(graph, out.schedule)
    hatches = {t[0]: r.get_hatch() for t, r in tagged(chart, "bar")}
    assert "xx" in {hatches.get("post_wait"), hatches.get("complementary_wait")}


def test_power_needs_every_vertex_energy(
    fig21: CellGraph, energies: dict[int, VertexEnergy], energy_schedule: Schedule
) -> None:
    partial = {i: ve for i, ve in energies.items() if ve.name != "B2"}
    with pytest.raises(ValueError, match="B2"):
        plots.power_chart(fig21, energy_schedule, partial)


# --------------------------------------------------------------------------------------------
# Pareto
# --------------------------------------------------------------------------------------------


def test_pareto() -> None:
    fig = plots.pareto([(14.0, 54000.0), (12.0, 58000.0), (16.0, 52000.0)])
    ((_, line),) = tagged(fig, "pareto")
    assert list(line.get_xdata()) == [12.0, 14.0, 16.0]
    assert list(line.get_ydata()) == [58000.0, 54000.0, 52000.0]
    assert line.get_marker() == "o" and line.get_linestyle() == "-"
    (ax,) = fig.axes
    assert ax.get_xlabel() == "cycle time (s)" and ax.get_ylabel() == "energy (J)"
    with pytest.raises(ValueError, match="finite"):
        plots.pareto([(1.0, float("nan"))])


def test_pareto_names_the_cell_and_the_energy() -> None:
    """Issue 27: the title names the cell and which energy is plotted, so does the y axis."""
    fig = plots.pareto([(12.0, 58000.0)], cell="figure-2-1", energy="simulated energy")
    (ax,) = fig.axes
    assert ax.get_title() == "figure-2-1: simulated energy per cycle against cycle time"
    assert ax.get_ylabel() == "simulated energy (J)"


def test_runs_one_panel_per_cell_markers_not_joined_coinciding_labels_merged() -> None:
    """An experiment's runs: a panel per cell titled with its name, one unjoined marker per
    run, and runs at the same point (turntable-handover's T and full speed, 1 J apart at
    the same cycle time) under one label."""
    cells = {
        "figure-2-1": [("full_speed", 10.0, 62100.0), ("T", 12.0, 65240.0), ("E1", 12.0, 58300.0)],
        "turntable-handover": [
            ("full_speed", 23.3, 60390.0),
            ("T", 23.3, 60391.0),
            ("E1", 23.3, 58610.0),
            ("E1_relaxed", 26.8, 57650.0),
        ],
    }
    fig = plots.runs(cells, energy="simulated energy")
    assert [ax.get_title() for ax in fig.axes] == list(cells)
    markers = tagged(fig, "run")
    assert len(markers) == 7
    assert all(line.get_linestyle() == "None" or len(line.get_xdata()) == 1 for _, line in markers)
    labels = {t.get_text() for ax in fig.axes for t in ax.texts}
    assert labels == {"full_speed", "T", "E1", "full_speed, T", "E1_relaxed"}
    assert fig.get_suptitle() == "simulated energy of every run against its cycle time"
    with pytest.raises(ValueError, match="no runs"):
        plots.runs({"empty": []})


# --------------------------------------------------------------------------------------------
# Saving
# --------------------------------------------------------------------------------------------


def test_save_png_decodes_at_the_figure_size(
    tmp_path: Path, fig21: CellGraph, energy_schedule: Schedule
) -> None:
    fig = plots.gantt_chart(fig21, energy_schedule)
    path = tmp_path / "sub" / "gantt.png"
    plots.save(fig, path)
    image = mpimg.imread(path)
    width, height = fig.get_size_inches() * plots.STYLE["savefig.dpi"]
    assert image.shape[:2] == (round(height), round(width))
    assert image.std() > 0  # not blank
    assert [p.name for p in path.parent.iterdir()] == ["gantt.png"]  # no temporary left


def test_save_svg_is_xml_and_deterministic(
    tmp_path: Path, fig21: CellGraph, energy_schedule: Schedule
) -> None:
    collisions = [Collision("B2", "M", "C2", "M", 7.0, 9.0)]
    resolutions = energy_schedule.resolution_objects(fig21)
    outputs = []
    for k in range(2):
        path = tmp_path / f"gantt{k}.SVG"
        plots.save(plots.gantt_chart(fig21, energy_schedule, collisions, resolutions), path)
        outputs.append(path.read_bytes())
    assert outputs[0] == outputs[1]
    root = ET.fromstring(outputs[0])
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert b"<dc:date>" not in outputs[0]
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    plots.save(plots.pareto([(1.0, 2.0), (2.0, 1.0)]), a)
    plots.save(plots.pareto([(1.0, 2.0), (2.0, 1.0)]), b)
    assert a.read_bytes() == b.read_bytes()


def test_save_rejects_other_extensions(tmp_path: Path) -> None:
    fig = plots.pareto([(1.0, 2.0)])
    for name in ("plot.pdf", "plot", "plot.png.txt"):
        with pytest.raises(ValueError, match=r"\.png, \.svg"):
            plots.save(fig, tmp_path / name)
    assert list(tmp_path.iterdir()) == []


def test_pareto_draws_the_proven_bounds_dashed_and_says_which_is_which() -> None:
    """An anytime sweep's bounds: a dashed line under the energies, both in the legend."""
    fig = plots.pareto(
        [(12.0, 58000.0), (14.0, 54000.0)],
        energy="MILP energy",
        bounds=[(14.0, 53500.0), (12.0, 57000.0)],
    )
    ((_, line),) = tagged(fig, "pareto-bound")
    assert list(line.get_xdata()) == [12.0, 14.0]
    assert list(line.get_ydata()) == [57000.0, 53500.0]
    assert line.get_linestyle() == "--"
    (ax,) = fig.axes
    legend = ax.get_legend()
    assert legend is not None
    assert [t.get_text() for t in legend.get_texts()] == [
        "best MILP energy found",
        "proven lower bound of the MILP energy",
    ]
    assert plots.pareto([(12.0, 58000.0)]).axes[0].get_legend() is None  # exact: no legend


def test_a_legend_of_many_collisions_fits_the_figure() -> None:
    """A generated 12-robot cell (300 zones) at full speed has 13 collisions whose
    descriptions are too long for four legend columns in a 10-inch figure (the first
    and last columns were cut off at its edges): the legend takes as many columns as fit,
    and lies within the saved figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    import robocell_cli as rc
    from benchmarks.generate import make_cell

    cell = rc.cell_from_dict(make_cell(12, 25, 24, 300, 1))
    run = rc.simulate(cell)
    assert len(run.result.collisions) == 13
    fig = plots.gantt_chart(build_graph(run.cell), run.schedule, run.result.collisions)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    (legend,) = fig.legends
    box = legend.get_window_extent(canvas.get_renderer())
    assert box.x0 >= 0.0 and box.x1 <= fig.get_figwidth() * fig.dpi
    texts = [t.get_text() for t in legend.get_texts()]
    assert sum(t.startswith("C") and ": " in t for t in texts) == 12 and "and 1 more" in texts


def test_a_result_is_drawn_from_what_it_carries(tmp_path: Path) -> None:
    """Issue 23, item 3: ``write_result_plots(path, result)`` draws the loop's and the
    anytime solve's results alike (Gantt, the profiles it optimised with, power), and
    refuses a result without a schedule."""
    import robocell_cli as rc

    cell = rc.load_cell(example("figure-2-1"))
    for method in ("loop", "anytime"):
        result = rc.optimise(cell, rc.OptimiseOptions(method=method, relax=10.0))
        written = plots.write_result_plots(tmp_path / f"{method}.png", result)
        assert [p.name for p in written] == [
            f"{method}.png",
            f"{method}.profiles.png",
            f"{method}.power.png",
        ]
        assert all(p.read_bytes().startswith(b"\x89PNG") for p in written)
    empty = rc.Result("energy", result.solve, None, None)
    with pytest.raises(ValueError, match="no schedule to draw"):
        plots.write_result_plots(tmp_path / "none.png", empty)

"""The anytime protocol of the experiment (issue 27): energy runs as anytime solves, with
their bound and gap, checked against the exact protocol on figure-2-1."""

from __future__ import annotations

import pytest

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.errors import OptionsError
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.optimise import optimise_energy
from robocell_cli.solve.options import OptimiseOptions
from robocell_cli.studies.experiment import (
    ANYTIME_COLUMNS,
    TABLE_COLUMNS,
    BoundedRun,
    ExperimentOptions,
    ExperimentResult,
    Run,
    run_experiment,
    table_columns,
    tables,
)
from tests.conftest import example

ANYTIME = OptimiseOptions(method="anytime", time_limit=30.0)
"""Each run's limit: far above what figure-2-1 needs to prove its optima (under 1 s)."""


def test_anytime_protocol_proves_the_exact_optima() -> None:
    """figure-2-1 (every collision a declared zone): the anytime protocol derives the exact
    protocol's T (12 s, the same schedule and energy) and proves the energies the exact
    loop finds at 12 s and 13.8 s (relative 1e-6, the solvers' gap), each bound equal to
    its energy; a second method, the direct energy MILP with every zone, agrees."""
    cell = load_cell(example("figure-2-1"))
    exact = run_experiment(cell, ReplaySimulator(), relax=15.0)
    anytime = run_experiment(cell, ReplaySimulator(), relax=15.0, options=ANYTIME)
    assert anytime.method == "anytime" and exact.method == "loop"
    assert anytime.cycle_basis == "time optimum 12 s"
    assert anytime.baseline["used"] == "fastest-earliest"
    for label in ("full_speed", "T"):
        assert anytime.runs[label].cycle_time == pytest.approx(
            exact.runs[label].cycle_time, rel=1e-6
        )
        assert anytime.energy(label) == pytest.approx(exact.energy(label), rel=1e-6)
    graph = build_graph(cell)
    for label in ("E1", "E1_relaxed"):
        run, reference = anytime.runs[label], exact.runs[label]
        assert isinstance(run, BoundedRun) and not isinstance(reference, BoundedRun)
        assert run.status == "proven optimal" and run.solved == "anytime, proven optimal"
        assert run.cycle_time == pytest.approx(reference.cycle_time, rel=1e-6)
        assert run.milp_energy is not None and reference.milp_energy is not None
        assert run.milp_energy == pytest.approx(reference.milp_energy, rel=1e-6)
        assert run.bound is not None and run.bound <= run.milp_energy * (1 + 1e-9)
        assert run.bound == pytest.approx(run.milp_energy, rel=1e-6)
        assert run.gap_pct is not None and run.gap_pct < 1e-4
        assert run.collisions == 0
        assert run.cycle_time is not None
        direct = optimise_energy(graph, run.cycle_time, graph.collision_zones)
        assert run.milp_energy == pytest.approx(direct.energy.milp, rel=1e-6)
    assert "E2" not in anytime.runs


def test_anytime_tables_and_json_carry_bound_and_gap() -> None:
    """The anytime rows have every column of :func:`table_columns` ("anytime"), the bound
    in the table's unit; the exact protocol's JSON keeps its keys (no method, no bounds)."""
    cell = load_cell(example("figure-2-1"))
    anytime = run_experiment(cell, ReplaySimulator(), options=ANYTIME)
    columns = table_columns("anytime")
    rows = tables(anytime)
    for key, table in rows.items():
        for row in table:
            assert tuple(row) == columns[key]
    (first,) = rows["5.1"]
    e1 = anytime.runs["E1"]
    assert isinstance(e1, BoundedRun) and e1.bound is not None
    assert first["T+E1_bound_kJ"] == pytest.approx(e1.bound / 1000, rel=1e-12)
    assert first["T+E1_solved"] == "anytime, proven optimal"
    assert first["cycle_basis"] == "time optimum 12 s"
    (relaxed,) = rows["5.4"]
    assert relaxed["bound_J"] == anytime.runs["E1_relaxed"].bound  # type: ignore[attr-defined]
    doc = anytime.to_dict()
    assert doc["method"] == "anytime" and doc["cycle_time_basis"] == "time optimum 12 s"
    assert doc["runs"]["E1"]["bound"] == e1.bound
    assert doc["runs"]["E1"]["gap_pct"] == e1.gap_pct
    assert doc["runs"]["E1"]["solved"] == "anytime, proven optimal"
    exact = run_experiment(cell, ReplaySimulator()).to_dict()
    assert "method" not in exact and "cycle_time_basis" not in exact
    assert "bound" not in exact["runs"]["E1"]
    assert table_columns("loop") == TABLE_COLUMNS
    assert set(ANYTIME_COLUMNS) == set(TABLE_COLUMNS)


def test_anytime_protocol_at_a_given_cycle_time() -> None:
    """``cycle=13.2``: T is the fastest schedule at 13.2 s (not a time optimum, so said),
    and the energy runs are at 13.2 s and 15 % longer, each the direct energy MILP's
    optimum there; the cell's own cycle time is named as such."""
    cell = load_cell(example("figure-2-1")).model_copy(update={"cycle_time": 13.2})
    result = run_experiment(cell, ReplaySimulator(), options=ANYTIME, cycle=13.2)
    assert result.cycle_basis == "given, 13.2 s (the cell's cycle time)"
    assert result.runs["T"].label == "fastest schedule at the cycle time given"
    assert result.runs["T"].cycle_time == 13.2
    assert "not a time optimum" in result.baseline["why"]
    graph = build_graph(cell)
    for label, cycle in (("E1", 13.2), ("E1_relaxed", 13.2 * 1.15)):
        run = result.runs[label]
        assert run.cycle_time == pytest.approx(cycle, rel=1e-12)
        direct = optimise_energy(graph, cycle, graph.collision_zones)
        assert run.milp_energy == pytest.approx(direct.energy.milp, rel=1e-6)
    other = run_experiment(cell, ReplaySimulator(), options=ANYTIME, cycle=14.0)
    assert other.cycle_basis == "given, 14 s"


def test_no_schedule_at_the_cycle_time_given_is_a_note() -> None:
    """Below the time optimum (12 s) there is no T: a note, no energy runs."""
    cell = load_cell(example("figure-2-1"))
    result = run_experiment(cell, ReplaySimulator(), options=ANYTIME, cycle=8.0)
    assert set(result.runs) == {"full_speed"}
    assert any("no schedule at the cycle time given: infeasible" in n for n in result.notes)


def test_options_that_do_not_combine_are_refused() -> None:
    """Each refusal names the option (exit 2 in the CLI), none is ignored."""
    cases = [
        (dict(cycle=12.0), "cycle applies to the anytime protocol only"),
        (dict(optimise=ANYTIME, estimator=True), "energy measured\\+estimator"),
        (dict(optimise=ANYTIME, baseline="solver-first"), "baseline solver-first"),
        (dict(optimise=ANYTIME, cycle=0.0), "cycle must be a positive number"),
        (dict(relax=-1.0), "relax must be a non-negative"),
        (dict(baseline="latest"), "baseline must be one of"),
    ]
    for kwargs, message in cases:
        with pytest.raises(OptionsError, match=message):
            ExperimentOptions(**kwargs)  # type: ignore[arg-type]
    with pytest.raises(OptionsError, match="needs a time_limit"):
        ExperimentOptions(optimise=OptimiseOptions(method="anytime", time_limit=None))
    cell = load_cell(example("figure-2-1"))
    with pytest.raises(OptionsError, match="energy"):
        run_experiment(cell, ReplaySimulator(), estimator=True, options=ANYTIME)
    assert ExperimentOptions(optimise=ANYTIME, cycle=12.0).anytime


def test_a_run_without_a_proven_optimum_is_labelled_with_its_gap() -> None:
    """``solved`` and the plot's labels: an anytime run is never shown as optimal unless
    proven; exact runs keep their bare labels."""
    common = dict(cycle_time=60.0, collisions=0, iterations=1, solve_seconds=40.0)
    stopped = BoundedRun(
        "E1", status="time limit", milp_energy=61252.0, simulated_energy=61300.0,
        bound=61092.7, gap_pct=0.26, **common,  # type: ignore[arg-type]
    )  # fmt: skip
    proven = BoundedRun(
        "E1_relaxed", status="proven optimal", milp_energy=60000.0, simulated_energy=60010.0,
        bound=60000.0, gap_pct=0.0, **common,  # type: ignore[arg-type]
    )  # fmt: skip
    unbounded = BoundedRun("E1", status="time limit", milp_energy=1.0, simulated_energy=1.0,
                           **common)  # type: ignore[arg-type]  # fmt: skip
    empty = BoundedRun("E1", status="no schedule", milp_energy=None, simulated_energy=None,
                       **common)  # type: ignore[arg-type]  # fmt: skip
    assert stopped.solved == "anytime, gap 0.26 %"
    assert proven.solved == "anytime, proven optimal"
    assert unbounded.solved == "anytime, no bound"
    assert empty.solved == "anytime, no schedule"
    t = Run("time optimum", 60.0, "collision-free", None, 70000.0, 0, 1, 1.0)
    result = ExperimentResult(
        "cell", 15.0, runs={"T": t, "E1": stopped, "E1_relaxed": proven, "E2": empty}
    )
    assert result.plot_points() == [
        ("T", 60.0, 70000.0),
        ("E1\n(anytime, gap 0.26 %)", 60.0, 61300.0),
        ("E1_relaxed\n(anytime, proven optimal)", 60.0, 60010.0),
    ]


def test_runs_picture_of_one_cell_names_it_and_keeps_labels_apart() -> None:
    """The 12-robot runs of docs/plots.md (values of the run that drew it): the title
    names the cell and the energy, the axes their units, and no two labels overlap or
    leave the axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from robocell_cli.output import plots

    common = dict(collisions=0, iterations=1, solve_seconds=40.0)
    runs: dict[str, Run] = {
        "full_speed": Run("full speed", 50.40, "optimal", 105230.0, 105230.0, **common),  # type: ignore[arg-type]
        "T": Run("fastest", 66.05, "feasible", None, 115030.0, **common),  # type: ignore[arg-type]
        "E1": BoundedRun("E1", 66.05, "time limit", 61234.0, 61250.0, **common,  # type: ignore[arg-type]
                         bound=61073.0, gap_pct=0.26),
        "E1_relaxed": BoundedRun("E1_relaxed", 75.96, "time limit", 64460.0, 64483.0,
                                 **common, bound=64351.0, gap_pct=0.171),  # type: ignore[arg-type]
    }  # fmt: skip
    result = ExperimentResult("generated-R12-3", 15.0, runs=runs, method="anytime")
    fig = plots.runs({result.cell: result.plot_points()}, energy="simulated energy")
    assert fig.get_suptitle() == (
        "generated-R12-3: simulated energy of every run against its cycle time"
    )
    (ax,) = fig.axes
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("cycle time (s)", "simulated energy (J)")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    texts = {t.get_text(): t.get_window_extent(renderer) for t in ax.texts}
    assert set(texts) == {
        "full_speed", "T", "E1\n(anytime, gap 0.26 %)", "E1_relaxed\n(anytime, gap 0.171 %)"
    }  # fmt: skip
    inside = ax.get_window_extent(renderer)
    boxes = list(texts.values())
    for n, box in enumerate(boxes):
        assert inside.x0 <= box.x0 and box.x1 <= inside.x1
        assert inside.y0 <= box.y0 and box.y1 <= inside.y1
        for other in boxes[n + 1 :]:
            assert not box.overlaps(other)

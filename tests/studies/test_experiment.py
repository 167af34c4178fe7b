"""The chapter-5 protocol, its tables, and the Pareto sweep."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.cli.app import app
from robocell_cli.schedule.model import Schedule
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.optimise import optimise_energy, optimise_time
from robocell_cli.studies.experiment import run_experiment, tables
from robocell_cli.studies.pareto import pareto, pareto_anytime
from tests.conftest import example


def test_protocol_on_figure_2_1() -> None:
    cell = load_cell(example("figure-2-1"))
    result = run_experiment(cell, ReplaySimulator(), relax=15.0)
    # time optimum 12 s (hand derivation in tests/milp/test_time.py)
    assert result.runs["T"].cycle_time == pytest.approx(12.0, abs=1e-6)
    # baseline: full speed, collisions ignored: omega = 10 s
    assert result.runs["full_speed"].cycle_time == pytest.approx(10.0, abs=1e-6)
    # E1 equals a direct energy optimisation at 12 s with the zone resolved (second method)
    g = build_graph(cell)
    direct = optimise_energy(g, 12.0, g.collision_zones)
    assert result.runs["E1"].milp_energy == pytest.approx(direct.energy.milp, rel=1e-6)
    assert result.runs["E1_relaxed"].cycle_time == pytest.approx(12.0 * 1.15, rel=1e-12)
    t, e1 = result.energy("T"), result.energy("E1")
    assert t is not None and e1 is not None
    row = tables(result)["5.1"][0]
    assert row["decrease_E1_pct"] == pytest.approx(100 * (t - e1) / t, rel=1e-12)
    assert result.energy("E1_relaxed") < e1  # type: ignore[operator]
    assert "E2" not in result.runs  # no estimator given


def test_pareto_is_energy_optimal_per_cycle() -> None:
    cell = load_cell(example("figure-2-1"))
    points = pareto(cell, ReplaySimulator(), steps=3, relax=20.0)
    assert [p.cycle_time for p in points] == pytest.approx([12.0, 13.2, 14.4])
    g = build_graph(cell)
    for p in points:
        direct = optimise_energy(g, p.cycle_time, g.collision_zones)
        assert p.milp_energy == pytest.approx(direct.energy.milp, rel=1e-6)


def test_experiment_cli_writes_tables(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["experiment", str(example("figure-2-1")), "--out-dir", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    doc = json.loads((tmp_path / "experiment.json").read_text())
    assert doc[0]["cell"] == "figure-2-1"
    with (tmp_path / "table-5-1.csv").open() as f:
        (row,) = list(csv.DictReader(f))
    assert float(row["cycle_time_s"]) == pytest.approx(12.0)
    assert "Table 5.4" in (tmp_path / "tables.md").read_text()
    bad = CliRunner().invoke(app, ["pareto", str(example("figure-2-1")), "--steps", "1"])
    assert bad.exit_code == 2


def _movement_total(schedule: Schedule) -> float:
    """Sum of every vertex's movement duration, s."""
    return sum(v.movement for robot in schedule.robots for v in robot.vertices)


def test_baseline_choice_reports_which_time_optimum_is_t() -> None:
    """T as the thesis takes it: any time-optimal schedule, reported which one.

    On body-welding the solver's first time-optimal schedule differs from the
    fastest-earliest one (measured: 111.71 kJ against 114.56 kJ simulated at 24.8 s).
    Independent checks: both have T's cycle time; the fastest-earliest one has movements
    no longer in total than the solver-first one (its second solve minimises that sum);
    the energy runs, which use only T's cycle time, are identical.
    """
    cell = load_cell(example("body-welding"))
    default = run_experiment(cell, ReplaySimulator(), relax=15.0)
    first = run_experiment(cell, ReplaySimulator(), relax=15.0, baseline="solver-first")
    assert default.baseline["requested"] == default.baseline["used"] == "fastest-earliest"
    assert first.baseline["requested"] == first.baseline["used"] == "solver-first"
    assert "collision-free" in first.baseline["why"]
    assert first.to_dict()["T_baseline"] == first.baseline
    t_default, t_first = default.runs["T"], first.runs["T"]
    assert t_first.cycle_time == pytest.approx(t_default.cycle_time, abs=1e-6)
    assert t_first.collisions == 0
    assert t_first.simulated_energy != pytest.approx(t_default.simulated_energy, rel=1e-3)
    for label in ("E1", "E1_relaxed"):
        assert first.runs[label].simulated_energy == pytest.approx(
            default.runs[label].simulated_energy, rel=1e-9
        )
    # the sum of movement durations: the fastest-earliest schedule minimises it
    g = build_graph(cell)
    fe = optimise_time(g, g.collision_zones)
    sf = optimise_time(g, g.collision_zones, fastest_movements=False)
    assert fe.schedule is not None and sf.schedule is not None
    assert fe.cycle_time == pytest.approx(sf.cycle_time, abs=1e-6)
    assert _movement_total(fe.schedule) <= _movement_total(sf.schedule) + 1e-6
    # the table's decrease is against the chosen T
    row = tables(first)["5.1"][0]
    e1 = first.energy("E1")
    assert row["T_kJ"] == pytest.approx(t_first.simulated_energy / 1000, rel=1e-12)  # type: ignore[operator]
    assert row["decrease_E1_pct"] == pytest.approx(
        100 * (t_first.simulated_energy - e1) / t_first.simulated_energy,
        rel=1e-12,  # type: ignore[operator]
    )


def test_unknown_baseline_is_refused() -> None:
    cell = load_cell(example("figure-2-1"))
    with pytest.raises(ValueError, match="baseline must be one of"):
        run_experiment(cell, ReplaySimulator(), baseline="latest")  # type: ignore[arg-type]
    bad = CliRunner().invoke(
        app,
        ["experiment", str(example("figure-2-1")), "--baseline", "latest"],
        env={"COLUMNS": "300"},
    )
    assert bad.exit_code == 2
    text = " ".join(bad.output.split())
    assert "'latest' is not one of 'fastest-earliest', 'solver-first'" in text
    energy = CliRunner().invoke(
        app,
        ["experiment", str(example("figure-2-1")), "--energy", "estimator"],
        env={"COLUMNS": "300"},
    )
    assert energy.exit_code == 2
    assert "is not one of 'measured', 'measured+estimator'" in " ".join(energy.output.split())


def test_pareto_from_a_given_cycle_skips_the_time_optimum() -> None:
    """``cycle=13.2`` starts the sweep there: the points are 13.2 s and 10 % longer, each
    the energy optimum the direct energy MILP finds at it (relative 1e-6, the gap)."""
    cell = load_cell(example("figure-2-1"))
    points = pareto(cell, ReplaySimulator(), steps=2, relax=10.0, cycle=13.2)
    assert [p.cycle_time for p in points] == pytest.approx([13.2, 14.52], rel=1e-12)
    g = build_graph(cell)
    for p in points:
        direct = optimise_energy(g, p.cycle_time, g.collision_zones)
        assert p.milp_energy == pytest.approx(direct.energy.milp, rel=1e-6)


def test_pareto_anytime_proves_the_exact_sweep() -> None:
    """figure-2-1 (every collision a declared zone): the anytime sweep derives the same
    time optimum as the exact sweep (12 s; tests/solve/test_cycle_basis.py) and at each cycle time
    proves the energy the exact sweep finds (relative 1e-6, both solvers' gap), its bound
    equal to it; every schedule passes the checker against all zones."""
    import robocell_cli as rc

    cell = load_cell(example("figure-2-1"))
    exact = pareto(cell, ReplaySimulator(), steps=3, relax=20.0)
    sweep = pareto_anytime(
        cell, ReplaySimulator(), steps=3, relax=20.0, options=rc.AnytimeOptions(time_limit=30)
    )
    # time optima of two solves: within the solvers' feasibility tolerance (1e-6)
    assert sweep.start == pytest.approx(12.0, rel=1e-6)
    assert [p.cycle_time for p in sweep.points] == pytest.approx(
        [p.cycle_time for p in exact], rel=1e-6
    )
    for point, reference, run in zip(sweep.points, exact, sweep.runs, strict=True):
        assert point.status == "proven optimal"
        assert reference.milp_energy is not None and point.milp_energy is not None
        assert point.milp_energy == pytest.approx(reference.milp_energy, rel=1e-6)
        assert point.bound == pytest.approx(point.milp_energy, rel=1e-6)
        assert point.collisions == 0
        schedule = run.result.schedule
        assert schedule is not None and rc.check(cell, schedule, all_zones=True).ok


def test_pareto_anytime_reports_a_cycle_without_schedule() -> None:
    """Below the time optimum (12 s) no schedule exists: the point says so, the sweep goes
    on to the next cycle time (12.1 s, feasible)."""
    import robocell_cli as rc

    cell = load_cell(example("figure-2-1"))
    sweep = pareto_anytime(
        cell,
        ReplaySimulator(),
        steps=2,
        relax=100 * (12.1 / 11.0 - 1),
        options=rc.AnytimeOptions(time_limit=30),
        cycle=11.0,
    )
    first, second = sweep.points
    assert first.status == "infeasible" and first.milp_energy is None
    assert "no schedule exists at cycle time 11 s" in first.failure
    assert second.cycle_time == pytest.approx(12.1, rel=1e-12)
    assert second.milp_energy is not None and second.status == "proven optimal"


def test_pareto_anytime_refuses_a_short_sweep() -> None:
    from robocell_cli.errors import OptionsError

    cell = load_cell(example("figure-2-1"))
    with pytest.raises(OptionsError, match="steps"):
        pareto_anytime(cell, ReplaySimulator(), steps=1)

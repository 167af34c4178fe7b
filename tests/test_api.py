"""The public Python API (robocell_cli): options, results, errors, energy data, start-up."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import FrozenInstanceError, replace
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import robocell_cli as rc
from robocell_cli import api
from robocell_cli.cli.app import app
from robocell_cli.errors import EXIT_BAD_INPUT, EXIT_FAILED
from robocell_cli.simulators.physics import PhysicsSimulator
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.options import choose_energy_source
from robocell_cli.studies.batch import Job, run_job
from tests.conftest import example

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("ortools", "matplotlib", "sklearn", "dask", "distributed", "scipy")
"""Top-level packages that start-up must not import (solvers, plots, learning, clusters)."""
BATCH = ("robocell_cli.studies.batch", "multiprocessing", "concurrent.futures")
"""The batch machinery."""


def _modules_after(code: str) -> set[str]:
    """``sys.modules`` of a fresh interpreter after running ``code``."""
    script = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, check=True
    )
    return set(json.loads(proc.stdout.strip().splitlines()[-1]))


def _loaded_heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if m.split(".")[0] in HEAVY or any(m == b for b in BATCH))


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["--version"], ["validate", "cells/figure-2-1.yaml"]],
    ids=["help", "version", "validate"],
)
def test_cli_start_up_imports_nothing_heavy(argv: list[str]) -> None:
    code = (
        "import contextlib, io, sys\n"
        f"sys.argv = ['robocell', *{argv!r}]\n"
        "from robocell_cli.cli.app import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        "        main()\n"
        "    except SystemExit as exc:\n"
        "        assert exc.code in (0, None), exc.code\n"
    )
    assert _loaded_heavy(_modules_after(code)) == []


def test_importing_the_api_imports_nothing_heavy() -> None:
    modules = _modules_after("import robocell_cli as rc\nrc.OptimiseOptions(relax=15)")
    assert _loaded_heavy(modules) == []
    # names are loaded on first use only
    assert "robocell_cli.api" not in modules and "robocell_cli.solve.loop" not in modules


def test_every_exported_name_resolves() -> None:
    for name in rc.__all__:
        assert getattr(rc, name) is not None, name
    assert rc.__version__ == "0.1.0"
    assert rc.simulators.available() == sorted(rc.simulators.available())
    assert issubclass(rc.InputError, rc.RobocellError)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        rc.nothing  # noqa: B018


# -- options ------------------------------------------------------------------------------


def test_options_are_keyword_only_frozen_with_defaults() -> None:
    options = rc.OptimiseOptions()
    assert (options.objective, options.cycle, options.relax) == ("energy", None, None)
    assert (options.time_limit, options.gap, options.threads) == (60.0, 1e-6, 1)
    assert (options.cuts, options.max_iterations, options.energy) == ("lazy", 25, "auto")
    with pytest.raises(TypeError):
        rc.OptimiseOptions("time")  # type: ignore[misc]
    with pytest.raises(FrozenInstanceError):
        options.relax = 5.0  # type: ignore[misc]
    assert replace(options, relax=5.0).relax == 5.0


@pytest.mark.parametrize(
    ("kwargs", "message", "names"),
    [
        ({"objective": "cost"}, "objective must be energy or time, got 'cost'", ("objective",)),
        ({"cycle": 10.0, "relax": 5.0}, "give cycle or relax, not both", ("cycle", "relax")),
        ({"cycle": -1.0}, "cycle must be a positive number of seconds, got -1.0", ("cycle",)),
        ({"relax": float("nan")}, "relax must be a non-negative percentage", ("relax",)),
        ({"objective": "time", "relax": 5.0}, "apply to objective energy only", ("cycle",)),
        ({"time_limit": 0.0}, "time_limit must be positive, got 0.0", ("time_limit",)),
        ({"gap": 1.0}, "gap must be in [0, 1), got 1.0", ("gap",)),
        ({"threads": 0}, "threads must be at least 1", ("threads",)),
        ({"solver": "cplex"}, "unknown solver 'cplex'; choose one of", ()),
        ({"cuts": "some"}, "cuts must be lazy or all", ("cuts",)),
        ({"max_iterations": 0}, "max_iterations must be at least 1", ("max_iterations",)),
        ({"energy": "guess"}, "energy must be auto, measured or estimator", ("energy",)),
    ],
)
def test_options_name_the_bad_option(
    kwargs: dict[str, Any], message: str, names: tuple[str, ...]
) -> None:
    with pytest.raises(rc.OptionsError) as caught:
        rc.OptimiseOptions(**kwargs)
    assert message in str(caught.value)
    assert set(names) <= set(caught.value.names)
    # the CLI shows the same message with its flags
    rendered = caught.value.render({n: "--" + n.replace("_", "-") for n in caught.value.names})
    assert all(f"--{n.replace('_', '-')}" in rendered for n in names)


def test_cli_reports_options_errors_with_flags() -> None:
    result = CliRunner().invoke(
        app, ["optimise", str(example("figure-2-1")), "--max-iterations", "0"]
    )
    assert result.exit_code == EXIT_BAD_INPUT
    assert "error: --max-iterations must be at least 1, got 0" in result.stderr


# -- results ------------------------------------------------------------------------------


def _without_times(doc: Any) -> Any:
    if isinstance(doc, dict):
        return {k: _without_times(v) for k, v in doc.items() if k != "solve_seconds"}
    if isinstance(doc, list):
        return [_without_times(v) for v in doc]
    return doc


def test_result_to_dict_is_the_cli_document() -> None:
    cell = rc.load_cell(example("figure-2-1"))
    result = rc.optimise(cell, rc.OptimiseOptions(relax=15))
    assert result.status is rc.SolveStatus.OPTIMAL
    assert result.stop_reason is rc.StopReason.COLLISION_FREE and result.ok
    assert result.schedule is not None and result.check is not None and result.check.ok
    assert result.iterations and all(isinstance(i, rc.Iteration) for i in result.iterations)
    assert result.energy_model is not None and result.energy_model.source == "measured"
    cli = CliRunner().invoke(
        app, ["optimise", str(example("figure-2-1")), "--relax", "15", "--json"]
    )
    assert cli.exit_code == 0, cli.output
    assert _without_times(json.loads(cli.stdout)) == _without_times(result.to_dict())


def test_check_is_independent_of_how_the_schedule_was_found() -> None:
    cell = rc.load_cell(example("figure-2-1"))
    result = rc.optimise(cell)
    assert result.schedule is not None and result.energy.evaluated is not None
    report = rc.check(cell, result.schedule)
    assert report.ok and report.energy == pytest.approx(result.energy.evaluated, rel=1e-9)
    # a schedule read back from its JSON checks the same
    again = rc.Schedule.from_dict(json.loads(result.schedule.to_json()))
    assert rc.check(cell, again, all_zones=True).ok


IN_CODE = {
    "name": "in-code",
    "robots": [
        {
            "name": "R",
            "vertices": [
                {
                    "name": "move",
                    "movement": {"min": 2.0, "max": 4.0},
                    "energy_profile": {"0": 100.0, "-1": 400.0},
                    "wait_power": {"before": 50.0, "after": 50.0},
                }
            ],
        }
    ],
}
"""docs/api.md's cell built in code: one robot, one movement in [2, 4] s of
E(d) = 100 + 400/d J, waits at 50 W."""


def test_a_cell_built_in_code() -> None:
    """One robot, one movement in [2, 4] s of E(d) = 100 + 400/d J, waits 50 W: at a 6 s cycle
    the energy optimum is the slowest movement, 100 + 400/4 + 50 * 2 = 300 J (by hand)."""
    cell = rc.cell_from_dict(IN_CODE)
    result = rc.optimise(cell, rc.OptimiseOptions(cycle=6.0))
    assert result.ok and result.energy.evaluated == pytest.approx(300.0, abs=1e-3)
    with pytest.raises(rc.InputError, match=r"<cell>: robots\[0\]\.vertices\[0\]\.movement"):
        rc.cell_from_dict(
            {
                "name": "x",
                "robots": [
                    {"name": "R", "vertices": [{"name": "v", "movement": {"min": 3, "max": 1}}]}
                ],
            }
        )


def test_errors_know_their_exit_codes() -> None:
    assert rc.InputError.exit_code == rc.OptionsError.exit_code == EXIT_BAD_INPUT
    assert rc.EnergyDataError.exit_code == rc.BackendError.exit_code == EXIT_BAD_INPUT
    assert rc.SimulatorError.exit_code == rc.EstimatorError.exit_code == EXIT_FAILED
    assert rc.NoScheduleError.exit_code == EXIT_FAILED
    for error in (
        rc.InputError,
        rc.OptionsError,
        rc.EnergyDataError,
        rc.SimulatorError,
        rc.BackendError,
        rc.EstimatorError,
        rc.NoScheduleError,
        rc.BatchError,
    ):
        assert issubclass(error, rc.RobocellError)


def test_one_file_reader_reports_input_errors(tmp_path: Path) -> None:
    bad = tmp_path / "schedule.json"
    bad.write_text('{"cycle_time": 1,\n "robots": [}')
    with pytest.raises(rc.InputError, match=r"schedule\.json:2:13: malformed JSON"):
        rc.load_schedule(bad)
    with pytest.raises(rc.InputError, match=r"none\.json: no such file"):
        rc.load_schedule(tmp_path / "none.json")


def test_simulate_a_baseline_and_a_result() -> None:
    cell = rc.load_cell(example("figure-2-1"))
    run = rc.simulate(cell, speed=100.0)
    assert run.simulator == "replay" and run.result.cycle_time > 0
    assert all(v.speed == 100.0 for r in run.schedule.robots for v in r.vertices)
    result = rc.optimise(cell)
    assert result.schedule is not None and result.simulation is not None
    replayed = rc.simulate(cell, result.schedule)
    assert replayed.result.energy == pytest.approx(result.simulation.energy, rel=1e-12)
    with pytest.raises(rc.OptionsError, match="give one of speed, cycle and schedule"):
        rc.simulate(cell, result.schedule, speed=50.0)


# -- bug: the energy data a run optimised with travels with its result ---------------------


@pytest.fixture(scope="module")
def estimated() -> Any:
    cell = rc.load_cell(example("physics-turntable"))
    return cell, rc.optimise(cell, rc.OptimiseOptions(energy="estimator"))


def test_estimator_result_is_checked_with_the_estimated_profiles(estimated: Any) -> None:
    """Before: check.energy 58,230 J (measured profiles) beside energy.evaluated 55,055 J."""
    _, result = estimated
    assert result.ok and result.energy_model.source == "estimator"
    sources = {ve.source for ve in result.energy_model.vertices.values()}
    assert "estimator" in sources  # the robots' movements (the turntable keeps its profile)
    assert result.check.energy == pytest.approx(result.energy.evaluated, rel=1e-9)
    # the same schedule checked with the measured profiles gives another energy (by more
    # than 0.1 %, far above the 1e-9 agreement above; with the estimator retrained on the
    # issue-15 physics the two differ by about 0.5 % here): what check.energy reported before
    measured = rc.check(result.graph.cell, result.schedule)
    assert measured.energy is not None
    assert abs(measured.energy - result.energy.evaluated) > 0.001 * result.energy.evaluated
    doc = result.to_dict()
    assert doc["check"]["energy"] == pytest.approx(doc["energy"]["evaluated"], rel=1e-9)


def test_profile_plot_draws_the_profiles_optimised_with(
    estimated: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from robocell_cli.cli import optimise as optimise_cmd
    from robocell_cli.output.plots import files

    _, result = estimated
    drawn: dict[str, Any] = {}
    real = files.write_schedule_plots

    def spy(path: Any, graph: Any, schedule: Any, energies: Any, *args: Any) -> Any:
        drawn["energies"] = energies
        return real(path, graph, schedule, energies, *args)

    # the CLI draws a result with write_result_plots, which calls write_schedule_plots
    monkeypatch.setattr(files, "write_schedule_plots", spy)
    optimise_cmd.write_plots(tmp_path / "x.png", result)
    assert drawn["energies"] is result.energy_model.vertices
    assert (tmp_path / "x.profiles.png").exists()


# -- bug: one function decides the energy source ------------------------------------------


def test_choose_energy_source() -> None:
    physics_cell = rc.load_cell(example("physics-two-robots"))
    measuring, default_controller = PhysicsSimulator(), PhysicsSimulator(controller="default")
    assert choose_energy_source("auto", "energy", physics_cell, measuring) == "measured"
    assert choose_energy_source("auto", "energy", physics_cell, default_controller) == "estimator"
    assert choose_energy_source("auto", "time", physics_cell, default_controller) == "measured"
    assert (
        choose_energy_source("measured", "energy", physics_cell, default_controller) == "measured"
    )
    # cells without robot models never get the estimator by auto
    plain = rc.load_cell(example("figure-2-1"))
    assert choose_energy_source("auto", "energy", plain, ReplaySimulator()) == "measured"
    assert choose_energy_source("estimator", "energy", plain, ReplaySimulator()) == "estimator"


@pytest.mark.slow
def test_batch_chooses_the_energy_source_as_optimise_does() -> None:
    """A controller that cannot measure energy: auto takes the estimator in batch too
    (before, batch jobs failed for lack of energy data where optimise used the estimator)."""
    path = example("physics-two-robots")
    options = {"controller": "default"}
    direct = api.optimise(rc.load_cell(path), rc.OptimiseOptions(simulator_options=options))
    assert direct.energy_model is not None and direct.energy_model.source == "estimator"
    row = run_job(Job(str(path), simulator_options=tuple(options.items())))
    assert row["error"] is None and row["status"] == "optimal"
    assert row["energy_evaluated"] == pytest.approx(direct.energy.evaluated, rel=1e-9)


def test_check_checks_every_declared_zone_by_default() -> None:
    """Issue 23, item 3: figure-2-1's time optimum without its zones (the time MILP with
    no resolution) collides in a declared zone: ``rc.check`` fails it by default, as
    ``robocell check`` does, and passes it with ``all_zones=False`` (it lists none)."""
    from robocell_cli.cell.graph import build_graph
    from robocell_cli.solve.optimise import optimise_time

    cell = rc.load_cell(example("figure-2-1"))
    zone_free = optimise_time(build_graph(cell), ())
    assert zone_free.schedule is not None
    assert not rc.check(cell, zone_free.schedule).ok
    assert rc.check(cell, zone_free.schedule, all_zones=False).ok


def test_a_cell_built_from_the_exported_types() -> None:
    """Issue 23, item 3: ``rc.Cell``, ``rc.Robot``, ``rc.Vertex``, ... build the cell of
    docs/api.md's example in code; it equals the one from a dict, and at 6 s its energy is
    by hand E(4 s) + 2 s of waiting = (100 + 400/4) J + 2 s * 50 W = 300 J."""
    built = rc.Cell(
        name="in-code",
        robots=[
            rc.Robot(
                name="R",
                vertices=[
                    rc.Vertex(
                        name="move",
                        movement=rc.DurationBounds(min=2.0, max=4.0),
                        energy_profile={0: 100.0, -1: 400.0},
                        wait_power=rc.WaitPower(before=50.0, after=50.0),
                    )
                ],
            )
        ],
    )
    from_dict = rc.cell_from_dict(IN_CODE)
    assert built == from_dict
    result = rc.optimise(built, rc.OptimiseOptions(cycle=6.0))
    assert result.energy.evaluated == pytest.approx(300.0, rel=1e-6)
    for name in ("Path", "Position", "Link", "CollisionZone", "PhaseRef", "Sample"):
        assert name in rc.__all__ and getattr(rc, name).__module__ == "robocell_cli.cell.model"

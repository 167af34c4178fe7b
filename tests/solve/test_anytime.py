"""The anytime solve: exact optimum on small cells, checked schedules, determinism, stops.

The second method for every optimum is the exact path (``run_loop`` with the replay
simulator, whose collisions are the declared zones, i.e. what the anytime solve honours).
Tolerance: relative 1e-6 on energies (the solver's relative gap is 1e-6).
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import pytest

from benchmarks.generate import make_cell
from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.generator import GeneratorParameters, generate_cell
from robocell_cli.milp.backends import Interrupt
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.anytime import (
    AnytimeOptions,
    AnytimeOutcome,
    Progress,
    default_choices,
    optimise_anytime,
)
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.loop import run_loop
from tests.conftest import EXAMPLE_CELLS

ENERGY_RTOL = 1e-6


def generated(robots: int, vertices: int, zones: int, seed: int, idle: bool = False) -> Cell:
    """A seeded synthetic cell (benchmarks/generate.py), optionally with a brake mode."""
    data: dict[str, Any] = make_cell(robots, vertices, 2 * robots, zones, seed)
    if idle:
        for robot in data["robots"]:
            robot["idle_modes"] = [{"name": "brakes", "min_idle": 1.0, "power": 150.0}]
    return Cell.model_validate(data)


def exact_energy(cell: Cell, relax: float | None = None) -> tuple[float, float]:
    """(cycle time s, MILP energy J) of the exact path at the collision-free time optimum."""
    looped = run_loop(cell, ReplaySimulator(), relax=relax)
    assert looped.stop_reason == "collision-free"
    assert looped.cycle_time is not None and looped.energy.milp is not None
    return looped.cycle_time, looped.energy.milp


def assert_checked(graph: CellGraph, result: AnytimeOutcome) -> None:
    schedule = result.outcome.schedule
    assert schedule is not None
    report = check_schedule(graph.cell, schedule, graph.collision_zones, graph=graph)
    assert report.ok, report.violations


SMALL = [pytest.param(load_cell(p), id=p.stem) for p in EXAMPLE_CELLS] + [
    pytest.param(generated(3, 8, 8, 1), id="generated-3r24v8z"),
    pytest.param(generated(4, 6, 12, 3, idle=True), id="generated-4r24v12z-idle"),
]


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("cell", SMALL)
def test_reaches_the_exact_optimum(cell: Cell, threads: int) -> None:
    """With a long enough limit the run proves the optimum the exact loop finds."""
    omega, energy = exact_energy(cell, relax=5.0)
    graph = build_graph(cell)
    result = optimise_anytime(graph, None, 5.0, AnytimeOptions(time_limit=60.0, threads=threads))
    assert result.stopped == "proven optimal"
    assert result.outcome.status.value == "optimal"
    assert result.outcome.cycle_time == pytest.approx(omega, rel=1e-9)
    assert result.energy == pytest.approx(energy, rel=ENERGY_RTOL)
    assert result.gap is not None and result.gap <= 1e-6
    assert result.first_feasible_seconds is not None
    assert_checked(graph, result)


@pytest.mark.slow
def test_every_incumbent_passes_the_checker_and_never_worsens() -> None:
    """Stopping after k neighbourhoods gives the k-th incumbent: each passes the checker,
    and none is worse than the one before (the search only accepts improvements)."""
    cell = generated(5, 12, 40, 3, idle=True)
    graph = build_graph(cell)
    energies = []
    for rounds in (0, 2, 6):
        result = optimise_anytime(
            graph,
            None,
            10.0,
            AnytimeOptions(
                time_limit=60.0, threads=1, max_rounds=rounds, full_milp=False, initial_free=8
            ),
        )
        assert result.rounds == rounds
        assert_checked(graph, result)
        assert result.energy is not None and result.bound is not None
        assert result.bound <= result.energy * (1 + 1e-9)
        energies.append(result.energy)
    assert energies[1] <= energies[0] * (1 + 1e-12)
    assert energies[2] <= energies[1] * (1 + 1e-12)


def _run(graph: CellGraph, seed: int) -> AnytimeOutcome:
    return optimise_anytime(
        graph,
        None,
        10.0,
        AnytimeOptions(
            time_limit=60.0, threads=1, seed=seed, max_rounds=6, full_milp=False, initial_free=8
        ),
    )


@pytest.mark.slow
def test_deterministic_for_a_seed() -> None:
    graph = build_graph(generated(5, 12, 40, 3, idle=True))
    first, second = _run(graph, 7), _run(graph, 7)
    assert first.outcome.schedule is not None and second.outcome.schedule is not None
    assert first.outcome.schedule.to_dict() == second.outcome.schedule.to_dict()
    assert first.energy == second.energy
    assert [p.source for p in first.history] == [p.source for p in second.history]


def test_interrupt_returns_the_best_schedule_so_far() -> None:
    """An interrupt as soon as the first schedule exists: stopped, that schedule, checked."""
    graph = build_graph(generated(5, 12, 40, 3))
    interrupt = Interrupt()

    def stop_at_first(p: Progress) -> None:
        if p.energy is not None:
            interrupt.interrupt()

    result = optimise_anytime(
        graph,
        None,
        10.0,
        AnytimeOptions(time_limit=60.0, threads=1),
        progress=stop_at_first,
        interrupt=interrupt,
    )
    assert result.stopped == "interrupted"
    assert result.outcome.status.value == "feasible"
    assert result.rounds == 0
    assert_checked(graph, result)


def test_given_cycle_time_and_infeasible_one() -> None:
    cell = load_cell(Path(EXAMPLE_CELLS[0]))
    omega, _ = exact_energy(cell)
    graph = build_graph(cell)
    exact = run_loop(cell, ReplaySimulator(), cycle=omega * 1.2)
    result = optimise_anytime(graph, omega * 1.2, None, AnytimeOptions(time_limit=30.0))
    assert result.stopped == "proven optimal"
    assert result.energy == pytest.approx(exact.energy.milp, rel=ENERGY_RTOL)
    assert_checked(graph, result)
    # below the collision-free time optimum no schedule exists
    infeasible = optimise_anytime(graph, omega * 0.5, None, AnytimeOptions(time_limit=30.0))
    assert infeasible.outcome.schedule is None
    assert infeasible.stopped == "no schedule"
    assert math.isnan(infeasible.outcome.solve.objective)


# a small cell with alternative positions, paths and free orders (the generator's)
ALTERNATIVES = GeneratorParameters(
    robots=3,
    points=(1, 2),
    sequences=(2, 2),
    sequence_length=(1, 2),
    collisions=(6, 10),
    static_prolongation=(0.0, 10.0),
)


def test_default_choices_are_the_generators_default() -> None:
    """The generator's default choice (listed order, position p1 everywhere, the path
    p1 -> p1 from the listed predecessor) is what ``default_choices`` picks."""
    graph = build_graph(generate_cell(ALTERNATIVES, 1))
    choices = default_choices(graph)
    assert choices is not None
    for robot in graph.robots:
        order = robot.vertices
        for k, i in enumerate(order):
            v = graph.vertices[i]
            picked = [t for t in range(len(v.paths)) if choices[("path", i, t)] == 1.0]
            assert len(picked) == 1
            path = v.paths[picked[0]]
            assert (path.tail, path.tail_position, path.head_position) == (order[k - 1], 0, 0)
            assert [choices[("position", i, q)] for q in range(len(v.positions))] == [
                1.0 if q == 0 else 0.0 for q in range(len(v.positions))
            ]


@pytest.mark.parametrize("threads", [1, 2])
def test_alternatives_cell_reaches_the_exact_optimum(threads: int) -> None:
    """From the default choices the run reaches the exact loop's optimum at the cell's cycle
    time (rel 1e-6); its first schedule (default choices) is worse, so the alternatives
    were changed by the search or the full MILP."""
    cell = generate_cell(ALTERNATIVES, 1)
    assert cell.cycle_time is not None
    exact = run_loop(cell, ReplaySimulator(), cycle=cell.cycle_time)
    assert exact.stop_reason == "collision-free" and exact.energy.milp is not None
    graph = build_graph(cell)
    result = optimise_anytime(
        graph, cell.cycle_time, None, AnytimeOptions(time_limit=60.0, threads=threads)
    )
    assert result.stopped == "proven optimal"
    assert result.energy == pytest.approx(exact.energy.milp, rel=ENERGY_RTOL)
    assert any("default choices" in note for note in result.notes)
    first = result.history[0].energy
    assert first is not None and first > exact.energy.milp * (1 + 1e-3)
    assert_checked(graph, result)


@pytest.mark.slow
def test_alternatives_search_every_incumbent_checked() -> None:
    """The search alone (no full MILP, no relaxation, whose alternatives give this cell's
    optimum at once): the k-th incumbent, for every k up to the proof, passes the checker
    and is no worse than the one before; the last is the exact optimum."""
    cell = generate_cell(ALTERNATIVES, 1)
    assert cell.cycle_time is not None
    exact = run_loop(cell, ReplaySimulator(), cycle=cell.cycle_time)
    assert exact.energy.milp is not None
    graph = build_graph(cell)

    def search(rounds: int | None) -> AnytimeOutcome:
        options = AnytimeOptions(
            time_limit=60.0,
            threads=1,
            full_milp=False,
            relaxation=False,
            max_rounds=rounds,
            initial_free=8,
        )
        return optimise_anytime(graph, cell.cycle_time, None, options)

    final = search(None)
    assert final.stopped == "proven optimal"
    assert final.energy == pytest.approx(exact.energy.milp, rel=ENERGY_RTOL)
    energies = []
    for rounds in range(final.rounds + 1):
        result = search(rounds)
        assert_checked(graph, result)
        assert result.energy is not None
        energies.append(result.energy)
    assert all(b <= a * (1 + 1e-12) for a, b in itertools.pairwise(energies))
    assert energies[-1] == pytest.approx(exact.energy.milp, rel=ENERGY_RTOL)


def test_missing_energy_data_is_raised_from_its_thread() -> None:
    """The energy data is computed in a thread alongside the greedy zone sides: a cell
    without energy profiles still ends the run with ``EnergyDataError`` (in the caller's
    thread, as before), not with a schedule or a timeout."""
    from robocell_cli.errors import EnergyDataError

    cell = generate_cell(ALTERNATIVES, 1)
    data = cell.model_dump(by_alias=True, exclude_none=True)
    for robot in data["robots"]:
        for vertex in robot["vertices"]:
            for path in vertex.get("paths", []):
                path.pop("energy_profile", None)
    stripped = Cell.model_validate(data)
    graph = build_graph(stripped)
    with pytest.raises(EnergyDataError):
        optimise_anytime(graph, cell.cycle_time, None, AnytimeOptions(time_limit=30.0))


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("threads", 0, "threads must be at least 1, got 0"),
        ("max_free", 0, "max_free must be at least 1, got 0"),
        ("initial_free", 0, "initial_free must be at least 1, got 0"),
        ("node_limit", 0, "node_limit must be at least 1, got 0"),
        ("max_rounds", -1, "max_rounds must be at least 0, got -1"),
        ("relative_gap", 2.0, r"relative_gap must be in \[0, 1\), got 2.0"),
        ("solver", "nope", "unknown solver 'nope'; choose one of"),
        ("time_limit", float("inf"), "time_limit must be at most 1e\\+06 s, got inf"),
        ("time_limit", 0.0, "time_limit must be positive, got 0.0"),
        ("neighbourhood_seconds", float("nan"), "neighbourhood_seconds must be positive"),
    ],
)
def test_bad_anytime_options_are_refused_naming_the_field(
    field: str, value: object, message: str
) -> None:
    """Issue 23, item 2: AnytimeOptions took threads=0, max_free=0, relative_gap=2.0 and
    solver="nope"; now each is an OptionsError naming the field, as OptimiseOptions'."""
    from robocell_cli.errors import OptionsError

    with pytest.raises(OptionsError, match=message) as raised:
        AnytimeOptions(**{field: value})
    assert raised.value.names == (field,)


def test_anytime_options_take_the_construction_alone() -> None:
    assert AnytimeOptions(max_rounds=0).max_rounds == 0  # construction, no neighbourhood


def test_without_a_schedule_the_run_states_the_proven_cycle_bound() -> None:
    """Issue 24, item 2: a run that ends with no schedule (here interrupted before its
    first solve) states the robot whose own shortest cycle bounds every cycle time:
    figure-2-1's C, 5 + 2 + 3 = 10 s by hand; a run with a schedule states none."""
    from tests.conftest import example

    graph = build_graph(load_cell(example("figure-2-1")))
    interrupt = Interrupt()
    interrupt.interrupt()
    stopped = optimise_anytime(
        graph, 13.0, None, AnytimeOptions(time_limit=10.0, threads=1), interrupt=interrupt
    )
    assert stopped.outcome.schedule is None
    assert stopped.cycle_lower_bound == ("C", pytest.approx(10.0))
    # the result carries it, so every caller (the CLI, batch rows, the JSON) says it
    assert stopped.outcome.cycle_lower_bound == stopped.cycle_lower_bound
    assert stopped.outcome.to_dict()["cycle_lower_bound"] == {
        "robot": "C",
        "cycle_time": pytest.approx(10.0),
    }
    done = optimise_anytime(graph, 13.0, None, AnytimeOptions(time_limit=10.0, threads=1))
    assert done.outcome.schedule is not None and done.cycle_lower_bound is None


def test_a_result_without_schedule_says_the_cycle_bound() -> None:
    """The failure reason of a no-schedule result names the proven cycle bound it carries
    (what `robocell optimise --anytime` and a `batch --anytime` row print)."""
    from robocell_cli.milp.result import SolveResult, SolveStatus
    from robocell_cli.solve.result import Result

    solve = SolveResult(SolveStatus.NO_SOLUTION, solver="scip")
    plain = Result("energy", solve, None, 122.9)
    assert plain.failure_reasons() == ["no schedule found within the limits (nothing proven)"]
    bounded = Result("energy", solve, None, 122.9, cycle_lower_bound=("Robot 0", 103.512))
    assert bounded.failure_reasons() == [
        "no schedule found within the limits (nothing proven); every cycle is at least "
        "103.512 s ('Robot 0': its shortest movements and minimal waits alone)"
    ]

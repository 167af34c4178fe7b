"""The anytime solve's parts: compact neighbourhood sub-MILPs and the relaxation without zones.

Second methods: a neighbourhood's compact sub-MILP against the whole master with the same
variables fixed by bounds (the earlier way, and the other backend); the relaxation's bound
against the zone-free energy MILP solved by HiGHS, and below the exact optimum of the loop
(``run_loop`` with the replay simulator).  Tolerances: relative 1e-6 on energies (the
solvers' relative gap), 1e-9 relative on a constant folded into the objective.
"""

from __future__ import annotations

import random
import time
from concurrent.futures import Future
from dataclasses import replace

import pytest

from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.energy.sources import measured_energy
from robocell_cli.generator import generate_cell
from robocell_cli.milp.backends import (
    Interrupt,
    SolveHooks,
    SolveOptions,
    get_backend,
    solves_running,
)
from robocell_cli.milp.result import SolveStatus
from robocell_cli.simulators.replay import ReplaySimulator
from robocell_cli.solve.anytime import (
    AnytimeOptions,
    AnytimeOutcome,
    _energy_milp,
    _master,
    _neighbourhood_model,
    _Run,
    _State,
    optimise_anytime,
)
from robocell_cli.solve.loop import run_loop
from tests.solve.test_anytime import ALTERNATIVES, assert_checked

ENERGY_RTOL = 1e-6


def _constructions(graph: CellGraph, relaxation: bool = True) -> AnytimeOutcome:
    """The run up to its first neighbourhood: the construction(s) only (one thread, no full
    MILP, ``max_rounds=0``), at the cell's own cycle time."""
    return optimise_anytime(
        graph,
        graph.cell.cycle_time,
        None,
        AnytimeOptions(
            time_limit=60.0, threads=1, max_rounds=0, full_milp=False, relaxation=relaxation
        ),
    )


def _construction(seed: int = 1) -> tuple:
    """(graph, master, values of the first construction): a feasible, non-optimal point."""
    cell = generate_cell(ALTERNATIVES, seed)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    first = _constructions(graph, relaxation=False)
    master = _master(graph, cell.cycle_time, measured_energy(graph), graph.collision_zones)
    return graph, master, list(first.outcome.solve.values)


def _objective(model, values) -> float:
    return model.objective.constant + sum(c * values[k] for k, c in model.objective.terms.items())


@pytest.mark.parametrize("robot", [0, 1, 2])
def test_neighbourhood_model_is_the_master_with_the_rest_fixed(robot: int) -> None:
    """A robot's neighbourhood (its integers free, its timing free, the others' held): the
    compact sub-MILP's optimum equals the whole master's with the same variables fixed by
    bounds, on SCIP and on HiGHS; at the incumbent its objective is the master's."""
    graph, master, incumbent = _construction()
    model = master.built.model
    free = {
        k for k, vs in master.vertices_of.items() if robot in {graph.vertices[v].robot for v in vs}
    }
    moving = frozenset({robot})
    sub, columns = _neighbourhood_model(master, incumbent, free, moving, set())
    assert len(columns) < len(model.variables)
    at_incumbent = [incumbent[k] for k in columns]
    assert _objective(sub, at_incumbent) == pytest.approx(_objective(model, incumbent), rel=1e-9)
    # every row of the sub-MILP holds at the incumbent (it is a feasible point of it)
    for row in sub.constraints:
        lhs = sum(c * at_incumbent[i] for i, c in row.terms.items())
        assert row.lb - 1e-6 <= lhs <= row.ub + 1e-6, row.name
    options = SolveOptions(time_limit=60.0, relative_gap=1e-9, threads=1)
    bounds = {k: (round(incumbent[k]),) * 2 for k in master.integers if k not in free}
    for robot_, indices in master.robot_vars.items():
        if robot_ not in moving:
            for k in indices:
                bounds[k] = (incumbent[k], incumbent[k])
    scip = get_backend("scip")
    whole = scip.solve(model, options, SolveHooks(bounds=bounds))
    compact = scip.solve(sub, options)
    compact_highs = get_backend("highs").solve(sub, options)
    for result in (whole, compact, compact_highs):
        assert result.status == SolveStatus.OPTIMAL
    assert compact.objective == pytest.approx(whole.objective, rel=ENERGY_RTOL)
    assert compact_highs.objective == pytest.approx(whole.objective, rel=ENERGY_RTOL)
    assert compact.objective <= _objective(model, incumbent) * (1 + 1e-9)


def test_relaxation_bound_is_the_zone_free_optimum_and_below_the_exact_one() -> None:
    """The relaxation's bound equals the zone-free energy MILP's optimum (HiGHS, a second
    backend) and lies at or below the exact optimum with the zones (rel 1e-6)."""
    cell = generate_cell(ALTERNATIVES, 1)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    result = _constructions(graph)
    bounds = [p.bound for p in result.history if p.source == "relaxation without zones"]
    assert len(bounds) == 1 and bounds[0] is not None
    zone_free = _energy_milp(graph, cell.cycle_time, measured_energy(graph), ())
    highs = get_backend("highs").solve(
        zone_free.model, SolveOptions(time_limit=60.0, relative_gap=1e-9, threads=1)
    )
    assert highs.status == SolveStatus.OPTIMAL
    # the state clamps a bound at the incumbent's energy: the relaxation's is below it here
    assert bounds[0] == pytest.approx(min(highs.objective, bounds[0]), rel=ENERGY_RTOL)
    assert bounds[0] == pytest.approx(highs.objective, rel=1e-4)  # its stopping gap
    exact = run_loop(cell, ReplaySimulator(), cycle=cell.cycle_time)
    assert exact.energy.milp is not None
    assert bounds[0] <= exact.energy.milp * (1 + ENERGY_RTOL)
    assert_checked(graph, result)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_relaxation_construction_is_checked_and_never_worse(seed: int) -> None:
    """No neighbourhood yet (max_rounds 0): with the relaxation's construction the schedule
    passes the checker and is no worse than the default choices' construction alone."""
    cell = generate_cell(ALTERNATIVES, seed)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    runs = {relaxation: _constructions(graph, relaxation) for relaxation in (False, True)}
    for run in runs.values():
        assert_checked(graph, run)
        assert run.energy is not None
    assert runs[True].energy <= runs[False].energy * (1 + 1e-12)


def _run_at_construction(seed: int = 1, max_rounds: int = 8) -> _Run:
    """A run holding the first construction as its incumbent, ready for :meth:`_Run.lns`."""
    cell = generate_cell(ALTERNATIVES, seed)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    first = _constructions(graph, relaxation=False)
    assert first.energy is not None and first.outcome.schedule is not None
    energy = measured_energy(graph)
    state = _State(time.perf_counter(), None)
    state.offer(first.energy, list(first.outcome.solve.values), first.outcome.schedule, "first")
    data: Future[dict] = Future()
    data.set_result(energy)
    options = AnytimeOptions(time_limit=60.0, max_rounds=max_rounds, initial_free=8)
    run = _Run(graph, options, Interrupt(), state, data)
    run.cycle_time = cell.cycle_time
    run.master = _master(graph, cell.cycle_time, energy, graph.collision_zones)
    return run


@pytest.mark.parametrize("proven", [False, True])
def test_neighbourhood_out_of_time_frees_half_as_many_next_time(proven: bool) -> None:
    """Every neighbourhood cut short with nothing better (a stub solve): the next one of the
    same robot, pair or windows frees at most half as many integers (at least 4), by the
    rule replayed here; then, proven optimal, each such cap grows by half plus one."""
    run = _run_at_construction()
    drawn: list[tuple[object, ...] | None] = []
    freed: list[int] = []
    draw = run.neighbourhood

    def recorded(rng: random.Random, size: int) -> tuple:
        label, key, free, moving = draw(rng, size)
        drawn.append(key)
        return label, key, free, moving

    def cut_short(incumbent, free, until, moving=None, schedule=None, cap=None):  # type: ignore[no-untyped-def]
        freed.append(len(free))
        return None, False

    run.neighbourhood = recorded  # type: ignore[method-assign]
    run.solve_neighbourhood = cut_short  # type: ignore[method-assign]
    run.lns(time.perf_counter() + 60.0)
    # the first round frees the idle modes (a fixed neighbourhood, not drawn)
    keys = ([None] if len(freed) > len(drawn) else []) + drawn
    assert len(keys) == len(freed) == 8
    caps: dict[tuple[object, ...] | None, int] = {}
    for key, count in zip(keys, freed, strict=True):
        if key is None:  # not drawn: no cap kept
            continue
        if key in caps:
            assert count <= caps[key]
        caps[key] = max(4, count // 2)
    assert run.size_of == caps
    assert len(set(drawn)) < len(drawn)  # some key drawn again: its cap applied
    if proven:
        run.solve_neighbourhood = lambda *a, **k: (None, True)  # type: ignore[method-assign]
        before = dict(run.size_of)
        drawn.clear()
        run.rounds = 0
        run.options = replace(run.options, max_rounds=1)
        run.lns(time.perf_counter() + 60.0)
        key = drawn[0] if drawn else None
        expected = dict(before)
        if key in before:
            expected[key] = int(before[key] * 1.5) + 1
        assert run.size_of == expected


def test_relaxation_in_the_bound_thread_gives_the_same_bound() -> None:
    """With two threads the relaxation without zones runs alongside the first schedule's
    search: its bound is the one the single-thread run gets (the same solve, rel 1e-9),
    and both runs' schedules pass the checker."""
    cell = generate_cell(ALTERNATIVES, 2)
    graph = build_graph(cell)
    one = _constructions(graph)
    two = optimise_anytime(
        graph, cell.cycle_time, None, AnytimeOptions(time_limit=60.0, threads=2, max_rounds=0)
    )
    bounds = [
        [p.bound for p in run.history if p.source == "relaxation without zones"]
        for run in (one, two)
    ]
    assert len(bounds[0]) == 1 and bounds[0][0] is not None
    if bounds[1]:  # the full MILP may have raised the bound past it first
        assert bounds[1] == pytest.approx(bounds[0], rel=1e-9)
    for run in (one, two):
        assert_checked(graph, run)


def test_no_first_schedule_ends_the_parallel_relaxation() -> None:
    """At a third of the cell's cycle time no schedule exists: the two-thread run says so
    and leaves no solve running (the relaxation in the bound thread is stopped with it)."""
    cell = generate_cell(ALTERNATIVES, 1)
    assert cell.cycle_time is not None
    graph = build_graph(cell)
    result = optimise_anytime(
        graph, cell.cycle_time / 3, None, AnytimeOptions(time_limit=30.0, threads=2)
    )
    assert result.outcome.schedule is None
    assert result.stopped == "no schedule"
    assert not solves_running()


def test_an_unchecked_full_milp_incumbent_proves_nothing() -> None:
    """Issue 23, item 5: the full MILP's reported incumbent (90 J, not checked) under a
    bound of 90 J left the checked incumbent of 100 J 10 % from the bound, but the run
    counted itself proven; only the checked one counts (gap 10 % > 1e-4)."""
    cell = generate_cell(ALTERNATIVES, 1)
    first = _constructions(build_graph(cell), relaxation=False)
    assert first.outcome.schedule is not None
    state = _State(time.perf_counter(), None)
    state.offer(100.0, [], first.outcome.schedule, "first")
    state.full_incumbent(90.0)
    state.raise_bound(90.0, "bound")
    assert not state.proven(1e-4)
    assert state.proven(0.11)  # the checked one is within 11 %
    state.offer(90.0, [], first.outcome.schedule, "search")
    assert state.proven(1e-4)


def test_a_fixed_sides_solve_leaves_the_time_values_alone() -> None:
    """Issue 23, item 5: the construction from other alternatives replaced the time MILP's
    values as a side effect; now it solves with its own and the run's stay as they were,
    and its solution still holds the alternatives it was given."""
    from robocell_cli.solve.anytime import default_choices

    run = _run_at_construction()
    assert run.master is not None and run.state.schedule is not None
    choices = default_choices(run.graph)
    assert choices is not None
    kept = {"sentinel": 1.0}
    run.time_values = dict(kept)
    result = run._fixed_sides_solve(run.state.schedule, choices)
    assert run.time_values == kept
    assert result.status.has_solution
    model = run.master.built.model
    binaries = run.master.built.variables.choices
    assert binaries is not None
    for key, var in binaries.binaries.items():
        if key in choices:
            assert round(result.values[var.index]) == round(choices[key]), model.variables[
                var.index
            ].name

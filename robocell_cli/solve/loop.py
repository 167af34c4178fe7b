"""The simulate-optimise-resolve loop (thesis section 4.5, Figure 4.13).

initial simulations -> MILP -> interpolation phase (each chosen duration back to a
joint-speed limit at 0.01 % resolution, rounded up so the simulated movement never takes
longer than scheduled) -> simulation of the schedule -> a collision resolution for every
collision found -> repeat, until the schedule is collision-free, no schedule exists, or the
iteration limit is reached.

Cuts are lazy by default: a declared collision zone reaches the MILP only once a simulation
shows it colliding.  ``cuts="all"`` adds every declared zone up front, for comparison.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from dataclasses import replace
from typing import Literal

from pydantic import ValidationError

from robocell_cli.cell.graph import CellGraph, Resolution, build_graph
from robocell_cli.cell.model import (
    Cell,
    CellCrossReferenceError,
    Sample,
    Vertex,
    WaitPower,
)
from robocell_cli.energy.sources import EnergyModel, EnergySource, speed_map
from robocell_cli.energy.speed_map import SPEED_STEP
from robocell_cli.milp.backends import DEFAULT_BACKEND, SolveOptions
from robocell_cli.milp.result import SolveStatus
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import zones_too_close
from robocell_cli.solve.cuts import collision_cut, learn_cut
from robocell_cli.solve.optimise import (
    optimise_energy,
    optimise_time,
    relaxed,
    with_shortest_cycle,
)
from robocell_cli.solve.options import check_max_iterations
from robocell_cli.solve.result import Iteration, Result, StopReason
from robocell_cli.solve.simulator import (
    Measurement,
    PathMeasuring,
    Simulator,
    SimulatorError,
)

PREDICTION_TOLERANCE = 0.005
"""Largest relative gap between the simulated and the MILP's energy of the chosen schedule
the refinement accepts (0.5 %)."""

FIT_TOLERANCE = 0.005
"""A fitted profile off by more than this share of a measured energy gets more samples
around that duration."""

NEIGHBOUR_SPEED_FACTORS = (0.85, 1.15)
"""Where the fit is off, the extra samples' speed limits relative to the chosen one."""

MAX_REFINEMENTS = 6
"""Energy re-solves the refinement may add."""

INITIAL_SPEEDS_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)
"""The five initial limits, as fractions of the speed range (10, 32.5, 55, 77.5, 100 %)."""


def initial_speeds(cell: Cell) -> list[float]:
    """The joint-speed limits of the initial simulations, %."""
    lo, hi = cell.speed_limits.min, cell.speed_limits.max
    if lo == hi:
        return [hi]
    return sorted({round(lo + f * (hi - lo), 2) for f in INITIAL_SPEEDS_FRACTIONS})


def complete_measurements(cell: Cell, simulator: Simulator) -> Cell:
    """Initial simulations: measure what the cell does not already carry.

    A vertex without durations (a robot model and joints only) is simulated at the five
    initial speed limits; so is one with durations but no energy data when the simulator
    measures energy.  A vertex without waiting powers gets them from the measurement.
    Vertices with samples or an energy profile keep them (the ones a cell already has).
    """
    measures = simulator.measures_energy(cell)
    updated_robots = []
    changed = False
    for robot in cell.robots:
        vertices: list[Vertex] = []
        for vertex in robot.vertices:
            update: dict[str, object] = {}
            if vertex.paths is not None:
                update = _measure_paths(cell, vertex, simulator, measures)
            elif not vertex.measured or (measures and not vertex.has_energy_data):
                measurements = [
                    simulator.measure(cell, vertex.name, speed) for speed in initial_speeds(cell)
                ]
                update["samples"] = [
                    Sample(speed=m.speed, duration=m.duration, energy=m.energy)
                    for m in measurements
                ]
                update["movement"] = None
                if vertex.wait_power is None:
                    m = measurements[-1]
                    if m.power_before is not None and m.power_after is not None:
                        update["wait_power"] = WaitPower(before=m.power_before, after=m.power_after)
            if update:
                vertex = vertex.model_copy(update=update)
                changed = True
            vertices.append(vertex)
        updated_robots.append(robot.model_copy(update={"vertices": vertices}))
    if not changed:
        return cell
    data = cell.model_copy(update={"robots": updated_robots}).model_dump(by_alias=True)
    try:
        return Cell.model_validate(data)
    except (ValidationError, CellCrossReferenceError) as exc:
        raise SimulatorError(
            f"{simulator.name}: the measurements do not make a valid cell: {exc}"
        ) from None


def _measure_paths(
    cell: Cell, vertex: Vertex, simulator: Simulator, measures: bool
) -> dict[str, object]:
    """Initial simulations of a vertex's paths: each path without durations (or without
    energy data when the simulator measures energy) is measured at the initial speed
    limits, the same way a vertex without alternatives is; a position without a waiting
    power gets the power at the end of a path into it (at the top speed), a vertex without
    positions the powers at the start and end of its first measured path.  The update
    to the vertex (``{}`` if nothing is measured)."""
    assert vertex.paths is not None
    todo = [
        k
        for k, path in enumerate(vertex.paths)
        if not path.measured or (measures and not path.has_energy_data)
    ]
    if not todo:
        return {}
    if not isinstance(simulator, PathMeasuring):
        raise SimulatorError(
            f"{simulator.name}: cannot measure the paths into vertex {vertex.name!r}; "
            "give movement or samples per path"
        )
    paths = list(vertex.paths)
    powers: dict[int, float] = {}
    first: Measurement | None = None
    for k in todo:
        label = vertex.path_label(k)
        measurements = [
            simulator.measure_path(cell, vertex.name, label, speed)
            for speed in initial_speeds(cell)
        ]
        samples = [
            Sample(speed=m.speed, duration=m.duration, energy=m.energy) for m in measurements
        ]
        paths[k] = paths[k].model_copy(update={"samples": samples, "movement": None})
        first = first or measurements[-1]
        index = vertex.position_index(paths[k].to_position)
        after = measurements[-1].power_after
        if index is not None and after is not None:
            powers.setdefault(index, after)
    update: dict[str, object] = {"paths": paths}
    if (
        vertex.positions is None
        and vertex.wait_power is None
        and first is not None
        and first.power_before is not None
        and first.power_after is not None
    ):
        update["wait_power"] = WaitPower(before=first.power_before, after=first.power_after)
    if vertex.positions is not None:
        update["positions"] = [
            p.model_copy(update={"wait_power": powers[q]})
            if p.wait_power is None and q in powers
            else p
            for q, p in enumerate(vertex.positions)
        ]
    return update


def _near_misses(graph: CellGraph, schedule: Schedule, known: set[Resolution]) -> list[Resolution]:
    """Declared zones not in ``known`` whose phases come closer than the safety gap."""
    return zones_too_close(graph, schedule, known)


def interpolate_speeds(cell: Cell, schedule: Schedule) -> Schedule:
    """Interpolation phase: each vertex's speed limit from its scheduled duration.

    Rounded up to the next 0.01 % (:data:`SPEED_STEP`), so the simulated movement is never
    longer than the scheduled one (the rest becomes waiting) and shorter by less than
    :meth:`SpeedDurationMap.duration_resolution
    <robocell_cli.energy.speed_map.SpeedDurationMap.duration_resolution>`, which the replay
    simulator's zone check holds to the schedule
    (:func:`robocell_cli.schedule.timeline.as_run_for_zones`).  Returns the schedule with
    those speeds.
    """
    speeds: dict[str, float | None] = {}
    for robot in schedule.robots:
        for sv in robot.vertices:
            mapping = speed_map(cell, cell.find_vertex(sv.name).movement_data(sv.path))
            if mapping is None:
                speeds[sv.name] = cell.speed_limits.max
                continue
            lo, hi = mapping.duration_range
            duration = min(max(sv.movement, lo), hi)
            speeds[sv.name] = float(mapping.speed_at_resolution(duration, SPEED_STEP))
    return schedule.with_speeds(speeds)


ProgressCallback = Callable[[str], None]


def run_loop(
    cell: Cell,
    simulator: Simulator,
    objective: Literal["energy", "time"] = "energy",
    cycle: float | None = None,
    relax: float | None = None,
    cuts: Literal["lazy", "all"] = "lazy",
    max_iterations: int = 25,
    solver: str = DEFAULT_BACKEND,
    options: SolveOptions | None = None,
    progress: ProgressCallback | None = None,
    initial_resolutions: Iterable[Resolution] = (),
    energy: EnergyModel | None = None,
    energy_source: EnergySource | None = None,
) -> Result:
    """Optimise and simulate until collision-free (see the module docstring).

    For the energy objective without ``cycle``, the cycle time is the collision-free time
    optimum (found by the same loop), lengthened by ``relax`` % if given.
    ``initial_resolutions`` start the MILP with cuts already known (e.g. from an earlier
    run).  The energy MILP optimises with ``energy`` (an energy model of
    ``build_graph(cell)`` after the initial simulations), or with what ``energy_source``
    computes from the cell after them, or else with the cell's measured profiles; the
    result carries that model.

    ``options.time_limit`` is the whole run's (every MILP gets what is left of it, and the
    loop stops with ``time limit`` when none is left and collisions remain).

    Raises
    ------
    OptionsError
        If ``max_iterations`` is less than 1.
    """
    check_max_iterations(max_iterations)
    if options is not None and options.time_limit is not None and options.deadline is None:
        # the time limit is the whole run's: every MILP gets what is left of it
        options = replace(options, deadline=time.perf_counter() + options.time_limit)
    say = progress or (lambda _msg: None)
    given_cell = cell
    cell = complete_measurements(cell, simulator)
    graph = build_graph(cell)
    # fitted once per run: every iteration of both phases evaluates with the same data
    measured = EnergyModel.try_measured(graph)
    if objective == "energy":
        if energy_source is not None:
            energy = energy_source(cell)
        elif energy is None:
            energy = measured
    resolutions: list[Resolution] = list(graph.collision_zones) if cuts == "all" else []
    resolutions += [r for r in initial_resolutions if r not in set(resolutions)]
    history: list[Iteration] = []

    def phase(
        kind: Literal["time", "energy"],
        omega: float | None,
        known: list[Resolution],
        log: list[Iteration],
        limit: int,
    ) -> Result:
        return _loop(
            graph,
            cell,
            simulator,
            kind,
            omega,
            known,
            log,
            limit,
            solver,
            options,
            say,
            measured if kind == "time" else energy,
        )

    # the refinement measures where the optimum is: only where the simulator measured the
    # profiles in the first place (not where it replays the cell's own samples)
    refine = (
        objective == "energy"
        and energy is measured
        and measured is not None
        and cell is not given_cell
    )
    derived = cycle is None
    margin = 0.0  # relative lengthening of a derived cycle time, see _tolerance_margin
    basis = "given"
    rederived: list[str] = []

    def based(result: Result) -> Result:
        return replace(result, cycle_basis=basis, cycle_rederived=tuple(rederived))

    for _attempt in range(max_iterations):
        if objective == "time" or derived:
            timed = phase("time", None, resolutions, history, max(max_iterations - len(history), 1))
            basis = "time optimum"
            if objective == "time" or timed.stop_reason != StopReason.COLLISION_FREE:
                if timed.status == SolveStatus.INFEASIBLE:
                    timed = _with_conflicts(timed, cell, solver, options, say)
                return based(timed)
            assert timed.cycle_time is not None
            cycle = timed.cycle_time * (1.0 + margin)
            basis = f"time optimum {timed.cycle_time:.6g} s"
            if margin:
                basis += f" lengthened by {margin:.0e} (solver tolerance)"
            if relax is not None:
                cycle = relaxed(cycle, relax)
                basis += f" lengthened by {relax:g} %"
            resolutions = list(timed.resolutions)
        assert cycle is not None
        looped = phase("energy", cycle, resolutions, history, max(max_iterations - len(history), 1))
        infeasible = (
            looped.stop_reason == StopReason.NO_SCHEDULE and looped.shortest_cycle is not None
        )
        if not infeasible:
            if refine and looped.stop_reason == StopReason.COLLISION_FREE:
                looped = refine_energy(
                    looped, history, simulator, cycle, max_iterations, solver, options, say
                )
            return based(looped)
        # the energy schedules revealed collisions the time optimum did not avoid, so with
        # those cuts the cycle time is infeasible.  A derived cycle time is derived again
        # (the time loop knows all cuts now); a given one gets the collision-free shortest
        # cycle as the explanation.
        if derived and len(history) < max_iterations:
            if set(looped.resolutions) == set(resolutions):
                margin = _tolerance_margin(margin)
                why = (
                    f"the energy MILP was infeasible at {cycle:.6g} s by the solvers' "
                    f"tolerance: the time optimum lengthened by {margin:.0e}"
                )
                say(
                    "the time optimum is infeasible for the energy MILP by the solvers' "
                    f"tolerance: lengthening it by {margin:.0e}"
                )
            else:
                why = (
                    f"the energy MILP was infeasible at {cycle:.6g} s with the cuts its "
                    "schedules revealed: the time optimum derived again with them"
                )
                say("new cuts made the cycle time infeasible: finding the time optimum again")
            rederived.append(why)
            resolutions = list(looped.resolutions)
            continue
        resolutions = list(looped.resolutions)
        timed = phase("time", None, resolutions, [], max_iterations)
        if timed.stop_reason == StopReason.COLLISION_FREE:
            shortest = timed.cycle_time
            looped = with_shortest_cycle(looped, graph, timed)
            given = cycle / (1.0 + margin)
            if (
                shortest is not None
                and given >= shortest * (1.0 - 1e-9)
                and margin < 1e-3
                and len(history) < max_iterations
            ):
                # the given cycle is the time optimum, infeasible only by the tolerance
                margin = _tolerance_margin(margin)
                cycle = given * (1.0 + margin)
                say(
                    "the cycle time is the time optimum, infeasible for the energy MILP by "
                    f"the solvers' tolerance: lengthening it by {margin:.0e}"
                )
                rederived.append(
                    f"the energy MILP was infeasible at the given {given:.6g} s, the time "
                    f"optimum, by the solvers' tolerance: lengthened by {margin:.0e}"
                )
                continue
        return based(looped)
    return based(looped)


def _with_conflicts(
    result: Result,
    cell: Cell,
    solver: str,
    options: SolveOptions | None,
    say: Callable[[str], None],
) -> Result:
    """``result`` naming a small set of conflicting constraints (a deletion filter)."""
    from robocell_cli.solve.conflicts import conflicting_constraints

    found = conflicting_constraints(cell, result.resolutions, solver, options)
    if found is None:
        return result
    described, minimal = found
    if not minimal:
        described = [*described, "(the search ran out of time: the set may not be minimal)"]
    say(f"conflicting constraints: {'; '.join(described)}")
    return replace(result, conflicts=tuple(described))


def prediction_gap(result: Result) -> float | None:
    """(simulated - MILP) / MILP energy of a result's schedule, if both are known."""
    simulated = result.simulation.energy if result.simulation is not None else None
    milp = result.solve.objective if result.status.has_solution else None
    if simulated is None or milp is None or milp <= 0.0:
        return None
    return (simulated - milp) / milp


def _sample_speeds(cell: Cell, vertex: Vertex, chosen: float, fit_error: float) -> list[float]:
    """Speed limits to sample next for ``vertex``: the chosen one, and where the fitted
    profile is off by more than :data:`FIT_TOLERANCE` its neighbours; none that are
    sampled already (to 0.01 %)."""
    lo, hi = cell.speed_limits.min, cell.speed_limits.max
    speeds = [chosen]
    if fit_error > FIT_TOLERANCE:
        speeds += [min(max(chosen * f, lo), hi) for f in NEIGHBOUR_SPEED_FACTORS]
    known = {round(sample.speed, 2) for sample in vertex.samples or []}
    out: list[float] = []
    for speed in speeds:
        key = round(speed, 2)
        if key not in known:
            known.add(key)
            out.append(key)
    return out


def add_samples_at_schedule(
    cell: Cell, graph: CellGraph, schedule: Schedule, simulator: Simulator
) -> tuple[Cell, int]:
    """Measure every sampled vertex at the speed limit the schedule chose (and around it
    where its fitted profile is off there); the cell with those samples and their number.
    """
    energy = EnergyModel.try_measured(graph)
    if energy is None:
        return cell, 0
    index = {gv.name: gv.index for gv in graph.real_vertices}
    added: dict[str, list[Sample]] = {}
    for robot in schedule.robots:
        for sv in robot.vertices:
            vertex = cell.find_vertex(sv.name)
            if not vertex.samples or sv.speed is None or sv.name not in index:
                continue
            chosen = simulator.measure(cell, sv.name, sv.speed)
            if chosen.energy is None:
                continue
            profile = energy.vertices[index[sv.name]].profile
            lo, hi = profile.domain
            fitted = float(profile(min(max(chosen.duration, lo), hi)))
            error = abs(fitted - chosen.energy) / max(chosen.energy, 1e-9)
            new = []
            for speed in _sample_speeds(cell, vertex, sv.speed, error):
                m = (
                    chosen
                    if speed == round(sv.speed, 2)
                    else simulator.measure(cell, sv.name, speed)
                )
                new.append(Sample(speed=speed, duration=m.duration, energy=m.energy))
            if new:
                added[sv.name] = new
    if not added:
        return cell, 0
    robots = []
    for cell_robot in cell.robots:
        vertices = []
        for cell_vertex in cell_robot.vertices:
            if cell_vertex.name in added:
                samples = sorted(
                    [*(cell_vertex.samples or []), *added[cell_vertex.name]],
                    key=lambda x: x.speed,
                )
                cell_vertex = cell_vertex.model_copy(update={"samples": samples})
            vertices.append(cell_vertex)
        robots.append(cell_robot.model_copy(update={"vertices": vertices}))
    data = cell.model_copy(update={"robots": robots}).model_dump(by_alias=True)
    return Cell.model_validate(data), sum(len(v) for v in added.values())


def refine_energy(
    looped: Result,
    history: list[Iteration],
    simulator: Simulator,
    cycle: float,
    max_iterations: int,
    solver: str,
    options: SolveOptions | None,
    say: ProgressCallback,
) -> Result:
    """Measure where the optimum is (issue 15): after an energy solve, simulate the chosen
    durations, add those samples (and more around them where the fit is off by more than
    :data:`FIT_TOLERANCE`), refit and re-solve, until the simulated energy of the chosen
    schedule is within :data:`PREDICTION_TOLERANCE` of the MILP's, or
    :data:`MAX_REFINEMENTS` re-solves.

    Only for profiles the simulator measured in this run (:func:`run_loop` measured the
    cell's vertices itself): an estimator's profiles, and cells that bring their own
    samples (which a replay would only interpolate), are not refined.  Each re-solve is one
    more iteration of the loop (with its collisions resolved as usual); each iteration
    records the gap and the samples it prompted, and a note says how the check ended.  The
    last collision-free result is returned.
    """
    best = looped
    for round_ in range(MAX_REFINEMENTS + 1):
        gap = prediction_gap(looped)
        history[-1] = replace(history[-1], prediction_gap=gap)
        looped = replace(looped, iterations=tuple(history))
        if gap is None:
            return looped
        if abs(gap) <= PREDICTION_TOLERANCE:
            say(f"energy check: simulated {gap:+.2%} against the MILP, within tolerance")
            return replace(
                looped,
                notes=(
                    *looped.notes,
                    f"energy check: simulated within {PREDICTION_TOLERANCE:.1%} of the MILP "
                    f"({gap:+.2%}) after {round_} refinement(s)",
                ),
            )
        best = looped
        if round_ == MAX_REFINEMENTS or len(history) >= max_iterations:
            break
        assert looped.graph is not None and looped.schedule is not None
        cell, added = add_samples_at_schedule(
            looped.graph.cell, looped.graph, looped.schedule, simulator
        )
        history[-1] = replace(history[-1], samples_added=added)
        say(
            f"energy check: simulated {gap:+.2%} against the MILP; "
            f"{added} sample(s) added where the schedule runs, refitting"
        )
        if added == 0:
            break
        graph = build_graph(cell)
        again = _loop(
            graph,
            cell,
            simulator,
            "energy",
            cycle,
            list(looped.resolutions),
            history,
            max(max_iterations - len(history), 1),
            solver,
            options,
            say,
            EnergyModel.try_measured(graph),
        )
        if again.stop_reason != StopReason.COLLISION_FREE:
            break
        looped = again
    gap = prediction_gap(best)
    note = (
        f"energy check: iteration limit, simulated {gap:+.2%} against the MILP"
        if gap is not None
        else "energy check: iteration limit"
    )
    say(note)
    return replace(best, iterations=tuple(history), notes=(*best.notes, note))


MILP_PROGRESS_SECONDS = 1.0
"""Least time between two progress lines of one MILP solve, s (SCIP reports every change
of its incumbent or bound, hundreds a second at times)."""


def milp_progress(
    objective: Literal["time", "energy"],
    say: ProgressCallback,
    clock: Callable[[], float] = time.monotonic,
) -> Callable[[float, float], None]:
    """A MILP solve's progress hook that says its incumbent, bound and gap: the cycle time
    for the time MILP (from tau = 1/omega), the energy for the energy MILP; at most every
    :data:`MILP_PROGRESS_SECONDS` (the first at once)."""
    last: list[float] = []

    def report(best: float, bound: float) -> None:
        now = clock()
        if last and now - last[0] < MILP_PROGRESS_SECONDS:
            return
        last[:] = [now]
        say(milp_progress_text(objective, best, bound))

    return report


def milp_progress_text(objective: Literal["time", "energy"], best: float, bound: float) -> str:
    """``energy MILP: best 58,311.8 J, bound 58,000.0 J, gap 0.54 %`` (or for the time
    MILP its cycle times, s); ``-`` for what is not known yet (NaN)."""
    if objective == "time":  # the MILP maximises tau = 1/omega
        cycle = 1.0 / best if math.isfinite(best) and best > 0 else math.nan
        shortest = 1.0 / bound if math.isfinite(bound) and bound > 0 else math.nan
        gap = (cycle - shortest) / cycle if math.isfinite(cycle + shortest) else math.nan
        shown = [("cycle", cycle, "s", ".4f"), ("bound", shortest, "s", ".4f")]
    else:
        gap = (best - bound) / abs(best) if math.isfinite(best + bound) and best else math.nan
        shown = [("best", best, "J", ",.1f"), ("bound", bound, "J", ",.1f")]
    parts = [
        f"{name} {value:{fmt}} {unit}" if math.isfinite(value) else f"{name} -"
        for name, value, unit, fmt in shown
    ]
    parts.append(f"gap {100.0 * gap:.2f} %" if math.isfinite(gap) else "gap -")
    return f"{objective} MILP: " + ", ".join(parts)


def _tolerance_margin(margin: float) -> float:
    """The next relative lengthening of a derived cycle time: 1e-6, 1e-5, ... 1e-3.

    The time MILP (transformed domain, tau = 1/omega) is solved to the backends'
    feasibility tolerance (1e-6 on values of order 1), so its optimal cycle time can lie
    below the true one by about 1e-5 relative; the energy MILP at exactly that cycle time
    (time domain) is then infeasible without any new cut.  Lengthening the derived cycle by
    the smallest such margin that works keeps the energy at the time optimum.
    """
    return min(1e-6 if margin == 0.0 else 10.0 * margin, 1e-3)


def _iteration(
    objective: str,
    outcome: Result,
    simulated: float | None,
    collisions: int,
    cuts: int,
    widened: int = 0,
) -> Iteration:
    """One line of the loop's history: the MILP ``outcome`` and what its simulation found."""
    return Iteration(
        objective,
        outcome.cycle_time,
        outcome.status.value,
        outcome.solve.objective if outcome.status.has_solution else None,
        simulated,
        outcome.solve.solve_seconds,
        collisions,
        cuts,
        cuts_replaced=widened,
    )


def _loop(
    graph: CellGraph,
    cell: Cell,
    simulator: Simulator,
    objective: Literal["time", "energy"],
    cycle: float | None,
    resolutions: list[Resolution],
    history: list[Iteration],
    max_iterations: int,
    solver: str,
    options: SolveOptions | None,
    say: ProgressCallback,
    energy: EnergyModel | None,
) -> Result:
    known = {r.normalised() for r in resolutions}

    def finished(outcome: Result, stop: StopReason, known_cuts: list[Resolution]) -> Result:
        return replace(
            outcome,
            stop_reason=stop,
            iterations=tuple(history),
            # a set, reported in one order whatever order the simulations found it in
            resolutions=tuple(sorted(dict.fromkeys(known_cuts))),
            graph=graph,
        )

    for _ in range(max_iterations):
        # every solve has its progress hook, watched or not: SCIP with a node callback can
        # differ in the last bits from SCIP without one, and a run must not depend on -q
        report = milp_progress(objective, say)
        if objective == "time":
            outcome = optimise_time(
                graph, resolutions, solver, options, energy=energy, progress=report
            )
        else:
            assert cycle is not None
            outcome = optimise_energy(
                graph, cycle, resolutions, solver, options, energy, progress=report
            )
        if outcome.schedule is None:
            history.append(_iteration(objective, outcome, None, 0, 0))
            say(f"{objective} MILP: {outcome.status.value}")
            return finished(outcome, StopReason.NO_SCHEDULE, resolutions)
        schedule = interpolate_speeds(cell, outcome.schedule)
        simulation = simulator.run(cell, schedule)
        outcome = replace(
            outcome,
            schedule=schedule,
            simulation=simulation,
            energy=replace(outcome.energy, simulated=simulation.energy),
        )
        if simulation.faults:
            # a robot touches an obstacle or itself: a fault of a path, no cut avoids it
            history.append(
                _iteration(objective, outcome, simulation.energy, len(simulation.collisions), 0)
            )
            say(f"{objective} MILP: {len(simulation.faults)} path fault(s)")
            return finished(outcome, StopReason.PATH_FAULT, resolutions)
        new: list[Resolution] = []
        replaced: set[Resolution] = set()
        for collision in simulation.collisions:
            try:
                res = collision_cut(graph, schedule, simulation, collision)
            except KeyError as exc:
                raise SimulatorError(
                    f"{simulator.name} reported a collision with an unknown vertex: {exc}"
                ) from None
            current = [r for r in (*resolutions, *new) if r not in replaced]
            fresh = {r for r in new if r not in replaced}
            for cut, dropped in learn_cut(res, current, fresh):
                known.add(cut)
                new.append(cut)
                replaced.update(dropped)
        new = [r for r in new if r not in replaced]  # merged within this iteration
        widened = sum(1 for r in resolutions if r in replaced)
        # a simulator reports contact; a declared zone also demands the safety gap, so
        # near misses within it become cuts as well
        for res in _near_misses(graph, schedule, known):
            known.add(res)
            new.append(res)
        history.append(
            _iteration(
                objective, outcome, simulation.energy, len(simulation.collisions), len(new), widened
            )
        )
        merged = f" ({widened} earlier cut(s) widened)" if widened else ""
        say(
            f"{objective} MILP: {outcome.status.value}, cycle {outcome.cycle_time:.3f} s, "
            f"{len(simulation.collisions)} collision(s), {len(new)} new cut(s){merged}"
        )
        if not simulation.collisions and not new:
            return finished(outcome, StopReason.COLLISION_FREE, resolutions)
        if not new:
            return finished(outcome, StopReason.UNRESOLVABLE_COLLISION, resolutions)
        resolutions = [r for r in (*resolutions, *new) if r not in replaced]
        if options is not None and options.out_of_time():
            return finished(outcome, StopReason.TIME_LIMIT, resolutions)
    return finished(outcome, StopReason.ITERATION_LIMIT, resolutions)

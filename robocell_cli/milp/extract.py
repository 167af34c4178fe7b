"""Reading a schedule back from a solved model (time-domain values, s and J)."""

from __future__ import annotations

from dataclasses import replace

from robocell_cli.cell.graph import CellGraph
from robocell_cli.energy.sources import MOTORS_ON, VertexEnergy, idle_options, speed_map
from robocell_cli.milp.build import BuiltModel
from robocell_cli.milp.result import SolveResult
from robocell_cli.schedule import RobotSchedule, Schedule, ScheduledVertex
from robocell_cli.schedule.energy import (
    chosen_draw,
    resting_power,
    robot_energy,
    vertex_energy,
)
from robocell_cli.schedule.model import resolution_entry


def _clean(x: float) -> float:
    # solver round-off: -1e-13 s is 0 s
    return 0.0 if abs(x) < 1e-9 else x


def cycle_time_of(built: BuiltModel, result: SolveResult) -> float:
    """omega of the solution: 1/tau for the time MILP, the fixed omega otherwise (s)."""
    if built.frame.tau is not None:
        return 1.0 / result.values[built.frame.tau.index]
    assert built.frame.omega is not None
    return built.frame.omega


def read_schedule(
    built: BuiltModel,
    graph: CellGraph,
    result: SolveResult,
    energy: dict[int, VertexEnergy] | None,
) -> Schedule:
    """The schedule of a solution; energies from ``energy`` where known (else ``None``)."""
    idle = idle_options(graph, energy) if energy is not None else {}
    values = result.values
    omega = cycle_time_of(built, result)
    scale = omega if built.frame.tau is not None else 1.0
    cell = graph.cell

    def val(var: object) -> float:
        return _clean(values[var.index] * scale)  # type: ignore[attr-defined]

    choices = built.variables.choices

    def chosen(kind: str, i: int, count: int) -> int:
        # the selection with the largest value (binaries: the one at 1)
        if count == 1:
            return 0
        table = choices.position if kind == "position" else choices.path
        picks = [sum(values[k] * c for k, c in table[(i, n)].terms.items()) for n in range(count)]
        return max(range(count), key=lambda n: picks[n])

    robots = []
    for robot in graph.robots:
        dummy = built.variables.vertices[robot.dummy]
        scheduled = []
        vertex_energies: list[float | None] = []
        path_of = {i: chosen("path", i, len(graph.vertices[i].paths)) for i in robot.vertices}
        successor_of = {graph.vertices[i].paths[t].tail: i for i, t in path_of.items()}
        for i in robot.vertices:
            xs = built.variables.vertices[i]
            gv = graph.vertices[i]
            movement = val(xs.movement)
            t = path_of[i]
            q = chosen("position", i, len(gv.positions))
            mapping = speed_map(cell, cell.find_vertex(gv.name).movement_data(gv.paths[t].label))
            base = choices.base_mode.get((i, q), MOTORS_ON)
            idle_mode = None if base == MOTORS_ON else base
            for (index, pos, mode), (pick, _time) in choices.idle.items():
                if index == i and pos == q and values[pick.index] > 0.5:
                    idle_mode = mode
            # a schedule names the alternatives of a robot that chooses (schedule format)
            position = path = successor = None
            if robot.alternative:
                path, position = gv.paths[t].label, gv.positions[q].name
                successor = graph.vertices[successor_of[i]].name
            if mapping is None:
                speed = cell.speed_limits.max
            else:
                lo, hi = mapping.duration_range
                speed = round(mapping.speed(min(max(movement, lo), hi)), 6)
            sv = ScheduledVertex(
                name=gv.name,
                start=val(xs.start),
                prior_wait=val(xs.prior_wait),
                movement=movement,
                post_wait=val(xs.post_wait),
                complementary_wait=val(xs.complementary_wait),
                speed=speed,
                idle_mode=idle_mode,
                position=position,
                path=path,
                successor=successor,
            )
            if energy is not None and i in energy:
                ve = energy[i]
                draw = chosen_draw(graph, i, ve, sv, idle)
                source = ve.paths[path_of[i]].source
                sv = replace(
                    sv,
                    energy=vertex_energy(sv, draw),
                    movement_energy=draw.movement_energy,
                    energy_source=source,
                )
            vertex_energies.append(sv.energy)
            scheduled.append(sv)
        initial_wait = val(dummy.post_wait)
        resting = None
        if energy is not None:
            resting = resting_power(graph, robot.index, scheduled[-1], energy)
        robots.append(
            RobotSchedule(
                name=robot.name,
                kind=robot.kind,
                cycle_start=val(dummy.start),
                initial_wait=initial_wait,
                vertices=tuple(scheduled),
                energy=robot_energy(initial_wait, vertex_energies, resting),
            )
        )
    resolutions = [resolution_entry(graph, r) for r in built.resolutions]
    return Schedule(
        cell=cell.name, cycle_time=omega, robots=tuple(robots), resolutions=tuple(resolutions)
    )

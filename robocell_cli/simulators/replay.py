"""The ``replay`` simulator: works from data a cell already carries (e.g. exported from
Process Simulate).

- Durations at a joint-speed limit: interpolated between the vertex's samples (linear in
  1/speed), or between its duration bounds at the cell's speed limits.
- Energies: interpolated between the samples' energies (linear in duration), or the cell's
  energy polynomial at that duration.
- Waiting power: the vertex's ``wait_power``; for a robot with alternatives, the chosen
  position's (and, for a prior wait, the chosen path's start position's).
- Alternatives: the chosen path's samples or bounds and energy profile.
- Collisions: whenever a schedule makes the two phases of a declared collision zone
  overlap in time, cyclically (the zones are the ground truth;
  :func:`robocell_cli.schedule.timeline.periodic_overlap`), and chose the zone's
  alternatives (a zone naming a position or path applies only when it is chosen).  The
  phases are the run's, except that a movement ending early by no more than the 0.01 %
  speed quantisation can cause ends as scheduled
  (:func:`robocell_cli.schedule.timeline.as_run_for_zones`; docs/simulators.md).
"""

from __future__ import annotations

from dataclasses import replace

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.model import Cell, Path, Vertex
from robocell_cli.energy.laurent import LaurentPolynomial
from robocell_cli.energy.sources import speed_map
from robocell_cli.energy.speed_map import SPEED_STEP, interpolate_energy
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.energy import VertexDraw, robot_energy, wait_energy
from robocell_cli.schedule.timeline import as_run, as_run_for_zones, periodic_overlap
from robocell_cli.simulators.base import (
    Collision,
    Measurement,
    SimulatedVertex,
    SimulationResult,
    SimulatorError,
)


class ReplaySimulator:
    """Replays the cell's own measurements (see the module docstring)."""

    name = "replay"

    def measures_energy(self, cell: Cell) -> bool:
        """True when every vertex has energy samples or an energy polynomial."""
        return all(v.has_energy_data for _, _, _, v in cell.iter_vertices())

    def _duration(self, cell: Cell, vertex: Vertex | Path, speed: float) -> float:
        """The replayed duration of a movement at ``speed`` %, s."""
        return self._movement(cell, vertex, speed)[0]

    def _movement(self, cell: Cell, vertex: Vertex | Path, speed: float) -> tuple[float, float]:
        """The replayed duration of a movement at ``speed`` % and the most the 0.01 %
        speed quantisation can have shortened it (:meth:`SpeedDurationMap.duration_resolution
        <robocell_cli.energy.speed_map.SpeedDurationMap.duration_resolution>`; 0 for a
        fixed duration), s."""
        if not vertex.measured:
            raise SimulatorError(
                f"replay: vertex {_name(vertex)!r} carries no samples or movement bounds to "
                "replay; a simulator that measures robot models (such as physics) is needed"
            )
        mapping = speed_map(cell, vertex)
        if mapping is None:
            return cell.duration_bounds(vertex)[0], 0.0
        lo, hi = mapping.speed_range
        if not lo - 1e-9 <= speed <= hi + 1e-9:
            raise SimulatorError(
                f"replay: vertex {_name(vertex)!r} has data for speed limits "
                f"{lo:g}-{hi:g} %, not {speed:g} %"
            )
        speed = min(max(speed, lo), hi)
        return float(mapping.duration(speed)), mapping.duration_resolution(speed, SPEED_STEP)

    def _energy(self, vertex: Vertex | Path, duration: float) -> float | None:
        samples = [s for s in vertex.samples or [] if s.energy is not None]
        if len(samples) >= 2:
            durations = [s.duration for s in samples]
            lo, hi = min(durations), max(durations)
            t = min(max(duration, lo), hi)
            energies = [float(s.energy) for s in samples if s.energy is not None]
            return float(interpolate_energy(durations, energies, t))
        if vertex.energy_profile is not None:
            return float(LaurentPolynomial(dict(vertex.energy_profile))(duration))
        return None

    def measure(self, cell: Cell, vertex: str, speed: float) -> Measurement:
        """Duration, energy and waiting powers of ``vertex`` at ``speed`` %."""
        try:
            v = cell.find_vertex(vertex)
        except KeyError:
            raise SimulatorError(f"replay: no vertex {vertex!r} in cell {cell.name!r}") from None
        duration = self._duration(cell, v, speed)
        power = v.wait_power
        return Measurement(
            vertex=vertex,
            speed=speed,
            duration=duration,
            energy=self._energy(v, duration),
            power_before=power.before if power else None,
            power_after=power.after if power else None,
        )

    def measure_path(
        self,
        cell: Cell,
        vertex: str,
        path: str,
        speed: float,
        position: str | None = None,
    ) -> Measurement:
        """Duration, energy and waiting powers of the path labelled ``path`` into
        ``vertex`` at ``speed`` %, from the path's own data (waiting powers at
        ``position``, the path's ``to_position`` by default)."""
        try:
            v = cell.find_vertex(vertex)
            data = v.movement_data(path)
        except KeyError:
            raise SimulatorError(
                f"replay: no path {path!r} into vertex {vertex!r} in cell {cell.name!r}"
            ) from None
        if isinstance(data, Vertex):
            raise SimulatorError(f"replay: vertex {vertex!r} has no paths")
        duration = self._duration(cell, data, speed)
        try:
            powers = _wait_powers(cell, v, path, position or data.to_position)
        except KeyError:
            powers = None
        return Measurement(
            vertex=vertex,
            speed=speed,
            duration=duration,
            energy=self._energy(data, duration),
            power_before=powers[0] if powers else None,
            power_after=powers[1] if powers else None,
        )

    def run(self, cell: Cell, schedule: Schedule) -> SimulationResult:
        """Run a schedule: movements take their replayed durations, waits fill the rest."""
        graph = build_graph(cell)
        omega = schedule.cycle_time
        vertices = []
        robots = {r.name: r for r in cell.robots}
        # the schedule as a zone check sees it run: replayed movements (held to the schedule
        # where only the speed quantisation shortened them), waits filling the rest
        run_robots = []
        robot_energies: list[float | None] = []
        for robot in schedule.robots:
            energies: list[float | None] = []
            run_vertices = []
            for sv in robot.vertices:
                v = cell.find_vertex(sv.name)
                try:
                    data = v.movement_data(sv.path)
                    powers = _wait_powers(cell, v, sv.path, sv.position)
                except KeyError as exc:
                    raise SimulatorError(f"replay: {exc.args[0]}") from None
                speed = sv.speed if sv.speed is not None else cell.speed_limits.max
                duration, resolution = self._movement(cell, data, speed)
                energy = self._energy(data, duration)
                ran = as_run(sv, duration)
                run_vertices.append(as_run_for_zones(sv, duration, resolution, omega))
                idle_power = None
                if sv.idle_mode is not None and robot.name in robots:
                    position = None
                    if v.positions is not None:
                        k = v.position_index(sv.position)
                        position = v.positions[k] if k is not None else None
                    idle_power = robots[robot.name].idle_mode_power(v, sv.idle_mode, position)
                waits = None
                if powers is not None:
                    after = powers[1] if idle_power is None else idle_power
                    draw = VertexDraw(energy or 0.0, powers[0], after)
                    waits = wait_energy(ran, draw)
                energies.append(None if energy is None or waits is None else energy + waits)
                vertices.append(SimulatedVertex(sv.name, sv.start, duration, energy, waits))
            resting = None
            if robot.vertices:
                closing = robot.vertices[-1]
                last_powers = _wait_powers(
                    cell, cell.find_vertex(closing.name), closing.path, closing.position
                )
                resting = last_powers[1] if last_powers is not None else None
            robot_energies.append(robot_energy(robot.initial_wait, energies, resting))
            run_robots.append(replace(robot, vertices=tuple(run_vertices)))
        total: float | None = 0.0
        for e in robot_energies:
            total = None if e is None or total is None else total + e
        ran_schedule = Schedule(
            cell=schedule.cell,
            cycle_time=omega,
            robots=tuple(run_robots),
            resolutions=schedule.resolutions,
        )

        collisions = []
        for zone in graph.collision_zones:
            if not (
                ran_schedule.chose(graph, zone.first, zone.first_choice)
                and ran_schedule.chose(graph, zone.second, zone.second_choice)
            ):
                continue  # the zone names an alternative this schedule did not choose
            hit = periodic_overlap(
                ran_schedule.phase_interval(graph, zone.first, zone.first_phase),
                ran_schedule.phase_interval(graph, zone.second, zone.second_phase),
                omega,
            )
            if hit is not None:
                collisions.append(
                    Collision(
                        graph.vertices[zone.first].name,
                        zone.first_phase,
                        graph.vertices[zone.second].name,
                        zone.second_phase,
                        hit[0],
                        hit[1],
                    )
                )
        return SimulationResult(tuple(vertices), total, omega, tuple(collisions))


def _name(data: Vertex | Path) -> str:
    return data.name if isinstance(data, Vertex) else f"path {data.name or data.from_}"


def _wait_powers(
    cell: Cell, vertex: Vertex, path: str | None, position: str | None
) -> tuple[float, float] | None:
    """(P_N, P_W) of a vertex, W: its ``wait_power``, or by its chosen position and the
    chosen path's start position when it has positions; ``None`` where unknown."""
    if vertex.positions is None:
        if vertex.wait_power is None:
            return None
        return vertex.wait_power.before, vertex.wait_power.after
    k = vertex.position_index(position)
    if k is None:
        raise KeyError(f"vertex {vertex.name!r} has no position {position!r}")
    after = vertex.positions[k].wait_power
    before = vertex.wait_power.before if vertex.wait_power is not None else None
    if before is None:
        data = vertex.movement_data(path)
        source = cell.find_vertex(data.from_) if not isinstance(data, Vertex) else vertex
        if source.positions is None:
            before = source.wait_power.after if source.wait_power is not None else None
        else:
            from_position = data.from_position if not isinstance(data, Vertex) else None
            j = source.position_index(from_position)
            before = source.positions[j].wait_power if j is not None else None
    if before is None or after is None:
        return None
    return before, after


def factory(options: dict[str, str]) -> ReplaySimulator:
    """Registry factory (the replay simulator takes no options)."""
    if options:
        raise SimulatorError(f"replay takes no options, got {sorted(options)}")
    return ReplaySimulator()

"""The ``physics`` simulator: robocell's built-in stand-in for Process Simulate + KUKA KRC.

For every robot that has a ``model`` (a preset or inline parameters, see
``docs/physics.md``) it simulates the vertices itself with :mod:`robocell_cli.physics`:

- A vertex's movement starts at rest where the robot's previous vertex ended (the first
  vertex at the robot's ``home``, or, without one, where its last vertex ends) and goes
  through the ``joints`` of its operations (deg), each ``fine`` or ``coarse``; the last
  point is always approached fine.
- Duration, energy (controller ``krc``) and kinematic features at a joint-speed limit come
  from :func:`~robocell_cli.physics.motion.simulate_motion`, with the robot's payload at
  the tool centre point (with the model's payload inertia); the waiting powers before
  and after are the holding powers at the start and end pose
  (:func:`~robocell_cli.physics.energy.holding_power_w`).  With controller ``default`` it
  reports durations and features only (energy and powers ``None``).
- Running a schedule, every movement starts at its scheduled start and takes its
  simulated duration; the robot then waits at the end pose until the scheduled end of its
  W phase.  Wait energy is the holding power times the wait, or in an idle mode the
  mode's power: the robot model's ``brakes`` and ``bus-off`` modes are simulated (their
  power, and motors-on holding power when the wait is shorter than the mode's minimal
  idle time), other modes take the cell's power.  Collisions are found by sampling the
  cycle every ``collision_dt`` seconds and checking the robots' capsules
  (:mod:`robocell_cli.physics.collision`); each contact is reported as (vertex, phase,
  vertex, phase, interval), its sample interval widened by half a step on both sides.

Alternatives (docs/physics.md): a vertex with ``positions`` ends its movement at the chosen
position's ``joints`` (absent: its last operation's), and each of its ``paths`` is its own
movement, from where the path's ``from`` vertex ends (at the path's ``from_position``) through
the path's ``via`` points (absent: the vertex's operations before its last) to the pose of
its ``to_position``.  :meth:`PhysicsSimulator.measure_path` measures one path;
:meth:`PhysicsSimulator.run` simulates each vertex's chosen path from the chosen position,
waits at the chosen position's pose and checks collisions between those geometries.

Robots without a model and entities are delegated to the ``replay`` simulator (the cell's
own samples) and take no part in collision checks.

Options (``robocell ... --simulator physics --sim-option KEY=VALUE``): ``controller``
(``krc`` | ``default``), ``profile`` (``jerk_limited`` | ``trapezoidal``), ``dt`` (energy
integration step, s), ``collision_dt`` (s), ``clearance`` (m) and ``confirm_meshes``
(``true`` | ``false``: confirm hull contacts with the exact meshes, URDF cells).
"""

from __future__ import annotations

import json
import math
from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robocell_cli.cell.graph import DUMMY_SUFFIX
from robocell_cli.cell.model import Cell, Path, Phase, Robot, Vertex
from robocell_cli.physics.collision import PlacedRobot, RobotTimeline, check_collisions
from robocell_cli.physics.energy import holding_power_w
from robocell_cli.physics.kinematics import BasePose
from robocell_cli.physics.model import N_JOINTS, RobotModel
from robocell_cli.physics.motion import DEFAULT_DT_S, MotionResult, simulate_motion
from robocell_cli.physics.parameters import robot_model_from_dict
from robocell_cli.physics.presets import preset
from robocell_cli.physics.scene import ObstacleSpec, Scene
from robocell_cli.physics.trajectory import PROFILES, ProfileKind, Trajectory, ViaPoint
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.energy import VertexDraw
from robocell_cli.schedule.energy import wait_energy as vertex_wait_energy
from robocell_cli.schedule.timeline import as_run
from robocell_cli.simulators.base import (
    Collision,
    Measurement,
    PathFault,
    SimulatedVertex,
    SimulationResult,
    SimulatorError,
)
from robocell_cli.simulators.replay import ReplaySimulator

DEFAULT_COLLISION_DT_S = 0.02
"""Sampling step of the collision check over a cycle, s."""

CONTROLLERS = ("krc", "default")
"""``krc``: measures energy (like KUKA KRC); ``default``: durations and features only."""

_CACHE_LIMIT = 4096

FloatArray = NDArray[np.float64]
Pose = tuple[float, ...]


@dataclass(frozen=True)
class _VertexMotion:
    """What the physics simulator moves for one vertex."""

    start: Pose
    points: tuple[ViaPoint, ...]

    @property
    def end(self) -> Pose:
        return self.points[-1].joints_deg


@dataclass(frozen=True)
class _Interval:
    """A phase of a vertex on a robot's timeline, [start, end) in s (not wrapped)."""

    start: float
    end: float
    label: tuple[str, Phase]
    pose: Pose | None
    trajectory: Trajectory | None = None


class PhysicsSimulator:
    """Simulates robots with models physically (see the module docstring).

    Parameters
    ----------
    controller
        ``krc`` (energy-measuring) or ``default``.
    profile
        Motion profile, ``jerk_limited`` or ``trapezoidal``.
    dt_s
        Energy integration / sampling step, s.
    collision_dt_s
        Sampling step of collision checks, s.
    clearance_m
        Robots closer than this are in contact, m.
    confirm_meshes
        Confirm every contact of two collision hulls with the exact meshes (URDF robots
        and mesh obstacles; 28-77 ms a sample pair, so only where the hulls touch).
    """

    name = "physics"

    def __init__(
        self,
        *,
        controller: str = "krc",
        profile: ProfileKind = "jerk_limited",
        dt_s: float = DEFAULT_DT_S,
        collision_dt_s: float = DEFAULT_COLLISION_DT_S,
        clearance_m: float = 0.0,
        confirm_meshes: bool = False,
    ) -> None:
        if controller not in CONTROLLERS:
            raise SimulatorError(
                f"physics: controller must be one of {', '.join(CONTROLLERS)}, got {controller!r}"
            )
        if profile not in PROFILES:
            raise SimulatorError(
                f"physics: profile must be one of {', '.join(PROFILES)}, got {profile!r}"
            )
        for label, value in (("dt", dt_s), ("collision_dt", collision_dt_s)):
            if not (math.isfinite(value) and value > 0.0):
                raise SimulatorError(f"physics: {label} must be a positive number, got {value}")
        if not (math.isfinite(clearance_m) and clearance_m >= 0.0):
            raise SimulatorError(f"physics: clearance must be >= 0, got {clearance_m}")
        self.controller = controller
        self.profile: ProfileKind = profile
        self.dt_s = dt_s
        self.collision_dt_s = collision_dt_s
        self.clearance_m = clearance_m
        self.confirm_meshes = confirm_meshes
        self._replay = ReplaySimulator()
        self._models: dict[str, RobotModel] = {}
        self._results: dict[tuple[Any, ...], MotionResult] = {}
        self._scenes: dict[tuple[ObstacleSpec, ...], Scene] = {}

    # -- robots and their movements ------------------------------------------------------

    @staticmethod
    def has_model(robot: Robot) -> bool:
        """Whether the robot is simulated physically (a robot with a model)."""
        return robot.kind == "robot" and robot.model is not None

    def robot_model(self, robot: Robot) -> RobotModel:
        """The physical model of ``robot``.

        Raises
        ------
        SimulatorError
            If it has none or its parameters are invalid.
        """
        ref = robot.model
        if ref is None:
            raise SimulatorError(f"physics: robot {robot.name!r} has no model")
        if ref.urdf is not None:
            return self._urdf_model(robot)
        given = ref.parameters.model_dump(exclude_unset=True) if ref.parameters else None
        key = json.dumps({"preset": ref.preset, "parameters": given}, sort_keys=True)
        if key not in self._models:
            try:
                if ref.preset is not None:
                    self._models[key] = preset(ref.preset)
                else:
                    self._models[key] = robot_model_from_dict(ref.parameters or {})
            except ValueError as exc:
                raise SimulatorError(f"physics: robot {robot.name!r}: {exc}") from None
        return self._models[key]

    def _urdf_model(self, robot: Robot) -> RobotModel:
        """The model of a URDF robot, built once per URDF, drives and robot name."""
        ref = robot.model
        assert ref is not None and ref.urdf is not None and ref.drives is not None
        key = json.dumps(
            {
                "robot": robot.name,
                "urdf": str(ref.urdf.urdf_path),
                "packages": {k: str(v) for k, v in ref.urdf.package_dirs.items()},
                "source": ref.urdf.model_dump(mode="json"),
                "drives": ref.drives.model_dump(mode="json", exclude_unset=True),
            },
            sort_keys=True,
        )
        if key not in self._models:
            # imported here: Pinocchio and coal load only for cells with URDF robots
            from robocell_cli.physics.urdf import UrdfError, UrdfUnavailable
            from robocell_cli.physics.urdf_robot import urdf_robot_model

            try:
                self._models[key] = urdf_robot_model(robot.name, ref.urdf, ref.drives)
            except UrdfUnavailable as exc:
                raise SimulatorError(f"physics: robot {robot.name!r}: {exc}") from None
            except UrdfError as exc:
                raise SimulatorError(f"physics: robot {robot.name!r}: {exc}") from None
        return self._models[key]

    @staticmethod
    def _pose(robot: Robot, values: list[float], where: str) -> Pose:
        """A pose of the cell file (the controller's joint values, deg) as the model's joint
        angles: a URDF robot's through its ``controller_angles`` (sign and offset)."""
        ref = robot.model
        n = ref.n_joints if ref is not None and ref.n_joints is not None else N_JOINTS
        if len(values) != n:
            raise SimulatorError(
                f"physics: {where} has {len(values)} joint values; the model needs {n}"
            )
        if ref is None or ref.urdf is None or not ref.controller_angles:
            return tuple(float(v) for v in values)
        mapping = ref.controller_angles
        out = []
        for name, value in zip(ref.urdf.joint_names, values, strict=True):
            angle = mapping.get(name)
            out.append(float(value) if angle is None else angle.sign * value + angle.offset_deg)
        return tuple(out)

    def _points(self, robot: Robot, vertex: Vertex) -> tuple[ViaPoint, ...]:
        if not vertex.operations:
            raise SimulatorError(
                f"physics: vertex {vertex.name!r} lists no operations with joints to move to"
            )
        points = []
        for op in vertex.operations:
            if op.joints is None:
                raise SimulatorError(
                    f"physics: operation {op.name!r} of vertex {vertex.name!r} has no joints"
                )
            where = f"operation {op.name!r} of vertex {vertex.name!r}"
            points.append(ViaPoint(self._pose(robot, op.joints, where), op.zone))
        return tuple(points)

    def end_pose(self, robot: Robot, vertex: Vertex, position: str | None) -> Pose:
        """Where the movement into ``vertex`` ends: the joints of its position ``position``
        (the only one for ``None``) when it gives them, else its last operation's joints."""
        index = vertex.position_index(position)
        if vertex.positions is not None and index is None:
            raise SimulatorError(f"physics: vertex {vertex.name!r} has no position {position!r}")
        if index is not None and vertex.positions is not None:
            joints = vertex.positions[index].joints
            if joints is not None:
                name = vertex.positions[index].name
                where = f"position {name!r} of vertex {vertex.name!r}"
                return self._pose(robot, joints, where)
        return self._points(robot, vertex)[-1].joints_deg

    def _path_motion(self, robot: Robot, vertex: Vertex, path: Path) -> _VertexMotion:
        """The movement along ``path`` into ``vertex`` (see the module docstring)."""
        try:
            source = next(v for v in robot.vertices if v.name == path.from_)
        except StopIteration:
            raise SimulatorError(
                f"physics: path into {vertex.name!r} starts at unknown vertex {path.from_!r}"
            ) from None
        start = self.end_pose(robot, source, path.from_position)
        if path.via is not None:
            via = []
            for k, op in enumerate(path.via):
                where = f"via-point {k + 1} ({op.name!r}) of a path into {vertex.name!r}"
                if op.joints is None:
                    raise SimulatorError(f"physics: {where} has no joints")
                via.append(ViaPoint(self._pose(robot, op.joints, where), op.zone))
        else:
            via = list(self._points(robot, vertex)[:-1])
        end = ViaPoint(self.end_pose(robot, vertex, path.to_position), "fine")
        return _VertexMotion(start, (*via, end))

    def cycle_start_pose(self, robot: Robot) -> Pose:
        """Where the robot is at its cycle start: ``home``, else the end of its last vertex."""
        if robot.home is not None:
            return self._pose(robot, robot.home, f"home of robot {robot.name!r}")
        return self.end_pose(robot, robot.vertices[-1], None)

    def _motions(self, robot: Robot, start: Pose | None = None) -> dict[str, _VertexMotion]:
        """The movements of the vertices without paths, each from where the vertex before
        it in the list ends (the first from ``start``, default the cycle-start pose)."""
        start = self.cycle_start_pose(robot) if start is None else start
        out: dict[str, _VertexMotion] = {}
        for vertex in robot.vertices:
            points = self._points(robot, vertex)
            if vertex.positions is not None and len(vertex.positions) == 1:
                last = points[-1]
                end = self.end_pose(robot, vertex, None)
                points = (*points[:-1], ViaPoint(end, last.zone))
            if vertex.paths is None:
                out[vertex.name] = _VertexMotion(start, points)
            start = points[-1].joints_deg
        return out

    def _simulate(self, robot: Robot, motion: _VertexMotion, speed: float) -> MotionResult:
        model = self.robot_model(robot)
        payload = robot.model.payload if robot.model is not None else 0.0
        energy = self.controller == "krc"
        key = (id(model), motion, float(speed), payload, energy, self.profile, self.dt_s)
        cached = self._results.get(key)
        if cached is not None:
            return cached
        try:
            result = simulate_motion(
                model,
                motion.start,
                motion.points,
                speed,
                payload_kg=payload,
                measures_energy=energy,
                profile=self.profile,
                dt_s=self.dt_s,
            )
        except ValueError as exc:
            raise SimulatorError(f"physics: robot {robot.name!r}: {exc}") from None
        if len(self._results) >= _CACHE_LIMIT:
            self._results.clear()
        self._results[key] = result
        return result

    def _holding_power(self, robot: Robot, pose: Pose) -> float | None:
        if self.controller != "krc":
            return None
        payload = robot.model.payload if robot.model is not None else 0.0
        model = self.robot_model(robot)
        return holding_power_w(model, pose, payload_kg=payload, payload_com_m=model.tool_tcp_m)

    def _idle_power(self, robot: Robot, vertex: Vertex, mode: str, idle_s: float) -> float | None:
        """Power of idle ``mode`` during a wait of ``idle_s`` after ``vertex``, W.

        A mode the robot model has (``brakes``, ``bus-off``) is simulated: its power when
        the wait is at least the mode's minimal idle time, else ``None`` (the robot cannot
        enter it and stays motors-on).  Other modes take the cell's power; ``None`` where
        the cell forbids the mode.
        """
        if robot.idle_mode_power(vertex, mode) is None:
            return None
        if self.has_model(robot):
            simulated = self.robot_model(robot).idle_mode(mode)
            if simulated is not None:
                if idle_s + 1e-9 < simulated.min_idle_s:
                    return None
                return simulated.power_w
        return robot.idle_mode_power(vertex, mode)

    # -- the protocol --------------------------------------------------------------------

    def measures_energy(self, cell: Cell) -> bool:
        """True with controller ``krc`` when every vertex not simulated physically (entities,
        robots without a model) has energy data for the replay simulator."""
        if self.controller != "krc":
            return False
        return all(
            self.has_model(robot) or vertex.has_energy_data
            for _, _, robot, vertex in cell.iter_vertices()
        )

    def _measure(
        self, cell: Cell, robot: Robot, vertex: Vertex, speed: float
    ) -> tuple[Measurement, MotionResult | None]:
        if not self.has_model(robot):
            return self._replay.measure(cell, vertex.name, speed), None
        motion = self._motions(robot, self._measure_start_pose(robot))[vertex.name]
        result = self._simulate(robot, motion, speed)
        return _measurement(vertex.name, speed, result), result

    def measure_path(self, cell: Cell, vertex: str, path: str, speed: float) -> Measurement:
        """Simulate the path labelled ``path`` into ``vertex`` alone at ``speed`` (%).

        A robot without a model (or an entity) replays the path's own data.

        Raises
        ------
        SimulatorError
            On an unknown vertex or path, missing or wrongly sized joints, a pose outside
            the joint limits or a speed outside (0, 100] %.
        """
        owners = cell.vertex_robot()
        if vertex not in owners:
            raise SimulatorError(f"physics: no vertex {vertex!r} in cell {cell.name!r}")
        robot = owners[vertex]
        v = cell.find_vertex(vertex)
        try:
            data = v.movement_data(path)
        except KeyError:
            raise SimulatorError(f"physics: vertex {vertex!r} has no path {path!r}") from None
        if not isinstance(data, Path):
            raise SimulatorError(f"physics: vertex {vertex!r} has no paths")
        return self._measure_path(cell, robot, v, data, path, speed)[0]

    def _measure_path(
        self, cell: Cell, robot: Robot, vertex: Vertex, path: Path, label: str, speed: float
    ) -> tuple[Measurement, MotionResult | None]:
        if not self.has_model(robot):
            return self._replay.measure_path(cell, vertex.name, label, speed), None
        motion = self._path_motion(robot, vertex, path)
        result = self._simulate(robot, motion, speed)
        return _measurement(vertex.name, speed, result), result

    def measure(self, cell: Cell, vertex: str, speed: float) -> Measurement:
        """Simulate ``vertex`` alone at joint-speed limit ``speed`` (%).

        Raises
        ------
        SimulatorError
            On an unknown vertex, missing or wrongly sized joints, a pose outside the
            joint limits or a speed outside (0, 100] %.
        """
        owners = cell.vertex_robot()
        if vertex not in owners:
            raise SimulatorError(f"physics: no vertex {vertex!r} in cell {cell.name!r}")
        robot = owners[vertex]
        v = cell.find_vertex(vertex)
        if v.paths is not None and self.has_model(robot):
            raise SimulatorError(
                f"physics: vertex {vertex!r} has paths; measure one of them (measure_path)"
            )
        return self._measure(cell, robot, v, speed)[0]

    def run(self, cell: Cell, schedule: Schedule) -> SimulationResult:
        """Run a schedule: simulated movements at their scheduled starts, waits at the
        poses, energies, and the collisions found by sampling the cycle."""
        omega = schedule.cycle_time
        if not omega > 0.0:
            raise SimulatorError(f"physics: the schedule's cycle time must be > 0, got {omega}")
        robots = {r.name: r for r in cell.robots}
        vertices: list[SimulatedVertex] = []
        total: float | None = 0.0
        cycle_time = omega
        timelines: list[RobotTimeline] = []
        for rs in schedule.robots:
            robot = robots.get(rs.name)
            if robot is None:
                raise SimulatorError(f"physics: schedule robot {rs.name!r} is not in the cell")
            physical = self.has_model(robot)
            intervals: list[_Interval] = []
            start_pose = self._run_start_pose(cell, robot, rs) if physical else None
            motions = self._motions(robot, start_pose) if physical else {}
            # the dummy's initial wait, at the cycle-start pose
            initial_power: float | None
            if physical:
                assert start_pose is not None
                initial_power = self._holding_power(robot, start_pose)
                intervals.append(
                    _Interval(
                        rs.cycle_start,
                        rs.cycle_start + rs.initial_wait,
                        (robot.name + DUMMY_SUFFIX, "W"),
                        start_pose,
                    )
                )
            else:
                initial_power = _replayed_initial_power(robot, rs)
            if rs.initial_wait > 0.0:
                total = (
                    None
                    if initial_power is None or total is None
                    else (total + initial_power * rs.initial_wait)
                )
            for sv in rs.vertices:
                try:
                    vertex = cell.find_vertex(sv.name)
                except KeyError:
                    raise SimulatorError(
                        f"physics: schedule vertex {sv.name!r} is not in the cell"
                    ) from None
                speed = sv.speed if sv.speed is not None else cell.speed_limits.max
                if vertex.paths is not None:
                    path = self._chosen_path(vertex, sv.path)
                    if physical:
                        motions[sv.name] = self._path_motion(robot, vertex, path)
                    measurement, result = self._measure_path(
                        cell, robot, vertex, path, sv.path or "", speed
                    )
                else:
                    measurement, result = self._measure(cell, robot, vertex, speed)
                duration = measurement.duration
                idle_after = max(sv.end - sv.start - duration, 0.0)
                idle_power = (
                    self._idle_power(robot, vertex, sv.idle_mode, idle_after)
                    if sv.idle_mode is not None
                    else None
                )
                after = measurement.power_after if idle_power is None else idle_power
                wait_energy = None
                if measurement.power_before is not None and after is not None:
                    draw = VertexDraw(0.0, measurement.power_before, after)
                    wait_energy = vertex_wait_energy(as_run(sv, duration), draw)
                if measurement.energy is None or wait_energy is None or total is None:
                    total = None
                else:
                    total += measurement.energy + wait_energy
                vertices.append(
                    SimulatedVertex(sv.name, sv.start, duration, measurement.energy, wait_energy)
                )
                end = max(sv.end, sv.start + duration)
                cycle_time = max(cycle_time, end - rs.cycle_start)
                if physical and result is not None:
                    motion = motions[sv.name]
                    intervals.extend(
                        [
                            _Interval(
                                sv.start - sv.prior_wait, sv.start, (sv.name, "N"), motion.start
                            ),
                            _Interval(
                                sv.start,
                                sv.start + duration,
                                (sv.name, "M"),
                                None,
                                result.trajectory,
                            ),
                            _Interval(sv.start + duration, end, (sv.name, "W"), motion.end),
                        ]
                    )
            if physical:
                assert start_pose is not None
                timelines.append(self._timeline(robot, intervals, start_pose, omega))
        scene = self._scene(cell)
        collisions = self._collisions(scene, timelines, omega)
        faults = self._faults(scene, timelines, omega)
        return SimulationResult(
            tuple(vertices), total, cycle_time, tuple(collisions), tuple(faults)
        )

    @staticmethod
    def _chosen_path(vertex: Vertex, label: str | None) -> Path:
        """The path of ``vertex`` the schedule chose (its label), as a simulator error."""
        try:
            data = vertex.movement_data(label)
        except KeyError:
            raise SimulatorError(
                f"physics: the schedule chose path {label!r} into {vertex.name!r}, "
                "which it does not have"
            ) from None
        assert isinstance(data, Path)
        return data

    def _measure_start_pose(self, robot: Robot) -> Pose:
        """The cycle-start pose for measuring alone: ``home``, else where the last vertex
        ends (at its first position when it has several: a path then starts elsewhere)."""
        last = robot.vertices[-1]
        if robot.home is None and len(last.positions or []) > 1:
            assert last.positions is not None
            return self.end_pose(robot, last, last.positions[0].name)
        return self.cycle_start_pose(robot)

    def _run_start_pose(self, cell: Cell, robot: Robot, rs: Any) -> Pose:
        """The cycle-start pose of ``robot`` running schedule ``rs``: ``home``, else where
        its last vertex ends (at the position the schedule chose for it)."""
        if robot.home is not None or not robot.has_alternatives:
            return self.cycle_start_pose(robot)
        last = robot.vertices[-1]
        chosen = next((sv.position for sv in rs.vertices if sv.name == last.name), None)
        return self.end_pose(robot, last, chosen)

    # -- collisions ------------------------------------------------------------------------

    def _sample_times(self, omega: float) -> FloatArray:
        steps = max(1, math.ceil(omega / self.collision_dt_s - 1e-9))
        return np.arange(steps, dtype=float) * (omega / steps)

    def _timeline(
        self, robot: Robot, intervals: list[_Interval], start_pose: Pose, omega: float
    ) -> RobotTimeline:
        times = self._sample_times(omega)
        n = times.size
        poses = np.full((n, self.robot_model(robot).n_joints), np.nan)
        labels: list[tuple[str, Phase] | None] = [None] * n
        for interval in intervals:
            length = interval.end - interval.start
            if length <= 0.0:
                continue
            offset = np.mod(times - interval.start, omega)
            covered = offset < length if length < omega else np.ones(n, dtype=bool)
            if not np.any(covered):
                continue
            if interval.trajectory is not None:
                poses[covered] = np.degrees(interval.trajectory.sample(offset[covered]).q)
            else:
                poses[covered] = interval.pose
            for index in np.flatnonzero(covered).tolist():
                labels[index] = interval.label
        known = [k for k in range(n) if labels[k] is not None]
        if not known:
            poses[:] = start_pose
            labels = [(robot.name + DUMMY_SUFFIX, "W")] * n
        else:
            # samples in no phase (gaps in the schedule): the robot stays where it was
            first = known[0]
            for step in range(1, n + 1):
                k = (first + step) % n
                if labels[k] is None:
                    prev = (k - 1) % n
                    labels[k] = labels[prev]
                    poses[k] = poses[prev]
        base = robot.base
        placed = PlacedRobot(
            robot.name,
            self.robot_model(robot),
            BasePose(base.x, base.y, base.z, base.yaw) if base is not None else BasePose(),
        )
        final_labels: list[Hashable] = [label for label in labels]
        return RobotTimeline(placed, poses, final_labels)

    def _scene(self, cell: Cell) -> Scene | None:
        """The coal scene of a cell with URDF robots or obstacles (``None``: capsules)."""
        urdf = any(r.model is not None and r.model.urdf is not None for r in cell.robots)
        if not urdf and not cell.obstacles:
            return None
        specs = [
            ObstacleSpec(
                ob.name,
                (ob.box[0], ob.box[1], ob.box[2]) if ob.box is not None else None,
                ob.mesh_path,
                (ob.pose.x, ob.pose.y, ob.pose.z, ob.pose.roll, ob.pose.pitch, ob.pose.yaw),
            )
            for ob in cell.obstacles
        ]
        # built once per set of obstacles: the loop runs a schedule every iteration and a
        # mesh obstacle's hull is read from its file
        key = tuple(specs)
        if key not in self._scenes:
            from robocell_cli.physics.urdf import UrdfError, UrdfUnavailable

            try:
                self._scenes[key] = Scene(
                    specs, self.clearance_m, confirm_with_meshes=self.confirm_meshes
                )
            except (UrdfUnavailable, UrdfError) as exc:
                raise SimulatorError(f"physics: obstacles: {exc}") from None
        return self._scenes[key]

    def _faults(
        self, scene: Scene | None, timelines: list[RobotTimeline], omega: float
    ) -> list[PathFault]:
        """Contacts of each robot with the obstacles and with itself (URDF robots)."""
        if scene is None:
            return []
        times = self._sample_times(omega)
        half = 0.5 * (omega / times.size)
        out = []
        for timeline in timelines:
            for fault in scene.faults(timeline, times):
                vertex, phase = _vertex_phase(fault.label)
                start, end = fault.t_start - half, fault.t_end + half
                if start < 0.0:
                    start, end = start + omega, end + omega
                out.append(PathFault(fault.robot, vertex, phase, fault.obstacle, start, end))
        return out

    def _collisions(
        self, scene: Scene | None, timelines: list[RobotTimeline], omega: float
    ) -> list[Collision]:
        if len(timelines) < 2:
            return []
        times = self._sample_times(omega)
        contacts = check_collisions(
            timelines,
            times,
            cycle_time_s=omega,
            clearance_m=self.clearance_m,
            distance=None if scene is None else scene.distance(),
        )
        half = 0.5 * (omega / times.size)
        out = []
        for contact in contacts:
            first, first_phase = _vertex_phase(contact.label_a)
            second, second_phase = _vertex_phase(contact.label_b)
            start, end = contact.t_start - half, contact.t_end + half
            if start < 0.0:
                start, end = start + omega, end + omega
            out.append(Collision(first, first_phase, second, second_phase, start, end))
        return out


def _replayed_initial_power(robot: Robot, rs: Any) -> float | None:
    """Power of the dummy's initial wait of a robot the replay simulator stands in for, W:
    its last vertex's waiting power P_W (at the position the schedule chose for it)."""
    last = robot.vertices[-1]
    if last.positions is None:
        return last.wait_power.after if last.wait_power else None
    chosen = next((sv.position for sv in rs.vertices if sv.name == last.name), None)
    index = last.position_index(chosen)
    return last.positions[index].wait_power if index is not None else None


def _vertex_phase(label: Hashable) -> tuple[str, Phase]:
    """A timeline label back as (vertex, phase)."""
    if isinstance(label, tuple) and len(label) == 2 and label[1] in ("N", "M", "W"):
        return str(label[0]), label[1]
    raise SimulatorError(f"physics: unexpected timeline label {label!r}")  # pragma: no cover


def _float_option(options: dict[str, str], key: str, default: float) -> float:
    if key not in options:
        return default
    try:
        return float(options[key])
    except ValueError:
        raise SimulatorError(
            f"physics: option {key} must be a number, got {options[key]!r}"
        ) from None


OPTIONS = ("controller", "profile", "dt", "collision_dt", "clearance", "confirm_meshes")
"""Option keys the factory accepts."""


def factory(options: dict[str, str]) -> PhysicsSimulator:
    """Registry factory; see the module docstring for the options.

    Raises
    ------
    SimulatorError
        On an unknown option or a bad value.
    """
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise SimulatorError(
            f"physics: unknown option(s) {', '.join(unknown)}; known: {', '.join(OPTIONS)}"
        )
    profile = options.get("profile", "jerk_limited")
    if profile not in PROFILES:
        raise SimulatorError(
            f"physics: profile must be one of {', '.join(PROFILES)}, got {profile!r}"
        )
    return PhysicsSimulator(
        controller=options.get("controller", "krc"),
        profile=profile,
        dt_s=_float_option(options, "dt", DEFAULT_DT_S),
        collision_dt_s=_float_option(options, "collision_dt", DEFAULT_COLLISION_DT_S),
        clearance_m=_float_option(options, "clearance", 0.0),
        confirm_meshes=_bool_option(options, "confirm_meshes"),
    )


def _bool_option(options: dict[str, str], key: str) -> bool:
    value = options.get(key, "false").lower()
    if value not in ("true", "false"):
        raise SimulatorError(f"physics: {key} must be true or false, got {options[key]!r}")
    return value == "true"


def _measurement(vertex: str, speed: float, result: MotionResult) -> Measurement:
    """What :meth:`PhysicsSimulator.measure` reports of a simulated movement (s, J, W)."""
    return Measurement(
        vertex=vertex,
        speed=speed,
        duration=result.duration_s,
        energy=result.energy_j,
        power_before=result.holding_power_start_w,
        power_after=result.holding_power_end_w,
        features=result.features.as_dict(),
    )

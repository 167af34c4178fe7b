"""Collision checks of a cell with URDF robots or obstacles: coal geometry over a cycle.

A cell whose robots are all built-in arms and which has no obstacles is checked with the
capsules of :mod:`~robocell_cli.physics.collision` (numpy only).  As soon as one robot is a
URDF robot or the cell has an obstacle, every robot's geometry goes through coal
(:mod:`robocell_cli.physics.urdf.collision`): a URDF robot's collision meshes (or their
hulls), a built-in arm's capsules as coal capsules, the obstacles' boxes and meshes.

Robot against robot gives the contacts the loop turns into cuts (the same
:func:`~robocell_cli.physics.collision.check_collisions`); robot against obstacle and a URDF
robot against itself give :class:`Fault` runs, which no schedule avoids.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robocell_cli.physics.collision import PlacedRobot, RobotTimeline, contact_runs

FloatArray = NDArray[np.float64]
DistanceFunction = Callable[[PlacedRobot, FloatArray, PlacedRobot, FloatArray], FloatArray]


@dataclass(frozen=True)
class ObstacleSpec:
    """An obstacle as the cell gives it: a box (full extents, m) or a mesh file, and its pose
    (x, y, z in m; roll, pitch, yaw in deg)."""

    name: str
    box_m: tuple[float, float, float] | None
    mesh_file: Path | None
    pose: tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class Fault:
    """A robot within the clearance of an obstacle (``obstacle`` its name) or of itself
    (``None``) over the samples ``[t_start, t_end]`` of one label (s)."""

    robot: str
    label: Hashable
    obstacle: str | None
    t_start: float
    t_end: float
    min_distance_m: float


class Scene:
    """The coal geometry of a cell's robots and obstacles, built once per simulation.

    Raises
    ------
    robocell_cli.physics.urdf.UrdfUnavailable
        Without the optional extra ``robocell[urdf]``.
    """

    def __init__(
        self,
        obstacles: Sequence[ObstacleSpec],
        clearance_m: float,
        *,
        confirm_with_meshes: bool = False,
    ) -> None:
        from robocell_cli.physics.urdf import require
        from robocell_cli.physics.urdf.collision import Obstacle

        require()
        self.clearance_m = clearance_m
        self.confirm_with_meshes = confirm_with_meshes
        self.obstacles = tuple(
            Obstacle(
                name=spec.name,
                geometry="box" if spec.box_m is not None else "mesh",
                size_m=spec.box_m,
                mesh_file=spec.mesh_file,
                pose=(
                    *spec.pose[:3],
                    math.radians(spec.pose[3]),
                    math.radians(spec.pose[4]),
                    math.radians(spec.pose[5]),
                ),
            )
            for spec in obstacles
        )
        self._bodies: dict[tuple[Any, ...], Any] = {}

    def body(self, robot: PlacedRobot) -> Any:
        """The coal body of a placed robot (cached)."""
        # by what places it (a scene outlives the run's PlacedRobot objects; the simulator
        # keeps each model alive, so its id is stable)
        key = (robot.name, id(robot.model), robot.base)
        if key not in self._bodies:
            from robocell_cli.physics.urdf.arm import UrdfArm
            from robocell_cli.physics.urdf.collision import CapsuleBody, UrdfBody

            rigid = robot.model.rigid_body
            self._bodies[key] = (
                UrdfBody.placed(rigid, robot.base)
                if isinstance(rigid, UrdfArm)
                else CapsuleBody.of(robot)
            )
        return self._bodies[key]

    def distance(self) -> DistanceFunction:
        """Robot-robot surface distances (``+inf`` where beyond the clearance), for
        :func:`~robocell_cli.physics.collision.check_collisions`."""
        from robocell_cli.physics.urdf.collision import pair_distances

        def distance(a: PlacedRobot, q_a: FloatArray, b: PlacedRobot, q_b: FloatArray) -> Any:
            return pair_distances(
                self.body(a),
                q_a,
                self.body(b),
                q_b,
                clearance_m=self.clearance_m,
                confirm_with_meshes=self.confirm_with_meshes,
            )

        return distance

    def faults(self, timeline: RobotTimeline, times_s: FloatArray) -> list[Fault]:
        """Runs of samples in which the robot touches an obstacle or itself."""
        from robocell_cli.physics.urdf.collision import (
            UrdfBody,
            obstacle_distances,
            self_distances,
        )

        robot = timeline.robot
        body = self.body(robot)
        q = timeline.poses_rad(times_s)
        found: list[Fault] = []
        if self.obstacles:
            distance, which = obstacle_distances(
                body,
                q,
                self.obstacles,
                clearance_m=self.clearance_m,
                confirm_with_meshes=self.confirm_with_meshes,
            )
            names = [self.obstacles[k].name if k >= 0 else None for k in which.tolist()]
            found += self._runs(robot.name, timeline.labels, times_s, distance, names)
        if isinstance(body, UrdfBody):
            distance = self_distances(
                body, q, clearance_m=self.clearance_m, confirm_with_meshes=self.confirm_with_meshes
            )
            found += self._runs(
                robot.name, timeline.labels, times_s, distance, [None] * len(times_s)
            )
        return found

    def _runs(
        self,
        robot: str,
        labels: Sequence[Hashable],
        times: FloatArray,
        distance: FloatArray,
        obstacles: list[str | None],
    ) -> list[Fault]:
        flags = np.asarray(distance < self.clearance_m, dtype=bool)
        keys = [(label, obstacle) for label, obstacle in zip(labels, obstacles, strict=True)]
        return [
            Fault(
                robot,
                keys[start][0],
                keys[start][1],
                float(times[start]),
                float(times[stop]),
                float(distance[start : stop + 1].min()),
            )
            for start, stop in contact_runs(flags, keys)
        ]

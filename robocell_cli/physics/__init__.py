"""Built-in physics simulator of robot cells (a stand-in for Process Simulate + KUKA KRC).

Pure numpy, vectorised over time samples (but the declared parameters):

* :mod:`~robocell_cli.physics.model`: the robot model types (6-axis arms, specs, idle modes);
* :mod:`~robocell_cli.physics.kuka_like`: the KUKA-like builder and the spec's validation;
* :mod:`~robocell_cli.physics.presets`: the four presets, as data;
* :mod:`~robocell_cli.physics.robot_parameters`: a cell file's inline parameters, declared
  (pydantic only; the cell format uses it);
* :mod:`~robocell_cli.physics.parameters`: models from a cell file's parameters;
* :mod:`~robocell_cli.physics.kinematics`: forward kinematics, base placement;
* :mod:`~robocell_cli.physics.dynamics`: recursive Newton-Euler inverse dynamics, drives;
* :mod:`~robocell_cli.physics.trajectory`: synchronised PTP motion with blends;
* :mod:`~robocell_cli.physics.energy`: electrical power, DC bus, brake resistor, holding;
* :mod:`~robocell_cli.physics.collision`: capsule collision checks over a cycle;
* :mod:`~robocell_cli.physics.motion`: the high-level "simulate a movement" API.

See ``docs/physics.md`` for the equations, assumptions and parameter sources.

Every name is imported on first use (module ``__getattr__``), so importing one module of
the package (e.g. :mod:`~robocell_cli.physics.robot_parameters`, which the cell format
uses) does not load the numerics.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from robocell_cli.physics.collision import (
        Contact,
        PlacedRobot,
        RobotTimeline,
        check_collisions,
        robot_capsules,
        robot_distances,
        segment_distances,
    )
    from robocell_cli.physics.dynamics import (
        drive_torques,
        gravity_torques,
        inverse_dynamics,
    )
    from robocell_cli.physics.energy import PowerTrace, holding_power_w, power_trace
    from robocell_cli.physics.kinematics import BasePose, link_frames, tcp_positions
    from robocell_cli.physics.motion import (
        DEFAULT_DT_S,
        STANDARD_SPEED_LIMITS_PCT,
        KinematicFeatures,
        MotionResult,
        simulate_motion,
        simulate_speed_limits,
    )
    from robocell_cli.physics.robots import (
        PRESET_NAMES,
        Capsule,
        JointSpec,
        KukaLikeSpec,
        LinkSpec,
        RobotModel,
        build_kuka_like_robot,
        preset,
        resolve_robot_model,
        robot_model_from_dict,
    )
    from robocell_cli.physics.trajectory import (
        Trajectory,
        TrajectorySample,
        ViaPoint,
        plan_motion,
    )

_EXPORTS: dict[str, str] = {
    "Contact": "robocell_cli.physics.collision",
    "PlacedRobot": "robocell_cli.physics.collision",
    "RobotTimeline": "robocell_cli.physics.collision",
    "check_collisions": "robocell_cli.physics.collision",
    "robot_capsules": "robocell_cli.physics.collision",
    "robot_distances": "robocell_cli.physics.collision",
    "segment_distances": "robocell_cli.physics.collision",
    "drive_torques": "robocell_cli.physics.dynamics",
    "PowerTrace": "robocell_cli.physics.energy",
    "holding_power_w": "robocell_cli.physics.energy",
    "power_trace": "robocell_cli.physics.energy",
    "BasePose": "robocell_cli.physics.kinematics",
    "link_frames": "robocell_cli.physics.kinematics",
    "tcp_positions": "robocell_cli.physics.kinematics",
    "gravity_torques": "robocell_cli.physics.dynamics",
    "inverse_dynamics": "robocell_cli.physics.dynamics",
    "DEFAULT_DT_S": "robocell_cli.physics.motion",
    "STANDARD_SPEED_LIMITS_PCT": "robocell_cli.physics.motion",
    "KinematicFeatures": "robocell_cli.physics.motion",
    "MotionResult": "robocell_cli.physics.motion",
    "simulate_motion": "robocell_cli.physics.motion",
    "simulate_speed_limits": "robocell_cli.physics.motion",
    "PRESET_NAMES": "robocell_cli.physics.robots",
    "Capsule": "robocell_cli.physics.robots",
    "JointSpec": "robocell_cli.physics.robots",
    "KukaLikeSpec": "robocell_cli.physics.robots",
    "LinkSpec": "robocell_cli.physics.robots",
    "RobotModel": "robocell_cli.physics.robots",
    "build_kuka_like_robot": "robocell_cli.physics.robots",
    "preset": "robocell_cli.physics.robots",
    "resolve_robot_model": "robocell_cli.physics.robots",
    "robot_model_from_dict": "robocell_cli.physics.robots",
    "Trajectory": "robocell_cli.physics.trajectory",
    "TrajectorySample": "robocell_cli.physics.trajectory",
    "ViaPoint": "robocell_cli.physics.trajectory",
    "plan_motion": "robocell_cli.physics.trajectory",
}

__all__ = [
    "DEFAULT_DT_S",
    "PRESET_NAMES",
    "STANDARD_SPEED_LIMITS_PCT",
    "BasePose",
    "Capsule",
    "Contact",
    "JointSpec",
    "KinematicFeatures",
    "KukaLikeSpec",
    "LinkSpec",
    "MotionResult",
    "PlacedRobot",
    "PowerTrace",
    "RobotModel",
    "RobotTimeline",
    "Trajectory",
    "TrajectorySample",
    "ViaPoint",
    "build_kuka_like_robot",
    "check_collisions",
    "drive_torques",
    "gravity_torques",
    "holding_power_w",
    "inverse_dynamics",
    "link_frames",
    "plan_motion",
    "power_trace",
    "preset",
    "resolve_robot_model",
    "robot_capsules",
    "robot_distances",
    "robot_model_from_dict",
    "segment_distances",
    "simulate_motion",
    "simulate_speed_limits",
    "tcp_positions",
]


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name]), name)

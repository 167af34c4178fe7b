"""Estimated energy profiles for the energy MILP (thesis 4.5, the "no controller" branch).

For every real vertex of a cell, the estimator needs only what a default controller
measures: the movement at 10 % and 100 % (and at any other limit the model's features
name), its duration and kinematic features (:attr:`Measurement.features`).  The model
predicts ``E_dmin, E_dmax, E*, d*`` and :func:`~robocell_cli.energy.profiles.estimator_profile`
turns them into the profile (4.8) on ``[d_min, d_max]``, the durations measured at 100 %
and 10 %.  Its right-hand slope is the waiting power before and after the vertex (section
4.5), and its segments are the MILP's cuts.

Besides the measurements a model may read

* robot columns (payload, rated payload, reach, joint limits): from the robot's physical
  ``model`` in the cell (a preset or inline parameters) and its ``payload``;
* pose columns (``dsin_a2``, ...): from the joint positions of the vertex's start (the end
  of the robot's previous vertex; for the first one its ``home``, else the end of its last
  vertex, as the physics simulator moves it) and of its last operation.

Vertices of entities (turntables, conveyors) are not robot movements: they keep the cell's
own profile or samples.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.model import Cell, Robot, Vertex
from robocell_cli.energy.profiles import (
    PiecewiseLinearProfile,
    default_tolerance,
    estimator_profile,
    make_profile,
)
from robocell_cli.energy.sources import EnergyModel, EnergySource, VertexEnergy, vertex_polynomial
from robocell_cli.errors import EnergyDataError
from robocell_cli.errors import EstimatorError as EstimatorError
from robocell_cli.estimator.features import (
    FAST_PCT,
    POSE_FEATURES,
    ROBOT_COLUMNS,
    SLOW_PCT,
    VIA_DISTANCE,
    at,
    pose_features,
)
from robocell_cli.estimator.model import EstimatorModel, Prediction, load_model
from robocell_cli.simulators.base import Measurement, Simulator


def _resolve(model: EstimatorModel | str | Path | None) -> EstimatorModel:
    if isinstance(model, EstimatorModel):
        return model
    return load_model(model)


def measurement_columns(measurements: Mapping[float, Measurement]) -> dict[str, float]:
    """Columns of a vertex's measurements (limit % -> measurement).

    ``duration_s@L`` from :attr:`Measurement.duration`, every other feature ``name`` as
    ``name@L``, except the Euclidean distance (``tcp_via_distance_m``), which does not
    depend on the limit.
    """
    out: dict[str, float] = {}
    for limit, m in sorted(measurements.items()):
        out[at("duration_s", limit)] = float(m.duration)
        for name, value in m.features.items():
            if name == "duration_s":
                continue
            if name == VIA_DISTANCE:
                out.setdefault(VIA_DISTANCE, float(value))
            else:
                out[at(name, limit)] = float(value)
    return out


def robot_feature_columns(robot: Robot) -> dict[str, float]:
    """Robot columns from the robot's physical model, or ``{}`` if it has none.

    Raises
    ------
    EstimatorError
        If its model parameters are invalid.
    """
    ref = robot.model
    if ref is None:
        return {}
    from robocell_cli.estimator.generate import robot_columns
    from robocell_cli.physics.robots import preset, robot_model_from_dict

    try:
        physical = (
            preset(ref.preset)
            if ref.preset is not None
            else robot_model_from_dict(ref.parameters or {})
        )
    except ValueError as exc:
        raise EstimatorError(f"robot {robot.name!r}: {exc}") from None
    return robot_columns(physical, ref.payload)


def _end_pose(vertex: Vertex) -> list[float] | None:
    if not vertex.operations:
        return None
    return vertex.operations[-1].joints


def vertex_poses(robot: Robot) -> dict[str, tuple[list[float], list[float]] | None]:
    """Start and end joint positions (deg) of each vertex of ``robot``, where the cell
    gives them (``None`` otherwise)."""
    out: dict[str, tuple[list[float], list[float]] | None] = {}
    previous = robot.home if robot.home is not None else _end_pose(robot.vertices[-1])
    for vertex in robot.vertices:
        end = _end_pose(vertex)
        out[vertex.name] = (previous, end) if previous is not None and end is not None else None
        previous = end
    return out


def _pose_columns(poses: tuple[list[float], list[float]] | None) -> dict[str, float]:
    if poses is None or len(poses[0]) != 6 or len(poses[1]) != 6:
        return {}
    values = pose_features(poses[0], poses[1])
    return {name: float(values[name][0]) for name in POSE_FEATURES}


def _missing_message(
    simulator: Simulator, model: EstimatorModel, vertex: str, robot: Robot, missing: list[str]
) -> str:
    robot_cols = [c for c in missing if c in ROBOT_COLUMNS]
    pose_cols = [c for c in missing if c in POSE_FEATURES]
    measured = [c for c in missing if c not in robot_cols and c not in pose_cols]
    parts = []
    if measured:
        parts.append(
            f"simulator {simulator.name!r} measured it without the feature(s) "
            f"{', '.join(measured)} (a simulator that reports kinematic features, such as "
            "'physics', is needed)"
        )
    if robot_cols:
        parts.append(f"robot {robot.name!r} has no physical model giving {', '.join(robot_cols)}")
    if pose_cols:
        parts.append(
            f"the cell gives no start and end joints (operations' joints, robot home) for "
            f"{', '.join(pose_cols)}"
        )
    return f"vertex {vertex!r}: the {model.kind!r} estimator cannot predict it: " + "; ".join(parts)


def vertex_columns(
    cell: Cell, simulator: Simulator, model: EstimatorModel, vertex: str
) -> dict[str, float]:
    """Every column the model needs for ``vertex``, measured and taken from the cell.

    Raises
    ------
    EstimatorError
        If a column is missing (naming the simulator and the features) or the movement
        takes as long at 10 % as at 100 %.
    """
    owners = cell.vertex_robot()
    robot = owners[vertex]
    measurements = {
        limit: simulator.measure(cell, vertex, limit) for limit in model.speed_limits_pct
    }
    columns = measurement_columns(measurements)
    columns.update(robot_feature_columns(robot))
    columns.update(_pose_columns(vertex_poses(robot).get(vertex)))
    missing = [c for c in model.columns if c not in columns]
    if missing:
        raise EstimatorError(_missing_message(simulator, model, vertex, robot, missing))
    return columns


def predict_vertex(model: EstimatorModel, columns: Mapping[str, float]) -> Prediction:
    """The model's prediction for one movement's columns."""
    return Prediction.from_arrays(model.predict({k: [v] for k, v in columns.items()}))


def vertex_profile(
    model: EstimatorModel, columns: Mapping[str, float], name: str | None = None
) -> tuple[PiecewiseLinearProfile, Prediction]:
    """The estimated profile (4.8) of one movement and the prediction it comes from.

    Raises
    ------
    EstimatorError
        If the durations at 100 % and 10 % are not ``0 < d_min < d_max`` or a prediction is
        not finite.
    """
    d_min = float(columns[at("duration_s", FAST_PCT)])
    d_max = float(columns[at("duration_s", SLOW_PCT)])
    label = f"vertex {name!r}" if name else "movement"
    if not 0.0 < d_min < d_max:
        raise EstimatorError(
            f"{label}: the estimator needs a movement that is slower at {SLOW_PCT:g} % than at "
            f"{FAST_PCT:g} %, measured {d_max:.6g} s and {d_min:.6g} s"
        )
    try:
        p = predict_vertex(model, columns)
        profile = estimator_profile(d_min, d_max, p.e_dmin, p.e_dmax, p.e_star, p.d_star, name=name)
    except ValueError as exc:
        raise EstimatorError(f"{label}: {exc}") from None
    return profile, p


def _cell_energy(cell: Cell, index: int, vertex: Vertex, dm: tuple[float, float]) -> VertexEnergy:
    """An entity vertex keeps the cell's own profile (as the measured source does)."""
    try:
        polynomial, fit = vertex_polynomial(cell, vertex)
    except EnergyDataError as exc:
        raise EstimatorError("; ".join(exc.problems)) from None
    if vertex.wait_power is None:
        raise EstimatorError(f"vertex {vertex.name!r}: no wait_power {{before, after}} (W)")
    profile = make_profile(polynomial, dm, name=vertex.name)
    return VertexEnergy.single(
        index,
        vertex.name,
        profile,
        profile.tangent_cuts(default_tolerance(profile)),
        float(vertex.wait_power.before),
        float(vertex.wait_power.after),
        "fit" if fit else "profile",
        fit,
    )


def estimated_energy(
    cell: Cell, simulator: Simulator, model: EstimatorModel | str | Path | None = None
) -> dict[int, VertexEnergy]:
    """Estimated energy of every real vertex of ``build_graph(cell)``.

    Parameters
    ----------
    cell
        The cell.
    simulator
        Measures the movements (durations and kinematic features; no energy needed).
    model
        An estimator model, a path to one, or ``None`` for the shipped model.

    Returns
    -------
    dict
        Graph vertex index -> :class:`VertexEnergy` with ``source="estimator"`` (entity
        vertices keep the cell's data: ``profile`` or ``fit``).

    Raises
    ------
    EstimatorError
        If a vertex cannot be estimated (the message names it, the simulator and the
        missing features).
    EstimatorModelError
        If the model file is invalid.
    """
    estimator = _resolve(model)
    graph = build_graph(cell)
    owners = cell.vertex_robot()
    out: dict[int, VertexEnergy] = {}
    for gv in graph.real_vertices:
        vertex = cell.find_vertex(gv.name)
        if owners[gv.name].kind == "entity":
            out[gv.index] = _cell_energy(cell, gv.index, vertex, (gv.dm_min, gv.dm_max))
            continue
        columns = vertex_columns(cell, simulator, estimator, gv.name)
        # a non-convex estimate becomes its lower convex envelope, with a warning
        profile, _ = vertex_profile(estimator, columns, gv.name)
        power = profile.right_slope
        out[gv.index] = VertexEnergy.single(
            gv.index, gv.name, profile, profile.tangent_cuts(), power, power, "estimator"
        )
    return out


def estimated_energy_source(
    simulator: Simulator, model: EstimatorModel | str | Path | None = None
) -> EnergySource:
    """An energy source for :func:`~robocell_cli.studies.experiment.run_experiment` (variant E2).

    The model is loaded (and validated) now; the returned callable estimates a cell with
    ``simulator`` (see :func:`estimated_energy`).
    """
    estimator = _resolve(model)

    def source(cell: Cell) -> EnergyModel:
        return EnergyModel("estimator", estimated_energy(cell, simulator, estimator))

    return source

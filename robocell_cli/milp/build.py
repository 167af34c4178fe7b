"""Builders of the time MILP (thesis 3.1) and the energy MILP (3.2).

Each builder creates the variables, adds every constraint family and sets the objective;
what is different between the two models is only the :class:`~.variables.Frame`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.energy.sources import EnergyModel, idle_options
from robocell_cli.milp import alternatives as alt
from robocell_cli.milp import constraints as c
from robocell_cli.milp.model import LinearModel
from robocell_cli.milp.objective import energy_objective, time_objective
from robocell_cli.milp.variables import Frame, ScheduleVariables, add_schedule_variables


@dataclass
class BuiltModel:
    """A model together with the variables needed to read a schedule back."""

    kind: Literal["time", "energy"]
    model: LinearModel
    variables: ScheduleVariables
    frame: Frame
    resolutions: tuple[Resolution, ...]


def robot_cycle_lower_bounds(graph: CellGraph) -> dict[str, float]:
    """Each robot's (and entity's) shortest own cycle, s: its vertices' shortest movements
    and minimal post-waits one after another; no cycle time of the cell is shorter than
    any of them."""
    return {
        robot.name: sum(graph.vertices[i].dm_min + graph.vertices[i].dw_min for i in robot.vertices)
        for robot in graph.robots
    }


def cycle_time_lower_bound(graph: CellGraph) -> float:
    """A valid lower bound on omega: the longest robot's minimal durations and waits, s
    (the largest of :func:`robot_cycle_lower_bounds`)."""
    return max(robot_cycle_lower_bounds(graph).values(), default=0.0)


def cycle_time_upper_bound(graph: CellGraph, resolutions: int = 0) -> float:
    """The longest cycle time the time MILP considers, s.

    Ten times the serial length (every movement at its slowest, every minimal post-wait,
    every link offset and two safety gaps per collision resolution, one after another)
    plus 1 s: a cell that runs at all runs within it, so a model that is feasible only for
    longer cycles (tau -> 0) is reported infeasible.
    """
    serial = sum(v.dm_max + v.dw_min for v in graph.real_vertices)
    serial += sum(link.offset for link in graph.links)
    serial += 2.0 * graph.safety_gap * resolutions
    return 10.0 * serial + 1.0


def _common_constraints(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    frame: Frame,
    resolutions: Iterable[Resolution],
    collision_big_m: float,
) -> None:
    c.robot_chains(model, graph, xs, frame)
    c.duration_bounds(model, graph, xs, frame)
    c.minimal_post_waits(model, graph, xs, frame)
    c.prior_waits(model, graph, xs)
    c.dummy_starts(model, graph, xs, frame)
    c.links(model, graph, xs, frame)
    c.stay_limits(model, graph, xs, frame)
    c.collision_resolutions(model, graph, xs, frame, resolutions, collision_big_m)
    # what a robot chooses (no rows for a robot that does not)
    alt.selection_rules(model, graph, xs.choices)
    alt.subtour_cuts(model, graph, xs.choices)
    alt.compatible_positions(model, graph, xs.choices)


def _collision_big_m(period: float, gap: float) -> float:
    """M of a conditional resolution (A17): omega + eps (see docs/model.md)."""
    return period + gap


def build_time_milp(graph: CellGraph, resolutions: Iterable[Resolution] = ()) -> BuiltModel:
    """The time MILP (3.1)-(3.25) in the transformed domain, tau = 1/omega."""
    model = LinearModel(f"time[{graph.cell.name}]")
    lower = cycle_time_lower_bound(graph)
    tau = model.add_var(
        "tau", 1.0 / cycle_time_upper_bound(graph), 1.0 / lower if lower > 0 else 1e6
    )
    frame = Frame(tau=tau)
    xs = add_schedule_variables(model, graph, frame, with_energy=False)
    resolutions = tuple(resolutions)
    tau_upper = model.variables[tau.index].ub
    big_m = _collision_big_m(1.0, graph.safety_gap * tau_upper)
    _common_constraints(model, graph, xs, frame, resolutions, big_m)
    time_objective(model, tau)
    return BuiltModel("time", model, xs, frame, resolutions)


def build_energy_milp(
    graph: CellGraph,
    omega: float,
    energy: EnergyModel,
    resolutions: Iterable[Resolution] = (),
) -> BuiltModel:
    """The energy MILP (3.27)-(3.49) at a fixed cycle time ``omega`` (s).

    Everything it needs of the energy is read here from ``energy`` (one object, whoever
    builds the model): each (vertex, path)'s tangents of its energy profile (3.37, A12) and
    P_N, each (vertex, position)'s P_W and idle modes, in W (the dummies wait at their
    robot's last vertex's).
    """
    if omega <= 0:
        raise ValueError(f"cycle time must be positive, got {omega} s")
    vertices = energy.vertices
    model = LinearModel(f"energy[{graph.cell.name}@{omega:g}s]")
    frame = Frame(omega=omega)
    xs = add_schedule_variables(model, graph, frame, with_energy=True)
    resolutions = tuple(resolutions)
    big_m = _collision_big_m(omega, graph.safety_gap)
    _common_constraints(model, graph, xs, frame, resolutions, big_m)
    c.energy_tangents(
        model, graph, xs, {(i, p.index): p.cuts for i, ve in vertices.items() for p in ve.paths}
    )
    wait_energy = c.waiting_energy(
        model,
        graph,
        xs,
        frame,
        {(i, q): w for i, ve in vertices.items() for q, w in enumerate(ve.position_powers)},
        {(i, p.index): p.power_before for i, ve in vertices.items() for p in ve.paths},
        idle_options(graph, vertices),
    )
    energy_objective(model, graph, xs, wait_energy)
    return BuiltModel("energy", model, xs, frame, resolutions)

"""The master MILP of an anytime run and the compact sub-MILP of a neighbourhood."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from robocell_cli.cell.graph import CellGraph, Resolution
from robocell_cli.energy.sources import (
    MOTORS_ON,
    EnergyModel,
    VertexEnergy,
)
from robocell_cli.milp.build import (
    BuiltModel,
    build_energy_milp,
)
from robocell_cli.milp.model import Constraint, Expr, LinearModel
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import (
    separating_shifts,
    time_tolerance,
)
from robocell_cli.solve.anytime.options import FEASIBILITY_TOLERANCE


@dataclass
class _Master:
    """The master energy MILP and what the search needs to know about its integers."""

    built: BuiltModel
    graph: CellGraph
    energy: dict[int, VertexEnergy]
    integers: list[int]
    """Indices of the integer variables."""
    vertices_of: dict[int, frozenset[int]]
    """Integer variable -> the graph vertices whose variables share its rows."""
    robots_of: dict[int, frozenset[int]]
    """Integer variable -> the robots of those vertices."""
    zone_of: dict[int, Resolution]
    """Order variable -> its collision resolution."""
    idle_pick: dict[int, bool]
    """Idle-mode pick binary -> whether it is the motors-on mode (the construction's)."""
    robot_vars: dict[int, list[int]]
    """Robot -> the indices of its vertices' continuous variables (s, dn, dm, dw, dc, E)."""
    rows_by_var: list[list[int]]
    """Variable -> the rows it appears in (every variable)."""
    auxiliary: frozenset[int]
    """Continuous variables that are not a vertex's (path parts, idle times, stays, ...)."""


def _energy_milp(
    graph: CellGraph,
    cycle_time: float,
    energy: dict[int, VertexEnergy],
    zones: Iterable[Resolution],
) -> BuiltModel:
    """The energy MILP at ``cycle_time`` s with the collision zones ``zones``."""
    return build_energy_milp(graph, cycle_time, EnergyModel("measured", energy), zones)


def _master(
    graph: CellGraph,
    cycle_time: float,
    energy: dict[int, VertexEnergy],
    zones: Iterable[Resolution],
) -> _Master:
    built = _energy_milp(graph, cycle_time, energy, zones)
    model = built.model
    vertex_of: dict[int, int] = {}
    robot_vars: dict[int, list[int]] = defaultdict(list)
    for i, vx in enumerate(built.variables.vertices):
        for var in (
            vx.start,
            vx.prior_wait,
            vx.movement,
            vx.post_wait,
            vx.complementary_wait,
            vx.energy,
        ):
            if var is not None:
                vertex_of[var.index] = i
                robot_vars[graph.vertices[i].robot].append(var.index)
    integers = [k for k, spec in enumerate(model.variables) if spec.integer]
    rows_by_var: list[list[int]] = [[] for _ in model.variables]
    for r, row in enumerate(model.constraints):
        for k in row.terms:
            rows_by_var[k].append(r)
    integer_set = set(integers)
    vertices_of: dict[int, frozenset[int]] = {}
    for k in integers:
        found: set[int] = set()
        auxiliary: set[int] = set()
        for r in rows_by_var[k]:
            for v in model.constraints[r].terms:
                if v in vertex_of:
                    found.add(vertex_of[v])
                elif v != k and v not in integer_set:
                    auxiliary.add(v)
        if not found:  # e.g. an idle pick: pick -> time in the mode -> the vertex's waits
            for u in auxiliary:
                for r in rows_by_var[u]:
                    found.update(vertex_of[v] for v in model.constraints[r].terms if v in vertex_of)
        vertices_of[k] = frozenset(found)
    zone_of = {var.index: res for res, var in built.variables.order.items()}
    idle_pick = {
        pick.index: mode == MOTORS_ON
        for (_, _, mode), (pick, _) in built.variables.choices.idle.items()
    }
    return _Master(
        built,
        graph,
        energy,
        integers,
        vertices_of,
        {k: frozenset(graph.vertices[v].robot for v in vs) for k, vs in vertices_of.items()},
        zone_of,
        idle_pick,
        dict(robot_vars),
        rows_by_var,
        frozenset(
            k for k, spec in enumerate(model.variables) if not spec.integer and k not in vertex_of
        ),
    )


def _order_value(master: _Master, res: Resolution, schedule: Schedule, k: int) -> float | None:
    """x_k that keeps the resolution's two rows for the schedule's times, or ``None``."""
    graph = master.graph
    omega = schedule.cycle_time
    lo, hi = separating_shifts(
        schedule.phase_interval(graph, res.first, res.first_phase),
        schedule.phase_interval(graph, res.second, res.second_phase),
        omega,
        graph.safety_gap,
        time_tolerance(omega),
    )
    spec = master.built.model.variables[k]
    value = max(lo, math.ceil(spec.lb))
    if value > min(hi, math.floor(spec.ub)):
        return None
    return float(value)


def _relaxed_order_value(
    master: _Master, res: Resolution, schedule: Schedule, k: int
) -> float | None:
    """x_k of a conditional zone that is switched off (a side's alternative not chosen).

    Its rows (A17) hold with the slack M >= (L_i + L_j)/2 + eps, so any integer x_k within
    a half of the middle shift ((b_i + eps - a_j) + (a_i + omega - b_j - eps)) / (2 omega)
    satisfies both: the nearest one, if within the variable's bounds.
    """
    graph = master.graph
    omega = schedule.cycle_time
    a_i, b_i = schedule.phase_interval(graph, res.first, res.first_phase)
    a_j, b_j = schedule.phase_interval(graph, res.second, res.second_phase)
    eps = graph.safety_gap
    middle = ((b_i + eps - a_j) + (a_i + omega - b_j - eps)) / (2.0 * omega)
    spec = master.built.model.variables[k]
    value = min(max(round(middle), math.ceil(spec.lb)), math.floor(spec.ub))
    return float(value)


def _row_ok(model: LinearModel, r: int, values: Sequence[float]) -> bool:
    row = model.constraints[r]
    lhs = sum(c * values[k] for k, c in row.terms.items())
    return row.lb - FEASIBILITY_TOLERANCE <= lhs <= row.ub + FEASIBILITY_TOLERANCE


def _repairable(master: _Master, k: int, values: list[float]) -> bool:
    """Whether some value of integer ``k`` satisfies all its rows (others as in ``values``).

    Sets ``values[k]`` to the first such value.
    """
    model = master.built.model
    spec = model.variables[k]
    lo, hi = math.ceil(spec.lb), math.floor(spec.ub)
    original = values[k]
    candidates = sorted(range(lo, hi + 1), key=lambda v: abs(v - original))
    for v in candidates:
        values[k] = float(v)
        if all(_row_ok(model, r, values) for r in master.rows_by_var[k]):
            return True
    values[k] = original
    return False


def _neighbourhood_model(
    master: _Master,
    incumbent: Sequence[float],
    free: set[int],
    moving: frozenset[int] | None,
    dropped: set[int],
) -> tuple[LinearModel, list[int]]:
    """The master with every variable but a neighbourhood's fixed at the incumbent's values.

    Free are the integer variables ``free``, the vertex variables of the robots ``moving``
    (of every robot when ``None``), and every auxiliary continuous variable that a row joins
    to a free one, directly or through other auxiliaries (a path's movement and energy, an
    idle mode's time).  The model has only the free variables as columns: a fixed
    variable's terms move into its rows' bounds and the objective's constant, and a row
    without a free variable (which the incumbent satisfies) is left out, as are the rows
    ``dropped`` (the lazy zones').  So the objective is the master's, and a solution with
    the incumbent's other values is a solution of the master (up to the dropped rows).

    Returns the model and the master's index of each of its columns.
    """
    model = master.built.model
    rows_by_var = master.rows_by_var
    columns_set = set(free)
    if moving is None:
        columns_set.update(k for ks in master.robot_vars.values() for k in ks)
    else:
        for robot in moving:
            columns_set.update(master.robot_vars.get(robot, ()))
    frontier = list(columns_set)
    auxiliary = master.auxiliary
    while frontier:
        k = frontier.pop()
        for r in rows_by_var[k]:
            if r in dropped:
                continue
            for u in model.constraints[r].terms:
                if u in auxiliary and u not in columns_set:
                    columns_set.add(u)
                    frontier.append(u)
    columns = sorted(columns_set)
    column_of = {k: i for i, k in enumerate(columns)}
    sub = LinearModel(f"{model.name}[neighbourhood]")
    sub.variables = [model.variables[k] for k in columns]
    rows = sorted({r for k in columns for r in rows_by_var[k]} - dropped)
    for r in rows:
        row = model.constraints[r]
        fixed_part = 0.0
        terms: dict[int, float] = {}
        for k, c in row.terms.items():
            if k in column_of:
                terms[column_of[k]] = c
            else:
                fixed_part += c * incumbent[k]
        # a new Constraint, not dataclasses.replace: this runs for every row of every
        # neighbourhood (replace took 3.6 of 84 profiled seconds of an L s1 search)
        sub.constraints.append(
            Constraint(row.name, terms, row.lb - fixed_part, row.ub - fixed_part)
        )
    objective = model.objective
    constant = objective.constant + sum(
        c * incumbent[k] for k, c in objective.terms.items() if k not in column_of
    )
    sub.set_objective(
        Expr({column_of[k]: c for k, c in objective.terms.items() if k in column_of}, constant),
        model.sense,
    )
    return sub, columns

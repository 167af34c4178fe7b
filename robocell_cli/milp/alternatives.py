"""Alternative positions, paths and orders (Bukata et al. 2017) in both MILPs.

Only robots with alternatives (``RobotCycle.alternative``) get these variables and
constraints; every other robot keeps the thesis's fixed chain, so cells without
alternatives build exactly the models they always did.  Notation (``docs/model.md``,
section *Alternatives*): x_iq picks position q of vertex i, y_it path t into i, and
w_ji = sum of y_it over the paths t of i leaving j (j immediately precedes i).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

from robocell_cli.cell.graph import (
    CellGraph,
    RobotCycle,
    compatible_position_pairs,
)
from robocell_cli.milp.constraints import IdleOptionLike, idle_split, successions
from robocell_cli.milp.model import Expr, LinearModel, total
from robocell_cli.milp.variables import (
    ChoiceVariables,
    Frame,
    ScheduleVariables,
)


def alternative_robots(graph: CellGraph) -> list[RobotCycle]:
    """The robots that choose positions, paths or their order."""
    return [r for r in graph.robots if r.alternative]


def selection_rules(model: LinearModel, graph: CellGraph, choices: ChoiceVariables) -> None:
    """One position, one path in, one path out, and paths that join the chosen positions.

    (A1) ``sum_q x_iq = 1``; (A2) ``sum_t y_it = 1`` over the paths into i;
    (A3) ``sum_{(i,t): tail(t) = j} y_it = 1`` over the paths leaving j;
    (A4) ``sum_{t into i, head position q} y_it = x_iq``;
    (A5) ``sum_{t leaving j from position p} y_it = x_jp``.
    (A4)/(A5) are the flow rules: the chosen path leaves the position chosen before it and
    reaches the one chosen after it.
    """
    for robot in alternative_robots(graph):
        leaving: dict[tuple[int, int], Expr] = {}
        out_of: dict[int, Expr] = {}
        for i in robot.vertices:
            v = graph.vertices[i]
            model.add_eq(
                f"one_position[{v.name}]",
                total(choices.position[(i, q)] for q in range(len(v.positions))),
                1.0,
            )
            model.add_eq(
                f"one_path_in[{v.name}]",
                total(choices.path[(i, t)] for t in range(len(v.paths))),
                1.0,
            )
            reaching: dict[int, Expr] = {}
            for p in v.paths:
                y = choices.path[(i, p.index)]
                reaching[p.head_position] = reaching.get(p.head_position, Expr()) + y
                key = (p.tail, p.tail_position)
                leaving[key] = leaving.get(key, Expr()) + y
                out_of[p.tail] = out_of.get(p.tail, Expr()) + y
            if len(v.positions) > 1:
                for q in range(len(v.positions)):
                    model.add_eq(
                        f"flow_in[{v.name},{q}]",
                        reaching.get(q, Expr()),
                        choices.position[(i, q)],
                    )
        for j in robot.vertices:
            v = graph.vertices[j]
            model.add_eq(f"one_path_out[{v.name}]", out_of.get(j, Expr()), 1.0)
            if len(v.positions) > 1:
                for q in range(len(v.positions)):
                    model.add_eq(
                        f"flow_out[{v.name},{q}]",
                        leaving.get((j, q), Expr()),
                        choices.position[(j, q)],
                    )


SUBTOUR_CUT_SIZE = 3
"""Largest vertex subset whose subtour-elimination inequality (A18) is added up front."""


def subtour_cuts(model: LinearModel, graph: CellGraph, choices: ChoiceVariables) -> None:
    """No chosen cycle within a small subset of a robot's vertices (valid inequalities).

    (A18) ``sum_{j, i in U} w_ji <= |U| - 1`` for every proper subset U of 2..3 vertices
    of one robot with at least |U| allowed successions inside it.  The timing rules (A6)-(A9)
    already exclude sub-cycles, but only through big-Ms that the LP relaxation barely
    feels: there fractional successions form 2- and 3-cycles (the assignment relaxation of
    the travelling-salesman problem).  These cuts close most of that gap.
    """
    for robot in alternative_robots(graph):
        w = successions(graph, robot, choices)
        inner: dict[int, set[int]] = {}
        for j, i in w:
            inner.setdefault(j, set()).add(i)
        # a proper subset only: the whole robot is the one cycle that must be chosen
        for size in range(2, min(SUBTOUR_CUT_SIZE, len(robot.vertices) - 1) + 1):
            for subset in itertools.combinations(robot.vertices, size):
                members = set(subset)
                arcs = [(j, i) for j in subset for i in inner.get(j, ()) if i in members]
                if len(arcs) < size:
                    continue
                names = ",".join(graph.vertices[k].name for k in subset)
                model.add_le(f"subtour[{names}]", total(w[a] for a in arcs), float(size - 1))


def waiting_energy(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    choices: ChoiceVariables,
    frame: Frame,
    idle: Mapping[tuple[int, int], Sequence[IdleOptionLike]],
) -> dict[int, Expr]:
    """Waiting energy of alternative robots by chosen position and path (energy MILP).

    (A13) W phase: ``dw_i + dc_i = sum_q u_iq``, ``dw_min_i*x_iq <= u_iq <= L_i*x_iq`` with
    ``L_i = min(omega, max_stay_i)``, energy ``sum_q P_iq*u_iq``; with idle modes m > 0 at
    position q, binaries z_iqm with ``sum_m z_iqm <= x_iq``, ``min_idle_m*z_iqm <= u_iqm <=
    L_i*z_iqm``, motors-on time ``u_iq0 <= L_i*(x_iq - sum_m z_iqm)`` (no binary), energy
    ``sum_m P_iqm*u_iqm``.  The base mode (no binary) is the cheapest of motors on and the
    modes with ``min_idle_m <= dw_min_i`` (always allowed); binaries only for the modes
    cheaper than it that need a longer stay but no more than L_i (the others are dominated
    or impossible).
    (A14) prior wait: ``dn_i = sum_t n_it``, ``n_it <= omega*y_it``, energy
    ``sum_t P(tail position of t)*n_it`` (P_N of a vertex with ``wait_power`` is that).
    (A15) the dummy waits at the closing vertex c's chosen position:
    ``dw_d = sum_q u_dq``, ``u_dq <= omega*x_cq``, energy ``sum_q P_cq*u_dq``.
    Returns the complete waiting energy of each vertex of these robots (dummies included).
    """
    out: dict[int, Expr] = {}
    period = frame.period
    for robot in alternative_robots(graph):
        for i in robot.vertices:
            v = graph.vertices[i]
            x = xs.vertices[i]
            cost = Expr()
            # W phase by position (and idle mode); L = min(omega, max_stay) and the minimal
            # post-wait bound each position's share (implied bounds, the perspective of
            # dw_min <= dw + dc <= L)
            limit = min(period, v.max_stay) if v.max_stay is not None else period
            low = 0.0 if v.is_entity else v.dw_min
            stay_parts: list[Expr] = []
            for pos in v.positions:
                sel = choices.position[(i, pos.index)]
                tag = f"{v.name},{pos.index}"
                options = idle.get((i, pos.index))
                if not options and len(v.positions) == 1:
                    stay_parts.append(x.post_wait + x.complementary_wait)
                    cost = cost + (x.post_wait + x.complementary_wait) * float(pos.power or 0.0)
                    continue
                split = idle_split(model, tag, options, sel, low, limit, float(pos.power or 0.0))
                if split.base_mode is not None:
                    choices.base_mode[(i, pos.index)] = split.base_mode
                for mode, pair in split.picks.items():
                    choices.idle[(i, pos.index, mode)] = pair
                share = split.share
                cost = cost + split.cost
                if low > 0:
                    model.add_le(f"stay_min[{tag}]", sel * low, share)
                stay_parts.append(share)
            if len(v.positions) > 1 or any((i, q) in idle for q in range(len(v.positions))):
                model.add_eq(
                    f"stay_split[{v.name}]", x.post_wait + x.complementary_wait, total(stay_parts)
                )
            # prior wait by path
            if v.prior_wait:
                if v.power_before is not None or len(v.paths) == 1:
                    p0 = v.paths[0]
                    before = v.power_before
                    if before is None:
                        before = graph.vertices[p0.tail].positions[p0.tail_position].power
                    cost = cost + x.prior_wait * float(before or 0.0)
                else:
                    parts = []
                    for p in v.paths:
                        n = model.add_var(f"prior[{v.name},{p.index}]", 0.0, period)
                        model.add_le(
                            f"prior_max[{v.name},{p.index}]", n, choices.path[(i, p.index)] * period
                        )
                        tail_power = graph.vertices[p.tail].positions[p.tail_position].power
                        cost = cost + n * float(tail_power or 0.0)
                        parts.append(Expr.of(n))
                    model.add_eq(f"prior_split[{v.name}]", x.prior_wait, total(parts))
            out[i] = cost
        # the dummy waits where the closing vertex's chosen position is
        closing = graph.vertices[robot.vertices[-1]]
        d = xs.vertices[robot.dummy]
        if len(closing.positions) == 1:
            out[robot.dummy] = d.post_wait * float(closing.positions[0].power or 0.0)
        else:
            cost = Expr()
            parts = []
            for pos in closing.positions:
                u = model.add_var(f"initial_wait[{robot.name},{pos.index}]", 0.0, period)
                sel = choices.position[(closing.index, pos.index)]
                model.add_le(f"initial_wait_max[{robot.name},{pos.index}]", u, sel * period)
                cost = cost + u * float(pos.power or 0.0)
                parts.append(Expr.of(u))
            model.add_eq(f"initial_wait_split[{robot.name}]", d.post_wait, total(parts))
            out[robot.dummy] = cost
    return out


def compatible_positions(model: LinearModel, graph: CellGraph, choices: ChoiceVariables) -> None:
    """Only allowed position pairs of two vertices (handovers).

    (A16) ``x_ap <= sum_{q: (p, q) allowed} x_bq`` and ``x_bq <= sum_{p: (p, q) allowed} x_ap``.
    """
    for (a, b), allowed in compatible_position_pairs(graph).items():
        va, vb = graph.vertices[a], graph.vertices[b]
        for p in range(len(va.positions)):
            partners = total(choices.position[(b, q)] for pp, q in allowed if pp == p)
            model.add_le(
                f"compatible[{va.name},{p}->{vb.name}]", choices.position[(a, p)], partners
            )
        for q in range(len(vb.positions)):
            partners = total(choices.position[(a, p)] for p, qq in allowed if qq == q)
            model.add_le(
                f"compatible[{vb.name},{q}->{va.name}]", choices.position[(b, q)], partners
            )

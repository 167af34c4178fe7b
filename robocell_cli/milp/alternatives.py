"""Alternative positions, paths and orders (Bukata et al. 2017) in both MILPs.

The families here bind only what a robot chooses: the selection rules, the subtour cuts
and the compatible positions have no rows for a robot that does not choose (its
selections are the constant 1), so a cell without alternatives builds exactly the
thesis's models.  The families written once for k alternatives (chains, durations,
tangents, waits, collisions) are in :mod:`~robocell_cli.milp.constraints`.

Notation (``docs/model.md``, section *Alternatives*): x_iq picks position q of vertex i,
y_it path t into i, and w_ji = sum of y_it over the paths t of i leaving j (j immediately
precedes i).
"""

from __future__ import annotations

import itertools

from robocell_cli.cell.graph import (
    CellGraph,
    RobotCycle,
    compatible_position_pairs,
)
from robocell_cli.milp.constraints import successions
from robocell_cli.milp.model import Expr, LinearModel, total
from robocell_cli.milp.variables import ChoiceVariables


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

"""Objectives of the two MILPs."""

from __future__ import annotations

from collections.abc import Mapping

from robocell_cli.cell.graph import CellGraph
from robocell_cli.milp.model import Expr, LinearModel, Var
from robocell_cli.milp.variables import ScheduleVariables


def time_objective(model: LinearModel, tau: Var) -> None:
    """(3.1) maximise tau = 1/omega (equivalent to minimising the cycle time omega)."""
    model.set_objective(tau, "max")


def energy_objective(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    wait_energy: Mapping[int, Expr],
) -> None:
    """(3.27) minimise ``sum_i P_N_i*dn_i + P_W_i*(dw_i + dc_i) + E_i`` (J per cycle).

    ``wait_energy`` gives each vertex's waiting terms (dummies included), priced by
    :func:`~robocell_cli.milp.constraints.waiting_energy`: the thesis's ``P_N*dn +
    P_W*(dw + dc)``, by idle mode and by chosen position and path where the cell has them.
    """
    total = Expr()
    for v in graph.vertices:
        x = xs.vertices[v.index]
        total = total + wait_energy[v.index]
        if x.energy is not None:
            total = total + x.energy
    model.set_objective(total, "min")

"""What a :class:`~robocell_cli.solve.result.Result` carries for its figures: the graph and
schedule it found (:func:`drawable`) and the energy data it was optimised with
(:func:`result_energies`).  The figures of a result read them from here, so nothing is
recomputed with another energy model."""

from __future__ import annotations

from collections.abc import Mapping

from robocell_cli.cell.graph import CellGraph
from robocell_cli.energy.sources import VertexEnergy
from robocell_cli.schedule import Schedule
from robocell_cli.solve.result import Result


def drawable(result: Result) -> tuple[CellGraph, Schedule]:
    """The result's graph and schedule.

    Raises
    ------
    ValueError
        If the result has no schedule (or no graph) to draw.
    """
    if result.schedule is None or result.graph is None:
        raise ValueError("the result has no schedule to draw")
    return result.graph, result.schedule


def result_energies(result: Result) -> Mapping[int, VertexEnergy] | None:
    """The vertex energies of the result's energy model (``None``: it has none, as a time
    optimum of a cell without energy data)."""
    return result.energy_model.vertices if result.energy_model is not None else None


def required_energies(result: Result, kind: str) -> Mapping[int, VertexEnergy]:
    """:func:`result_energies`, for a figure of ``kind`` that cannot do without them.

    Raises
    ------
    ValueError
        If the result has no energy model.
    """
    energies = result_energies(result)
    if not energies:
        raise ValueError(
            f"the result has no energy data to draw its {kind} from (optimised without an "
            "energy model, e.g. a time optimum of a cell without energy profiles)"
        )
    return energies

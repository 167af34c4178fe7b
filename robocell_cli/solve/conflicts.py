"""Why no cycle time works: a small set of conflicting constraints (a deletion filter).

When the time MILP (thesis 3.1-3.25) is infeasible, the constraints that can conflict with
one another beyond each robot's own chain are the links (3.9/3.10), the stay limits
(``max_stay``) and the collision resolutions in use.  The deletion filter drops them one at
a time and keeps a constraint only if the problem becomes feasible without it; what is left
is irreducible: it is infeasible, and removing any one member makes it feasible (Chinneck's
deletion filter, one time-MILP solve per candidate).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace

from robocell_cli.cell.graph import CellGraph, Resolution, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.milp.backends import DEFAULT_BACKEND, SolveInterrupted, SolveOptions
from robocell_cli.milp.result import SolveStatus
from robocell_cli.solve.optimise import InterruptedWithBest, optimise_time

DEFAULT_BUDGET_S = 30.0
"""Wall-clock budget of the filter, s; past it the set found so far is returned as is."""

MAX_CANDIDATES = 200
"""The filter is not run on more candidate constraints than this."""

Candidate = tuple[str, object]


def _variant(cell: Cell, kept: Sequence[Candidate]) -> Cell:
    """``cell`` with only the kept links and stay limits (vertices, hence indices, unchanged)."""
    links = {k for kind, k in kept if kind == "link"}
    stays = {k for kind, k in kept if kind == "stay"}
    robots = [
        robot.model_copy(
            update={
                "vertices": [
                    v
                    if (r, i) in stays or v.max_stay is None
                    else v.model_copy(update={"max_stay": None})
                    for i, v in enumerate(robot.vertices)
                ]
            }
        )
        for r, robot in enumerate(cell.robots)
    ]
    kept_links = [link for k, link in enumerate(cell.links) if k in links]
    variant = cell.model_copy(update={"links": kept_links, "robots": robots})
    variant._vertex_by_name = None  # the copy must not reuse the original's name index
    return variant


def _describe(cell: Cell, graph: CellGraph, candidate: Candidate) -> str:
    kind, key = candidate
    if kind == "link":
        assert isinstance(key, int)
        link = cell.links[key]
        return (
            f"links[{key}] ({link.from_} -> {link.to}, {link.type}, offset {link.offset:g} s, "
            f"height {link.height})"
        )
    if kind == "stay":
        assert isinstance(key, tuple)
        r, i = key
        vertex = cell.robots[r].vertices[i]
        return f"robots[{r}].vertices[{i}].max_stay ({vertex.name}: {vertex.max_stay:g} s)"
    assert isinstance(key, Resolution)
    return f"collision zone {graph.describe(key)}"


def conflicting_constraints(
    cell: Cell,
    resolutions: Sequence[Resolution] = (),
    solver: str = DEFAULT_BACKEND,
    options: SolveOptions | None = None,
    budget_s: float = DEFAULT_BUDGET_S,
) -> tuple[list[str], bool] | None:
    """An irreducible infeasible set of links, stay limits and resolutions.

    Parameters
    ----------
    cell
        The cell (with durations: after the initial simulations).
    resolutions
        The collision resolutions in use (indices of ``build_graph(cell)``).
    budget_s
        Wall-clock budget, s.

    Returns
    -------
    (descriptions, minimal) or None
        One description per constraint (``links[2] (A1 -> B2, ...)``), and whether the
        filter finished (the set is then irreducible); ``None`` when the cell is feasible
        without any of them, is not proven infeasible with all, or has too many.
    """
    graph = build_graph(cell)
    candidates: list[Candidate] = [("link", k) for k in range(len(cell.links))]
    candidates += [
        ("stay", (r, i))
        for r, robot in enumerate(cell.robots)
        for i, v in enumerate(robot.vertices)
        if v.max_stay is not None
    ]
    candidates += [("zone", res) for res in dict.fromkeys(resolutions)]
    if not candidates or len(candidates) > MAX_CANDIDATES:
        return None
    options = options or SolveOptions()
    started = time.monotonic()

    def infeasible(kept: Sequence[Candidate]) -> bool:
        left = max(1.0, budget_s - (time.monotonic() - started))
        limit = left if options.time_limit is None else min(options.time_limit, left)
        zones = [key for kind, key in kept if kind == "zone"]
        assert all(isinstance(z, Resolution) for z in zones)
        try:
            result = optimise_time(
                build_graph(_variant(cell, kept)),
                zones,  # type: ignore[arg-type]
                solver,
                replace(options, time_limit=limit),
                fastest_movements=False,
            )
        except InterruptedWithBest as stopped:
            # a schedule of a variant (constraints dropped) is no schedule of the cell
            raise SolveInterrupted(stopped.result) from stopped
        return result.status == SolveStatus.INFEASIBLE

    if not infeasible(candidates) or infeasible([]):
        return None  # not proven infeasible, or infeasible without any of them
    kept = list(candidates)
    minimal = True
    for candidate in candidates:
        if time.monotonic() - started > budget_s:
            minimal = False
            break
        trial = [c for c in kept if c != candidate]
        if infeasible(trial):
            kept = trial
    return [_describe(cell, graph, c) for c in kept], minimal

"""A robot's order graph (which vertex may follow which, from its paths): whether it has a
cycle through every vertex that closes at the last one (Bukata et al.'s alternative
orders), with the reason in words when it cannot (:mod:`~robocell_cli.cell.validate`'s
``alternative_problems`` states it at load)."""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

MAX_TOUR_CHECK = 20
"""Robots with more vertices than this skip the exact tour check (bitmask dynamic program,
2^n states); the necessary conditions of :func:`order_graph_obstacle` hold for every size,
and the MILP reports an order that passes them but has no tour as infeasible."""

_NAMES_SHOWN = 8
"""Vertex names an order-graph message lists before ``and N more``."""


def _listed(names: Sequence[str]) -> str:
    shown = ", ".join(repr(n) for n in names[:_NAMES_SHOWN])
    more = len(names) - _NAMES_SHOWN
    return shown + (f" and {more} more" if more > 0 else "")


def order_graph_obstacle(successors: dict[int, set[int]], names: Sequence[str]) -> str | None:
    """Why no cycle can visit every vertex once, from necessary conditions, or ``None``.

    Fast for any number of vertices (linear, and a bipartite matching), so that a free
    order too large for the exact check (:data:`MAX_TOUR_CHECK`) is still refused at load
    in the common cases, naming the vertices that cannot be placed:

    - every vertex needs a vertex that may follow it and one it may follow;
    - every vertex must be reachable from every other (strong connectivity);
    - every vertex needs a successor of its own: ``S`` vertices whose allowed successors
      are fewer than ``S`` cannot all be followed (Hall's condition for a cycle cover).
    """
    count = len(names)
    if count == 1:
        return None
    others = {k: successors.get(k, set()) - {k} for k in range(count)}
    predecessors: dict[int, set[int]] = {k: set() for k in range(count)}
    for tail, heads in others.items():
        for head in heads:
            predecessors[head].add(tail)
    dead_ends = [names[k] for k in range(count) if not others[k]]
    if dead_ends:
        return f"no vertex may follow {_listed(dead_ends)} (no path starts there)"
    unreached = [names[k] for k in range(count) if not predecessors[k]]
    if unreached:
        return f"{_listed(unreached)} may follow no vertex (no path leads into them)"
    trapped = _closed_part(others, count)
    if trapped is not None:
        rest = [names[k] for k in range(count) if k not in trapped]
        return (
            f"no path leads from {_listed([names[k] for k in sorted(trapped)])} back to "
            f"{_listed(rest)}"
        )
    crowded = _hall_violation(others, count)
    if crowded is not None:
        group, followers = crowded
        return (
            f"{_listed([names[k] for k in group])} may only be followed by "
            f"{_listed([names[k] for k in followers])}: {len(group)} vertices, "
            f"{len(followers)} successor(s)"
        )
    return None


def _closed_part(successors: dict[int, set[int]], count: int) -> set[int] | None:
    """A set of vertices, not all, that no edge leaves, or ``None`` if the graph is
    strongly connected.

    The vertices reachable from vertex 0 are such a set unless they are all; else those
    that reach vertex 0 (searched backwards) leave out the ones that cannot return, and
    the set reachable from one of those is closed."""

    def reach(start: int, edges: dict[int, set[int]]) -> set[int]:
        seen, stack = {start}, [start]
        while stack:
            for nxt in edges[stack.pop()]:
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        return seen

    forward = reach(0, successors)
    if len(forward) < count:
        return forward
    backward_edges: dict[int, set[int]] = {k: set() for k in range(count)}
    for tail, heads in successors.items():
        for head in heads:
            backward_edges[head].add(tail)
    backward = reach(0, backward_edges)
    if len(backward) == count:
        return None
    # a vertex that cannot return to 0: everything it reaches cannot either
    return reach(min(set(range(count)) - backward), successors)


def _hall_violation(
    successors: dict[int, set[int]], count: int
) -> tuple[list[int], list[int]] | None:
    """Vertices that cannot all have distinct successors, with those successors, or
    ``None`` when every vertex can be given its own (a cycle cover exists).

    A maximum matching of vertices to successors by augmenting paths, each searched
    breadth-first (no recursion, whatever the robot's size); from a vertex left
    unmatched, the vertices its alternating paths reach have one successor fewer than
    they are."""
    owner: dict[int, int] = {}  # successor -> the vertex it follows in the matching
    matched: dict[int, int] = {}  # vertex -> its successor in the matching
    for vertex in range(count):
        reached_from: dict[int, int] = {}  # successor -> the vertex it was reached from
        group, queue, free = {vertex}, deque([vertex]), None
        while queue and free is None:
            tail = queue.popleft()
            for head in sorted(successors[tail]):
                if head in reached_from:
                    continue
                reached_from[head] = tail
                if head not in owner:
                    free = head
                    break
                if owner[head] not in group:
                    group.add(owner[head])
                    queue.append(owner[head])
        if free is None:  # every successor reached is taken by a vertex of the group
            return sorted(group), sorted(reached_from)
        head = free
        while True:  # flip the path: each vertex on it takes the successor it reached
            tail = reached_from[head]
            previous = matched.get(tail)
            owner[head], matched[tail] = tail, head
            if tail == vertex or previous is None:
                break
            head = previous
    return None


def has_closing_tour(successors: dict[int, set[int]], count: int) -> bool:
    """Whether a directed cycle visits all ``count`` vertices once (vertex ``count - 1``,
    the closing one, included): a Hamiltonian cycle, by dynamic programming over subsets."""
    if count == 1:
        return True
    if count > MAX_TOUR_CHECK:
        return True
    start = count - 1
    full = (1 << count) - 1
    # reach[mask] = set of vertices at which a path from start visiting mask can end
    frontier: dict[int, set[int]] = {1 << start: {start}}
    for _ in range(count - 1):
        nxt: dict[int, set[int]] = {}
        for mask, ends in frontier.items():
            for end in ends:
                for head in successors.get(end, ()):
                    if not mask & (1 << head):
                        nxt.setdefault(mask | (1 << head), set()).add(head)
        frontier = nxt
    return any(start in successors.get(end, ()) for end in frontier.get(full, ()))

"""The time problem at a fixed cycle time as a CP-SAT model (the construction's model).

Stated natively for CP-SAT rather than translated from the MILP (docs/model.md, "Anytime
solve", step 1):

- times are integers of :data:`TICKS_PER_SECOND`, each relative to its robot's cycle start
  (an integer variable; 0 for the first robot in the model, and in anchored cells);
- a robot's order is a circuit (``AddCircuit``) whose arcs are its allowed successions,
  each arc the sum of the paths that make it; an arc chosen makes the next vertex begin
  where the last one left.  The cycle is filled (one equality), and, redundant but what
  makes the search fast, its vertices do not overlap within it (``AddNoOverlap``);
- positions, paths, compatible positions, duration bounds and stay limits as the MILPs
  state them ((A1)-(A5), (A10), (A16));
- links as linear rows (3.9)/(3.10) and the event links;
- collision zones as the two rows of (3.14)-(3.22) with an integer shift, enforced by the
  alternatives their sides name (A17).

The model may hold some robots' orders (their other arcs false) and may leave the zones
out; :mod:`~robocell_cli.solve.anytime.cpsat` decides which, step by step.

**Rounding is safe.**  With omega the cycle time, the model's cycle has ``n =
floor(omega * TICKS_PER_SECOND)`` ticks, and every tick is read back stretched by ``f =
omega / (n / TICKS_PER_SECOND) >= 1``.  Lower bounds (durations, waits, offsets of links,
the safety gap) are rounded up; upper bounds are rounded down after dividing by f.  Every
row is then satisfied by the stretched solution in seconds, exactly: rows between times
scale with f, lower bounds only grow, upper bounds were shrunk by f.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ortools.sat.python import cp_model

from robocell_cli.cell.graph import (
    CellGraph,
    Choice,
    GraphLink,
    Resolution,
    compatible_position_pairs,
)
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.model import RobotSchedule, ScheduledVertex

TICKS_PER_SECOND = 1000
"""Time resolution of the model: 1 ms."""

Choices = dict[tuple[str, int, int], float]
"""(kind, graph vertex, index) -> 0 or 1, for every position x_iq and path y_it."""

Order = set[tuple[int, int]]
"""A robot's chosen successions (j, i): j is done just before i (graph indices)."""


class InfeasibleRounding(Exception):
    """The cycle time or the tick rounding leaves a vertex no duration."""


@dataclass(frozen=True)
class _VertexTimes:
    """A vertex's integer variables, in ticks relative to its robot's cycle start."""

    begin: cp_model.IntVar
    """Start of the prior wait (phase N)."""
    prior_wait: cp_model.IntVar
    movement: cp_model.IntVar
    post_wait: cp_model.IntVar
    complementary_wait: cp_model.IntVar
    end: cp_model.IntVar
    """End of the W phase: the robot leaves."""
    interval: cp_model.IntervalVar
    """[begin, end): the vertex's share of its robot's cycle."""

    @property
    def start(self) -> cp_model.LinearExpr:
        return self.begin + self.prior_wait

    @property
    def movement_end(self) -> cp_model.LinearExpr:
        return self.begin + self.prior_wait + self.movement


class TimeModel:
    """The CP-SAT model of the cell's time problem at one cycle time.

    Parameters
    ----------
    graph
        The cell.
    cycle_time
        omega, s.
    robots
        The robots in the model (graph robot indices); links and zones count only between
        two of them.
    orders
        Robot -> the order it must keep (its other successions are excluded).
    zones
        Whether the collision zones are in the model.

    Raises
    ------
    ValueError
        If the cycle time is shorter than a tick.
    InfeasibleRounding
        If a vertex has no duration that fits (the cycle time is far too short).
    """

    def __init__(
        self,
        graph: CellGraph,
        cycle_time: float,
        robots: frozenset[int],
        orders: dict[int, Order] | None = None,
        zones: bool = True,
    ) -> None:
        self.graph = graph
        self.cycle_time = cycle_time
        self.robots = robots
        self.orders = orders or {}
        self.ticks = math.floor(cycle_time * TICKS_PER_SECOND)
        if self.ticks <= 0:
            raise ValueError(f"cycle time too short for the model: {cycle_time} s")
        self.stretch = cycle_time / (self.ticks / TICKS_PER_SECOND)
        self.model = cp_model.CpModel()
        self._true = self.model.new_constant(1)
        self._zero = self.model.new_constant(0)
        self.path: dict[tuple[int, int], cp_model.IntVar] = {}
        self.position: dict[tuple[int, int], cp_model.IntVar] = {}
        self.times: dict[int, _VertexTimes] = {}
        self.offset: dict[int, cp_model.IntVar] = {}
        self.initial_wait: dict[int, cp_model.IntVar] = {}
        self.successor: dict[tuple[int, int], cp_model.IntVar] = {}
        for r in sorted(robots):
            self._robot(r)
        self._compatible_positions()
        for link in graph.links:
            if self._inside(link.tail) and self._inside(link.head):
                self._link(link)
        if zones:
            for number, zone in enumerate(graph.collision_zones):
                if self._inside(zone.first) and self._inside(zone.second):
                    self._zone(number, zone)

    # ---- rounding

    def low(self, seconds: float) -> int:
        """A lower bound in ticks, rounded up."""
        return math.ceil(seconds * TICKS_PER_SECOND - 1e-9)

    def high(self, seconds: float) -> int:
        """An upper bound in ticks, rounded down after the stretch."""
        return math.floor(seconds * TICKS_PER_SECOND / self.stretch + 1e-9)

    # ---- building

    def _inside(self, vertex: int) -> bool:
        return self.graph.vertices[vertex].robot in self.robots

    def _robot(self, r: int) -> None:
        graph, model, n = self.graph, self.model, self.ticks
        robot = graph.robots[r]
        if graph.anchored or r == min(self.robots):
            self.offset[r] = self._zero
        else:
            span = graph.shift_cycles * n
            self.offset[r] = model.new_int_var(-span, span, f"c[{robot.name}]")
        # in free cycles the dummy has no post-wait (its cycle start moves instead)
        self.initial_wait[r] = (
            model.new_int_var(0, n, f"w[{robot.name}]") if graph.anchored else self._zero
        )
        for i in robot.vertices:
            self._vertex(i)
        self._cycle(r)

    def _literals(self, count: int, name: str) -> list[cp_model.IntVar]:
        if count == 1:
            return [self._true]
        return [self.model.new_bool_var(f"{name},{k}]") for k in range(count)]

    def _vertex(self, i: int) -> None:
        """Selections (A1), (A2), (A4); durations (A10); waits, stays (3.6), (3.7)."""
        model, n = self.model, self.ticks
        v = self.graph.vertices[i]
        paths = self._literals(len(v.paths), f"y[{v.name}")
        positions = self._literals(len(v.positions), f"x[{v.name}")
        self.path.update(((i, p.index), lit) for p, lit in zip(v.paths, paths, strict=True))
        self.position.update(((i, q), lit) for q, lit in enumerate(positions))
        model.add_exactly_one(paths)
        model.add_exactly_one(positions)
        if len(positions) > 1:  # the chosen path reaches the chosen position
            for q, lit in enumerate(positions):
                model.add(
                    sum(y for p, y in zip(v.paths, paths, strict=True) if p.head_position == q)
                    == lit
                )
        low_m = min(self.low(p.dm_min) for p in v.paths)
        high_m = max(self.high(p.dm_max) for p in v.paths)
        if low_m > high_m:
            raise InfeasibleRounding(f"{v.name}: no movement duration fits")
        movement = model.new_int_var(low_m, high_m, f"dm[{v.name}]")
        if len(paths) > 1:
            for p, lit in zip(v.paths, paths, strict=True):
                low, high = self.low(p.dm_min), self.high(p.dm_max)
                model.add_linear_constraint(movement, low, high).only_enforce_if(lit)
        stay = self.high(v.max_stay) if v.max_stay is not None else n
        prior = model.new_int_var(0, n, f"dn[{v.name}]") if v.prior_wait else self._zero
        if v.is_entity:  # an entity has no post-wait (section 3.1.3)
            post = self._zero
        else:
            if self.low(v.dw_min) > stay:
                raise InfeasibleRounding(f"{v.name}: its minimal post-wait exceeds its stay")
            post = model.new_int_var(self.low(v.dw_min), stay, f"dw[{v.name}]")
        complementary = model.new_int_var(0, stay, f"dc[{v.name}]")
        model.add(post + complementary <= stay)
        begin = model.new_int_var(0, n, f"b[{v.name}]")
        end = model.new_int_var(0, n, f"e[{v.name}]")
        length = model.new_int_var(low_m, n, f"l[{v.name}]")
        model.add(length == prior + movement + post + complementary)
        interval = model.new_interval_var(begin, length, end, f"I[{v.name}]")
        self.times[i] = _VertexTimes(begin, prior, movement, post, complementary, end, interval)

    def _cycle(self, r: int) -> None:
        """The robot's order (its circuit), the filled cycle (A8), (A3)/(A5)."""
        graph, model, n = self.graph, self.model, self.ticks
        robot = graph.robots[r]
        closing = robot.vertices[-1]
        wait = self.initial_wait[r]
        times = [self.times[i] for i in robot.vertices]
        model.add(cp_model.LinearExpr.sum([t.interval.size_expr() for t in times]) + wait == n)
        model.add(self.times[closing].end == n)
        for t in times:
            model.add(t.begin >= wait)
        model.add_no_overlap([t.interval for t in times])
        arcs: dict[tuple[int, int], list[cp_model.IntVar]] = {}
        leaving: dict[tuple[int, int], list[cp_model.IntVar]] = {}
        for i in robot.vertices:
            for p in graph.vertices[i].paths:
                lit = self.path[(i, p.index)]
                arcs.setdefault((p.tail, i), []).append(lit)
                leaving.setdefault((p.tail, p.tail_position), []).append(lit)
        for j in robot.vertices:  # (A5): the path leaves the position chosen before it
            if len(graph.vertices[j].positions) > 1:
                for q in range(len(graph.vertices[j].positions)):
                    model.add(sum(leaving.get((j, q), [])) == self.position[(j, q)])
        # node 0 is the dummy, which stands for the closing vertex's successor (A9)
        node = {i: k + 1 for k, i in enumerate(robot.vertices)}
        circuit: list[tuple[int, int, cp_model.IntVar]] = [(node[closing], 0, self._true)]
        held = self.orders.get(r)
        for (j, i), lits in sorted(arcs.items()):
            arc = lits[0] if len(lits) == 1 else model.new_bool_var(f"w[{j}->{i}]")
            if len(lits) > 1:
                model.add(sum(lits) == arc)  # one path into i at most
            self.successor[(j, i)] = arc
            if held is not None and (j, i) not in held:
                model.add(arc == 0)
            head = self.times[i]
            if j == closing:
                circuit.append((0, node[i], arc))
                model.add(head.begin == wait).only_enforce_if(arc)
            else:
                circuit.append((node[j], node[i], arc))
                model.add(head.begin == self.times[j].end).only_enforce_if(arc)
        model.add_circuit(circuit)

    def _compatible_positions(self) -> None:
        """(A16): only allowed position pairs of two vertices."""
        for (a, b), allowed in compatible_position_pairs(self.graph).items():
            if not (self._inside(a) and self._inside(b)):
                continue
            for p in range(len(self.graph.vertices[a].positions)):
                partners = [self.position[(b, q)] for pp, q in allowed if pp == p]
                self.model.add_bool_or(partners).only_enforce_if(self.position[(a, p)])
            for q in range(len(self.graph.vertices[b].positions)):
                partners = [self.position[(a, p)] for p, qq in allowed if qq == q]
                self.model.add_bool_or(partners).only_enforce_if(self.position[(b, q)])

    def _absolute(self, i: int, relative: cp_model.LinearExpr) -> cp_model.LinearExpr:
        return self.offset[self.graph.vertices[i].robot] + relative

    def _event(self, i: int, which: str) -> cp_model.LinearExpr:
        t = self.times[i]
        relative = {"start": t.start, "end": t.movement_end}.get(which, t.end + 0)
        return self._absolute(i, relative)

    def _link(self, link: GraphLink) -> None:
        """(3.9)/(3.10) and the event links: ``event_j >= event_i + o_ij - h*omega``."""
        offset = self.low(link.offset) if link.offset >= 0 else -self.high(-link.offset)
        if link.type == "finish_to_start":
            t = self.times[link.tail]
            finished = t.movement_end + (0 if link.tail_is_entity else t.post_wait)
            tail = self._absolute(link.tail, finished)
            head = self._absolute(link.head, self.times[link.head].begin + 0)
        else:
            first, _, second = link.type.partition("_to_")
            tail, head = self._event(link.tail, first), self._event(link.head, second)
        self.model.add(tail + offset <= head + link.height * self.ticks)

    def _phase(self, i: int, phase: str) -> tuple[cp_model.LinearExpr, cp_model.LinearExpr]:
        v = self.graph.vertices[i]
        if v.is_dummy:
            start = self.offset[v.robot] + 0
            return start, start + (self.initial_wait[v.robot] if phase == "W" else 0)
        t = self.times[i]
        if phase == "N":
            return self._absolute(i, t.begin + 0), self._absolute(i, t.start)
        if phase == "M":
            return self._absolute(i, t.start), self._absolute(i, t.movement_end)
        return self._absolute(i, t.movement_end), self._absolute(i, t.end + 0)

    def _selected(self, i: int, choice: Choice) -> cp_model.IntVar:
        if not choice:
            return self._true
        kind, k = choice
        return (self.position if kind == "position" else self.path)[(i, k)]

    def _zone(self, number: int, zone: Resolution) -> None:
        """(3.14)-(3.22) with an integer shift k, (A17) where a side names an alternative."""
        n = self.ticks
        gap = self.low(self.graph.safety_gap)
        a_i, b_i = self._phase(zone.first, zone.first_phase)
        a_j, b_j = self._phase(zone.second, zone.second_phase)
        span = 2 * self.graph.shift_cycles + 1
        k = self.model.new_int_var(-span, span + 1, f"k[{number}]")
        chosen = [
            self._selected(zone.first, zone.first_choice),
            self._selected(zone.second, zone.second_choice),
        ]
        self.model.add(b_i + gap <= a_j + k * n).only_enforce_if(chosen)
        self.model.add(b_j + k * n + gap <= a_i + n).only_enforce_if(chosen)

    # ---- hints and solutions

    def add_hint(self, values: dict[str, int]) -> None:
        """Hint every variable named in ``values`` (a previous solve's solution)."""
        for index, var in enumerate(self.model.proto.variables):
            if var.name in values:
                self.model.add_hint(
                    self.model.get_int_var_from_proto_index(index), values[var.name]
                )

    def solution(self, solver: cp_model.CpSolver) -> dict[str, int]:
        """Every named variable's value (the next solve's hint)."""
        return {
            var.name: int(solver.value(self.model.get_int_var_from_proto_index(index)))
            for index, var in enumerate(self.model.proto.variables)
            if var.name
        }

    def order(self, solver: cp_model.CpSolver, r: int) -> Order:
        """Robot ``r``'s chosen successions."""
        return {
            arc
            for arc, lit in self.successor.items()
            if self.graph.vertices[arc[1]].robot == r and solver.boolean_value(lit)
        }

    def _seconds(self, solver: cp_model.CpSolver, ticks: cp_model.LinearExpr) -> float:
        return float(solver.value(ticks)) * self.stretch / TICKS_PER_SECOND

    def read(self, solver: cp_model.CpSolver) -> tuple[Schedule, Choices]:
        """The solution as a schedule in s (stretched) and its alternatives; every robot
        of the cell must be in the model."""
        graph = self.graph
        choices: Choices = {}
        robots = []
        for robot in graph.robots:
            offset = self.offset[robot.index]
            after = {j: i for j, i in self.order(solver, robot.index)}
            vertices = []
            for i in robot.vertices:
                v, t = graph.vertices[i], self.times[i]
                path = next(p for p in v.paths if solver.boolean_value(self.path[(i, p.index)]))
                position = v.positions[path.head_position]
                if v.chooses:
                    for p in v.paths:
                        choices[("path", i, p.index)] = 1.0 if p.index == path.index else 0.0
                    for q in range(len(v.positions)):
                        choices[("position", i, q)] = 1.0 if q == position.index else 0.0
                vertices.append(
                    ScheduledVertex(
                        name=v.name,
                        start=self._seconds(solver, offset + t.start),
                        prior_wait=self._seconds(solver, t.prior_wait + 0),
                        movement=self._seconds(solver, t.movement + 0),
                        post_wait=self._seconds(solver, t.post_wait + 0),
                        complementary_wait=self._seconds(solver, t.complementary_wait + 0),
                        position=position.name if v.chooses else None,
                        path=path.label if v.chooses else None,
                        successor=graph.vertices[after[i]].name if v.chooses else None,
                    )
                )
            robots.append(
                RobotSchedule(
                    name=robot.name,
                    kind=robot.kind,
                    cycle_start=self._seconds(solver, offset + 0),
                    initial_wait=self._seconds(solver, self.initial_wait[robot.index] + 0),
                    vertices=tuple(vertices),
                )
            )
        return Schedule(graph.cell.name, self.cycle_time, tuple(robots)), choices

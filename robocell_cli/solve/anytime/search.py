"""The large-neighbourhood search and the bound of an anytime run (steps 4-5 of docs/model.md,
"Anytime solve").
"""

from __future__ import annotations

import logging
import math
import random
import time
from collections import defaultdict
from dataclasses import replace

from robocell_cli.milp.backends import (
    SolveHooks,
)
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.schedule import Schedule
from robocell_cli.schedule.timeline import (
    phases_overlap,
    time_tolerance,
)
from robocell_cli.solve.anytime.master import _neighbourhood_model, _repairable
from robocell_cli.solve.anytime.run_base import _RunBase

_log = logging.getLogger("robocell_cli.solve.anytime")


class _Search(_RunBase):
    """Steps 4-5: neighbourhoods and the full MILP's bound."""

    # ---- 4. large-neighbourhood search

    def neighbourhood(
        self, rng: random.Random, size: int
    ) -> tuple[str, tuple[object, ...] | None, set[int], frozenset[int] | None]:
        """A neighbourhood: its name, its kind's key (a robot, a pair, windows; ``None``
        for the whole model), the
        integer variables it frees (about ``size``, fewer where that key's neighbourhoods
        ran out of time before: see :attr:`size_of`) and the robots whose timing may change
        with them (``None``: every robot).

        Robot and pair neighbourhoods also hold the other robots' timing at the incumbent's,
        which makes their sub-MILPs small; window neighbourhoods leave all timing free.
        """
        master = self.master
        assert master is not None and self.state.schedule is not None
        graph = self.graph
        if size >= len(master.integers):
            return "whole model", None, set(master.integers), None
        kind = rng.choice(("robot", "pair", "window"))
        robots_of = master.robots_of
        if kind == "window":
            schedule = self.state.schedule
            omega = schedule.cycle_time
            starts = {}
            for k, vs in master.vertices_of.items():
                times = [schedule.phase_interval(graph, v, "M")[0] % omega for v in vs]
                starts[k] = min(times) if times else 0.0
            centre = rng.uniform(0.0, omega)
            ordered = sorted(
                master.integers,
                key=lambda k: (min(abs(starts[k] - centre), omega - abs(starts[k] - centre)), k),
            )
            count = min(size, self.size_of.get(("window",), size))
            return f"window at {centre:.1f} s", ("window",), set(ordered[:count]), None
        robots = list(range(len(graph.robots)))
        excess = self._excess_energy()
        if kind == "pair":
            pairs: dict[tuple[int, int], int] = defaultdict(int)
            for rs in robots_of.values():
                if len(rs) == 2:
                    pairs[tuple(sorted(rs))] += 1  # type: ignore[index]
            if pairs:
                keys = sorted(pairs)
                weights = (
                    [excess[a] + excess[b] for a, b in keys]
                    if excess is not None
                    else [float(pairs[p]) for p in keys]
                )
                chosen = rng.choices(keys, weights=weights)[0]
                key: tuple[object, ...] = ("pair", *chosen)
                free = self._trim(
                    rng,
                    {k for k, rs in robots_of.items() if rs <= set(chosen)},
                    min(size, self.size_of.get(key, size)),
                )
                names = f"{graph.robots[chosen[0]].name}+{graph.robots[chosen[1]].name}"
                return f"robots {names}", key, free, frozenset(chosen)
        r = rng.choice(robots) if excess is None else rng.choices(robots, weights=excess)[0]
        key = ("robot", r)
        free = {k for k, rs in robots_of.items() if r in rs}
        free = self._trim(rng, free, min(size, self.size_of.get(key, size)))
        moving = frozenset(q for k in free for q in robots_of[k]) | {r}
        return f"robot {graph.robots[r].name}", key, free, moving

    def _excess_energy(self) -> list[float] | None:
        """Per robot, how much more energy the incumbent spends than the relaxation without
        zones, J, plus 1 J (so every robot keeps a chance); ``None`` without a relaxation.

        Where the collisions cost energy is where a neighbourhood can win it back: robot
        and pair neighbourhoods are drawn in proportion to this.
        """
        schedule = self.state.schedule
        if not self.relaxed_energy or schedule is None:
            return None
        now = {r.name: r.energy for r in schedule.robots}
        out = []
        for robot in self.graph.robots:
            relaxed, current = self.relaxed_energy.get(robot.name), now.get(robot.name)
            if relaxed is None or current is None:
                return None
            out.append(max(current - relaxed, 0.0) + 1.0)
        return out

    @staticmethod
    def _trim(rng: random.Random, free: set[int], size: int) -> set[int]:
        if len(free) <= size:
            return free
        return set(rng.sample(sorted(free), size))

    def lns(self, until: float) -> None:
        master = self.master
        assert master is not None
        rng = random.Random(self.options.seed)
        size = max(1, self.options.initial_free)
        total = len(master.integers)
        largest = total if total <= self.options.max_free else self.options.max_free
        while not self.stopping() and time.perf_counter() < until:
            if self.options.max_rounds is not None and self.rounds >= self.options.max_rounds:
                return
            if not master.integers:
                return
            key: tuple[object, ...] | None  # the size_of key (None: not drawn, no cap)
            if self.rounds == 0 and master.idle_pick:
                # first the idle modes alone: every pick free, every zone side kept
                label, key, free, moving = "idle modes", None, set(master.idle_pick), None
            else:
                label, key, free, moving = self.neighbourhood(rng, size)
            incumbent = self.state.values
            assert incumbent is not None and self.state.energy is not None
            best = self.state.energy
            t0 = time.perf_counter()
            result, proven = self.solve_neighbourhood(incumbent, free, until, moving)
            self.rounds += 1
            _log.debug(
                "LNS %s: %d free, %.2f s, %s, %s",
                label,
                len(free),
                time.perf_counter() - t0,
                result.status.value if result else None,
                result.objective if result else None,
            )
            better = result is not None and result.objective < best - 1e-9 * max(abs(best), 1.0)
            if better and result is not None and self._accept(result, f"LNS {label}"):
                self.improvements += 1
            if key is not None and proven and key in self.size_of:
                # grown back like the overall size (at once to the old size, the same cap
                # could be hit again)
                self.size_of[key] = int(self.size_of[key] * 1.5) + 1
            elif key is not None and not proven and not better:
                # out of time (or nodes) with nothing better: that key's next neighbourhood
                # frees half as many (drawn again, the same hard sub-MILP would eat the
                # same cap; on L s1 one robot's did, four times over)
                self.size_of[key] = max(4, len(free) // 2)
            if proven and result is not None and len(free) == total and moving is None:
                # every integer free and optimal (dropped lazy rows only relax the model,
                # and the solution keeps them): a bound for the whole problem
                self.state.raise_bound(result.bound, f"LNS {label}")
            size = min(largest, int(size * 1.5) + 1) if proven else max(4, int(size * 0.7))

    def solve_neighbourhood(
        self,
        incumbent: list[float],
        free: set[int],
        until: float,
        moving: frozenset[int] | None = None,
        schedule: Schedule | None = None,
        cap: float | None = None,
    ) -> tuple[SolveResult | None, bool]:
        """Solve with ``free`` free and the rest fixed; lazy zones inside (see the docstring).

        ``schedule`` is the schedule of ``incumbent`` (default: the state's incumbent's);
        ``cap`` the wall-clock cap of the neighbourhood, its lazy re-solves included, s
        (default ``neighbourhood_seconds``).

        With ``moving`` given, the continuous variables of the other robots are held at the
        incumbent's values too.  The solver sees only the free variables
        (:func:`_neighbourhood_model`).  Returns the best solution, as values of the whole
        master (or ``None``), and whether it was proven optimal for the neighbourhood.
        """
        master = self.master
        assert master is not None
        # lazy: a free zone whose rows hold with slack for both of its orders in the
        # incumbent is left out (its rows dropped) until a sub-solution violates it
        schedule = schedule or self.state.schedule
        assert schedule is not None
        # one wall-clock cap for the neighbourhood, its lazy re-solves included
        cap = self.options.neighbourhood_seconds if cap is None else cap
        until = min(until, time.perf_counter() + cap)
        lazy = {k for k in free if k in master.zone_of and self._far(k, schedule)}
        while True:
            seconds = until - time.perf_counter()
            if seconds <= 0 or self.interrupt.is_set:
                return None, False
            dropped = {r for k in lazy for r in master.rows_by_var[k]}
            sub, columns = _neighbourhood_model(master, incumbent, free - lazy, moving, dropped)
            result = self.solve(
                sub,
                seconds,
                SolveHooks(
                    hint=[incumbent[k] for k in columns], node_limit=self.options.node_limit
                ),
            )
            if not result.status.has_solution:
                return None, False
            values = list(incumbent)
            for k, value in zip(columns, result.values, strict=True):
                values[k] = value
            violated = [k for k in sorted(lazy) if not _repairable(master, k, values)]
            if not violated:
                return replace(result, values=values), result.status == SolveStatus.OPTIMAL
            lazy.difference_update(violated)

    def _far(self, k: int, schedule: Schedule) -> bool:
        """Whether zone variable ``k``'s phases are apart by a margin either way round in
        ``schedule``."""
        master = self.master
        assert master is not None
        res = master.zone_of[k]
        omega = schedule.cycle_time
        a = schedule.phase_interval(self.graph, res.first, res.first_phase)
        b = schedule.phase_interval(self.graph, res.second, res.second_phase)
        # a margin of a tenth of the cycle: far phases stay apart after local changes
        margin = 0.1 * omega + self.graph.safety_gap
        return not phases_overlap(a, b, omega, margin, time_tolerance(omega))

    # ---- 5. bound

    def full_solve(self, seconds: float, hint: list[float] | None) -> None:
        master = self.master
        assert master is not None

        def progress(objective: float, bound: float) -> None:
            if not math.isnan(objective):
                self.state.full_incumbent(objective)
            if not math.isnan(bound):
                self.state.raise_bound(bound, "full MILP")

        result = self.solve(
            master.built.model, seconds, SolveHooks(hint=hint, on_progress=progress)
        )
        self.full_result = result
        if result.status in (SolveStatus.OPTIMAL, SolveStatus.FEASIBLE):
            self.state.raise_bound(result.bound, "full MILP")
        if result.status == SolveStatus.OPTIMAL:
            self.state.raise_bound(result.objective, "full MILP (optimal)")
        if result.status == SolveStatus.INFEASIBLE:
            self.no_schedule_exists(f"no schedule exists at cycle time {self.cycle_time:.6g} s")

    def lp_bound(self) -> None:
        master = self.master
        assert master is not None
        model = master.built.model
        relaxation = replace(model, variables=[replace(v, integer=False) for v in model.variables])
        result = self.solve(relaxation, self.remaining(), SolveHooks())
        if result.status == SolveStatus.OPTIMAL:
            self.state.raise_bound(result.objective, "LP relaxation")

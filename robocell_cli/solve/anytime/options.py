"""The anytime solve's limits (:class:`AnytimeOptions`), its tuning constants and what a run
returns (:class:`AnytimeOutcome`).
"""

from __future__ import annotations

import math
import signal
from collections.abc import Callable
from dataclasses import dataclass, field

from robocell_cli.cell.graph import CellGraph
from robocell_cli.milp.backends import (
    DEFAULT_BACKEND,
)
from robocell_cli.solve.options import (
    OptimiseOptions,
    check_at_least,
    check_gap,
    check_solver,
    check_time_limit,
)
from robocell_cli.solve.result import (
    Progress,
    Result,
    StopReason,
)
from robocell_cli.solve.result import relative_gap as _gap

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that interrupt a run started in the main thread (one rule for both)."""

TIME_SHARE = 0.4
"""Largest share of the budget the derivation of the cycle time (time MILP loop) may use."""

END_MARGIN_SHARE = 0.05
END_MARGIN_SECONDS = 5.0
"""The solves end min(5 s, 5 % of the limit) before it, for the work after them."""

RELAXATION_SHARE = 0.25
"""Largest share of the time limit for the relaxation without zones, and for the greedy
zone sides of its alternatives."""

RELAXATION_GAP = 1e-4
"""Relative gap at which the relaxation without zones stops."""

FEASIBILITY_TOLERANCE = 1e-6
"""Absolute row tolerance when a sub-solution is checked against the lazy zones' rows."""


@dataclass(frozen=True)
class AnytimeOptions:
    """Limits of an anytime run.

    Attributes
    ----------
    time_limit
        Wall-clock limit of the whole run, s.
    threads
        1: search, then the full MILP; 2 or more: the full MILP (the bound) in parallel.
    seed
        Seed of the neighbourhood choice (and of the solvers).
    solver
        MILP backend (hooks such as hints and progress need a MathOpt backend).
    relative_gap
        Stop once (energy - bound) / energy is at most this.
    max_rounds
        Neighbourhoods to solve at most (``None``: until the time limit).
    node_limit
        Branch-and-bound nodes per neighbourhood (a deterministic work limit).
    neighbourhood_seconds
        Wall-clock cap per neighbourhood, its lazy re-solves included (the relaxation's zone
        sides too), s (a safety net; the node limit normally binds).
    initial_free
        Integer variables freed by the first neighbourhood; adapted as the search goes.
    max_free
        Integer variables a neighbourhood frees at most (a deterministic cap on its size:
        beyond a few hundred integers a sub-MILP of a large cell runs into its time cap
        rather than its node limit; a model with no more integers can be freed whole).
    relaxation
        Whether the relaxation without collision zones runs: a bound, its robots' energies
        to steer the search, and (where robots choose) its alternatives for a second
        construction.
    full_milp
        Whether the full MILP runs for the bound (else the LP relaxation's bound only, and
        the search has the whole time; for studying the search alone).
    """

    time_limit: float = 60.0
    threads: int = 2
    seed: int = 0
    solver: str = DEFAULT_BACKEND
    relative_gap: float = 1e-6
    max_rounds: int | None = None
    node_limit: int = 2000
    neighbourhood_seconds: float = 10.0
    initial_free: int = 40
    max_free: int = 500
    relaxation: bool = True
    full_milp: bool = True

    @classmethod
    def of(cls, options: OptimiseOptions) -> AnytimeOptions:
        """The anytime options of ``options``: its time limit (the whole run's), threads,
        seed, solver and gap.

        Raises
        ------
        ValueError
            If ``options.method`` is not ``anytime`` (whose validation, in
            :class:`OptimiseOptions`, guarantees a time limit).
        """
        if options.method != "anytime":
            raise ValueError(f"options of the anytime method expected, got {options.method!r}")
        assert options.time_limit is not None  # OptimiseOptions refuses anytime without one
        return cls(
            time_limit=options.time_limit,
            threads=options.threads,
            seed=options.seed,
            solver=options.solver,
            relative_gap=options.gap,
        )

    def __post_init__(self) -> None:
        """Refuse values the run cannot take (:class:`~robocell_cli.errors.OptionsError`,
        naming the field), as :class:`~robocell_cli.solve.options.OptimiseOptions` does."""
        check_time_limit(self.time_limit)
        check_at_least(self.threads, 1, "threads")
        check_solver(self.solver)
        check_gap(self.relative_gap, "relative_gap")
        if self.max_rounds is not None:
            check_at_least(self.max_rounds, 0, "max_rounds")  # 0: the construction alone
        check_at_least(self.node_limit, 1, "node_limit")
        check_time_limit(self.neighbourhood_seconds, "neighbourhood_seconds")
        check_at_least(self.initial_free, 1, "initial_free")
        check_at_least(self.max_free, 1, "max_free")


ProgressCallback = Callable[[Progress], None]


@dataclass
class AnytimeOutcome:
    """The best schedule of an anytime run, its bound and its history.

    Attributes
    ----------
    outcome
        The best schedule as a :class:`~robocell_cli.solve.result.Result` (status
        ``optimal`` when the gap is within ``relative_gap``, else ``feasible``; its solve's
        ``bound`` is the best proven lower bound and ``solve_seconds`` the whole run).
    stopped
        A :class:`~robocell_cli.solve.result.StopReason` (also the outcome's
        ``stop_reason``): ``proven optimal``, ``time limit``, ``round limit``,
        ``interrupted``, or
        ``no schedule``.
    first_feasible_seconds
        Time from the start to the first collision-free schedule, s.
    history
        Every change of incumbent or bound.
    rounds, improvements
        Neighbourhoods solved, and how many of them improved the incumbent.
    seconds
        Wall-clock time of the whole run, s.
    graph
        The graph optimised.
    notes
        How the cycle time was obtained and anything unusual.
    failure
        Why no schedule was found, when none was (e.g. ``no schedule exists at cycle time
        5 s``), else empty.
    stop_signal
        The signal that stopped the run (``signal.SIGINT`` or ``signal.SIGTERM``, received
        in the main thread), else ``None`` (an :class:`Interrupt` set by the caller, or not
        interrupted).
    """

    outcome: Result
    stopped: StopReason
    first_feasible_seconds: float | None
    history: list[Progress]
    rounds: int
    improvements: int
    seconds: float
    graph: CellGraph
    notes: list[str] = field(default_factory=list)
    failure: str = ""
    stop_signal: int | None = None

    @property
    def cycle_lower_bound(self) -> tuple[str, float] | None:
        """Without a schedule, ``(robot, s)``: the proven lower bound on the cycle time the
        result carries (:attr:`Result.cycle_lower_bound`)."""
        return self.outcome.cycle_lower_bound

    @property
    def energy(self) -> float | None:
        """Best MILP energy, J."""
        return self.outcome.energy.milp

    @property
    def bound(self) -> float | None:
        """Best proven lower bound on the MILP energy, J."""
        b = self.outcome.solve.bound
        return None if math.isnan(b) else b

    @property
    def gap(self) -> float | None:
        """Relative gap of the best schedule to the bound."""
        return _gap(self.energy, self.bound)

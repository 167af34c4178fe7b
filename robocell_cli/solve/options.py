"""The options of an optimisation: one validated, immutable object with the defaults.

:class:`OptimiseOptions` is what :func:`robocell_cli.optimise` takes and what the CLI,
``batch``, ``experiment`` and ``pareto`` build; :func:`choose_energy_source` is the one
place that decides where the energy profiles come from.  Units: s, %.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from robocell_cli.errors import OptionsError
from robocell_cli.milp.backends import DEFAULT_BACKEND, SolveOptions, backend_names

if TYPE_CHECKING:
    from robocell_cli.cell.model import Cell
    from robocell_cli.solve.simulator import Simulator

Objective = Literal["energy", "time"]
CutsMode = Literal["lazy", "all"]
EnergyChoice = Literal["auto", "measured", "estimator"]
EnergySourceName = Literal["measured", "estimator"]
TimeBaseline = Literal["fastest-earliest", "solver-first"]
"""Which time-optimal schedule the thesis's protocol takes as T (studies/experiment.py)."""
ExperimentEnergy = Literal["measured", "measured+estimator"]
"""The energy variants of the thesis's protocol: measured profiles, or also the estimator's."""

Method = Literal["loop", "anytime"]
"""How :func:`robocell_cli.optimise` solves: the simulate-optimise-resolve loop of exact
MILPs, or the anytime solve for large cells (docs/model.md, "Anytime solve")."""

METHODS = ("loop", "anytime")
OBJECTIVES = ("energy", "time")
CUTS_MODES = ("lazy", "all")
ENERGY_CHOICES = ("auto", "measured", "estimator")


_shown = OptionsError.literal

MAX_TIME_LIMIT_S = 1e6
"""Longest time limit, s: 11.6 days, longer than any study runs, and far below where the
solvers' and timers' conversions overflow (OR-Tools and threading take whole seconds as C
integers, 2.1e9 s; ``inf`` does not convert at all)."""

MAX_CYCLE_S = 1e9
"""Longest cycle time an option may ask for, s: a thousand times the longest time a cell
may state (:data:`~robocell_cli.cell.model.MAX_SECONDS`, so a cycle of many long
movements fits), and small enough that link heights (up to 1000) times it stay at 1e12 in
the MILP."""

MAX_RELAX_PERCENT = 1e4
"""Largest lengthening of the time optimum, %: a cycle 101 times the fastest one, in which
every robot waits 99 % of the time; beyond it the energy no longer changes meaningfully."""


def _check_at_most(value: float | None, largest: float, unit: str, name: str) -> None:
    """Refuse ``value`` (a number already known positive, or ``None``) above ``largest``;
    ``inf`` is above every bound."""
    if value is not None and not value <= largest:
        raise OptionsError(
            f"{{{name}}} must be at most {largest:g} {unit}, got {_shown(value)}", name
        )


def check_cycle(cycle: float, name: str = "cycle") -> None:
    """Refuse a cycle time that is not in (0, :data:`MAX_CYCLE_S`] s (NaN included).

    Raises
    ------
    OptionsError
        Naming option ``name``.
    """
    if not cycle > 0:
        raise OptionsError(
            f"{{{name}}} must be a positive number of seconds, got {_shown(cycle)}", name
        )
    _check_at_most(cycle, MAX_CYCLE_S, "s", name)


def check_relax(relax: float, name: str = "relax") -> None:
    """Refuse a lengthening of the time optimum not in [0, :data:`MAX_RELAX_PERCENT`] %.

    Raises
    ------
    OptionsError
        Naming option ``name``.
    """
    if not relax >= 0:
        raise OptionsError(
            f"{{{name}}} must be a non-negative percentage, got {_shown(relax)}", name
        )
    _check_at_most(relax, MAX_RELAX_PERCENT, "%", name)


def check_at_least(value: int, least: int, name: str) -> None:
    """Refuse a count below ``least``.

    Raises
    ------
    OptionsError
        Naming option ``name``.
    """
    if not value >= least:
        raise OptionsError(f"{{{name}}} must be at least {least}, got {_shown(value)}", name)


def check_max_iterations(max_iterations: int) -> None:
    """Refuse fewer than one simulation round of the loop.

    Raises
    ------
    OptionsError
        Naming option ``max_iterations``.
    """
    check_at_least(max_iterations, 1, "max_iterations")


def check_time_limit(seconds: float, name: str = "time_limit") -> None:
    """Refuse a time limit not in (0, :data:`MAX_TIME_LIMIT_S`] s (NaN included).

    Raises
    ------
    OptionsError
        Naming option ``name``.
    """
    if not seconds > 0:
        raise OptionsError(f"{{{name}}} must be positive, got {_shown(seconds)}", name)
    _check_at_most(seconds, MAX_TIME_LIMIT_S, "s", name)


def check_gap(gap: float, name: str = "gap") -> None:
    """Refuse a relative optimality gap not in [0, 1).

    Raises
    ------
    OptionsError
        Naming option ``name``.
    """
    if not 0 <= gap < 1:
        raise OptionsError(f"{{{name}}} must be in [0, 1), got {_shown(gap)}", name)


def check_solver(solver: str) -> None:
    """Refuse a MILP backend that is not registered.

    Raises
    ------
    OptionsError
        Naming option ``solver`` and the backends there are.
    """
    if solver not in backend_names():
        raise OptionsError(
            f"unknown solver {_shown(repr(solver))}; choose one of {', '.join(backend_names())}",
            "solver",
        )


DEFAULT_MAX_ITERATIONS = 25
"""Simulate-optimise rounds of the loop at most, by default."""

MIN_SWEEP_STEPS = 2
"""Fewest cycle times of a sweep (``pareto``): its two ends."""


def check_sweep(steps: int, relax: float) -> None:
    """Refuse a sweep of cycle times (``pareto``) with fewer than :data:`MIN_SWEEP_STEPS`
    steps or a lengthening not in (0, :data:`MAX_RELAX_PERCENT`] %.

    Raises
    ------
    OptionsError
        Naming option ``steps`` or ``relax``.
    """
    if steps < MIN_SWEEP_STEPS:
        raise OptionsError(
            f"{{steps}} must be at least {MIN_SWEEP_STEPS}, got {_shown(steps)}", "steps"
        )
    if not relax > 0:
        raise OptionsError(f"{{relax}} must be positive, got {_shown(relax)}", "relax")
    check_relax(relax)


@dataclass(frozen=True, kw_only=True)
class OptimiseOptions:
    """How to optimise a cell (keyword-only; validated on construction).

    Attributes
    ----------
    objective
        ``energy`` (default): minimise the energy per cycle; ``time``: the cycle time.
    cycle
        Cycle time for the energy MILP, s.  Without ``cycle`` and ``relax`` the energy is
        minimised at the shortest collision-free cycle time.
    relax
        Energy at the collision-free time optimum lengthened by ``relax`` %.
    solver
        MILP backend (:func:`~robocell_cli.milp.backends.backend_names`).
    time_limit
        Time limit of the whole run, s (``None``: no limit): every MILP of the loop gets
        what is left of it, and so does the anytime solve's every phase.
    gap
        Relative optimality gap, in [0, 1).
    threads
        Solver threads (1: deterministic).
    cuts
        ``lazy``: collision cuts added as simulations find them; ``all``: every declared
        collision zone up front.
    max_iterations
        Limit of simulate-optimise rounds.
    energy
        Energy profiles: ``measured`` (the cell's or the simulator's), ``estimator``
        (estimated, thesis chapter 4), or ``auto`` (see :func:`choose_energy_source`).
    simulator
        Simulator name (:func:`robocell_cli.simulators.available`), or ``auto``: physics
        for cells with robot models, else replay.
    simulator_options
        KEY -> VALUE options of the simulator.
    method
        ``loop`` (default): the simulate-optimise-resolve loop of exact MILPs;
        ``anytime``: for large cells, a schedule fast, improved by large-neighbourhood
        search within ``time_limit`` (the whole run's), with a proven bound and gap;
        collisions from the declared zones, energy objective, measured energy data.
    seed
        Seed of the anytime search's neighbourhoods (the anytime method only).

    Raises
    ------
    OptionsError
        On a bad value or combination (the message names the options); an option the
        method would not use is refused, not ignored.
    """

    objective: Objective = "energy"
    cycle: float | None = None
    relax: float | None = None
    solver: str = DEFAULT_BACKEND
    time_limit: float | None = 60.0
    gap: float = 1e-6
    threads: int = 1
    cuts: CutsMode = "lazy"
    max_iterations: int = DEFAULT_MAX_ITERATIONS
    energy: EnergyChoice = "auto"
    simulator: str = "auto"
    simulator_options: Mapping[str, str] = field(default_factory=dict)
    method: Method = "loop"
    seed: int = 0

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise OptionsError(
                f"{{method}} must be loop or anytime, got {_shown(repr(self.method))}", "method"
            )
        if self.objective not in OBJECTIVES:
            raise OptionsError(
                f"{{objective}} must be energy or time, got {_shown(repr(self.objective))}",
                "objective",
            )
        if self.time_limit is not None:
            check_time_limit(self.time_limit)
        check_gap(self.gap)
        check_at_least(self.threads, 1, "threads")
        if self.energy not in ENERGY_CHOICES:
            raise OptionsError(
                f"{{energy}} must be auto, measured or estimator, got {_shown(repr(self.energy))}",
                "energy",
            )
        if self.cycle is not None and self.relax is not None:
            raise OptionsError("give {cycle} or {relax}, not both", "cycle", "relax")
        if self.cycle is not None:
            check_cycle(self.cycle)
        if self.relax is not None:
            check_relax(self.relax)
        if self.objective == "time" and (self.cycle is not None or self.relax is not None):
            raise OptionsError(
                "{cycle} and {relax} apply to {objective} energy only",
                "cycle",
                "relax",
                "objective",
            )
        check_solver(self.solver)
        if self.cuts not in CUTS_MODES:
            raise OptionsError(
                f"{{cuts}} must be lazy or all, got {_shown(repr(self.cuts))}", "cuts"
            )
        check_max_iterations(self.max_iterations)
        self._check_method()

    def _check_method(self) -> None:
        """Refuse what the chosen method would not use: none is silently ignored."""
        if self.method == "loop":
            if self.seed != 0:
                raise OptionsError(
                    "{seed} applies to the anytime method only (the loop is deterministic)",
                    "seed",
                )
            return
        if self.objective != "energy":
            raise OptionsError(
                "the anytime method minimises energy: {objective} time does not apply to it",
                "objective",
            )
        if self.energy == "estimator":
            raise OptionsError(
                "the anytime method uses the measured energy data: {energy} estimator does "
                "not apply to it",
                "energy",
            )
        if self.time_limit is None:
            raise OptionsError(
                "the anytime method needs a {time_limit} (the whole run's)", "time_limit"
            )
        if self.cuts != "lazy":
            raise OptionsError(
                "{cuts} does not apply to the anytime method: it keeps every declared "
                "collision zone from the start",
                "cuts",
            )
        if self.max_iterations != DEFAULT_MAX_ITERATIONS:
            raise OptionsError(
                "{max_iterations} does not apply to the anytime method: it simulates its "
                "best schedule once, at the end",
                "max_iterations",
            )

    @property
    def solve_options(self) -> SolveOptions:
        """The limits and tolerances of each MILP solve."""
        return SolveOptions(time_limit=self.time_limit, relative_gap=self.gap, threads=self.threads)


def has_energy_data(cell: Cell, simulator: Simulator) -> bool:
    """Whether energies can be measured: the simulator measures them or the cell has them."""
    if simulator.measures_energy(cell):
        return True
    return all(v.has_energy_data for _, _, _, v in cell.iter_vertices())


def choose_energy_source(
    choice: EnergyChoice, objective: Objective, cell: Cell, simulator: Simulator
) -> EnergySourceName:
    """Where the energy profiles of an optimisation come from (the one place that decides).

    ``measured`` and ``estimator`` are taken as given.  ``auto`` takes the estimator only
    for the energy objective on a cell with robot models whose energies can be measured
    neither by ``simulator`` nor from the cell's own data; otherwise ``measured``.
    """
    if choice == "estimator":
        return "estimator"
    if (
        choice == "auto"
        and objective == "energy"
        and not has_energy_data(cell, simulator)
        and any(robot.model is not None for robot in cell.robots)
    ):
        return "estimator"
    return "measured"

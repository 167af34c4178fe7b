"""Anytime energy optimisation: a good schedule fast, improved until the deadline, with a bound.

For cells too large to prove optimal in the time given (issue 13).  One run, bounded as a
whole by ``AnytimeOptions.time_limit`` s:

1. **Cycle time.**  Given, or the collision-free time optimum (time MILP and the lazy
   collision loop over the declared zones, at most :data:`TIME_SHARE` of the budget),
   lengthened by ``relax`` %.
2. **The master model.**  The energy MILP at that cycle time with every declared collision
   zone (:func:`~robocell_cli.milp.build.build_energy_milp`).  Every later solve is this
   model with some integer variables fixed by bounds, so one value vector (the incumbent)
   serves as the hint of every solve.
   With alternatives and a given cycle time the first schedule keeps the *default
   choices* fixed (:func:`default_choices`: each robot's listed order, first or fastest
   positions and paths), so that only its zone sides are left to decide, and decides them
   greedily on the cell restricted to those choices
   (:func:`~robocell_cli.solve.greedy.greedy_zone_sides`; the restricted time MILP where
   greedy sides fail): the first schedule comes quickly, and the search frees the
   alternatives neighbourhood by neighbourhood.  If the default choices have no schedule
   (or there are none), the CP-SAT construction looks for one
   (:mod:`~robocell_cli.solve.anytime.cpsat`), then the time MILP chooses; if none comes
   within its share of the time, the master MILP looks for a first schedule.  The energy
   data is computed in a thread meanwhile.
3. **Construction.**  The zone sides (order variables x_k) and every other integer variable
   that the time MILP shares by name (alternative selections, when present) are read from
   the time-optimal schedule (a *time-optimal relaxation* of the energy problem); the master
   with those fixed and every idle mode at motors-on is an LP whose optimum is the first
   collision-free schedule.  If that fails, the master is solved for its first solution.
4. **Relaxation without zones** (every cell).  The master without its collision zones:
   its bound is a lower bound (on large cells above the full MILP's), its robots' energies
   steer the search, and where robots choose, its alternatives, energy-optimal but for the
   collisions, make a second construction:
   greedy zone sides on the cell restricted to them, the master's LP, then a neighbourhood
   freeing every zone side and idle mode.  With two threads it runs in the bound thread
   alongside steps 1-3 (from the start when the cycle time is given), and the search waits
   for its alternatives; with one, in the search's thread after step 3.
5. **Large-neighbourhood search.**  Free the integer variables that touch one robot, a pair
   of robots sharing zones, or one time window of the incumbent; fix the rest at the
   incumbent's values; re-solve that part exactly (SCIP, hinted with the incumbent, a
   deterministic node limit) as a compact sub-MILP whose columns are only the free
   variables (:func:`_neighbourhood_model`).  Inside the neighbourhood collisions stay
   lazy: a free zone far from binding in the incumbent enters only when the sub-solution
   violates it (checked on the master's own rows), and the sub-MILP is solved again.
   Improvements are accepted only after the independent checker passes them against every
   declared zone.  The neighbourhood grows after a solve proven optimal and shrinks after
   one cut short, up to ``max_free`` integers; a robot, pair or the windows whose
   neighbourhood was cut short with nothing better frees half as many the next time.
6. **Bound.**  With two threads the full master runs alongside from the end of the
   construction (and of the relaxation), in the bound thread (MathOpt releases the GIL
   while solving), hinted with the construction's schedule, and reports its bound (and
   incumbent) as they change.
   With one thread the LP relaxation gives the first bound, and the full master, hinted
   with the incumbent, gets the second half of the remaining time.

Everything is deterministic for a seed and thread count, except where a wall-clock limit
cuts a solve short: the search's order of neighbourhoods comes from ``random.Random(seed)``,
every sub-MILP runs on one thread with a node limit, and the full master's incumbent is
used only at the end (it never steers the search).  ``max_rounds`` makes a run whose
limits do not bind exactly reproducible.

Stopping: proven (gap at most ``relative_gap``), the time limit, ``max_rounds``, or an
:class:`~robocell_cli.milp.backends.Interrupt` (Ctrl-C or SIGTERM in the main thread; it
reaches every solve, the time optimum's included): in every case the best schedule found so
far is returned, checked.
"""

from robocell_cli.solve.anytime.construction import default_choices
from robocell_cli.solve.anytime.master import _energy_milp, _Master, _master, _neighbourhood_model
from robocell_cli.solve.anytime.options import (
    END_MARGIN_SECONDS,
    END_MARGIN_SHARE,
    FEASIBILITY_TOLERANCE,
    RELAXATION_GAP,
    RELAXATION_SHARE,
    STOP_SIGNALS,
    TIME_SHARE,
    AnytimeOptions,
    AnytimeOutcome,
    ProgressCallback,
)
from robocell_cli.solve.anytime.run import _finish, _Run, optimise_anytime
from robocell_cli.solve.anytime.state import _State
from robocell_cli.solve.result import Progress

__all__ = [
    "END_MARGIN_SECONDS",
    "END_MARGIN_SHARE",
    "FEASIBILITY_TOLERANCE",
    "RELAXATION_GAP",
    "RELAXATION_SHARE",
    "STOP_SIGNALS",
    "TIME_SHARE",
    "AnytimeOptions",
    "AnytimeOutcome",
    "Progress",
    "ProgressCallback",
    "_Master",
    "_Run",
    "_State",
    "_energy_milp",
    "_finish",
    "_master",
    "_neighbourhood_model",
    "default_choices",
    "optimise_anytime",
]

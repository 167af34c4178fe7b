"""An anytime run from start to end: the threads, the signals and the outcome."""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future

from robocell_cli.cell.graph import CellGraph
from robocell_cli.energy.sources import (
    EnergyModel,
    VertexEnergy,
    measured_energy,
    try_measured_energy,
)
from robocell_cli.milp.backends import (
    Interrupt,
)
from robocell_cli.milp.build import (
    robot_cycle_lower_bounds,
)
from robocell_cli.milp.result import SolveResult, SolveStatus
from robocell_cli.schedule.energy import total_energy
from robocell_cli.solve.anytime.construction import _Construction
from robocell_cli.solve.anytime.master import _master
from robocell_cli.solve.anytime.options import (
    RELAXATION_SHARE,
    STOP_SIGNALS,
    AnytimeOptions,
    AnytimeOutcome,
    ProgressCallback,
)
from robocell_cli.solve.anytime.state import _State
from robocell_cli.solve.checker import check_schedule
from robocell_cli.solve.result import (
    EnergyFigures,
    Result,
    SearchRecord,
    StopReason,
)
from robocell_cli.solve.result import relative_gap as _gap


class _Run(_Construction):
    """One anytime run (see the package docstring)."""


def optimise_anytime(
    graph: CellGraph,
    cycle_time: float | None = None,
    relax: float | None = None,
    options: AnytimeOptions | None = None,
    progress: ProgressCallback | None = None,
    interrupt: Interrupt | None = None,
    energy: dict[int, VertexEnergy] | None = None,
) -> AnytimeOutcome:
    """Minimise the energy per cycle within a total time limit (see the module docstring).

    ``cycle_time`` in s, or ``None`` for the collision-free time optimum lengthened by
    ``relax`` %.  ``progress`` is called (from the solving threads) whenever the incumbent
    or the bound changes; ``interrupt`` stops the run from another thread (or from a signal
    handler), which then returns the best schedule found.  Ctrl-C (SIGINT) or SIGTERM does
    the same when the run is in the main thread (its handlers are installed for the run;
    the outcome's ``stop_signal`` says which signal came).

    Raises
    ------
    EnergyDataError
        If the cell lacks energy profiles or waiting powers.
    """
    options = options or AnytimeOptions()
    if not options.time_limit > 0:
        raise ValueError(f"time limit must be positive, got {options.time_limit}")
    started = time.perf_counter()
    interrupt = interrupt or Interrupt()
    energy_future: Future[dict[int, VertexEnergy]] = Future()
    if energy:
        energy_future.set_result(energy)
    else:

        def compute_energy() -> None:
            try:
                energy_future.set_result(try_measured_energy(graph) or measured_energy(graph))
            except BaseException as exc:  # re-raised by whoever needs the data
                energy_future.set_exception(exc)

        threading.Thread(target=compute_energy, name="anytime-energy", daemon=True).start()
    state = _State(started, progress)
    run = _Run(graph, options, interrupt, state, energy_future)
    errors: list[BaseException] = []

    finished: list[threading.Event] = []

    def guarded(target: Callable[[], None]) -> Callable[[], None]:
        done = threading.Event()
        finished.append(done)

        def body() -> None:
            try:
                target()
            except BaseException as exc:  # re-raised in the calling thread
                errors.append(exc)
                interrupt.interrupt()
            finally:
                done.set()

        return body

    use_relaxation = options.relaxation
    parallel_bound = options.threads >= 2 and options.full_milp
    # with two threads the relaxation without zones runs in the bound thread, alongside the
    # first schedule's search (from the start when the cycle time is given), then the full
    # MILP; the search waits for the relaxation's alternatives (so they enter it at the
    # same point in every run)
    relaxed: Future[dict[tuple[str, int, int], float] | None] = Future()
    relaxation_stop = interrupt.linked()  # also ends it when there is no first schedule
    constructed = threading.Event()
    bound_started = threading.Event()

    def bound(cycle: float) -> None:
        try:
            if use_relaxation:
                seconds = min(run.remaining(), RELAXATION_SHARE * options.time_limit)
                relaxed.set_result(run.relaxation_solve(cycle, seconds, relaxation_stop))
        finally:
            if not relaxed.done():
                relaxed.set_result(None)
        while not constructed.wait(0.05):
            if run.stopping():
                return
        if run.master is not None and state.values is not None and not run.stopping():
            # hinted with the construction's schedule
            run.full_solve(run.remaining(), state.values)

    def start_bound(cycle: float) -> None:
        if parallel_bound and not bound_started.is_set() and not interrupt.is_set:
            bound_started.set()
            threading.Thread(
                target=guarded(lambda: bound(cycle)), name="anytime-bound", daemon=True
            ).start()

    def search() -> None:
        if cycle_time is not None and relax is None:
            start_bound(cycle_time)
        try:
            first_schedule()
        finally:
            constructed.set()
            if state.values is None:
                relaxation_stop.interrupt()
        if state.values is None or interrupt.is_set:
            return
        if use_relaxation:
            if bound_started.is_set():
                choices = relaxed.result()
            else:
                assert run.cycle_time is not None  # a first schedule has one
                choices = run.relaxation_solve(
                    run.cycle_time, min(run.remaining(), RELAXATION_SHARE * options.time_limit)
                )
            if choices and not interrupt.is_set:  # the alternatives it chose, if any
                run.construct_from_relaxation(choices)
        if parallel_bound:
            run.lns(run.deadline)
            return
        run.lp_bound()
        if not options.full_milp:
            run.lns(run.deadline)
            return
        # one thread: half of what is left to the search, the rest to the full MILP
        run.lns(time.perf_counter() + 0.5 * run.remaining())
        if not run.stopping():
            run.full_solve(run.remaining(), state.values)

    def first_schedule() -> None:
        run.cycle_time = run.derive_cycle(cycle_time, relax)
        if (
            run.cycle_time is None
            and cycle_time is not None
            and not run.infeasible
            and not interrupt.is_set
        ):
            # no zone sides within the time MILP's share (none proven impossible either):
            # the master MILP looks for a first schedule in the time left (construct)
            run.notes.append(
                f"no time schedule ({run.failure or 'out of time'}): the master MILP looks for one"
            )
            run.failure = ""
            run.cycle_time = cycle_time
        if run.cycle_time is None or interrupt.is_set:
            return
        run.debug("cycle time derived")
        start_bound(run.cycle_time)
        run.master = _master(graph, run.cycle_time, run.energy_data(), graph.collision_zones)
        run.debug("master built")
        if interrupt.is_set:
            return
        run.construct()
        run.debug("constructed")

    signalled: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        signalled.append(signum)
        interrupt.interrupt()

    # Ctrl-C and SIGTERM alike: a handler, not KeyboardInterrupt, so the threads finish
    # their solves cleanly (an interrupted Thread.join can leave a thread running into
    # interpreter shutdown), and every phase, the time optimum included, stops through the
    # interrupt with the best schedule so far
    previous = {}
    if threading.current_thread() is threading.main_thread():
        previous = {stop: signal.signal(stop, on_signal) for stop in STOP_SIGNALS}
    try:
        threading.Thread(target=guarded(search), name="anytime-search", daemon=True).start()
        while not all(done.is_set() for done in finished):
            finished[-1].wait(0.05)
            if time.perf_counter() > run.deadline or run.stopping():
                # proven, or the solves' own limits (which omit model translation) overrun
                interrupt.interrupt()
    finally:
        for stop, handler in previous.items():
            signal.signal(stop, handler)
    interrupted = bool(signalled)
    run.debug(f"threads left: {[t.name for t in threading.enumerate()]}")
    if errors:
        raise errors[0]
    natural = run.remaining() <= 0 or state.proven(options.relative_gap)
    interrupted = interrupted or (interrupt.is_set and not natural)
    outcome = _finish(run, state, started, interrupted)
    outcome.stop_signal = signalled[0] if signalled else None
    return outcome


def _finish(run: _Run, state: _State, started: float, interrupted: bool) -> AnytimeOutcome:
    """The best of the search's and the full MILP's schedules, with the bound and status."""
    master = run.master
    graph = run.graph
    # the full MILP's incumbent, if better than the search's (checked like the others)
    full = run.full_result
    if master is not None and full is not None and full.status.has_solution:
        run._accept(full, "full MILP")
    seconds = time.perf_counter() - started
    gap = _gap(state.energy, state.bound)
    proven = gap is not None and gap <= run.options.relative_gap
    stopped: StopReason
    if state.schedule is None:
        stopped = StopReason.INTERRUPTED if interrupted else StopReason.NO_SCHEDULE
        status = SolveStatus.INFEASIBLE if run.infeasible else (SolveStatus.NO_SOLUTION)
    else:
        stopped = (
            StopReason.PROVEN_OPTIMAL
            if proven
            else StopReason.INTERRUPTED
            if interrupted
            else StopReason.ROUND_LIMIT
            if run.options.max_rounds is not None and run.rounds >= run.options.max_rounds
            else StopReason.TIME_LIMIT
        )
        status = SolveStatus.OPTIMAL if proven else SolveStatus.FEASIBLE
    result = SolveResult(
        status=status,
        objective=state.energy if state.energy is not None else math.nan,
        bound=state.bound if state.bound is not None else math.nan,
        solve_seconds=seconds,
        solver=run.options.solver,
        values=list(state.values or []),
        message=f"anytime: {stopped}" + (f" ({run.failure})" if run.failure else ""),
    )
    resolutions = master.built.resolutions if master is not None else ()
    notes = [
        *run.notes,
        f"anytime solve: {stopped} after {seconds:.1f} s, {run.rounds} neighbourhood(s), "
        f"{run.improvements} improvement(s), best from {state.source or '-'}",
    ]
    if state.energy is not None:
        gap_text = "unknown" if gap is None else f"{100 * gap:.4g} %"
        bound_text = "none" if state.bound is None else f"{state.bound:,.1f} J"
        notes.append(
            f"best energy (MILP) {state.energy:,.1f} J, proven lower bound {bound_text}, "
            f"gap {gap_text}"
        )
    energy = master.energy if master is not None else None
    outcome = Result(
        "energy",
        result,
        state.schedule,
        run.cycle_time,
        EnergyFigures(
            milp=state.energy,
            evaluated=total_energy(state.schedule) if state.schedule is not None else None,
        )
        if state.schedule is not None
        else EnergyFigures(),
        energy_model=EnergyModel("measured", energy) if energy is not None else None,
        check=check_schedule(
            graph.cell, state.schedule, graph.collision_zones, graph=graph, energy=energy
        )
        if state.schedule is not None
        else None,
        resolutions=tuple(resolutions),
        notes=tuple(notes),
        stop_reason=stopped,
        graph=graph,
        cycle_lower_bound=None
        if state.schedule is not None
        else max(robot_cycle_lower_bounds(graph).items(), key=lambda item: item[1]),
        search=SearchRecord(
            rounds=run.rounds,
            improvements=run.improvements,
            first_feasible_seconds=state.first_feasible,
            history=tuple(state.history),
        ),
    )
    return AnytimeOutcome(
        outcome=outcome,
        stopped=stopped,
        first_feasible_seconds=state.first_feasible,
        history=list(state.history),
        rounds=run.rounds,
        improvements=run.improvements,
        seconds=seconds,
        graph=graph,
        notes=list(run.notes),
        failure=run.failure,
    )

"""``robocell optimise``: build the options, call :func:`robocell_cli.optimise`, report."""

from __future__ import annotations

import signal
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer

from robocell_cli.cli.choices import CutsMode, EnergyChoice, Objective, SimulatorName, SolverChoice
from robocell_cli.cli.common import (
    EXIT_FAILED,
    JsonFlag,
    ProgressLines,
    SimulatorOptions,
    check_outputs,
    echo_json,
    handles_errors,
    parse_key_values,
    plot_option_check,
    reported_errors,
    require_robot_models,
    stderr,
    stdout,
)
from robocell_cli.cli.errors import NO_SOLUTION_ADVICE, Terminated, exit_interrupted
from robocell_cli.milp.result import SolveStatus
from robocell_cli.solve.options import OptimiseOptions

if TYPE_CHECKING:
    from robocell_cli.solve.result import Result

DEFAULTS = OptimiseOptions()
"""The defaults of every option (defined once, in OptimiseOptions)."""


def _show_warnings(caught: list[warnings.WarningMessage]) -> None:
    # the same profile is built in several iterations: say each thing once
    for message in dict.fromkeys(str(w.message) for w in caught):
        stderr.print(f"warning: {message}", markup=False)


def failure_lines(result: Result) -> list[str]:
    """Why ``result`` is not a success, with what to try where the CLI knows it."""
    lines = result.failure_reasons()
    if lines and result.status == SolveStatus.NO_SOLUTION and result.check is None:
        lines = [f"{lines[0]}; {NO_SOLUTION_ADVICE}", *lines[1:]]
    return lines


@handles_errors
def optimise(
    cell: Annotated[Path, typer.Argument(help="Cell file (YAML).", show_default=False)],
    objective: Annotated[
        Objective, typer.Option("--objective", help="energy (default) or time.")
    ] = DEFAULTS.objective,
    cycle: Annotated[
        float | None, typer.Option("--cycle", help="Cycle time for the energy MILP, s.")
    ] = None,
    relax: Annotated[
        float | None,
        typer.Option("--relax", help="Energy at the time optimum lengthened by PERCENT %."),
    ] = None,
    solver: Annotated[
        SolverChoice, typer.Option("--solver", help="MILP backend.")
    ] = DEFAULTS.solver,
    time_limit: Annotated[
        float | None,
        typer.Option(
            "--time-limit", help="Time limit of the whole run, s (every MILP gets what is left)."
        ),
    ] = DEFAULTS.time_limit,
    gap: Annotated[float, typer.Option("--gap", help="Relative optimality gap.")] = DEFAULTS.gap,
    threads: Annotated[
        int | None,
        typer.Option(
            "--threads", help=f"Solver threads (default {DEFAULTS.threads}; with --anytime 2)."
        ),
    ] = None,
    anytime: Annotated[
        bool,
        typer.Option(
            "--anytime",
            help="Anytime solve for large cells: a schedule fast, improved by "
            "large-neighbourhood search until --time-limit, with a proven bound and gap "
            "(energy objective; collisions from the declared zones).",
        ),
    ] = False,
    seed: Annotated[int, typer.Option("--seed", help="Random seed of the anytime search.")] = 0,
    simulator: SimulatorName = DEFAULTS.simulator,
    simulator_option: SimulatorOptions = None,
    energy: Annotated[
        EnergyChoice,
        typer.Option(
            "--energy",
            help="Energy profiles: measured, estimator (chapter 4), or "
            "auto (measured where the simulator or the cell has energies).",
        ),
    ] = DEFAULTS.energy,
    cuts: Annotated[
        CutsMode,
        typer.Option(
            "--cuts",
            help="lazy: add collision cuts as simulations find "
            "them; all: every declared zone up front.",
        ),
    ] = DEFAULTS.cuts,
    max_iterations: Annotated[
        int, typer.Option("--max-iterations", help="Limit of simulate-optimise rounds.")
    ] = DEFAULTS.max_iterations,
    as_json: JsonFlag = False,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Write the JSON result to FILE (-: stdout, which then holds it alone).",
        ),
    ] = None,
    quiet: Annotated[
        bool,
        typer.Option(
            "--quiet",
            "-q",
            help="No progress on stderr (else every line on a terminal, one every 5 s in a log).",
        ),
    ] = False,
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot",
            help="Gantt chart to FILE (.png/.svg), with NAME.profiles and NAME.power beside it.",
        ),
    ] = None,
    keep_interrupted: Annotated[
        bool,
        typer.Option(
            "--keep-interrupted",
            help="On Ctrl-C or SIGTERM during a solve, write the best schedule so far "
            '(checked against every declared zone; "stopped": "interrupted" in the JSON) '
            "and still exit 130 or 143.  Without it an interrupted run leaves its outputs "
            "untouched (with --anytime too).",
        ),
    ] = False,
) -> None:
    """Find the energy-optimal (or time-optimal) collision-free schedule of a cell.

    Without --cycle or --relax the energy is minimised at the shortest collision-free cycle
    time.  Each schedule is simulated; collisions found become cuts until none is left.
    Exit 0 when a collision-free schedule was found, 1 when none exists or none was found
    within the limits, 2 on bad input.
    """
    from robocell_cli import api
    from robocell_cli.cell.load import load_cell
    from robocell_cli.io import is_stdout, write_atomic
    from robocell_cli.output.report import print_result, to_json

    if anytime:
        run_anytime_command(
            cell,
            objective,
            cycle,
            relax,
            solver,
            time_limit,
            gap,
            2 if threads is None else threads,
            seed,
            simulator,
            simulator_option,
            energy,
            as_json,
            out,
            quiet,
            plot,
            keep_interrupted,
            cuts,
            max_iterations,
        )
        return
    options = OptimiseOptions(
        objective=objective,
        cycle=cycle,
        relax=relax,
        solver=solver,
        time_limit=time_limit,
        gap=gap,
        threads=DEFAULTS.threads if threads is None else threads,
        cuts=cuts,
        max_iterations=max_iterations,
        energy=energy,
        simulator=simulator,
        simulator_options=parse_key_values(simulator_option, "--simulator-option"),
        seed=seed,
    )
    plot_option_check(plot)
    check_outputs(("--out", out), ("--plot", plot), inputs=[cell])
    model = load_cell(cell)
    if energy == "estimator":
        require_robot_models(model, cell, "--energy estimator")
    lines = ProgressLines(quiet)

    def say(msg: str) -> None:
        lines(f"[{model.name}] {msg}")

    stopped: KeyboardInterrupt | None = None
    with reported_errors(file=cell), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = api.optimise(model, options, progress=say if lines.shown else None)
        except KeyboardInterrupt as exc:
            best = getattr(exc, "best", None)
            if not keep_interrupted:
                raise
            if best is None:
                stderr.print(
                    "stopped: interrupted before any schedule that passes the checker: "
                    "nothing written",
                    markup=False,
                )
                raise
            stopped, result = exc, best
    _show_warnings(caught)
    if plot is not None and result.schedule is not None and result.graph is not None:
        write_plots(plot, result)
    text = to_json(result.to_dict())
    if out is not None:
        write_atomic(out, text + "\n")
    if not is_stdout(out):  # with --out - stdout holds the JSON document alone
        if as_json:
            echo_json(text)
        else:
            print_result(stdout.console, result)
    if stopped is not None:
        stderr.print(
            "stopped: interrupted; the best schedule so far is reported "
            "(checked, not proven optimal, not simulated)"
            + (f" and written to {out}" if out is not None else ""),
            markup=False,
        )
        exit_interrupted(stopped)
    problems = failure_lines(result)
    if problems:
        for line in problems:
            stderr.print(f"error: {line}", markup=False)
        raise typer.Exit(EXIT_FAILED)


def write_plots(path: Path, result: Result) -> None:
    """The schedule's Gantt chart, the energy profiles it was optimised with and its power
    curve (plots import lazily)."""
    from robocell_cli.output import plots

    for written in plots.write_result_plots(path, result):
        stderr.print(f"wrote {written}", markup=False)


def run_anytime_command(
    cell_path: Path,
    objective: Objective,
    cycle: float | None,
    relax: float | None,
    solver: str,
    time_limit: float | None,
    gap: float,
    threads: int,
    seed: int,
    simulator: str,
    sim_options: list[str] | None,
    energy: EnergyChoice,
    as_json: bool,
    out: Path | None,
    quiet: bool,
    plot: Path | None,
    keep_interrupted: bool = False,
    cuts: CutsMode = DEFAULTS.cuts,
    max_iterations: int = DEFAULTS.max_iterations,
) -> None:
    """``optimise --anytime``: check options, run the anytime solve, simulate, report.

    Ctrl-C or SIGTERM stops every phase of the run (the time optimum's solves included) and
    exits 130 or 143; the outputs are written only with ``keep_interrupted`` and a schedule
    (the best so far, checked, not simulated), else left untouched.
    """
    from robocell_cli import api
    from robocell_cli.cell.load import load_cell
    from robocell_cli.io import is_stdout, write_atomic
    from robocell_cli.milp.backends import quiet_native_noise
    from robocell_cli.output.report import anytime_document, print_result, to_json, with_extra
    from robocell_cli.solve.anytime import AnytimeOptions, Progress

    # the values and what the anytime method takes are checked by the options, as every
    # optimisation's are
    options = OptimiseOptions(
        method="anytime",
        objective=objective,
        energy=energy,
        cuts=cuts,
        max_iterations=max_iterations,
        cycle=cycle,
        relax=relax,
        solver=solver,
        time_limit=time_limit,
        gap=gap,
        threads=threads,
        seed=seed,
    )
    plot_option_check(plot)
    check_outputs(("--out", out), ("--plot", plot), inputs=[cell_path])
    model = load_cell(cell_path)
    sim = api.make_simulator(model, simulator, parse_key_values(sim_options, "--simulator-option"))
    lines = ProgressLines(quiet)

    def say(p: Progress) -> None:
        if not lines.shown:
            return
        energy_text = "-" if p.energy is None else f"{p.energy:,.1f} J"
        bound_text = "-" if p.bound is None else f"{p.bound:,.1f} J"
        gap_text = "-" if p.gap is None else f"{100 * p.gap:.3f} %"
        lines(
            f"[{model.name}] {p.seconds:7.1f} s  energy {energy_text}  bound {bound_text}  "
            f"gap {gap_text}  ({p.source})"
        )

    with (
        reported_errors(file=cell_path),
        warnings.catch_warnings(record=True) as caught,
        quiet_native_noise(),
    ):
        warnings.simplefilter("always")
        run = api.optimise_anytime(
            model,
            AnytimeOptions.of(options),
            cycle=cycle,
            relax=relax,
            simulator=sim,
            progress=say,
        )
    result, simulation, outcome = run.anytime, run.simulation, run.result
    _show_warnings(caught)
    interrupted = result.stopped == "interrupted"
    if interrupted and (not keep_interrupted or outcome.schedule is None):
        if keep_interrupted:
            stderr.print(
                "stopped: interrupted before any schedule that passes the checker: nothing written",
                markup=False,
            )
        exit_anytime_interrupted(result.stop_signal)
    doc = with_extra(outcome.to_dict(), anytime_document(result, simulation))
    if plot is not None and outcome.schedule is not None:
        write_plots(plot, outcome)
    text = to_json(doc)
    if out is not None:
        write_atomic(out, text + "\n")
    if not is_stdout(out):  # with --out - stdout holds the JSON document alone
        if as_json:
            echo_json(text)
        else:
            print_result(stdout.console, outcome)
    if interrupted:
        stderr.print(
            "stopped: interrupted; the best schedule so far is reported "
            "(checked, not proven optimal, not simulated)"
            + (f" and written to {out}" if out is not None else ""),
            markup=False,
        )
        exit_anytime_interrupted(result.stop_signal)
    problems = []
    if outcome.schedule is None:
        advice = "raise --time-limit"
        if cycle is None and relax is None and model.cycle_time is not None:
            # the time optimum over every alternative is what ran out of time: the cell's
            # own cycle time skips it (first schedule from the default choices)
            advice += f", or optimise at the cell's cycle time: --cycle {model.cycle_time:g}"
        problems.append(
            result.failure
            if outcome.status == SolveStatus.INFEASIBLE
            else f"{outcome.failure_reasons()[0]}; {advice}"
        )
    elif outcome.check is not None and not outcome.check.ok:
        problems += [f"checker: {v}" for v in outcome.check.violations]
    elif simulation is not None and simulation.faults:
        problems += outcome.failure_reasons()
    elif simulation is not None and simulation.collisions:
        shown = ", ".join(
            f"{c.pair_label()} on [{c.start:.6g}, {c.end:.6g}] s" for c in simulation.collisions[:3]
        )
        more = len(simulation.collisions) - 3
        problems.append(
            f"the simulator found {len(simulation.collisions)} collision(s) in the schedule, "
            f"which respects every declared zone: {shown}"
            + (f" and {more} more" if more > 0 else "")
            + "; run without --anytime to resolve them with the simulation loop"
        )
    if problems:
        for line in problems:
            stderr.print(f"error: {line}", markup=False)
        raise typer.Exit(EXIT_FAILED)


def exit_anytime_interrupted(signum: int | None) -> NoReturn:
    """Exit as every interrupted command does: 130 after Ctrl-C, 143 after SIGTERM."""
    exit_interrupted(Terminated() if signum == signal.SIGTERM else KeyboardInterrupt())

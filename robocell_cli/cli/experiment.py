"""``robocell experiment``: the thesis's chapter-5 protocol and its tables."""

from __future__ import annotations

import csv
import io
import json
from contextlib import nullcontext
from pathlib import Path
from typing import Annotated, Any

import typer

from robocell_cli.cli.choices import (
    ExperimentEnergy,
    SimulatorName,
    SolverName,
    TimeBaseline,
)
from robocell_cli.cli.common import (
    JsonFlag,
    ProgressLines,
    SimulatorOptions,
    StudyQuiet,
    check_outputs,
    echo_json,
    handles_errors,
    parse_key_values,
    plot_option_check,
    reported_errors,
    stdout,
)
from robocell_cli.solve.options import OptimiseOptions

DEFAULTS = OptimiseOptions()
"""The defaults of the options the experiment's optimisations take (optimise's)."""

TABLE_KEYS = ("5.1", "5.2", "5.3", "5.4")
"""The thesis's tables, each written as ``table-5-N.csv`` by ``--out-dir``."""


def _table_file(key: str) -> str:
    return f"table-{key.replace('.', '-')}.csv"


OUT_DIR_FILES = ("experiment.json", *(_table_file(k) for k in TABLE_KEYS), "tables.md")
"""The files ``--out-dir`` writes (all of them, or none)."""


def _csv(columns: tuple[str, ...], rows: list[dict[str, Any]]) -> str:
    """A table as CSV: the header always, then one line per row."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns)
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def print_rows(title: str, rows: list[dict[str, Any]]) -> None:
    """A table of ``rows`` (display rounding only)."""
    from robocell_cli.output.tables import records_table

    if rows:
        stdout.print(records_table(title, rows))


@handles_errors
def experiment(
    cells: Annotated[list[Path], typer.Argument(help="Cell files (YAML).", show_default=False)],
    relax: Annotated[float, typer.Option("--relax", help="Relaxed cycle time, % longer.")] = 15.0,
    energy: Annotated[
        ExperimentEnergy,
        typer.Option("--energy", help="Variants: measured, or measured+estimator."),
    ] = "measured",
    baseline: Annotated[
        TimeBaseline,
        typer.Option(
            "--baseline",
            help="Time-optimal schedule taken as T: fastest-earliest (fastest movements, "
            "earliest starts) or solver-first (the solver's first optimal schedule).",
        ),
    ] = "fastest-earliest",
    simulator: SimulatorName = "auto",
    simulator_option: SimulatorOptions = None,
    out_dir: Annotated[
        Path | None,
        typer.Option(
            "--out-dir",
            help="Write experiment.json, table-5-*.csv, tables.md (all or none; created if "
            "missing, files there replaced).",
        ),
    ] = None,
    as_json: JsonFlag = False,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="Energy/cycle-time plot of the runs to FILE (.png/.svg)."),
    ] = None,
    solver: SolverName = DEFAULTS.solver,
    time_limit: Annotated[
        float | None,
        typer.Option(
            "--time-limit",
            help="Time limit of each optimisation (its whole run), s; with --anytime of "
            "each run (the full-speed baseline and T: of each of their MILPs), so a cell "
            "takes a few times it.",
        ),
    ] = DEFAULTS.time_limit,
    anytime: Annotated[
        bool,
        typer.Option(
            "--anytime",
            help="Solve each energy run with the anytime solve (as optimise --anytime: for "
            "large cells; best schedule within --time-limit, with its proven bound and "
            "gap; collisions from the declared zones, measured profiles). T is the time "
            "optimum found within --time-limit (said whether proven), or the fastest "
            "schedule at --cycle.",
        ),
    ] = False,
    cycle: Annotated[
        float | None,
        typer.Option(
            "--cycle",
            help="With --anytime: T's cycle time, s, instead of the time optimum (e.g. the "
            "cell's own cycle time); T is then the fastest schedule at it.",
        ),
    ] = None,
    quiet: StudyQuiet = False,
) -> None:
    """Run the thesis's protocol (baseline, T, T+E1, T+E2, relaxed) and print Tables 5.1-5.4."""
    from robocell_cli.studies.experiment import ExperimentOptions

    # the values and their combinations, before any work (exit 2)
    protocol = ExperimentOptions(
        relax=relax,
        estimator=energy == "measured+estimator",
        baseline=baseline,
        cycle=cycle,
        optimise=OptimiseOptions(
            method="anytime" if anytime else "loop",
            solver=solver,
            time_limit=time_limit,
            # with --anytime the bound runs beside the search, as optimise --anytime does
            threads=2 if anytime else DEFAULTS.threads,
        ),
    )
    from robocell_cli import api
    from robocell_cli.cell.load import load_cell
    from robocell_cli.io import check_output_files, write_files
    from robocell_cli.milp.backends import quiet_native_noise
    from robocell_cli.studies.experiment import (
        markdown_tables,
        run_protocol,
        table_columns,
        tables,
    )

    plot_option_check(plot)
    check_outputs(("--plot", plot), inputs=tuple(cells))
    if out_dir is not None:  # before any work: the directory, its files, the inputs
        check_output_files(out_dir, OUT_DIR_FILES, replace=True, inputs=cells, what="--out-dir")
    sim_options = parse_key_values(simulator_option, "--simulator-option")
    lines = ProgressLines(quiet)
    results = []
    for path in cells:
        cell = load_cell(path)
        sim = api.make_simulator(cell, simulator, sim_options)

        def say(line: str, name: str = cell.name) -> None:
            lines(f"[{name}] {line}")

        with reported_errors(file=path), quiet_native_noise() if anytime else nullcontext():
            results.append(run_protocol(cell, sim, protocol, say if lines.shown else None))
    docs = [r.to_dict() for r in results]
    if plot is not None:
        from robocell_cli.output import plots

        by_cell = {r.cell: r.plot_points() for r in results}
        plots.save(plots.runs(by_cell, energy="simulated energy"), plot)
    if out_dir is not None:
        files = {"experiment.json": json.dumps(docs, indent=2) + "\n"}
        columns = table_columns("anytime" if anytime else "loop")
        for key in TABLE_KEYS:
            rows = [row for r in results for row in tables(r)[key]]
            files[_table_file(key)] = _csv(columns[key], rows)
        files["tables.md"] = markdown_tables(results)
        # all or nothing; existing files replaced, a symbolic link itself (never followed)
        write_files(out_dir, files, replace=True, inputs=cells, what="--out-dir")
    if as_json:
        echo_json(json.dumps(docs, indent=2))
        return
    if quiet:
        return
    for key, title in (
        ("5.1", "Table 5.1: energy at the time-optimal cycle time (kJ, %)"),
        ("5.2", "Table 5.2: MILP vs simulated, measured profiles"),
        ("5.3", "Table 5.3: MILP vs simulated, estimated profiles"),
        ("5.4", f"Table 5.4: cycle time relaxed by {relax:g} %"),
    ):
        print_rows(title, [row for r in results for row in tables(r)[key]])
    for r in results:
        if r.cycle_basis is not None:
            stdout.print(f"cycle time basis: {r.cell}: {r.cycle_basis}", markup=False)
        if r.baseline:
            stdout.print(
                f"T baseline: {r.cell}: {r.baseline['used']} ({r.baseline['why']})", markup=False
            )
        for note in r.notes:
            stdout.print(f"note: {r.cell}: {note}", markup=False)

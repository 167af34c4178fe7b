"""``robocell estimator generate | train | evaluate``: the energy-profile estimator (ch. 4).

The lead registers :data:`estimator_app` as ``app.add_typer(estimator_app,
name="estimator")``.  scikit-learn, the physics models and matplotlib are imported inside
the commands only, so they cost nothing at CLI start.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from robocell_cli.cli.common import (
    SimulatorOptions,
    UsageError,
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

if TYPE_CHECKING:
    from robocell_cli.estimator.model import ModelScores
    from robocell_cli.output.tables import FittedTable
    from robocell_cli.simulators.base import Simulator

estimator_app = typer.Typer(
    help="The energy-profile estimator: generate training data, train, evaluate.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

MODEL_HELP = "thesis4 (the thesis's 4 features), selected30 (SelectKBest) or ours."


def _presets(values: list[str] | None) -> tuple[str, ...]:
    from robocell_cli.physics.robots import PRESET_NAMES

    if not values:
        return PRESET_NAMES
    names = [n.strip() for v in values for n in v.split(",") if n.strip()]
    unknown = [n for n in names if n not in PRESET_NAMES]
    if unknown or not names:
        raise UsageError(
            f"unknown preset(s) {', '.join(unknown) or '(none given)'}; "
            f"known: {', '.join(PRESET_NAMES)}"
        )
    return tuple(dict.fromkeys(names))


@estimator_app.command("generate")
@handles_errors
def generate(
    count: Annotated[int, typer.Option("--count", "-n", help="Number of movements (rows).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="CSV file to write.")],
    seed: Annotated[int, typer.Option("--seed", help="Random seed (same seed, same file).")] = 0,
    presets: Annotated[
        list[str] | None,
        typer.Option("--presets", help="Robot presets, repeated or comma-separated (all)."),
    ] = None,
    jobs: Annotated[int, typer.Option("--jobs", "-j", help="Worker processes.")] = 1,
    paths: Annotated[
        str,
        typer.Option("--paths", help="thesis (home -> random target) or mixed (half cell-like)."),
    ] = "thesis",
) -> None:
    """Simulate random movements at the thesis's limits and write the training CSV."""
    if count < 1:
        raise UsageError(f"--count must be at least 1, got {count}")
    if jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {jobs}")
    names = _presets(presets)
    from robocell_cli.estimator.generate import PATH_KINDS, iter_rows, write_csv

    if paths not in PATH_KINDS:
        raise UsageError(f"--paths must be one of {', '.join(PATH_KINDS)}, got {paths!r}")

    check_outputs(("--out", out))
    started = time.perf_counter()
    rows = []
    if sys.stderr.isatty():
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeRemainingColumn,
        )

        with Progress(
            TextColumn("simulating"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeRemainingColumn(),
            console=stderr.console,
            transient=True,
        ) as bar:
            task = bar.add_task("movements", total=count)
            for row in iter_rows(count, seed, names, jobs, paths):
                rows.append(row)
                bar.advance(task)
    else:
        rows = list(iter_rows(count, seed, names, jobs, paths))
    elapsed = time.perf_counter() - started
    write_csv(rows, out)
    rate = 60.0 * count / elapsed if elapsed > 0 else float("inf")
    stdout.print(
        f"wrote {count} movements ({len(names)} preset(s), {paths} paths, seed {seed}) to {out} "
        f"in {elapsed:.1f} s: {rate:.0f} movements/min with {jobs} job(s)",
        markup=False,
    )


def _fmt(value: float | None, digits: int = 2) -> str:
    from robocell_cli.output.tables import number

    return number(value, digits, grouping=False)


def _scores_table(
    title: str, scores: dict[str, ModelScores], truth: ModelScores | None
) -> FittedTable:
    from robocell_cli.estimator.features import TARGETS
    from robocell_cli.output.tables import Column, rich_table

    columns = [
        Column("model", "left"),
        *(Column(f"{target} MAPE %") for target in TARGETS),
        Column("profile MAPE %"),
        Column("profile median %"),
        Column("waiting power MAPE %"),
    ]
    rows = list(scores.items())
    if truth is not None:
        rows.append(("(4.8) from measured targets", truth))
    lines = []
    for name, s in rows:
        cells = [_fmt(s.targets[t].mape_pct) if t in s.targets else "-" for t in TARGETS]
        if name.startswith("(4.8)"):
            cells = ["-"] * len(TARGETS)
        lines.append(
            [
                name,
                *cells,
                _fmt(s.profile_mape_pct),
                _fmt(s.profile_median_ape_pct),
                _fmt(s.waiting_power_mape_pct),
            ]
        )
    table = rich_table(title, columns, lines)
    return table


@estimator_app.command("train")
@handles_errors
def train(
    data: Annotated[Path, typer.Argument(help="Training CSV (estimator generate).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Model JSON to write.")],
    model: Annotated[str, typer.Option("--model", "-m", help=MODEL_HELP)] = "ours",
    holdout: Annotated[
        Path | None, typer.Option("--holdout", help="Held-out CSV to score every model on.")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Scores as JSON on stdout.")] = False,
) -> None:
    """Fit the linear models, cross-validate them (5-fold) and write the chosen one."""
    from robocell_cli.estimator.model import MODEL_KINDS, save_model
    from robocell_cli.estimator.train import read_dataset
    from robocell_cli.estimator.train import train as train_models

    if model not in MODEL_KINDS:
        raise UsageError(f"--model must be one of {', '.join(MODEL_KINDS)}, got {model!r}")
    check_outputs(("--out", out))
    started = time.perf_counter()
    dataset = read_dataset(data)
    held = read_dataset(holdout) if holdout is not None else None
    command = f"robocell estimator train {data.name} --model {model}"
    if holdout is not None:
        command += f" --holdout {holdout.name}"
    report = train_models(dataset, model, holdout=held, command=command)
    save_model(report.model, out)
    elapsed = time.perf_counter() - started
    if as_json:
        doc = {
            "model": model,
            "out": str(out),
            "rows": dataset.rows,
            "data_sha256": dataset.sha256,
            "seconds": elapsed,
            "cross_validation": {k: v.model_dump() for k, v in report.cross_validation.items()},
            "held_out": {k: v.model_dump() for k, v in report.held_out.items()},
            "measured_targets": report.truth.model_dump() if report.truth else None,
            "selected_features": list(report.selected_features),
        }
        echo_json(json.dumps(doc, indent=2))
        return
    stdout.print(
        _scores_table(
            f"5-fold cross-validation on {dataset.rows} movements",
            report.cross_validation,
            report.truth,
        )
    )
    if report.held_out:
        stdout.print(
            _scores_table(
                f"held-out set ({held.rows if held else 0} movements)",
                report.held_out,
                report.truth_held_out,
            )
        )
    stdout.print(
        f"wrote the {model!r} model ({len(report.model.features)} features) to {out} "
        f"in {elapsed:.1f} s",
        markup=False,
    )


def _simulator(name: str, options: dict[str, str]) -> Simulator:
    from robocell_cli import simulators
    from robocell_cli.simulators.base import SimulatorError

    try:
        return simulators.create(name, options)
    except SimulatorError as exc:
        if name == "physics" and "unknown simulator" in str(exc):
            # not registered (yet): use the module directly
            from robocell_cli.simulators import physics

            try:
                return physics.factory(options)
            except SimulatorError as inner:
                raise UsageError(str(inner)) from None
        raise UsageError(str(exc)) from None


@estimator_app.command("evaluate")
@handles_errors
def evaluate(
    cell: Annotated[Path, typer.Argument(help="Cell file (YAML) with robot models.")],
    simulator: Annotated[
        str, typer.Option("--simulator", help="Energy-measuring simulator.")
    ] = "physics",
    simulator_option: SimulatorOptions = None,
    model: Annotated[
        Path | None, typer.Option("--model", "-m", help="Model JSON (default: the shipped one).")
    ] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Profiles per vertex to FILE (.png/.svg).")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Machine output on stdout.")] = False,
) -> None:
    """Per vertex: the estimated profile (4.8) against the measured one."""
    from robocell_cli.cell.load import load_cell
    from robocell_cli.estimator.evaluate import comparison_figure, evaluate_cell
    from robocell_cli.estimator.model import load_model

    plot_option_check(plot)
    cell_model = load_cell(cell)
    require_robot_models(cell_model, cell, "the estimator")
    sim = _simulator(simulator, parse_key_values(simulator_option, "--simulator-option"))
    estimator = load_model(model)
    with reported_errors(file=cell):
        comparisons = evaluate_cell(cell_model, sim, estimator)
    if plot is not None:
        from robocell_cli.output import plots

        plots.save(
            comparison_figure(comparisons, f"{cell_model.name}: {estimator.kind} estimator"), plot
        )
    if as_json:
        doc = {
            "cell": cell_model.name,
            "model": estimator.kind,
            "vertices": [c.to_dict() for c in comparisons],
        }
        echo_json(json.dumps(doc, indent=2))
        return
    from robocell_cli.output.tables import Column, rich_table

    columns = [
        Column("vertex", "left"),
        *(
            Column(c)
            for c in (
                "E(d_min) est/meas",
                "E(d_max) est/meas",
                "E* est/meas",
                "d* est/meas (s)",
                "P_wait est/meas (W)",
                "profile MAPE %",
            )
        ),
    ]

    def pair(a: float, b: float | None, scale: float = 1000.0, digits: int = 2) -> str:
        measured = None if b is None else b / scale
        return f"{_fmt(a / scale, digits)} / {_fmt(measured, digits)}"

    table = rich_table(
        f"{cell_model.name}: {estimator.kind} estimator vs {sim.name} (kJ, %)",
        columns,
        (
            [
                c.vertex,
                pair(c.estimated_e_dmin, c.measured_e_dmin),
                pair(c.estimated_e_dmax, c.measured_e_dmax),
                pair(c.estimated_e_star, c.measured_e_star),
                pair(c.estimated_d_star, c.measured_d_star, 1.0),
                pair(c.estimated_waiting_power, c.measured_waiting_power, 1.0, 0),
                _fmt(c.profile_mape_pct, 1),
            ]
            for c in comparisons
        ),
    )
    stdout.print(table)
    if comparisons:
        mean = sum(c.profile_mape_pct for c in comparisons) / len(comparisons)
        stdout.print(f"mean profile error: {mean:.1f} % over {len(comparisons)} vertices")

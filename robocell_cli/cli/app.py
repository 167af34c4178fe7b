"""The ``robocell`` application: a light table of the commands, each imported when it runs.

Start-up (issue #12, item 8): ``robocell --help``, ``--version`` and ``validate`` must not pay
for the modules of the other commands (the solver, numpy, rich tables, ...).  The root group
(`LazyGroup`) therefore knows each command only by the entry in `COMMANDS`: the module and the
attribute that define it and the one-line help that ``robocell --help`` lists.  A command's
module is imported, and its typer command built, only when that command is resolved (to run
it or to show its own ``--help``).  tests/cli/test_app.py checks that every line of `COMMANDS`
says what the command's docstring says.
"""

from __future__ import annotations

import importlib
import inspect
import re
from dataclasses import dataclass
from difflib import get_close_matches
from typing import Annotated, Any

import typer
from typer import _click  # the click typer runs on (typer vendors it)
from typer.core import TyperArgument, TyperGroup, TyperOption
from typer.main import get_command_from_info, get_group_from_info

from robocell_cli.cli.errors import INPUT_LIMIT_FLAG
from robocell_cli.version import __version__


@dataclass(frozen=True)
class LazyCommand:
    """Where a command lives and what ``robocell --help`` says of it.

    Attributes
    ----------
    module : str
        The module that defines the command.
    attribute : str
        The command's function, or the `typer.Typer` of a command group.
    help : str
        The line ``robocell --help`` lists (the first paragraph of the command's docstring,
        or the help of the group).
    group : bool
        True for a group of sub-commands (a `typer.Typer`).
    """

    module: str
    attribute: str
    help: str
    group: bool = False


COMMANDS: dict[str, LazyCommand] = {
    "validate": LazyCommand(
        "robocell_cli.cli.validate",
        "validate",
        "Validate cell files; print a summary of each, stop at the first invalid one (exit 2).",
    ),
    "schema": LazyCommand(
        "robocell_cli.cli.schema",
        "schema",
        "Print the JSON Schema of the cell format (for editors to complete and check cells).",
    ),
    "optimise": LazyCommand(
        "robocell_cli.cli.optimise",
        "optimise",
        "Find the energy-optimal (or time-optimal) collision-free schedule of a cell.",
    ),
    "check": LazyCommand(
        "robocell_cli.cli.check",
        "check",
        "Check a schedule against a cell independently of any solver (exit 1 on violations).",
    ),
    "simulate": LazyCommand(
        "robocell_cli.cli.simulate",
        "simulate",
        "Simulate a cell and report energy (J), cycle time (s) and collisions.",
    ),
    "experiment": LazyCommand(
        "robocell_cli.cli.experiment",
        "experiment",
        "Run the thesis's protocol (baseline, T, T+E1, T+E2, relaxed) and print Tables 5.1-5.4.",
    ),
    "pareto": LazyCommand(
        "robocell_cli.cli.pareto",
        "pareto",
        "Energy-optimal schedules across cycle times: the energy/cycle-time trade-off.",
    ),
    "batch": LazyCommand(
        "robocell_cli.cli.batch",
        "batch",
        "Optimise many cells, each at every --cycle and --relax, in parallel.",
    ),
    "generate": LazyCommand(
        "robocell_cli.cli.generate_cmd",
        "generate",
        "Generate robotic lines with alternatives (docs/cell-format.md, Alternatives).",
    ),
    "estimator": LazyCommand(
        "robocell_cli.cli.estimator",
        "estimator_app",
        "Train and use the energy estimator.",
        group=True,
    ),
    "import": LazyCommand(
        "robocell_cli.cli.import_",
        "import_app",
        "Import cells from other formats.",
        group=True,
    ),
}
"""Every command of ``robocell``, in the order ``robocell --help`` lists them."""


class LazyGroup(TyperGroup):
    """The root command group: lists `COMMANDS`, imports and builds a command when resolved.

    While it formats its own help it hands out light stand-ins (name and help line only), so
    ``robocell --help`` imports no command module.
    """

    def __init__(self, **attrs: Any) -> None:
        super().__init__(**attrs)
        self._listing = False

    def list_commands(self, ctx: _click.Context) -> list[str]:
        return [*COMMANDS, *(name for name in self.commands if name not in COMMANDS)]

    def get_command(self, ctx: _click.Context, cmd_name: str) -> _click.Command | None:
        command = self.commands.get(cmd_name)
        if command is not None or cmd_name not in COMMANDS:
            return command
        if self._listing:
            return typer.core.TyperCommand(name=cmd_name, help=COMMANDS[cmd_name].help)
        command = _build(cmd_name, COMMANDS[cmd_name], self.rich_markup_mode)
        self.commands[cmd_name] = command
        return command

    def get_params(self, ctx: _click.Context) -> list[_click.Parameter]:
        return _plain_flags(super().get_params(ctx), ctx)

    def format_help(self, ctx: _click.Context, formatter: _click.HelpFormatter) -> None:
        self._listing = True
        try:
            super().format_help(ctx, formatter)
        finally:
            self._listing = False

    def resolve_command(
        self, ctx: _click.Context, args: list[str]
    ) -> tuple[str | None, _click.Command | None, list[str]]:
        # as TyperGroup.resolve_command, with close matches among every command's name
        try:
            return self._click_resolve_command(ctx, args)
        except _click.exceptions.UsageError as error:
            matches = get_close_matches(args[0], self.list_commands(ctx)) if args else []
            if self.suggest_commands and matches:
                suggestions = ", ".join(f"{m!r}" for m in matches)
                error.message = f"{error.message.rstrip('.')}. Did you mean {suggestions}?"
            raise


def _plain_flags(params: list[_click.Parameter], ctx: _click.Context) -> list[_click.Parameter]:
    """``params`` with every flag (``--json``, ``--quiet``, ``--help``, ...) shown in ``--help``
    without a type, and every repeatable option with the type of one value.

    typer's rich help shows each option's type in the second column, flags included
    (``--json <bool>``), as if they took a value.  A flag whose metavar is empty shows none;
    the metavar of a flag is used nowhere else (its error hints and usage name the flag).  A
    repeatable option takes one value each time it is given: ``--cycle <float>``, not
    ``<list[float]>`` (its help says it is repeatable).
    """
    for param in params:
        if isinstance(param, TyperArgument) and param.metavar is None and param.name:
            # CELL in the usage line and the arguments panel alike; many of them are
            # `{CELL}...` with the type of one, `<path>...`, not `<list[Path]>`
            many = param.nargs == -1
            param.metavar = param.name.upper().removesuffix("S" if many else "")
            if many:
                shown = re.sub(r"^<list\[(.*)\]>$", r"<\1>...", param.display_type(ctx)).lower()
                setattr(param, "display_type_rich", lambda ctx, shown=shown: shown)  # noqa: B010
            continue
        if not isinstance(param, TyperOption) or param.metavar is not None:
            continue
        if param.is_flag:
            param.metavar = ""
        elif param.multiple:
            shown = param.display_type(ctx)
            param.metavar = re.sub(r"^<list\[(.*)\]>$", r"<\1>", shown)
    return params


def reflowed(help_text: str | None) -> str | None:
    """``help_text`` with each paragraph's line breaks joined, so that ``--help`` wraps it at
    the terminal's width instead of at the docstring's lines (typer keeps the single line
    breaks of every paragraph after the first).  A paragraph that starts with ``\\b`` (click's
    "do not rewrap") is kept as written."""
    if help_text is None:
        return None
    paragraphs = inspect.cleandoc(help_text).split("\n\n")
    return "\n\n".join(
        p if p.startswith("\b") else " ".join(line.strip() for line in p.splitlines())
        for p in paragraphs
    )


def _with_plain_flags(command: _click.Command) -> _click.Command:
    """``command`` and its sub-commands with `_plain_flags` (their ``--help`` option too) and
    their help `reflowed`."""
    # get_params makes and keeps the --help option; the default context names it --help
    ctx = _click.Context(command)
    _plain_flags(command.get_params(ctx), ctx)
    command.help = reflowed(command.help)
    for sub in getattr(command, "commands", {}).values():
        _with_plain_flags(sub)
    return command


def _build(name: str, entry: LazyCommand, rich_markup_mode: Any) -> _click.Command:
    """Import ``entry.module`` and build its click command as ``app.command`` would, with
    flags shown as flags (`_plain_flags`)."""
    target = getattr(importlib.import_module(entry.module), entry.attribute)
    holder = typer.Typer(rich_markup_mode=rich_markup_mode)
    if entry.group:
        holder.add_typer(target, name=name, help=entry.help)
        return _with_plain_flags(
            get_group_from_info(
                holder.registered_groups[0],
                pretty_exceptions_short=app.pretty_exceptions_short,
                rich_markup_mode=rich_markup_mode,
                suggest_commands=app.suggest_commands,
            )
        )
    holder.command(name)(target)
    return _with_plain_flags(
        get_command_from_info(
            holder.registered_commands[0],
            pretty_exceptions_short=app.pretty_exceptions_short,
            rich_markup_mode=rich_markup_mode,
        )
    )


app = typer.Typer(
    name="robocell",
    cls=LazyGroup,
    help="Cut the energy a robotic cell uses per cycle without losing throughput.",
    no_args_is_help=True,
    add_completion=True,  # --install-completion, --show-completion SHELL
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"robocell {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    ctx: typer.Context,
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Show the version."),
    ] = False,
    max_input_mib: Annotated[
        float | None,
        typer.Option(
            INPUT_LIMIT_FLAG,
            metavar="MIB",
            help="Largest input file read (cells, schedules, models, baselines), MiB "
            "(1 MiB = 1,048,576 bytes; default 16).  Give it before the command.",
            show_default=False,
        ),
    ] = None,
) -> None:
    """robocell: time and energy optimisation of robotic cells (SI units: s, J, W)."""
    if max_input_mib is not None:
        from robocell_cli.io import input_limit

        if not max_input_mib > 0 or max_input_mib == float("inf"):
            raise typer.BadParameter("give a positive number of MiB", param_hint=INPUT_LIMIT_FLAG)

        ctx.with_resource(input_limit(max(1, round(max_input_mib * 1024**2))))


def main() -> None:
    """Console-script entry point: SIGTERM handled like Ctrl-C (docs/reliability.md)."""
    import os
    import sys

    from robocell_cli.cli.errors import EXIT_FAILED, install_signal_handlers

    install_signal_handlers()
    try:
        app()
    except SystemExit as exc:
        # a solver that ignored its interrupter: do not wait for it (backends not imported:
        # no solve ran, and importing them here would slow down every other command)
        backends = sys.modules.get("robocell_cli.milp.backends")
        if backends is not None and backends.solves_running():
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(exc.code if isinstance(exc.code, int) else EXIT_FAILED)
        raise

"""``robocell import ...``: convert cells from other formats into robocell cell files."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from robocell_cli.cli.common import UsageError, handles_errors, stdout
from robocell_cli.io import OutputExistsError

if TYPE_CHECKING:
    from robocell_cli.cell.model import Cell

import_app = typer.Typer(
    help="Convert cells from other formats into robocell cell files (YAML).",
    no_args_is_help=True,
)


def _count(n: int, word: str, plural: str | None = None) -> str:
    return f"{n} {word if n == 1 else plural or word + 's'}"


def _summary(cell: Cell) -> str:
    vertices = sum(len(r.vertices) for r in cell.robots)
    modes = sum(len(r.idle_modes) for r in cell.robots)
    return ", ".join(
        [
            _count(len(cell.robots), "robot"),
            _count(vertices, "vertex", "vertices"),
            _count(len(cell.links), "link"),
            _count(modes, "idle mode"),
            _count(len(cell.collision_zones), "collision zone"),
            f"cycle time {cell.cycle_time:g} s",
        ]
    )


ForceFlag = Annotated[
    bool,
    typer.Option(
        "--force",
        help="Replace cell files that exist in DIR (a symbolic link is replaced itself, "
        "never its target).",
    ),
]


def _with_force_advice(exc: OutputExistsError) -> UsageError:
    return UsageError(f"{exc}; give --force to replace it")


def check_cell_files(
    names: list[str], out: Path, *, force: bool, inputs: tuple[Path, ...] = ()
) -> None:
    """Refuse, before any work, cell files ``OUT/<name>.yaml`` that may not be written.

    Raises
    ------
    UsageError
        If ``out`` cannot take files, or (without ``force``) one of them exists or is a
        symbolic link; the message names the file and says ``--force``.
    """
    from robocell_cli.io import check_output_files

    try:
        check_output_files(
            out, [f"{n}.yaml" for n in names], replace=force, inputs=inputs, what="--out"
        )
    except OutputExistsError as exc:
        raise _with_force_advice(exc) from None


def write_cells(
    cells: list[Cell], out: Path, *, force: bool, inputs: tuple[Path, ...] = ()
) -> list[Path]:
    """Write each cell as ``OUT/<name>.yaml``, all of them or none (``io.write_files``).

    ``OUT`` is created if missing.  Without ``force`` an existing file (or a symbolic link)
    is refused; with it, replaced (a link itself, never its target).  An input file is never
    replaced.

    Returns
    -------
    list[Path]
        The files written, one per cell.

    Raises
    ------
    UsageError
        If a file exists (without ``force``); the message names it and says ``--force``.
    OutputPathError
        If ``out`` cannot take the files or a write fails (then nothing is written).
    """
    from robocell_cli.cell.load import dump_cell
    from robocell_cli.io import write_files

    files = {f"{cell.name}.yaml": dump_cell(cell) for cell in cells}
    try:
        return write_files(out, files, replace=force, inputs=inputs, what="--out")
    except OutputExistsError as exc:
        raise _with_force_advice(exc) from None


@import_app.command("bukata")
@handles_errors
def bukata(
    file: Annotated[
        Path,
        typer.Argument(
            help="Dataset of Bukata et al. (XML), one cell per instance.", show_default=False
        ),
    ],
    out: Annotated[
        Path,
        typer.Option(
            "--out", "-o", help="Directory for the cell files (<name>.yaml); created if missing."
        ),
    ] = Path("."),
    force: ForceFlag = False,
) -> None:
    """Import a Bukata et al. robotic-cell dataset (XML): one fully cyclic cell per instance.

    Every cell file is written, or none: an existing one is replaced only with --force.
    See docs/bukata-format.md for how its elements map onto cell keys and what is refused.
    """
    from robocell_cli.importers.bukata import import_bukata
    from robocell_cli.io import check_output_directory

    check_output_directory(out, "--out")
    cells = import_bukata(file)
    paths = write_cells(cells, out, force=force, inputs=(file,))
    for cell, path in zip(cells, paths, strict=True):
        stdout.print(f"wrote {path}: cell {cell.name!r}, {_summary(cell)}", markup=False)

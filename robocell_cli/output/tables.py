"""Text tables: one formatter for every table robocell prints or writes (display rounding only).

A table is a title, columns and rows of values.  :func:`text` turns one value into its
display text (``-`` for a missing value, thousands separators, a fixed number of decimals);
:func:`rich_table` builds the table printed on a terminal and :func:`markdown_table` the one
written into Markdown files.  The data files (JSON, CSV) keep full precision.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:
    # rich is imported when a table is built (start-up)
    from rich.console import Console, ConsoleOptions, RenderResult
    from rich.table import Table
    from rich.text import Text as RichText

MISSING = "-"
"""Text of a value that is not known."""


def number(x: object, digits: int = 2, grouping: bool = True) -> str:
    """A number with ``digits`` decimals (and thousands separators unless ``grouping`` is
    false); :data:`MISSING` for ``None`` and anything that is not a number.

    A value that rounds to zero is shown as ``0.00``, never ``-0.00`` (the sign of a
    difference too small to show says nothing).
    """
    if isinstance(x, int | float) and not isinstance(x, bool):
        shown = f"{x:,.{digits}f}" if grouping else f"{x:.{digits}f}"
        if shown.startswith("-") and not shown.strip("-0.,"):
            return shown[1:]
        return shown
    return MISSING


def text(x: object, digits: int = 2) -> str:
    """Display text of any value: floats by :func:`number`, ``None`` as :data:`MISSING`,
    anything else as ``str``."""
    if isinstance(x, float):
        return number(x, digits)
    return MISSING if x is None else str(x)


@dataclass(frozen=True)
class Column:
    """A column: its title and how its values are aligned."""

    title: str
    justify: Literal["left", "right"] = "right"


class FittedTable:
    """A terminal table that fits the console's width without cutting a value.

    Every column is at least as wide as its longest word, so a number is never cut into
    ``327...``.  When the whole table is wider than the console (an 8-robot schedule in 80
    columns), its columns are split into successive tables ("part 1 of 2", ...), each with
    as many columns as fit, the first ``repeat`` columns (the row's name: robot and vertex)
    repeated in each; the rows are the same in every part.  Only a console too narrow for
    the repeated columns and one other still gets lines wider than itself.
    """

    def __init__(
        self,
        title: str,
        columns: Sequence[Column],
        rows: Sequence[Sequence[RichText]],
        styles: Sequence[str | None] | None = None,
        repeat: int = 1,
    ) -> None:
        self.title = title
        self.columns = list(columns)
        self.rows = [list(row) for row in rows]
        self.styles = list(styles) if styles is not None else [None] * len(self.rows)
        self.repeat = min(repeat, len(self.columns))

    def _extent(self, k: int) -> tuple[int, int]:
        """Column ``k``'s least width (its longest word) and natural width (its longest
        line)."""
        from rich.cells import cell_len

        cells = [self.columns[k].title, *(row[k].plain for row in self.rows)]
        lines = [line for cell in cells for line in cell.splitlines()]
        least = max((cell_len(word) for line in lines for word in line.split()), default=1)
        return least, max((cell_len(line) for line in lines), default=1)

    def _widths(self, indices: Sequence[int], width: int) -> list[int] | None:
        """Widths of the columns ``indices`` in ``width`` characters: ``None`` when they fit
        at their natural widths (rich lays them out), else the natural widths with the
        widest narrowed, never below its longest word; ``[]`` when even that is too wide."""
        extents = [self._extent(k) for k in indices]
        # rich's default frame: a border left of every column and one at the right end, a
        # space of padding on each side of every cell
        room = width - 3 * len(indices) - 1
        widths = [most for _, most in extents]
        if sum(widths) <= room:
            return None
        if sum(least for least, _ in extents) > room:
            return []
        while sum(widths) > room:
            k = max(
                (j for j, (least, _) in enumerate(extents) if widths[j] > least),
                key=lambda j: widths[j],
            )
            widths[k] -= 1
        return widths

    def table(self, indices: Sequence[int], title: str, widths: Sequence[int] | None) -> Table:
        """The table of the columns ``indices``, at ``widths`` if given."""
        from rich.table import Table
        from rich.text import Text as RichText

        table = Table(title=RichText(title))
        for n, k in enumerate(indices):
            col = self.columns[k]
            least, _ = self._extent(k)
            table.add_column(
                RichText(col.title),
                justify=col.justify,
                min_width=least,
                width=widths[n] if widths else None,
            )
        for row, style in zip(self.rows, self.styles, strict=True):
            table.add_row(*(row[k] for k in indices), style=style)
        return table

    def tables(self, width: int) -> list[Table]:
        """The whole table if it fits in ``width``, else its parts."""
        every = list(range(len(self.columns)))
        widths = self._widths(every, width)
        if widths != []:
            return [self.table(every, self.title, widths)]
        keys = every[: self.repeat]
        parts: list[list[int]] = []
        current = list(keys)
        for k in every[self.repeat :]:
            if len(current) > len(keys) and self._widths([*current, k], width) == []:
                parts.append(current)
                current = [*keys, k]
            else:
                current.append(k)
        parts.append(current)
        n = len(parts)
        return [
            self.table(part, f"{self.title} (part {i} of {n})", self._widths(part, width) or None)
            for i, part in enumerate(parts, 1)
        ]

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        yield from self.tables(options.max_width)


def rich_table(
    title: str,
    columns: Sequence[Column | str],
    rows: Iterable[Sequence[str | RichText]],
    styles: Sequence[str | None] | None = None,
    repeat: int = 1,
) -> FittedTable:
    """A terminal table that fits the console (:class:`FittedTable`); ``columns`` as
    :class:`Column` or titles (right-aligned), each row's values already as text, ``styles``
    an optional rich style per row, ``repeat`` the leading columns that name a row (repeated
    in every part of a table split to fit).

    Every string is shown literally (a rich ``Text``): names from cell files are never read
    as rich markup (``[b]``) or emoji codes (``:M:``).
    """
    from rich.text import Text as RichText

    cols = [Column(c) if isinstance(c, str) else c for c in columns]
    cells = [[RichText(v) if isinstance(v, str) else v for v in row] for row in rows]
    return FittedTable(title, cols, cells, styles, repeat)


def records_table(title: str, records: Sequence[Mapping[str, Any]], digits: int = 2) -> FittedTable:
    """A terminal table of records (dicts with the same keys), values by :func:`text`."""
    columns = list(records[0]) if records else []
    return rich_table(title, columns, ([text(v, digits) for v in r.values()] for r in records))


def markdown_table(columns: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    """A Markdown (GitHub) table, without a trailing newline; values already as text."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def markdown_records(records: Sequence[Mapping[str, Any]], digits: int = 2) -> str:
    """A Markdown table of records (dicts with the same keys), values by :func:`text`."""
    columns = list(records[0]) if records else []
    return markdown_table(columns, ([text(v, digits) for v in r.values()] for r in records))

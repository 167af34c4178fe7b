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
    from rich.table import Table  # rich is imported when a table is built (start-up)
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


def rich_table(
    title: str,
    columns: Sequence[Column | str],
    rows: Iterable[Sequence[str | RichText]],
    styles: Sequence[str | None] | None = None,
) -> Table:
    """A terminal table; ``columns`` as :class:`Column` or titles (right-aligned), each row's
    values already as text, ``styles`` an optional rich style per row.

    Every string is shown literally (a rich ``Text``): names from cell files are never read
    as rich markup (``[b]``) or emoji codes (``:M:``).
    """
    from rich.table import Table
    from rich.text import Text as RichText

    table = Table(title=RichText(title))
    for column in columns:
        col = Column(column) if isinstance(column, str) else column
        table.add_column(RichText(col.title), justify=col.justify)
    for k, row in enumerate(rows):
        cells = [RichText(v) if isinstance(v, str) else v for v in row]
        table.add_row(*cells, style=styles[k] if styles is not None else None)
    return table


def records_table(title: str, records: Sequence[Mapping[str, Any]], digits: int = 2) -> Table:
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

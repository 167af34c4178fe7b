"""The one table formatter: display text of values, Markdown and terminal tables."""

from __future__ import annotations

import io

from rich.console import Console

from robocell_cli.output.tables import (
    MISSING,
    Column,
    markdown_records,
    markdown_table,
    number,
    rich_table,
    text,
)


def test_number_and_text() -> None:
    assert number(1234.5678, 1) == "1,234.6"
    assert number(1234.5678, 1, grouping=False) == "1234.6"
    assert number(3, 2) == "3.00"
    assert number(None) == number("x") == number(True) == MISSING
    assert text(2.0) == "2.00"
    assert text(3) == "3"  # integers as they are
    assert text(None) == MISSING
    assert text("optimal") == "optimal"


def test_markdown_tables() -> None:
    assert markdown_table(["a", "b"], [["1", "2"]]) == "| a | b |\n|---|---|\n| 1 | 2 |"
    records = [{"cell": "c", "energy": 1234.5, "runs": 3, "note": None}]
    assert markdown_records(records) == (
        "| cell | energy | runs | note |\n|---|---|---|---|\n| c | 1,234.50 | 3 | - |"
    )


def test_rich_table_aligns_and_titles() -> None:
    table = rich_table("title", [Column("name", "left"), "value"], [["a", "1.0"], ["bb", "22.0"]])
    out = io.StringIO()
    Console(file=out, width=40, color_system=None).print(table)
    lines = out.getvalue().splitlines()
    assert lines[0].strip() == "title"
    body = [line for line in lines if "a " in line or "bb" in line]
    # left-aligned names, right-aligned values: the values end in the same column
    assert body[0].index("a") < body[0].index("1.0")
    assert body[0].rindex("1.0") + 3 == body[1].rindex("22.0") + 4


def test_no_negative_zero_is_shown() -> None:
    """A value that rounds to zero shows no sign; a value that does not keeps it."""
    assert number(-0.0) == "0.00"
    assert number(-0.001) == "0.00"
    assert number(-1e-12, 3, grouping=False) == "0.000"
    assert number(-0.0004, 0) == "0"
    assert number(-0.01) == "-0.01"
    assert number(-1234.5, 1) == "-1,234.5"
    assert text(-0.0) == "0.00"
    records = [{"cell": "c", "difference_pct": -0.0001}]
    assert markdown_records(records).endswith("| c | 0.00 |")

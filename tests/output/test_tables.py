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


def _render(table: object, width: int) -> list[str]:
    out = io.StringIO()
    Console(file=out, width=width, color_system=None).print(table)
    return out.getvalue().splitlines()


def test_a_table_too_wide_is_split_into_parts_that_fit() -> None:
    """Eight columns of 9-character numbers need 8 * 12 + 4 = 100 characters: in 60 they
    come in parts, the name column repeated, every number whole."""
    values = [[f"{1000 * (r + 1) + c:,.3f}" for c in range(7)] for r in range(3)]
    table = rich_table(
        "wide",
        [Column("name", "left"), *(f"value {c}" for c in range(7))],
        [[f"row{r}", *values[r]] for r in range(3)],
    )
    lines = _render(table, 60)
    assert max(len(line) for line in lines) <= 60
    titles = [line.strip() for line in lines if line.strip().startswith("wide")]
    assert titles == ["wide (part 1 of 2)", "wide (part 2 of 2)"]
    text = "\n".join(lines)
    for row in values:
        for value in row:
            assert text.count(value) == 1  # shown once, whole
    assert text.count("row0") == 2  # the name column in both parts
    assert "…" not in text and "..." not in text


def test_a_table_that_fits_stays_whole() -> None:
    table = rich_table("t", [Column("name", "left"), "energy J"], [["A", "18,290.0"]])
    lines = _render(table, 40)
    assert lines[0].strip() == "t"
    assert "18,290.0" in "\n".join(lines)


def test_headers_wrap_before_values_are_cut() -> None:
    """A long header wraps at its spaces; the values keep their width."""
    table = rich_table(
        "t",
        [Column("name", "left"), "a rather long header", "another long header"],
        [["x", "12,345.678", "1.000"]],
    )
    lines = _render(table, 34)
    assert max(len(line) for line in lines) <= 34
    assert "12,345.678" in "\n".join(lines)
    assert "…" not in "\n".join(lines)

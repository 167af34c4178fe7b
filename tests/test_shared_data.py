"""Tests that need the public datasets beside the repository (``../shared/data``) say where
they expect them when they are skipped (issue 27, item 10)."""

from __future__ import annotations

import re

from tests.conftest import ROOT, SHARED_DATA, requires_shared_data


def test_a_missing_dataset_skips_with_where_it_is_expected() -> None:
    mark = requires_shared_data("bukata/no-such-instance.xml")
    assert mark.args == (True,)
    reason = mark.kwargs["reason"]
    assert "../shared/data/bukata/no-such-instance.xml" in reason
    assert str(SHARED_DATA / "bukata" / "no-such-instance.xml") in reason


def test_the_first_missing_path_is_named() -> None:
    reason = requires_shared_data("absent-a.cfg", "absent-b.cfg").kwargs["reason"]
    assert "absent-a.cfg" in reason and "absent-b.cfg" not in reason


def test_every_test_reaches_the_shared_data_through_conftest() -> None:
    """No test builds its own ``shared/data`` path (whose skip would say nothing)."""
    own_paths = re.compile(r"""["']shared["']\s*/\s*["']data["']|shared/data["']""")
    offenders = [
        str(path.relative_to(ROOT))
        for path in (ROOT / "tests").rglob("*.py")
        if path.name not in ("conftest.py", "test_shared_data.py")
        and own_paths.search(path.read_text(encoding="utf-8"))
    ]
    assert offenders == []

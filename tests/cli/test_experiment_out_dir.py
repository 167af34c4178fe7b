"""``experiment --out-dir`` that cannot be written: a located error, exit 2, nothing
half-written (issue 25, item 5)."""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cli.app import app
from tests.conftest import CELLS

FIGURE = str(CELLS / "figure-2-1.yaml")
runner = CliRunner()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_a_read_only_parent_is_refused_before_any_work(tmp_path: Path) -> None:
    parent = tmp_path / "ro"
    parent.mkdir()
    parent.chmod(0o555)
    try:
        result = runner.invoke(app, ["experiment", FIGURE, "--out-dir", str(parent / "out")])
    finally:
        parent.chmod(0o755)
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr.splitlines() == [
        f"error: --out-dir {str(parent / 'out')!r}: cannot create it in {str(parent)!r} "
        "(no write permission)"
    ]
    assert list(parent.iterdir()) == []


def test_a_directory_that_cannot_be_created_is_a_located_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The parent refuses the new directory (as a read-only one does, even where the
    permission bits let the tests' user write, e.g. as root)."""
    out = tmp_path / "ro" / "out"
    (tmp_path / "ro").mkdir()
    real_mkdir = os.mkdir

    def mkdir_refused(path: str | os.PathLike[str], *args: object, **kwargs: object) -> None:
        if Path(path) == out:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
        real_mkdir(path, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(os, "mkdir", mkdir_refused)
    result = runner.invoke(app, ["experiment", FIGURE, "--out-dir", str(out), "-q"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.stderr.splitlines() == [
        f"error: {out}: cannot create the directory: Permission denied"
    ]
    assert not out.exists()


def test_a_write_refused_midway_leaves_nothing_half_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The third of the six files cannot be created: none is, and the directory keeps
    what was in it (a tables.md of an earlier run)."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "tables.md").write_text("earlier run\n")
    real_mkstemp = tempfile.mkstemp
    calls = []

    def mkstemp_refused_third(*args: object, **kwargs: object) -> tuple[int, str]:
        calls.append(kwargs.get("prefix"))
        if len(calls) == 3:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))
        return real_mkstemp(*args, **kwargs)  # type: ignore[call-overload,no-any-return]

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp_refused_third)
    result = runner.invoke(app, ["experiment", FIGURE, "--out-dir", str(out), "-q"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.stderr.splitlines() == [
        f"error: {out / 'table-5-2.csv'}: cannot write: Permission denied; nothing was written"
    ]
    assert sorted(p.name for p in out.iterdir()) == ["tables.md"]
    assert (out / "tables.md").read_text() == "earlier run\n"


def test_out_dir_files_are_all_written(tmp_path: Path) -> None:
    out = tmp_path / "new" / "out"
    result = runner.invoke(app, ["experiment", FIGURE, "--out-dir", str(out), "-q"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == [
        "experiment.json",
        "table-5-1.csv",
        "table-5-2.csv",
        "table-5-3.csv",
        "table-5-4.csv",
        "tables.md",
    ]

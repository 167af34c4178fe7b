"""Atomic writes keep what was there on failure and give normal permissions."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from robocell_cli.io import write_atomic


def test_write_and_permissions(tmp_path: Path) -> None:
    target = tmp_path / "sub" / "out.json"
    write_atomic(target, "{}\n", make_parents=True)
    assert target.read_text() == "{}\n"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask
    assert [p.name for p in target.parent.iterdir()] == ["out.json"]  # no temp file left


def test_failure_keeps_previous_content(tmp_path: Path) -> None:
    target = tmp_path / "out.txt"
    target.write_text("old")
    with pytest.raises(TypeError):
        write_atomic(target, 42)  # type: ignore[arg-type]
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_same_file_sees_through_spellings_and_links(tmp_path: Path) -> None:
    from robocell_cli.io import same_file

    cell = tmp_path / "cell.yaml"
    cell.write_text("x")
    (tmp_path / "sub").mkdir()
    os.link(cell, tmp_path / "hard.yaml")
    (tmp_path / "soft.yaml").symlink_to(cell)
    assert same_file(tmp_path / "sub" / ".." / "cell.yaml", cell)
    assert same_file(tmp_path / "hard.yaml", cell)
    assert same_file(tmp_path / "soft.yaml", cell)
    assert not same_file(tmp_path / "other.yaml", cell)  # missing
    assert not same_file("-", cell)
    assert not same_file("/dev/stdout", "/dev/stdin")  # special files never are


def test_write_files_writes_all_and_leaves_no_temporary(tmp_path: Path) -> None:
    from robocell_cli.io import write_files

    out = tmp_path / "a" / "b"
    written = write_files(out, {"x.txt": "1\n", "y.bin": b"\x00"})
    assert written == [out / "x.txt", out / "y.bin"]
    assert sorted(p.name for p in out.iterdir()) == ["x.txt", "y.bin"]
    assert (out / "y.bin").read_bytes() == b"\x00"


def test_write_files_refuses_names_that_leave_the_directory(tmp_path: Path) -> None:
    from robocell_cli.io import OutputPathError, write_files

    for name in ("../x.txt", "sub/x.txt", "..", ""):
        with pytest.raises(OutputPathError, match="is not a file name"):
            write_files(tmp_path, {name: "1"})
    assert list(tmp_path.iterdir()) == []

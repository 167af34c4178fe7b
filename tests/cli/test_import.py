"""``robocell import bukata``: bounded reading, bounded nesting, all-or-nothing writes that
neither overwrite (without --force) nor follow symbolic links (issue 25, items 1-3)."""

from __future__ import annotations

import errno
import os
import re
import resource
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from typer.testing import CliRunner

from robocell_cli.cell.load import dump_cell, load_cell
from robocell_cli.cli.app import app
from robocell_cli.importers.bukata import import_bukata
from tests.conftest import FIXTURES, ROOT

BUKATA = FIXTURES / "bukata"
MINIMAL = BUKATA / "minimal.xml"
TWO_ROBOTS = BUKATA / "two-robots.xml"
ADVICE = "raise it with `robocell --max-input-mib MIB COMMAND ...`"
ROBOCELL = (sys.executable, "-m", "robocell_cli")
runner = CliRunner()


def _import(*args: str) -> tuple[int, str, str]:
    result = runner.invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def _no_traceback(*texts: str) -> None:
    assert all("Traceback" not in text for text in texts)


# -- 1. the input limit ------------------------------------------------------------------


def test_a_dataset_over_the_input_limit_is_refused_before_it_is_read(tmp_path: Path) -> None:
    """The minimal dataset padded with a comment to 10 bytes over 1 MiB: refused under
    ``--max-input-mib 1`` from its size, imported under ``--max-input-mib 2``."""
    text = MINIMAL.read_bytes()
    padding = 1024**2 + 10 - len(text) - len(b"<!--  -->\n")
    big = tmp_path / "big.xml"
    big.write_bytes(text + b"<!-- " + b"x" * padding + b" -->\n")
    assert big.stat().st_size == 1024**2 + 10
    out = tmp_path / "out"
    code, stdout, stderr = _import(
        "--max-input-mib", "1", "import", "bukata", str(big), "-o", str(out)
    )
    assert code == 2
    assert stdout == ""
    assert stderr.splitlines() == [
        f"error: {big}: file of 1,048,586 bytes is larger than the input limit, 1 MiB "
        f"(1,048,576 bytes); {ADVICE}"
    ]
    assert not out.exists()
    code, stdout, stderr = _import(
        "--max-input-mib", "2", "import", "bukata", str(big), "-o", str(out)
    )
    assert code == 0, stderr
    assert load_cell(out / "big.yaml").cycle_time == 10.0


def test_dev_zero_is_read_only_up_to_the_limit(tmp_path: Path) -> None:
    """/dev/zero has no size: at most limit + 1 bytes are read.  The child's address space
    is capped at 2 GiB, so reading without a bound fails at once instead of growing (it
    grew to 23 GB before the fix)."""

    out = str(tmp_path / "out")

    def cap_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (2 * 1024**3, 2 * 1024**3))

    done = subprocess.run(
        [*ROBOCELL, "--max-input-mib", "1", "import", "bukata", "/dev/zero", "--out", out],
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=cap_memory,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert done.returncode == 2, done.stderr
    _no_traceback(done.stdout, done.stderr)
    assert done.stderr.splitlines() == [
        "error: /dev/zero: file larger than the input limit, 1 MiB (1,048,576 bytes); " + ADVICE
    ]
    assert not (tmp_path / "out").exists()


def test_a_fifo_is_read_only_up_to_the_limit(tmp_path: Path) -> None:
    """A writer offers 2 MiB through a FIFO; the import stops after 1 MiB + 1 byte."""
    fifo = tmp_path / "data.xml"
    os.mkfifo(fifo)

    def feed() -> None:
        try:
            with fifo.open("wb") as handle:
                handle.write(b"<" * (2 * 1024**2))
        except BrokenPipeError:  # the reader stopped at the limit, as it should
            pass

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    code, _, stderr = _import(
        "--max-input-mib", "1", "import", "bukata", str(fifo), "-o", str(tmp_path / "out")
    )
    writer.join(timeout=30)
    assert code == 2
    assert stderr.splitlines() == [
        f"error: {fifo}: file larger than the input limit, 1 MiB (1,048,576 bytes); {ADVICE}"
    ]


# -- 2. nesting --------------------------------------------------------------------------


def test_xml_nested_a_thousand_deep_is_a_located_error(tmp_path: Path) -> None:
    """One element a line under the declaration: the element at depth 65 is on line 66."""
    deep = tmp_path / "deep.xml"
    lines = ['<?xml version="1.0"?>', "<dataset>"]
    lines += ["<a>"] * 999 + ["</a>"] * 999 + ["</dataset>"]
    deep.write_text("\n".join(lines) + "\n")
    code, stdout, stderr = _import("import", "bukata", str(deep), "-o", str(tmp_path / "out"))
    assert code == 2
    _no_traceback(stdout, stderr)
    assert stderr.splitlines() == [
        f"error: {deep}:66: elements nested deeper than 64 levels (at <a>)"
    ]


# -- 3. writing the cell files -----------------------------------------------------------


def test_an_existing_cell_file_is_kept_unless_force(tmp_path: Path) -> None:
    target = tmp_path / "two-robots.yaml"
    target.write_text("old\n")
    code, stdout, stderr = _import("import", "bukata", str(TWO_ROBOTS), "-o", str(tmp_path))
    assert code == 2
    assert stdout == ""
    assert stderr.splitlines() == [
        f"error: {target}: already exists; not replaced; give --force to replace it"
    ]
    assert target.read_text() == "old\n"
    code, _, stderr = _import("import", "bukata", str(TWO_ROBOTS), "-o", str(tmp_path), "--force")
    assert code == 0, stderr
    assert target.read_text() == dump_cell(import_bukata(TWO_ROBOTS)[0])


def test_a_symbolic_link_in_the_directory_is_never_followed(tmp_path: Path) -> None:
    """Without --force the link is refused; with it the link itself is replaced by the cell
    file, and the file it pointed to, outside the directory, stays as it was."""
    outside = tmp_path / "outside.yaml"
    outside.write_text("victim\n")
    out = tmp_path / "out"
    out.mkdir()
    link = out / "two-robots.yaml"
    link.symlink_to(outside)
    code, _, stderr = _import("import", "bukata", str(TWO_ROBOTS), "-o", str(out))
    assert code == 2
    assert stderr.splitlines() == [
        f"error: {link}: is a symbolic link (to {str(outside)!r}), which is never followed; "
        "not replaced; give --force to replace it"
    ]
    assert link.is_symlink() and outside.read_text() == "victim\n"
    code, _, stderr = _import("import", "bukata", str(TWO_ROBOTS), "-o", str(out), "--force")
    assert code == 0, stderr
    assert not link.is_symlink()
    assert load_cell(link) == import_bukata(TWO_ROBOTS)[0]
    assert outside.read_text() == "victim\n"


def _ten_instances(tmp_path: Path) -> Path:
    """A dataset of ten copies of the minimal instance (cells ten-1 ... ten-10)."""
    text = MINIMAL.read_text()
    instance = text[text.index("<instance>") : text.index("</instance>") + len("</instance>")]
    path = tmp_path / "ten.xml"
    path.write_text(
        '<?xml version="1.0"?>\n<dataset>\n' + "\n".join([instance] * 10) + "\n</dataset>\n"
    )
    return path


def test_when_the_fifth_of_ten_files_cannot_be_written_none_is(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The disk fills up at the fifth file (its fsync fails): no cell file, no temporary
    file is left, and what was in the directory is untouched."""
    source = _ten_instances(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine\n")
    real_fsync = os.fsync
    calls = []

    def fsync_filling_the_disk(fd: int) -> None:
        calls.append(fd)
        if len(calls) == 5:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", fsync_filling_the_disk)
    code, stdout, stderr = _import("import", "bukata", str(source), "-o", str(out))
    assert code == 2
    _no_traceback(stdout, stderr)
    assert stderr.splitlines() == [
        f"error: {out / 'ten-5.yaml'}: cannot write: No space left on device; nothing was written"
    ]
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]
    assert (out / "keep.txt").read_text() == "mine\n"


def test_a_failed_rename_puts_every_replaced_file_back(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With --force over ten existing files, the third rename fails: the two files already
    replaced get their old content back, the others were never touched."""
    source = _ten_instances(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    for k in range(1, 11):
        (out / f"ten-{k}.yaml").write_text(f"old {k}\n")
    real_replace = os.replace
    calls = []

    def replace_failing_third(src: str, dst: str) -> None:
        calls.append(dst)
        if len(calls) == 3:
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace_failing_third)
    code, _, stderr = _import("import", "bukata", str(source), "-o", str(out), "--force")
    assert code == 2
    assert stderr.splitlines() == [
        f"error: {out / 'ten-3.yaml'}: cannot write: Input/output error; nothing was written"
    ]
    assert sorted(p.name for p in out.iterdir()) == sorted(f"ten-{k}.yaml" for k in range(1, 11))
    for k in range(1, 11):
        assert (out / f"ten-{k}.yaml").read_text() == f"old {k}\n"


def test_a_missing_directory_created_for_a_failed_import_is_removed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    source = _ten_instances(tmp_path)
    out = tmp_path / "new" / "cells"
    real_fsync = os.fsync
    calls = []

    def fsync_failing_last(fd: int) -> None:
        calls.append(fd)
        if len(calls) == 10:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", fsync_failing_last)
    code, _, stderr = _import("import", "bukata", str(source), "-o", str(out))
    assert code == 2
    assert re.fullmatch(r"error: .*ten-10\.yaml: cannot write: .*nothing was written\n", stderr)
    assert list(tmp_path.iterdir()) == [source]


def test_the_input_file_is_never_replaced(tmp_path: Path) -> None:
    """An XML dataset named ``cell.yaml`` imported into its own directory would become
    ``cell.yaml``: refused even with --force."""
    source = tmp_path / "cell.yaml"
    source.write_bytes(MINIMAL.read_bytes())
    code, _, stderr = _import("import", "bukata", str(source), "-o", str(tmp_path), "--force")
    assert code == 2
    assert stderr.splitlines() == [f"error: {source}: is an input file; it is never replaced"]
    assert source.read_bytes() == MINIMAL.read_bytes()

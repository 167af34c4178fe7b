"""Files: the one reader of input files and the checked, atomic writer of every output file.

Reading: :func:`read_text` and :func:`read_json` turn every OS, decoding and JSON error
into an :class:`~robocell_cli.errors.InputError` naming the file (and the line and column
of malformed JSON); cell files, schedule JSON, estimator models and batch baselines are
all read through them.  A file over the input limit (:data:`DEFAULT_MAX_BYTES` unless
:func:`input_limit` or a ``max_bytes`` argument raises it) is refused before it is read, with
an :class:`InputTooLargeError`.

Writing:

* :func:`check_output_path` refuses, before any work is done, an output path that cannot be
  written: a directory, a missing parent directory, a parent that is not a directory or
  not writable.  ``-`` means standard output.
* :func:`write_atomic` writes a regular file atomically: the text goes to a temporary file in
  the target's directory, is flushed to disk and then renamed over the target, so a crash or
  an error never leaves a half-written file and never destroys what was there before.  A
  symbolic link is followed (its target is replaced, the link stays); a special file
  (``/dev/stdout``, a FIFO) is written in place; ``-`` is standard output.
* :func:`exclusive` takes an advisory lock (``.NAME.lock`` next to the file) so that two
  processes writing the same file refuse rather than lose one another's rows.
"""

from __future__ import annotations

import contextlib
import json
import os
import stat
import sys
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from robocell_cli.errors import EXIT_BAD_INPUT, InputError, OptionsError, Problem, RobocellError

DEFAULT_MAX_BYTES = 16 * 1024 * 1024
"""Largest input file read by default, bytes (16 MiB: about 50 times the largest benchmark
cell, a 30-robot, 1,200-vertex, 2,000-zone cell of about 0.5 MB)."""

_max_bytes = DEFAULT_MAX_BYTES


def current_input_limit() -> int:
    """The input limit in force, bytes (:data:`DEFAULT_MAX_BYTES` unless changed)."""
    return _max_bytes


def set_input_limit(max_bytes: int) -> int:
    """Make ``max_bytes`` the process's input limit (bytes); returns the previous one.

    Raises
    ------
    OptionsError
        If ``max_bytes`` is not a positive integer.
    """
    global _max_bytes
    if isinstance(max_bytes, bool) or not isinstance(max_bytes, int) or max_bytes < 1:
        raise OptionsError(
            OptionsError.literal(
                f"the input limit must be a positive number of bytes, not {max_bytes!r}"
            )
        )
    previous, _max_bytes = _max_bytes, max_bytes
    return previous


@contextlib.contextmanager
def input_limit(max_bytes: int) -> Iterator[None]:
    """Read files of up to ``max_bytes`` bytes while inside (the previous limit after)."""
    previous = set_input_limit(max_bytes)
    try:
        yield
    finally:
        set_input_limit(previous)


INPUT_LIMIT_PHRASE = "larger than the input limit"
"""What every :class:`InputTooLargeError` message says (a batch row carries only the text)."""


class InputTooLargeError(InputError):
    """An input file over the input limit (exit 2); ``limit_bytes`` is the limit."""

    def __init__(self, file: str, limit_bytes: int, size_bytes: int | None) -> None:
        self.limit_bytes = limit_bytes
        what = f"file of {size_bytes:,} bytes is" if size_bytes is not None else "file"
        super().__init__(
            [
                Problem(
                    file,
                    None,
                    None,
                    "",
                    f"{what} {INPUT_LIMIT_PHRASE}, {_size(limit_bytes)}",
                )
            ]
        )


def _size(n_bytes: int) -> str:
    """``16 MiB (16,777,216 bytes)``, or ``1,000 bytes`` below one MiB."""
    mib = n_bytes / 1024**2
    if n_bytes < 1024**2:
        return f"{n_bytes:,} bytes"
    return f"{mib:g} MiB ({n_bytes:,} bytes)"


def read_text(path: str | Path, max_bytes: int | None = None) -> str:
    """Read a UTF-8 text file, turning OS and decoding errors into an :class:`InputError`.

    Parameters
    ----------
    path
        The file.
    max_bytes
        Largest size accepted, bytes (default: :func:`current_input_limit`); a larger file is
        refused before it is read (a pipe or device is read up to one byte past the limit).

    Raises
    ------
    InputTooLargeError
        If the file is larger than the limit.
    InputError
        If it cannot be read or is not UTF-8 text.
    """
    limit = current_input_limit() if max_bytes is None else max_bytes
    path = Path(path)
    file = str(path)
    try:
        info = path.stat()
        if stat.S_ISREG(info.st_mode) and info.st_size > limit:
            raise InputTooLargeError(file, limit, info.st_size)
        with path.open("rb") as handle:
            raw = handle.read(limit + 1)
        if len(raw) > limit:
            raise InputTooLargeError(file, limit, None)
    except FileNotFoundError:
        raise InputError([Problem(file, None, None, "", "no such file")]) from None
    except IsADirectoryError:
        raise InputError([Problem(file, None, None, "", "is a directory, not a file")]) from None
    except OSError as exc:
        raise InputError([Problem(file, None, None, "", f"cannot read: {exc.strerror}")]) from None
    if b"\x00" in raw:
        raise InputError([Problem(file, None, None, "", "not a text file (binary data)")])
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            [Problem(file, None, None, "", f"not UTF-8 text (byte {exc.start})")]
        ) from None


def _reject_constant(value: str) -> float:
    raise ValueError(f"{value} is not a finite number")


MAX_JSON_DEPTH = 64
"""Deepest nesting of arrays and objects accepted in a JSON document (as for YAML cells,
``cell.load.MAX_DEPTH``; robocell's documents nest at most 6 levels).  Python's parser
raises ``RecursionError`` at about 1,000."""


def _too_deep(text: str, file: str, line_offset: int) -> InputError | None:
    """The located error for the first bracket nested deeper than :data:`MAX_JSON_DEPTH`
    (outside strings), or ``None``; one linear scan."""
    depth = 0
    line, line_start = 1, 0
    in_string = escaped = False
    for k, char in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                in_string = False
        elif char == '"':
            in_string = True
        elif char in "[{":
            depth += 1
            if depth > MAX_JSON_DEPTH:
                message = f"nested deeper than {MAX_JSON_DEPTH} levels"
                problem = Problem(file, line + line_offset, k - line_start + 1, "", message)
                return InputError([problem])
        elif char in "]}":
            depth -= 1
        if char == "\n":
            line, line_start = line + 1, k + 1
    return None


def parse_json(text: str, file: str, line_offset: int = 0) -> Any:
    """Parse JSON text (NaN and Infinity rejected, nesting at most :data:`MAX_JSON_DEPTH`
    levels); a located :class:`InputError` if bad."""
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        line = exc.lineno + line_offset
        raise InputError(
            [Problem(file, line, exc.colno, "", f"malformed JSON: {exc.msg}")]
        ) from None
    except RecursionError:
        too_deep = _too_deep(text, file, line_offset)
        assert too_deep is not None  # Python's limit is far above MAX_JSON_DEPTH
        raise too_deep from None
    except ValueError as exc:
        raise InputError.at(file, f"malformed JSON: {exc}") from None
    if _nesting(data) > MAX_JSON_DEPTH:
        too_deep = _too_deep(text, file, line_offset)
        assert too_deep is not None
        raise too_deep
    return data


def _nesting(data: Any) -> int:
    """Depth of nested lists and dicts in parsed JSON (a scalar: 0), without recursion."""
    deepest = 0
    stack = [(data, 1)]
    while stack:
        node, depth = stack.pop()
        children = node.values() if isinstance(node, dict) else node
        if isinstance(node, dict | list):
            deepest = max(deepest, depth)
            stack.extend((child, depth + 1) for child in children)
    return deepest


def read_json(path: str | Path, max_bytes: int | None = None) -> Any:
    """Read a JSON file (see :func:`read_text` and :func:`parse_json`)."""
    return parse_json(read_text(path, max_bytes), str(path))


STDOUT = "-"
"""The output path that means standard output."""


class OutputPathError(RobocellError):
    """An output path that cannot be written (the message names it and says why)."""

    exit_code = EXIT_BAD_INPUT


def is_stdout(path: str | Path) -> bool:
    """Whether ``path`` is ``-``, standard output."""
    return str(path) == STDOUT


def check_output_path(path: str | Path, what: str = "output") -> None:
    """Refuse an output path that cannot be written, before any work is done.

    Parameters
    ----------
    path
        The file to be written (``-``: standard output, always accepted).
    what
        How the message names the path (e.g. ``--out``).

    Raises
    ------
    OutputPathError
        If ``path`` is a directory, its parent directory does not exist or is not a
        directory, or the parent (for a new file or a regular file) or the file itself (for
        a special file) is not writable.
    """
    if is_stdout(path):
        return
    path = Path(path)
    target = Path(os.path.realpath(path))  # a symbolic link is written through
    if target.is_dir():
        raise OutputPathError(f"{what} {str(path)!r} is a directory; give a file name")
    parent = target.parent
    if not parent.exists():
        raise OutputPathError(
            f"{what} {str(path)!r}: directory {str(parent)!r} does not exist (create it first)"
        )
    if not parent.is_dir():
        raise OutputPathError(f"{what} {str(path)!r}: {str(parent)!r} is not a directory")
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        if not os.access(target, os.W_OK):
            raise OutputPathError(f"{what} {str(path)!r} is not writable")
        return
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputPathError(
            f"{what} {str(path)!r}: cannot create files in directory {str(parent)!r}"
        )


def same_file(a: str | Path, b: str | Path) -> bool:
    """Whether paths ``a`` and ``b`` name one file: the same inode where both exist (hard
    links, symbolic links, ``./x`` and ``x``), else the same resolved path; ``-`` (standard
    output) is no file."""
    if is_stdout(a) or is_stdout(b):
        return False
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return os.path.realpath(a) == os.path.realpath(b)


def check_not_an_input(
    path: str | Path, inputs: Iterable[str | Path], what: str = "output"
) -> None:
    """Refuse an output that is one of the command's input files: writing it would
    replace the input (``batch x.yaml --csv x.yaml``).

    Raises
    ------
    OutputPathError
        Naming the output (``what``) and the input.
    """
    for source in inputs:
        if same_file(path, source):
            raise OutputPathError(
                f"{what} {str(path)!r} is the input file {str(source)!r}; writing it would "
                "replace the input: give another file name"
            )


def write_atomic(path: str | Path, data: str | bytes, make_parents: bool = False) -> None:
    """Write ``data`` to ``path``: atomically for a regular file, in place for a special one.

    Parameters
    ----------
    path
        The target; ``-`` writes to standard output; a symbolic link is followed.
    data
        Text (written as UTF-8) or bytes.
    make_parents
        Create missing parent directories (for files inside an output directory the
        command owns); otherwise a missing parent is an error.
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    if is_stdout(path):
        sys.stdout.flush()
        sys.stdout.buffer.write(raw)
        sys.stdout.buffer.flush()
        return
    path = Path(os.path.realpath(path))
    if path.exists() and not stat.S_ISREG(path.stat().st_mode):
        with path.open("wb") as handle:  # a device or a FIFO: write in place
            handle.write(raw)
        return
    directory = path.parent
    if make_parents:
        directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        # mkstemp creates 0600; give the file the permissions it had, or a plain open()'s
        if path.exists():
            mode = stat.S_IMODE(path.stat().st_mode)
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.fchmod(fd, mode)
        with os.fdopen(fd, "wb") as handle:
            handle.write(raw)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class OutputLockedError(OutputPathError):
    """Another process holds the lock of an output file."""


@contextlib.contextmanager
def exclusive(path: str | Path, what: str = "output") -> Iterator[None]:
    """Hold an advisory lock on output ``path`` for the duration (POSIX ``flock``).

    The lock is a file ``.NAME.lock`` next to the target (the target itself is replaced by
    :func:`write_atomic`, so it cannot carry the lock); it is left in place.  Standard
    output and special files are not locked.

    Raises
    ------
    OutputLockedError
        At once, if another process holds the lock.
    """
    try:
        import fcntl
    except ImportError:  # not POSIX: no locking
        yield
        return
    if is_stdout(path):
        yield
        return
    target = Path(os.path.realpath(path))
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        yield
        return
    lock_path = target.with_name(f".{target.name}.lock")
    fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise OutputLockedError(
                f"{what} {str(path)!r} is being written by another robocell process "
                f"(lock {str(lock_path)!r}); wait for it to finish or choose another file"
            ) from None
        try:
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)

"""Import of the Bukata et al. robotic-cell XML datasets (CTU Prague) into robocell cells.

The format (``dataset > instance+``, see ``docs/bukata-format.md``) describes each robot by
static activities (the robot stays at a point) and dynamic activities (movements between two
points) that alternate in a fixed cyclic order, plus time lags between activity starts,
collision pairs, power-saving modes and the production cycle time.  The mapping onto the cell
format:

* a dynamic activity becomes a vertex (its movement: duration bounds and energy function) and
  the static activity that follows it becomes that vertex's post-wait (``post_wait`` its
  minimal duration, ``max_stay`` its maximal one, ``wait_power.after`` its motors-on power);
  ``wait_power.before`` is the motors-on power of the static activity before the movement;
* a robot's vertices start with the movement after its ``last_in_cycle`` static activity, so
  its cycle ends where the dataset's does and time-lag heights carry over unchanged;
* a time lag becomes a :class:`~robocell_cli.cell.model.Link` between the events that start
  its two activities: a dynamic activity starts with its vertex's movement (``start``), a
  static one when the movement of the vertex it belongs to ends (``end``);
* collision pairs become collision zones (movement -> phase ``M``, location -> phase ``W``);
* power modes other than pid 0 (motors on) become the robot's ``idle_modes``; their
  location-dependent powers become the vertices' ``idle_power`` (10000 W: forbidden, null).

Alternative locations, movements and orders (the generated datasets) become positions, paths
and free orders (docs/bukata-format.md).  What is malformed or the cell format cannot express
(a fixed order that is not one alternating cycle, negative lags, lags within one robot) is
refused with an
:class:`~robocell_cli.cell.load.InputError` whose problems name the XML element and its line.

The package splits the import into safe XML reading (:mod:`.xmltree`), XML to records
(:mod:`.records`) and records to a cell (:mod:`.convert`); this module holds the entry
points.  The XML is read with the standard library's expat parser; documents with a document type
declaration (``<!DOCTYPE``, ``<!ENTITY``) are refused, so no entity is ever expanded.
"""

from __future__ import annotations

import bz2
import lzma
import zlib
from pathlib import Path

from robocell_cli.cell.load import InputError, Problem
from robocell_cli.cell.model import Cell
from robocell_cli.importers.bukata.convert import (
    _convert_instance,
    mode_name,
)
from robocell_cli.importers.bukata.records import (
    _read_instance,
)
from robocell_cli.importers.bukata.xmltree import (
    XmlElement,
    _Bad,
    _check,
    _text,
    parse_xml,
    safe_name,
)
from robocell_cli.io import InputTooLargeError, current_input_limit
from robocell_cli.io import read_bytes as read_within_limit

__all__ = [
    "XmlElement",
    "cells_from_xml",
    "import_bukata",
    "mode_name",
    "parse_xml",
    "read_bytes",
    "safe_name",
]


# -- entry points ------------------------------------------------------------------------


_COMPRESSED = {
    b"\xfd7zXZ\x00": "xz",
    b"\x1f\x8b": "gzip",
    b"BZh": "bzip2",
}
"""Magic bytes of the compressions the datasets are shipped in (the field's `.xml.xz`)."""

COMPRESSED_SUFFIXES = (".xz", ".gz", ".bz2")
"""File name endings of compressed datasets (dropped, with ``.xml``, from the cells' names)."""


def read_bytes(path: Path) -> bytes:
    """Read a dataset file within the input limit (:func:`robocell_cli.io.read_bytes`),
    decompressing an xz, gzip or bzip2 file (told by its first bytes) within the same
    limit: a file whose content is larger than it is refused before more is expanded.

    Raises
    ------
    InputError
        If it cannot be read or decompressed; an
        :class:`~robocell_cli.io.InputTooLargeError` if it or its content is larger than
        the input limit (a pipe or device is read up to one byte past it).
    """
    raw = read_within_limit(path)
    kind = next((k for magic, k in _COMPRESSED.items() if raw.startswith(magic)), None)
    if kind is None:
        return raw
    limit = current_input_limit()
    try:
        if kind == "xz":
            data = lzma.LZMADecompressor().decompress(raw, max_length=limit + 1)
        elif kind == "bzip2":
            data = bz2.BZ2Decompressor().decompress(raw, max_length=limit + 1)
        else:
            data = zlib.decompressobj(16 + zlib.MAX_WBITS).decompress(raw, limit + 1)
    except (lzma.LZMAError, OSError, zlib.error, EOFError) as exc:
        raise InputError(
            [Problem(str(path), None, None, "", f"cannot decompress ({kind}): {exc}")]
        ) from None
    if len(data) > limit:
        raise InputTooLargeError(f"{path} (its {kind} content)", limit, None)
    return data


def dataset_stem(path: Path) -> str:
    """The base of the cells' names: the file name without ``.xml`` and a compression
    suffix (``medium_cells_dev.xml.xz`` -> ``medium_cells_dev``)."""
    name = path.name
    for suffix in COMPRESSED_SUFFIXES:
        name = name.removesuffix(suffix)
    return Path(name).stem


def cells_from_xml(data: bytes, file: str = "<string>", stem: str = "bukata") -> list[Cell]:
    """Convert a Bukata dataset given as bytes into validated cells.

    Parameters
    ----------
    data
        The XML document.
    file
        File name used in problems and in the cells' descriptions.
    stem
        Base of the cell names: ``stem`` for a single instance, ``stem-K`` (K = 1, 2, ...)
        for the K-th of several.

    Returns
    -------
    list[Cell]
        One fully cyclic (``cycles: free``) cell per instance, in document order.

    Raises
    ------
    InputError
        Malformed XML, a missing or unknown element or attribute, a non-numeric value, an
        unknown reference, or something the cell format cannot express; each problem names
        the element (path and source line).
    """
    root = parse_xml(data, file)
    try:
        if root.tag != "dataset":
            raise _Bad(root, f"expected the root element <dataset>, got <{root.tag}>")
        _check(root, optional=("name", "desc"), some=("instance",))
        dataset_text = [t for t in (_text(root, k) for k in ("name", "desc")) if t]
    except _Bad as bad:
        raise InputError([bad.problem(file)]) from None
    elements = root.all("instance")
    base = safe_name(stem, "bukata")
    problems: list[Problem] = []
    cells: list[Cell] = []
    for k, element in enumerate(elements, start=1):
        name = base if len(elements) == 1 else f"{base}-{k}"
        try:
            cells.append(_convert_instance(_read_instance(element, file, dataset_text), name, file))
        except InputError as exc:
            problems.extend(exc.problems)
    if problems:
        raise InputError(problems)
    return cells


def import_bukata(path: str | Path) -> list[Cell]:
    """Read a Bukata et al. robotic-cell XML file and convert each instance into a cell.

    Parameters
    ----------
    path
        The ``.xml`` file, or one compressed with xz, gzip or bzip2 (``.xml.xz``); its
        name without ``.xml`` and the compression's suffix names the cells (``STEM`` or
        ``STEM-K``).

    Returns
    -------
    list[Cell]
        One validated cell per instance.

    Raises
    ------
    InputError
        See :func:`cells_from_xml`; also for a file that cannot be read.
    """
    path = Path(path)
    return cells_from_xml(read_bytes(path), str(path), dataset_stem(path))

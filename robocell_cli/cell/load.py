"""Reading cell files: safe YAML, validation, and errors located in the file.

Every problem becomes one :class:`Problem` with the file, line and column, the path in the
document (``robots[1].vertices[0].movement.max``), what is wrong and what is allowed.

Limits (docs/reliability.md): a file larger than :data:`DEFAULT_MAX_BYTES` is refused before
it is read (``max_bytes`` or :func:`robocell_cli.io.input_limit` raises the limit); YAML
aliases may add at most :data:`MAX_ALIAS_EXPANSION` nodes to the document and may not refer
to themselves; nesting deeper than :data:`MAX_DEPTH` is refused; a mapping that repeats a key
is refused with both lines named.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from robocell_cli.cell.model import Cell, CellCrossReferenceError
from robocell_cli.errors import InputError as InputError
from robocell_cli.errors import Problem as Problem
from robocell_cli.io import DEFAULT_MAX_BYTES as DEFAULT_MAX_BYTES
from robocell_cli.io import read_text as read_text

Location = tuple[str | int, ...]

MAX_ALIAS_EXPANSION = 10_000
"""Most YAML nodes that aliases (``*name``) may add to a document when expanded."""

MAX_DEPTH = 64
"""Deepest nesting of mappings and sequences accepted in a YAML document."""


def dotted_path(loc: Location) -> str:
    """``("robots", 1, "vertices", 0)`` -> ``robots[1].vertices[0]``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _node_at(root: yaml.Node | None, loc: Location) -> yaml.Node | None:
    """The deepest YAML node along ``loc`` (the whole path where it exists)."""
    node = root
    for part in loc:
        if isinstance(node, yaml.MappingNode):
            nxt = None
            for key, value in node.value:
                if isinstance(key, yaml.ScalarNode) and key.value == str(part):
                    nxt = value
                    break
            if nxt is None:
                return node
            node = nxt
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int):
            if part >= len(node.value):
                return node
            node = node.value[part]
        else:
            return node
    return node


def _key_node(root: yaml.Node | None, loc: Location) -> yaml.Node | None:
    """For an unknown key, the node of the key itself (so the column points at the typo)."""
    parent = _node_at(root, loc[:-1])
    if isinstance(parent, yaml.MappingNode) and loc:
        for key, _ in parent.value:
            if isinstance(key, yaml.ScalarNode) and key.value == str(loc[-1]):
                return key
    return None


def _problem(
    file: str, root: yaml.Node | None, loc: Location, message: str, at_key: bool = False
) -> Problem:
    node = (_key_node(root, loc) if at_key else None) or _node_at(root, loc)
    line = col = None
    if node is not None:
        line, col = node.start_mark.line + 1, node.start_mark.column + 1
    return Problem(file, line, col, dotted_path(loc), message)


_ALLOWED_HINTS = {
    "greater_than": "allowed: > {gt}",
    "greater_than_equal": "allowed: >= {ge}",
    "less_than_equal": "allowed: <= {le}",
    "less_than": "allowed: < {lt}",
}


def pydantic_message(err: Any) -> str:
    """One line for one pydantic error (an entry of ``ValidationError.errors()``): what is
    wrong, what is allowed, and the value given."""
    kind = err["type"]
    msg = str(err["msg"])
    if kind == "extra_forbidden":
        return "unknown key (check its spelling; see `robocell schema` for the allowed keys)"
    if kind == "missing":
        return "required key is missing"
    if kind in ("value_error", "assertion_error"):
        msg = msg.removeprefix("Value error, ").removeprefix("Assertion failed, ")
    hint = _ALLOWED_HINTS.get(kind)
    ctx = err.get("ctx") or {}
    if hint and ctx:
        with contextlib.suppress(KeyError):
            msg += f" ({hint.format(**ctx)})"
    if "input" in err and kind not in ("missing",) and not isinstance(err["input"], dict | list):
        msg += f"; got {err['input']!r}"
    return msg


_FAST_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's safe loader where PyYAML was built with it (about 10x faster), else PyYAML's."""


class _Loader(_FAST_LOADER):
    """The safe loader, composing the node graph first so that it can be checked."""


def _malformed(exc: yaml.YAMLError, file: str) -> InputError:
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        col = mark.column + 1 if mark else None
        what = " ".join(x for x in (exc.context, exc.problem) if x)
        return InputError([Problem(file, line, col, "", f"malformed YAML: {what}")])
    return InputError([Problem(file, None, None, "", f"malformed YAML: {exc}")])


def _at(file: str, node: yaml.Node, path: str, message: str) -> Problem:
    return Problem(file, node.start_mark.line + 1, node.start_mark.column + 1, path, message)


_MERGE_TAG = "tag:yaml.org,2002:merge"


def check_node_graph(root: yaml.Node, file: str) -> None:
    """Refuse alias bombs, self-referring aliases, deep nesting and repeated keys.

    The composed graph shares one node per anchor, so the expanded size of every node is
    counted once per node (linear time) rather than by expanding it.

    Raises
    ------
    InputError
        Naming the place: the alias budget (:data:`MAX_ALIAS_EXPANSION`), the nesting
        limit (:data:`MAX_DEPTH`), a recursive alias, or a duplicate key with both lines.
    """
    size: dict[int, int] = {}
    on_stack: set[int] = set()
    # iterative depth-first walk: (node, path, depth, children pushed?)
    stack: list[tuple[yaml.Node, str, int, bool]] = [(root, "", 0, False)]
    while stack:
        node, path, depth, expanded = stack.pop()
        key = id(node)
        if expanded:
            on_stack.discard(key)
            total = 1
            for grown, _ in _children(node):
                total += size[id(grown)]
            size[key] = total
            continue
        if key in size:
            continue
        if key in on_stack:
            raise InputError([_at(file, node, path, "a YAML alias refers to itself")])
        if depth > MAX_DEPTH:
            raise InputError([_at(file, node, path, f"nested deeper than {MAX_DEPTH} levels")])
        if isinstance(node, yaml.MappingNode):
            _check_duplicate_keys(node, path, file)
        on_stack.add(key)
        stack.append((node, path, depth, True))
        for child, part in _children(node):
            if id(child) in on_stack:
                raise InputError([_at(file, child, path, "a YAML alias refers to itself")])
            if id(child) not in size:
                stack.append((child, _join(path, part), depth + 1, False))
    added = size[id(root)] - len(size)
    if added > MAX_ALIAS_EXPANSION:
        raise InputError(
            [
                Problem(
                    file,
                    None,
                    None,
                    "",
                    f"YAML aliases expand the document by {added} nodes; at most "
                    f"{MAX_ALIAS_EXPANSION} are allowed (write the values out instead)",
                )
            ]
        )


def _join(path: str, part: str | int | None) -> str:
    if part is None:
        return path
    if isinstance(part, int):
        return f"{path}[{part}]"
    return f"{path}.{part}" if path else part


def _children(node: yaml.Node) -> list[tuple[yaml.Node, str | int | None]]:
    if isinstance(node, yaml.SequenceNode):
        return [(child, k) for k, child in enumerate(node.value)]
    if isinstance(node, yaml.MappingNode):
        out: list[tuple[yaml.Node, str | int | None]] = []
        for key, value in node.value:
            name = key.value if isinstance(key, yaml.ScalarNode) else None
            out.append((key, None))
            out.append((value, name))
        return out
    return []


def _check_duplicate_keys(node: yaml.MappingNode, path: str, file: str) -> None:
    seen: dict[tuple[str, str], yaml.Node] = {}
    for key, _ in node.value:
        if not isinstance(key, yaml.ScalarNode) or key.tag == _MERGE_TAG:
            continue
        ident = (key.tag, key.value)
        if ident in seen:
            first = seen[ident].start_mark.line + 1
            raise InputError(
                [
                    _at(
                        file,
                        key,
                        _join(path, key.value),
                        f"duplicate key {key.value!r}: first given on line {first}, "
                        f"again on line {key.start_mark.line + 1}",
                    )
                ]
            )
        seen[ident] = key


def compose_checked(text: str, file: str) -> yaml.Node | None:
    """The YAML node graph of ``text`` after :func:`check_node_graph` (``None``: empty)."""
    loader = _Loader(text)
    try:
        root = loader.get_single_node()
    except yaml.YAMLError as exc:
        raise _malformed(exc, file) from None
    finally:
        loader.dispose()
    if root is not None:
        check_node_graph(root, file)
    return root


def _construct(root: yaml.Node | None, file: str) -> Any:
    if root is None:
        return None
    loader = _Loader("")
    try:
        return loader.construct_document(root)
    except yaml.YAMLError as exc:
        raise _malformed(exc, file) from None
    finally:
        loader.dispose()


def cell_from_text(text: str, file: str = "<string>") -> Cell:
    """Validate a cell given as YAML text; :class:`InputError` lists every problem."""
    tree = compose_checked(text, file)
    data = _construct(tree, file)
    if data is None:
        raise InputError([Problem(file, None, None, "", "empty file: expected a cell mapping")])
    return _validated(data, file, tree)


def cell_from_dict(data: Any, source: str = "<cell>") -> Cell:
    """Validate a cell given as Python data (as the YAML would parse; built in code).

    Raises
    ------
    InputError
        One problem per violated rule, located by its path in ``data`` (named ``source``).
    """
    return _validated(data, source, None)


def _validated(data: Any, file: str, tree: yaml.Node | None) -> Cell:
    """The cell of parsed ``data``; problems located in ``tree`` (YAML nodes) if given."""
    if not isinstance(data, dict):
        raise InputError(
            [
                _problem(
                    file,
                    tree,
                    (),
                    f"expected a mapping of cell keys, got a {type(data).__name__}",
                )
            ]
        )
    try:
        return Cell.model_validate(data, context={"base_dir": _base_dir(file)})
    except ValidationError as exc:
        problems = [
            _problem(
                file,
                tree,
                tuple(err["loc"]),
                pydantic_message(err),
                at_key=err["type"] == "extra_forbidden",
            )
            for err in exc.errors()
        ]
        raise InputError(problems) from None
    except CellCrossReferenceError as exc:
        raise InputError([_problem(file, tree, loc, msg) for loc, msg in exc.problems]) from None


def _base_dir(file: str) -> Path:
    """Where the relative paths of cell ``file`` start (URDFs, meshes): its directory, the
    current directory for a cell not read from a file."""
    path = Path(file)
    return path.resolve().parent if path.is_file() else Path.cwd()


def load_cell(path: str | Path, max_bytes: int | None = None) -> Cell:
    """Read and validate a cell file.

    Parameters
    ----------
    path
        The cell file (YAML).
    max_bytes
        Largest file size accepted, bytes (default: the input limit in force,
        :data:`DEFAULT_MAX_BYTES` unless :func:`robocell_cli.io.input_limit` raised it).

    Raises
    ------
    InputError
        With one located problem per violated rule.
    """
    path = Path(path)
    return cell_from_text(read_text(path, max_bytes), str(path))


def dump_cell(cell: Cell) -> str:
    """The cell as YAML text (aliases, no defaults), which :func:`cell_from_text` reads back."""
    data = cell.model_dump(mode="json", by_alias=True, exclude_defaults=True)
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)

"""Safe XML reading for the Bukata importer: a small tree that knows its source lines, and
the located problems (element path and line) every later stage reports."""

from __future__ import annotations

import math
import re
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from xml.parsers import expat

from robocell_cli.cell.load import InputError, Problem

_DECIMAL = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_INTEGER = re.compile(r"[+-]?\d+")
_NAME_CHAR = re.compile(r"[^A-Za-z0-9_.\- ]")
_TRUE, _FALSE = ("true", "1"), ("false", "0")

MAX_XML_DEPTH = 64
"""Deepest element nesting read.  The dataset format nests 10 deep at most (``dataset >
instance > robots > robot > activities > dynamic-activity > movements > movement >
energy-function > monomial``); a deeper document is refused while it is parsed, before the
recursive stages (element paths, records) could exhaust Python's stack."""


# -- a small XML tree that knows its source lines ----------------------------------------


@dataclass
class XmlElement:
    """An XML element with its source line and its path in the document.

    Attributes
    ----------
    tag, attrs
        Element name and attributes, as written.
    line
        1-based line of the start tag.
    children
        Child elements in document order.
    text
        The element's own character data, stripped.
    path
        XPath-like location, e.g. ``dataset/instance/robots/robot[2]/name`` (an index is
        given where several siblings share the name).
    """

    tag: str
    attrs: dict[str, str]
    line: int
    children: list[XmlElement] = field(default_factory=list)
    text: str = ""
    path: str = ""

    def all(self, tag: str) -> list[XmlElement]:
        """The child elements called ``tag``."""
        return [c for c in self.children if c.tag == tag]

    def first(self, tag: str) -> XmlElement | None:
        """The first child element called ``tag``, or ``None``."""
        return next((c for c in self.children if c.tag == tag), None)


def _set_paths(element: XmlElement, path: str) -> None:
    element.path = path
    counts = Counter(c.tag for c in element.children)
    seen: Counter[str] = Counter()
    for child in element.children:
        seen[child.tag] += 1
        index = f"[{seen[child.tag]}]" if counts[child.tag] > 1 else ""
        _set_paths(child, f"{path}/{child.tag}{index}")


def parse_xml(data: bytes, file: str) -> XmlElement:
    """Parse an XML document safely into an :class:`XmlElement` tree.

    Parameters
    ----------
    data
        The document's bytes (its XML declaration says how they are encoded).
    file
        File name used in problems.

    Returns
    -------
    XmlElement
        The root element.

    Raises
    ------
    InputError
        If the document is not well-formed XML, has a document type declaration or nests
        elements deeper than :data:`MAX_XML_DEPTH`.
    """
    for marker in (b"<!DOCTYPE", b"<!ENTITY"):
        at = data.find(marker)
        if at >= 0:
            raise InputError([_dtd_problem(file, data[:at].count(b"\n") + 1)])
    parser = expat.ParserCreate()
    parser.buffer_text = True
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[XmlElement] = []
    texts: list[list[str]] = []
    roots: list[XmlElement] = []

    def refuse_dtd(*_: object) -> None:
        raise InputError([_dtd_problem(file, parser.CurrentLineNumber)])

    def start(tag: str, attrs: dict[str, str]) -> None:
        if len(stack) >= MAX_XML_DEPTH:
            message = f"elements nested deeper than {MAX_XML_DEPTH} levels (at <{tag}>)"
            raise InputError([Problem(file, parser.CurrentLineNumber, None, "", message)])
        element = XmlElement(tag, dict(attrs), parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(element)
        stack.append(element)
        texts.append([])

    def end(_tag: str) -> None:
        stack.pop().text = "".join(texts.pop()).strip()

    def characters(chunk: str) -> None:
        if texts:
            texts[-1].append(chunk)

    parser.StartDoctypeDeclHandler = refuse_dtd
    parser.EntityDeclHandler = refuse_dtd
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = characters
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        message = f"malformed XML: {expat.ErrorString(exc.code)}"
        raise InputError([Problem(file, exc.lineno, exc.offset + 1, "", message)]) from None
    root = roots[0]
    _set_paths(root, root.tag)
    return root


def _dtd_problem(file: str, line: int) -> Problem:
    return Problem(
        file,
        line,
        None,
        "",
        "document type declarations (<!DOCTYPE>, <!ENTITY>) are refused: the dataset "
        "format needs none, and entities are unsafe to expand",
    )


# -- located problems --------------------------------------------------------------------


class _Bad(Exception):
    """One problem at an element (or one of its attributes), raised while reading."""

    def __init__(self, element: XmlElement, message: str, attr: str | None = None) -> None:
        super().__init__(message)
        self.element = element
        self.message = message
        self.attr = attr

    def problem(self, file: str) -> Problem:
        path = self.element.path + (f"/@{self.attr}" if self.attr else "")
        return Problem(file, self.element.line, None, path, self.message)


@contextmanager
def _item(bads: list[_Bad]) -> Iterator[None]:
    """Record a problem of one item (activity, lag, ...) and go on with the next one."""
    try:
        yield
    except _Bad as bad:
        bads.append(bad)


def _raise_if(bads: list[_Bad], file: str) -> None:
    if bads:
        raise InputError([b.problem(file) for b in bads])


def _tags(tags: list[str]) -> str:
    return ", ".join(f"<{t}>" for t in tags)


def _check(
    element: XmlElement,
    *,
    one: tuple[str, ...] = (),
    optional: tuple[str, ...] = (),
    some: tuple[str, ...] = (),
    many: tuple[str, ...] = (),
    attrs: tuple[str, ...] = (),
    optional_attrs: tuple[str, ...] = (),
) -> None:
    """Check an element's children and attributes against the dataset schema.

    ``one``: exactly one; ``optional``: at most one; ``some``: at least one; ``many``: any
    number.  Namespaced attributes (``xmlns:xsi``, ``xsi:...``) are ignored.
    """
    allowed = [*one, *optional, *some, *many]
    for child in element.children:
        if child.tag not in allowed:
            hint = f"allowed: {_tags(sorted(allowed))}" if allowed else "it has no child elements"
            raise _Bad(child, f"unknown element <{child.tag}> in <{element.tag}> ({hint})")
    counts = Counter(c.tag for c in element.children)
    for tag in (*one, *some):
        if counts[tag] == 0:
            raise _Bad(element, f"missing element <{tag}> in <{element.tag}>")
    for tag in (*one, *optional):
        if counts[tag] > 1:
            raise _Bad(element.all(tag)[1], f"<{tag}> given more than once in <{element.tag}>")
    known = [*attrs, *optional_attrs]
    for name in element.attrs:
        if name not in known and ":" not in name and name != "xmlns":
            hint = f"allowed: {', '.join(known)}" if known else "it has none"
            raise _Bad(element, f"unknown attribute {name!r} of <{element.tag}> ({hint})", name)
    for name in attrs:
        if name not in element.attrs:
            raise _Bad(element, f"missing attribute {name!r} of <{element.tag}>")


def _leaf(parent: XmlElement, tag: str) -> XmlElement | None:
    """The text-only child ``tag`` of ``parent`` (checked to have no children/attributes)."""
    child = parent.first(tag)
    if child is not None:
        _check(child)
    return child


def _text(parent: XmlElement, tag: str) -> str | None:
    """The text of an optional text-only child; ``None`` if absent or empty."""
    child = _leaf(parent, tag)
    return child.text or None if child is not None else None


def _parse_number(
    element: XmlElement,
    raw: str,
    what: str,
    attr: str | None,
    *,
    integer: bool,
    minimum: float | None,
) -> float:
    pattern = _INTEGER if integer else _DECIMAL
    kind = "an integer" if integer else "a number"
    if not pattern.fullmatch(raw):
        raise _Bad(element, f"{what} must be {kind}, got {raw!r}", attr)
    value = float(raw)
    if not math.isfinite(value):
        raise _Bad(element, f"{what} is too large: {raw!r}", attr)
    if minimum is not None and value < minimum:
        raise _Bad(element, f"{what} must be >= {minimum:g}, got {raw}", attr)
    return value


def _number(parent: XmlElement, tag: str, *, minimum: float | None = 0.0) -> float:
    """The decimal value of the required text-only child ``tag``."""
    child = _leaf(parent, tag)
    assert child is not None  # required children are checked by _check first
    return _parse_number(child, child.text, f"<{tag}>", None, integer=False, minimum=minimum)


def _integer(parent: XmlElement, tag: str, *, minimum: int | None = 0) -> int:
    """The integer value of the required text-only child ``tag``."""
    child = _leaf(parent, tag)
    assert child is not None
    return int(_parse_number(child, child.text, f"<{tag}>", None, integer=True, minimum=minimum))


def _attr_number(element: XmlElement, name: str, *, minimum: float | None = 0.0) -> float:
    what = f"attribute {name!r} of <{element.tag}>"
    raw = element.attrs[name].strip()
    return _parse_number(element, raw, what, name, integer=False, minimum=minimum)


def _attr_integer(element: XmlElement, name: str, *, minimum: int | None = 0) -> int:
    what = f"attribute {name!r} of <{element.tag}>"
    raw = element.attrs[name].strip()
    return int(_parse_number(element, raw, what, name, integer=True, minimum=minimum))


def safe_name(text: str | None, fallback: str) -> str:
    """A valid robocell name from free text: unsupported characters become ``_``.

    Parameters
    ----------
    text
        The name in the dataset (``None`` or blank: use ``fallback``).
    fallback
        Name to use when ``text`` gives none.
    """
    name = _NAME_CHAR.sub("_", (text or "").strip())[:150].rstrip()
    if not name:
        name = fallback
    if not re.match(r"[A-Za-z0-9_]", name):
        name = "_" + name
    return name

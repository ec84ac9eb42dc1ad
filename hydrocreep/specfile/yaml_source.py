"""Safe reading of a YAML spec into plain data, remembering the line of every key.

- Only the standard tags (mappings, sequences, strings, numbers, booleans, null) are accepted:
  no ``!!python/...`` objects, no binary or timestamp values (an explicit ``!!timestamp``).
- Scalars follow YAML 1.2's core schema, not PyYAML's YAML 1.1 rules: ``2.35e4`` and ``1e-9``
  are floats (1.1 makes them strings); ``0o11`` and ``0x1f`` are integers, while ``1:30`` and
  ``9_0`` are text (1.1 reads 90); only ``true``/``false`` are booleans (1.1 also takes
  ``yes``, ``no``, ``on``, ``off``). A decimal with a leading zero such as ``011`` is refused:
  1.1 reads it as the octal 9, 1.2 as 11. A date such as ``2027-06-30`` is text, as in 1.2 (1.1
  reads a timestamp); the field that takes a date checks it.
- Duplicate keys are errors, not silently overwritten.
- Anchors, aliases and merge keys (``<<``) work, but the document may expand to at most
  :data:`MAX_NODES` nodes, which defuses "billion laughs" alias bombs; an alias inside the
  value it names (a recursive document) and nesting deeper than :data:`MAX_DEPTH` are refused.
- Files larger than :data:`MAX_BYTES`, binary files and non-UTF-8 files are refused.
"""

from __future__ import annotations

import os
import re
import stat
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import yaml

from hydrocreep.specfile.numbers import YAML12_FLOAT, YAML12_INT
from hydrocreep.specfile.problems import SpecError, SpecProblem, format_field
from hydrocreep.specfile.safe_text import excerpt

__all__ = ["MAX_BYTES", "MAX_DEPTH", "MAX_NODES", "SourceMap", "parse_yaml", "read_text"]

#: Largest spec file read [bytes]. A design with hundreds of operating points fits in a few
#: tens of kilobytes.
MAX_BYTES = 1024 * 1024
#: Most nodes a document may expand to, aliases counted each time they are used.
MAX_NODES = 100_000
#: Deepest nesting of mappings and lists; a spec needs four levels.
MAX_DEPTH = 32

Path = tuple[str | int, ...]

if TYPE_CHECKING:
    _BaseLoader = yaml.SafeLoader
else:  # libyaml's parser where installed
    _BaseLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_FLOAT_TAG = "tag:yaml.org,2002:float"
_INT_TAG = "tag:yaml.org,2002:int"
_BOOL_TAG = "tag:yaml.org,2002:bool"
# A plain scalar that YAML 1.1 and 1.2 read as different integers (``011``: 9 or 11).
_AMBIGUOUS_INT_TAG = "tag:hydrocreep,2026:ambiguous-int"
_ALLOWED_SCALAR_TAGS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    _FLOAT_TAG,
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}
_MAP_TAG = "tag:yaml.org,2002:map"
_STR_TAG = "tag:yaml.org,2002:str"
_SEQ_TAG = "tag:yaml.org,2002:seq"
_MERGE_TAG = "tag:yaml.org,2002:merge"

# YAML 1.2 core schema (YAML 1.2.2, section 10.3.2): floats and integers as every number of a
# spec is read (hydrocreep.specfile.numbers), and booleans.
_LEADING_ZERO_INT = re.compile(r"^[-+]?0[0-9]+$")
_YAML12_BOOL = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")


def _construct_int(loader: Any, node: yaml.ScalarNode) -> int:
    """An integer by YAML 1.2's rules (``0o`` octal, ``0x`` hexadecimal, else decimal)."""
    text = str(loader.construct_scalar(node)).strip()
    if text[:2] in ("0o", "0x"):
        return int(text[2:], 8 if text[1] == "o" else 16)
    return int(text, 10)


def _construct_bool(loader: Any, node: yaml.ScalarNode) -> bool:
    text = str(loader.construct_scalar(node)).strip().lower()
    if text not in ("true", "false"):
        raise ValueError("a boolean is true or false")
    return text == "true"


#: The tags resolved so far, by (node kind, plain value, implicit flags): the resolvers below
#: depend on nothing else (no path resolvers), and libyaml's composer calls back into Python's
#: regular expressions for every key and value (a tenth of reading a spec). Bounded in entries
#: and in each one's text: a long text (a note of a megabyte) is resolved anew, not kept for the
#: rest of the process (a judge of a folder reads thousands of specs).
_RESOLVED: dict[tuple[Any, Any, Any], str] = {}
_RESOLVED_MAX = 4096
#: Longest value remembered [characters]: keys, numbers with units and names are far shorter.
_RESOLVED_MAX_TEXT = 128


class _CachedResolver:
    """``resolve`` of PyYAML's resolver, remembered (:data:`_RESOLVED`)."""

    def resolve(self, kind: Any, value: Any, implicit: Any) -> str:
        key = (kind, value, implicit)
        tag = _RESOLVED.get(key)
        if tag is None:
            tag = super().resolve(kind, value, implicit)  # type: ignore[misc]
            if len(_RESOLVED) < _RESOLVED_MAX and (value is None or len(value) <= _RESOLVED_MAX_TEXT):
                _RESOLVED[key] = tag
        return tag


class _SpecLoader(_CachedResolver, _BaseLoader):
    """Safe loader with YAML 1.2's core schema (libyaml's parser where installed)."""


class _MarkingLoader(_CachedResolver, yaml.SafeLoader):
    """The same schema in PyYAML's Python composer, which also records where each alias used
    as a mapping key stands (libyaml's composer hands back the anchored node and forgets the
    alias). Used only to locate a duplicate key made through an alias."""

    def __init__(self, text: str) -> None:
        super().__init__(text)
        self.key_alias_lines: dict[tuple[int, int], int] = {}

    def compose_node(self, parent: Any, index: Any) -> Any:
        if index is None and isinstance(parent, yaml.MappingNode) and self.check_event(yaml.AliasEvent):
            self.key_alias_lines[(id(parent), len(parent.value))] = cast(Any, self).peek_event().start_mark.line + 1
        return super().compose_node(parent, index)


for _loader in (_SpecLoader, _MarkingLoader):
    _loader.yaml_implicit_resolvers = {
        first: [(tag, regexp) for tag, regexp in resolvers
                if tag not in (_FLOAT_TAG, _INT_TAG, _BOOL_TAG, "tag:yaml.org,2002:timestamp")]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }
    _loader.add_implicit_resolver(_BOOL_TAG, _YAML12_BOOL, list("tTfF"))
    _loader.add_implicit_resolver(_INT_TAG, YAML12_INT, list("-+0123456789"))
    _loader.add_implicit_resolver(_AMBIGUOUS_INT_TAG, _LEADING_ZERO_INT, list("-+0"))
    _loader.add_implicit_resolver(_FLOAT_TAG, YAML12_FLOAT, list("-+0123456789."))
    _loader.add_constructor(_INT_TAG, _construct_int)
    _loader.add_constructor(_BOOL_TAG, _construct_bool)


class _AliasedDuplicate(Exception):
    """A duplicate key made through an alias, found by libyaml's composer: parse again with
    :class:`_MarkingLoader` to say where the alias stands."""


@dataclass
class SourceMap:
    """Where each key and item of a parsed document stands: ``path -> (file, 1-based line)``."""

    locations: dict[Path, tuple[str, int]] = field(default_factory=dict)

    def location_of(self, path: Path) -> tuple[str, int] | None:
        """Location of ``path``, or of its nearest ancestor that exists (for a missing key).

        Parameters
        ----------
        path
            the field's keys and indices from the document's root

        Returns
        -------
        location : tuple[str, int] | None
            ``(file, line)``, the line from 1; None where nothing on the path is located
        """
        for end in range(len(path), -1, -1):
            location = self.locations.get(tuple(path[:end]))
            if location is not None:
                return location
        return None

    def line_of(self, path: Path) -> int | None:
        """Line of ``path``, or of its nearest ancestor that exists (:meth:`location_of`).

        Parameters
        ----------
        path
            the field's keys and indices from the document's root

        Returns
        -------
        line : int | None
            the line, from 1; None where nothing on the path is located
        """
        location = self.location_of(path)
        return location[1] if location is not None else None

    def without(self, prefixes: list[Path]) -> SourceMap:
        """This map less the locations at and below each of ``prefixes`` (values that a child
        spec replaced: their old items no longer exist).

        Parameters
        ----------
        prefixes
            the paths whose locations go

        Returns
        -------
        source : SourceMap
            without them
        """
        if not prefixes:
            return self
        gone = set(prefixes)
        return SourceMap({
            path: where for path, where in self.locations.items()
            if not any(path[:end] in gone for end in range(1, len(path) + 1))
        })

    def overlaid_by(self, child: SourceMap) -> SourceMap:
        """This map with the child's locations winning, as after a deep merge of the child.

        Parameters
        ----------
        child
            SourceMap, the child spec's

        Returns
        -------
        source : SourceMap
            both, the child's winning
        """
        return SourceMap({**self.locations, **child.locations})


SPEC_SUFFIXES = (".yaml", ".yml")


def is_spec_name(name: str) -> bool:
    """Whether a file name is a spec's: ``*.yaml`` or ``*.yml``, in any case.

    Parameters
    ----------
    name
        a file name

    Returns
    -------
    spec : bool
        whether it is a spec's
    """
    return name.lower().endswith(SPEC_SUFFIXES)


@dataclass(frozen=True)
class TextKind:
    """What a text file read by :func:`read_text` is, for its limit and its messages."""

    noun: str = "spec"               # "a spec may be at most ..."
    described: str = "a YAML spec"   # "is a binary file ..., not a YAML spec"
    max_bytes: int = MAX_BYTES


SPEC_TEXT = TextKind()


def read_stdin(name: str, kind: TextKind = SPEC_TEXT) -> str:
    """A spec from standard input, with the checks of :func:`read_text`; ``name`` names it.

    Parameters
    ----------
    name
        the text's name, for messages
    kind
        TextKind, what the text is, for its limit and its messages

    Returns
    -------
    text : str
        the text read
    """
    import sys

    data = sys.stdin.buffer.read(kind.max_bytes + 1) if hasattr(sys.stdin, "buffer") else sys.stdin.read(
        kind.max_bytes + 1).encode("utf-8")
    return _decode(data, name, kind)


def read_text(path: str | os.PathLike[str], kind: TextKind = SPEC_TEXT) -> str:
    """Read a spec file (or another ``kind`` of text file) as text, refusing what is too
    large, binary or not UTF-8.

    Parameters
    ----------
    path
        the file
    kind
        TextKind, what the file is, for its limit and its messages

    Returns
    -------
    text : str
        the text read
    """
    name = os.fspath(path)

    def problem(message: str, line: int | None = None) -> SpecError:
        return SpecError([SpecProblem(name, line, "", message)])

    try:
        mode = os.stat(name).st_mode
        if stat.S_ISDIR(mode):
            raise IsADirectoryError
        if not stat.S_ISREG(mode):  # a FIFO or a device would block or never end
            raise problem("is not a regular file")
        with open(name, "rb") as handle:
            size = os.fstat(handle.fileno()).st_size
            if size > kind.max_bytes:
                raise problem(f"file is {size:,} bytes; a {kind.noun} may be at most {kind.max_bytes:,} bytes")
            data = handle.read(kind.max_bytes + 1)
    except IsADirectoryError:
        raise problem(f"is a directory, not {kind.described} file") from None
    except FileNotFoundError:
        raise problem("no such file") from None
    except PermissionError:
        raise problem("cannot be read: permission denied") from None
    except OSError as error:
        raise problem(f"cannot be read: {error.strerror or error}") from None
    return _decode(data, name, kind)


def _decode(data: bytes, name: str, kind: TextKind = SPEC_TEXT) -> str:
    def problem(message: str, line: int | None = None) -> SpecError:
        return SpecError([SpecProblem(name, line, "", message)])

    if len(data) > kind.max_bytes:  # grew while being read, or not a regular file
        raise problem(f"file is larger than {kind.max_bytes:,} bytes, the limit for a {kind.noun}")
    if b"\x00" in data:
        line = data.count(b"\n", 0, data.index(b"\x00")) + 1
        raise problem(f"is a binary file (it contains NUL bytes), not {kind.described}", line)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise problem(
            f"is not UTF-8 text (byte 0x{data[error.start]:02x} at offset {error.start}); "
            f"save the {kind.noun} as UTF-8",
            line,
        ) from None
    return text


def parse_yaml(text: str, file: str) -> tuple[Any, SourceMap]:
    """Parse one YAML document into dicts, lists and scalars, with the line of every key.

    Parameters
    ----------
    text
        one YAML document
    file
        its name, for messages

    Returns
    -------
    data : Any
        the document as dicts, lists and scalars
    source : SourceMap
        the line of every key
    """
    try:
        return _parse(text, file, _SpecLoader)
    except _AliasedDuplicate:
        return _parse(text, file, _MarkingLoader)


def _unreadable_character(text: str, file: str, error: yaml.reader.ReaderError) -> SpecProblem:
    """The first character YAML refuses (a control character: ESC, BEL, ...; PyYAML checks the
    whole text before parsing), at its line, with its column: a message gave only its offset."""
    position = int(error.position)
    line = text.count("\n", 0, position) + 1
    column = position - (text.rfind("\n", 0, position) + 1) + 1
    code = error.character if isinstance(error.character, int) else ord(str(error.character))
    shown = f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"
    return SpecProblem(file, line, "", f"column {column}: control character {shown} (U+{code:04X}): {error.reason}; "
                                       "a spec is text, remove it (or write it as an escape in a double-quoted "
                                       "string)")


def syntax_problem(text: str, file: str, error: yaml.MarkedYAMLError) -> SpecProblem:
    """A YAML syntax error at the line and column where the mistake is, with that line.

    A key written without its colon (``pitch_radius 35 mm``) is found by the scanner only on
    the next line, where it gives up looking for the ``:``; the key itself is where the
    colon is missing, so the error is placed there (the scanner's context mark).

    Parameters
    ----------
    text
        the YAML document
    file
        its name, for messages
    error
        the YAML parser's error

    Returns
    -------
    problem : SpecProblem
        the error located where the mistake is
    """
    missing_colon = error.context == "while scanning a simple key" and error.context_mark is not None
    mark = error.context_mark if missing_colon else error.problem_mark or error.context_mark
    if mark is None:
        return SpecProblem(file, None, "", f"YAML syntax error: {error.problem or error.context or 'invalid YAML'}")
    lines = text.splitlines()
    source_line = lines[mark.line] if mark.line < len(lines) else ""
    if missing_colon:
        key = excerpt(source_line.split(" #")[0].strip())
        what = f"no ':' after the key {key!r} (a key and its value are written 'key: value')"
    else:
        what = error.problem or error.context or "invalid YAML"
        if error.context and error.problem:
            what += f" ({error.context}" + (f" from line {error.context_mark.line + 1}"
                                            if error.context_mark is not None and error.context_mark.line != mark.line
                                            else "") + ")"
    return SpecProblem(file, mark.line + 1, "", f"YAML syntax error: {what}", column=mark.column + 1,
                       source_line=source_line)


def _parse(text: str, file: str, loader_class: type) -> tuple[Any, SourceMap]:
    loader = loader_class(text)
    try:
        try:
            root = loader.get_single_node()
        except yaml.MarkedYAMLError as error:
            raise SpecError([syntax_problem(text, file, error)]) from None
        except yaml.reader.ReaderError as error:  # a character YAML does not allow
            raise SpecError([_unreadable_character(text, file, error)]) from None
        except yaml.YAMLError as error:
            raise SpecError([SpecProblem(file, None, "", f"YAML error: {error}")]) from None
        if root is None:
            raise SpecError([SpecProblem(file, None, "", "file is empty; a spec is a YAML mapping")])
        builder = _Builder(loader, file)
        builder.source.locations[()] = (file, root.start_mark.line + 1)
        data = builder.build(root, ())
    finally:
        loader.dispose()
    return data, builder.source


class _Builder:
    """Turns composed YAML nodes into Python data, checking tags, duplicates and size."""

    def __init__(self, loader: Any, file: str) -> None:
        self.loader = loader
        self.file = file
        self.source = SourceMap()
        self.nodes = 0
        self.active: set[int] = set()  # the collection nodes being built, outermost first
        self.keys_built: set[int] = set()  # key nodes seen: seen again, a key is an alias

    def fail(self, node: yaml.Node, path: Path, message: str) -> SpecError:
        return SpecError([SpecProblem(self.file, node.start_mark.line + 1, format_field(path), message)])

    def build(self, node: yaml.Node, path: Path) -> Any:
        if node.tag == _STR_TAG and type(node) is yaml.ScalarNode and self.nodes < MAX_NODES:
            self.nodes += 1  # a text, most of a spec's values: :meth:`_build` in short
            return node.value
        if isinstance(node, yaml.CollectionNode):
            if id(node) in self.active:
                raise self.fail(node, path, "an alias refers to the value that contains it (a recursive document)")
            if len(self.active) >= MAX_DEPTH:
                raise self.fail(node, path, f"nested deeper than {MAX_DEPTH} levels")
            self.active.add(id(node))
            try:
                return self._build(node, path)
            finally:
                self.active.discard(id(node))
        return self._build(node, path)

    def _build(self, node: yaml.Node, path: Path) -> Any:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            top = path[:1]
            raise SpecError([SpecProblem(
                self.file, self.source.line_of(top), format_field(top),
                f"the document expands to more than {MAX_NODES:,} values "
                "(through anchors and aliases?); refusing to read further",
            )])
        if isinstance(node, yaml.MappingNode):
            return self.build_mapping(node, path)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ_TAG:
                raise self.fail(node, path, f"the tag {node.tag!r} is not allowed in a spec")
            items = []
            for index, item in enumerate(node.value):
                self.source.locations.setdefault((*path, index), (self.file, item.start_mark.line + 1))
                items.append(self.build(item, (*path, index)))
            return items
        return self.build_scalar(node, path)

    def build_scalar(self, node: yaml.Node, path: Path) -> Any:
        if node.tag == _AMBIGUOUS_INT_TAG:
            raise self.fail(node, path, (
                f"{excerpt(node.value)} is ambiguous: YAML 1.1 reads a leading zero as octal, YAML 1.2 "
                f"as decimal; write it without the leading zero, or as 0o... for octal"))
        if node.tag == _STR_TAG:
            # what SafeConstructor.construct_yaml_str returns, without its bookkeeping (most of a
            # spec's scalars are texts, and constructing each cost a tenth of judging 1,000 specs)
            return node.value
        if node.tag not in _ALLOWED_SCALAR_TAGS:
            raise self.fail(node, path, f"the tag {excerpt(node.tag)!r} is not allowed in a spec")
        try:
            return self.loader.construct_object(node, deep=True)
        except Exception:
            kind = node.tag.rsplit(":", 1)[-1]
            raise self.fail(node, path, f"cannot read {excerpt(node.value)!r} as {kind}") from None

    def build_mapping(self, node: yaml.MappingNode, path: Path) -> dict[str, Any]:
        if node.tag != _MAP_TAG:
            raise self.fail(node, path, f"the tag {node.tag!r} is not allowed in a spec")
        explicit: dict[str, Any] = {}
        merged: dict[str, Any] = {}
        alias_lines = getattr(self.loader, "key_alias_lines", None)
        for position, (key_node, value_node) in enumerate(node.value):
            if key_node.tag == _MERGE_TAG:
                for source in self.merge_sources(value_node, path):
                    for key, value in source.items():
                        merged.setdefault(key, value)
                continue
            aliased = id(key_node) in self.keys_built
            key = self.build_key(key_node, path)
            child = (*path, key)
            if key in explicit:
                first = self.source.line_of(child)
                line = key_node.start_mark.line + 1
                if aliased:
                    if alias_lines is None:
                        raise _AliasedDuplicate
                    line = alias_lines.get((id(node), position), line)
                raise SpecError([SpecProblem(
                    self.file, line, format_field(child),
                    f"duplicate key {excerpt(key)!r} (first given on line {first})",
                )])
            self.source.locations[child] = (self.file, key_node.start_mark.line + 1)
            explicit[key] = self.build(value_node, child)
        return {**merged, **explicit}

    def build_key(self, node: yaml.Node, path: Path) -> str:
        self.nodes += 1
        self.keys_built.add(id(node))
        if not isinstance(node, yaml.ScalarNode):
            raise self.fail(node, path, "a key must be plain text, not a mapping or a list")
        key = self.build_scalar(node, path)
        if not isinstance(key, str):
            raise self.fail(
                node, path,
                f"the key {node.value!r} must be text; quote it (YAML reads it as {type(key).__name__})",
            )
        return key

    def merge_sources(self, node: yaml.Node, path: Path) -> list[dict[str, Any]]:
        value = self.build(node, path)
        sources = value if isinstance(value, list) else [value]
        if not all(isinstance(source, dict) for source in sources):
            raise self.fail(node, path, "a merge key '<<' takes a mapping or a list of mappings")
        return sources

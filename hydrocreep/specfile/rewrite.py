"""Rewriting values of a spec file in place: a YAML round trip that keeps everything else.

``fit --write`` puts fitted coefficients into a copy of the spec. The file is loaded and dumped
by ruamel.yaml's round-trip mode, which keeps comments, anchors, aliases, quoting, flow and
block styles and the order of keys, so that only the values replaced change (with a comment
saying where each came from). A value may stand on the line after its key or be a block
scalar (``>-``); it is written back as a plain scalar on the key's line. A value that carries
an anchor keeps it; a value that other fields share through that anchor is refused, since
replacing it would change them too. ruamel.yaml is imported only here, only when a spec is
rewritten.
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from hydrocreep.errors import InputError

__all__ = ["Replacement", "replace_values"]


@dataclass(frozen=True)
class Replacement:
    """A new value for the field at a dotted path: ``value`` as YAML should hold it (a string
    with its unit, or a number) and ``note``, the end-of-line comment beside it."""

    value: str | float
    note: str


def replace_values(text: str, replacements: Mapping[str, Replacement]) -> str:
    """``text`` (a spec's YAML) with the field at each dotted path set to its replacement.

    Raises :class:`InputError` for a field not written in this text (inherited through
    ``extends``, merged from ``<<``, or left to its default) and for a value shared with other
    fields through an anchor.

    Parameters
    ----------
    text
        the spec's YAML
    replacements
        dotted path -> Replacement, the value written there

    Returns
    -------
    text : str
        the YAML with the values replaced, its comments and layout kept
    """
    from ruamel.yaml import YAML
    from ruamel.yaml.util import load_yaml_guess_indent

    yaml = YAML(typ="rt")
    yaml.preserve_quotes = True
    yaml.width = 4096  # never fold a long line that was not folded
    _, sequence_indent, sequence_offset = load_yaml_guess_indent(text)
    yaml.indent(mapping=_mapping_indent(text), sequence=sequence_indent or 2, offset=sequence_offset or 0)
    yaml.representer.add_representer(type(None), lambda representer, _: representer.represent_scalar(
        "tag:yaml.org,2002:null", "null"))
    document = yaml.load(text)
    for path, replacement in replacements.items():
        _replace(document, path, replacement)
    out = io.StringIO()
    yaml.dump(document, out)
    return out.getvalue()


def _mapping_indent(text: str) -> int:
    """The indentation of the first nested mapping key in ``text`` (2 where there is none)."""
    for line in text.splitlines():
        stripped = line.lstrip(" ")
        if stripped and line != stripped and not stripped.startswith(("#", "-")) and ":" in stripped:
            return len(line) - len(stripped)
    return 2


def _replace(document: Any, path: str, replacement: Replacement) -> None:
    from ruamel.yaml.comments import CommentedMap

    parts = path.split(".")
    chain: list[tuple[CommentedMap, str]] = []  # (mapping, key) from the top down to the field
    node = document
    for part in parts:
        if not isinstance(node, CommentedMap) or part not in node:
            raise InputError(f"{path}: not written in this spec file (inherited through extends, or left to its "
                             "default); write it in the spec first")
        if part not in _non_merged(node):
            raise InputError(f"{path}: comes from a merge key (<<) in this spec file; write it out at the field first")
        chain.append((node, part))
        node = node[part]
    container, key = chain[-1]
    old = container[key]
    container[key] = _with_anchor_of(old, replacement.value, path, document, chain)
    _comment(chain, replacement.note)


def _non_merged(mapping: Any) -> list[str]:
    """The keys written in ``mapping`` itself, not merged into it from ``<<``."""
    return [key for key, _ in mapping.non_merged_items()] if hasattr(mapping, "non_merged_items") else list(mapping)


def _with_anchor_of(old: Any, value: str | float, path: str, document: Any, chain: list[tuple[Any, str]]) -> Any:
    """``value`` as the node to write: with ``old``'s anchor where ``old`` carries one that
    no alias uses; a field that is an alias gets the value itself (the anchored field keeps
    its own)."""
    from ruamel.yaml.scalarstring import PlainScalarString

    # a plain scalar (a string would otherwise take the style of the one it replaces: >-, quotes)
    plain: Any = PlainScalarString(value) if isinstance(value, str) else float(value)
    anchor = getattr(getattr(old, "anchor", None), "value", None)
    if anchor is None:
        return plain
    places = list(_places_of(document, old))
    here = tuple(key for _, key in chain)
    if len(places) > 1:
        if places[0] != here:  # this field is an alias of a value anchored before it
            return plain
        shared = ", ".join(".".join(map(str, place)) for place in places[1:])
        raise InputError(f"{path}: its value is anchored (&{anchor}) and shared with {shared}; fitting it would change "
                         "those too: write the value out at each field first")
    if isinstance(value, str):
        plain.yaml_set_anchor(anchor, always_dump=True)
        return plain
    from ruamel.yaml import YAML

    return YAML(typ="rt").load(f"v: &{anchor} {value!r}\n")["v"]  # a float that keeps its anchor


def _places_of(node: Any, target: Any, where: tuple[str | int, ...] = ()) -> Any:
    """The paths at which the object ``target`` occurs below ``node``, in document order
    (the first holds the anchor, the others are aliases)."""
    if node is target and where:
        yield where
        return
    if isinstance(node, Mapping):
        for key in _non_merged(node):
            yield from _places_of(node[key], target, (*where, key))
    elif isinstance(node, list):
        for index, item in enumerate(node):
            yield from _places_of(item, target, (*where, index))


def _comment(chain: list[tuple[Any, str]], note: str) -> None:
    """Put ``note`` at the end of the field's line, before the comment that was there; a field
    inside a flow mapping (``{a: 1, b: 2}``) gets it on the line of the nearest block mapping,
    named by its key."""
    from ruamel.yaml.tokens import CommentToken

    prefix = ""
    depth = len(chain) - 1
    while depth > 0 and chain[depth][0].fa.flow_style():
        prefix = f"{chain[depth][1]} " + prefix
        depth -= 1
    mapping, key = chain[depth]
    text = f"{prefix}{note}"
    slot = mapping.ca.items.get(key)
    old = slot[2] if slot and len(slot) > 2 else None
    if old is not None and any(other is not slot and len(other) > 2 and other[2] is old
                               for other in mapping.ca.items.values()):
        old = None  # an alias is given the comment of the line its anchor is on: not this field's
    if old is None:
        if slot:
            slot[2] = None
        mapping.yaml_add_eol_comment(f"# {text}", key)
        return
    line = mapping.lc.value(key)[0] if key in mapping.lc.data else None
    first, _, rest = old.value.partition("\n")
    if old.start_mark.line == line and first.startswith("#"):  # a comment on the field's own line: keep it after
        value = f"# {text}; before: {first.lstrip('#').strip()}\n{rest}"
    else:  # the comment lines below the field: keep them where they are
        value = f"# {text}\n{' ' * old.start_mark.column}{old.value}"
    slot[2] = CommentToken(value, old.start_mark, None)

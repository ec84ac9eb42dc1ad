"""The one envelope of every JSON document hydrocreep writes for its own commands.

Every ``--format json`` document starts with the same keys, in this order::

    {"tool": "hydrocreep", "version": "0.1.0", "schema_version": 1, "command": "simulate",
     "units": {"steady_speed": "rad/s", ...}, ...the command's payload...}

``units`` maps each quantity of the payload (its key, wherever it occurs) to its SI unit
(``"1"``: dimensionless, a fraction rather than a percentage). The payload follows; a command
adds keys to it freely, the envelope stays the same. ``schema_version`` counts incompatible
changes of the documents: a reader checks it before it relies on a key. The JSON Schema of
every command's document ships with the package (:func:`output_schema`).

Formats defined by others (SARIF, JUnit, GitLab's code quality, the spec's JSON Schema) keep
their own shape and carry no envelope.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from hydrocreep import __version__
from hydrocreep.report.json_text import json_text

__all__ = ["ENVELOPE_KEYS", "SCHEMA_VERSION", "envelope", "output_schema", "render_envelope"]

#: Incompatible changes of the documents' shape so far (1: the first enveloped documents).
SCHEMA_VERSION = 1

#: The keys every document starts with, in order.
ENVELOPE_KEYS = ("tool", "version", "schema_version", "command", "units")


def envelope(command: str, units: Mapping[str, str], payload: Mapping[str, Any]) -> dict[str, Any]:
    """The document of ``command``: the envelope, then ``payload`` (whose keys may not be the
    envelope's own). ``units`` maps each payload quantity to its SI unit.

    Parameters
    ----------
    command
        the command's name (``judge``, ``sweep``...)
    units
        each payload quantity -> its SI unit
    payload
        the command's own keys

    Returns
    -------
    document : dict[str, Any]
        dict, the envelope then the payload
    """
    clash = set(ENVELOPE_KEYS) & set(payload)
    if clash:
        raise ValueError(f"the payload of {command} uses the envelope's keys {sorted(clash)}")
    return {"tool": "hydrocreep", "version": __version__, "schema_version": SCHEMA_VERSION, "command": command,
            "units": dict(units), **payload}


def render_envelope(command: str, units: Mapping[str, str], payload: Mapping[str, Any], *,
                    indent: bool = True) -> str:
    """:func:`envelope` as JSON text with a final newline (:func:`json_text`; ``indent=False``:
    on one line).

    Parameters
    ----------
    command
        the command's name
    units
        each payload quantity -> its SI unit
    payload
        the command's own keys
    indent
        whether the JSON is indented (else on one line)

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(envelope(command, units, payload), indent=indent)


def output_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of every command's document, shipped with the package:
    the envelope, and each command's payload under ``$defs``.

    Returns
    -------
    schema : dict[str, Any]
        dict, the JSON Schema
    """
    from importlib.resources import files

    text = files("hydrocreep").joinpath("schemas/output.schema.json").read_text(encoding="utf-8")
    schema: dict[str, Any] = json.loads(text)
    return schema


"""The JSON text of the documents (hydrocreep/report/json_text.py) against the standard library's."""

from __future__ import annotations

import json
import math
import re

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hydrocreep.report.json_text import json_text

# JSON values as the renderers build them: text (any code point but lone surrogates), whole
# numbers, floats of every bit pattern that is finite, None and booleans, nested
texts = st.text(st.characters(exclude_categories=("Cs",)), max_size=12)
leaves = st.none() | st.booleans() | st.integers(-2**63, 2**63 - 1) | st.floats(allow_nan=False, allow_infinity=False) | texts
documents = st.recursive(leaves, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(texts, inner, max_size=4),
                         max_leaves=20)


@given(documents)
def test_the_text_reads_back_as_the_same_document_bit_for_bit(document: object) -> None:
    # every float must come back as the same double (shortest round-trip digits), every text
    # as the same code points; the standard library's reader is the reference
    assert json.loads(json_text(document)) == document
    assert json.loads(json_text(document, indent=False)) == document


@given(documents)
def test_the_text_is_ascii_and_laid_out_as_the_standard_library_lays_it_out(document: object) -> None:
    text = json_text(document)
    assert text.isascii() and text.endswith("\n")
    # the same lines as json.dumps(indent=2), but for how a number or a character is spelled
    # (orjson writes 1e-05 as 0.00001, DEL as \u007f): the layout, with every string and
    # number token replaced (the contents are compared by the test above)
    def shape(json_document: str) -> str:
        return re.sub(r"-?\d+(\.\d+)?([eE][-+]?\d+)?", "N", re.sub(r'"(\\.|[^"\\])*"', "S", json_document))

    assert shape(text) == shape(json.dumps(document, indent=2) + "\n")


def test_a_number_that_is_not_finite_is_written_as_null_and_numpy_scalars_as_numbers() -> None:
    document = {"nan": math.nan, "inf": -math.inf, "float64": np.float64(0.1), "int64": np.int64(3)}
    assert json.loads(json_text(document)) == {"nan": None, "inf": None, "float64": 0.1, "int64": 3}


def test_a_code_point_beyond_the_basic_plane_is_a_surrogate_pair_as_json_writes_it() -> None:
    assert json_text("\U0001F600 \u03b4") == '"\\ud83d\\ude00 \\u03b4"\n'
    assert json.dumps("\U0001F600 \u03b4") == '"\\ud83d\\ude00 \\u03b4"'


def test_a_file_name_that_is_not_utf8_is_written_as_json_writes_it() -> None:
    # os.fsdecode(b"a\xff.yaml"): the byte becomes the lone surrogate U+DCFF, which UTF-8
    # cannot encode; JSON can, as an escape (what the standard library writes)
    document = {"file": "a\udcff.yaml", "values": [1.5, np.float64(0.25)]}
    assert json_text(document) == json.dumps({"file": "a\udcff.yaml", "values": [1.5, 0.25]}, indent=2) + "\n"
    assert json.loads(json_text(document, indent=False)) == {"file": "a\udcff.yaml", "values": [1.5, 0.25]}


def test_the_fingerprint_of_a_finding_takes_a_file_name_that_is_not_utf8() -> None:
    from hydrocreep.report.findings import _fingerprint

    assert _fingerprint("creep", "a\udcff.yaml") != _fingerprint("creep", "a\udcfe.yaml")

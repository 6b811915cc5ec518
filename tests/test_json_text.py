"""common.io.json_text encodes a document as it stands when JSON can (numpy floats are floats) and walks it with
_clean first otherwise: both ways give the same text, and the same refusal for what JSON cannot hold."""
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from common import io
from common.io import json_text

NAN, INF = float("nan"), float("inf")
CASES = {
    "plain dict": {"a": 1, "b": [1.5, -2.25e-300, 3], "c": "x", "d": None, "e": True, "f": {"g": (1, 2.0)}},
    "float64": {"k": np.float64(0.1), "l": [np.float64(1e300), np.float64(-0.0)]},
    "int64": {"n": np.int64(7)},
    "bool_": {"b": np.bool_(True)},
    "0-d array": {"a": np.array(2.5)},
    "n-d array": {"a": np.arange(6.0).reshape(2, 3), "b": np.array([1, 2], dtype=np.int64)},
    "nan nested": {"a": [1.0, NAN], "b": {"c": (INF, -INF)}, "d": np.float64("nan")},
    "float32": {"a": np.float32(0.1)},
    "tuple top": (1.0, np.float64(2.0), [NAN]),
}


def walked(obj, indent):
    return json.dumps(io._clean(obj), indent=indent, allow_nan=False)


@pytest.mark.parametrize("indent", [None, 1, 2])
@pytest.mark.parametrize("name", sorted(CASES))
def test_both_ways_give_the_same_text(name, indent):
    obj = CASES[name]
    try:
        expected = walked(obj, indent)
    except (TypeError, ValueError) as exc:  # the walk refuses (numpy bool_): so does json_text, with the same error
        with pytest.raises(type(exc)):
            json_text(obj, indent=indent)
        return
    assert json_text(obj, indent=indent) == expected


def test_a_document_json_can_hold_is_not_walked(monkeypatch):
    def refuse(obj):
        raise AssertionError("walked")

    monkeypatch.setattr(io, "_clean", refuse)
    doc = {"a": [1.0, np.float64(0.3), 2], "b": {"c": "x"}}
    assert json.loads(json_text(doc, indent=None)) == {"a": [1.0, 0.3, 2], "b": {"c": "x"}}
    with pytest.raises(AssertionError, match="walked"):
        json_text({"a": NAN})  # and one that needs the walk takes it


def test_strict_json_and_the_same_refusal_for_an_object():
    assert json.loads(json_text({"a": NAN, "b": [np.float64(INF)]})) == {"a": None, "b": [None]}
    for bad in ({"s": {1, 2}}, {"o": object()}):
        with pytest.raises(TypeError):
            walked(bad, 2)
        with pytest.raises(TypeError):
            json_text(bad)


FLOATS = st.floats(allow_nan=True, allow_infinity=True)
LEAVES = st.one_of(FLOATS, FLOATS.map(np.float64), st.integers(-2**60, 2**60), st.integers(-99, 99).map(np.int64),
                   st.text(max_size=3), st.none(), st.booleans())
DOCS = st.recursive(LEAVES, lambda inner: st.one_of(st.lists(inner, max_size=4), st.tuples(inner, inner),
                                                    st.dictionaries(st.text(max_size=3), inner, max_size=4)),
                    max_leaves=20)


@settings(max_examples=200, deadline=None)
@given(DOCS, st.sampled_from([None, 2]))
def test_any_nested_document(doc, indent):
    assert json_text(doc, indent=indent) == walked(doc, indent)
    assert not any(isinstance(v, float) and not math.isfinite(v) for v in _leaves(json.loads(json_text(doc))))


def _leaves(v):
    if isinstance(v, dict):
        v = list(v.values())
    if isinstance(v, list):
        return [x for item in v for x in _leaves(item)]
    return [v]

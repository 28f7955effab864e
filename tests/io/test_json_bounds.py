"""load_json_text: numbers that overflow float64 refused, every other one read as json reads it;
nesting and number lengths measured across the chunks the checks read."""

import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from routesearch import RouteFileError
from routesearch.io import bounded_read
from routesearch.io.bounded_read import load_json_text

#: The chunk size is patched once per test (the same for every example): no state to reset.
FIXTURE = HealthCheck.function_scoped_fixture
numbers = st.builds(
    lambda sign, digits, frac, e, esign, exp: (
        f"{sign}{digits}{'.' + frac if frac else ''}{e + esign + exp if e else ''}"
    ),
    st.sampled_from(["", "-"]),
    st.sampled_from(["0", "1", "9", "17", "123456789"]),
    st.sampled_from(["", "5", "000001", "99999999999"]),
    st.sampled_from(["", "e", "E"]),
    st.sampled_from(["", "+", "-"]),
    st.text(alphabet="0123456789", min_size=1, max_size=5),
)


@pytest.fixture(params=[3, 7, 1 << 20], ids=lambda c: f"chunk{c}")
def chunk(request, monkeypatch):
    monkeypatch.setattr(bounded_read, "_CHUNK", request.param)
    return request.param


@settings(max_examples=150, deadline=None, suppress_health_check=[FIXTURE])
@given(number=numbers, pad=st.integers(0, 9))
def test_a_number_is_read_as_python_reads_it_or_refused_when_infinite(chunk, number, pad):
    text = " " * pad + f"[{number}, {number}]"
    value = float(number)  # the oracle: Python's own conversion of the literal
    if math.isinf(value):
        with pytest.raises(RouteFileError, match="overflows float64"):
            load_json_text(text, what="x")
    else:
        assert load_json_text(text, what="x") == json.loads(text)


@settings(max_examples=60, deadline=None, suppress_health_check=[FIXTURE])
@given(depth=st.integers(1, 12), width=st.integers(1, 30), pad=st.integers(0, 9))
def test_depth_and_number_length_across_chunks(chunk, depth, width, pad):
    text = " " * pad + "[" * depth + "1" * width + "]" * depth
    limits = {"max_depth": 6, "max_number": 20}
    if depth > 6:
        with pytest.raises(RouteFileError, match=f"nested {depth} deep"):
            load_json_text(text, what="x", **limits)
    elif width > 20:
        with pytest.raises(RouteFileError, match=f"a number of {width} characters"):
            load_json_text(text, what="x", **limits)
    else:
        assert load_json_text(text, what="x", **limits) == json.loads(text)

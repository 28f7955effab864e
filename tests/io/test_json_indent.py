"""indented() writes what json.dumps(indent=2, ensure_ascii=False) writes, byte for byte."""

import json

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.io.json_indent import indented
from routesearch.io.routefile import motion_record, route_from_labels

scalars = (
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(alphabet=st.sampled_from('ab, :[]{}"\\%π\n'), max_size=6)
)
values = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner),
    max_leaves=20,
)
#: The shapes with fast paths: lists of plain values, of rows, of objects sharing their keys.
plain = st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False, allow_infinity=False)
rows = st.lists(st.lists(plain, min_size=1, max_size=4), min_size=1, max_size=5)
records = st.integers(1, 4).flatmap(
    lambda n: st.lists(
        st.fixed_dictionaries({f"k{i}%s": scalars for i in range(n)}), min_size=1, max_size=5
    )
)


@settings(max_examples=400, deadline=None)
@given(value=values | rows | records | st.lists(plain, min_size=1))
def test_same_text_as_the_standard_library(value):
    assert indented(value) == json.dumps(value, indent=2, ensure_ascii=False)


@settings(max_examples=50, deadline=None)
@given(value=st.dictionaries(st.text(max_size=3), rows | records | values, max_size=4))
def test_same_text_nested_in_an_object(value):
    assert indented(value) == json.dumps(value, indent=2, ensure_ascii=False)


def test_a_route_file_is_laid_out_as_the_standard_library_does():
    r = route_from_labels(list(range(60, 0, -1)), "120-cell", "quotient", closed=True)
    r.times = np.linspace(0.0, 5.0, 60)
    data = {**r.to_dict(), "motion": motion_record(r)}
    assert indented(data) == json.dumps(data, indent=2, ensure_ascii=False)

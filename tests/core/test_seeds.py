"""core.seeds: every seeded function outside the estimator refuses a bad seed in one way.

A negative, non-integral, boolean or too-large seed raised numpy's ValueError or TypeError (or
OR-Tools' "incompatible function arguments"), or was silently truncated (1.5 ran as 1); the
project's error names ``seed``.
"""

from __future__ import annotations

import numpy as np
import pytest

from routesearch import least_turning_route, shortest_route
from routesearch.core.grids import grid_orientations, random_orientations
from routesearch.core.seeds import MAX_SEED, check_seed
from routesearch.errors import InvalidInputError

BAD = [-1, 1.5, 2.0, "3", True, np.bool_(True), MAX_SEED + 1, 2**64, np.float64(2.0), [1]]
CALLS = {
    "shortest_route levels": lambda s: shortest_route("16-cell", seed=s, time_limit=5),
    "shortest_route exact": lambda s: shortest_route(random_orientations(8, 1), seed=s),
    "least_turning_route": lambda s: least_turning_route("16-cell", seed=s, time_limit=5),
    "random_orientations": lambda s: random_orientations(4, s),
}


@pytest.mark.parametrize("call", CALLS)
@pytest.mark.parametrize("seed", BAD, ids=repr)
def test_a_bad_seed_is_refused_naming_seed(call, seed):
    with pytest.raises(InvalidInputError) as err:
        CALLS[call](seed)
    assert err.value.param == "seed"
    assert f"0..{MAX_SEED:,}" in err.value.message


@pytest.mark.parametrize("call", ["shortest_route levels", "shortest_route exact"])
def test_none_is_no_seed_for_a_solve(call):
    with pytest.raises(InvalidInputError) as err:
        CALLS[call](None)
    assert err.value.param == "seed"


def test_numpy_integers_are_seeds_like_ints():
    assert check_seed(np.int64(7)) == 7 and type(check_seed(np.uint32(7))) is int
    np.testing.assert_array_equal(random_orientations(6, np.int32(9)), random_orientations(6, 9))
    assert random_orientations(3, None).shape == (3, 4)  # None: fresh entropy, as documented
    a = shortest_route(random_orientations(9, 2), seed=np.int64(MAX_SEED))
    b = shortest_route(random_orientations(9, 2), seed=MAX_SEED)
    assert a.labels == b.labels


@pytest.mark.parametrize("spec", ["random:5:-1", "random:5:2147483648", "random:5:1.5"])
def test_a_grid_spec_names_its_seed(spec):
    with pytest.raises(InvalidInputError, match="SEED must be an integer") as err:
        grid_orientations(spec)
    assert err.value.param == "spec"

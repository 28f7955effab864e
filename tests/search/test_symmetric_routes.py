"""Routes under a point-group symmetry: optima, counts and listings against independent methods.

The reference distance here is scipy's: the smallest rotation angle between one orientation and
every equivalent of the other (``r_i^-1 r_j g``, ``r_i^-1 g r_j`` on the world side), halved;
Held-Karp and brute force then run on that table alone.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from helpers import held_karp, random_quaternions, smallest_step_paths
from scipy.spatial.transform import Rotation

from routesearch.core.point_groups import misorientation_arcs, point_group
from routesearch.io.route_validation import validate_route
from routesearch.io.routefile import load_route, save_route
from routesearch.search.counting import count_optimal_routes
from routesearch.search.listing import iter_optimal_routes
from routesearch.search.problem import RouteProblem
from routesearch.search.solve import shortest_route

GROUPS = ["1", "2", "222", "4", "422", "3", "32", "6", "622", "23", "432", "532"]


def _scipy_table(q: np.ndarray, name: str, side: str) -> np.ndarray:
    r = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    g = Rotation.from_quat(point_group(name).quaternions[:, [1, 2, 3, 0]])
    n = len(q)
    out = np.full((n, n), np.inf)
    for k in range(len(g)):
        moved = r * g[k] if side == "body" else g[k] * r
        for i in range(n):
            out[i] = np.minimum(out[i], (r[i].inv() * moved).magnitude() / 2.0)
    np.fill_diagonal(out, 0.0)
    return out


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", GROUPS)
def test_shortest_route_is_held_karp_on_the_misorientations(name, side):
    q = random_quaternions(8, seed=GROUPS.index(name) + (50 if side == "world" else 0))
    ref = _scipy_table(q, name, side)
    for kw in ({}, {"start": 2}, {"closed": True}, {"start": 1, "end": 5}):
        p = RouteProblem(q, symmetry=name, symmetry_side=side, **kw)
        r = shortest_route(p)
        want = held_karp(
            ref,
            start=None if "start" not in kw else kw["start"] - 1,
            end=None if "end" not in kw else kw["end"] - 1,
            closed=kw.get("closed", False),
        )
        assert r.status == "OPTIMAL"
        assert r.length == pytest.approx(want, abs=1e-7), kw
        # the route's own steps, recomputed from its quaternions, are the misorientations
        route = r.to_route()
        assert route.length == pytest.approx(r.length, abs=1e-9)
        expected = None if name == "1" else point_group(name).name  # "1": no symmetry at all
        assert route.symmetry == expected and (expected is None or route.symmetry_side == side)


def test_the_symmetric_optimum_is_never_longer_and_usually_shorter():
    q = random_quaternions(9, seed=77)
    plain = shortest_route(RouteProblem(q)).length
    cubic = shortest_route(RouteProblem(q, symmetry="432")).length
    assert cubic < plain - 0.1  # 24 equivalents each: far nearer neighbours


def _grid(resolution: int, group: str, n: int) -> np.ndarray:
    from orix.quaternion import symmetry as orix_symmetry
    from orix.sampling import get_sample_fundamental

    g = get_sample_fundamental(resolution=resolution, point_group=getattr(orix_symmetry, group))
    q = g.data[:n].copy()
    q[:, 1:] *= -1.0  # orix's passive data to active
    return q


@pytest.mark.parametrize("group, orix_group", [("432", "Oh"), ("622", "D6h")])
def test_counts_and_listings_of_a_fundamental_zone_grid(group, orix_group):
    """A regular grid of the fundamental zone: many equal misorientations, so many optima."""
    q = _grid(30, orix_group, 8)
    ref = _scipy_table(q, group, "body")
    p = RouteProblem(q, symmetry=group, start=1)
    # brute force over every route from label 1: the optimal ones
    n = len(q)
    best, optimal = np.inf, set()
    for perm in itertools.permutations(range(1, n)):
        order = (0, *perm)
        length = sum(ref[a, b] for a, b in itertools.pairwise(order))
        if length < best - 1e-9:
            best, optimal = length, {order}
        elif length <= best + 1e-9:
            optimal.add(order)
    assert shortest_route(p).length == pytest.approx(best, abs=1e-9)
    c = count_optimal_routes(p)
    if c.all_smallest:
        assert c.count == len(optimal) == smallest_step_paths(ref, start=0)
        listed = {tuple(int(x) - 1 for x in r) for r in iter_optimal_routes(p)}
        assert listed == optimal


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("side", ["body", "world"])
def test_route_files_record_the_symmetry_and_revalidate(tmp_path, side, closed):
    q = random_quaternions(7, seed=12)
    r = shortest_route(RouteProblem(q, symmetry="622", symmetry_side=side, closed=closed))
    route = r.to_route()
    path = save_route(route, tmp_path / "r.json")
    import json

    data = json.loads(path.read_text())
    assert data["symmetry"] == {"group": "622", "side": side}
    motion = np.asarray(data["motion"]["quaternions"])
    assert len(motion) == 7 + closed
    # each step of the recorded motion is the misorientation of its nodes
    nodes = np.asarray(data["quaternions"])
    nodes = np.vstack([nodes, nodes[:1]]) if closed else nodes
    steps = np.arccos(np.clip(np.einsum("ij,ij->i", motion[:-1], motion[1:]), -1, 1))
    assert np.allclose(steps, misorientation_arcs(nodes[:-1], nodes[1:], "622", side), atol=1e-7)
    assert data["total_rotation"] == pytest.approx(2 * data["length"], abs=1e-12)
    back = load_route(path)
    assert back.symmetry == "622" and back.symmetry_side == side
    v = validate_route(path, q)
    assert v.ok, v.problems
    # a motion that leaves the equivalents, or takes a longer equivalent, is refused
    from routesearch.errors import RouteFileError

    bad = json.loads(path.read_text())
    bad["motion"]["quaternions"][2] = [0.5, 0.5, 0.5, 0.5]
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    with pytest.raises(RouteFileError, match="no equivalent|turns"):
        load_route(tmp_path / "bad.json")


def test_a_set_with_two_equivalent_orientations_is_refused():
    from routesearch.errors import InvalidInputError

    q = np.array([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0.6, 0.8, 0, 0]])
    RouteProblem(q, symmetry="4")
    with pytest.raises(InvalidInputError) as err:
        RouteProblem(q, symmetry="23")
    assert err.value.param == "symmetry"
    with pytest.raises(InvalidInputError) as err:
        RouteProblem(q, metric="paper", symmetry="23")
    assert err.value.param == "metric"


def test_counts_and_estimates_on_a_ring_the_symmetry_closes():
    """Nine rotations about z, 10° apart: without symmetry a chain (2 directed optimal routes);
    under the four-fold 4 the 80° one is 10° from the start, the chain closes to a ring and
    every one of the 9 x 2 directed paths around it is optimal."""
    a = np.radians(np.arange(9) * 10.0)
    q = np.column_stack([np.cos(a / 2), 0 * a, 0 * a, np.sin(a / 2)])
    from routesearch.search.estimate import estimate_route_count

    for group, want in ((None, 2), ("4", 18)):
        p = RouteProblem(q, symmetry=group)
        ref = _scipy_table(q, group or "1", "body")
        assert smallest_step_paths(ref) == want  # by hand from the table alone
        c = count_optimal_routes(p)
        assert c.all_smallest and c.count == want
        r = estimate_route_count(p, samples=500, seed=1)
        assert r.ci_low <= want <= r.ci_high


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["222", "622", "432", "532"])
def test_neighbour_lists_are_the_nearest_by_misorientation(name, side):
    q = random_quaternions(40, seed=30)
    p = RouteProblem(q, symmetry=name, symmetry_side=side)
    idx, dist = p.neighbours(5)
    ref = _scipy_table(q, name, side)
    np.fill_diagonal(ref, np.inf)
    want = np.sort(ref, axis=1)[:, :5]
    assert np.allclose(dist, want, atol=1e-7)
    assert np.allclose(ref[np.arange(40)[:, None], idx], want, atol=1e-7)

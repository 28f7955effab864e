"""Comb inequalities with node-set teeth, from blossoms of the support graph shrunk on tight sets.

A comb is a handle ``H`` and an odd number ``k >= 3`` of pairwise disjoint teeth ``T_i``, each
meeting ``H`` and its complement. Every tour satisfies (Grotschel & Padberg)
``x(E(H)) + sum_i x(E(T_i)) <= |H| + sum_i (|T_i| - 1) - (k + 1) / 2``; a blossom is the comb
whose teeth are single edges.

On clustered sets the LP's solution is a fractional 2-matching *between clusters*: each
cluster ``S`` is tight (``x(delta(S)) = 2``) while the edges joining two clusters share their
value among many nearly equal pairs, none of them at 1, so no blossom of the graph itself is
violated. Shrunk to one node each, the clusters show the odd cycles at 1/2 with teeth at 1 that
the blossom separations find (Applegate, Bixby, Chvatal & Cook, *The Traveling Salesman
Problem*, ch. 7, shrinking for comb heuristics).

The tight sets are the subtour cuts the LP knows (its rows and its pool) that ``x`` holds at
2: the separations found them where they were violated, clusters first. (A Gomory-Hu tree
does not show them: every node's own cut is 2 as well, and a star is a cut tree.) A laminar
family of them is kept, smallest first. Clusters nest (pairs joined at 1, clusters, unions of
clusters), so the graph is shrunk at every height of that family in turn: at height ``h`` each
node joins the largest set of height at most ``h`` that holds it. On each shrunk graph the
fast and the exact blossom separations of :mod:`.blossoms` run; a blossom there whose tooth
edges share no node is a comb of the original graph, its handle the union of the shrunk sets in
it and each tooth the union of its edge's two sets.

Every comb returned is checked on ``x`` itself, and any handle and disjoint odd teeth give a
valid inequality, so the shrinking and the heuristics cost nothing in rigour.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from routesearch.search.solve.exact.blossoms import exact_blossoms, fast_blossoms

__all__ = ["comb_coefficients", "comb_rhs", "comb_violation", "find_combs", "tight_levels"]

#: A set is tight when ``x(delta(S))`` is at most 2 plus this.
TIGHT = 1e-6
#: Shrunk graphs with fewer nodes than this hold no comb worth its row.
MIN_SHRUNK = 6


def comb_coefficients(handle: np.ndarray, teeth: list[np.ndarray], ei, ej) -> np.ndarray:
    """The comb row's coefficients of the edges ``(ei, ej)``: 1 inside the handle, 1 more
    inside a tooth (teeth are disjoint, so at most 2)."""
    inside = (handle[ei] & handle[ej]).astype(float)
    for t in teeth:
        inside += t[ei] & t[ej]
    return inside


def comb_rhs(handle: np.ndarray, teeth: list[np.ndarray]) -> float:
    """``|H| + sum_i (|T_i| - 1) - (k + 1) / 2`` of a comb with ``k`` teeth."""
    return float(int(handle.sum()) + sum(int(t.sum()) - 1 for t in teeth) - (len(teeth) + 1) // 2)


def comb_violation(handle: np.ndarray, teeth: list[np.ndarray], ei, ej, x) -> float:
    """By how much ``x`` violates the comb's row (positive: violated).

    Examples
    --------
    >>> # two triangles at 1/2 joined by three paths of two edges at 1: teeth of 3 nodes
    >>> ei = np.array([0, 1, 0, 3, 4, 3, 0, 6, 1, 7, 2, 8])
    >>> ej = np.array([1, 2, 2, 4, 5, 5, 6, 3, 7, 4, 8, 5])
    >>> x = np.array([0.5] * 6 + [1.0] * 6)
    >>> h = np.isin(np.arange(9), [0, 1, 2])
    >>> teeth = [np.isin(np.arange(9), t) for t in ([0, 6, 3], [1, 7, 4], [2, 8, 5])]
    >>> comb_violation(h, teeth, ei, ej, x)
    0.5
    """
    return float(comb_coefficients(handle, teeth, ei, ej) @ x) - comb_rhs(handle, teeth)


def _aggregate(label, ei, ej, x):
    """The shrunk graph's edges: label pairs ``a < b`` and the total ``x`` between them."""
    la, lb = label[ei], label[ej]
    keep = (la != lb) & (x > 1e-9)
    lo, hi = np.minimum(la[keep], lb[keep]), np.maximum(la[keep], lb[keep])
    k = int(label.max()) + 1
    key = lo.astype(np.int64) * k + hi
    uniq, inv = np.unique(key, return_inverse=True)
    return uniq // k, uniq % k, np.bincount(inv, weights=x[keep])


@njit(cache=True)
def _laminar_order(common, size, order):
    """The greedy laminar choice of :func:`_laminar` over the sets in ``order``: whether each
    is kept, and its height."""
    f = len(size)
    kept = np.zeros(f, dtype=np.bool_)
    height = np.full(f, -1, dtype=np.int64)
    for i in order:
        top, ok = -1, True
        for j in range(f):
            if not kept[j] or common[i, j] == 0:
                continue
            if common[i, j] != size[j] or size[j] == size[i]:
                ok = False  # crosses a kept set, or is one
                break
            top = max(top, height[j])
        if ok:
            kept[i] = True
            height[i] = top + 1
    return kept, height


def _laminar(masks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A laminar subfamily of the rows of ``masks`` (none holding node 0), smallest first, as
    row indices, and each kept set's height in it (0: no kept set inside it)."""
    m = masks.astype(np.float32)
    size = m.sum(axis=1).astype(np.int64)
    common = (m @ m.T).astype(np.int64)  # exact: counts below 2^24
    order = np.argsort(size, kind="stable")
    kept, height = _laminar_order(common, size, order)
    rows = order[kept[order]]
    return rows, height[rows]


def tight_levels(n: int, ei, ej, x, sets: list[np.ndarray]) -> list[np.ndarray]:
    """Labels of the shrunk graphs, one per height of a laminar family of the tight sets among
    ``sets`` (node masks; see the module note), each ``0..k-1`` over the nodes, lowest height
    first; heights that shrink nothing new, or leave fewer than :data:`MIN_SHRUNK` nodes, are
    left out.

    Examples
    --------
    >>> # a tour 0-1-...-9-0; clusters {1, 2} in {1, 2, 3}, and {5, 6}: one label per height
    >>> ei, ej = np.arange(10), (np.arange(10) + 1) % 10
    >>> sets = [np.isin(np.arange(10), s) for s in ([1, 2], [1, 2, 3], [5, 6])]
    >>> [v.tolist() for v in tight_levels(10, ei, ej, np.ones(10), sets)]
    [[0, 1, 1, 2, 3, 4, 4, 5, 6, 7], [0, 1, 1, 1, 2, 3, 3, 4, 5, 6]]
    """
    if not sets:
        return []
    masks = np.array(sets, dtype=bool).reshape(len(sets), n)
    masks[masks[:, 0]] ^= True  # the side without node 0: one mask per cut
    sup = x > 1e-9
    a, b, w = ei[sup], ej[sup], x[sup]
    cut = (masks[:, a] != masks[:, b]).astype(float) @ w
    size = masks.sum(axis=1)
    masks = masks[(size >= 2) & (size <= n - 2) & (cut <= 2.0 + TIGHT)]
    if not len(masks):
        return []
    kept, height = _laminar(masks)
    family, size = masks[kept], masks[kept].sum(axis=1)
    levels, seen = [], set()
    for h in range(int(height.max()) + 1):
        # each node joins the largest set of height <= h that holds it (laminar: one chain)
        weight = np.where(family & (height <= h)[:, None], size[:, None], 0)
        top = np.argmax(weight, axis=0)
        label = np.where(weight[top, np.arange(n)] > 0, n + top, np.arange(n))
        _, first, label = np.unique(label, return_index=True, return_inverse=True)
        label = np.argsort(np.argsort(first))[label]  # numbered in order of first node
        key = label.tobytes()
        if label.max() + 1 >= MIN_SHRUNK and key not in seen:
            seen.add(key)
            levels.append(label)
    return levels


def _disjoint_teeth(a, b, handle_s, teeth_s) -> tuple[np.ndarray, list[int]] | None:
    """Handle and teeth of a blossom of the shrunk graph made pairwise disjoint: where two
    tooth edges share a set (a path at 1 through it), the set changes side and both edges stop
    being teeth, so the teeth stay odd in number; where the set's other edges are at 0 the
    parity form's left-hand side stays the same (either way the comb is checked on ``x``).
    None when a set ends three or more teeth."""
    teeth = [int(t) for t in teeth_s]
    at: dict[int, list[int]] = {}
    for t in teeth:
        at.setdefault(int(a[t]), []).append(t)
        at.setdefault(int(b[t]), []).append(t)
    if any(len(v) > 2 for v in at.values()):
        return None
    handle_s, live = handle_s.copy(), set(teeth)
    for v in sorted(at):  # one at a time: a flip can leave a neighbour a single tooth
        mine = [t for t in at[v] if t in live]
        if len(mine) == 2:
            handle_s[v] = not handle_s[v]
            live.difference_update(mine)
    return handle_s, [t for t in teeth if t in live]


def _as_comb(label, a, b, handle_s, teeth_s) -> tuple[np.ndarray, list[np.ndarray]] | None:
    """The comb of the original graph from a blossom of the shrunk graph (handle mask over the
    sets, tooth edge indices), or None when its teeth cannot be made disjoint, are fewer than
    three, or are all edges of the graph itself (the blossom separations find those)."""
    repaired = _disjoint_teeth(a, b, handle_s, np.asarray(teeth_s))
    if repaired is None or len(repaired[1]) < 3 or len(repaired[1]) % 2 == 0:
        return None
    handle_s, tooth_edges = repaired
    teeth = [(label == a[t]) | (label == b[t]) for t in tooth_edges]
    if all(t.sum() == 2 for t in teeth):
        return None
    handle = handle_s[label]
    if (~handle).sum() < handle.sum():
        handle = ~handle  # the same comb (its cut form is symmetric); fewer edges inside
    return handle, teeth


def find_combs(
    n: int,
    ei,
    ej,
    x,
    sets: list[np.ndarray],
    *,
    enough: int | None = None,
    eps: float = 1e-6,
    deadline: float = np.inf,
) -> list[tuple[np.ndarray, list[np.ndarray]]]:
    """Violated combs whose teeth are not all edges, as ``(handle mask, tooth masks)``, most
    violated first, from the graph shrunk on the tight ones of ``sets`` (node masks: the
    subtour cuts known; see the module note); none once ``deadline`` has passed.

    The heights are tried lowest first, and once ``enough`` combs are found the higher ones
    are not: on the clustered benchmark families 95 % of the combs that entered the LP (the
    most violated of a round) came from the three lowest heights, while the higher ones took
    two thirds of the separation time; but where the low heights have none left, the high
    ones still lift the bound (clusters-50x10-1deg, open: the root LP 22.404 on the three
    lowest, 22.446 on all).

    Examples
    --------
    >>> # two triangles at 1/2 joined by three paths of two edges at 1
    >>> ei = np.array([0, 1, 0, 3, 4, 3, 0, 6, 1, 7, 2, 8])
    >>> ej = np.array([1, 2, 2, 4, 5, 5, 6, 3, 7, 4, 8, 5])
    >>> x = np.array([0.5] * 6 + [1.0] * 6)
    >>> paths = [np.isin(np.arange(9), p) for p in ([0, 6], [1, 7], [2, 8])]
    >>> [(np.nonzero(h)[0].tolist(), [np.nonzero(t)[0].tolist() for t in teeth])
    ...  for h, teeth in find_combs(9, ei, ej, x, paths)]
    [([3, 4, 5, 6], [[0, 6], [1, 4, 7], [2, 5, 8]]), ([3, 4, 5], [[1, 4, 7], [2, 5, 8], [3, 6]])]
    """
    sup = x > 1e-9  # the comb's violation is a sum over the support
    ei, ej, x = ei[sup], ej[sup], x[sup]
    out, seen = [], set()
    for label in tight_levels(n, ei, ej, x, sets):
        if time.perf_counter() > deadline:
            break
        k = int(label.max()) + 1
        a, b, w = _aggregate(label, ei, ej, x)
        w = np.minimum(w, 1.0)
        found = fast_blossoms(k, a, b, w, eps) + exact_blossoms(k, a, b, w, eps, deadline)
        for h, t in found:
            comb = _as_comb(label, a, b, h, t)
            if comb is None:
                continue
            handle, teeth = comb
            key = handle.tobytes() + b"".join(sorted(t.tobytes() for t in teeth))
            viol = comb_violation(handle, teeth, ei, ej, x)
            if viol > eps and key not in seen:
                seen.add(key)
                out.append((viol, handle, teeth))
        if enough is not None and len(out) >= enough:
            break
    out.sort(key=lambda v: -v[0])
    return [(h, t) for _, h, t in out]

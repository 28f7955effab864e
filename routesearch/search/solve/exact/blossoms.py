"""Separation of 2-matching (blossom) inequalities: fast handles and the exact odd-cut method.

A blossom with handle ``H`` and an odd set ``T`` of edges of ``delta(H)`` (its teeth) reads, in
parity form, ``x(delta(H) \\ T) + sum_{e in T} (1 - x_e) >= 1``: a tour crosses ``delta(H)`` an
even number of times, so it cannot use exactly the odd set ``T`` of ``delta(H)``. (Edge teeth
need not be disjoint for this.) With the degree equations it is the row
``x(E(H)) + x(T) <= |H| + (|T| - 1) / 2`` that :class:`.lp.SubtourLP` holds.

For a given handle the best teeth are the crossing edges with ``x_e > 1/2``, the one with
``x_e`` nearest 1/2 toggled when their number is even (:func:`best_teeth`). Handles come from

* :func:`fast_blossoms`: the connected components of the fractional edges, teeth the edges at
  1 leaving them (Padberg & Hong), cheap;
* :func:`exact_blossoms`: Letchford, Reinelt & Theis (2008): with weights
  ``w_e = min(x_e, 1 - x_e)``, the fundamental cuts of a Gomory-Hu tree (Gusfield's n - 1
  maximum flows) hold a most violated blossom. Edges at 0 or 1 weigh nothing, so the tree is
  built per connected component of the fractional edges (a component with an odd number of
  1-edges leaving is itself a handle), which keeps the flows small.

Every cut returned is checked against ``x`` itself; any handle and odd teeth give a valid
inequality, so the heuristics and the flows' tolerance cost nothing in rigour.
"""

from __future__ import annotations

import time

import numpy as np

from routesearch.search.solve.exact.components import components
from routesearch.search.solve.exact.mincut import gusfield

__all__ = ["best_teeth", "exact_blossoms", "fast_blossoms", "row_violation", "subtree_sides"]


def best_teeth(handle: np.ndarray, ei, ej, x) -> tuple[np.ndarray, float]:
    """The odd teeth (edge indices) that make the blossom of ``handle`` most violated, and its
    left-hand side ``x(delta(H) \\ T) + sum_T (1 - x_e)`` (violated when below 1)."""
    cross = np.nonzero(handle[ei] != handle[ej])[0]
    if not len(cross):
        return cross, np.inf
    xc = x[cross]
    tooth = xc > 0.5
    lhs = float(np.sum(np.where(tooth, 1.0 - xc, xc)))
    if tooth.sum() % 2 == 0:
        k = int(np.argmin(np.abs(1.0 - 2.0 * xc)))
        lhs += abs(1.0 - 2.0 * float(xc[k]))
        tooth[k] = not tooth[k]
    return cross[tooth], lhs


def _collect(handles, ei, ej, x, eps, out, seen) -> None:
    """Append ``(handle, teeth)`` of every violated blossom among ``handles`` (each once)."""
    n = None
    for h in handles:
        n = len(h) if n is None else n
        if h.sum() * 2 > n or (h.sum() * 2 == n and not h[0]):
            h = ~h  # the smaller side (at a tie, node 0's): the same cut
        if h.sum() < 2:
            continue  # one node: the degree equation already says it
        key = h.tobytes()
        if key in seen:
            continue
        seen.add(key)
        teeth, lhs = best_teeth(h, ei, ej, x)
        if lhs < 1.0 - eps and len(teeth) and row_violation(h, teeth, ei, ej, x) > eps:
            out.append((h, teeth))


def row_violation(handle: np.ndarray, teeth: np.ndarray, ei, ej, x) -> float:
    """By how much ``x`` violates the LP's row ``x(E(H)) + x(T) <= |H| + (|T| - 1) / 2``.

    The parity form and the row agree only where the degree equations hold exactly; the LP's
    degree rows have slack columns, so the row itself, as it enters the LP, is what is checked.

    Examples
    --------
    >>> ei, ej = np.array([0, 1, 0, 0]), np.array([1, 2, 2, 3])
    >>> h = np.array([True, True, True, False])
    >>> float(row_violation(h, np.array([3]), ei, ej, np.array([1.0, 1.0, 0.5, 0.5])))
    0.0
    """
    inside = handle[ei] & handle[ej]
    lhs = float(x[inside].sum()) + float(x[teeth].sum())
    return lhs - (int(handle.sum()) + (len(teeth) - 1) // 2)


def _components(n, ei, ej, keep) -> tuple[int, np.ndarray]:
    return components(n, ei[keep], ej[keep])


def fast_blossoms(n: int, ei, ej, x, eps: float = 1e-6) -> list[tuple[np.ndarray, np.ndarray]]:
    """Violated blossoms by Padberg & Hong's rule, as ``(handle mask, teeth edge indices)``:
    each handle a connected component of the fractional edges, its teeth the edges at 1 that
    leave it, when they are odd in number (at least 3) and pairwise disjoint.

    Teeth chosen as by :func:`best_teeth` (every crossing edge above 1/2) find more blossoms,
    but measured on the clustered families of the benchmarks their larger LPs cost more time
    than they lifted the bound.

    Examples
    --------
    >>> # two triangles at 1/2 joined by three edges at 1: the handle is one triangle
    >>> ei = np.array([0, 1, 0, 3, 4, 3, 0, 1, 2])
    >>> ej = np.array([1, 2, 2, 4, 5, 5, 3, 4, 5])
    >>> x = np.array([0.5] * 6 + [1.0] * 3)
    >>> [(sorted(np.nonzero(h)[0].tolist()), sorted(t.tolist())) for h, t in
    ...  fast_blossoms(6, ei, ej, x)]
    [([0, 1, 2], [6, 7, 8])]
    """
    frac = (x > eps) & (x < 1.0 - eps)
    if not frac.any():
        return []
    _, label = _components(n, ei, ej, frac)
    ones = np.nonzero(x >= 1.0 - eps)[0]
    out = []
    seen: set = set()
    for c in np.unique(label[np.concatenate([ei[frac], ej[frac]])]):
        h = label == c
        teeth = ones[h[ei[ones]] != h[ej[ones]]]
        if len(teeth) < 3 or len(teeth) % 2 == 0:
            continue
        if len(np.unique(np.concatenate([ei[teeth], ej[teeth]]))) != 2 * len(teeth):
            continue
        if row_violation(h, teeth, ei, ej, x) > eps and h.tobytes() not in seen:
            seen.add((~h).tobytes())  # the other triangle's handle: the same cut
            out.append((h, teeth))
    return out


def subtree_sides(parent: np.ndarray) -> list[np.ndarray | None]:
    """For a tree given by ``parent`` (the root is its own parent), the node set below each
    node (the side of its fundamental cut), None for the root.

    Examples
    --------
    >>> [None if s is None else s.astype(int).tolist() for s in subtree_sides(np.array([0, 0, 1]))]
    [None, [0, 1, 1], [0, 0, 1]]
    """
    k = len(parent)
    root = int(np.nonzero(parent == np.arange(k))[0][0])
    depth = np.zeros(k, dtype=np.int64)
    for v in range(k):  # depth by walking up (k is a component's size)
        u, d = v, 0
        while u != root:
            u, d = int(parent[u]), d + 1
        depth[v] = d
    below = [np.zeros(k, dtype=bool) for _ in range(k)]
    for v in np.argsort(-depth, kind="stable"):
        below[v][v] = True
        if v != root:
            below[int(parent[v])] |= below[v]
    return [None if v == root else below[v] for v in range(k)]


def _cut_tree_sides(k, a, b, w, deadline) -> list[np.ndarray]:
    """The fundamental cuts of a Gomory-Hu cut tree (Gusfield 1990, :func:`.mincut.gusfield`)
    of the graph on ``k`` nodes, and the minimum cuts computed on the way (both are candidate
    handles); none once ``deadline`` has passed."""
    if time.perf_counter() > deadline:
        return []
    sides, _, parent = gusfield(k, a, b, w)
    return list(sides) + [s for s in subtree_sides(parent) if s is not None]


def exact_blossoms(
    n: int, ei, ej, x, eps: float = 1e-6, deadline: float = np.inf
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Violated blossoms by the odd-cut method (see the module note), as ``(handle mask,
    teeth edge indices)``; a most violated one among them when one exists (before
    ``deadline``).

    Examples
    --------
    >>> ei = np.array([0, 1, 0, 3, 4, 3, 0, 1, 2])
    >>> ej = np.array([1, 2, 2, 4, 5, 5, 3, 4, 5])
    >>> x = np.array([0.5] * 6 + [1.0] * 3)
    >>> len(exact_blossoms(6, ei, ej, x))
    1
    """
    frac = (x > 1e-9) & (x < 1.0 - 1e-9)
    out: list = []
    seen: set = set()
    if not frac.any():
        return out
    _, label = _components(n, ei, ej, frac)
    fi, fj, fx = ei[frac], ej[frac], x[frac]
    for c in np.unique(label[fi]):
        nodes = np.nonzero(label == c)[0]
        handles = [label == c]  # odd 1-edges leaving: violated by 1
        if len(nodes) > 2:
            local = np.full(n, -1, dtype=np.int64)
            local[nodes] = np.arange(len(nodes))
            inside = label[fi] == c
            sides = _cut_tree_sides(
                len(nodes),
                local[fi[inside]],
                local[fj[inside]],
                np.minimum(fx[inside], 1.0 - fx[inside]),
                deadline,
            )
            for side in sides:
                h = np.zeros(n, dtype=bool)
                h[nodes[side]] = True
                handles.append(h)
        _collect(handles, ei, ej, x, eps, out, seen)
        if time.perf_counter() > deadline:
            break
    return out

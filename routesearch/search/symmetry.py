"""Symmetry of optimal routes: automorphisms of the weighted graph and orbits of routes.

Two routes are the same up to symmetry when a permutation of the orientations that preserves every
pair's distance level (and the requested ends) maps one onto the other, possibly reversed.
"""

from __future__ import annotations

import numpy as np

from routesearch.errors import TooLargeError, mention
from routesearch.search.problem import RouteProblem

__all__ = ["MAX_GROUP", "RouteGroup", "automorphism_group"]

#: Largest automorphism group (or layer of partial maps) built before refusing.
MAX_GROUP = 2_000_000


def automorphism_group(levels, *, max_order: int = MAX_GROUP) -> np.ndarray:
    """All permutations of the vertices that preserve every edge's distance level.

    Parameters
    ----------
    levels : array_like of int, shape (n, n)
        ``levels[i, j]`` the distance level of the pair (any labels that must be preserved);
        the diagonal is ignored.

    Returns
    -------
    ndarray of int, shape (order, n)
        Row ``g`` maps vertex ``i`` to ``G[g, i]``; the identity is row 0. Found by a
        vectorised backtracking over partial maps (all maps of vertices ``0..k-1`` at once).

    Raises
    ------
    TooLargeError
        If the group (or a layer of partial maps) has more than ``max_order`` elements.

    Examples
    --------
    >>> lev = np.array([[-1, 0, 1], [0, -1, 0], [1, 0, -1]])
    >>> automorphism_group(lev).tolist()
    [[0, 1, 2], [2, 1, 0]]
    """
    lev = np.array(levels, dtype=np.int64)
    n = len(lev)
    np.fill_diagonal(lev, -1)
    # Vertex invariant: the multiset of levels at a vertex; images must share it.
    inv = np.array([hash(tuple(sorted(row.tolist()))) for row in lev])
    maps = np.zeros((1, 0), dtype=np.int64)
    for k in range(n):
        m = len(maps)
        ok = np.broadcast_to(inv == inv[k], (m, n)).copy()
        if k:
            used = np.zeros((m, n), dtype=bool)
            np.put_along_axis(used, maps, True, axis=1)
            ok &= ~used
            for i in range(k):
                ok &= lev[maps[:, i]] == lev[i, k]
        rows, ys = np.nonzero(ok)
        if len(rows) > max_order:
            raise TooLargeError(
                f"the automorphism group has more than {max_order} elements (at vertex {k + 1} "
                f"of {n}); reduce with {mention('unique', 'reversal')} instead"
            )
        maps = np.concatenate([maps[rows], ys[:, None]], axis=1)
    order = np.lexsort(maps.T[::-1])
    return maps[order]


_AUT_CACHE: dict[bytes, np.ndarray] = {}


class RouteGroup:
    """The symmetries that map the requested set of routes onto itself, with canonical forms.

    ``H`` permutes labels and preserves the constraints (fixes start and end). ``swap`` is one
    automorphism exchanging start and end, if any: reversing a route and applying it maps the set
    to itself. Free ends: every automorphism, with and without reversal. Closed tours: every
    automorphism and both directions, acting on cycles (rotated to begin at the start label).
    The canonical form of a route is the lexicographically smallest route in its orbit.
    """

    def __init__(self, p: RouteProblem, aut: np.ndarray):
        self.p = p
        self.aut = aut
        n = p.n
        fix = np.ones(len(aut), dtype=bool)
        if p.first is not None:
            fix &= aut[:, p.first] == p.first
        if p.end is not None:
            fix &= aut[:, p.end] == p.end
        self.H = aut[fix] if not p.closed else aut[aut[:, p.first] == p.first]
        self.swap = None
        self.reversal = False
        if p.closed:
            self.reversal = True
            # For each vertex x one automorphism mapping x to the start (None if none does).
            self.to_start = {}
            for x in range(n):
                hits = np.flatnonzero(aut[:, x] == p.first)
                if len(hits):
                    self.to_start[x] = aut[hits[0]]
            self.order = 2 * len(aut)
        elif p.first is None and p.end is None:
            self.reversal = True
            self.order = 2 * len(aut)
        elif p.first is not None and p.end is not None:
            sw = np.flatnonzero((aut[:, p.first] == p.end) & (aut[:, p.end] == p.first))
            if len(sw):
                self.swap = aut[sw[0]]
            self.order = len(self.H) * (2 if self.swap is not None else 1)
        else:
            self.order = len(self.H)
        self._chain: dict[tuple, tuple] = {}

    @classmethod
    def for_problem(cls, p: RouteProblem) -> RouteGroup:
        key = p.levels.tobytes() + bytes([p.n % 256])
        if key not in _AUT_CACHE:
            if len(_AUT_CACHE) > 32:
                _AUT_CACHE.clear()
            _AUT_CACHE[key] = automorphism_group(p.levels)
        return cls(p, _AUT_CACHE[key])

    # -- canonical forms under H by a stabiliser chain built lazily from the element list.
    def _node(self, key: tuple) -> tuple:
        if key not in self._chain:
            if not key:
                h = self.H
            else:
                parent = self._node(key[:-1])[0]
                h = parent[parent[:, key[-1]] == key[-1]]
            n = self.p.n
            omin = h.min(axis=0) if len(h) else np.arange(n)
            trans = np.argmax(h == omin[None, :], axis=0) if len(h) else np.zeros(n, np.int64)
            self._chain[key] = (h, omin, trans)
        return self._chain[key]

    def _canon_h(self, routes: np.ndarray) -> np.ndarray:
        """Lexicographically smallest image of each route under H."""
        cur = routes.astype(np.int64)
        n = cur.shape[1]
        if len(self.H) * n <= 4096 and n <= 15 and len(cur):
            # Small group: try every element; compare routes as base-n integers (n^n < 2^63).
            weights = n ** np.arange(n - 1, -1, -1, dtype=np.int64)
            best = cur.copy()
            code = best @ weights
            for h in self.H:
                img = h[cur]
                c = img @ weights
                better = c < code
                best[better], code[better] = img[better], c[better]
            return best
        idx_by_key = {(): np.arange(len(cur))}
        for k in range(n):
            nxt: dict[tuple, list] = {}
            for key, idx in idx_by_key.items():
                h, omin, trans = self._node(key)
                if len(h) <= 1:
                    continue  # trivial group: nothing left to minimise
                x = cur[idx, k]
                perms = h[trans[x]]
                cur[idx] = np.take_along_axis(perms, cur[idx], axis=1)
                mk = omin[x]
                for val in np.unique(mk).tolist():
                    nxt.setdefault(key + (val,), []).append(idx[mk == val])
            idx_by_key = {k2: np.concatenate(v) for k2, v in nxt.items()}
            if not idx_by_key:
                break
        return cur

    def prefix_filter(self, pre: np.ndarray, *, depth: int = 4) -> np.ndarray:
        """Keep partial routes whose last entry is minimal given the prefix before it.

        A route can be the smallest of its orbit only if it is the smallest of its orbit under
        ``H`` (the constraint-preserving automorphisms), and then every prefix is the smallest of
        its ``H``-orbit: entry ``k`` must be the smallest point of its orbit under the stabiliser
        of entries ``0..k-1``. Checked for the first ``depth`` entries only (few distinct
        prefixes there); the full check runs on the complete routes.
        """
        k = pre.shape[1] - 1
        if k >= depth or len(pre) == 0:
            return np.ones(len(pre), dtype=bool)
        if k == 0:
            return pre[:, 0] == self._node(())[1][pre[:, 0]]
        heads, inv = np.unique(pre[:, :k], axis=0, return_inverse=True)
        inv = inv.ravel()
        omins = np.stack([self._node(tuple(h))[1] for h in heads.tolist()])
        return pre[:, k] == omins[inv, pre[:, k]]

    def canonical(self, routes: np.ndarray) -> np.ndarray:
        """Smallest route (lexicographic) in each route's orbit, shape as ``routes``."""
        routes = np.asarray(routes, dtype=np.int64)
        p = self.p
        if p.closed:
            return self._canon_closed(routes)
        best = self._canon_h(routes)
        others = []
        if self.reversal:
            others.append(routes[:, ::-1])
        if self.swap is not None:
            others.append(self.swap[routes[:, ::-1]])
        for o in others:
            best = _lexmin(best, self._canon_h(o))
        return best

    def _canon_closed(self, cycles: np.ndarray) -> np.ndarray:
        n = self.p.n
        best = cycles.copy()
        for seq in (cycles, np.roll(cycles[:, ::-1], 1, axis=1)):
            for i in range(n):
                rot = np.roll(seq, -i, axis=1)
                x = rot[:, 0]
                for xv in np.unique(x).tolist():
                    if xv not in self.to_start:
                        continue
                    sel = x == xv
                    img = self.to_start[xv][rot[sel]]
                    best[sel] = _lexmin(best[sel], self._canon_h(img))
        return best

    def orbit_sizes(self, reps: np.ndarray) -> np.ndarray:
        """Orbit size of each route: group order / stabiliser order."""
        out = np.empty(len(reps), dtype=np.int64)
        p = self.p
        reps = np.asarray(reps, dtype=np.int64)
        if not p.closed and len(self.H) * p.n <= 4096:
            # Small group: count the stabiliser of every route at once.
            stabs = np.zeros(len(reps), dtype=np.int64)
            images = [reps]
            if self.reversal:
                images.append(reps[:, ::-1])
            if self.swap is not None:
                images.append(self.swap[reps[:, ::-1]])
            for h in self.H:
                for img in images:
                    stabs += np.all(h[img] == reps, axis=1)
            return self.order // stabs
        for k, r in enumerate(reps):
            if p.closed:
                stab = 0
                for seq in (r, np.roll(r[::-1], 1)):
                    img = self.aut[:, seq]  # (|A|, n)
                    pos = np.argmax(img == p.first, axis=1)
                    idx = (pos[:, None] + np.arange(p.n)) % p.n
                    rolled = np.take_along_axis(img, idx, axis=1)
                    stab += int(np.all(rolled == r, axis=1).sum())
            else:
                stab = int(np.all(self.H[:, r] == r, axis=1).sum())
                if self.reversal:
                    stab += int(np.all(self.H[:, r[::-1]] == r, axis=1).sum())
                if self.swap is not None:
                    img = self.H[:, self.swap[r[::-1]]]
                    stab += int(np.all(img == r, axis=1).sum())
            out[k] = self.order // stab
        return out


def _lexmin(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise lexicographic minimum of two (m, n) integer arrays."""
    diff = a != b
    first = np.argmax(diff, axis=1)
    rows = np.arange(len(a))
    take_b = diff[rows, first] & (b[rows, first] < a[rows, first])
    return np.where(take_b[:, None], b, a)

"""The subtour LP of the tour problem in HiGHS, its cut pool and its real (safe) dual bound.

Columns are edges (more can be added: pricing), then one or two slack columns per row (cost
``slack_cost``, above any route) so that every LP is feasible and every bound comes from duals.
Rows are the degree equations ``x(delta(v)) = 2``, subtour cuts ``x(delta(S)) >= 2``,
2-matching (blossom) cuts ``x(E(H)) + x(T) <= |H| + (|T| - 1) / 2`` and combs with node-set
teeth ``x(E(H)) + sum_i x(E(T_i)) <= |H| + sum_i (|T_i| - 1) - (k + 1) / 2``. Each cut is kept
by its definition (the node set, the handle and teeth), so that an edge added later gets its
right coefficient in every row. Coefficients are 1, or 2 for an edge inside a comb's handle and
one of its teeth: every product with a multiplier is exact.

Bounds in real arithmetic (Neumaier & Shcherbina 2004): for *any* row multipliers ``y`` (those
of cut rows clipped to their sign), every ``x`` in a box satisfies
``c.x >= b.y + sum_e min(l_e r_e, u_e r_e)`` with ``r = c - A^T y``; the reduced costs are
widened by a rigorous bound on their rounding error and the sums correctly rounded.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from routesearch.search.solve.exact.combs import comb_coefficients, comb_rhs

__all__ = ["SubtourLP", "UNIT_ROUNDOFF", "new_highs"]

UNIT_ROUNDOFF = 2.0**-53
#: Reduced costs rounded down to between this and 0 are summed again exactly (see
#: :meth:`SubtourLP.safe_bound`).
EXACT_NEAR = 1e-7


def new_highs():
    """A silent HiGHS instance. HiGHS prints its banner on the process's first instance,
    straight to file descriptor 1, before any option can be set: it would corrupt output such
    as ``routesearch solve --json``, so that one construction writes to /dev/null."""
    import ctypes
    import os

    import highspy

    sys.stdout.flush()
    try:
        saved, null = os.dup(1), os.open(os.devnull, os.O_WRONLY)
    except OSError:  # no file descriptor 1 to protect
        return highspy.Highs()
    try:
        os.dup2(null, 1)
        h = highspy.Highs()
        ctypes.CDLL(None).fflush(None)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)
    h.setOptionValue("output_flag", False)
    # Every LP after the first is a small change of the last: warm-started dual simplex, no
    # presolve (which would discard the basis on each bound change)
    h.setOptionValue("presolve", "off")
    return h


def _slack_signs(two_slacks: bool, hi: float) -> tuple[float, ...]:
    """Coefficients of a row's slack columns, which relax it: +1 for >= rows, -1 for <= rows,
    both for equalities."""
    return (1.0, -1.0) if two_slacks else ((1.0,) if hi == math.inf else (-1.0,))


def _exact_reduced_cost(at, cost: np.ndarray, y: np.ndarray, e: int) -> float:
    """``c_e - a_e^T y`` correctly rounded (``math.fsum``): the coefficients are 1 or 2, so
    every term is exact. ``at`` is the rows' matrix transposed (CSR, a row per edge column)."""
    lo, hi = at.indptr[e], at.indptr[e + 1]
    return math.fsum([float(cost[e])] + (-at.data[lo:hi] * y[at.indices[lo:hi]]).tolist())


class SubtourLP:
    """The LP with its cut pool; ``ei, ej, cost`` are the edge columns (0-based node pairs)."""

    def __init__(self, n_nodes, ei, ej, cost, lower, upper, slack_cost):
        import highspy

        self.h = new_highs()
        self.h.setOptionValue("threads", 1)
        # tight tolerances: the real bound from the duals is then within ~1e-10 of the LP value
        self.h.setOptionValue("dual_feasibility_tolerance", 1e-10)
        self.h.setOptionValue("primal_feasibility_tolerance", 1e-10)
        self.n = n_nodes
        self.ei = np.asarray(ei, dtype=np.int64)
        self.ej = np.asarray(ej, dtype=np.int64)
        self.cost = np.asarray(cost, dtype=float)
        self.slack_cost = float(slack_cost)
        # (edge indices, lower, upper, coefficients)
        self.rows: list[tuple[np.ndarray, float, float, np.ndarray]] = []
        # what each row is: ("deg", v), ("S", mask), ("B", handle), ("C", (handle, teeth))
        self.defs: list[tuple] = []
        self.cut_sets: set[bytes] = set()  # the keys of the cut rows in the LP
        self.keys: list[bytes | None] = []  # each row's key (None: a degree row)
        self.slacks: list[list[int]] = []  # each row's slack columns in HiGHS
        # cuts taken out of the LP by purge(): key -> (definition, edge indices, lower, upper)
        self.pool: dict[bytes, tuple] = {}
        self.version = 0  # changes whenever a row or a column is added or removed
        # sparse blocks of the pooled cuts (see _pool_blocks) and the cuts pooled since
        self._pool_cache: tuple = (None, [], 0)
        self._pooled_since: list[bytes] = []
        self.inf = highspy.kHighsInf
        self.basic = highspy.HighsBasisStatus.kBasic
        self.status_optimal = highspy.HighsModelStatus.kOptimal
        self.status_ok = highspy.HighsStatus.kOk
        self.optimal = False  # whether the last solve ended at an optimum (not stopped by time)
        self.combs = False  # whether the root's cut loop separates combs (.combs) for this LP
        # the longest time that the bounds after a cut loop took (.cutloop.node_lp): the loop
        # stops that long before its deadline
        self.finish_seconds = 0.0
        m = len(self.ei)
        self.h.addCols(m, self.cost, lower, upper, 0, [], [], [])
        self.col = np.arange(m, dtype=np.int32)  # HiGHS column of each edge
        self.n_cols = m
        self.bounds = (np.asarray(lower, dtype=float).copy(), np.asarray(upper, dtype=float).copy())
        for v in range(n_nodes):
            cols = np.nonzero((self.ei == v) | (self.ej == v))[0]
            self._add_row(cols, 2.0, 2.0, ("deg", v), two_slacks=True)

    @property
    def m(self) -> int:
        """Number of edge columns."""
        return len(self.ei)

    @property
    def cut_count(self) -> int:
        """Cuts found so far, in the LP or in the pool."""
        return len(self.cut_sets) + len(self.pool)

    @property
    def comb_count(self) -> int:
        """Combs with node-set teeth among :attr:`cut_count`."""
        return sum(key[:1] == b"C" for key in [*self.cut_sets, *self.pool])

    def _add_row(self, cols, lo, hi, what, *, two_slacks=False, key=None, coef=None):
        cols = np.asarray(cols, dtype=np.int64)
        coef = np.ones(len(cols)) if coef is None else np.asarray(coef, dtype=float)
        self.version += 1
        h_lo = lo if lo > -math.inf else -self.inf
        h_hi = hi if hi < math.inf else self.inf
        self.h.addRow(h_lo, h_hi, len(cols), self.col[cols], coef)
        r = len(self.rows)
        self.rows.append((cols, lo, hi, coef))
        self.defs.append(what)
        self.keys.append(key)
        if key is not None:
            self.cut_sets.add(key)
            self.pool.pop(key, None)
        self.slacks.append([])
        for sign in _slack_signs(two_slacks, hi):
            self.h.addCol(
                self.slack_cost, 0.0, 2.0, 1, np.array([r], dtype=np.int32), np.array([sign])
            )
            self.slacks[-1].append(self.n_cols)
            self.n_cols += 1

    @staticmethod
    def _coefficients(what, ei, ej) -> np.ndarray:
        """The coefficients of the edges ``(ei, ej)`` in the row defined by ``what``."""
        kind, arg = what
        if kind == "deg":
            return ((ei == arg) | (ej == arg)).astype(float)
        if kind == "S":
            return (arg[ei] != arg[ej]).astype(float)
        if kind == "C":
            handle, teeth = arg
            return comb_coefficients(handle, teeth, ei, ej)
        return (arg[ei] & arg[ej]).astype(float)  # blossom: inside (new edges are never teeth)

    def add_columns(self, ei, ej, cost) -> None:
        """New edge columns at bounds [0, 1], with their coefficients in every row so far."""
        from scipy.sparse import coo_matrix

        ei = np.asarray(ei, dtype=np.int64)
        ej = np.asarray(ej, dtype=np.int64)
        k = len(ei)
        if k == 0:
            return
        rr, cc, vv = [], [], []
        for r, what in enumerate(self.defs):
            coef = self._coefficients(what, ei, ej)
            hit = np.nonzero(coef)[0]
            rr.append(np.full(len(hit), r))
            cc.append(hit)
            vv.append(coef[hit])
        rows, cols = np.concatenate(rr), np.concatenate(cc)
        a = coo_matrix((np.concatenate(vv), (rows, cols)), shape=(len(self.defs), k)).tocsc()
        self.h.addCols(
            k,
            np.asarray(cost, dtype=float),
            np.zeros(k),
            np.ones(k),
            len(a.data),
            a.indptr[:-1].astype(np.int32),
            a.indices.astype(np.int32),
            a.data,
        )
        first = self.m
        self.col = np.concatenate([self.col, np.arange(self.n_cols, self.n_cols + k)]).astype(
            np.int32
        )
        self.n_cols += k
        self.ei, self.ej = np.concatenate([self.ei, ei]), np.concatenate([self.ej, ej])
        self.cost = np.concatenate([self.cost, cost])
        self.bounds = (
            np.concatenate([self.bounds[0], np.zeros(k)]),
            np.concatenate([self.bounds[1], np.ones(k)]),
        )
        csr = a.tocsr()
        for r, (old, lo, hi, old_coef) in enumerate(self.rows):
            span = slice(csr.indptr[r], csr.indptr[r + 1])
            if span.stop > span.start:
                new, new_coef = csr.indices[span] + first, csr.data[span]
                self.rows[r] = (
                    np.concatenate([old, new]),
                    lo,
                    hi,
                    np.concatenate([old_coef, new_coef]),
                )
        for key, (what, old, lo, hi, old_coef) in self.pool.items():
            coef = self._coefficients(what, ei, ej)
            hit = np.nonzero(coef)[0]
            self.pool[key] = (
                what,
                np.concatenate([old, hit + first]),
                lo,
                hi,
                np.concatenate([old_coef, coef[hit]]),
            )
        self.version += 1

    def add_cut(self, mask: np.ndarray) -> bool:
        """Subtour constraint x(delta(S)) >= 2 for the node set ``mask``."""
        key = b"S" + np.packbits(mask if mask[0] else ~mask).tobytes()
        if key in self.cut_sets:
            return False
        cols = np.nonzero(mask[self.ei] != mask[self.ej])[0]
        self._add_row(cols, 2.0, math.inf, ("S", mask.copy()), key=key)
        return True

    def add_blossom(self, handle: np.ndarray, teeth: np.ndarray) -> bool:
        """2-matching constraint x(E(H)) + x(T) <= |H| + (|T| - 1) / 2 (|T| odd)."""
        key = b"B" + np.packbits(handle).tobytes() + np.sort(teeth).tobytes()
        if key in self.cut_sets:
            return False
        inside = np.nonzero(handle[self.ei] & handle[self.ej])[0]
        cols = np.union1d(inside, teeth)
        rhs = float(handle.sum() + (len(teeth) - 1) // 2)
        self._add_row(cols, -math.inf, rhs, ("B", handle), key=key)
        return True

    def add_comb(self, handle: np.ndarray, teeth: list[np.ndarray]) -> bool:
        """Comb constraint ``x(E(H)) + sum_i x(E(T_i)) <= |H| + sum_i (|T_i| - 1) - (k + 1) / 2``
        for the handle ``H`` and ``k`` (odd, at least 3) pairwise disjoint node-set teeth, each
        meeting ``H`` and leaving it."""
        teeth = sorted((t.copy() for t in teeth), key=lambda t: t.tobytes())
        packed = [np.packbits(m).tobytes() for m in (handle, *teeth)]
        key = b"C" + b"".join(packed)
        if key in self.cut_sets:
            return False
        what = ("C", (handle.copy(), teeth))
        coef = self._coefficients(what, self.ei, self.ej)
        cols = np.nonzero(coef)[0]
        self._add_row(cols, -math.inf, comb_rhs(handle, teeth), what, key=key, coef=coef[cols])
        return True

    def subtour_sets(self) -> list[np.ndarray]:
        """The node sets of the subtour cuts known, in the LP and in the pool."""
        defs = self.defs + [entry[0] for entry in self.pool.values()]
        return [arg for kind, arg in defs if kind == "S"]

    def purge(self) -> int:
        """Move to the pool every cut row that the last LP, solved to optimality, left slack
        (basic, multiplier 0, its slack column not basic): the LP's optimum stays the same,
        and each solve after is cheaper (rows of cuts with large sets hold most of the
        matrix). Returns the number of rows moved."""
        if not self.optimal:
            return 0
        basis = self.h.getBasis()
        rs, cs = basis.row_status, basis.col_status
        y = np.asarray(self.h.getSolution().row_dual)
        drop = [
            r
            for r in range(len(self.rows))
            if self.keys[r] is not None
            and y[r] == 0.0
            and rs[r] == self.basic
            and all(cs[c] != self.basic for c in self.slacks[r])
        ]
        if not drop:
            return 0
        gone = np.array(sorted(c for r in drop for c in self.slacks[r]), dtype=np.int32)
        self.h.deleteRows(len(drop), np.array(drop, dtype=np.int32))
        self.h.deleteCols(len(gone), gone)

        def shift(c):  # HiGHS's index of column c once the columns ``gone`` are deleted
            return np.asarray(c) - np.searchsorted(gone, c)

        keep = np.ones(len(self.rows), dtype=bool)
        keep[drop] = False
        for r in drop:
            key = self.keys[r]
            assert key is not None  # only cut rows are dropped
            self.pool[key] = (self.defs[r], *self.rows[r])
            self._pooled_since.append(key)
            self.cut_sets.discard(key)
        self.rows = [v for v, k in zip(self.rows, keep, strict=True) if k]
        self.defs = [v for v, k in zip(self.defs, keep, strict=True) if k]
        self.keys = [v for v, k in zip(self.keys, keep, strict=True) if k]
        self.slacks = [shift(v).tolist() for v, k in zip(self.slacks, keep, strict=True) if k]
        self.col = shift(self.col).astype(np.int32)
        self.n_cols -= len(gone)
        self.version += 1
        return len(drop)

    def restore_violated(self, x, eps: float = 1e-6) -> bool:
        """Put back into the LP every pooled cut that ``x`` violates by more than ``eps``;
        whether there was one."""
        if not self.pool:
            return False
        hits: list = []
        for entries, a, lo, hi in self._pool_blocks():
            lhs = a @ x
            for k in np.nonzero((lhs < lo - eps) | (lhs > hi + eps))[0].tolist():
                key, entry = entries[k]
                if self.pool.get(key) is entry:  # not put back, or pooled again, since
                    hits.append((key, entry))
        for key, (what, c, row_lo, row_hi, coef) in hits:
            self._add_row(c, row_lo, row_hi, what, key=key, coef=coef)
        return len(hits) > 0

    def _pool_blocks(self) -> list:
        """The pooled cuts as sparse row blocks ``(entries, matrix, lo, hi)``, in the pool's
        order. A block is built once for the cuts pooled since the last one: rebuilding the
        whole pool whenever it changed took 22 ms a time, 2 s of a 30-s solve of 500 clustered
        orientations. Rows of cuts put back since are skipped by their entry (identity); the
        blocks are built anew when columns were added or stale rows outnumber live ones."""
        if self._pool_cache[0] != self.m or self._pool_cache[2] > 2 * len(self.pool) + 64:
            self._pool_cache = (self.m, [], 0)
            self._pooled_since = list(self.pool)
        _, blocks, rows = self._pool_cache
        # a cut pooled, put back and pooled again is listed twice: its last place is its place
        # in the pool's order
        last = list(dict.fromkeys(reversed(self._pooled_since)))[::-1]
        fresh = [(key, self.pool[key]) for key in last if key in self.pool]
        self._pooled_since = []
        if fresh:
            blocks.append(self._pool_block(fresh))
            self._pool_cache = (self.m, blocks, rows + len(fresh))
        return blocks

    def _pool_block(self, entries: list) -> tuple:
        from scipy.sparse import csr_matrix

        cols = [e[1][1] for e in entries]
        rows = np.repeat(np.arange(len(entries)), [len(c) for c in cols])
        values = np.concatenate([e[1][4] for e in entries])
        a = csr_matrix((values, (rows, np.concatenate(cols))), shape=(len(entries), self.m))
        lo = np.array([e[1][2] for e in entries])
        hi = np.array([e[1][3] for e in entries])
        return entries, a, lo, hi

    def set_bounds(self, lower, upper):
        """Set the edge bounds, passing HiGHS only the columns that change."""
        cur_lo, cur_hi = self.bounds
        idx = np.nonzero((cur_lo != lower) | (cur_hi != upper))[0]
        if len(idx):
            self.h.changeColsBounds(len(idx), self.col[idx], lower[idx], upper[idx])
            self.bounds = (lower.copy(), upper.copy())

    def solve(self, deadline=None):
        """Run HiGHS; the edge values ``x`` and the row duals ``y``."""
        if deadline is not None:
            # HiGHS compares its time limit with the instance's run time summed over every
            # run so far, not with this run's: the limit is that sum plus the time left
            left = max(0.01, deadline - time.perf_counter())
            self.h.setOptionValue("time_limit", self.h.getRunTime() + left)
        self.h.run()  # any multipliers give a valid bound, so a stopped LP is still sound
        self.optimal = self.h.getModelStatus() == self.status_optimal
        sol = self.h.getSolution()
        x = np.asarray(sol.col_value)[self.col]
        y = np.asarray(sol.row_dual)
        return x, y

    def objective(self) -> float:
        """HiGHS's objective value of the last solve (floating point: a guide, not a bound)."""
        return float(self.h.getInfo().objective_function_value)

    def matrix(self):
        """The rows as a sparse matrix over the edge columns (cached until a row or column is
        added or removed)."""
        from scipy.sparse import csr_matrix

        if getattr(self, "_cache", (None, -1))[1] != self.version:
            cols = np.concatenate([r[0] for r in self.rows])
            rows = np.repeat(np.arange(len(self.rows)), [len(r[0]) for r in self.rows])
            values = np.concatenate([r[3] for r in self.rows])
            a = csr_matrix((values, (rows, cols)), shape=(len(self.rows), self.m))
            lo = np.array([r[1] for r in self.rows])
            hi = np.array([r[2] for r in self.rows])
            self._cache = (
                (a.T.tocsr(), lo, hi, np.diff(a.tocsc().indptr)),
                self.version,
            )
        return self._cache[0]

    def signed_duals(self, y) -> np.ndarray:
        """``y`` with each cut row's multiplier clipped to its sign (>= rows: >= 0, <= rows:
        <= 0): any such multipliers give a valid bound."""
        _, lo_rows, hi_rows, _ = self.matrix()
        y = np.asarray(y, dtype=float).copy()
        y[hi_rows == math.inf] = np.maximum(y[hi_rows == math.inf], 0.0)
        y[lo_rows == -math.inf] = np.minimum(y[lo_rows == -math.inf], 0.0)
        return y

    def refined_duals(self, y: np.ndarray, rounds: int = 2) -> np.ndarray:
        """``y`` refined on the last solve's basis (call right after an optimal solve).

        The dual equations of the basic columns (``c_j - a_j^T y = 0``, and ``y_r = 0`` for
        a basic row) have residuals of the order of HiGHS's dual tolerance; each round sums
        them exactly (``math.fsum``) and corrects ``y`` by HiGHS's own factorization of the
        basis (``getBasisTransposeSolve``). On degenerate LPs (the grids: thousands of columns
        whose reduced cost is 0 in exact arithmetic) those columns' reduced costs then lie
        within rounding of 0 rather than within the tolerance, and the safe bound no longer
        loses their sum (hopf:2: 7e-9 rad). Any multipliers give a valid bound: this only
        sharpens it.
        """
        status, basic = self.h.getBasicVariables()
        basic = np.asarray(basic)
        if len(basic) != len(self.rows):
            return np.asarray(y, dtype=float)
        at = self.matrix()[0]
        edge_of = np.full(self.n_cols, -1, dtype=np.int64)
        edge_of[self.col] = np.arange(self.m)
        slack_of: dict[int, tuple[int, float]] = {}
        for r, cols in enumerate(self.slacks):
            signs = _slack_signs(len(cols) == 2, self.rows[r][2])
            slack_of.update({c: (r, s) for c, s in zip(cols, signs, strict=True)})
        y = np.asarray(y, dtype=float).copy()
        for _ in range(rounds):
            res = np.empty(len(basic))
            for k, v in enumerate(basic.tolist()):
                if v < 0:  # the logical of row -v - 1 (coefficient +1, cost 0)
                    res[k] = -y[-v - 1]
                elif edge_of[v] >= 0:
                    res[k] = _exact_reduced_cost(at, self.cost, y, int(edge_of[v]))
                else:
                    r, sign = slack_of[v]
                    res[k] = math.fsum([self.slack_cost, -sign * y[r]])
            status, delta = self.h.getBasisTransposeSolve(res)
            if status != self.status_ok or not np.all(np.isfinite(delta)):
                break
            y = y + np.asarray(delta)
        return y

    def safe_bound(self, y, lower, upper, *, exact: bool = False) -> tuple[float, np.ndarray]:
        """Real lower bound on c.x over the box [lower, upper] from multipliers ``y``, and the
        reduced costs rounded down (for fixing). ``exact``: the reduced costs just below 0
        summed exactly (a Python loop over them: for the root, where degenerate LPs have
        thousands and the bound must be sharp; at every branch-and-cut node it took 4.4 of
        60 s on random:1000:1)."""
        at, lo_rows, hi_rows, count = self.matrix()
        y = self.signed_duals(y)
        ay = np.abs(y)
        r = self.cost - at @ y
        mag = np.abs(self.cost) + at @ ay
        # each reduced cost is a sum of count + 1 terms: error <= (count + 1) u mag, doubled
        r_lo = r - 2.0 * (count + 2) * UNIT_ROUNDOFF * mag
        # near 0 the widening is most of what a negative reduced cost costs the bound (on
        # degenerate LPs thousands of columns are there): those are summed exactly instead
        # (correctly rounded, then one step down: coefficients 1 or 2, the terms exact)
        near = np.nonzero((r_lo < 0.0) & (r_lo > -EXACT_NEAR))[0].tolist() if exact else []
        for e in near:
            exact_r = _exact_reduced_cost(at, self.cost, y, e)
            r_lo[e] = max(r_lo[e], math.nextafter(exact_r, -math.inf))
        terms = np.minimum(lower * r_lo, upper * r_lo)
        # Slack columns: cost P, bounds [0, 2], coefficient +-1, so reduced cost >= P - |y_k|
        # and each contributes min(0, 2 (P - |y_k|)) at worst (two per equality row).
        p_lo = self.slack_cost * (1 - 4 * UNIT_ROUNDOFF) - ay * (1 + 4 * UNIT_ROUNDOFF)
        slack = (np.minimum(0.0, 2.0 * p_lo) * 2.0).tolist()
        b = np.where(hi_rows == math.inf, lo_rows, hi_rows)
        rhs = (b * y).tolist()
        total = math.fsum(rhs + terms.tolist() + slack)
        err = 4.0 * UNIT_ROUNDOFF * math.fsum(np.abs(rhs).tolist() + np.abs(terms).tolist())
        return total - err - 4.0 * UNIT_ROUNDOFF * abs(total), r_lo

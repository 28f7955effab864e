"""The tour as an array with undo, and Lin-Kernighan's sequential 3-opt move on it (compiled).

A tour is ``tr = (tour, pos, jpos, jold, jn)``: the nodes in order, each node's position, and a
journal of the changes since it was last cleared (``jn[0]`` entries: a position and the node it
held, or a reversal of positions ``-jpos - 1 .. jold``; capacity ``len(jpos)``, beyond which
only the count grows and :func:`undo` refuses). The local search
of :mod:`.ils` journals each kick, so that a kick that does not pay is undone at the cost of
what it changed, not of a copy of the whole tour (which dominates at 10^4..10^5 nodes).

:func:`three_opt_at` is the sequential 3-opt move of Lin & Kernighan (LKH's ``Best3OptMove``)
from a node ``t1``: remove ``(t1, t2)``, add ``(t2, t3)`` with ``t3`` among ``t2``'s
neighbours, remove ``(t3, t4)``; either close (2-opt) or add ``(t4, t5)`` with ``t5`` among
``t4``'s neighbours, remove ``(t5, t6)`` and close with ``(t6, t1)``. Every partial sum of gains
must stay positive (the gain criterion), which keeps the search to a few hundred candidates.
The closing choices are the three valid reconnections of a sequential 3-opt move: two 2-opt
moves in a row, both segments reversed in place, or the two segments swapped without reversal
(segment insertion, the move Or-opt makes with short segments). Each is carried out as 2-opt
reversals (:func:`swap`), which keep the array a valid tour after every step.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from routesearch.core.misorientation_kernels import symmetric_arc

__all__ = ["arc", "keep_changes", "new_tour", "place", "reverse", "swap", "three_opt_at", "undo"]


def new_tour(nodes, capacity: int | None = None) -> tuple:
    """The tour ``nodes`` as ``(tour, pos, jpos, jold, jn)`` with an empty journal of
    ``capacity`` entries (default: the number of nodes).

    Examples
    --------
    >>> tr = new_tour([2, 0, 1])
    >>> tr[0].tolist(), tr[1].tolist(), len(tr[2]), int(tr[4][0])
    ([2, 0, 1], [1, 2, 0], 3, 0)
    """
    tour = np.array(list(nodes), dtype=np.int64)
    n = len(tour)
    pos = np.empty(n, np.int64)
    pos[tour] = np.arange(n)
    k = n if capacity is None else int(capacity)
    return (tour, pos, np.empty(k, np.int64), np.empty(k, np.int64), np.zeros(1, np.int64))


@njit(cache=True, inline="always")
def arc(cm, a, b):
    """Cost of the edge ``(a, b)`` between tour nodes (the special node is the last); ``cm`` is
    :func:`.ils.cost_arrays` of the tour problem.

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    >>> cm = (np.zeros((0, 0)), q, np.zeros(2), True, np.zeros((0, 4)))
    >>> round(float(arc(cm, 0, 1)), 6), float(arc(cm, 0, 2))
    (1.570796, 0.0)
    """
    dense, q, sp, quot, group = cm
    if dense.shape[0] > 0:  # first and alone: a branchy lookup here costs ten times more
        return dense[a, b]
    m = sp.shape[0]
    if a == b:
        return 0.0
    if a == m or b == m:
        return sp[a + b - m]
    if group.shape[0] > 0:
        return symmetric_arc(q, group, a, b)
    dot = q[a, 0] * q[b, 0]
    dot = dot + q[a, 1] * q[b, 1]
    dot = dot + q[a, 2] * q[b, 2]
    dot = dot + q[a, 3] * q[b, 3]
    if quot:
        dot = abs(dot)
    if dot > 1.0:
        dot = 1.0
    elif dot < -1.0:
        dot = -1.0
    return np.arccos(dot)


@njit(cache=True, inline="always")
def _journal(tr, a, b):
    jpos, jold, jn = tr[2], tr[3], tr[4]
    k = jn[0]
    if k < len(jpos):
        jpos[k] = a
        jold[k] = b
    jn[0] = k + 1


@njit(cache=True, inline="always")
def place(tr, p, node):
    """``tour[p] = node`` and its position, journalled (the position and the node it held).

    Examples
    --------
    >>> tr = new_tour([2, 0, 1])
    >>> place(tr, 0, 1); place(tr, 2, 2); tr[0].tolist(), int(tr[4][0])
    ([1, 0, 2], 2)
    >>> undo(tr), tr[0].tolist(), tr[1].tolist()
    (True, [2, 0, 1], [1, 2, 0])
    """
    tour, pos = tr[0], tr[1]
    _journal(tr, p, tour[p])
    tour[p] = node
    pos[node] = p


@njit(cache=True)
def _flip(tour, pos, i, j, length):
    n = len(tour)
    for _ in range(length // 2):
        a, b = tour[i], tour[j]
        tour[i], tour[j] = b, a
        pos[b], pos[a] = i, j
        i = (i + 1) % n
        j = (j - 1) % n


@njit(cache=True)
def undo(tr) -> bool:
    """Restore the tour as it was when the journal was cleared; False when the journal
    overflowed (the caller restores from a copy). Clears the journal.

    Examples
    --------
    >>> tr = new_tour(range(6), capacity=1)
    >>> reverse(tr, 1, 3); reverse(tr, 0, 1); undo(tr), int(tr[4][0])
    (False, 0)
    """
    tour, pos, jpos, jold, jn = tr
    n = len(tour)
    k = jn[0]
    jn[0] = 0
    if k > len(jpos):
        return False
    for t in range(k - 1, -1, -1):  # backwards: each node ends where it first was
        p, v = jpos[t], jold[t]
        if p < 0:  # a reversal of positions -p - 1 .. v: its own inverse
            _flip(tour, pos, -p - 1, v, (v + p + 1) % n + 1)
        else:
            tour[p] = v
            pos[v] = p
    return True


@njit(cache=True)
def keep_changes(tr, best):
    """Copy the journalled changes into ``best`` (a copy of the tour as it was when the journal
    was cleared), whole when the journal overflowed; clears the journal.

    Examples
    --------
    >>> tr, best = new_tour(range(6)), np.arange(6)
    >>> reverse(tr, 1, 3); keep_changes(tr, best); best.tolist()
    [0, 3, 2, 1, 4, 5]
    """
    tour, jpos, jold, jn = tr[0], tr[2], tr[3], tr[4]
    n = len(tour)
    k = jn[0]
    jn[0] = 0
    if k > len(jpos):
        best[:] = tour
        return
    for t in range(k):
        p = jpos[t]
        if p >= 0:
            best[p] = tour[p]
        else:  # every position of a reversal
            for d in range((jold[t] + p + 1) % n + 1):
                best[(-p - 1 + d) % n] = tour[(-p - 1 + d) % n]


@njit(cache=True)
def reverse(tr, i, j):
    """Reverse tour positions i..j (circular); the shorter side is reversed (same cycle).
    Journalled as one entry (a reversal undoes itself).

    Examples
    --------
    >>> tr = new_tour(range(8))
    >>> reverse(tr, 1, 2); tr[0].tolist()
    [0, 2, 1, 3, 4, 5, 6, 7]
    >>> reverse(tr, 1, 6); tr[0].tolist()  # the other side, 7 and 0, is shorter
    [7, 2, 1, 3, 4, 5, 6, 0]
    """
    tour, pos = tr[0], tr[1]
    n = len(tour)
    length = (j - i) % n + 1
    if 2 * length > n:
        i, j = (j + 1) % n, (i - 1) % n
        length = n - length
    if length < 2:
        return  # nothing moves (and a reversal of the whole cycle is the same cycle)
    _journal(tr, -i - 1, j)
    _flip(tour, pos, i, j, length)


@njit(cache=True)
def swap(tr, a, b, c, d):
    """The 2-opt move that removes edges ``(a, b)`` and ``(c, d)`` and adds ``(a, c)`` and
    ``(b, d)``; ``b`` follows ``a`` and ``d`` follows ``c`` in one direction of the tour.

    Examples
    --------
    >>> tr = new_tour(range(6))
    >>> swap(tr, 4, 3, 1, 0); tr[0].tolist()  # edges (3, 4), (0, 1) out; (1, 4), (0, 3) in
    [4, 1, 2, 3, 0, 5]
    """
    tour, pos = tr[0], tr[1]
    n = len(tour)
    if tour[(pos[a] + 1) % n] == b:  # a b ... c d: reverse b..c
        reverse(tr, pos[b], pos[c])
    else:  # b a ... d c: reverse a..d
        reverse(tr, pos[a], pos[d])


@njit(cache=True, inline="always")
def _step(tour, pos, v, direction):
    n = len(tour)
    return tour[(pos[v] + direction) % n]


@njit(cache=True, inline="always")
def _between(pos, n, a, b, c, direction):
    """Whether ``b`` lies on the way from ``a`` to ``c`` (both included) in ``direction``."""
    if direction == 1:
        return (pos[b] - pos[a]) % n <= (pos[c] - pos[a]) % n
    return (pos[a] - pos[b]) % n <= (pos[a] - pos[c]) % n


@njit(cache=True)
def three_opt_at(cm, nbr, tr, ends, t2, depth, eps):
    """The first improving sequential 2-opt move that removes a tour edge at ``t2`` and adds
    one from ``t2`` to its neighbours, or 3-opt move when ``depth`` is 3, made; its gain (0:
    none) and its nodes ``t1..t6`` in ``ends``.

    Examples
    --------
    Six points on a line visited as 0 1 4 3 2 5: the move from node 1 takes 2-opt's shortcut.

    >>> x = np.array([0.0, 1, 2, 3, 4, 5])
    >>> none = np.zeros((0, 4))
    >>> cm = (np.abs(x[:, None] - x[None, :]), none, np.zeros(5), True, none)
    >>> nbr = np.ascontiguousarray(np.argsort(cm[0], axis=1, kind="stable")[:, 1:])
    >>> tr, ends = new_tour([0, 1, 4, 3, 2, 5]), np.zeros(6, np.int64)
    >>> float(three_opt_at(cm, nbr, tr, ends, 1, 3, 1e-12)), tr[0].tolist()
    (4.0, [0, 1, 2, 3, 4, 5])
    """
    tour, pos = tr[0], tr[1]
    for direction in (1, -1):
        t1 = _step(tour, pos, t2, -direction)
        g0 = arc(cm, t1, t2)
        for t3 in nbr[t2]:
            if t3 < 0:
                break
            g1 = g0 - arc(cm, t2, t3)
            if g1 <= eps:
                break  # the lists are nearest first: no later t3 gains either
            if t3 == t1 or t3 == _step(tour, pos, t2, direction):
                continue
            for back in (True, False):  # t4 before t3 (2-opt closes) or after it
                t4 = _step(tour, pos, t3, -direction if back else direction)
                if t4 in (t1, t2):
                    continue
                g2 = g1 + arc(cm, t3, t4)
                if back and g2 - arc(cm, t4, t1) > eps:
                    swap(tr, t1, t2, t4, t3)
                    ends[0], ends[1], ends[2], ends[3], ends[4], ends[5] = t1, t2, t3, t4, t1, t2
                    return g2 - arc(cm, t4, t1)
                if depth < 3:
                    continue
                gain = _close_three(cm, nbr, tr, ends, (t1, t2, t3, t4), g2, back, direction, eps)
                if gain > 0.0:
                    return gain
    return 0.0


@njit(cache=True)
def _close_three(cm, nbr, tr, ends, t14, g2, back, direction, eps):
    """The third exchange of :func:`three_opt_at` after ``t1..t4``: an improving ``t5, t6``,
    made; its gain (0: none)."""
    tour, pos = tr[0], tr[1]
    n = len(tour)
    t1, t2, t3, t4 = t14
    for t5 in nbr[t4]:
        if t5 < 0:
            break
        g3 = g2 - arc(cm, t4, t5)
        if g3 <= eps:
            break
        other = _step(tour, pos, t4, -direction if back else direction)  # t4's other neighbour
        if t5 in (t1, t3, other):
            continue
        if back:
            # after the 2-opt (t1 t2 t3 t4) the tour runs t1 t4 .. t2 t3 .. t1: t6 is t5's
            # predecessor there, which is its successor inside the reversed part t2 .. t4
            inside = _between(pos, n, t2, t5, t4, direction)
            t6 = _step(tour, pos, t5, direction if inside else -direction)
            gain = g3 + arc(cm, t5, t6) - arc(cm, t6, t1)
            if gain > eps:
                swap(tr, t1, t2, t4, t3)
                swap(tr, t1, t4, t6, t5)
                _ends(ends, t1, t2, t3, t4, t5, t6)
                return gain
            continue
        if not _between(pos, n, t2, t5, t3, direction):
            continue  # t5 must split the part t2 .. t3 cut off by (t3, t4)
        for after in (True, False):
            t6 = _step(tour, pos, t5, direction if after else -direction)
            if (after and t5 == t3) or (not after and t5 == t2):
                continue
            gain = g3 + arc(cm, t5, t6) - arc(cm, t6, t1)
            if gain > eps:
                if after:  # t1 | t2..t5 | t6..t3 | t4  ->  t1 t6..t3 t2..t5 t4
                    swap(tr, t1, t2, t3, t4)
                    swap(tr, t1, t3, t6, t5)
                    swap(tr, t3, t5, t2, t4)
                else:  # t1 | t2..t6 | t5..t3 | t4  ->  t1 t6..t2 t3..t5 t4
                    swap(tr, t1, t2, t6, t5)
                    swap(tr, t2, t5, t3, t4)
                _ends(ends, t1, t2, t3, t4, t5, t6)
                return gain
    return 0.0


@njit(cache=True, inline="always")
def _ends(ends, t1, t2, t3, t4, t5, t6):
    ends[0], ends[1], ends[2], ends[3], ends[4], ends[5] = t1, t2, t3, t4, t5, t6

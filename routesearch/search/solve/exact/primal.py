"""A strong first tour: LKH-3 through ``elkai`` when installed (and not declined), else
iterated local search.

LKH-3 (Keld Helsgaun) is free for academic and non-commercial use only; ``elkai`` (which
bundles it) carries the same restriction. It is therefore an *optional* dependency: without
it the solver starts from its own iterated 2-opt/3-opt/Or-opt tour (:mod:`.ils`) and still
proves the same optimum, only later. LKH runs in a child process, which also writes LKH's
problem text (O(N^2)), killed at its time budget, so time limits hold even though ``elkai``
keeps the GIL and LKH's preprocessing ignores its own ``TIME_LIMIT``.
"""

from __future__ import annotations

import math
import multiprocessing
import signal
import time

import numpy as np

from routesearch.search.solve.exact.costs import TourCosts
from routesearch.search.solve.exact.ils import compiled_loaded, guided_neighbours, ils_tour
from routesearch.search.solve.exact.merge import MERGE_RUNS, ils_runs
from routesearch.search.solve.exact.onetree import HeldKarp, alpha_nearest, one_tree

__all__ = [
    "first_tour",
    "lkh_available",
    "lkh_tour",
    "MERGED_RUNS_MIN_SECONDS",
    "distinct_share",
    "missing_alpha_share",
    "nn_seconds",
    "start_tour",
    "two_opt_tour",
    "widened_runs",
]

#: Integer units per radian in the matrix handed to LKH (heuristic only: lengths are
#: re-evaluated in real arithmetic). LKH multiplies by its PRECISION (100) in 32-bit ints.
LKH_SCALE = 1_000_000
#: Largest tour handed to LKH: its problem text is a full matrix (N^2 numbers).
LKH_MAX = 2501


def lkh_available() -> bool:
    """Whether ``elkai`` (LKH-3) can be imported."""
    try:
        import elkai  # noqa: F401
    except ImportError:
        return False
    return True


def _lkh_matrix(costs: TourCosts) -> str:
    """The TSPLIB problem text for LKH (FULL_MATRIX: the only format elkai's LKH reads)."""
    m = costs.size - 1
    special = np.where(np.isfinite(costs.special), costs.special, 0.0)
    sp = np.round(special * LKH_SCALE).astype(np.int64)  # the dummy's edges cost 0
    if costs.forced:
        # A fixed end as a price: moving any orientation to an end of a route costs at most one
        # arc (triangle inequality), so a surcharge of 4 max arcs on every other end edge makes
        # the fixed ends LKH's cheapest choice. (elkai's LKH crashes on FIXED_EDGES_SECTION.)
        surcharge = int(4 * costs.max_arc * LKH_SCALE) + 1
        other = np.ones(m, dtype=bool)
        other[list(costs.forced)] = False
        sp[other] = surcharge
    lines = []
    for i0 in range(0, m, 256):
        block = np.round(costs.rows(np.arange(i0, min(m, i0 + 256))) * LKH_SCALE)
        block = np.hstack([block.astype(np.int64), sp[i0 : i0 + len(block), None]])
        block[np.arange(len(block)), np.arange(i0, i0 + len(block))] = 0
        lines += [" ".join(map(str, r)) for r in block.tolist()]
    lines.append(" ".join(map(str, sp.tolist())) + " 0")
    head = (
        f"TYPE : TSP\nDIMENSION : {costs.size}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
        "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n"
    )
    return head + "\n".join(lines) + "\nEOF\n"


def _lkh_child(costs: TourCosts, params: str, conn) -> None:
    import elkai

    # The forked child inherits the command's handlers, which turn SIGTERM into an exception:
    # the parent alone answers a signal, and kills this child quietly on its way out.
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        # the problem text is written here, in the process the budget kills: O(N^2) numbers
        # (1.5 s at 2,500 orientations on an idle machine), the parent's budget would not hold
        # if it wrote them itself
        tour = elkai._elkai.solve_problem(params, _lkh_matrix(costs))
        conn.send([x - 1 for x in tour])
    except Exception as exc:  # reported to the parent, never raised in the child
        conn.send(repr(exc))
    conn.close()


def lkh_tour(costs: TourCosts, *, budget: float, seed: int = 0, runs: int = 1) -> list[int] | None:
    """An LKH-3 tour over the ``N`` nodes, or None if LKH is missing or out of time.

    All of LKH's work, writing its problem text included, runs in a forked child that is
    killed when ``budget`` (wall-clock seconds) ends, so the call returns by then whatever
    LKH does; LKH's own ``TIME_LIMIT`` is a share of the budget.
    """
    if not lkh_available() or costs.size < 5 or costs.size > LKH_MAX or budget <= 0.05:
        return None
    t_end = time.perf_counter() + budget
    # LKH's TIME_LIMIT counts CPU seconds and leaves out its preprocessing: on a shared
    # machine a wall-clock budget holds only with a wide margin (the kill below enforces it).
    period = "INITIAL_PERIOD = 100\n" if costs.size > 300 else ""
    params = (
        f"PROBLEM_FILE = :stdin:\nRUNS = {runs}\nSEED = {seed + 1}\n{period}"
        f"TIME_LIMIT = {max(0.05, 0.25 * budget):.3f}\nTRACE_LEVEL = 0\n"
    )
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_lkh_child, args=(costs, params, child), daemon=True)
    proc.start()
    child.close()
    tour = None
    try:
        if parent.poll(max(0.0, t_end - time.perf_counter())):
            got = parent.recv()
            tour = got if isinstance(got, list) else None
    except EOFError:
        tour = None
    finally:  # also when a signal interrupts the wait: no LKH run outlives the search
        if proc.is_alive():
            proc.kill()
        proc.join()
        parent.close()
    if tour is None or sorted(tour) != list(range(costs.size)):
        return None
    sp = costs.size - 1
    i = tour.index(sp)
    if any(j not in (tour[i - 1], tour[(i + 1) % len(tour)]) for j in costs.forced):
        return None  # LKH ignored a fixed end: use the fallback
    return tour


def two_opt_tour(costs: TourCosts, *, deadline: float) -> list[int]:
    """Nearest-neighbour tour improved by 2-opt (first improvement, vectorised by row).

    The special node is placed between the forced ends when there are any.
    """
    m = costs.size - 1
    sp = m
    start = costs.forced[0] if costs.forced else 0
    order = [start]
    free = np.ones(m, dtype=bool)
    free[start] = False
    for _ in range(m - 1):
        row = costs.rows(order[-1])[0]
        if len(costs.forced) == 2 and free.sum() > 1:
            row = np.where(np.arange(m) == costs.forced[1], math.inf, row)
        nxt = int(np.argmin(np.where(free, row, math.inf)))
        order.append(nxt)
        free[nxt] = False
    tour = np.array([sp, *order], dtype=np.int64)
    fixed = set(costs.forced)
    improved = True
    while improved and time.perf_counter() < deadline:
        improved = False
        for i in range(1, len(tour) - 2):
            if time.perf_counter() > deadline:
                break
            a, b = tour[i], tour[i + 1]
            cs = tour[i + 2 :]
            ds = np.append(tour[i + 3 :], tour[0])
            d_ab = costs.edge_cost(np.array([a]), np.array([b]))[0]
            gain = (
                d_ab
                + costs.edge_cost(cs, ds)
                - costs.edge_cost(np.full(len(cs), a), cs)
                - costs.edge_cost(np.full(len(cs), b), ds)
            )
            if len(fixed) == 2:  # both ends fixed: the step back to the dummy stays
                gain = np.where(ds == sp, -math.inf, gain)
            k = int(np.argmax(gain))
            if gain[k] > 1e-12:
                tour[i + 1 : i + 3 + k] = tour[i + 1 : i + 3 + k][::-1]
                improved = True
    return tour.tolist()


def start_tour(costs: TourCosts, nbr: np.ndarray | None = None) -> list[int]:
    """A quick first tour: nearest neighbour on a stored matrix; without one, greedy on the
    neighbour lists ``nbr`` (:func:`.ils.neighbour_lists`), paths joined by a k-d tree, so
    memory and time stay O(N k log N)."""
    if costs.dense is not None or nbr is None:
        return two_opt_tour(costs, deadline=time.perf_counter())  # nearest neighbour only
    from routesearch.search.solve.exact.lptour import greedy_tour

    i = np.repeat(np.arange(len(nbr)), nbr.shape[1])
    j = nbr.ravel()
    ok = j >= 0
    return greedy_tour(costs, i[ok], j[ok], np.ones(int(ok.sum())))


#: Seconds of first-route budget below which the local search makes one run, not merged runs:
#: the merge's branch-and-cut overran the budget (random 200, 1000, 2000 orientations: 0.03 s
#: took 0.046, 0.031, 0.032 s; 0.1 s took 0.114, 0.150, 0.256 s; 0.5 s took 0.565 s at 1000 and
#: 0.636 s at 2000), where one run kept it to a millisecond or two and was as short or
#: shorter (random 1000, 0.5 s: 149.66 rad, merged 150.04; random 200, 0.3 s: 50.944, merged
#: 50.909).
MERGED_RUNS_MIN_SECONDS = 1.0
#: Double-bridge kicks of the first iterated local search, per node (fixed: deterministic).
KICKS_PER_NODE = 100
#: Seconds that loading the compiled local search takes on its first call in a process (0.6-0.7
#: s measured on the 2-core machine, several seconds when it is loaded); the load cannot be
#: interrupted, so with less time than this a stored matrix gets the numpy 2-opt instead.
COMPILED_LOAD_SECONDS = 1.0


def first_tour(
    costs: TourCosts,
    *,
    budget: float,
    seed: int = 0,
    keep: dict | None = None,
    nbr: np.ndarray | None = None,
    use_lkh: bool = True,
) -> tuple[list[int], str]:
    """The best available first tour and what produced it.

    LKH-3 when installed and ``use_lkh``; else (or when LKH-3 gives no tour in its share of the
    budget) iterated 2-opt/3-opt/Or-opt (:func:`ils_tour`, on neighbour lists ``nbr`` when
    given) from nearest neighbour, for any size (memory O(N) beyond the costs): with a stored
    matrix and at least :data:`MERGED_RUNS_MIN_SECONDS` to spend, several runs merged
    (:func:`.merge.ils_runs`; ``keep["pool"]`` then holds their tours for later merges), else
    one run.
    ``keep["tour"]`` holds the best tour so far while the search runs (see :func:`ils_tour`).
    """
    deadline = time.perf_counter() + budget
    note = ""
    if use_lkh and lkh_available():
        tour = lkh_tour(costs, budget=0.8 * budget, seed=seed)  # the rest for 2-opt if it fails
        if tour is not None:
            return tour, "LKH-3 (elkai)"
        if costs.size > LKH_MAX:
            note = f"; LKH-3 takes at most {LKH_MAX:,} nodes"
        elif costs.size >= 5:
            note = "; LKH-3 gave no route within its share of the time"
    if not compiled_loaded() and costs.dense is not None and budget < COMPILED_LOAD_SECONDS:
        return two_opt_tour(costs, deadline=deadline), "nearest neighbour and 2-opt" + note
    if not compiled_loaded():  # the load comes first and no deadline interrupts it
        deadline -= COMPILED_LOAD_SECONDS
    nn, start = _local_start(costs, nbr, deadline, seed, keep)
    kicks = KICKS_PER_NODE * costs.size
    if costs.dense is None or deadline - time.perf_counter() < MERGED_RUNS_MIN_SECONDS:
        # large sets (no stored matrix): one long run; the merge's branch-and-cut is sized for
        # the sets that get a branch-and-cut themselves. Short budgets: one run too, which
        # keeps the deadline (see MERGED_RUNS_MIN_SECONDS)
        tour, done = ils_tour(
            costs, nn, kicks=kicks, deadline=deadline, seed=seed, keep=keep, nbr=nbr
        )
        return tour, f"iterated 2-opt/3-opt/Or-opt from {start} ({done} double-bridge kicks{note})"
    tour, done, pool = ils_runs(
        costs, nn, kicks=kicks, deadline=deadline, seed=seed, keep=keep, nbr=nbr
    )
    if keep is not None:
        keep["pool"] = pool
    return tour, (
        f"{MERGE_RUNS} runs of iterated 2-opt/3-opt/Or-opt ({done} double-bridge kicks in all, "
        f"merged{note})"
    )


#: Alpha-nearest others merged into each move list by :func:`widened_runs` (LKH's default
#: candidate count).
ALPHA_NEIGHBOURS = 5
#: Share of the first route's budget that the runs on the nearest-neighbour lists take; the
#: runs on the widened lists (:func:`widened_runs`) take the rest.
PLAIN_SHARE = 0.5
#: The lists are widened only where at least this share of the alpha-nearest (for penalties
#: 0) are missing from them (:func:`missing_alpha_share`): measured 0.000-0.002 on random,
#: curve and near-tie sets, where the widened runs only took time from the plain ones (random
#: 1000 at 60 s: proved in 56.6 s without them, FEASIBLE at 0.0015 % with them), and
#: 0.021-0.059 on the clustered sets and mixtures they shorten.
MISSING_ALPHA_MIN = 0.01


def missing_alpha_share(costs: TourCosts, nbr: np.ndarray) -> float:
    """The share of the :data:`ALPHA_NEIGHBOURS` alpha-nearest others of each orientation (for
    penalties 0: the minimum spanning tree's) that the move lists ``nbr`` lack. Stored
    matrices only (O(N^2))."""
    pi = np.zeros(costs.size - 1)
    i, j = alpha_nearest(costs, one_tree(costs, pi), pi, ALPHA_NEIGHBOURS)
    lists = nbr[: costs.size - 1]
    held = (lists[i] == j[:, None]).any(axis=1) | (nbr[j] == i[:, None]).any(axis=1)
    return float(np.mean(~held))


def distinct_share(costs: TourCosts, nbr: np.ndarray) -> float:
    """The share of distinct lengths (to 1e-9 rad) among the edges of the move lists ``nbr``:
    near 0 on lattices (Hopf r = 1: 0.003; orix's cubic samples of the fundamental zone under
    432: 0.017-0.019), 0.55-0.67 on random, clustered, curve and near-tie sets."""
    m = costs.size - 1
    i = np.repeat(np.arange(m), nbr.shape[1])
    j = nbr[:m].ravel()
    ok = (j >= 0) & (j < m)
    lengths = costs.edge_cost(i[ok], j[ok])
    return len(np.unique(np.round(lengths, 9))) / max(len(lengths), 1)


def widened_runs(
    costs: TourCosts, tour: list[int], hk: HeldKarp, *, deadline: float, seed: int, keep: dict
) -> tuple[list[int], str]:
    """Runs of the first route's local search again, from ``tour``, on move lists widened by
    the :data:`ALPHA_NEIGHBOURS` alpha-nearest others of each orientation for the ascent's
    penalties (:func:`.onetree.alpha_nearest`), merged with the first runs' tours
    (``keep["pool"]``); ``keep["nbr"]`` becomes the widened lists. Returns the tour and what
    was done.

    On clustered sets the nearest others of an orientation are its own cluster's, so the
    nearest-neighbour lists hold no move that changes how clusters are joined: mixture-500
    closed, eight runs of 6,250 kicks: 51.694 rad on those lists, 51.569 (LKH-3's best of 30
    runs) on the widened ones.
    """
    assert hk.tree is not None and costs.dense is not None
    nbr = guided_neighbours(
        costs, keep["nbr"], *alpha_nearest(costs, hk.tree, hk.pi, ALPHA_NEIGHBOURS)
    )
    keep["nbr"] = nbr
    kicks = KICKS_PER_NODE * costs.size
    tour, done, _ = ils_runs(
        costs,
        tour,
        kicks=kicks,
        deadline=deadline,
        seed=seed + MERGE_RUNS,
        keep=keep,
        nbr=nbr,
        pool=keep["pool"],
    )
    return tour, (
        f"then {MERGE_RUNS} runs on move lists widened by the {ALPHA_NEIGHBOURS} alpha-nearest "
        f"({done} kicks in all), merged with the first"
    )


#: Seconds per pair of orientations of the nearest-neighbour route on the fly (arc rows; 0.41 s
#: at hopf:2, 4,608 orientations: 2e-8 s, doubled), and the share of the first route's budget
#: it may take above ``DENSE_LIMIT``.
NN_SECONDS_PER_PAIR = 4e-8
NN_SHARE = 0.05
#: Under a symmetry group of m elements a row of misorientations costs about
#: ``1 + m / GROUP_ELEMENTS_PER_ROW`` rows of plain arcs: at random 6,000 the route took
#: 3.6e-8 s a pair plain, 5.8e-8 under 432 (1.6 times) and 1.06e-7 under 532 (2.9 times).
GROUP_ELEMENTS_PER_ROW = 32


def nn_seconds(costs) -> float:
    """The time the nearest-neighbour route on the fly is expected to take on ``costs``."""
    per_row = 1.0 if costs.group is None else 1.0 + len(costs.group) / GROUP_ELEMENTS_PER_ROW
    return NN_SECONDS_PER_PAIR * per_row * costs.size**2


def _local_start(costs, nbr, deadline, seed, keep) -> tuple[list[int], str]:
    """The route the iterated local search starts from, and its name. With a stored matrix the
    nearest-neighbour route; without one the greedy route on neighbour lists and, where it fits
    in :data:`NN_SHARE` of the time, the nearest-neighbour route too, each taken to a local
    optimum and the shorter kept: on the Hopf grids the greedy route's joins are long (hopf:2:
    greedy 599.46 -> 584.64 rad after the descent, nearest neighbour 587.63 -> 583.84), on
    random sets greedy's is the shorter (random:5000:1: 445.54 against 449.46)."""
    first = start_tour(costs, nbr)
    if keep is not None:
        keep["tour"] = first
    if costs.dense is not None or nbr is None:
        return first, "nearest neighbour"
    if nn_seconds(costs) > NN_SHARE * (deadline - time.perf_counter()):
        return first, "the greedy route"
    starts = {"the greedy route": first, "nearest neighbour": two_opt_tour(costs, deadline=0.0)}
    best, name, length = first, "the greedy route", math.inf
    for what, tour in starts.items():
        t, _ = ils_tour(costs, tour, kicks=0, deadline=deadline, seed=seed, nbr=nbr)
        if costs.tour_length(t) < length:
            best, name, length = t, what, costs.tour_length(t)
    if keep is not None:
        keep["tour"] = best
    return best, name

"""What an exact count of the large polytopes' optimal routes by frontier-based search needs.

A frontier-based (ZDD / transfer-matrix) count of Hamiltonian paths processes the vertices in
an order and keeps, for every partial choice of edges, the state of the *frontier*: the
processed vertices that still have unprocessed neighbours (each of degree 0, 1 or 2 in the
partial path, the degree-1 ones paired into path fragments). Its cost grows exponentially with
the largest frontier over the order, so the question is how small that can be made.

This study builds each polytope's smallest-step graph (the graph whose Hamiltonian paths are
the optimal routes), bounds its treewidth with networkx's two heuristics, and measures the
largest frontier of a breadth-first order and of a greedy order (each next vertex the one that
keeps the frontier smallest). Run::

    python -m bench.study_frontier_width

and read the widths: a frontier of w vertices admits up to about (w choose 2k) (2k-1)!! 2^(w-2k)
states summed over k (pairings need not be non-crossing on a non-planar graph), far beyond
memory for w in the thirties.
"""

from __future__ import annotations

import argparse
import math

import networkx as nx
import numpy as np
from networkx.algorithms.approximation import treewidth_min_degree, treewidth_min_fill_in

from routesearch.core.metrics import angle_matrix, distance_levels
from routesearch.core.orientations import orientation_set


def smallest_step_graph(name: str) -> nx.Graph:
    """The quotient set's graph of smallest-distance pairs (its optimal routes' graph)."""
    q = orientation_set(name).quaternions
    _, level = distance_levels(angle_matrix(q, "quotient"))
    return nx.from_numpy_array((level == 0).astype(int))


def frontier_width(g: nx.Graph, order: list[int]) -> int:
    """Largest number of processed vertices with an unprocessed neighbour, over ``order``."""
    pos = {v: i for i, v in enumerate(order)}
    last_needed = {v: max([pos[u] for u in g[v]] + [pos[v]]) for v in g}
    return max(sum(1 for v in order[: i + 1] if last_needed[v] > i) for i in range(len(order)))


def greedy_order(g: nx.Graph, first: int = 0) -> list[int]:
    """Each next vertex the one that leaves the fewest processed vertices on the frontier."""
    order, done = [first], {first}
    rest = set(g) - done
    while rest:

        def frontier_after(v: int) -> int:
            d = done | {v}
            return sum(1 for x in d if any(u not in d for u in g[x]))

        v = min(rest, key=lambda v: (frontier_after(v), v))
        order.append(v)
        done.add(v)
        rest.remove(v)
    return order


def state_bound(w: int) -> int:
    """Upper bound on frontier states: vertices of degree 0/2 or paired degree-1 ends."""
    return sum(
        math.comb(w, 2 * k) * math.prod(range(1, 2 * k, 2)) * 2 ** (w - 2 * k)
        for k in range(w // 2 + 1)
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--polytopes", nargs="+", default=["24-cell", "600-cell", "120-cell"])
    args = p.parse_args(argv)
    print("| polytope | orientations | degree | treewidth <= | frontier (BFS) | frontier (greedy) "
          "| state bound at the greedy width |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name in args.polytopes:
        g = smallest_step_graph(name)
        tw = min(treewidth_min_fill_in(g)[0], treewidth_min_degree(g)[0])
        bfs = frontier_width(g, list(nx.bfs_tree(g, 0)))
        greedy = frontier_width(g, greedy_order(g))
        degree = int(np.median([d for _, d in g.degree()]))
        print(f"| {name} | {g.number_of_nodes()} | {degree} | {tw} | {bfs} | {greedy} "
              f"| {state_bound(greedy):.2e} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

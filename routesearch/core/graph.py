"""The complete weighted quotient graph of an orientation set (networkx)."""

from __future__ import annotations

from collections.abc import Hashable, Sequence

import networkx as nx

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import angle_matrix, distance_levels, rotation_angle_matrix
from routesearch.core.orientations import Orientations, orientation_quaternions
from routesearch.errors import InvalidInputError

__all__ = ["quotient_graph"]


def quotient_graph(
    orientations: Orientations,
    metric: str = "quotient",
    *,
    labels: Sequence[Hashable] | None = None,
) -> nx.Graph:
    """Complete weighted graph on a set of orientations.

    Parameters
    ----------
    orientations : str, OrientationSet or array_like of shape (n, 4)
        A polytope name, an orientation set, or one unit quaternion ``(w, x, y, z)`` per
        orientation (already one per antipodal pair; see
        :func:`routesearch.core.orientations.antipode_quotient`).
    metric : {"quotient", "paper"}
    labels : sequence of hashable, optional
        Node names; default ``1..n``.

    Returns
    -------
    networkx.Graph
        Nodes carry ``quaternion``; every edge carries ``angle`` (radians under ``metric``, the
        S^3 arc), the same value as ``weight`` (networkx's convention, so its algorithms such as
        ``nx.approximation.traveling_salesman_problem`` use the distances),
        ``level`` (rank among distinct distances, 0 = shortest), ``symbol`` (e.g. ``"π/3"`` or
        ``None``) and ``rotation_angle`` (SO(3) angle, radians). The graph attribute ``levels``
        holds the distinct distances.

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> g = quotient_graph(orientation_set("24-cell").quaternions)
    >>> g.number_of_nodes(), g.number_of_edges(), g.edges[1, 2]["symbol"]
    (12, 66, 'π/2')
    >>> quotient_graph("24-cell").edges[1, 2]["weight"] == g.edges[1, 2]["angle"]
    True
    """
    q = orientation_quaternions(orientations)
    n = len(q)
    labels = list(range(1, n + 1)) if labels is None else list(labels)
    if len(labels) != n or len(set(labels)) != n:
        raise InvalidInputError(f"expected {n} distinct labels, got {len(labels)}", param="labels")
    a = angle_matrix(q, metric)
    rot = rotation_angle_matrix(q)
    values, level = distance_levels(a)
    g = nx.Graph(metric=metric, levels=values.tolist())
    for i, lab in enumerate(labels):
        g.add_node(lab, quaternion=q[i].copy())
    symbols = [symbolic_angle(v) for v in values]
    for i in range(n):
        for j in range(i + 1, n):
            g.add_edge(
                labels[i],
                labels[j],
                angle=float(a[i, j]),
                weight=float(a[i, j]),
                level=int(level[i, j]),
                symbol=symbols[level[i, j]],
                rotation_angle=float(rot[i, j]),
            )
    return g

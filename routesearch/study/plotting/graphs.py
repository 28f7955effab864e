"""A route drawn on its graph, with a layout that shows the graph's structure.

The 24-cell's twelve orientations under the quotient metric form, on the shortest level (π/3),
the complete 3-partite graph K₄,₄,₄: the orientations split into three groups of four, no two in
a group at π/3 (they are π/2 apart: the cosets of the half-turns). :func:`structured_layout`
finds such groups for any graph (the connected components of the complement of the shortest-level
graph) and places each group on its own small circle, the groups round a large one; a graph
without such groups falls back to one circle in label order.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routesearch.study.plotting.style import pyplot

__all__ = ["plot_route_graph", "shortest_level_groups", "structured_layout"]


def shortest_level_groups(graph, *, level: int = 0) -> list[list]:
    """Groups of nodes no two of which are joined on ``level``, if the graph splits that way.

    The connected components of the complement of the graph's ``level`` edges (edge attribute
    ``level``), each sorted, in order of their smallest node; one group if it does not split.

    Examples
    --------
    >>> import networkx as nx
    >>> g = nx.complete_multipartite_graph(2, 2)  # groups {0, 1} and {2, 3}
    >>> nx.set_edge_attributes(g, 0, "level")
    >>> shortest_level_groups(g)
    [[0, 1], [2, 3]]
    """
    import networkx as nx

    near = nx.Graph()
    near.add_nodes_from(graph.nodes)
    near.add_edges_from((u, v) for u, v, e in graph.edges(data=True) if e.get("level") == level)
    comps = [sorted(c) for c in nx.connected_components(nx.complement(near))]
    return sorted(comps, key=lambda c: c[0])


def structured_layout(graph, *, level: int = 0) -> dict:
    """Node positions: each group of :func:`shortest_level_groups` on its own small circle.

    Deterministic (no random seed): groups round the unit circle starting at the top,
    clockwise; nodes of a group round a circle of radius 0.3 in label order.

    Examples
    --------
    >>> import networkx as nx
    >>> pos = structured_layout(nx.complete_graph([1, 2, 3]))
    >>> sorted(pos) == [1, 2, 3]
    True
    """
    groups = shortest_level_groups(graph, level=level)
    if len(groups) < 2 or max(len(g) for g in groups) < 2:
        nodes = sorted(graph.nodes)
        ang = np.pi / 2 - 2 * np.pi * np.arange(len(nodes)) / len(nodes)
        return {v: np.array([np.cos(a), np.sin(a)]) for v, a in zip(nodes, ang, strict=True)}
    pos = {}
    m = len(groups)
    for gi, group in enumerate(groups):
        centre_angle = np.pi / 2 - 2 * np.pi * gi / m
        centre = np.array([np.cos(centre_angle), np.sin(centre_angle)])
        k = len(group)
        # First node of the group on the side facing the centre of the picture.
        ang = centre_angle + np.pi + 2 * np.pi * np.arange(k) / k + np.pi / k
        for v, a in zip(group, ang, strict=True):
            pos[v] = centre + 0.3 * np.array([np.cos(a), np.sin(a)])
    return pos


def plot_route_graph(
    graph,
    route: Sequence,
    ax=None,
    *,
    pos: dict | None = None,
    edge_sets: Sequence[tuple[Sequence[tuple], dict, str]] = (),
    title: str | None = None,
    node_labels: dict | None = None,
    group_label: str | None = "groups: no shortest-level edge inside",
):
    """A graph with a route drawn on top as numbered arrows, its node groups shaded.

    Parameters
    ----------
    graph : networkx.Graph
    route : sequence of nodes
        Visiting order; drawn thick, with its step numbers.
    ax : Axes, optional
    pos : dict, optional
        Node positions; :func:`structured_layout` by default.
    edge_sets : sequence of (edges, style, legend label)
        Background edges with matplotlib line styles, e.g. the shortest-level edges.
    title : str, optional
    node_labels : dict, optional
        Text for each node (default: the node itself).
    group_label : str or None
        Legend entry of the shaded groups of :func:`shortest_level_groups` (None: no shading).

    Returns
    -------
    Axes

    Examples
    --------
    >>> import networkx as nx
    >>> ax = plot_route_graph(nx.complete_graph([1, 2, 3]), [1, 2, 3], title="K3")
    >>> ax.get_title()
    'K3'
    """
    plt = pyplot()
    nodes = sorted(graph.nodes)
    pos = structured_layout(graph) if pos is None else pos
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 7))
    groups = shortest_level_groups(graph)
    if group_label is not None and len(groups) > 1:
        from matplotlib.patches import Circle

        for gi, group in enumerate(groups):
            centre = np.mean([pos[v] for v in group], axis=0)
            radius = max(np.linalg.norm(pos[v] - centre) for v in group) + 0.17
            ax.add_patch(
                Circle(
                    centre,
                    radius,
                    fc="0.93",
                    ec="0.7",
                    lw=0.8,
                    zorder=0,
                    label=group_label if gi == 0 else None,
                )
            )
    for edges, style, label in edge_sets:
        first = True
        for u, v in edges:
            ax.plot(*np.stack([pos[u], pos[v]]).T, **style, label=label if first else None)
            first = False
    for k, (u, v) in enumerate(zip(route[:-1], route[1:], strict=True)):
        p, q = pos[u], pos[v]
        ax.annotate(
            "",
            xy=q,
            xytext=p,
            arrowprops={
                "arrowstyle": "-|>",
                "color": "tab:red",
                "lw": 2.2,
                "shrinkA": 13,
                "shrinkB": 13,
            },
        )
        mid = p + 0.42 * (q - p)  # off-centre, so labels of crossing steps do not stack
        ax.text(
            *mid,
            str(k + 1),
            color="tab:red",
            fontsize=8,
            ha="center",
            va="center",
            bbox={"boxstyle": "round,pad=0.15", "fc": "w", "ec": "none", "alpha": 0.85},
        )
    ax.plot([], [], color="tab:red", lw=2.2, label="route (step numbers)")
    xy = np.array([pos[v] for v in nodes])
    colours = ["gold" if v == route[0] else "lightsteelblue" for v in nodes]
    ax.scatter(xy[:, 0], xy[:, 1], s=640, c=colours, edgecolors="k", zorder=3)
    for v in nodes:
        text = node_labels.get(v, str(v)) if node_labels else str(v)
        ax.text(*pos[v], text, ha="center", va="center", fontsize=8, zorder=4)
    ax.set_aspect("equal")
    lo, hi = xy.min(axis=0) - 0.3, xy.max(axis=0) + 0.3
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():
        spine.set_visible(False)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), fontsize=8, ncol=2, frameon=False)
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax

"""The scaling figure: log-log panels from the ``scaling`` dict the cases fill in.

Top: solve time against orientations (polytopes), listing time against routes, interpolation
time against samples. Bottom: the large sets of :mod:`bench.case_scale`, wall time and peak
memory against orientations, with the slopes of least-squares lines through the logarithms.

``python -m bench.plot_scaling OUT.png BENCH.json [MORE.json ...]`` draws the figure again from
benchmark results (later files' ``scaling`` entries replace earlier ones), so that one case run
alone (``python -m bench --only scale --out DIR``) updates its panels without the others.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

__all__ = ["fitted_slope", "main", "plot_scaling"]


def _line(ax, x, y, label, **kw):
    pts = [(a, b) for a, b in zip(x, y, strict=True) if a is not None and b is not None and b > 0]
    if pts:
        xs, ys = zip(*pts, strict=True)
        ax.plot(xs, ys, marker="o", label=label, **kw)
    return bool(pts)


def fitted_slope(x, y) -> float | None:
    """Slope of the least-squares line through ``(log x, log y)`` (None below two points).

    Examples
    --------
    >>> round(fitted_slope([1e3, 1e4, 1e5], [2.0, 20.0, 200.0]), 6)
    1.0
    >>> fitted_slope([8000], [3.5]) is None
    True
    """
    pts = [(math.log(a), math.log(b)) for a, b in zip(x, y, strict=True) if a > 0 and b > 0]
    if len({a for a, _ in pts}) < 2:
        return None
    mx = sum(a for a, _ in pts) / len(pts)
    my = sum(b for _, b in pts) / len(pts)
    sxx = sum((a - mx) ** 2 for a, _ in pts)
    return sum((a - mx) * (b - my) for a, b in pts) / sxx


def _sloped(ax, x, y, label, **kw) -> bool:
    slope = fitted_slope(x, y)
    return _line(ax, x, y, label + ("" if slope is None else f" (slope {slope:.2f})"), **kw)


def _scale_panels(ax_t, ax_m, s: dict) -> tuple[bool, bool]:
    """Wall time (and the limits asked) and peak memory of the large-set rows."""
    x = s.get("orientations", [])
    drew_t = _sloped(ax_t, x, s.get("seconds", []), "routesearch solve, wall time")
    drew_t |= _sloped(ax_t, x, s.get("limit_s", []), "its --time-limit", linestyle="--")
    ax_t.set_title("Large sets: wall time (random and Hopf grids)")
    ax_t.set_xlabel("orientations")
    ax_t.set_ylabel("wall time [s]")
    drew_m = _sloped(ax_m, x, s.get("peak_mib", []), "routesearch solve, peak RSS")
    ax_m.set_title("Large sets: peak memory of the solve")
    ax_m.set_xlabel("orientations")
    ax_m.set_ylabel("peak resident memory [MiB]")
    return drew_t, drew_m


def plot_scaling(scaling: dict, path: str | Path) -> Path:
    """Solve time vs orientations, listing time vs routes, interpolation time vs samples; the
    large sets' wall time and peak memory vs orientations."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    from routesearch.io.outputs import atomic_output

    fig = plt.figure(figsize=(15, 11.2), constrained_layout=True)
    grid = fig.add_gridspec(2, 6)
    axes = [fig.add_subplot(grid[0, 2 * k : 2 * k + 2]) for k in range(3)]
    axes += [fig.add_subplot(grid[1, 1:3]), fig.add_subplot(grid[1, 3:5])]

    ax = axes[0]
    s = scaling.get("solve", {})
    x = s.get("orientations", [])
    drew = _line(ax, x, s.get("routesearch_s", []), "routesearch shortest_route (proved)")
    drew |= _line(
        ax, x, s.get("cpsat_complete_s", []), "CP-SAT complete graph (time-limited)", linestyle="--"
    )
    drew |= _line(ax, x, s.get("routing_s", []), "OR-Tools routing (heuristic)", linestyle=":")
    for xi, yi, ok in zip(
        x, s.get("cpsat_complete_s", []), s.get("cpsat_proved", []), strict=False
    ):
        if not ok:
            ax.annotate(
                "time limit,\nno proof",
                (xi, yi),
                textcoords="offset points",
                xytext=(-58, -22),
                fontsize=8,
            )
    ax.set_title("Shortest route, quotient metric, free ends")
    ax.set_xlabel("orientations (16-cell, tesseract, 24-cell, 600-cell, 120-cell)")
    ax.set_ylabel("wall time [s]")

    ax2 = axes[1]
    s2 = scaling.get("listing", {})
    drew2 = _line(
        ax2,
        s2.get("routes", []),
        s2.get("routesearch_s", []),
        "routesearch write_optimal_routes (--limit N)",
    )
    for key, label, style in (
        ("networkx", "networkx.all_simple_paths (checkpoints of its timed run)", "--"),
        ("cpsat", "CP-SAT enumerate_all_solutions (checkpoints)", ":"),
    ):
        b = s2.get(key)
        if b:
            drew2 |= _line(ax2, b["routes"], b["seconds"], label, linestyle=style)
    ax2.set_title("Listing optimal 24-cell quotient routes to disk")
    ax2.set_xlabel("routes listed")
    ax2.set_ylabel("wall time [s]")

    ax3 = axes[2]
    s3 = scaling.get("interpolation", {})
    drew3 = _line(ax3, s3.get("samples", []), s3.get("routesearch_s", []), "routesearch q(t), R(t)")
    drew3 |= _line(
        ax3,
        s3.get("samples", []),
        s3.get("scipy_s", []),
        "scipy Slerp + quintic warp",
        linestyle="--",
    )
    ax3.set_title("Interpolation along the paper's route")
    ax3.set_xlabel("samples")
    ax3.set_ylabel("wall time [s]")

    drew4, drew5 = _scale_panels(axes[3], axes[4], scaling.get("scale", {}))

    for a, d in ((ax, drew), (ax2, drew2), (ax3, drew3), (axes[3], drew4), (axes[4], drew5)):
        if d:
            a.set_xscale("log")
            a.set_yscale("log")
            # Below the panel, so it never covers a line.
            a.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
        else:
            a.text(
                0.5,
                0.5,
                "no data (case did not run)",
                ha="center",
                va="center",
                transform=a.transAxes,
            )
        a.grid(True, which="both", alpha=0.3)
    if drew and x:
        # set after set_xscale, which would reset them: one tick per polytope
        ax.set_xticks(x, [str(n) for n in x])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    fig.suptitle(
        "How the cost grows (medians on this machine; solid: routesearch, dashed and dotted: "
        "baselines)"
    )
    with atomic_output(path, "wb", force=True) as fh:
        fig.savefig(fh, format="png", dpi=200, metadata={"Software": None})
    plt.close(fig)
    return Path(path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="draw the scaling figure from benchmark results")
    ap.add_argument("out", help="the PNG to write (replaced)")
    ap.add_argument("results", nargs="+", help="benchmarks.json files; later ones win")
    args = ap.parse_args(argv)
    scaling: dict = {}
    for name in args.results:
        scaling.update(json.loads(Path(name).read_text(encoding="utf-8")).get("scaling", {}))
    print(plot_scaling(scaling, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The scaling figure: three log-log panels from the ``scaling`` dict the cases fill in."""

from __future__ import annotations

from pathlib import Path

__all__ = ["plot_scaling"]


def _line(ax, x, y, label, **kw):
    pts = [(a, b) for a, b in zip(x, y, strict=True) if a is not None and b is not None and b > 0]
    if pts:
        xs, ys = zip(*pts, strict=True)
        ax.plot(xs, ys, marker="o", label=label, **kw)
    return bool(pts)


def plot_scaling(scaling: dict, path: str | Path) -> Path:
    """Solve time vs orientations, listing time vs routes, interpolation time vs samples."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    from routesearch.io.outputs import atomic_output

    fig, axes = plt.subplots(1, 3, figsize=(15, 5.6), constrained_layout=True)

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

    for a, d in ((ax, drew), (ax2, drew2), (ax3, drew3)):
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

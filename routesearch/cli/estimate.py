"""``routesearch estimate``: estimate the number of optimal routes."""

from __future__ import annotations

import argparse

from routesearch.cli.common import (
    add_variant_options,
    confidence_level,
    describe_variant,
    orientation_source,
    positive_int,
    print_json,
    route_variant,
    seed_arg,
)

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch estimate``; return the exit status."""
    from routesearch.search.estimate import estimate_route_count

    s = orientation_source(args)
    kw = route_variant(args)
    r = estimate_route_count(
        s,
        args.metric,
        samples=args.samples,
        seed=args.seed,
        proposal=args.proposal,
        beta=args.beta,
        confidence=args.confidence,
        **kw,
    )
    d = r.to_dict()
    if args.compare_exact:
        from routesearch.search.counting import count_optimal_routes

        c = count_optimal_routes(s, args.metric, **kw)
        d["exact_count"] = c.count
        d["exact_all_smallest"] = c.all_smallest
        d["exact_inside_ci"] = bool(r.ci_low <= c.count <= r.ci_high) if c.all_smallest else None
    if args.json:
        print_json(d)
        return 0
    print(f"{describe_variant(kw)}: {r.summary()}")
    print(
        f"  {r.samples:,} probes, seed {r.seed}, proposal {r.proposal} (beta {r.beta:g}), "
        f"{r.seconds:.3g} s; counts {r.counts}"
    )
    if "exact_count" in d:
        inside = d["exact_inside_ci"]
        print(
            f"  exact count {d['exact_count']:,}"
            + ("" if inside is None else f" ({'inside' if inside else 'OUTSIDE'} the interval)")
            + ("" if d["exact_all_smallest"] else " (optimum not all-smallest: estimator n/a)")
        )
    return 0


def register(sub) -> None:
    """Add the ``estimate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "estimate",
        help="estimate the number of optimal routes where counting cannot reach",
        description="Unbiased estimate (sequential importance sampling with dead-end pruning "
        "and a degree proposal) of the number of directed routes whose every step has the "
        "smallest distance: the optimal routes whenever one exists (a completed probe proves "
        "it). Normal confidence interval from the sample variance; the weights are "
        "heavy-tailed, so read it with the effective sample size.",
    )
    add_variant_options(p)
    p.add_argument(
        "--samples",
        "-n",
        type=positive_int,
        default=10_000,
        metavar="N",
        help="probes (sample budget, default 10000)",
    )
    p.add_argument("--seed", type=seed_arg, default=0, help="random seed (default: 0)")
    p.add_argument("--proposal", choices=("degree", "uniform"), default="degree")
    p.add_argument("--beta", type=float, default=1.0, help="degree proposal exponent (default: 1)")
    p.add_argument("--confidence", type=confidence_level, default=0.95, metavar="C")
    p.add_argument(
        "--compare-exact", action="store_true", help="also count exactly (small sets only)"
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)

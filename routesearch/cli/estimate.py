"""``routesearch estimate``: estimate the number of optimal routes.

Budget and parallelism::

    routesearch estimate -p 600-cell --samples 100000 --workers 2
    routesearch estimate -p 120-cell --time-limit 600 --workers 2
    routesearch estimate -p 600-cell --samples 100000 --scheduler            # local Dask cluster
    routesearch estimate -p 600-cell --samples 100000 --scheduler tcp://host:8786

For a given ``--seed`` and ``--samples`` the estimate is the same with any ``--workers`` and on
any scheduler (the batches are seeded by their index).
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from routesearch.cli.inputs import describe_variant, problem_from_args, route_variant
from routesearch.cli.options import add_variant_options, positive_int, seed_arg
from routesearch.cli.output import print_json, time_left
from routesearch.errors import InvalidInputError

__all__ = ["options_from_args", "register", "run"]


def options_from_args(args: argparse.Namespace):
    """The :class:`~routesearch.search.estimate.EstimateOptions` of the options given.

    Validated as given, then with the time limit counted from the process's start, as for solve
    (start-up and set-up inside it).
    """
    from routesearch.search.estimate import EstimateOptions

    if args.no_symmetry and args.method == "smc":
        raise InvalidInputError(
            "--no-symmetry applies to --method auto or frontier; --method smc does not use symmetry"
        )
    options = EstimateOptions(
        method=args.method, samples=args.samples, time_limit=args.time_limit,
        population=args.population, seed=args.seed, confidence=args.confidence,
        workers=args.workers, scheduler=args.scheduler, use_symmetry=not args.no_symmetry,
        progress=not args.quiet and not args.json, beta=args.beta,
    )  # fmt: skip
    if options.time_limit is None:
        return options
    return replace(options, time_limit=time_left(args, options.time_limit, "the estimate"))


def _exact_check(problem, r) -> dict:
    from routesearch.search.counting import count_optimal_routes

    c = count_optimal_routes(problem)
    inside = bool(r.ci_low <= c.count <= r.ci_high) if c.all_smallest else None
    return {"exact_count": c.count, "exact_all_smallest": c.all_smallest, "exact_inside_ci": inside}


def _how(r) -> str:
    """The second line of the text output: how the figure was made."""
    if r.proved_zero:
        return f"  proved without sampling, {r.seconds:.3g} s; counts {r.counts}"
    if r.exact:
        return (
            f"  one frontier run in this process, nothing thinned, {r.seconds:.3g} s; counts "
            f"{r.counts}"
        )
    where = f"Dask ({r.scheduler})" if r.scheduler else f"{r.workers} process(es)"
    return (
        f"  {r.samples:,} {r.unit} in {r.batches} batches, seed {r.seed}, {where}, "
        f"{r.seconds:.3g} s ({r.samples_per_second:,.0f} {r.unit}/s); method: {r.method}; "
        f"counts {r.counts}"
    )


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch estimate``; return the exit status."""
    from routesearch.search.estimate import estimate_route_count

    problem = problem_from_args(args)
    options = options_from_args(args)
    if args.compare_exact:  # refuse a set too large to count before estimating, not after
        from routesearch.search.tables import check_countable

        check_countable(problem)
    r = estimate_route_count(problem, options)
    d = r.to_dict()
    if args.compare_exact:
        d.update(_exact_check(problem, r))
    if args.json:
        print_json(d)
        return 0
    print(f"{describe_variant(route_variant(args))}: {r.summary()}")
    print(_how(r))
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
        description="Unbiased estimate of the number of directed routes whose every step has "
        "the smallest distance (the optimal routes whenever one exists; a completed route "
        "proves it), in independent batches with a Student t interval over them. Methods: "
        "frontier (frontier dynamic programming thinned to --population states per step; "
        "exact, and said so, when nothing had to be thinned), smc (sequential Monte Carlo "
        "over growing routes with pruning and adaptive resampling). Default auto: frontier "
        "on graphs of smallest steps with at most 6 neighbours per orientation (the "
        "120-cell), smc on denser ones (the 600-cell).",
    )
    add_variant_options(p)
    p.add_argument(
        "--method",
        choices=("auto", "smc", "frontier"),
        default="auto",
        help="auto (default: frontier up to 6 neighbours per orientation, else smc), "
        "frontier or smc",
    )
    p.add_argument(
        "--samples",
        "-n",
        type=positive_int,
        default=None,
        metavar="N",
        help="particles over all batches (default 20000 without --time-limit; frontier: "
        "batches x states)",
    )
    p.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="S",
        help="sample until S seconds of wall clock have passed (with --samples: whichever "
        "comes first)",
    )
    p.add_argument(
        "--population",
        type=positive_int,
        default=None,
        metavar="P",
        help="particles per batch (default min(1000, samples/20)); frontier: states kept per "
        "step (default min(2000, samples/20))",
    )
    p.add_argument(
        "--workers",
        type=positive_int,
        default=None,
        metavar="K",
        help="processes, 1..256 (default: the cores this process may use, once the run proves "
        "long enough to pay for them; the estimate is the same for any number)",
    )
    p.add_argument(
        "--scheduler",
        nargs="?",
        const="local",
        default=None,
        metavar="ADDRESS",
        help="run on a Dask cluster: a scheduler address, or no value / 'local' for a local "
        "cluster of --workers processes (needs the 'distributed' extra)",
    )
    p.add_argument(
        "--no-symmetry",
        action="store_true",
        help="frontier: do not try fixing the ends on a graph shown vertex-transitive (by "
        "default both ways race briefly and the steadier one runs; the output says which)",
    )
    p.add_argument("--seed", type=seed_arg, default=0, help="random seed (default: 0)")
    p.add_argument("--beta", type=float, default=1.0, help="degree proposal exponent (default: 1)")
    p.add_argument("--confidence", type=float, default=0.95, metavar="C")
    p.add_argument(
        "--compare-exact", action="store_true", help="also count exactly (small sets only)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)

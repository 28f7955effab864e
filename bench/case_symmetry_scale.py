"""Big sets under a crystal symmetry: ``routesearch solve --symmetry 432`` above the table limit.

Above 10,000 orientations the misorientation table (n x n) is not built: the exact solver takes
its arcs from the quaternions as it goes (one product and 24 dots a pair), its neighbour lists
and the bound's radius queries from a k-d tree over the 48 signed equivalents of every
orientation. Each row runs the command line in a child (wall clock from process start, the
child's own peak RSS, as :mod:`bench.case_scale` measures) under 432 and, beside it, the same
set without symmetry under the same limit, in one run: the ratios say what the symmetry costs
(time, memory) and the gaps what it proves. The machine is shared: read the ratios.

``run(ctx)`` gives the default row (random 12,000 under a 10-s limit);
``python -m bench.case_symmetry_scale --long`` adds random 50,000 (300 s) and 100,000 (600 s).
"""

from __future__ import annotations

import argparse
import sys

from bench.case_scale import cli_side, measure_cli, result_line
from bench.harness import row

__all__ = ["DEFAULT_ROWS", "GROUP", "LONG_ROWS", "main", "run"]

#: (grid, time limit in s) of the default rows and of the long ones.
DEFAULT_ROWS = [("random:12000:1", 10)]
LONG_ROWS = [("random:50000:1", 300), ("random:100000:1", 600)]
GROUP = "432"


def _side(grid: str, limit: float, r: dict, symmetric: bool) -> dict:
    sym = f" --symmetry {GROUP}" if symmetric else ""
    name = f"routesearch solve --grid {grid}{sym} --time-limit {limit}"
    return cli_side(name, f"routesearch, {GROUP if symmetric else 'no symmetry'}", limit, r)


def measure(grid: str, limit: float) -> tuple[dict, dict]:
    """The symmetric run and the plain one of ``grid`` under ``limit``."""
    return measure_cli(grid, limit, ("--symmetry", GROUP)), measure_cli(grid, limit)


def rows_for(sets) -> list[dict]:
    rows = []
    for grid, limit in sets:
        sym, plain = measure(grid, limit)
        note = (
            f"memory {sym['peak_mib'] / plain['peak_mib']:.2f}x the plain run's; "
            f"proved gap {100 * sym['gap']:.3f}% under {GROUP}, {100 * plain['gap']:.3f}% without"
        )
        rows.append(
            row(
                "symmetry at scale",
                f"shortest open route, {grid} under {GROUP} (misorientations, no table)",
                _side(grid, limit, sym, True),
                _side(grid, limit, plain, False),
                note=note,
            )
        )
    return rows


def run(ctx) -> list[dict]:
    return rows_for(DEFAULT_ROWS + (LONG_ROWS if ctx.long else []))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", action="store_true", help="the big rows too")
    args = ap.parse_args(argv)
    for grid, limit in DEFAULT_ROWS + (LONG_ROWS if args.long else []):
        for what, r in zip((GROUP, "none"), measure(grid, limit), strict=True):
            print(f"{grid:18s} symmetry {what:4s} limit {limit:6g} s: {result_line(r)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""What a command works on, read from its options once: the orientation set and the problem.

:func:`problem_from_args` builds the :class:`~routesearch.search.problem.RouteProblem` of the
options given (the set, the metric, ``--start``, ``--end``, ``--closed``); every search command
builds it here, once.
"""

from __future__ import annotations

from routesearch.cli.output import note
from routesearch.errors import InvalidInputError

__all__ = [
    "describe_variant",
    "orientation_file_given",
    "orientation_source",
    "problem_from_args",
    "route_variant",
]


def _orientation_file(args) -> tuple[str, str | None, str] | None:
    """(form, Euler sequence, path) of the orientation file option given, if any."""
    given = [
        (form, value)
        for form, value in (
            ("quaternions", getattr(args, "quaternions", None)),
            ("matrices", getattr(args, "matrices", None)),
            ("euler", getattr(args, "euler", None)),
        )
        if value is not None
    ]
    if len(given) > 1:
        raise InvalidInputError("give one of --quaternions, --matrices and --euler, not several")
    if not given:
        for flag in ("scalar_last", "degrees", "normalize"):
            if getattr(args, flag, False):
                raise InvalidInputError(
                    f"--{flag.replace('_', '-')} applies to an orientation file "
                    "(--quaternions, --matrices or --euler); none was given"
                )
        return None
    form, value = given[0]
    seq, path = (value[0], value[1]) if form == "euler" else (None, value)
    wrong = {"scalar_last": form != "quaternions", "degrees": form != "euler"}
    wrong["normalize"] = form == "euler"
    for flag, bad in wrong.items():
        if bad and getattr(args, flag, False):
            raise InvalidInputError(f"--{flag.replace('_', '-')} does not apply to --{form}")
    return form, seq, path


def orientation_source(args):
    """The OrientationSet of the orientation file given, else of --polytope (or its default)."""
    from routesearch.core.orientations import orientation_set

    chosen = _orientation_file(args)
    grid = getattr(args, "grid", None)
    if grid is not None:
        if chosen is not None or getattr(args, "polytope", None):
            raise InvalidInputError(
                "--grid and --polytope or an orientation file both given; choose one"
            )
        from routesearch.core.grids import grid_set

        try:
            return grid_set(grid)
        except InvalidInputError as exc:
            if repr(grid) in str(exc):  # the message names the spec already
                raise
            raise InvalidInputError(f"--grid {grid}: {exc}") from exc
    if chosen is None:
        name = getattr(args, "polytope", None) or getattr(args, "default_polytope", "24-cell")
        return orientation_set(name)
    if getattr(args, "polytope", None):
        raise InvalidInputError(
            "--polytope and an orientation file both given; choose one (the file's orientations "
            "replace the polytope)"
        )
    from routesearch.io.orientation_files import load_orientation_set

    form, seq, path = chosen
    s = load_orientation_set(
        path,
        form=form,
        seq=seq,
        degrees=args.degrees,
        scalar_last=args.scalar_last,
        normalize=args.normalize,
    )
    if args.normalize:
        note(f"routesearch: note: {s.source}")
    return s


def orientation_file_given(args) -> str | None:
    """The path of the orientation file option given (for messages), else None."""
    chosen = _orientation_file(args)
    return None if chosen is None else chosen[2]


def problem_from_args(args):
    """The :class:`~routesearch.search.problem.RouteProblem` of the options given."""
    from routesearch.search.problem import RouteProblem

    return RouteProblem(orientation_source(args), metric=args.metric, **route_variant(args))


def route_variant(args) -> dict:
    return {"start": args.start, "end": args.end, "closed": bool(args.closed)}


def describe_variant(kw: dict) -> str:
    if kw["closed"]:
        return f"closed tours from label {kw['start'] or 1}"
    if kw["start"] and kw["end"]:
        return f"from label {kw['start']} to label {kw['end']}"
    if kw["start"]:
        return f"from label {kw['start']}"
    if kw["end"]:
        return f"ending at label {kw['end']}"
    return "free ends"

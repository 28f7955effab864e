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
    "motion_route",
    "orientation_input",
    "route_symmetry",
    "orientation_source",
    "problem_from_args",
    "symmetry_of",
    "route_variant",
]


_FILE_FLAGS = ("scalar_first", "scalar_last", "degrees", "normalize", "passive", "select")


def _orientation_file(args) -> tuple[str, str | None, str] | None:
    """(form, Euler sequence, path) of the orientation file option given, if any."""
    given = [
        (form, value)
        for form, value in (
            ("quaternions", getattr(args, "quaternions", None)),
            ("matrices", getattr(args, "matrices", None)),
            ("euler", getattr(args, "euler", None)),
            ("ebsd", getattr(args, "ebsd", None)),
        )
        if value is not None
    ]
    if len(given) > 1:
        raise InvalidInputError(
            "give one of --quaternions, --matrices, --euler and --ebsd, not several"
        )
    if not given:
        for flag in _FILE_FLAGS:
            if getattr(args, flag, None):
                raise InvalidInputError(
                    f"--{flag.replace('_', '-')} applies to an orientation file "
                    "(--quaternions, --matrices, --euler or --ebsd); none was given"
                )
        return None
    form, value = given[0]
    seq, path = (value[0], value[1]) if form == "euler" else (None, value)
    return form, seq, path


def orientation_input(args):
    """The OrientationSet of the options, and the file's own statements (None for a built-in
    set): an :class:`~routesearch.io.orientation_files.OrientationRows`."""
    from routesearch.core.orientations import orientation_set

    chosen = _orientation_file(args)
    grid = getattr(args, "grid", None)
    if grid is not None:
        if chosen is not None or getattr(args, "polytope", None):
            raise InvalidInputError(
                "--grid and --polytope or an orientation file both given; choose one"
            )
        from routesearch.core.grids import grid_set

        return grid_set(grid), None
    if chosen is None:
        name = getattr(args, "polytope", None) or getattr(args, "default_polytope", "24-cell")
        return orientation_set(name), None
    if getattr(args, "polytope", None):
        raise InvalidInputError(
            "--polytope and an orientation file both given; choose one (the file's orientations "
            "replace the polytope)"
        )
    from routesearch.io.orientation_files import read_orientation_file

    form, seq, path = chosen
    read = read_orientation_file(
        path,
        form=form,
        seq=seq,
        **{f: getattr(args, f, None) or False for f in _FILE_FLAGS[:5]},
        select=getattr(args, "select", None),
    )
    if read.rows.note:
        from routesearch.cli.parser import cli_spelling

        note(f"routesearch: note: {read.described(cli_spelling)}")
    return read.orientations, read.rows


def orientation_source(args):
    """The OrientationSet of the orientation file given, else of --grid or --polytope."""
    return orientation_input(args)[0]


def orientation_file_given(args) -> str | None:
    """The path of the orientation file option given (for messages), else None."""
    chosen = _orientation_file(args)
    return None if chosen is None else chosen[2]


def symmetry_of(args, rows) -> str | None:
    """``--symmetry``, else the point group the file states (an EBSD phase's, said in a note).

    The phase's group is the crystal's, a symmetry of the body: on the world side it would
    make other orientations one, so ``--symmetry-side world`` needs its own ``--symmetry``;
    a group given on the body side must be one of the crystal's (a subgroup of its rotations).
    """
    given = getattr(args, "symmetry", None)
    if rows is None or rows.symmetry is None:
        return given
    from routesearch.core.point_groups import point_group

    proper = point_group(rows.symmetry).name
    side = _side(args)
    if given is None and side == "world":
        raise InvalidInputError(
            f"the EBSD phase's point group {rows.symmetry} is the crystal's, a symmetry of the "
            "body; --symmetry-side world needs --symmetry GROUP of the surroundings",
            param="symmetry_side",
        )
    if given is not None:
        if side == "body" and not _within(point_group(given), point_group(proper)):
            raise InvalidInputError(
                f"{point_group(given).name} is not a subgroup of the EBSD phase's point group "
                f"{rows.symmetry} (rotations {proper}); give {proper}, a subgroup of it, or 1",
                param="symmetry",
            )
        return given
    note(
        f"routesearch: note: symmetry {rows.symmetry} (its rotations: {proper}, "
        f"{side} side) from the EBSD phase; --symmetry 1 routes without it"
    )
    return rows.symmetry


def _side(args) -> str:
    """``--symmetry-side``, body unless given."""
    return getattr(args, "symmetry_side", None) or "body"


def _side_alone(args) -> InvalidInputError:
    return InvalidInputError(
        "a side without a group changes nothing; give --symmetry GROUP with it (or drop it)",
        param="symmetry_side",
    )


def _within(sub, group) -> bool:
    """Whether every rotation of the point group ``sub`` is one of ``group``'s (up to sign)."""
    import numpy as np

    overlap = np.abs(sub.quaternions @ group.quaternions.T).max(axis=1)
    return bool(np.all(overlap > 1.0 - 1e-9))


def problem_from_args(args):
    """The :class:`~routesearch.search.problem.RouteProblem` of the options given."""
    from routesearch.search.problem import RouteProblem

    oset, rows = orientation_input(args)
    # outputs are written in the input's convention (route files, samples)
    args.input_passive = bool(rows is not None and rows.passive)
    symmetry = symmetry_of(args, rows)
    if symmetry is None and getattr(args, "symmetry_side", None) is not None:
        raise _side_alone(args)
    return RouteProblem(
        oset,
        metric=args.metric,
        symmetry=symmetry,
        symmetry_side=_side(args),
        **route_variant(args),
    )


def route_symmetry(args, route):
    """``route`` under ``--symmetry``/``--symmetry-side``: the file's own record, or the group
    given for a route that records none; a group contradicting the file's is refused."""
    from dataclasses import replace

    from routesearch.core.point_groups import point_group

    given = getattr(args, "symmetry", None)
    stated = getattr(args, "symmetry_side", None)
    if given is None:
        if stated is None:
            return route
        if route.symmetry is None:
            raise _side_alone(args)
        given = route.symmetry  # the side alone is checked against the file's record
    group = point_group(given).name
    side = _side(args)
    if route.symmetry is None:
        if group == "1":
            return route
        note(
            f"routesearch: note: the route file records no symmetry; its nodes are taken under "
            f"{group} ({side} side), each step to the nearest equivalent"
        )
        return replace(route, symmetry=group, symmetry_side=side)
    if (group, side) != (point_group(route.symmetry).name, route.symmetry_side):
        raise InvalidInputError(
            f"the route file records symmetry {route.symmetry} ({route.symmetry_side} side); "
            f"{group} ({side} side) contradicts it (drop --symmetry and --symmetry-side to use "
            "the file's)",
            param="symmetry" if getattr(args, "symmetry", None) else "symmetry_side",
        )
    return route


def motion_route(args, route):
    """The route a motion command moves along: through the equivalents under the route's
    symmetry (or ``--symmetry``), each step the shortest."""
    return route_symmetry(args, route).motion_route()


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

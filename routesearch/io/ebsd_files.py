"""EBSD maps (``.ang``, ``.ctf``) read through orix, the field's maintained reader.

orix (the optional ``[texture]`` extra) reads the map into a ``CrystalMap``: one passive
orientation per pixel (it maps sample to crystal coordinates), a phase per pixel, and each
phase's point group. Here the pixels are filtered, the orientations turned active (the conjugate:
body = crystal, world = sample) and the phase's point group offered as the default symmetry.

Selecting pixels (``select``, comma-separated steps applied in order)
    ``phase:NAME`` or ``phase:ID``
        Keep one phase (by its name in the file or its orix phase id).
    ``every:K``
        Keep every K-th remaining pixel (a regular subsample).
    ``first:N``
        Keep the first N remaining pixels.
    ``random:N:SEED``
        Keep N remaining pixels drawn without replacement by ``numpy.random.default_rng(SEED)``,
        in map order.

Pixels orix marks as not indexed are always dropped (the note says how many). A map holds
10⁵-10⁶ pixels and neighbouring pixels of one grain differ by fractions of a degree: to route
through grains, reduce the map to grain mean orientations first (MTEX ``calcGrains``, or any
segmentation that writes one row per grain) and pass those as a quaternion or Euler file.

Examples
--------
>>> parse_select("phase:ferrite,random:100:7")
[('phase', 'ferrite'), ('random', (100, 7))]
"""

from __future__ import annotations

import contextlib
import io
import os
import warnings

import numpy as np

from routesearch.errors import RouteFileError, mention, shown

__all__ = ["EBSD_SUFFIXES", "EbsdOrientations", "parse_select", "read_ebsd"]

#: File suffixes read as EBSD maps.
EBSD_SUFFIXES = (".ang", ".ctf")
#: Largest EBSD file read (a 10⁶-pixel .ang is about 90 MB).
MAX_EBSD_BYTES = 1 << 30

_SELECT_FORMS = "phase:NAME|ID, every:K, first:N or random:N:SEED, comma-separated"


def _count(text: str, what: str, spec: str, *, low: int = 1) -> int:
    try:
        value = int(text) if text.isascii() and len(text) <= 12 else low - 1
    except ValueError:
        value = low - 1
    if not low <= value <= 2**32 - 1:
        raise RouteFileError(
            f"{shown(spec[:40])}: {what} must be an integer in {low}..{2**32 - 1}, got "
            f"{shown(text[:20])}",
            param="select",
        )
    return value


def parse_select(spec: str) -> list[tuple[str, object]]:
    """The steps of a ``select`` string (see the module docstring)."""
    steps: list[tuple[str, object]] = []
    for part in str(spec).split(","):
        kind, _, rest = part.strip().partition(":")
        if kind == "phase" and rest:
            steps.append(("phase", rest))
        elif kind in ("every", "first") and rest:
            steps.append((kind, _count(rest, "K" if kind == "every" else "N", spec)))
        elif kind == "random" and rest.count(":") == 1:
            n, seed = rest.split(":")
            steps.append(("random", (_count(n, "N", spec), _count(seed, "SEED", spec, low=0))))
        else:
            raise RouteFileError(
                f"{shown(str(spec)[:40])} not understood; accepted: {_SELECT_FORMS}", param="select"
            )
    return steps


class EbsdOrientations:
    """Active quaternions ``(w, x, y, z)`` of the kept pixels, their names and the phase.

    Attributes
    ----------
    quaternions : ndarray, shape (n, 4)
    where : list of str
        ``"pixel 17"`` (0-based index in the map, as orix numbers it).
    point_group : str
        The kept phase's point group as orix names it (``"m-3m"``, ``"6/mmm"``, ...).
    phase : str
        The kept phase's name.
    note : str
        What was dropped and kept.
    """

    def __init__(self, quaternions, where, point_group, phase, note):
        self.quaternions = quaternions
        self.where = where
        self.point_group = point_group
        self.phase = phase
        self.note = note


def _load_map(path: str, name: str):
    try:
        from orix import io as orix_io
    except ImportError:
        raise RouteFileError(
            f"{name} is an EBSD map; reading it needs orix (pip install 'routesearch[texture]')"
        ) from None
    try:
        st = os.stat(path)
    except OSError as exc:
        raise RouteFileError(f"cannot read {name}: {exc.strerror or exc}") from None
    import stat

    if not stat.S_ISREG(st.st_mode):
        raise RouteFileError(f"{name} is not a regular file")
    if st.st_size > MAX_EBSD_BYTES:
        raise RouteFileError(f"{name} holds {st.st_size:,} bytes; at most {MAX_EBSD_BYTES:,}")
    # orix prints progress ("autogenerating phase names...") on stdout and warns on stderr:
    # neither may reach this tool's own output
    sink = io.StringIO()
    try:
        with (
            contextlib.redirect_stdout(sink),
            contextlib.redirect_stderr(sink),
            warnings.catch_warnings(),
        ):
            warnings.simplefilter("ignore")
            return orix_io.load(path)
    except Exception as exc:  # noqa: BLE001 - orix raises anything on a malformed map
        text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise RouteFileError(f"orix could not read the EBSD map {name}: {text[:120]}") from None


def _phase_ids(xmap, wanted: str, name: str) -> int:
    phases = {int(i): p for i, p in xmap.phases if int(i) >= 0}
    for i, p in phases.items():
        if wanted in (p.name, str(i)):
            return i
    listed = ", ".join(f"{i} ({p.name})" for i, p in phases.items())
    raise RouteFileError(f"{name}: no phase {shown(wanted)}; the map's phases: {listed}")


def _apply(steps, keep: np.ndarray, xmap, name: str) -> np.ndarray:
    for kind, arg in steps:
        if kind == "phase":
            keep = keep[xmap.phase_id[keep] == _phase_ids(xmap, str(arg), name)]
        elif kind == "every":
            keep = keep[:: int(arg)]
        elif kind == "first":
            keep = keep[: int(arg)]
        else:
            n, seed = arg
            if n < len(keep):
                pick = np.random.default_rng(seed).choice(len(keep), size=n, replace=False)
                keep = keep[np.sort(pick)]
    return keep


def read_ebsd(path: str | os.PathLike, *, select: str | None = None) -> EbsdOrientations:
    """The active orientations of an EBSD map's indexed pixels, filtered by ``select``.

    Raises
    ------
    RouteFileError
        orix missing or unable to read the file, a bad ``select``, no pixel left, or pixels of
        phases with different point groups left (keep one with ``phase:NAME``).
    """
    name = repr(os.fspath(path))
    steps = parse_select(select) if select else []
    xmap = _load_map(os.fspath(path), name)
    indexed = np.flatnonzero(np.asarray(xmap.phase_id) >= 0)
    dropped = int(xmap.size) - len(indexed)
    keep = _apply(steps, indexed, xmap, name)
    if len(keep) == 0:
        raise RouteFileError(f"{name}: no indexed pixel left after {mention('select', select)}")
    ids = sorted({int(i) for i in np.unique(np.asarray(xmap.phase_id)[keep])})
    phases = dict(xmap.phases)
    groups = {phases[i].point_group.name if phases[i].point_group else None for i in ids}
    if len(groups) > 1:
        listed = ", ".join(f"{phases[i].name} ({phases[i].point_group.name})" for i in ids)
        raise RouteFileError(
            f"{name}: the pixels kept belong to phases of different symmetry ({listed}); keep "
            f"one with {mention('select', 'phase:NAME')}"
        )
    group = groups.pop()
    if group is None:
        raise RouteFileError(f"{name}: orix found no point group for phase {phases[ids[0]].name}")
    g = np.asarray(xmap.rotations.data, dtype=np.float64).reshape(-1, 4)
    q = g[keep].copy()
    q[:, 1:] *= -1.0  # passive (sample -> crystal) to active (crystal -> sample)
    pixel = np.asarray(xmap.id)[keep]
    names = ", ".join(phases[i].name for i in ids)
    note = (
        f"EBSD map: {len(keep):,} of {len(g):,} pixels kept (phase {names}"
        + (f"; {dropped:,} not indexed dropped" if dropped else "")
        + (f"; select {select}" if select else "")
        + ")"
    )
    return EbsdOrientations(q, [f"pixel {int(k)}" for k in pixel], group, names, note)

"""Sample files of a motion: ``.csv``, ``.npz`` or ``.json``, written atomically.

Columns and units are :data:`routesearch.motion.sampling.COLUMNS` and ``UNITS``: times in
seconds, unit quaternions ``(w, x, y, z)``, rotation matrices R (active, body to space), the
angular velocity in the space and in the body frame (rad/s) and the angular acceleration in the
space frame (rad/s²).

``.csv``: one header line (:attr:`~routesearch.motion.sampling.MotionSamples.columns`), then
one row per sample, numbers in Python's shortest round-trip ``repr`` (exact, but text is slow:
about 20 s and 460 MB for 10⁶ rows; ``.npz`` takes about a second), ``node`` and ``at_node`` as
integers (``at_node`` 1 at a node time). ``.npz`` holds arrays ``t`` (N,), ``q`` (N, 4), ``R``
(N, 3, 3), ``omega``, ``omega_body``, ``alpha`` (N, 3), ``jerk`` (N, 3, with a jerk limit),
``node`` (N,), ``at_node`` (N,), ``euler`` (N, 3) with its ``euler_columns`` when asked for,
and ``columns``, plus, given the motion, what it reports about
itself (:func:`motion_meta`): ``node_times``, ``nodes`` (the quaternions the motion passes,
with the signs it uses), ``shortest``, ``mode`` (``rest`` or ``nonstop``), ``law``, the limits,
the duration and its lower bound; ``.json`` holds an object of schema ``routesearch.samples/3``
with the same keys as lists.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from routesearch.errors import InvalidInputError, shown
from routesearch.io.outputs import atomic_output
from routesearch.motion.sampling import NODE_COLUMNS, MotionSamples

__all__ = ["SAMPLES_SCHEMA", "motion_meta", "write_samples"]

SAMPLES_SCHEMA = "routesearch.samples/3"


def motion_meta(motion) -> dict:
    """What a motion says about itself, as numpy values: node times, nodes, signs, mode, law,
    limits, and (under limits) the duration's lower bound and further facts of the motion.

    A motion may provide ``report()`` (a dict of plain values); its entries are added.
    """
    if motion is None:
        return {}
    out = {
        "node_times": np.asarray(motion.times),
        "nodes": np.asarray(motion.nodes),
        "shortest": np.bool_(motion.shortest),
        "mode": np.str_(getattr(motion, "mode", "rest")),
    }
    for key, value in (motion.report() if hasattr(motion, "report") else {}).items():
        out[key] = np.asarray(value) if not isinstance(value, str) else np.str_(value)
    return out


def write_samples(samples: MotionSamples, path, *, motion=None, force: bool = False) -> Path:
    """Write samples to ``.csv``, ``.npz`` or ``.json`` (chosen by suffix), atomically.

    ``motion`` (a :class:`~routesearch.motion.rest.RouteMotion` or
    :class:`~routesearch.motion.nonstop.NonstopMotion`) adds its node times and nodes to
    ``.npz`` and ``.json``. An existing file is replaced only with ``force``.

    Raises
    ------
    InvalidInputError
        Unknown suffix.
    OutputExistsError
        ``path`` exists and ``force`` is false.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from routesearch.motion.rest import RouteMotion
    >>> m = RouteMotion(np.eye(4)[:3], duration=2.0, shortest=True)
    >>> path = write_samples(m.sample(5), pathlib.Path(tempfile.mkdtemp()) / "s.csv", motion=m)
    >>> path.read_text().splitlines()[0].split(",")[:5]
    ['t', 'q_w', 'q_x', 'q_y', 'q_z']
    """
    p = Path(path)
    fmt = p.suffix.lower()
    if fmt not in (".csv", ".npz", ".json"):
        raise InvalidInputError(
            f"{shown(str(p))}: unknown format {shown(p.suffix)}; use .csv, .npz or .json",
            param="path",
        )
    meta = motion_meta(motion)
    arrays = {
        "t": samples.t,
        "q": samples.quaternions,
        "R": samples.matrices,
        "omega": samples.angular_velocity,
        "omega_body": samples.body_angular_velocity,
        "alpha": samples.angular_acceleration,
    }
    for key in ("jerk", "node", "at_node", "euler"):
        if getattr(samples, key) is not None:
            arrays[key] = getattr(samples, key)
    if samples.euler is not None:
        meta["euler_columns"] = np.array(samples.euler_columns)
    columns = samples.columns
    if fmt == ".csv":
        table = samples.table()
        formats = ["%d" if c in NODE_COLUMNS else "%r" for c in columns]
        row = ",".join(formats) + "\n"
        chunk = 50_000
        with atomic_output(p, "w", force=force) as fh:
            fh.write(",".join(columns) + "\n")
            for start in range(0, len(table), chunk):
                block = table[start : start + chunk]
                # %d prints the node columns (floats in the table) as integers
                fh.write((row * len(block)) % tuple(block.ravel().tolist()))
    elif fmt == ".npz":
        with atomic_output(p, "wb", force=force) as fh:
            np.savez(fh, columns=np.array(columns), **arrays, **meta)  # type: ignore[arg-type]
    else:
        obj = {
            "schema": SAMPLES_SCHEMA,
            "quaternion_order": "w, x, y, z",
            "units": {
                "t": "s",
                "q": "1",
                "R": "1",
                "omega": "rad/s, space frame",
                "omega_body": "rad/s, body frame",
                "alpha": "rad/s^2, space frame",
                "jerk": "rad/s^3, space frame",
                "node": "index of the last node passed",
                "at_node": "true at a node time",
                "node_times": "s",
                "euler": "the columns euler_columns: phi1, Phi, phi2 (Bunge, degrees) or "
                "euler1..3 of the sequence asked for",
            },
            "columns": list(columns),
            **{k: v.tolist() for k, v in arrays.items()},
            **{k: v.tolist() for k, v in meta.items()},
        }
        with atomic_output(p, "w", force=force) as fh:
            json.dump(obj, fh)
            fh.write("\n")
    return p

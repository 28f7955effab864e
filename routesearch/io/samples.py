"""Sample files of a motion: ``.csv``, ``.npz`` or ``.json``, written atomically.

Columns and units are :data:`routesearch.motion.sampling.COLUMNS` and ``UNITS``: times in
seconds, unit quaternions ``(w, x, y, z)``, rotation matrices R (active, body to space), the
angular velocity in the space and in the body frame (rad/s) and the angular acceleration in the
space frame (rad/s²).

``.csv``: one header line, then one row per sample, numbers in Python's shortest round-trip
``repr`` (exact, but text is slow: about 20 s and 460 MB for 10⁶ rows; ``.npz`` takes about a
second). ``.npz`` holds arrays ``t`` (N,), ``q`` (N, 4), ``R`` (N, 3, 3), ``omega``,
``omega_body``, ``alpha`` (N, 3) and ``columns``, plus, given the motion, ``node_times``,
``nodes`` (the quaternions the motion passes, with the signs it uses), ``shortest`` and ``mode``
(``rest`` or ``nonstop``); ``.json`` holds an object of schema ``routesearch.samples/2`` with
the same keys as lists.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.io.outputs import atomic_output
from routesearch.motion.sampling import COLUMNS, MotionSamples

__all__ = ["SAMPLES_SCHEMA", "write_samples"]

SAMPLES_SCHEMA = "routesearch.samples/2"


def _meta(motion) -> dict:
    if motion is None:
        return {}
    return {
        "node_times": np.asarray(motion.times),
        "nodes": np.asarray(motion.nodes),
        "shortest": np.bool_(motion.shortest),
        "mode": np.str_("nonstop" if hasattr(motion, "omega_max") else "rest"),
    }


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
            f"output {str(p)!r}: unknown format {p.suffix!r}; use .csv, .npz or .json"
        )
    meta = _meta(motion)
    arrays = {
        "t": samples.t,
        "q": samples.quaternions,
        "R": samples.matrices,
        "omega": samples.angular_velocity,
        "omega_body": samples.body_angular_velocity,
        "alpha": samples.angular_acceleration,
    }
    if fmt == ".csv":
        table = samples.table()
        row = ",".join(["%r"] * table.shape[1]) + "\n"
        chunk = 50_000
        with atomic_output(p, "w", force=force) as fh:
            fh.write(",".join(COLUMNS) + "\n")
            for start in range(0, len(table), chunk):
                block = table[start : start + chunk]
                fh.write((row * len(block)) % tuple(block.ravel().tolist()))
    elif fmt == ".npz":
        with atomic_output(p, "wb", force=force) as fh:
            np.savez(fh, columns=np.array(COLUMNS), **arrays, **meta)  # type: ignore[arg-type]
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
            },
            "columns": list(COLUMNS),
            **{k: v.tolist() for k, v in arrays.items()},
            **{k: v.tolist() for k, v in meta.items()},
        }
        with atomic_output(p, "w", force=force) as fh:
            json.dump(obj, fh)
            fh.write("\n")
    return p

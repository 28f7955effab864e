"""Sample files of a motion: ``.csv``, ``.npz`` or ``.json``, written atomically.

Columns and units are :data:`routesearch.motion.interpolate.COLUMNS` and ``UNITS``: times in
seconds, unit quaternions ``(w, x, y, z)``, rotation matrices R (active, body to space) and the
angular velocity in the space frame (rad/s).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.io.outputs import atomic_output
from routesearch.motion.interpolate import COLUMNS, MotionSamples, RouteMotion

__all__ = ["write_samples"]


def write_samples(
    samples: MotionSamples, path, *, motion: RouteMotion | None = None, force: bool = False
) -> Path:
    """Write samples to ``.csv``, ``.npz`` or ``.json`` (chosen by suffix), atomically.

    Columns and units: :data:`COLUMNS`, :data:`UNITS` (module docstring). An existing file is
    replaced only with ``force``.

    Raises
    ------
    InvalidInputError
        Unknown suffix.
    OutputExistsError
        ``path`` exists and ``force`` is false.
    """
    p = Path(path)
    fmt = p.suffix.lower()
    if fmt not in (".csv", ".npz", ".json"):
        raise InvalidInputError(
            f"output {str(p)!r}: unknown format {p.suffix!r}; use .csv, .npz or .json"
        )
    meta: dict = {}
    if motion is not None:
        meta = {
            "node_times": motion.times,
            "nodes": motion.nodes,
            "shortest": np.bool_(motion.shortest),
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
            np.savez(
                fh,
                t=samples.t,
                q=samples.quaternions,
                R=samples.matrices,
                omega=samples.angular_velocity,
                columns=np.array(COLUMNS),
                **meta,
            )
    else:
        obj = {
            "schema": "routesearch.samples/1",
            "quaternion_order": "w, x, y, z",
            "units": {"t": "s", "omega": "rad/s, space frame", "q": "1", "R": "1"},
            "columns": list(COLUMNS),
            "t": samples.t.tolist(),
            "q": samples.quaternions.tolist(),
            "R": samples.matrices.tolist(),
            "omega": samples.angular_velocity.tolist(),
        }
        for key, val in meta.items():
            obj[key] = val.tolist()
        with atomic_output(p, "w", force=force) as fh:
            json.dump(obj, fh)
            fh.write("\n")
    return p

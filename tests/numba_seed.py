"""Compile orix's numba functions once, into the cache directory named by ``NUMBA_CACHE_DIR``.

``make test`` runs this after installing, one process, so that the test workers start from a
warm copy (``conftest.py`` gives each worker its own cache directory, seeded from this one).
orix compiles about 26 s of numba code on its first import; doing it once instead of once per
worker saves that much per core. Run as ``python tests/numba_seed.py``.
"""

from __future__ import annotations


def main() -> None:
    import orix.io  # noqa: F401  (compiles the readers' conversions)
    from orix.quaternion import Orientation, symmetry
    from orix.sampling import get_sample_fundamental

    # Two functions compile on their first call, not on import: call each once.
    sample = get_sample_fundamental(resolution=30, point_group=symmetry.O)
    orientations = Orientation(sample.data[:3], symmetry=symmetry.O)
    orientations.angle_with_outer(orientations)


if __name__ == "__main__":
    main()

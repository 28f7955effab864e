"""Samples of a motion on a time grid: what a sample file holds, and what it costs to make.

Columns (:data:`COLUMNS`, units :data:`UNITS`), one row per sample:

=============================  =======  ==========================================================
column                         unit     meaning
=============================  =======  ==========================================================
``t``                          s        sample time, from the start to the end inclusive
``q_w, q_x, q_y, q_z``         1        unit quaternion of the orientation, scalar-first
``R11 .. R33``                 1        rotation matrix R(t), row-major (R12 is row 1, column 2)
``omega_x .. omega_z``         rad/s    angular velocity in the space (global) frame
``omega_body_x .. _z``         rad/s    angular velocity in the body frame (ω_b = Rᵀ ω)
``alpha_x .. alpha_z``         rad/s²   angular acceleration in the space frame
``jerk_x .. jerk_z``           rad/s³   dα/dt in the space frame (only with a jerk limit)
``node``                       1        index of the last node passed (0 .. number of nodes - 1)
``at_node``                    1        1 at a node time, else 0
=============================  =======  ==========================================================

:data:`COLUMNS` are the 23 columns every sample file has; :attr:`MotionSamples.columns` adds the
jerk columns (with a jerk limit) and the two node columns.

Sample files themselves are written by :mod:`routesearch.io.samples`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace

import numpy as np

from routesearch.core.quaternions import angular_velocity_from_quaternion, matrix_from_quaternion
from routesearch.errors import InvalidInputError, TooLargeError, shown

__all__ = [
    "BYTES_PER_SAMPLE",
    "COLUMNS",
    "JERK_COLUMNS",
    "NODE_COLUMNS",
    "UNITS",
    "MotionSamples",
    "check_samples",
    "estimate_sample_bytes",
    "jerk_from_quaternion",
    "sample_grid",
]

#: Peak working memory per sample of a motion's ``sample`` plus writing (t, q, R, ω, ω_b, α, the
#: evaluation's temporaries, text conversion), measured with tracemalloc at 2e5 samples (array,
#: .npz, .csv, .json: RouteMotion 304, 304, 698, 1432 bytes; NonstopMotion 456, 456, 698, 1432)
#: and rounded up by about a third.
BYTES_PER_SAMPLE = {"array": 600, ".npz": 600, ".csv": 950, ".json": 1900}
#: Refuse sample requests whose estimated working memory exceeds this fraction of physical RAM.
MEMORY_FRACTION = 0.5

COLUMNS: tuple[str, ...] = (
    "t",
    "q_w",
    "q_x",
    "q_y",
    "q_z",
    *(f"R{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),
    "omega_x",
    "omega_y",
    "omega_z",
    "omega_body_x",
    "omega_body_y",
    "omega_body_z",
    "alpha_x",
    "alpha_y",
    "alpha_z",
)
JERK_COLUMNS: tuple[str, ...] = ("jerk_x", "jerk_y", "jerk_z")
NODE_COLUMNS: tuple[str, ...] = ("node", "at_node")
UNITS: dict[str, str] = {
    "t": "s",
    **{c: "1" for c in COLUMNS[1:14]},
    **{c: "rad/s (space frame)" for c in COLUMNS[14:17]},
    **{c: "rad/s (body frame)" for c in COLUMNS[17:20]},
    **{c: "rad/s^2 (space frame)" for c in COLUMNS[20:]},
    **{c: "rad/s^3 (space frame)" for c in JERK_COLUMNS},
    "node": "index of the last node passed",
    "at_node": "1 at a node time",
}


def _memory_budget() -> int:
    try:
        phys = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):  # not available on this platform
        phys = 8 * 1024**3
    return int(phys * MEMORY_FRACTION)


def estimate_sample_bytes(samples: int, fmt: str = "array") -> int:
    """Estimated peak working memory (bytes) to compute and write ``samples`` samples.

    ``fmt`` is ``"array"`` (a motion's ``sample`` only), ``".npz"``, ``".csv"`` or
    ``".json"``; text formats need more because numbers are converted in blocks or all at once.

    Examples
    --------
    >>> estimate_sample_bytes(1000) // 1000
    600
    """
    if fmt not in BYTES_PER_SAMPLE:
        raise InvalidInputError(
            f"unknown format {shown(fmt)}; one of {', '.join(BYTES_PER_SAMPLE)}", param="fmt"
        )
    return int(samples) * BYTES_PER_SAMPLE[fmt]


def check_samples(samples, fmt: str = "array") -> int:
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        if isinstance(samples, float) and samples.is_integer():
            samples = int(samples)
        else:
            raise InvalidInputError(
                f"must be an integer >= 2, got {shown(samples)}", param="samples"
            )
    n = int(samples)
    if n < 2:
        raise InvalidInputError(f"must be an integer >= 2 (both ends), got {n}", param="samples")
    need, budget = estimate_sample_bytes(n, fmt), _memory_budget()
    if need > budget:
        raise TooLargeError(
            f"{n if n < 10**15 else f'{n:.3g}'} samples need about {need / 1e9:.3g} GB of memory; "
            "the limit here is "
            f"{budget / 1e9:.1f} GB ({MEMORY_FRACTION:g} of RAM); ask for fewer samples"
        )
    return n


def sample_grid(node_times, samples, fmt: str = "array", *, at_nodes: bool = False):
    """Sample times: ``samples`` equally spaced from the first node time to the last, inclusive,
    merged with every node time when ``at_nodes`` (then ``samples`` may be None: nodes only).

    Examples
    --------
    >>> sample_grid(np.array([0.0, 0.5, 2.0]), 3, at_nodes=True).tolist()
    [0.0, 0.5, 1.0, 2.0]
    """
    nodes = np.asarray(node_times, dtype=np.float64)
    if samples is None and at_nodes:
        check_samples(len(nodes), fmt)
        return nodes.copy()
    n = check_samples(samples, fmt)
    t = np.linspace(nodes[0], nodes[-1], n)
    t[-1] = nodes[-1]  # linspace's end is exact already; keep it so by construction
    if at_nodes:
        check_samples(n + len(nodes), fmt)
        t = np.union1d(t, nodes)
    return t


def jerk_from_quaternion(q, qdot, qddot, qdddot) -> np.ndarray:
    """Space-frame jerk dα/dt = vec(2 q⃛ q*) + vec(2 q̈ q̇*), shape (..., 3).

    Examples
    --------
    >>> jerk_from_quaternion([1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.5]).tolist()
    [0.0, 0.0, 1.0]
    """
    return angular_velocity_from_quaternion(q, qdddot) + angular_velocity_from_quaternion(
        qdot, qddot
    )


def check_euler_sequence(seq: str) -> str:
    """scipy's three-axis Euler sequence for ``seq``: itself, or ``"ZXZ"`` for ``"bunge"``.

    Examples
    --------
    >>> check_euler_sequence("bunge"), check_euler_sequence("xyz")
    ('ZXZ', 'xyz')
    """
    from scipy.spatial.transform import Rotation

    order = "ZXZ" if str(seq).lower() == "bunge" else str(seq)
    try:
        Rotation.from_euler(order, [0.0, 0.0, 0.0])
    except (ValueError, TypeError):
        raise InvalidInputError(
            f"Euler sequence {shown(seq)} not understood; give 3 axes, all intrinsic (e.g. ZYZ, "
            "XYZ) or all extrinsic (zyz, xyz), or bunge",
            param="seq",
        ) from None
    return order


@dataclass(frozen=True)
class MotionSamples:
    """Samples of a motion on a time grid (arrays, read-only).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s).
    quaternions : ndarray, shape (N, 4)
        Unit quaternions ``(w, x, y, z)``.
    matrices : ndarray, shape (N, 3, 3)
        Rotation matrices R(t).
    angular_velocity : ndarray, shape (N, 3)
        Space-frame angular velocity (rad/s).
    body_angular_velocity : ndarray, shape (N, 3)
        Body-frame angular velocity (rad/s).
    angular_acceleration : ndarray, shape (N, 3)
        Space-frame angular acceleration (rad/s²).
    jerk : ndarray, shape (N, 3), optional
        Space-frame jerk dα/dt (rad/s³), with a jerk limit.
    node : ndarray of int, shape (N,), optional
        Index of the last node passed at each sample.
    at_node : ndarray of bool, shape (N,), optional
        True where a sample is at a node time.
    euler : ndarray, shape (N, 3), optional
        Euler angles of each orientation (:meth:`with_euler`), in the columns ``euler_columns``.
    euler_columns : tuple of str
        Their column names (empty without Euler angles).
    """

    t: np.ndarray
    quaternions: np.ndarray
    matrices: np.ndarray
    angular_velocity: np.ndarray
    body_angular_velocity: np.ndarray
    angular_acceleration: np.ndarray
    jerk: np.ndarray | None = None
    node: np.ndarray | None = None
    at_node: np.ndarray | None = None
    euler: np.ndarray | None = None
    euler_columns: tuple[str, ...] = ()

    @classmethod
    def from_state(
        cls, t, q, qdot, qddot, qdddot=None, *, node_times=None, node=None
    ) -> MotionSamples:
        """Samples from q, q̇, q̈ (and q⃛) at times t: ω = vec(2 q̇ q*), ω_b = vec(2 q* q̇),
        α = vec(2 q̈ q*), jerk = vec(2 q⃛ q* + 2 q̈ q̇*).

        ``node_times`` (increasing) gives the node columns: the index of the last node passed
        (``node`` overrides it) and whether a sample is at a node time.
        """
        t = np.asarray(t, dtype=np.float64)
        at_node = None
        if node_times is not None:
            nt = np.asarray(node_times, dtype=np.float64)
            if node is None:
                node = np.clip(np.searchsorted(nt, t, side="right") - 1, 0, len(nt) - 1)
            at_node = np.isin(t, nt)
        return cls(
            t=t,
            quaternions=q,
            matrices=matrix_from_quaternion(q),
            angular_velocity=angular_velocity_from_quaternion(q, qdot, frame="space"),
            body_angular_velocity=angular_velocity_from_quaternion(q, qdot, frame="body"),
            angular_acceleration=angular_velocity_from_quaternion(q, qddot, frame="space"),
            jerk=None if qdddot is None else jerk_from_quaternion(q, qdot, qddot, qdddot),
            node=None if node is None else np.asarray(node, dtype=np.int64),
            at_node=at_node,
        )

    @property
    def columns(self) -> tuple[str, ...]:
        """The columns of :meth:`table`: :data:`COLUMNS`, then the jerk, node and Euler columns
        if held."""
        jerk = JERK_COLUMNS if self.jerk is not None else ()
        nodes = NODE_COLUMNS if self.node is not None else ()
        return COLUMNS + jerk + nodes + self.euler_columns

    def with_euler(self, seq: str, *, degrees: bool = False) -> MotionSamples:
        """These samples with the Euler angles of their orientations as three more columns.

        ``seq`` is scipy's sequence (``"ZYZ"`` intrinsic, ``"xyz"`` extrinsic), columns
        ``euler1, euler2, euler3`` (rad, or degrees with ``degrees``), or ``"bunge"``: ZXZ in
        degrees, columns ``phi1, Phi, phi2`` in Bunge's ranges (``phi1, phi2`` in [0, 360),
        ``Phi`` in [0, 180]). The angles are those the orientation readers take
        back (``--euler SEQ``, ``--euler bunge``): the active rotation is ``seq`` of the angles,
        which for Bunge angles is the frame rotation g's inverse, as orix has it. Call it on the
        active quaternions (the samples a motion gives).

        Examples
        --------
        >>> from routesearch.motion.rest import RouteMotion
        >>> m = RouteMotion(np.eye(4)[:2], duration=1.0, shortest=True)
        >>> s = m.sample(3).with_euler("bunge")
        >>> s.columns[-3:], np.round(s.euler[-1], 6).tolist()  # 180° about x: Phi = 180
        (('phi1', 'Phi', 'phi2'), [0.0, 180.0, 0.0])
        """
        import warnings

        from scipy.spatial.transform import Rotation

        order = check_euler_sequence(seq)
        bunge = order != seq
        with warnings.catch_warnings():
            # at gimbal lock scipy sets the third angle to zero and says so; still exact
            warnings.simplefilter("ignore", UserWarning)
            r = Rotation.from_quat(self.quaternions, scalar_first=True)
            angles = r.as_euler(order, degrees=bunge or degrees) + 0.0
        if bunge:  # Bunge's ranges, as orix and MTEX write them: phi1, phi2 in [0, 360)
            angles[:, [0, 2]] = np.mod(angles[:, [0, 2]], 360.0) + 0.0
            angles[angles[:, 0] >= 360.0, 0] = 0.0  # mod of a tiny negative rounds up to 360
            angles[angles[:, 2] >= 360.0, 2] = 0.0
        names = ("phi1", "Phi", "phi2") if bunge else ("euler1", "euler2", "euler3")
        return replace(self, euler=angles, euler_columns=names)

    def table(self) -> np.ndarray:
        """All samples as one (N, len(columns)) float array in the order of :attr:`columns`."""
        n = len(self.t)
        parts = [
            self.t,
            self.quaternions,
            self.matrices.reshape(n, 9),
            self.angular_velocity,
            self.body_angular_velocity,
            self.angular_acceleration,
        ]
        if self.jerk is not None:
            parts.append(self.jerk)
        if self.node is not None:
            parts += [self.node, np.zeros(n) if self.at_node is None else self.at_node]
        if self.euler is not None:
            parts.append(self.euler)
        return np.column_stack(parts)

"""A C² curve on S³ (hence on SO(3)) through given unit quaternions: the projected cubic spline.

p(s) is the cubic spline in R⁴ through the node quaternions y_0..y_n at knots s_0 < ... < s_n
(the cumulative S³ arc between consecutive nodes, so the parameter is close to arc length);
the path is q(s) = p(s) / |p(s)|. Radial projection is smooth away from 0, so q is C² wherever p
is, and q(s_k) = y_k exactly. End conditions: natural (p'' = 0) for an open route; for a closed
tour the spline is periodic, p(s + L) = σ p(s), with σ = +1 when the closing node is +y_0 and
σ = -1 when sign alignment brings it back as -y_0 (the same orientation), so the curve closes C²
on SO(3) either way.

The construction is linear (a tridiagonal solve per route, O(n)) and batched: ``nodes`` may
carry a leading batch axis of routes with the same number of nodes. Between nodes less than π/2
apart on S³ (rotations under π) the chord stays well away from 0; :data:`MIN_RADIUS` guards
the rest.

Derivatives with respect to s: with r = |p|, q' = (p' - q r')/r and q'' = (p'' - r'' q - 2r' q')/r,
where r' = q·p' and r'' = (|p'|² + p·p'' - r'²)/r.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from routesearch.errors import InvalidInputError

__all__ = ["MIN_RADIUS", "QuaternionSpline"]

#: Smallest accepted |p(s)| of the spline before projection (checked on a fine grid).
MIN_RADIUS = 0.2


def _thomas(lower, diag, upper, rhs):
    """Solve tridiagonal systems, batched: ``lower``, ``diag``, ``upper`` (b, n) (lower[:, 0] and
    upper[:, -1] unused), ``rhs`` (b, n, m). Elementwise arithmetic in a fixed order (no BLAS or
    LAPACK, whose kernels differ between processors), O(n)."""
    n = diag.shape[1]
    c = np.zeros_like(diag)
    d = np.zeros_like(rhs)
    c[:, 0] = upper[:, 0] / diag[:, 0]
    d[:, 0] = rhs[:, 0] / diag[:, 0, None]
    for k in range(1, n):
        den = diag[:, k] - lower[:, k] * c[:, k - 1]
        c[:, k] = upper[:, k] / den
        d[:, k] = (rhs[:, k] - lower[:, k, None] * d[:, k - 1]) / den[:, None]
    x = np.zeros_like(rhs)
    x[:, n - 1] = d[:, n - 1]
    for k in range(n - 2, -1, -1):
        x[:, k] = d[:, k] - c[:, k, None] * x[:, k + 1]
    return x


def _second_derivatives(y: np.ndarray, h: np.ndarray, sigma: float | None) -> np.ndarray:
    """Spline second derivatives M (batch, n + 1, 4); ``sigma`` None: natural, else σ-periodic.

    The systems are tridiagonal (natural) or cyclic tridiagonal (periodic, by Sherman-Morrison):
    linear in the number of nodes.
    """
    b, k1, _ = y.shape
    n = k1 - 1
    d = np.diff(y, axis=1) / h[..., None]  # (b, n, 4) chord slopes
    if sigma is None:
        lower, diag, upper = np.zeros((b, k1)), np.ones((b, k1)), np.zeros((b, k1))
        rhs = np.zeros((b, k1, 4))
        lower[:, 1:n] = h[:, : n - 1]
        diag[:, 1:n] = 2.0 * (h[:, : n - 1] + h[:, 1:n])
        upper[:, 1:n] = h[:, 1:n]
        rhs[:, 1:n] = 6.0 * (d[:, 1:n] - d[:, : n - 1])
        return _thomas(lower, diag, upper, rhs)
    # unknowns M_0..M_{n-1}, M_n = σ M_0; node k's left neighbour of node 0 is σ·node n-1
    hl = np.concatenate([h[:, n - 1 :], h[:, : n - 1]], axis=1)  # h_{k-1}, cyclically
    diag = 2.0 * (hl + h)
    dl = np.concatenate([sigma * d[:, n - 1 :], d[:, : n - 1]], axis=1)
    rhs = 6.0 * (d - dl)
    corner = sigma * h[:, n - 1]  # a[0, n-1] = a[n-1, 0]
    if n == 2:  # both neighbours of each row are the other row
        off = h[:, 0] + corner
        det = diag[:, 0] * diag[:, 1] - off * off
        m0 = (diag[:, 1, None] * rhs[:, 0] - off[:, None] * rhs[:, 1]) / det[:, None]
        m1 = (diag[:, 0, None] * rhs[:, 1] - off[:, None] * rhs[:, 0]) / det[:, None]
        m = np.stack([m0, m1], axis=1)
    else:
        lower, upper = hl.copy(), h.copy()
        gamma = -diag[:, 0]
        tdiag = diag.copy()
        tdiag[:, 0] -= gamma
        tdiag[:, n - 1] -= corner * corner / gamma
        u = np.zeros((b, n, 1))
        u[:, 0, 0], u[:, n - 1, 0] = gamma, corner
        ys = _thomas(lower, tdiag, upper, rhs)
        zs = _thomas(lower, tdiag, upper, u)
        vy = ys[:, 0] + (corner / gamma)[:, None] * ys[:, n - 1]
        vz = zs[:, 0] + (corner / gamma)[:, None] * zs[:, n - 1]
        m = ys - (vy / (1.0 + vz))[:, None, :] * zs
    return np.concatenate([m, sigma * m[:, :1]], axis=1)


class QuaternionSpline:
    """The projected cubic spline through unit quaternions; C² on S³ and SO(3).

    Parameters
    ----------
    nodes : array_like, shape (n + 1, 4) or (batch, n + 1, 4)
        Unit quaternions ``(w, x, y, z)`` in route order, with the signs the motion uses
        (:func:`routesearch.motion.signs.motion_quaternions`); n >= 1.
    closed : bool
        The last node is the first orientation again (±): periodic end conditions.

    Attributes
    ----------
    knots : ndarray, shape (batch, n + 1)
        s_k, cumulative S³ arcs from 0.

    Examples
    --------
    >>> sp = QuaternionSpline([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0, 1, 0, 0]])
    >>> q, dq, ddq = sp.evaluate(sp.knots[0], route=0)
    >>> np.allclose(q, [[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0, 1, 0, 0]])
    True
    """

    def __init__(self, nodes, *, closed: bool = False):
        y = np.array(nodes, dtype=np.float64)
        if y.ndim == 2:
            y = y[None]
        if y.ndim != 3 or y.shape[-1] != 4 or y.shape[1] < 2:
            raise InvalidInputError(f"Expected nodes of shape ([batch,] n + 1, 4), got {y.shape}")
        dots = np.clip(np.einsum("bij,bij->bi", y[:, :-1], y[:, 1:]), -1.0, 1.0)
        arcs = 2.0 * np.arctan2(
            np.linalg.norm(y[:, 1:] - y[:, :-1], axis=-1),
            np.linalg.norm(y[:, 1:] + y[:, :-1], axis=-1),
        )
        if np.any(arcs <= 1e-12) or np.any(dots <= -1.0 + 1e-12):
            raise InvalidInputError("consecutive nodes must be distinct and not antipodal")
        sigma = None
        if closed:
            if y.shape[1] < 3:
                raise InvalidInputError("a closed tour needs at least two distinct orientations")
            end = np.einsum("bi,bi->b", y[:, 0], y[:, -1])
            if not (np.all(end > 1 - 1e-12) or np.all(end < -1 + 1e-12)):
                raise InvalidInputError("closed: the last node must be ± the first, for all routes")
            sigma = 1.0 if end[0] > 0 else -1.0
        h = arcs
        self.knots = np.concatenate([np.zeros((len(y), 1)), np.cumsum(h, axis=1)], axis=1)
        m = _second_derivatives(y, h, sigma)
        hh = h[..., None]
        # p(s) = c0 + c1 τ + c2 τ² + c3 τ³ on [s_k, s_{k+1}], τ = s - s_k
        self._c = np.stack(
            [
                y[:, :-1],
                (y[:, 1:] - y[:, :-1]) / hh - hh * (2.0 * m[:, :-1] + m[:, 1:]) / 6.0,
                0.5 * m[:, :-1],
                (m[:, 1:] - m[:, :-1]) / (6.0 * hh),
            ],
            axis=2,
        )  # (batch, n, 4 coefficients, 4 components)
        self.nodes = y
        self.closed = bool(closed)
        self._check_radius()

    @property
    def length(self) -> np.ndarray:
        """Parameter span s_n (batch,): the sum of the nodes' S³ arcs."""
        return self.knots[:, -1]

    def _check_radius(self) -> None:
        f = np.linspace(0.0, 1.0, 33)
        h = np.diff(self.knots, axis=1)
        tau = h[..., None] * f  # (batch, n, 33)
        c = self._c
        p = c[:, :, None, 0] + tau[..., None] * (
            c[:, :, None, 1]
            + tau[..., None] * (c[:, :, None, 2] + tau[..., None] * c[:, :, None, 3])
        )
        r = np.linalg.norm(p, axis=-1).min()
        if r < MIN_RADIUS:
            raise InvalidInputError(
                f"the spline through these nodes comes within {r:.3g} of the origin of R^4; "
                "nodes this far apart need intermediate nodes for non-stop motion"
            )

    def segment(self, s, route: int = 0) -> np.ndarray:
        """Index k of the knot interval holding each parameter value (route ``route``)."""
        k = np.searchsorted(self.knots[route], s, side="right") - 1
        return np.clip(k, 0, self.knots.shape[1] - 2)

    def evaluate(self, s, *, route: int | None = None, segment=None):
        """(q, q', q'') at parameters ``s``; derivatives with respect to s.

        ``s`` of shape (batch, m) evaluates every route (``route=None``), or of shape (m,) for
        one route. ``segment`` (same shape) gives the knot intervals if the caller knows them.
        Returns three arrays of shape ``s.shape + (4,)``.
        """
        s = np.asarray(s, dtype=np.float64)
        if route is not None:
            knots, c = self.knots[route], self._c[route]
            k = self.segment(s, route) if segment is None else segment
            tau = s - knots[k]
            cs = c[k]  # (..., 4, 4)
        else:
            k = segment
            if k is None:
                k = np.stack([self.segment(s[b], b) for b in range(len(s))])
            bidx = np.arange(len(s)).reshape((-1,) + (1,) * (s.ndim - 1))
            tau = s - self.knots[bidx, k]
            cs = self._c[bidx, k]
        t = tau[..., None]
        c0, c1, c2, c3 = cs[..., 0, :], cs[..., 1, :], cs[..., 2, :], cs[..., 3, :]
        p = c0 + t * (c1 + t * (c2 + t * c3))
        dp = c1 + t * (2.0 * c2 + t * (3.0 * c3))
        ddp = 2.0 * c2 + (6.0 * t) * c3
        return _project(p, dp, ddp)

    def evaluate_fractions(self, fractions):
        """(q, q', q'') at s_k + f (s_{k+1} - s_k) for every route, step k and fraction f.

        Shape (batch, n, len(fractions), 4) each.
        """
        g = np.asarray(fractions, dtype=np.float64)
        h = np.diff(self.knots, axis=1)
        return _project(*_fractions(self._c, h, g))


@njit(cache=True, error_model="numpy")
def _fractions(c, h, g):
    """p, p', p'' at τ = g h in every step: Horner's rule, elementwise in a fixed order (no
    matrix product or power function, whose vector kernels differ between processors)."""
    nb, n = h.shape
    m = len(g)
    p = np.empty((nb, n, m, 4))
    dp = np.empty((nb, n, m, 4))
    ddp = np.empty((nb, n, m, 4))
    for b in range(nb):
        for k in range(n):
            for f in range(m):
                t = g[f] * h[b, k]
                for i in range(4):
                    c0, c1, c2, c3 = c[b, k, 0, i], c[b, k, 1, i], c[b, k, 2, i], c[b, k, 3, i]
                    p[b, k, f, i] = c0 + t * (c1 + t * (c2 + t * c3))
                    dp[b, k, f, i] = c1 + t * (2.0 * c2 + t * (3.0 * c3))
                    ddp[b, k, f, i] = 2.0 * c2 + (6.0 * t) * c3
    return p, dp, ddp


def _project(p, dp, ddp):
    """q = p/|p| and its first two derivatives from those of p (module docstring)."""
    r = np.sqrt(np.einsum("...i,...i->...", p, p))[..., None]
    q = p / r
    dr = np.einsum("...i,...i->...", q, dp)[..., None]
    dq = (dp - q * dr) / r
    ddr = (
        np.einsum("...i,...i->...", dp, dp)[..., None]
        + np.einsum("...i,...i->...", p, ddp)[..., None]
        - dr * dr
    ) / r
    ddq = (ddp - ddr * q - 2.0 * dr * dq) / r
    return q, dq, ddq

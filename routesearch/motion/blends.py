"""Corner blends of the non-stop path: quintic curves in R⁴, projected onto S³, at each node.

Between nodes the non-stop path follows the great arcs of the route (the steps' geodesics,
parametrised by the body's rotation angle φ, so |J| = 1 and J' = 0 there). Near an interior node
y_k it leaves the incoming arc at A, a body angle r before y_k, and joins the outgoing arc at B,
r after it, along a blend: a quintic polynomial p(s) in R⁴ whose radial projection
q = p / |p| is the path. A quintic matches position, first and second derivative at both ends
(Hermite data), and the arcs' own data at A and B (p = A, p' = tangent/2, p'' = -A/4, those of
the great circle cos(φ/2) y + sin(φ/2) u) make the path C² there.

* A *through* blend passes the node: two quintics A -> y_k -> B, with p(0) = y_k, p'(0) half
  the unit bisector of the incoming and outgoing tangents, p''(0) = -y_k/4 (zero curvature at the
  node), so the path is C² at y_k as well.
* A *cut* blend (fly-by) is one quintic A -> B that passes near y_k, not through it: its closest
  approach is measured (:func:`closest_approach`) and kept within the tolerance asked.

Along a blend the motion keeps the parameter speed ṡ = v constant, so ω = J v, α = J' v² and
jerk = J'' v³ with J = vec(2 q' q*), J' = vec(2 q'' q*), J'' = vec(2 q''' q* + 2 q'' q'*);
:func:`blend_peaks` gives max |J|, |J'|, |J''| over each blend (dense points, peaks refined
parabolically), hence the fastest admissible v. Each blend is stored as two pieces of length r
in its own parameter (the in-half ends at the node, or at the middle of a cut blend).

The kernels are compiled with numba, without fast-math: every operation is IEEE arithmetic
and square roots, so results do not depend on the processor's vector units.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "Blends",
    "blend_peaks",
    "closest_approach",
    "evaluate_pieces",
    "hermite",
    "through_tangents",
]

#: Points per blend piece where the limits are evaluated (peaks refined between them).
PEAK_POINTS = 32


def hermite(p0, d0, dd0, p1, d1, dd1, h):
    """Monomial coefficients (..., 6, 4) in τ ∈ [0, h] of the quintic with the given end data.

    Examples
    --------
    >>> z = np.zeros(4); e = np.eye(4)
    >>> c = hermite(z, e[1], z, e[0], e[1], z, np.array(1.0))
    >>> np.round(c[..., 0], 12).tolist()  # the first component rises 0 -> 1
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0]
    """
    h = np.asarray(h, dtype=np.float64)[..., None]
    hd0, hd1 = h * d0, h * d1
    h2dd0, h2dd1 = h * h * dd0, h * h * dd1
    u3 = -10.0 * p0 - 6.0 * hd0 - 1.5 * h2dd0 + 0.5 * h2dd1 - 4.0 * hd1 + 10.0 * p1
    u4 = 15.0 * p0 + 8.0 * hd0 + 1.5 * h2dd0 - h2dd1 + 7.0 * hd1 - 15.0 * p1
    u5 = -6.0 * p0 - 3.0 * hd0 - 0.5 * h2dd0 + 0.5 * h2dd1 - 3.0 * hd1 + 6.0 * p1
    return np.stack(
        [
            p0,
            d0 + 0.0 * h,
            0.5 * dd0 + 0.0 * h,
            u3 / (h * h * h),
            u4 / (h * h * h * h),
            u5 / (h * h * h * h * h),
        ],
        axis=-2,  # fmt: skip
    )


def shifted(c, h):
    """Coefficients of the same quintic in τ' = τ - h (a Taylor shift by ``h``)."""
    h = np.asarray(h, dtype=np.float64)[..., None]
    out = np.zeros_like(c)
    powers = [np.ones_like(h)]
    for _ in range(5):  # h^0 .. h^5 by multiplication (no power function)
        powers.append(powers[-1] * h)
    for i in range(6):
        for k in range(i + 1):  # c_i (τ' + h)^i contributes binom(i, k) h^(i-k) to τ'^k
            out[..., k, :] += math.comb(i, k) * powers[i - k] * c[..., i, :]
    return out


@njit(cache=True, error_model="numpy")
def _point(c, tau, out, work):
    """q, q', q'', q''' (rows of ``out``, (4, 4)) of the projected quintic ``c`` at ``tau``.

    ``work`` (4, 4) is scratch for p and its first three derivatives (no allocation per point).
    """
    p, d1, d2, d3 = work[0], work[1], work[2], work[3]
    for i in range(4):
        p[i] = c[0, i] + tau * (c[1, i] + tau * (c[2, i] + tau * (c[3, i] + tau * (
            c[4, i] + tau * c[5, i]))))  # fmt: skip
        d1[i] = c[1, i] + tau * (2.0 * c[2, i] + tau * (3.0 * c[3, i] + tau * (
            4.0 * c[4, i] + tau * 5.0 * c[5, i])))  # fmt: skip
        d2[i] = 2.0 * c[2, i] + tau * (
            6.0 * c[3, i] + tau * (12.0 * c[4, i] + tau * 20.0 * c[5, i])
        )
        d3[i] = 6.0 * c[3, i] + tau * (24.0 * c[4, i] + tau * 60.0 * c[5, i])
    r = np.sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3])
    r1 = (p[0] * d1[0] + p[1] * d1[1] + p[2] * d1[2] + p[3] * d1[3]) / r
    d1d1 = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2] + d1[3] * d1[3]
    pd2 = p[0] * d2[0] + p[1] * d2[1] + p[2] * d2[2] + p[3] * d2[3]
    d1d2 = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2] + d1[3] * d2[3]
    pd3 = p[0] * d3[0] + p[1] * d3[1] + p[2] * d3[2] + p[3] * d3[3]
    r2 = (d1d1 + pd2 - r1 * r1) / r
    r3 = (3.0 * d1d2 + pd3 - 3.0 * r1 * r2) / r
    for i in range(4):
        out[0, i] = p[i] / r
    for i in range(4):
        out[1, i] = (d1[i] - r1 * out[0, i]) / r
    for i in range(4):
        out[2, i] = (d2[i] - r2 * out[0, i] - 2.0 * r1 * out[1, i]) / r
    for i in range(4):
        out[3, i] = (d3[i] - r3 * out[0, i] - 3.0 * r2 * out[1, i] - 3.0 * r1 * out[2, i]) / r


@njit(cache=True, error_model="numpy")
def _vec_times_conj(a, b, out):
    """out += vec(2 a b*) (quaternions scalar-first)."""
    out[0] += 2.0 * (b[0] * a[1] - a[0] * b[1] - (a[2] * b[3] - a[3] * b[2]))
    out[1] += 2.0 * (b[0] * a[2] - a[0] * b[2] - (a[3] * b[1] - a[1] * b[3]))
    out[2] += 2.0 * (b[0] * a[3] - a[0] * b[3] - (a[1] * b[2] - a[2] * b[1]))


@njit(cache=True, error_model="numpy")
def _refined_max(y):
    """Largest value of ``y``, refined parabolically at interior local maxima."""
    best = y.max()
    for k in range(1, len(y) - 1):
        curv = 2.0 * y[k] - y[k - 1] - y[k + 1]
        if y[k] >= y[k - 1] and y[k] >= y[k + 1] and curv > 0:
            best = max(best, y[k] + (y[k + 1] - y[k - 1]) ** 2 / (8.0 * curv))
    return best


@njit(cache=True, error_model="numpy")
def _magnitudes(c, tau, st, work, acc, out):
    """|J|, |J'|, |J''| of piece ``c`` at ``tau`` into ``out`` (3,)."""
    _point(c, tau, st, work)
    acc[:] = 0.0
    _vec_times_conj(st[1], st[0], acc[0])
    _vec_times_conj(st[2], st[0], acc[1])
    _vec_times_conj(st[3], st[0], acc[2])
    _vec_times_conj(st[2], st[1], acc[2])
    for m in range(3):
        out[m] = np.sqrt(acc[m, 0] ** 2 + acc[m, 1] ** 2 + acc[m, 2] ** 2)


@njit(cache=True, error_model="numpy")
def blend_peaks(coef, length, points):
    """max |J|, |J'|, |J''| over each piece (C, 6, 4) on [0, length]: array (C, 3).

    ``points`` samples per piece, peaks refined parabolically; on the blends of random routes
    this underestimates a peak by at most 2e-4 relative at 32 points, which the non-stop
    motion's speed margin (1e-3) covers.
    """
    n = coef.shape[0]
    out = np.zeros((n, 3))
    st = np.empty((4, 4))
    work = np.empty((4, 4))
    mags = np.empty((3, points))
    acc = np.empty((3, 3))  # J, J', J'' at one point
    three = np.empty(3)
    for c in range(n):
        h = length[c] / (points - 1)
        for i in range(points):
            _magnitudes(coef[c], h * i, st, work, acc, three)
            for m in range(3):
                mags[m, i] = three[m]
        for m in range(3):
            out[c, m] = _refined_max(mags[m])
    return out


@njit(cache=True, error_model="numpy")
def _closest(coef, length, node, points):
    n = coef.shape[0]
    out = np.zeros(n)
    st = np.empty((4, 4))
    work = np.empty((4, 4))
    dots = np.empty(points)
    for c in range(n):
        for i in range(points):
            _point(coef[c], length[c] * i / (points - 1), st, work)
            d = st[0, 0] * node[c, 0] + st[0, 1] * node[c, 1] + st[0, 2] * node[c, 2]
            dots[i] = abs(d + st[0, 3] * node[c, 3])
        out[c] = min(_refined_max(dots), 1.0)
    return out


def closest_approach(coef, length, node, points: int = PEAK_POINTS) -> np.ndarray:
    """Smallest rotation angle (rad) between each piece and its node: 2 arccos max |q · y|."""
    if len(coef) == 0:
        return np.zeros(0)
    dots = _closest(np.ascontiguousarray(coef), np.asarray(length, float), node, int(points))
    return 2.0 * np.arccos(dots)


@njit(cache=True, error_model="numpy")
def _evaluate(coef, piece, tau, out):
    st = np.empty((4, 4))
    work = np.empty((4, 4))
    for k in range(len(tau)):
        _point(coef[piece[k]], tau[k], st, work)
        for r in range(4):
            for i in range(4):
                out[r, k, i] = st[r, i]


def evaluate_pieces(coef, piece, tau) -> np.ndarray:
    """q, q', q'', q''' of pieces ``piece`` at parameters ``tau``: array (4, m, 4)."""
    out = np.empty((4, len(tau), 4))
    if len(tau):
        _evaluate(coef, np.asarray(piece, np.int64), np.asarray(tau, float), out)
    return out


def through_tangents(e_in, e_out):
    """Half the unit bisector of the incoming and outgoing unit tangents, and where it exists.

    A node where the route turns back on itself (the two tangents opposite) has no bisector: no
    through blend there, the motion stops.
    """
    s = e_in + e_out
    norm = np.sqrt(np.einsum("...i,...i->...", s, s))
    ok = norm > 1e-6
    return 0.5 * s / np.where(ok, norm, 1.0)[..., None], ok


class Blends:
    """Blend candidates at the interior nodes: for every node, radius and kind, two pieces.

    Parameters
    ----------
    nodes, tangents, arcs : ndarray
        Node quaternions y (n + 1, 4), unit tangents u_k of the steps at y_k (n, 4) and the
        steps' body angles θ_k (n,).
    radii : ndarray, shape (n + 1, R)
        Candidate radii r (body angle, < θ on either side) per node; interior rows only used.
    cut : bool
        Cut (fly-by) blends instead of through blends.

    Attributes
    ----------
    coef : ndarray, shape (n + 1, R, 2, 6, 4)
        Coefficients of the in-piece and out-piece of each candidate.
    valid : ndarray of bool, shape (n + 1, R)
    """

    def __init__(self, nodes, tangents, arcs, radii, *, cut: bool):
        y, u, th = nodes, tangents, arcs
        n = len(th)
        r = np.asarray(radii, dtype=np.float64)
        self.radii = r
        self.coef = np.zeros(r.shape + (2, 6, 4))
        self.valid = np.zeros(r.shape, dtype=bool)
        if n < 2:
            return
        k = np.arange(1, n)
        yin, uin, thin = y[k - 1], u[k - 1], th[k - 1]  # the incoming step k - 1
        rr = r[k]  # (n - 1, R)
        half_in = 0.5 * (thin[:, None] - rr)  # S³ angle of A along the incoming arc
        a = np.cos(half_in)[..., None] * yin[:, None] + np.sin(half_in)[..., None] * uin[:, None]
        da = 0.5 * (-np.sin(half_in)[..., None] * yin[:, None] + np.cos(half_in)[..., None]
                    * uin[:, None])  # fmt: skip
        b = (
            np.cos(0.5 * rr)[..., None] * y[k][:, None]
            + np.sin(0.5 * rr)[..., None] * u[k][:, None]
        )
        db = 0.5 * (-np.sin(0.5 * rr)[..., None] * y[k][:, None] + np.cos(0.5 * rr)[..., None]
                    * u[k][:, None])  # fmt: skip
        ends = (a, da, -0.25 * a), (b, db, -0.25 * b)  # Hermite data at A and at B
        ok = rr > 0
        with np.errstate(divide="ignore", invalid="ignore"):  # r = 0: no blend, masked below
            if cut:
                full = hermite(*ends[0], *ends[1], 2.0 * rr)
                pieces = np.stack([full, shifted(full, rr)], axis=-3)
            else:
                e_in = -np.sin(0.5 * thin)[:, None] * yin + np.cos(0.5 * thin)[:, None] * uin
                t, has = through_tangents(e_in, u[k])
                yk = np.broadcast_to(y[k][:, None], a.shape)
                node = (yk, np.broadcast_to(t[:, None], a.shape), -0.25 * yk)
                pieces = np.stack(
                    [hermite(*ends[0], *node, rr), hermite(*node, *ends[1], rr)], axis=-3
                )
                ok &= has[:, None]
        self.coef[k] = np.where(ok[..., None, None, None], pieces, 0.0)
        self.valid[k] = ok

    def peaks(self, points: int = PEAK_POINTS) -> np.ndarray:
        """max |J|, |J'|, |J''| of each candidate over both pieces, shape (n + 1, R, 3)."""
        shape = self.radii.shape
        flat = self.coef.reshape(-1, 6, 4)
        length = np.repeat(self.radii.reshape(-1), 2)
        use = np.repeat(self.valid.reshape(-1), 2)
        out = np.zeros((flat.shape[0], 3))
        if use.any():
            out[use] = blend_peaks(np.ascontiguousarray(flat[use]), length[use], int(points))
        return out.reshape(shape + (2, 3)).max(axis=-2)

    def approach(self, nodes, points: int = PEAK_POINTS) -> np.ndarray:
        """Closest approach (rad) of each candidate to its node, shape (n + 1, R)."""
        shape = self.radii.shape
        flat = self.coef.reshape(-1, 6, 4)
        length = np.repeat(self.radii.reshape(-1), 2)
        node = np.repeat(np.repeat(nodes, shape[1], axis=0), 2, axis=0)
        use = np.repeat(self.valid.reshape(-1), 2)
        out = np.zeros(flat.shape[0])
        if use.any():
            out[use] = closest_approach(flat[use], length[use], node[use], points)
        return out.reshape(shape + (2,)).min(axis=-1)

"""The paper's closed form (1) of the motion, corrected, as an independent second implementation.

:func:`closed_form_quaternions` evaluates the paper's single closed-form expression, a sum of
slerps switched on and off by the algebraic Heaviside function :func:`algebraic_heaviside`, as an
independent second implementation. Formula (1) as printed has a wrong summation range, a constant
valid only for π/3 steps, and is 0/0 at every node; what the code does about each is recorded in
:data:`FORMULA_1_FINDINGS`.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.motion.rest import ANTIPODAL_TOL, check_node_times, check_nodes, check_sample_times
from routesearch.motion.timelaw import time_law

__all__ = ["FORMULA_1_FINDINGS", "algebraic_heaviside", "closed_form_quaternions"]

FORMULA_1_FINDINGS: list[dict[str, str]] = [
    {
        "id": "summation-range",
        "printed": "λ(t) = 1/√3 Σ_{k=0}^{11} [...]·{λ^(k) sin[π/3 (1 - f_k)] "
        "+ λ^(k+1) sin[π/3 f_k]}, on the grid t_0 = 0 < t_1 < ... < t_11 = T",
        "problem": "Twelve nodes λ_0..λ_11 make eleven arcs. The k = 11 term needs λ^(12) and "
        "t_12, which do not exist (the grid ends at t_11 = T); read with the section-1 labels, "
        "λ^(12) is a real vertex, so the extra term is not even obviously void.",
        "code": "Sums k = 0..n-1 for n+1 nodes (k = 0..10 for the paper's route).",
    },
    {
        "id": "node-notation",
        "printed": "λ^(k) in (1) after renumbering 1↔0, 12↔1, 11↔2, ..., 4↔11",
        "problem": "In section 1 λ^(k) is the vertex with the paper's label k; in (1) the same "
        "symbol means the k-th node of the renumbered route (λ_k = λ_k(t_k)). Read with the "
        "section-1 meaning, (1) would visit the labels in the order 1, 2, 3, ... instead of the "
        "route 1 → 12 → 11 → 3 → ...",
        "code": "Takes the node quaternions in route order (λ_k is the k-th row).",
    },
    {
        "id": "constant-factor",
        "printed": "1/√3 in front of the sum, and π/3 inside both sines",
        "problem": "The bracket [1 + ...] equals 2 H_k(t), so the factor must be 1/(2 sin ϑ_k); "
        "1/√3 = 1/(2 sin(π/3)) is right only when every step angle is π/3 (the paper's route). "
        "For other steps (the 600-cell's π/5, the 120-cell's) the printed constants give points "
        "off the unit sphere and a different path.",
        "code": "Uses the per-arc angle ϑ_k = arccos(λ_k · λ_{k+1}) in the sines and "
        "1/(2 sin ϑ_k) in front, with sin(aϑ)/sin ϑ evaluated as a·sinc(aϑ)/sinc(ϑ) so that "
        "ϑ -> 0 takes its limit (weights 1 - f, f). ``printed_constants=True`` reproduces the "
        "printed 1/√3 and π/3 for comparison.",
    },
    {
        "id": "heaviside-at-nodes",
        "printed": "H_ab(t) = ½[1 + (t-a)/√((t-a)²) · (b-t)/√((b-t)²)]; the cases listed are "
        "t < a, a < t < b, t > b only",
        "problem": "At t = a and t = b the quotient is 0/0: (1) is undefined exactly at every "
        "node t_k, i.e. at the twelve orientations the construction is about.",
        "code": "Defines the node values by continuity: both one-sided limits are λ_k "
        "(f_{k-1}(t_k) = 1, f_k(t_k) = 0). Implemented by taking x/√(x²) := 0 at x = 0, which "
        "gives H = ½ to each of the two arcs meeting at an interior node, so their two halves "
        "sum to exactly λ_k.",
    },
    {
        "id": "ends",
        "printed": "the same H at t = t_0 = 0 and t = t_11 = T",
        "problem": "At the two ends only one arc is present. As printed the value is 0/0; with "
        "the convention H = ½ at a step it would be ½λ_0 and ½λ_11, off the unit sphere.",
        "code": "Divides the sum by Σ_k H_k(t), which is exactly 1 at every t in (t_0, t_n) and "
        "½ at the two ends, so λ(t_0) = λ_0 and λ(t_n) = λ_n (the one-sided limits).",
    },
    {
        "id": "outside-interval",
        "printed": "(1) is stated for t ∈ [0, T]",
        "problem": "For t outside [t_0, t_n] every H_k is 0 and (1) gives the zero quaternion, "
        "which is not a rotation.",
        "code": "Refuses sample times outside [t_0, t_n] (InvalidInputError).",
    },
    {
        "id": "floating-point-sign",
        "printed": "(t-a)/√((t-a)²) as the sign of t - a",
        "problem": "Evaluated in IEEE double precision the algebraic sign is wrong for tiny and "
        "huge arguments: for 0 < |x| < ~1.5e-162, x² underflows to 0 and x/√(x²) = ±inf (so H "
        "is ±inf or NaN); for subnormal x² it is inexact (1e-160 gives 1.0000056); for "
        "|x| > ~1.3e154, x² overflows and the quotient is 0.",
        "code": "Uses x/√(x²) where x² is a finite normal number (there it is exactly ±1) and "
        "sign(x) elsewhere.",
    },
]


def _algebraic_sign(x: np.ndarray) -> np.ndarray:
    """x/√(x²) as in the paper, with 0 at x = 0 and sign(x) where x² is not a normal number."""
    with np.errstate(over="ignore", under="ignore"):
        x2 = x * x
    normal = (x2 >= np.finfo(np.float64).tiny) & (x2 <= np.finfo(np.float64).max)
    safe = np.where(normal, x2, 1.0)
    return np.where(normal, x / np.sqrt(safe), np.sign(x))


def algebraic_heaviside(t, a: float, b: float) -> np.ndarray:
    """The paper's "step up, step down" H_ab(t) = ½[1 + (t-a)/√((t-a)²) · (b-t)/√((b-t)²)].

    1 on (a, b), 0 outside [a, b]. At t = a and t = b the printed expression is 0/0; here
    x/√(x²) is taken as 0 at x = 0, so H = ½ there (see :data:`FORMULA_1_FINDINGS`).

    Examples
    --------
    >>> algebraic_heaviside([-1.0, 0.0, 0.5, 1.0, 2.0], 0.0, 1.0).tolist()
    [0.0, 0.5, 1.0, 0.5, 0.0]
    """
    t = np.asarray(t, dtype=np.float64)
    return 0.5 * (1.0 + _algebraic_sign(t - a) * _algebraic_sign(b - t))


def closed_form_quaternions(nodes, times, t, *, printed_constants: bool = False) -> np.ndarray:
    """The paper's closed form (1), corrected and generalised, evaluated at times ``t``.

    λ(t) = Σ_k [1 + σ(t - t_k) σ(t_{k+1} - t)] {λ_k sin[ϑ_k (1 - f_k)] + λ_{k+1} sin[ϑ_k f_k]}
    / (2 sin ϑ_k), divided by Σ_k H_k(t); σ(x) = x/√(x²), ϑ_k = arccos(λ_k · λ_{k+1}), k = 0..n-1.
    The division by Σ_k H_k (1 except at the two ends, where it is ½) and σ(0) = 0 give the
    continuous extension to the nodes and the ends (:data:`FORMULA_1_FINDINGS`). Nodes are used
    with their signs as given (to compare with a ``shortest=True`` motion pass its ``nodes``).

    This is an independent second implementation of :meth:`RouteMotion.quaternions`: every arc
    is evaluated at every t and switched by the Heaviside factor (cost O(len(t) · n)).

    Parameters
    ----------
    nodes : array_like, shape (n + 1, 4)
        Unit quaternions ``(w, x, y, z)`` in route order.
    times : array_like, shape (n + 1,)
        Strictly increasing node times (s).
    t : array_like
        Sample times in [t_0, t_n].
    printed_constants : bool
        Use the printed 1/√3 and π/3 instead of 1/(2 sin ϑ_k) and ϑ_k (right only for π/3 steps).

    Returns
    -------
    ndarray, shape ``t.shape + (4,)``

    Examples
    --------
    >>> q = closed_form_quaternions([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]], [0.0, 1.0], [0, 0.5, 1])
    >>> np.allclose(np.linalg.norm(q, axis=-1), 1.0), q[0].tolist(), q[2].tolist()
    (True, [1.0, 0.0, 0.0, 0.0], [0.5, 0.5, 0.5, 0.5])
    """
    lam = check_nodes(nodes, "nodes")
    tk = check_node_times(times, len(lam))
    t = check_sample_times(t, tk[0], tk[-1])
    shape = t.shape
    t = t.ravel()
    num = np.zeros((t.size, 4))
    weight = np.zeros(t.size)
    for k in range(len(lam) - 1):
        a, b = tk[k], tk[k + 1]
        bracket = 1.0 + _algebraic_sign(t - a) * _algebraic_sign(b - t)  # = 2 H_k(t)
        if not bracket.any():
            continue
        s = (t - a) / (b - a)
        f = time_law(s)
        if printed_constants:
            c = np.pi / 3.0
            wa = np.sin(c * (1.0 - f)) / np.sqrt(3.0)
            wb = np.sin(c * f) / np.sqrt(3.0)
        else:
            dot = float(np.clip(lam[k] @ lam[k + 1], -1.0, 1.0))
            vartheta = math.acos(dot)
            if np.linalg.norm(lam[k] + lam[k + 1]) <= ANTIPODAL_TOL:
                raise InvalidInputError(
                    f"nodes {k} and {k + 1} are antipodal: sin ϑ = 0 and the arc is not unique",
                    param="nodes",
                )
            # sin(xϑ)/(2 sin ϑ) = x sinc(xϑ/π) / (2 sinc(ϑ/π)): finite as ϑ -> 0 (limit x/2).
            den = 2.0 * np.sinc(vartheta / np.pi)
            wa = (1.0 - f) * np.sinc((1.0 - f) * vartheta / np.pi) / den
            wb = f * np.sinc(f * vartheta / np.pi) / den
        num += bracket[:, None] * (wa[:, None] * lam[k] + wb[:, None] * lam[k + 1])
        weight += 0.5 * bracket
    return (num / weight[:, None]).reshape(shape + (4,))

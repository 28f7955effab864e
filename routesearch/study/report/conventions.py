"""Report section: the conventions (quaternion order, double cover, the two metrics, R and Q)."""

from __future__ import annotations

import numpy as np

from routesearch.core.metrics import angle_matrix
from routesearch.core.orientations import orientation_set
from routesearch.core.quaternions import canonical_sign
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_angle

__all__ = ["TITLE", "build"]

TITLE = "Conventions"


def build(ctx: BuildContext) -> str:
    """The conventions, with a worked example of the two metrics computed on the 24-cell."""
    # q = λ(1) and p = (-½, ½, ½, ½), whose representative -p is λ(12).
    s = orientation_set("24-cell")
    q1 = s.quaternion(1)
    p = np.array([-0.5, 0.5, 0.5, 0.5])
    rep = canonical_sign(p)[0]
    rep_label = 1 + int(np.argmax(np.abs(s.quaternions @ rep)))
    a_paper = float(angle_matrix(np.stack([q1, p]), "paper")[0, 1])
    a_quot = float(angle_matrix(np.stack([q1, p]), "quotient")[0, 1])
    a_rep = float(angle_matrix(np.stack([q1, rep]), "paper")[0, 1])
    return f"""- **Quaternions are scalar-first**, `(w, x, y, z)`, as in the paper
  (λ = λ0 + λ1 i + λ2 j + λ3 k). scipy's `Rotation` is scalar-last unless `scalar_first=True`.
- **q and −q are the same rotation** (S³ covers SO(3) twice), so the orientations of a polytope
  are its *antipode-quotient*: one representative per pair {{q, −q}}. **Representative rule:**
  the one whose first non-zero coordinate is positive (the paper's choice for the 24-cell).
  Labels are 1-based; for the 24-cell they are the paper's numbering λ(1)..λ(12), for the other
  polytopes the representatives in descending lexicographic order of (w, x, y, z).
- **Two kinds of angle.** The *rotation angle* is the SO(3) angle by which the body turns
  (what scipy's `Rotation.magnitude()` gives); the *S³ arc* between two unit quaternions is
  half of it. Route files and Table 1 store S³ arcs (`arc`); the report says which one each
  number is, and leads with the rotation angle where a reader would expect it.
- **Two metrics** between orientations i, j (both S³ arcs):
    - `paper`: ϑᵢⱼ = arccos(λ⁽ⁱ⁾·λ⁽ʲ⁾) on the chosen representatives, as in the paper's
      Table 1. It depends on the representatives and can exceed π/2;
    - `quotient`: arccos|λ⁽ⁱ⁾·λ⁽ʲ⁾|, the arc on S³ between the *orientations* (minimum over
      both signs), i.e. half the SO(3) rotation angle of the relative rotation.
- **Example**, computed: for λ(1) = (1, 0, 0, 0) and p = (−½, ½, ½, ½), arccos(λ(1)·p) =
  {fmt_angle(a_paper)} but arccos|λ(1)·p| = {fmt_angle(a_quot)}. The representative of p is
  −p = λ({rep_label}), and arccos(λ(1)·λ({rep_label})) = {fmt_angle(a_rep)}: the paper metric
  changes with the choice of sign, the quotient metric does not.
- **Rotation matrix** R(t) as printed in the paper (body to space, r = R r₀); the paper's
  direction-cosine matrix is Q = Rᵀ, so the body axis Ox_k in space is column k of R (row k of Q).
- Angles in this report are radians unless marked °, written symbolically where they are simple
  multiples of π (e.g. `π/3 = 1.047198`).
"""

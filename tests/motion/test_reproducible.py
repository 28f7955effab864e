"""The non-stop figures do not depend on the BLAS kernel the processor selects.

OpenBLAS picks its kernels by processor (``DYNAMIC_ARCH``); matrix products and solves then
round differently from one machine to the next, which once moved the non-stop times in their
10th digit. The motion uses no BLAS or LAPACK call: forcing two different kernels
(``OPENBLAS_CORETYPE``, honoured by numpy's OpenBLAS; ignored elsewhere, where the check is
trivially true) must give the same bits.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

CODE = """
import numpy as np
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.nonstop_planning import nonstop_times
from routesearch.motion.spline_criteria import nonstop_peak_acceleration
from routesearch.study.paper import paper_vertices
v = paper_vertices()
q = v[[k - 1 for k in [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]]]
out = []
for a, j in ((10.0, None), (1.0, None), (1.0, 100.0)):
    m = NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=a, jerk_max=j)
    t = np.linspace(0, m.duration, 999)
    out += [m.duration, float(np.abs(m.angular_acceleration(t)).sum())]
batch = np.stack([q, q[::-1], q[[0, 2, 1, *range(3, 12)]]])
out += nonstop_times(batch, shortest=False, omega_max=1.0, alpha_max=10.0).tolist()
out += nonstop_peak_acceleration(batch, shortest=False, speed=1.0).tolist()
print(repr(out))
"""


@pytest.mark.slow
def test_results_are_the_same_bits_under_two_blas_kernels():
    outs = []
    for core in ("Prescott", "Haswell"):
        env = {**os.environ, "OPENBLAS_CORETYPE": core}
        res = subprocess.run(
            [sys.executable, "-c", CODE], capture_output=True, text=True, env=env, check=True
        )
        outs.append(res.stdout.strip())
    assert outs[0] == outs[1]

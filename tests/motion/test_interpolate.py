"""Tests of routesearch.motion.interpolate against independent methods.

Independent references: the paper's printed R and Q entries written out here term by term, scipy's
``Rotation``/``Slerp`` (with the same quintic warp), finite differences, the closed-form speed
profile |ω| = 2θ f'(s)/Δt, and the second implementation (formula (1)) in the module itself.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import random_unit
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from routesearch.core.quaternions import (
    direction_cosines_from_quaternion,
    matrix_from_quaternion,
    wxyz_from_xyzw,
    xyzw_from_wxyz,
)
from routesearch.errors import InvalidInputError, OutputExistsError, TooLargeError
from routesearch.io.samples import write_samples
from routesearch.motion import interpolate as ip
from routesearch.motion.interpolate import (
    RouteMotion,
    algebraic_heaviside,
    closed_form_quaternions,
    time_law,
)
from routesearch.study.paper import paper_claims, paper_vertices

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def paper_motion(duration: float = 11.0, shortest: bool = False) -> RouteMotion:
    q = paper_vertices()[[k - 1 for k in PAPER_ROUTE]]
    return RouteMotion(q, shortest=shortest, duration=duration)


@st.composite
def routes(draw, min_nodes=2, max_nodes=6):
    """Random node quaternions, random increasing node times and a sign choice."""
    n = draw(st.integers(min_nodes, max_nodes))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    q = random_unit(rng, n)
    steps = draw(st.lists(st.floats(0.05, 20.0), min_size=n - 1, max_size=n - 1))
    t0 = draw(st.floats(-100.0, 100.0))
    times = t0 + np.concatenate([[0.0], np.cumsum(steps)])
    assume(np.all(np.diff(times) > 0.01))
    shortest = draw(st.booleans())
    if not shortest:
        # Arcs near π are ill-conditioned for the classic slerp form used by formula (1).
        assume(np.all(np.linalg.norm(q[1:] + q[:-1], axis=1) > 0.1))
    return RouteMotion(q, shortest=shortest, times=times), q


def dense_times(m: RouteMotion, per_step: int = 50) -> np.ndarray:
    t = np.linspace(m.times[0], m.times[-1], per_step * (len(m) - 1) + 1)
    return np.union1d(t, m.times)


def warped_times(m: RouteMotion, t: np.ndarray) -> np.ndarray:
    """The quintic warp written independently: τ = t_k + f(s) (t_{k+1} - t_k)."""
    k = np.clip(np.searchsorted(m.times, t, side="right") - 1, 0, len(m.times) - 2)
    dt = m.times[k + 1] - m.times[k]
    s = (t - m.times[k]) / dt
    tau = m.times[k] + (6 * s**5 - 15 * s**4 + 10 * s**3) * dt
    # t_k + 1·(t_{k+1} - t_k) can round past t_n, which scipy's Slerp refuses
    return np.clip(tau, m.times[0], m.times[-1])


# ---------------------------------------------------------------------------- import hygiene
HEAVY = ("networkx", "ortools", "pandas", "scipy", "matplotlib", "jsonschema", "tqdm")


@pytest.mark.parametrize("path", sorted(Path(ip.__file__).parent.glob("*.py")), ids=str)
def test_motion_modules_import_only_numpy_numba_stdlib_and_lower_layers(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top = []
    for node in tree.body:  # module level only; imports inside functions are lazy
        if isinstance(node, ast.Import):
            top += [a.name.split(".")[0] for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            top.append(("." * node.level) + (node.module or ""))
    allowed = {"__future__", "math", "os", "dataclasses", "pathlib", "typing", "numpy", "numba"}
    ours = ("routesearch.errors", "routesearch.core.quaternions", "routesearch.motion.")
    extra = {m for m in top if m not in allowed and not m.startswith(ours)}
    assert not extra, extra


def test_running_the_module_adds_no_heavy_imports(tmp_path):
    # Relative to the package itself: whatever routesearch/__init__ imports is not ours.
    code = f"""
import sys, routesearch
before = set(sys.modules)
from routesearch.motion.interpolate import RouteMotion
from routesearch.io.samples import write_samples
m = RouteMotion([[1, 0, 0, 0], [0, 1, 0, 0]], shortest=False)
write_samples(m.sample(5), {str(tmp_path / "s.csv")!r}, motion=m)
added = set(sys.modules) - before
print(sorted(x for x in added if x.split(".")[0] in {HEAVY!r}))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_importing_the_module_alone_needs_numpy_only():
    code = (
        "import sys, routesearch.motion.interpolate; "
        "print(sorted(m for m in {!r} if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code.format(HEAVY)], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]"


# --------------------------------------------------------------- matrices and conventions
def paper_R(q):
    """R(t) exactly as printed in section 2 of the paper, entry by entry."""
    l0, l1, l2, l3 = np.moveaxis(np.asarray(q), -1, 0)
    R = np.empty(np.shape(q)[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * l2**2 - 2 * l3**2
    R[..., 0, 1] = 2 * l1 * l2 - 2 * l0 * l3
    R[..., 0, 2] = 2 * l1 * l3 + 2 * l0 * l2
    R[..., 1, 0] = 2 * l1 * l2 + 2 * l0 * l3
    R[..., 1, 1] = 1 - 2 * l3**2 - 2 * l1**2
    R[..., 1, 2] = 2 * l2 * l3 - 2 * l0 * l1
    R[..., 2, 0] = 2 * l1 * l3 - 2 * l0 * l2
    R[..., 2, 1] = 2 * l2 * l3 + 2 * l0 * l1
    R[..., 2, 2] = 1 - 2 * l1**2 - 2 * l2**2
    return R


def paper_Q(q):
    """Q(t) exactly as printed in section 3 of the paper (homogeneous diagonal), entry by entry."""
    l0, l1, l2, l3 = np.moveaxis(np.asarray(q), -1, 0)
    Q = np.empty(np.shape(q)[:-1] + (3, 3))
    Q[..., 0, 0] = l0**2 + l1**2 - l2**2 - l3**2
    Q[..., 0, 1] = 2 * l1 * l2 + 2 * l0 * l3
    Q[..., 0, 2] = 2 * l1 * l3 - 2 * l0 * l2
    Q[..., 1, 0] = 2 * l1 * l2 - 2 * l0 * l3
    Q[..., 1, 1] = l0**2 - l1**2 + l2**2 - l3**2
    Q[..., 1, 2] = 2 * l2 * l3 + 2 * l0 * l1
    Q[..., 2, 0] = 2 * l1 * l3 + 2 * l0 * l2
    Q[..., 2, 1] = 2 * l2 * l3 - 2 * l0 * l1
    Q[..., 2, 2] = l0**2 - l1**2 - l2**2 + l3**2
    return Q


def test_matrix_matches_paper_and_scipy():
    q = random_unit(np.random.default_rng(1), 500)
    R = matrix_from_quaternion(q)
    np.testing.assert_allclose(R, paper_R(q), atol=1e-15)
    np.testing.assert_allclose(R, Rotation.from_quat(xyzw_from_wxyz(q)).as_matrix(), atol=1e-14)
    np.testing.assert_allclose(R, matrix_from_quaternion(-q), atol=0)
    assert matrix_from_quaternion(q.reshape(5, 100, 4)).shape == (5, 100, 3, 3)


def test_direction_cosines_are_transpose_and_match_printed_Q():
    m = paper_motion()
    t = dense_times(m, 20)
    q = m.quaternions(t)
    Q = m.direction_cosines(t)
    np.testing.assert_array_equal(Q, np.swapaxes(m.matrices(t), -1, -2))
    np.testing.assert_allclose(Q, paper_Q(q), atol=1e-15)
    np.testing.assert_allclose(direction_cosines_from_quaternion(q), paper_Q(q), atol=1e-15)


def test_scalar_order_conversions_round_trip():
    q = random_unit(np.random.default_rng(2), 10)
    np.testing.assert_array_equal(wxyz_from_xyzw(xyzw_from_wxyz(q)), q)
    np.testing.assert_array_equal(xyzw_from_wxyz(q)[:, 3], q[:, 0])
    r = Rotation.from_quat(q, scalar_first=True)
    np.testing.assert_allclose(np.abs(np.sum(r.as_quat() * xyzw_from_wxyz(q), axis=1)), 1.0)


def test_points_are_rotated_body_points():
    m = paper_motion()
    t = np.linspace(0, 11, 37)
    r0 = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 1.0]])
    r = m.points(t, r0)
    assert r.shape == (37, 2, 3)
    np.testing.assert_allclose(r[:, 0], m.points(t, r0[0]), atol=1e-15)
    ref = Rotation.from_quat(m.quaternions(t), scalar_first=True)
    np.testing.assert_allclose(r[:, 1], ref.apply(r0[1]), atol=1e-14)
    norms = np.broadcast_to(np.linalg.norm(r0, axis=-1), (37, 2))
    np.testing.assert_allclose(np.linalg.norm(r, axis=-1), norms, atol=1e-14)


# ---------------------------------------------------------------------- the paper's route
def test_paper_route_nodes_norms_and_rest_at_nodes():
    assert paper_claims()["route"]["labels"] == PAPER_ROUTE
    m = paper_motion()
    lam = paper_vertices()[[k - 1 for k in PAPER_ROUTE]]
    np.testing.assert_allclose(m.times, np.arange(12.0))
    np.testing.assert_array_equal(m.quaternions(m.times), lam)  # exactly, at every t_k
    t = dense_times(m, 400)
    q = m.quaternions(t)
    assert not np.isnan(q).any()
    assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-15
    assert np.array_equal(np.abs(m.angular_velocity(m.times)), np.zeros((12, 3)))
    assert np.array_equal(np.abs(m.angular_acceleration(m.times)), np.zeros((12, 3)))
    np.testing.assert_allclose(m.arc_angles, np.pi / 3, atol=1e-15)
    # The paper says each step is a rotation by π/3; an S^3 arc of π/3 turns the body by 2π/3.
    np.testing.assert_allclose(m.rotation_angles, 2 * np.pi / 3, atol=1e-15)
    rel = (
        Rotation.from_quat(lam[1:], scalar_first=True)
        * Rotation.from_quat(lam[:-1], scalar_first=True).inv()
    )
    np.testing.assert_allclose(rel.magnitude(), 2 * np.pi / 3, atol=1e-12)


def test_closed_form_1_agrees_with_piecewise_on_paper_route():
    m = paper_motion()
    t = dense_times(m, 2000)  # 22001 samples, nodes and ends included
    q = m.quaternions(t)
    cf = closed_form_quaternions(m.nodes, m.times, t)
    assert np.abs(cf - q).max() < 1e-12
    assert np.abs(np.linalg.norm(cf, axis=1) - 1).max() < 1e-12
    # With every step π/3 the printed constants 1/√3 and π/3 are right too.
    cfp = closed_form_quaternions(m.nodes, m.times, t, printed_constants=True)
    assert np.abs(cfp - q).max() < 1e-12
    np.testing.assert_array_equal(closed_form_quaternions(m.nodes, m.times, m.times), m.nodes)


def test_printed_constants_fail_for_other_step_angles():
    # Three 600-cell orientations in a chain of nearest neighbours (arc π/5 each).
    from routesearch.core.orientations import orientation_set

    q = orientation_set("600-cell").quaternions
    d = np.abs(q @ q.T)
    np.fill_diagonal(d, 0)
    a = 0
    b = int(np.argmax(d[a]))
    c = next(int(j) for j in np.argsort(-d[b]) if j not in (a, b))
    nodes = (
        q[[a, b, c]] * np.sign(np.array([1.0, q[a] @ q[b], (q[a] @ q[b]) * (q[b] @ q[c])]))[:, None]
    )
    m = RouteMotion(nodes, shortest=False, duration=2.0)
    np.testing.assert_allclose(m.arc_angles, np.pi / 5, atol=1e-12)
    t = dense_times(m, 200)
    good = closed_form_quaternions(m.nodes, m.times, t)
    bad = closed_form_quaternions(m.nodes, m.times, t, printed_constants=True)
    assert np.abs(good - m.quaternions(t)).max() < 1e-12
    # ~0.098 off the unit sphere at the middle of each π/5 step
    assert np.abs(np.linalg.norm(bad, axis=1) - 1).max() > 0.05


def test_formula_1_findings_structure():
    f = ip.FORMULA_1_FINDINGS
    ids = [x["id"] for x in f]
    assert len(set(ids)) == len(ids)
    assert {"summation-range", "constant-factor", "heaviside-at-nodes", "ends"} <= set(ids)
    for x in f:
        assert set(x) == {"id", "printed", "problem", "code"}
        assert all(isinstance(v, str) and v for v in x.values())
    json.dumps(f)  # the report imports and serialises it


def test_algebraic_heaviside_matches_step_and_has_no_nan():
    t = np.array([-2.0, -1e-300, 0.0, 1e-170, 1e-160, 0.3, 1.0 - 1e-16, 1.0, 1.5, 1e200])
    h = algebraic_heaviside(t, 0.0, 1.0)
    assert np.all(np.isfinite(h))
    np.testing.assert_array_equal(h, [0, 0, 0.5, 1, 1, 1, 1, 0.5, 0, 0])
    # the printed expression evaluated naively goes wrong at these arguments
    with np.errstate(all="ignore"):
        x = np.array([1e-170, 1e-160, 1e200])
        naive = x / np.sqrt(x * x)
    assert not np.array_equal(naive, np.ones(3))


# ----------------------------------------------------------------------- random routes
@SETTINGS
@given(routes())
def test_nodes_exact_unit_norm_and_rest(rm):
    m, q_in = rm
    np.testing.assert_array_equal(m.quaternions(m.times), m.nodes)
    # the nodes are the inputs up to sign (and the same rotations)
    np.testing.assert_allclose(np.abs(np.sum(m.nodes * q_in, axis=1)), 1.0, atol=1e-14)
    np.testing.assert_allclose(
        matrix_from_quaternion(m.nodes), matrix_from_quaternion(q_in), atol=1e-14
    )
    t = dense_times(m, 40)
    q, dq, ddq = m.quaternion_derivatives(t)
    assert np.isfinite(q).all() and np.isfinite(dq).all() and np.isfinite(ddq).all()
    assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-14
    _, dqk, ddqk = m.quaternion_derivatives(m.times)
    assert not dqk.any() and not ddqk.any()
    assert not m.angular_velocity(m.times).any()
    assert not m.angular_acceleration(m.times, frame="body").any()
    if m.shortest:
        assert np.all(np.sum(m.nodes[1:] * m.nodes[:-1], axis=1) >= 0)
    else:
        np.testing.assert_allclose(m.nodes, q_in, atol=1e-15)  # renormalised only


@SETTINGS
@given(routes(min_nodes=3))
def test_continuity_across_nodes(rm):
    m, _ = rm
    dmin = float(np.diff(m.times).min())
    eps = 1e-6 * dmin
    inner = m.times[1:-1]
    ql, qr = m.quaternions(inner - eps), m.quaternions(inner + eps)
    wl, wr = m.angular_velocity(inner - eps), m.angular_velocity(inner + eps)
    al, ar = m.angular_acceleration(inner - eps), m.angular_acceleration(inner + eps)
    theta = float(m.arc_angles.max())
    # Leading terms of the quintic law near a node: angle ~ 10 s³, speed ~ 60 s² θ/Δ,
    # acceleration ~ 120 s θ/Δ² with s = eps/Δ.
    s = eps / dmin
    # (plus rounding: the end of arc k-1 meets q_k to ~1e-15, not bit for bit)
    assert np.abs(qr - ql).max() <= 25 * theta * s**3 + 1e-14
    assert np.abs(wr - wl).max() <= 130 * theta * s**2 / dmin + 1e-12
    assert np.abs(ar - al).max() <= 250 * theta * s / dmin**2 + 1e-12


@SETTINGS
@given(routes())
def test_closed_form_agrees_with_piecewise(rm):
    m, _ = rm
    t = dense_times(m, 60)
    cf = closed_form_quaternions(m.nodes, m.times, t)
    assert np.abs(cf - m.quaternions(t)).max() < 1e-12


@SETTINGS
@given(routes())
def test_rotation_matrices_agree_with_scipy_slerp(rm):
    m, q_in = rm
    t = dense_times(m, 40)
    slerp = Slerp(m.times, Rotation.from_quat(q_in, scalar_first=True))
    ref = slerp(warped_times(m, t)).as_matrix()
    ours = m.matrices(t)
    dots = np.sum(q_in[1:] * q_in[:-1], axis=1)
    if m.shortest or np.all(dots >= 0):
        # scipy's Slerp always takes the smaller rotation: the same motion.
        assert np.abs(ours - ref).max() < 1e-12
    else:
        # shortest=False on a step with q_k·q_{k+1} < 0 goes the long way round.
        k = int(np.argmax(dots < 0))
        mid = 0.5 * (m.times[k] + m.times[k + 1])
        assert np.abs(m.matrices(mid) - slerp(mid).as_matrix()).max() > 1e-3


@SETTINGS
@given(routes())
def test_angular_velocity_and_acceleration_against_finite_differences(rm):
    m, _ = rm
    # Away from the nodes, where the jerk jumps and a central difference of ω is only
    # O(h)-accurate (at a node it sees ~60 θ h/Δ³ instead of α = 0).
    t = dense_times(m, 7)
    t = 0.5 * (t[1:] + t[:-1])
    dmin = float(np.diff(m.times).min())
    h = 1e-5 * dmin
    t = t[np.abs(t[:, None] - m.times[None, :]).min(axis=1) > 100 * h]
    R = m.matrices(t)
    dR = (m.matrices(t + h) - m.matrices(t - h)) / (2 * h)
    W = dR @ np.swapaxes(R, -1, -2)  # Ṙ Rᵀ = [ω]× in the space frame
    w_fd = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=-1)
    w = m.angular_velocity(t)
    scale = 1 + float(m.rotation_angles.max()) * 2 / dmin
    assert np.abs(w - w_fd).max() < 1e-6 * scale
    # body frame: ω_b = Rᵀ ω
    np.testing.assert_allclose(
        m.angular_velocity(t, frame="body"), np.einsum("nji,nj->ni", R, w), atol=1e-12 * scale
    )
    a_fd = (m.angular_velocity(t + h) - m.angular_velocity(t - h)) / (2 * h)
    assert np.abs(m.angular_acceleration(t) - a_fd).max() < 1e-5 * scale / dmin
    ab_fd = (m.angular_velocity(t + h, frame="body") - m.angular_velocity(t - h, frame="body")) / (
        2 * h
    )
    assert np.abs(m.angular_acceleration(t, frame="body") - ab_fd).max() < 1e-5 * scale / dmin


@SETTINGS
@given(routes())
def test_speed_profile_matches_closed_form(rm):
    """|ω(t)| = 2 θ_k f'(s) / Δt_k with a fixed axis on each step; ∫|ω| dt = 2 θ_k."""
    m, _ = rm
    for k in range(len(m) - 1):
        a, b = m.times[k], m.times[k + 1]
        t = np.linspace(a, b, 2001)
        s = (t - a) / (b - a)
        fprime = 30 * s**2 * (1 - s) ** 2
        w = m.angular_velocity(t)
        speed = np.linalg.norm(w, axis=1)
        expect = 2 * m.arc_angles[k] * fprime / (b - a)
        np.testing.assert_allclose(speed, expect, atol=1e-12 * (1 + expect.max()))
        # fixed axis: all ω on the step parallel to the one at the midpoint
        axis = w[1000] / max(np.linalg.norm(w[1000]), 1e-300)
        if m.arc_angles[k] > 1e-6:
            assert np.abs(np.cross(w[1:-1], axis)).max() < 1e-10 * (1 + expect.max())
        # trapezoid integral of the speed is the rotation angle of the step
        integral = float(np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t)))
        assert abs(integral - m.rotation_angles[k]) < 1e-5 * (1 + m.rotation_angles[k])


def test_paper_route_peak_speed():
    m = paper_motion(duration=11.0)
    mid = np.arange(11) + 0.5
    # 2θ f'(1/2)/Δt = 2 (π/3)(15/8)/1 s = 5π/4 rad/s
    np.testing.assert_allclose(np.linalg.norm(m.angular_velocity(mid), axis=1), 5 * np.pi / 4)


# ----------------------------------------------------------------------- degenerate arcs
def test_repeated_and_tiny_steps_have_no_nan():
    q = np.array([[1.0, 0, 0, 0], [1.0, 0, 0, 0], [np.cos(1e-12), np.sin(1e-12), 0, 0]])
    m = RouteMotion(q, shortest=False, times=[0.0, 1.0, 2.0])
    t = np.linspace(0, 2, 101)
    for arr in (*m.quaternion_derivatives(t), m.angular_velocity(t), m.angular_acceleration(t)):
        assert np.isfinite(arr).all()
    assert np.abs(np.linalg.norm(m.quaternions(t), axis=1) - 1).max() < 1e-15
    np.testing.assert_array_equal(m.quaternions(m.times), q)
    np.testing.assert_allclose(m.arc_angles, [0.0, 1e-12], rtol=1e-6)
    cf = closed_form_quaternions(q, m.times, t)
    assert np.isfinite(cf).all()
    assert np.abs(cf - m.quaternions(t)).max() < 1e-12


def test_near_antipodal_step_stays_on_sphere():
    e = 1e-7
    q = np.array([[1.0, 0, 0, 0], [-np.cos(e), np.sin(e), 0, 0]])
    m = RouteMotion(q, shortest=False)
    t = np.linspace(0, 1, 1001)
    qt = m.quaternions(t)
    assert np.abs(np.linalg.norm(qt, axis=1) - 1).max() < 1e-15
    np.testing.assert_allclose(m.arc_angles[0], np.pi - e, rtol=1e-12)
    np.testing.assert_allclose(m.quaternions(1.0), q[1], atol=0)
    # a full turn almost: the rotation angle is 2π - 2e
    np.testing.assert_allclose(m.rotation_angles[0], 2 * np.pi - 2 * e, rtol=1e-12)


def test_antipodal_step():
    q = np.array([[0.5, 0.5, 0.5, 0.5], [-0.5, -0.5, -0.5, -0.5]])
    with pytest.raises(InvalidInputError, match="antipodal"):
        RouteMotion(q, shortest=False)
    with pytest.raises(InvalidInputError, match="antipodal"):
        closed_form_quaternions(q, [0.0, 1.0], [0.5])
    m = RouteMotion(q, shortest=True)  # the same rotation: the body holds still
    np.testing.assert_array_equal(m.flipped, [False, True])
    t = np.linspace(0, 1, 11)
    np.testing.assert_array_equal(m.quaternions(t), np.tile(q[0], (11, 1)))
    assert not m.angular_velocity(t).any()


def test_shortest_changes_the_motion_only_when_a_dot_is_negative():
    q = np.array([[1.0, 0, 0, 0], [-0.5, 0.5, 0.5, 0.5], [0.0, 0.0, 1.0, 0.0]])
    a = RouteMotion(q, shortest=False)
    b = RouteMotion(q, shortest=True)
    np.testing.assert_array_equal(b.flipped, [False, True, True])
    # a: 0.5 dot -0.5 on step 0 goes the long way (4π/3); b flips node 1 and then node 2.
    np.testing.assert_allclose(a.rotation_angles, [4 * np.pi / 3, 2 * np.pi / 3])
    np.testing.assert_allclose(b.rotation_angles, [2 * np.pi / 3, 2 * np.pi / 3])
    np.testing.assert_allclose(a.matrices(a.times), b.matrices(b.times), atol=1e-15)
    assert np.abs(a.matrices(0.25) - b.matrices(0.25)).max() > 0.1


# -------------------------------------------------------------------------------- errors
GOOD = [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0]]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"quaternions": [[1.0, 0, 0, 0]]}, "at least two nodes"),
        ({"quaternions": np.zeros((0, 4))}, "at least two nodes"),
        ({"quaternions": [[1.0, 0, 0], [0, 1.0, 0]]}, r"shape \(n, 4\)"),
        ({"quaternions": [[1.0, 0, 0, 0], [np.nan, 0, 0, 1.0]]}, r"quaternions\[1\] is not finite"),
        ({"quaternions": [[1.0, 0, 0, 0], [1.0, 1.0, 0, 0]]}, r"quaternions\[1\] has norm 1.414"),
        ({"quaternions": [["a", 0, 0, 0], [1, 0, 0, 0]]}, "numbers"),
        ({"times": [0.0, 2.0, 1.0]}, r"strictly increasing; t\[1\]"),
        ({"times": [0.0, 1.0, 1.0]}, "strictly increasing"),
        ({"times": [0.0, 1.0]}, "expected 3 node times"),
        ({"times": [0.0, np.nan, 1.0]}, "finite"),
        ({"times": [0.0, 1e-12, 1.0]}, "apart"),
        ({"times": [0.0, 1.0, 2e9]}, "span"),
        ({"duration": -1.0}, "positive finite"),
        ({"duration": 0.0}, "positive finite"),
        ({"duration": np.inf}, "positive finite"),
        ({"duration": "long"}, "number of seconds"),
        ({"duration": 1e12}, "maximum"),
        ({"times": [0.0, 1.0, 2.0], "duration": 3.0}, "disagrees"),
        ({"shortest": None}, "explicit choice"),
    ],
)
def test_bad_motion_input(kwargs, match):
    args = {"quaternions": GOOD, "shortest": False, **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        RouteMotion(args.pop("quaternions"), **args)


def test_shortest_is_required():
    with pytest.raises(TypeError):
        RouteMotion(GOOD)


@pytest.mark.parametrize(
    ("t", "match"),
    [
        ([0.5, np.nan], "finite"),
        ([np.inf], "finite"),
        ([-0.1], r"lie in \[t_0, t_n\]"),
        ([1.0 + 1e-9], r"lie in \[t_0, t_n\]"),
        (["x"], "numbers"),
    ],
)
def test_bad_sample_times(t, match):
    m = RouteMotion(GOOD, shortest=False)
    with pytest.raises(InvalidInputError, match=match):
        m.quaternions(t)
    with pytest.raises(InvalidInputError, match=match):
        closed_form_quaternions(GOOD, m.times, t)


@pytest.mark.parametrize("samples", [1, 0, -5, 2.5, "10", True, None])
def test_bad_sample_counts(samples):
    m = RouteMotion(GOOD, shortest=False)
    with pytest.raises(InvalidInputError, match="samples: must be an integer"):
        m.sample(samples)


def test_too_many_samples_refused_up_front():
    m = RouteMotion(GOOD, shortest=False)
    with pytest.raises(TooLargeError, match=r"10000000000000 samples need about .* GB"):
        m.sample(10**13)
    with pytest.raises(TooLargeError, match="GB"):
        m.sample_times(10**12, fmt=".json")


def test_misc_bad_arguments():
    m = RouteMotion(GOOD, shortest=False)
    with pytest.raises(InvalidInputError, match="frame"):
        m.angular_velocity([0.5], frame="inertial")
    with pytest.raises(InvalidInputError, match="derivative"):
        time_law(0.5, derivative=4)
    with pytest.raises(InvalidInputError, match=r"shape \(3,\) or \(m, 3\)"):
        m.points([0.5], [1.0, 2.0])
    with pytest.raises(InvalidInputError, match=r"\(\.\.\., 4\)"):
        matrix_from_quaternion([1.0, 0.0, 0.0])


def test_sample_shapes_and_scalar_times():
    m = paper_motion()
    assert m.quaternions(0.5).shape == (4,)
    assert m.matrices(np.zeros((2, 3))).shape == (2, 3, 3, 3)
    assert m.angular_velocity([]).shape == (0, 3)
    s = m.sample(12)
    np.testing.assert_array_equal(s.t, m.times)
    assert s.table().shape == (12, len(ip.COLUMNS) + 2) and s.columns[-2:] == ("node", "at_node")


def test_time_law_properties():
    s = np.linspace(0, 1, 1001)
    f, f1, f2 = time_law(s), time_law(s, 1), time_law(s, 2)
    np.testing.assert_allclose(f1[1:-1], np.gradient(f, s)[1:-1], atol=1e-5)
    np.testing.assert_allclose(f2[1:-1], np.gradient(f1, s)[1:-1], atol=1e-3)
    assert (f[0], f[-1], f1[0], f1[-1], f2[0], f2[-1]) == (0, 1, 0, 0, 0, 0)
    assert np.all(np.diff(f) > 0)


# ------------------------------------------------------------------------- sample files
@pytest.mark.parametrize("suffix", [".csv", ".npz", ".json"])
def test_write_samples_round_trip(tmp_path, suffix):
    m = paper_motion()
    s = m.sample(23)
    path = tmp_path / f"out{suffix}"
    write_samples(s, path, motion=m)
    if suffix == ".csv":
        lines = path.read_text().splitlines()
        assert lines[0] == ",".join(s.columns) and s.columns[:23] == ip.COLUMNS
        table = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
        np.testing.assert_array_equal(table, s.table())  # repr round-trips exactly
    elif suffix == ".npz":
        with np.load(path, allow_pickle=False) as z:
            np.testing.assert_array_equal(z["q"], s.quaternions)
            np.testing.assert_array_equal(z["R"], s.matrices)
            np.testing.assert_array_equal(z["omega"], s.angular_velocity)
            np.testing.assert_array_equal(z["nodes"], m.nodes)
            np.testing.assert_array_equal(z["omega_body"], s.body_angular_velocity)
            np.testing.assert_array_equal(z["alpha"], s.angular_acceleration)
            assert list(z["columns"]) == list(s.columns) and str(z["mode"]) == "rest"
            np.testing.assert_array_equal(z["node"], s.node)
    else:
        obj = json.loads(path.read_text())
        assert obj["schema"] == "routesearch.samples/3"
        assert obj["node_times"] == m.times.tolist() and obj["law"] == "quintic"
        np.testing.assert_array_equal(np.array(obj["q"]), s.quaternions)
        np.testing.assert_array_equal(np.array(obj["omega"]), s.angular_velocity)
        np.testing.assert_array_equal(np.array(obj["alpha"]), s.angular_acceleration)
    with pytest.raises(OutputExistsError):
        write_samples(s, path)
    write_samples(s, path, force=True)


def test_write_samples_unknown_suffix(tmp_path):
    m = paper_motion()
    with pytest.raises(InvalidInputError, match=r"use \.csv, \.npz or \.json"):
        write_samples(m.sample(3), tmp_path / "x.txt")
    assert not list(tmp_path.iterdir())


# ----------------------------------------------------------------------------------- CLI
@pytest.fixture
def route_file(tmp_path):
    from routesearch.io.routefile import route_from_labels, save_route

    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    return save_route(r, tmp_path / "route.json")


def run_cli(*args):
    from routesearch.cli.main import main

    try:
        return main([str(a) for a in args])
    except SystemExit as exc:  # argparse's own errors (one line, see cli._Parser)
        return exc.code


def test_cli_writes_csv(route_file, tmp_path, capsys):
    out = tmp_path / "s.csv"
    assert run_cli("interpolate", route_file, "--duration", 11, "--samples", 45, "-o", out) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == ",".join(ip.COLUMNS + ("node", "at_node")) and len(lines) == 46
    table = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    np.testing.assert_array_equal(table, paper_motion(11.0).sample(45).table())
    assert "45 samples" in capsys.readouterr().out
    # refuses to overwrite, then overwrites with --force
    assert run_cli("interpolate", route_file, "--duration", 11, "--samples", 5, "-o", out) == 2
    assert "exists" in capsys.readouterr().err
    assert len(out.read_text().splitlines()) == 46
    args = ("interpolate", route_file, "--duration", 11, "--samples", 5, "-o", out, "--force")
    assert run_cli(*args) == 0
    assert len(out.read_text().splitlines()) == 6


def test_cli_times_and_shortest(route_file, tmp_path):
    out = tmp_path / "s.npz"
    times = ",".join(str(x) for x in np.cumsum([0] + [1, 2] * 5 + [1]))
    args = ("interpolate", route_file, "--times", times, "--samples", "1e2", "--shortest")
    assert run_cli(*args, "-o", out) == 0
    with np.load(out) as z:
        np.testing.assert_array_equal(z["node_times"], np.cumsum([0] + [1, 2] * 5 + [1]))
        assert bool(z["shortest"]) and z["t"].shape == (100,)


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--duration", "-3", "--samples", "10"], "--duration: must be a positive"),
        (["--duration", "nan", "--samples", "10"], "--duration: must be a positive"),
        (["--duration", "11", "--samples", "1"], "--samples: must be an integer >= 2"),
        (["--duration", "11", "--samples", "1e15"], "GB of memory"),
        (["--samples", "10"], "give --duration"),
        (["--times", "0,1,2", "--samples", "10"], "expected 12 node times"),
        (["--times", "0,1,x", "--samples", "10"], "--times"),
        (["--times", ",".join(["0"] * 12), "--samples", "10"], "strictly increasing"),
        (["--duration", "11", "--samples", "10", "-o", "{tmp}/x.txt"], "unknown format"),
        (["--duration", "11", "--samples", "10", "-o", "{tmp}/no/x.csv"], "does not exist"),
    ],
)
def test_cli_bad_arguments(route_file, tmp_path, capsys, extra, match):
    extra = [x.format(tmp=tmp_path) for x in extra]
    if "-o" not in extra:
        extra += ["-o", tmp_path / "out.csv"]
    assert run_cli("interpolate", route_file, *extra) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1, err
    assert not (tmp_path / "out.csv").exists()


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda d: d.pop("quaternions"), "quaternions"),
        (lambda d: d["quaternions"][3].__setitem__(0, 0.9), "norm"),
        (
            lambda d: d.update(labels=d["labels"][:1], quaternions=d["quaternions"][:1]),
            "accepted: at least 2 items",
        ),
        (lambda d: d.update(times=[float(x) for x in range(12)][::-1]), "times"),
    ],
)
def test_cli_malformed_route_files(route_file, tmp_path, capsys, mutate, match):
    data = json.loads(Path(route_file).read_text())
    mutate(data)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    out = tmp_path / "out.csv"
    assert run_cli("interpolate", bad, "--duration", 11, "--samples", 10, "-o", out) == 2
    err = capsys.readouterr().err
    assert err.startswith("routesearch: error:") and match in err and err.count("\n") == 1
    assert not out.exists()


def test_cli_notes_long_way_steps(tmp_path, capsys):
    from routesearch.io.routefile import route_from_labels, save_route

    # λ(1) -> λ(2) -> λ(9): the representatives λ(2)·λ(9) = -1/2, the long way as given
    path = save_route(route_from_labels([1, 2, 9], "24-cell", "quotient"), tmp_path / "r.json")
    out = tmp_path / "s.npz"
    # a quotient-metric route moves the short way by default
    assert run_cli("interpolate", path, "-T", 2, "-n", 5, "-o", out) == 0
    assert capsys.readouterr().err == ""
    assert run_cli("interpolate", path, "-T", 2, "-n", 5, "-o", out, "--force", "--as-given") == 0
    assert "1 of 2 steps" in capsys.readouterr().err
    assert run_cli("interpolate", path, "-T", 2, "-n", 5, "-o", out, "--force", "--shortest") == 0
    assert capsys.readouterr().err == ""
    # the same route under the paper metric uses its quaternions as given by default
    paper = save_route(route_from_labels([1, 2, 9], "24-cell", "paper"), tmp_path / "p.json")
    assert run_cli("interpolate", paper, "-T", 2, "-n", 5, "-o", out, "--force") == 0
    assert "1 of 2 steps" in capsys.readouterr().err


def test_from_route_closed_and_with_times():
    from routesearch.io.routefile import route_from_labels

    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper", closed=True)
    m = RouteMotion.from_route(r, shortest=False, duration=12.0)
    assert len(m) == 13
    np.testing.assert_array_equal(m.quaternions(12.0), m.nodes[0])
    np.testing.assert_allclose(m.arc_angles[-1], np.pi / 2)  # λ(4)·λ(1) = 0
    r.times = np.arange(12.0) * 2
    with pytest.raises(InvalidInputError, match="closing step"):
        RouteMotion.from_route(r, shortest=False)
    with pytest.raises(InvalidInputError, match="ends before"):
        RouteMotion.from_route(r, shortest=False, duration=22.0)
    m = RouteMotion.from_route(r, shortest=False, duration=24.0)
    np.testing.assert_array_equal(m.times, np.arange(13.0) * 2)
    r.closed = False
    m = RouteMotion.from_route(r, shortest=True)
    np.testing.assert_array_equal(m.times, np.arange(12.0) * 2)
    with pytest.raises(InvalidInputError, match="disagrees"):
        RouteMotion.from_route(r, shortest=True, duration=5.0)

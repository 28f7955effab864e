"""Bad (and a few well-formed) input files for the command-line tests, generated on demand.

``make(d, name)`` creates the fixture ``name`` in directory ``d``; nothing is committed. The
accepted orientation files all hold the same five orientations :data:`FIVE`, in different forms,
so every accepted form must give the same route.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np

from routesearch.io.routefile import route_from_labels, save_route

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


def _random_quaternions(n: int, seed: int) -> np.ndarray:
    q = np.random.default_rng(seed).normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    q[q[:, 0] < 0] *= -1
    return q


FIVE = _random_quaternions(5, 16)


def _csv(rows, header=None) -> str:
    lines = [] if header is None else [header]
    lines += [",".join(repr(float(x)) for x in r) for r in rows]
    return "\n".join(lines) + "\n"


def _npy(path: Path, arr) -> None:
    np.save(path, np.asarray(arr), allow_pickle=True)


def _npy_header_only(path: Path, shape, dtype="<f8") -> None:
    header = {"descr": dtype, "fortran_order": False, "shape": shape}
    text = repr(header)
    pad = 64 - (10 + len(text) + 1) % 64
    body = (text + " " * pad + "\n").encode("latin1")
    path.write_bytes(b"\x93NUMPY\x01\x00" + len(body).to_bytes(2, "little") + body + b"\0" * 64)


def _matrices(q: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()


def _route_dict(**changes) -> dict:
    d = route_from_labels(PAPER_ROUTE, "24-cell", "paper").to_dict()
    d.update(changes)
    return d


def _write_json_text(path: Path, obj) -> None:
    path.write_text(json.dumps(obj))


def _sparse(path: Path, size: int = 65 * 1024 * 1024) -> None:
    with open(path, "wb") as fh:
        fh.truncate(size)


def _orientation_builders() -> dict:
    five = FIVE
    b = {
        # accepted forms of the same five orientations
        "q_good.csv": lambda p: p.write_text(_csv(five, "w,x,y,z")),
        "q_headerless.csv": lambda p: p.write_text(_csv(five)),
        "q_bom.csv": lambda p: p.write_text("\ufeff" + _csv(five, "w,x,y,z"), encoding="utf-8"),
        "q_xyzw.csv": lambda p: p.write_text(
            _csv(np.c_[np.arange(5), five[:, [1, 2, 3, 0]]], "id,x,y,z,w")
        ),
        "q_zwyx.csv": lambda p: p.write_text(_csv(five[:, [3, 0, 2, 1]], "z,w,y,x")),
        "q_samplecols.csv": lambda p: p.write_text(
            _csv(np.c_[np.arange(5.0), five, np.zeros((5, 3))], "t,q_w,q_x,q_y,q_z,a,b,c")
        ),
        "q_scalarlast.csv": lambda p: p.write_text(_csv(five[:, [1, 2, 3, 0]])),
        "q_good.npy": lambda p: _npy(p, five),
        "q_scalarlast.npy": lambda p: _npy(p, five[:, [1, 2, 3, 0]]),
        "q_good.json": lambda p: p.write_text(json.dumps({"quaternions": five.tolist()})),
        "q_sign.csv": lambda p: p.write_text(_csv(five * np.array([[1], [-1], [1], [-1], [1]]))),
        "q_comments.csv": lambda p: p.write_text("# my plan\n" + _csv(five, "w,x,y,z")),
        "q_nonunit.csv": lambda p: p.write_text(_csv(five * 1.1, "w,x,y,z")),
        "m_good.npy": lambda p: _npy(p, _matrices(five)),
        "m_good9.npy": lambda p: _npy(p, _matrices(five).reshape(5, 9)),
        "m_good.csv": lambda p: p.write_text(_csv(_matrices(five).reshape(5, 9))),
        "m_header.csv": lambda p: p.write_text(
            _csv(
                _matrices(five).reshape(5, 9),
                ",".join(f"R{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),
            )
        ),
        "e_zyz_deg.csv": lambda p: p.write_text(_csv(_euler(five, "ZYZ", True))),
        "e_xyz.npy": lambda p: _npy(p, _euler(five, "xyz", False)),
        # refused
        "q_antipodal.csv": lambda p: p.write_text(_csv(np.vstack([five, -five[2:3]]), "w,x,y,z")),
        "q_exactdup.csv": lambda p: p.write_text(_csv(np.vstack([five, five[1:2]]), "w,x,y,z")),
        "q_near.csv": lambda p: p.write_text(_csv(np.vstack([five, _nudge(five[3], 1e-13)]))),
        "q_one.csv": lambda p: p.write_text(_csv(five[:1], "w,x,y,z")),
        "q_two.csv": lambda p: p.write_text(_csv(five[:2], "w,x,y,z")),
        "q_zero.csv": lambda p: p.write_text(_csv(np.vstack([five, np.zeros(4)]))),
        "q_nan.csv": lambda p: p.write_text("w,x,y,z\n1,0,0,0\nnan,0,0,0\n"),
        "q_inf.csv": lambda p: p.write_text("w,x,y,z\n1,0,0,0\ninf,0,0,0\n"),
        "q_text.csv": lambda p: p.write_text("a,b,c,d\n1,2,3,4\n"),
        "q_words.csv": lambda p: p.write_text("1,0,0,0\none,two,three,four\n"),
        "q_3col.csv": lambda p: p.write_text("1,0,0\n0,1,0\n"),
        "q_ragged.csv": lambda p: p.write_text("1,0,0,0\n0,1,0\n"),
        "q_empty.csv": lambda p: p.write_text(""),
        "q_onlycomments.csv": lambda p: p.write_text("# nothing\n# here\n"),
        "q_binary.csv": lambda p: p.write_bytes(bytes(range(256)) * 4),
        "q_latin1.csv": lambda p: p.write_bytes("w,x,y,z\n1,0,0,0 # é\n".encode("latin1")),
        "q_bigint.csv": lambda p: p.write_text("w,x,y,z\n" + "9" * 400 + ",0,0,0\n0,1,0,0\n"),
        "q_deep.json": lambda p: p.write_text("[" * 100_000 + "]" * 100_000),
        "q_bigint.json": lambda p: p.write_text("[[" + "1" * 400 + ",0,0,0],[0,1,0,0]]"),
        "q_bigfloat.json": lambda p: p.write_text("[[1e400,0,0,0],[0,1,0,0]]"),
        "q_nan.json": lambda p: p.write_text("[[NaN,0,0,0],[0,1,0,0]]"),
        "q_string.json": lambda p: p.write_text('{"quaternions": "1,0,0,0"}'),
        "q_bool.json": lambda p: p.write_text(
            "[[true,false,false,false],[false,true,false,false]]"
        ),
        "q_huge.npy": lambda p: _npy_header_only(p, (10**12, 4)),
        "q_truncated.npy": lambda p: _npy_header_only(p, (500, 4)),
        "q_complex.npy": lambda p: _npy(p, five.astype(complex) + 1j),
        "q_datetime.npy": lambda p: _npy(p, np.arange(20).reshape(5, 4).astype("datetime64[s]")),
        "q_object.npy": lambda p: _npy(p, np.array([[1, 0, 0, 0], [0, 1, 0, 0]], dtype=object)),
        "q_bool.npy": lambda p: _npy(p, np.eye(4, dtype=bool)),
        "q_str.npy": lambda p: _npy(p, np.array([["1", "0", "0", "0"], ["0", "1", "0", "0"]])),
        "q_shape3.npy": lambda p: _npy(p, five[:, :3]),
        "q_shape3d.npy": lambda p: _npy(p, five.reshape(5, 2, 2)),
        "q_garbage.npy": lambda p: p.write_bytes(b"\x93NUMPY garbage" * 10),
        "q_1100.csv": lambda p: p.write_text(_csv(_random_quaternions(1100, 3), "w,x,y,z")),
        "q_sparse.csv": _sparse,
        "q_unknown.xyz": lambda p: p.write_text(_csv(five)),
        "m_notrot.npy": lambda p: _npy(p, _matrices(five) * 1.01),
        "m_reflect.npy": lambda p: _npy(p, _matrices(five) * -1),
        "m_8col.csv": lambda p: p.write_text(_csv(_matrices(five).reshape(5, 9)[:, :8])),
    }
    return b


def _nudge(q: np.ndarray, arc: float) -> np.ndarray:
    v = np.array([0.0, 0.0, 0.0, 1.0]) - q[3] * q
    v /= np.linalg.norm(v)
    return np.cos(arc) * q + np.sin(arc) * v


def _euler(q: np.ndarray, seq: str, degrees: bool) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_euler(seq, degrees=degrees)


def given_route(route_dict: dict, drop: int | None = None) -> dict:
    """The file of a route given by hand (no solver claims, no steps stated), with label
    ``drop`` left out of it (its length recomputed, so only the coverage is wrong)."""
    d = dict(route_dict)
    keep = [k for k, x in enumerate(d["labels"]) if x != drop]
    q = np.asarray(d["quaternions"])[keep]
    arcs = np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", q[:-1], q[1:])), -1, 1))
    d.update(
        labels=[d["labels"][k] for k in keep],
        quaternions=q.tolist(),
        length=float(arcs.sum()),
        status="GIVEN",
        lower_bound=None,
        gap=None,
        proof=None,
    )
    for field in ("steps", "motion", "length_symbol"):
        d.pop(field, None)
    return d


def _hopf_route(drop: int | None = None, anonymous: bool = False):
    def build(p: Path) -> None:
        from routesearch.core.grids import grid_set

        s = grid_set("hopf:0")
        d = given_route(route_from_labels(list(range(1, len(s) + 1)), s).to_dict(), drop)
        if anonymous:
            del d["grid"]
        _write_json_text(p, d)

    return build


def _custom_route(n: int, seed: int, late_duplicate: bool = False) -> dict:
    q = _random_quaternions(n, seed)
    d = route_from_labels(list(range(1, n + 1)), q).to_dict()
    if late_duplicate:
        d["labels"][-1] = d["labels"][n // 3]
        d["quaternions"][-1] = d["quaternions"][n // 3]
    return d


def _route_builders() -> dict:
    def tamper(**ch):
        return lambda p: _write_json_text(p, _route_dict(**ch))

    def tampered_steps(p):
        d = _route_dict()
        d["steps"][3]["to"] = 99
        d["steps"][4]["angle"] = 0.001
        _write_json_text(p, d)

    def worse_route_claims_optimal(p):
        # a valid route through all twelve, longer than the optimum 11π/3, claiming OPTIMAL
        r = route_from_labels(list(range(1, 13)), "24-cell", "paper")
        d = r.to_dict()
        d.update(status="OPTIMAL", lower_bound=d["length"], gap=0.0, proof="trust me")
        _write_json_text(p, d)

    def big_number(field):
        def build(p):
            text = json.dumps(_route_dict())
            key = {"length": '"length": ', "q": '"quaternions": [[', "t": '"times": '}[field]
            if field == "t":
                text = text.replace('"times": null', '"times": [' + "9" * 400 + "]")
            else:
                i = text.index(key) + len(key)
                j = i + text[i:].index(",")
                text = text[:i] + "1" + "0" * 400 + text[j:]
            p.write_text(text)

        return build

    b = {
        "route.json": lambda p: save_route(route_from_labels(PAPER_ROUTE, "24-cell", "paper"), p),
        "r5.json": lambda p: save_route(route_from_labels([1, 2, 3, 4, 5], FIVE, "quotient"), p),
        "r_empty.json": lambda p: p.write_text(""),
        "r_garbage.json": lambda p: p.write_text("{not json"),
        "r_binary.json": lambda p: p.write_bytes(bytes(range(256)) * 8),
        "r_latin1.json": lambda p: p.write_bytes('{"schema": "é"}'.encode("latin1")),
        "r_array.json": lambda p: p.write_text("[]"),
        "r_deep.json": lambda p: p.write_text("[" * 100_000 + "]" * 100_000),
        "r_deepobj.json": lambda p: p.write_text('{"a":' * 50_000 + "1" + "}" * 50_000),
        "r_nan.json": lambda p: p.write_text(json.dumps(_route_dict()).replace("0.5", "NaN", 1)),
        "r_schema.json": tamper(schema="routesearch.route/99"),
        "r_metric.json": tamper(metric="euclid"),
        "r_bigq.json": big_number("q"),
        "r_biglen.json": big_number("length"),
        "r_bigtimes.json": big_number("t"),
        "r_label30.json": tamper(labels=[10**30] + PAPER_ROUTE[1:]),
        "r_labelneg.json": tamper(labels=[-1] + PAPER_ROUTE[1:]),
        "r_label30custom.json": tamper(labels=[10**30] + PAPER_ROUTE[1:], polytope=None),
        "r_polytope.json": tamper(polytope="dodecahedron"),
        "r_lenmismatch.json": tamper(length=1.0),
        "r_times_dec.json": tamper(times=list(range(12, 0, -1))),
        "r_times_short.json": tamper(times=[0, 1, 2]),
        "r_labels_short.json": tamper(labels=PAPER_ROUTE[:5]),
        "r_dup_label.json": tamper(labels=PAPER_ROUTE[:-1] + [1]),
        "r_sparse.json": _sparse,
        "r_dup_late.json": lambda p: _write_json_text(p, _custom_route(20_000, 5, True)),
        "r_big.json": lambda p: _write_json_text(p, _custom_route(20_000, 6)),
        # tampered claims: structurally fine, the claims are false (validate: exit 1)
        "c_optimal_longer.json": worse_route_claims_optimal,
        "c_steps.json": tampered_steps,
        "c_lb_above.json": tamper(lower_bound=20.0, gap=-8.48),
        "c_gap.json": tamper(status="OPTIMAL", gap=10.5),
        "c_optimal_no_bound.json": tamper(status="OPTIMAL", lower_bound=1.0, gap=10.5),
        "c_status.json": tamper(status="PROVED"),
        # routes of a grid (hopf:0, 72 orientations): whole, a node dropped, and without the
        # grid field (as files were written before they recorded it)
        "g_hopf.json": _hopf_route(),
        "g_hopf_drop.json": _hopf_route(drop=6),
        "g_hopf_drop_anon.json": _hopf_route(drop=6, anonymous=True),
    }
    return b


BUILDERS = {**_orientation_builders(), **_route_builders()}


def _special(d: Path, name: str) -> bool:
    p = d / name
    kind = name.split(".")[0].split("_", 1)[-1]
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "devzero":
        p.symlink_to("/dev/zero")
    elif kind == "devnull":
        p.symlink_to("/dev/null")
    elif kind == "dir":
        p.mkdir()
    elif kind == "loop":
        p.symlink_to(p.name)
    elif kind == "missing":
        pass
    else:
        return False
    return True


_CACHE: dict[str, Path] = {}


def make(d: Path, name: str) -> Path:
    """Create fixture ``name`` in ``d`` (special kinds: ``*_fifo.*``, ``*_devzero.*``, ...).

    Regular fixtures are built once per session and copied (the 20,000-node routes take
    seconds to build); sparse ones are built in place (a copy would fill them).
    """
    import shutil
    import tempfile

    d = Path(d)
    p = d / name
    if p.exists() or p.is_symlink():
        return p
    if _special(d, name):
        return p
    if "sparse" in name:
        BUILDERS[name](p)
        return p
    if name not in _CACHE:
        if "" not in _CACHE:
            import atexit

            _CACHE[""] = Path(tempfile.mkdtemp(prefix="bad-inputs-"))
            atexit.register(shutil.rmtree, _CACHE[""], ignore_errors=True)
        BUILDERS[name](_CACHE[""] / name)
        _CACHE[name] = _CACHE[""] / name
    shutil.copyfile(_CACHE[name], p)
    return p


#: Special files (FIFOs, devices, directories, loops, missing paths) made by :func:`make`.
SPECIAL = re.compile(r"^x_(fifo|devzero|devnull|dir|loop|missing)\.")


def needs(argv: list[str]) -> list[str]:
    """The fixtures of :func:`make` that ``argv`` names."""
    return [a for a in argv if a in BUILDERS or SPECIAL.match(a)]

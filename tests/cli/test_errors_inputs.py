"""Bad orientation files and route files against every reader.

Each case runs the real command in a forked child (see ``cli_harness``) and asserts the
contract: a refused input exits 2 with exactly one stderr line and no traceback, within a time
and memory bound, and leaves the directory as it was; an accepted form exits 0; a route file
whose claims are false is a verdict (exit 1), not a crash.
"""

from __future__ import annotations

import pytest
from bad_inputs import SPECIAL, make, needs
from cli_harness import assert_contract, case, run_forked, snapshot

# ----------------------------------------------------------------------- orientation files
#: accepted forms: all hold the same five orientations (bad_inputs.FIVE)
ACCEPTED = [
    ("q_good.csv", ["-q", "{f}"]),
    ("q_headerless.csv", ["-q", "{f}", "--scalar-first"]),
    ("q_comments.csv", ["-q", "{f}"]),
    ("q_sign.csv", ["-q", "{f}", "--scalar-first"]),
    ("q_good.npy", ["-q", "{f}", "--scalar-first"]),
    ("q_good.json", ["-q", "{f}"]),
    ("q_bom.csv", ["-q", "{f}"]),
    ("q_xyzw.csv", ["-q", "{f}"]),
    ("q_zwyx.csv", ["-q", "{f}"]),
    ("q_samplecols.csv", ["-q", "{f}"]),
    ("q_scalarlast.csv", ["-q", "{f}", "--scalar-last"]),
    ("q_scalarlast.npy", ["-q", "{f}", "--scalar-last"]),
    ("q_nonunit.csv", ["-q", "{f}", "--normalize"]),
    ("m_good.npy", ["--matrices", "{f}"]),
    ("m_good9.npy", ["--matrices", "{f}"]),
    ("m_good.csv", ["--matrices", "{f}"]),
    ("m_header.csv", ["--matrices", "{f}"]),
    ("e_zyz_deg.csv", ["--euler", "ZYZ", "{f}", "--degrees"]),
    ("e_xyz.npy", ["--euler", "xyz", "{f}"]),
]

REFUSED = [
    ("q_headerless.csv", ["-q", "{f}"]),  # no names: the order must be said
    ("q_good.npy", ["-q", "{f}"]),
    ("q_nonunit.csv", ["-q", "{f}"]),
    ("q_antipodal.csv", ["-q", "{f}"]),
    ("q_exactdup.csv", ["-q", "{f}"]),
    ("q_near.csv", ["-q", "{f}"]),
    ("q_one.csv", ["-q", "{f}"]),
    ("q_zero.csv", ["-q", "{f}", "--normalize"]),
    ("q_nan.csv", ["-q", "{f}"]),
    ("q_inf.csv", ["-q", "{f}"]),
    ("q_text.csv", ["-q", "{f}"]),
    ("q_words.csv", ["-q", "{f}"]),
    ("q_3col.csv", ["-q", "{f}"]),
    ("q_ragged.csv", ["-q", "{f}"]),
    ("q_empty.csv", ["-q", "{f}"]),
    ("q_onlycomments.csv", ["-q", "{f}"]),
    ("q_binary.csv", ["-q", "{f}"]),
    ("q_latin1.csv", ["-q", "{f}"]),
    ("q_bigint.csv", ["-q", "{f}"]),
    ("q_deep.json", ["-q", "{f}"]),
    ("q_bigint.json", ["-q", "{f}"]),
    ("q_bigfloat.json", ["-q", "{f}"]),
    ("q_nan.json", ["-q", "{f}"]),
    ("q_string.json", ["-q", "{f}"]),
    ("q_bool.json", ["-q", "{f}"]),
    ("q_huge.npy", ["-q", "{f}"]),
    ("q_truncated.npy", ["-q", "{f}"]),
    ("q_complex.npy", ["-q", "{f}"]),
    ("q_datetime.npy", ["-q", "{f}"]),
    ("q_object.npy", ["-q", "{f}"]),
    ("q_bool.npy", ["-q", "{f}"]),
    ("q_str.npy", ["-q", "{f}"]),
    ("q_shape3.npy", ["-q", "{f}"]),
    ("q_shape3d.npy", ["-q", "{f}"]),
    ("q_garbage.npy", ["-q", "{f}"]),
    ("q_sparse.csv", ["-q", "{f}"]),
    ("q_unknown.xyz", ["-q", "{f}"]),
    ("q_good.csv", ["-q", "{f}", "--scalar-last"]),  # a header names the columns
    ("x_fifo.csv", ["-q", "{f}"]),
    ("x_devzero.csv", ["-q", "{f}"]),
    ("x_devnull.csv", ["-q", "{f}"]),
    ("x_dir.csv", ["-q", "{f}"]),
    ("x_loop.csv", ["-q", "{f}"]),
    ("x_missing.csv", ["-q", "{f}"]),
    ("x_fifo.npy", ["-q", "{f}"]),
    ("x_devzero.npy", ["-q", "{f}"]),
    ("m_notrot.npy", ["--matrices", "{f}"]),
    ("m_reflect.npy", ["--matrices", "{f}"]),
    ("m_8col.csv", ["--matrices", "{f}"]),
    ("q_good.npy", ["--matrices", "{f}"]),
    ("e_zyz_deg.csv", ["--euler", "ZYQ", "{f}"]),
    ("e_zyz_deg.csv", ["--euler", "ZYZX", "{f}"]),
    ("e_zyz_deg.csv", ["--euler", "zYz", "{f}"]),
    ("x_fifo.csv", ["--matrices", "{f}"]),
    ("x_devzero.csv", ["--euler", "xyz", "{f}"]),
]

COMMANDS = {
    "solve": (["solve"], ["--time-limit", "20"]),
    "enumerate": (["enumerate"], ["--count-only"]),
    "estimate": (["estimate"], ["-n", "50"]),
    "validate": (["validate", "r5.json"], []),
}


def _key(fixture: str, opts: list[str]) -> str:
    return " ".join([fixture, *(o for o in opts if o not in ("-q", "{f}"))])


#: Every kind runs against solve and validate; enumerate and estimate share their reader
#: (cli.inputs.orientation_source), so they run a representative subset (keeps the suite fast).
SUBSET = {
    "q_good.csv", "q_bom.csv", "q_xyzw.csv", "q_good.npy", "m_good.npy", "e_zyz_deg.csv",
    "q_nonunit.csv", "q_antipodal.csv", "q_near.csv", "q_deep.json", "q_bigint.json",
    "q_huge.npy", "q_complex.npy", "q_sparse.csv", "x_devzero.csv", "x_dir.csv",
}  # fmt: skip


def _orientation_cases():
    out = []
    for expect, table in (("ok", ACCEPTED), ("refuse", REFUSED)):
        for fixture, opts in table:
            for cmd, (head, tail) in COMMANDS.items():
                if cmd in ("enumerate", "estimate") and fixture not in SUBSET:
                    continue
                argv = head + [fixture if o == "{f}" else o for o in opts] + tail
                out.append(case(argv, expect, f"{cmd}:{expect}:{_key(fixture, opts)}"))
    return out


def run_case(tmp_path, argv, expect, *, timeout=15.0):
    d = tmp_path / "case"
    d.mkdir()
    for name in needs(argv):
        make(d, name)
    slow_special = any(SPECIAL.match(a) for a in argv)
    before = snapshot(d)
    o = run_forked(argv, d, timeout=3.0 if slow_special else timeout)
    if expect == "refuse":
        assert_contract(o, 2)
        assert snapshot(d) == before, "a file appeared or changed"
    elif expect == "invalid":
        assert_contract(o, 1, lines=0)
        assert b"INVALID" in o.out, o.describe()
        assert snapshot(d) == before
    else:
        assert_contract(o, 0, lines=None)
        assert not [k for k in snapshot(d) if k.endswith(".part")]
    return o


@pytest.mark.parametrize("argv, expect", _orientation_cases())
def test_orientation_file(tmp_path, argv, expect):
    run_case(tmp_path, argv, expect)


# ------------------------------------------------------------------------------ route files
ROUTES_REFUSED = [
    "r_empty.json",
    "r_garbage.json",
    "r_binary.json",
    "r_latin1.json",
    "r_array.json",
    "r_deep.json",
    "r_deepobj.json",
    "r_nan.json",
    "r_schema.json",
    "r_metric.json",
    "r_bigq.json",
    "r_biglen.json",
    "r_bigtimes.json",
    "r_label30.json",
    "r_labelneg.json",
    "r_label30custom.json",
    "r_polytope.json",
    "r_times_dec.json",
    "r_times_short.json",
    "r_labels_short.json",
    "r_dup_label.json",
    "r_sparse.json",
    "r_dup_late.json",
    "c_status.json",
    "x_fifo.json",
    "x_devzero.json",
    "x_devnull.json",
    "x_dir.json",
    "x_loop.json",
    "x_missing.json",
]
CLAIMS_FALSE = [
    "r_lenmismatch.json",
    "c_optimal_longer.json",
    "c_steps.json",
    "c_lb_above.json",
    "c_gap.json",
    "c_optimal_no_bound.json",
]


def _route_cases():
    out = []
    for cmd, head, tail in (
        ("validate", ["validate"], []),
        ("interpolate", ["interpolate"], ["-n", "10", "-T", "5", "-o", "s.csv"]),
    ):
        for fixture in ROUTES_REFUSED + (["r_lenmismatch.json"] if cmd == "interpolate" else []):
            out.append(case(head + [fixture] + tail, "refuse", f"{cmd}:{fixture}"))
        out.append(case(head + ["r_big.json"] + tail, "ok", f"{cmd}:ok:r_big.json"))
    for fixture in CLAIMS_FALSE:
        out.append(case(["validate", fixture], "invalid", f"validate:invalid:{fixture}"))
    for fixture in ("route.json", "r5.json"):
        out.append(case(["validate", fixture], "ok", f"validate:ok:{fixture}"))
    out.append(case(["validate", "r5.json", "-q", "q_good.csv"], "ok", "validate:ok:r5 -q"))
    # coverage of grid routes: checked against the grid the file names, or the one given
    for argv, expect in (
        (["g_hopf.json"], "ok"),
        (["g_hopf.json", "--grid", "hopf:0"], "ok"),
        (["g_hopf_drop.json"], "invalid"),
        (["g_hopf_drop_anon.json", "--grid", "hopf:0"], "invalid"),
        (["g_hopf_drop_anon.json"], "ok"),  # no set to check coverage against: said so
        (["g_hopf.json", "--grid", "hopf:9"], "refuse"),
        (["g_hopf.json", "--grid", "hopf:0", "-q", "q_good.csv"], "refuse"),
    ):
        out.append(case(["validate", *argv], expect, f"validate-grid:{expect}:{' '.join(argv)}"))
    return out


@pytest.mark.parametrize("argv, expect", _route_cases())
def test_route_file(tmp_path, argv, expect):
    run_case(tmp_path, argv, expect)


# --------------------------------------------------------------------------- smallest sets
@pytest.mark.parametrize(
    "source, expect",
    [
        case(["-q", "q_two.csv"], "ok", "smallest-set:two orientations from a file"),
        case(["--grid", "random:2:5"], "ok", "smallest-set:two orientations of a grid"),
        case(["-q", "q_one.csv"], "refuse", "smallest-set:one orientation from a file"),
        case(["--grid", "random:1:1"], "refuse", "smallest-set:one orientation of a grid"),
    ],
)
def test_what_solve_accepts_it_can_read_back(tmp_path, source, expect):
    # one rule (core.orientations.MIN_ROUTE) for sets and route files: a one-orientation set
    # was solved and written to a file that validate then refused as "too short"
    run_case(tmp_path, ["solve", *source, "-o", "r.json"], expect)
    if expect == "ok":
        ref = source if source[0] == "-q" else []
        o = run_forked(["validate", "r.json", *ref], tmp_path / "case")
        assert_contract(o, 0, lines=0)
        assert b": valid " in o.out, o.describe()

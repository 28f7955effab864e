"""The report, checked as a reader would: files there, figures not blank, Table 1 right, stable.

Two fast builds (``fast=True``: no 600-/120-cell solves, no 120-cell figure, no GIF) are shared by
the module. Table 1 is checked against angles recomputed here from the 24-cell coordinates,
independently of the code that wrote the report.
"""

from __future__ import annotations

import itertools
import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from routesearch.cli.main import main
from routesearch.errors import OutputExistsError
from routesearch.study.paper import verify_table1
from routesearch.study.report import analysis as report_analysis
from routesearch.study.report import build as report

FIGURES = (
    "figures/table1_heatmap.png",
    "figures/quotient_graph_24cell.png",
    "figures/fig1_body_orientations.png",
    "figures/fig2_axis_traces_24cell.png",
    "figures/motion_profile_24cell.png",
)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "reports"
    b = report.build_report(out, fast=True, progress=False)
    return out, b


@pytest.fixture(scope="module")
def built_twice(tmp_path_factory, built):
    out2 = tmp_path_factory.mktemp("rep2") / "reports"
    report.build_report(out2, fast=True, progress=False)
    return built[0], out2


def test_files_listed_exist(built):
    out, b = built
    for rel in ["README.md", "index.html", "report.json", "manifest.json", "timings.json"]:
        assert rel in b.files
    for rel in b.files:
        assert (out / rel).is_file(), rel
    # Nothing of the staging area is left behind.
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


@pytest.mark.parametrize("rel", FIGURES)
def test_figures_not_blank_and_coloured(built, rel):
    import matplotlib.image as mpimg

    out, b = built
    needs_motion = rel not in FIGURES[:2]
    if needs_motion and "interpolate" in b.missing:
        pytest.skip("routesearch.motion.interpolate not available")
    img = mpimg.imread(out / rel)
    assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 300
    rgb = img[..., :3]
    assert rgb.std() > 0.05, "figure looks blank"
    # Distinct colours after quantising to 4 bits per channel: a plot with several hues.
    q = (rgb * 15).round().astype(int).reshape(-1, 3)
    assert len(np.unique(q @ np.array([256, 16, 1]))) >= 20
    # Saturated pixels (max - min channel) of at least two different dominant hues.
    sat = rgb.max(axis=-1) - rgb.min(axis=-1) > 0.35
    hues = set(np.argmax(rgb[sat], axis=-1).tolist())
    assert len(hues) >= 2


def test_axis_trace_figure_has_red_green_blue(built):
    import matplotlib.image as mpimg

    out, b = built
    if "interpolate" in b.missing:
        pytest.skip("routesearch.motion.interpolate not available")
    rgb = mpimg.imread(out / "figures/fig2_axis_traces_24cell.png")[..., :3]
    r, g, bl = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    # tab:red, tab:green, tab:blue each dominate some pixels (the three body axes, Fig. 2).
    assert ((r > 0.6) & (g < 0.3) & (bl < 0.3)).sum() > 100
    assert ((g > 0.45) & (r < 0.3) & (bl < 0.3)).sum() > 100
    assert ((bl > 0.55) & (r < 0.3) & (g < 0.6)).sum() > 100


def test_png_metadata_stripped(built):
    out, _ = built
    for rel in FIGURES:
        p = out / rel
        if p.exists():
            data = p.read_bytes()
            assert b"matplotlib" not in data and b"Software" not in data


def _independent_table1() -> np.ndarray:
    """Table 1 from the paper's listed coordinates, λ(3) = (0, 0, 1, 0), recomputed here."""
    h = 0.5
    lam = np.array(
        [
            [1, 0, 0, 0],
            [0, 1, 0, 0],
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [h, h, h, h],
            [h, -h, h, h],
            [h, h, -h, h],
            [h, h, h, -h],
            [h, -h, -h, h],
            [h, h, -h, -h],
            [h, -h, h, -h],
            [h, -h, -h, -h],
        ],
        dtype=float,
    )
    return np.arccos(np.clip(lam @ lam.T, -1, 1))


def _parse_symbol(s: str) -> float:
    s = s.strip().strip("*")
    if s == "0":
        return 0.0
    m = re.fullmatch(r"(\d*)π(?:/(\d+))?", s)
    assert m, s
    return (int(m.group(1) or 1) / int(m.group(2) or 1)) * np.pi


def test_markdown_has_table1_matching_independent_angles(built):
    out, _ = built
    md = (out / "README.md").read_text(encoding="utf-8")
    assert "Table 1" in md
    header = "| | " + " | ".join(f"λ({j})" for j in range(1, 13)) + " |"
    assert header.replace("| |", "|  |") in md or header in md
    section = md.split("## 3.")[1].split("## 4.")[0]
    rows = [ln for ln in section.splitlines() if re.match(r"^\| λ\(\d+\) \| [0π]", ln)]
    rows = [ln for ln in rows if ln.count("|") == 14]
    assert len(rows) == 12
    want = _independent_table1()
    for i, ln in enumerate(rows):
        cells = [c.strip() for c in ln.strip("|").split("|")][1:]
        for j in range(i + 1):
            assert abs(_parse_symbol(cells[j].split(" (printed")[0]) - want[i, j]) < 1e-9


def test_markdown_has_verdicts(built):
    out, _ = built
    md = (out / "README.md").read_text(encoding="utf-8")
    v = verify_table1()
    for line in v.verdict().splitlines():
        assert line in md
    assert "λ(3)" in md and "Verdict" in md
    # Sections in the order of the study.
    heads = re.findall(r"^## (\d)\. (.*)$", md, flags=re.M)
    assert [int(n) for n, _ in heads] == list(range(1, 10))
    words = [
        "Conventions",
        "polytopes",
        "Table 1",
        "quotient metric",
        "Optimal route",
        "optimal routes",
        "claims",
        "motion",
        "Benchmarks",
    ]
    for (_, title), word in zip(heads, words, strict=True):
        assert word in title


def test_quotient_disagreements_are_the_half_dot_cells(built):
    out, _ = built
    data = json.loads((out / "report.json").read_text(encoding="utf-8"))
    dis = {(d["row"], d["col"]) for d in data["quotient_table"]["disagreements"]}
    a = _independent_table1()
    expected = {
        (i + 1, j + 1)
        for i, j in itertools.combinations(range(12), 2)
        if abs(a[j, i] - 2 * np.pi / 3) < 1e-9
    }
    expected = {(max(p), min(p)) for p in expected}
    assert dis == expected and len(dis) > 0


def test_text_artifacts_byte_identical(built_twice):
    a, b = (report.text_artifacts(d) for d in built_twice)
    assert a.keys() == b.keys() and "README.md" in a and "index.html" in a
    for rel in a:
        assert a[rel] == b[rel], rel
    assert "timings.json" not in a


def test_no_absolute_paths_or_timestamps(built):
    out, _ = built
    for rel, data in report.text_artifacts(out).items():
        text = data.decode("utf-8")
        assert str(out) not in text and str(out.parent) not in text, rel
        assert not re.search(r"20\d\d-\d\d-\d\d[T ]\d\d:\d\d", text), rel


def test_manifest_hashes_match(built):
    import hashlib

    out, _ = built
    m = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    assert m["schema"] == report.MANIFEST_SCHEMA
    for rel, entry in m["files"].items():
        if entry["kind"] == "text":
            assert hashlib.sha256((out / rel).read_bytes()).hexdigest() == entry["sha256"]


def test_html_self_contained(built):
    out, _ = built
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "<table>" in html and "data:image/png;base64," in html
    assert 'src="figures/' not in html


def test_missing_module_says_not_yet_computed(monkeypatch, tmp_path):
    # sys.modules[name] = None makes the import fail, as if the module had not landed.
    monkeypatch.setitem(sys.modules, "routesearch.search.solve", None)
    ctx = report._Ctx(fast=True, writer=report._Writer(tmp_path, tmp_path, force=False, own=set()))
    text = report._sec_routes(ctx)
    assert "Not yet computed" in text and "solve" in ctx.missing
    assert "OPTIMAL" not in text


def test_refuses_foreign_file_then_force(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "README.md").write_text("mine\n")
    with pytest.raises(OutputExistsError, match="--force"):
        report.build_report(out, fast=True, progress=False)
    assert (out / "README.md").read_text() == "mine\n"
    assert sorted(p.name for p in out.iterdir()) == ["README.md"]


def test_cli_bad_output_dir(tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path / "no" / "such"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "does not exist" in err[0]


def test_audit_section_renders_every_claim(monkeypatch, tmp_path):
    # A stand-in audit module: the section must show each claim with its verdict, and the
    # summary must carry every claim that does not hold, replacing the report's own remark.
    from types import SimpleNamespace

    def claim(cid, verdict):
        d = {
            "id": cid,
            "claim": f"claim {cid}",
            "quote": "цитата",
            "paper_value": 12,
            "computed": 4848 if verdict != "holds" else 12,
            "verdict": verdict,
            "explanation": f"why {cid}",
        }
        return SimpleNamespace(**d, to_dict=lambda d=d: d)

    fake = SimpleNamespace(
        VERDICTS=("holds", "does not hold"),
        audit_claims=lambda: [claim("a", "holds"), claim("shortest_count", "does not hold")],
    )
    monkeypatch.setattr(
        report_analysis, "_optional", lambda name, *attrs: fake if name == "audit" else None
    )
    ctx = report._Ctx(fast=False, writer=report._Writer(tmp_path, tmp_path, force=False, own=set()))
    ctx.notes["shortest_count"] = "report's own remark"
    text = report._sec_audit(ctx)
    assert "1 holds, 1 does not hold" in text
    assert "| 2 | claim shortest_count | 12 | 4,848 | **does not hold** |" in text
    assert "> цитата" in text and "why a" in text
    summary = report._findings(ctx)
    assert "why shortest_count" in summary and "report's own remark" not in summary


def test_html_embeds_the_benchmark_figure_too(tmp_path):
    import shutil

    repo_reports = Path(__file__).resolve().parent.parent / "reports"
    if not (repo_reports / "benchmarks.json").is_file():
        pytest.skip("no committed benchmarks to quote")
    out = tmp_path / "reports"
    (out / "figures").mkdir(parents=True)
    for rel in ("benchmarks.md", "benchmarks.json", "figures/scaling.png"):
        shutil.copy(repo_reports / rel, out / rel)
    report.build_report(out, fast=True, progress=False)
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "Benchmarks" in html and 'src="figures/' not in html
    # the benchmark's own files are inputs: left exactly as they were
    assert (out / "benchmarks.json").read_bytes() == (repo_reports / "benchmarks.json").read_bytes()

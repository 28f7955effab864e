"""The report, checked as a reader would: files there, figures not blank, Table 1 right, stable.

Two fast builds (``fast=True``: no 600-/120-cell solves, no 120-cell figure, no GIF): the
session's ``fast_report`` (shared with the browser tests) and one more, for byte-identity.
Table 1 is checked against angles recomputed here from the 24-cell coordinates, independently
of the code that wrote the report.
"""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import numpy as np
import pytest
from helpers import build_fast_report

from routesearch.cli.main import main
from routesearch.errors import OutputExistsError
from routesearch.study.paper import verify_table1
from routesearch.study.report import build as report
from routesearch.study.report import claims as claims_section
from routesearch.study.report import findings
from routesearch.study.report.context import BuildContext, ReportWriter

FIGURES = (
    "figures/table1_heatmap.svg",
    "figures/quotient_graph_24cell.svg",
    "figures/fig1_body_orientations.svg",
    "figures/fig2_axis_traces_24cell.svg",
    "figures/motion_profile_24cell.svg",
)


pytestmark = pytest.mark.xdist_group("report")


@pytest.fixture(scope="module")
def built(fast_report):
    return fast_report


@pytest.fixture(scope="module")
def built_twice(tmp_path_factory, built):
    out2 = tmp_path_factory.mktemp("rep2") / "reports"
    build_fast_report(out2)
    return built[0], out2


def test_files_listed_exist(built):
    out, b = built
    for rel in ["README.md", "index.html", "report.json", "manifest.json", "timings.json"]:
        assert rel in b.files
    for rel in b.files:
        assert (out / rel).is_file(), rel
    # Nothing of the staging area is left behind.
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


def _svg_colours(svg: str) -> set[str]:
    return {c.lower() for c in re.findall(r"(?:stroke|fill)[:=]\s*\"?(#[0-9a-fA-F]{6})", svg)}


@pytest.mark.parametrize("rel", FIGURES)
def test_figures_are_drawn_svg_of_several_colours(built, rel):
    out, _ = built
    svg = (out / rel).read_text(encoding="utf-8")
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    width = float(re.search(r'<svg[^>]* width="([\d.]+)pt"', svg).group(1))
    assert width >= 360  # points: at least 5 inches wide
    assert svg.count("<path") > 20  # something is drawn
    assert len(_svg_colours(svg) - {"#ffffff", "#000000"}) >= 2


def test_axis_trace_figure_has_red_green_blue(built):
    out, _ = built
    svg = (out / "figures/fig2_axis_traces_24cell.svg").read_text(encoding="utf-8")
    # tab:red, tab:green, tab:blue: the three body axes (Fig. 2), each a drawn line.
    assert {"#d62728", "#2ca02c", "#1f77b4"} <= _svg_colours(svg)


def test_figures_carry_no_date_or_software_tag(built):
    out, _ = built
    for rel in FIGURES:
        svg = (out / rel).read_text(encoding="utf-8")
        assert "<dc:date>" not in svg and "Matplotlib v" not in svg, rel


def test_figures_numbered_in_order_and_every_reference_resolves(built):
    out, _ = built
    md = (out / "README.md").read_text(encoding="utf-8")
    captions = [int(n) for n in re.findall(r"^\*\*Figure (\d+)\.\*\*", md, flags=re.M)]
    assert captions == list(range(1, len(captions) + 1)) and len(captions) >= 5
    anchors = set(re.findall(r'<a id="(figure-\d+)"></a>', md))
    refs = set(re.findall(r"\]\(#(figure-\d+)\)", md))
    assert refs and refs <= anchors
    # Every figure is referenced from the text, not only shown.
    assert anchors <= refs


def test_html_toc_and_links_resolve_to_ids(built):
    out, _ = built
    html = (out / "index.html").read_text(encoding="utf-8")
    assert '<meta name="viewport" content="width=device-width, initial-scale=1">' in html
    ids = set(re.findall(r'id="([^"]+)"', html))
    links = set(re.findall(r'href="#([^"]+)"', html))
    assert len(links) > 15
    assert links <= ids, sorted(links - ids)[:5]
    # Every table in its own scrolling box; every figure with a numbered caption.
    assert html.count("<table>") == html.count('<div class="table-scroll"><table>') > 10
    assert html.count("<figcaption><strong>Figure ") == html.count("<figure ") >= 5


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
    heads = re.findall(r"^## (\d+)\. (.*)$", md, flags=re.M)
    assert [int(n) for n, _ in heads] == list(range(1, 12))
    words = [
        "Conventions",
        "polytopes",
        "Table 1",
        "quotient metric",
        "Optimal route",
        "optimal routes",
        "optima",
        "claims",
        "motion",
        "symmetry",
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
        if rel.endswith("viewer_24cell.html"):  # plotly's bundle has its own example dates
            text = re.sub(r"<script>.*?</script>", "", text, count=1, flags=re.S)
        dated = rel.startswith("benchmarks.")  # inputs written (and dated) by make bench
        assert dated or not re.search(r"20\d\d-\d\d-\d\d[T ]\d\d:\d\d", text), rel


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
    assert "<table>" in html and "data:image/svg+xml;base64," in html
    assert 'src="figures/' not in html
    # The interactive view is its own page (plotly inside), shown in an iframe.
    assert '<iframe class="viewer" src="viewer_24cell.html"' in html
    viewer = (out / "viewer_24cell.html").read_text(encoding="utf-8")
    assert "routesearchViewer" in viewer and "<script src=" not in viewer


def test_refuses_foreign_file_then_force(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "README.md").write_text("mine\n")
    with pytest.raises(OutputExistsError, match="force=True"):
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

    readings = [
        {"reading": "exactly twelve", "verdict": "does not hold", "why": "4,848 tie"},
        {"reading": "twelve can be picked", "verdict": "holds", "why": "trivially"},
    ]
    fakes = [claim("a", "holds"), claim("shortest_count", "does not hold")]
    fakes[1].numbers = {"sentence_readings": readings}
    monkeypatch.setattr(claims_section, "audit_claims", lambda: fakes)
    monkeypatch.setattr(
        claims_section,
        "twelve_readings",
        lambda: [{"vertices": "v", "metric": "m", "directed": 1, "undirected": 1, "orbits": 1}],
    )
    ctx = BuildContext(fast=False, writer=ReportWriter(tmp_path, tmp_path, force=False, own=set()))
    ctx.notes["shortest_count"] = "report's own remark"
    ctx.sections = {"ranking": (7, "Ranking"), "claims": (8, "Claims")}

    def crit(name, best, rank):
        return {"criterion": name, "unit": "u", "count": 4848, "best_count": best,
                "paper": {"rank": rank}}  # fmt: skip

    ctx.data["motion_ranking"] = {"paper_routes": [crit("turning", 12, 643), crit("time", 6, 1)]}
    text = claims_section.build(ctx)
    # Per criterion: how many are best, and whether the paper's route is among them.
    assert "| turning (u) | 12 | no (rank 643) |" in text and "| time (u) | 6 | yes |" in text
    assert "Exactly twelve are best under: turning." in text
    assert "exactly 12 of the 4,848 shortest routes" in ctx.notes["twelve_by_criterion"]
    assert "not among them (rank 643)" in ctx.notes["twelve_by_criterion"]
    assert "1 holds, 1 does not hold, 0 misprint" in text
    assert "| 2 | claim shortest_count | 12 | 4,848 | **does not hold** |" in text
    assert "> цитата" in text and "why a" in text
    # Both readings of the sentence, each with its own verdict.
    assert "| (a) | exactly twelve | **does not hold** | 4,848 tie |" in text
    assert "| (b) | twelve can be picked | **holds** | trivially |" in text
    summary = findings.build(ctx)
    assert "why shortest_count" in summary and "report's own remark" not in summary


def test_html_embeds_the_benchmark_figure_too(built):
    repo_reports = Path(__file__).resolve().parents[2] / "reports"
    if not (repo_reports / "benchmarks.json").is_file():
        pytest.skip("no committed benchmarks to quote")
    out, _ = built
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "Benchmarks" in html and 'src="figures/' not in html
    # the benchmark's own files are inputs: left exactly as they were
    assert (out / "benchmarks.json").read_bytes() == (repo_reports / "benchmarks.json").read_bytes()

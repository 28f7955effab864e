"""The study as a reproducible report: data -> Markdown + self-contained HTML + figures.

:func:`build_report` recomputes everything the report shows, in one run, from the other modules
(:mod:`routesearch.study.paper`, :mod:`routesearch.study.tables`,
:mod:`routesearch.search.solve`, :mod:`routesearch.search.counting`,
:mod:`routesearch.search.estimate`, :mod:`routesearch.study.audit`,
:mod:`routesearch.motion.interpolate`) and writes into one directory:

``README.md``
    The study in order: conventions, polytopes, Table 1 computed vs printed, the quotient metric,
    optimal routes, enumeration counts, the claims audit, interpolation checks, benchmarks.
``index.html``
    The same text rendered with ``markdown``, every figure embedded as a base64 data URI.
``figures/*.png``, ``figures/route_24cell.gif``
    The figures (metadata stripped so that the bytes depend only on the drawing).
``data/*.csv``, ``routes/*.json``, ``report.json``
    Every number of the text, machine-readable.
``timings.json``
    Measured wall times (solver and section times). They vary from run to run, so they are kept
    out of every other file; it is the only text file excluded from the reproducibility check,
    and it is not committed (``.gitignore``).
``manifest.json``
    The files this build wrote, with SHA-256 of each byte-reproducible text file.

A module that has not landed (ImportError) is reported as "not yet computed" rather than guessed.
Existing files are replaced only if a previous build listed them in ``manifest.json`` (they are the
report's own output) or with ``force``; a foreign file in the way stops the build before anything
is written.

The section builders live in :mod:`routesearch.study.report.sections` (formatting helpers, the
introduction, the summary of findings, the file list and sections 1-5) and
:mod:`routesearch.study.report.analysis` (sections 6-9); this module keeps the public entry, the
staging writer, the manifest, the HTML rendering and the order of the sections.
"""

from __future__ import annotations

import base64
import contextlib
import csv
import hashlib
import io
import json
import os
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from routesearch.errors import OutputExistsError, RouteSearchError
from routesearch.io.outputs import atomic_output
from routesearch.study.report.analysis import (
    _sec_audit,
    _sec_benchmarks,
    _sec_enumeration,
    _sec_interpolation,
)
from routesearch.study.report.sections import (
    _files_section,
    _findings,
    _intro,
    _sec_conventions,
    _sec_polytopes,
    _sec_quotient,
    _sec_routes,
    _sec_table1,
)

__all__ = ["MANIFEST_SCHEMA", "ReportBuild", "build_report", "text_artifacts"]

MANIFEST_SCHEMA = "routesearch.report-manifest/1"
#: Text files whose bytes are *not* reproducible by design (measured wall times).
NON_REPRODUCIBLE = ("timings.json",)
#: Suffixes of the byte-reproducible text artifacts.
TEXT_SUFFIXES = (".md", ".html", ".csv", ".json")

DPI = 110


def _jsonable(obj):
    """Plain JSON types with fixed float formatting (12 significant digits)."""
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if not np.isfinite(x):
            return None
        return float(f"{x:.12g}") + 0.0
    return obj


def text_artifacts(out: str | os.PathLike) -> dict[str, bytes]:
    """The byte-reproducible text files of a built report, relative path -> bytes.

    Everything with a text suffix except :data:`NON_REPRODUCIBLE` (the measured timings).

    Examples
    --------
    >>> import tempfile
    >>> text_artifacts(tempfile.mkdtemp())
    {}
    """
    out = Path(out)
    res = {}
    for p in sorted(out.rglob("*")):
        rel = p.relative_to(out).as_posix()
        if any(part.startswith(".") for part in p.relative_to(out).parts):
            continue  # a staging area left by a killed build, editor files, ...
        if p.is_file() and p.suffix in TEXT_SUFFIXES and rel not in NON_REPRODUCIBLE:
            res[rel] = p.read_bytes()
    return res


# ------------------------------------------------------------------------------------ writer
class _Writer:
    """Writes the report's files into a staging directory, then moves them into place.

    Nothing in ``out`` changes until every section has been computed and every target has been
    checked, so a failed or interrupted build leaves the previous report intact.
    """

    def __init__(self, out: Path, stage: Path, *, force: bool, own: set[str]):
        self.out = out
        self.stage = stage
        self.force = force
        self.own = own  # files a previous build wrote: ours to replace
        self.written: dict[str, str] = {}  # rel path -> kind

    def check(self, rel: str) -> None:
        p = self.out / rel
        if p.is_dir():
            raise OutputExistsError(
                f"{p.as_posix()} is a directory; the report writes a file there"
            )
        if p.exists() and not self.force and rel not in self.own:
            raise OutputExistsError(
                f"{p.as_posix()} exists and was not written by a previous report build; "
                "pass --force to overwrite it"
            )

    def _path(self, rel: str, kind: str) -> Path:
        p = self.stage / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        self.written[rel] = kind
        return p

    def text(self, rel: str, content: str, *, kind: str = "text") -> None:
        with atomic_output(self._path(rel, kind), force=True) as fh:
            fh.write(content)

    def json(self, rel: str, obj, *, kind: str = "text") -> None:
        self.text(rel, json.dumps(_jsonable(obj), indent=2, ensure_ascii=False) + "\n", kind=kind)

    def csv(self, rel: str, header: list[str], rows: list[list]) -> None:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
        self.text(rel, buf.getvalue())

    def figure(self, rel: str, fig) -> None:
        import matplotlib.pyplot as plt

        with atomic_output(self._path(rel, "figure"), "wb", force=True) as fh:
            # No Software/date chunks: the bytes depend only on the drawing.
            fig.savefig(fh, format="png", dpi=DPI, metadata={"Software": None})
        plt.close(fig)

    def gif(self, rel: str, draw: Callable[[str], object]) -> None:
        # Pillow picks the format from the suffix, so draw straight into the staging path.
        draw(str(self._path(rel, "figure")))

    def staged(self, rel: str) -> Path:
        return self.stage / rel

    def commit(self) -> None:
        """Check every target, then move the staged files into ``out`` (each atomically)."""
        for rel in sorted(self.written):
            self.check(rel)
        for rel in sorted(self.written):
            target = self.out / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            src = self.stage / rel
            src.chmod(0o644)  # mkstemp makes files private; a report is for reading
            os.replace(src, target)


# ----------------------------------------------------------------------------------- context
@dataclass
class _Ctx:
    fast: bool
    writer: _Writer
    data: dict = field(default_factory=dict)  # -> report.json
    timings: dict = field(default_factory=dict)  # -> timings.json
    missing: list[str] = field(default_factory=list)
    # Findings for the summary, keyed by the audit claim they correspond to (the audit's own
    # verdict replaces the report's remark when the audit has run).
    notes: dict[str, str] = field(default_factory=dict)
    routes: dict = field(default_factory=dict)  # key -> dict(labels, quaternions, metric, ...)
    audit_notes: dict[str, str] = field(default_factory=dict)
    audit_claim_ids: set[str] = field(default_factory=set)
    motion: dict = field(default_factory=dict)


@dataclass
class ReportBuild:
    """What :func:`build_report` produced.

    Attributes
    ----------
    out : Path
        The report directory.
    files : list of str
        Files written, relative to ``out``.
    missing : list of str
        Modules that had not landed; their sections say "not yet computed".
    timings : dict
        Wall time per section (seconds) and solver times, as in ``timings.json``.
    """

    out: Path
    files: list[str]
    missing: list[str]
    timings: dict


# ------------------------------------------------------------------------------------- build
_SECTIONS: list[tuple[str, Callable[[_Ctx], str]]] = [
    ("conventions", _sec_conventions),
    ("polytopes", _sec_polytopes),
    ("table1", _sec_table1),
    ("quotient metric", _sec_quotient),
    ("optimal routes", _sec_routes),
    ("enumeration", _sec_enumeration),
    ("audit", _sec_audit),
    ("interpolation", _sec_interpolation),
    ("benchmarks", _sec_benchmarks),
]


_HTML = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>routesearch: the study</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 72rem; margin: 2rem auto; padding: 0 1rem;
       line-height: 1.45; color: #222; }}
table {{ border-collapse: collapse; margin: 1rem 0; font-size: 0.85rem; }}
th, td {{ border: 1px solid #ccc; padding: 0.2rem 0.45rem; text-align: left; }}
th {{ background: #f3f3f3; }}
img {{ max-width: 100%; }}
blockquote {{ border-left: 4px solid #e0a000; margin: 1rem 0; padding: 0.3rem 1rem;
             background: #fff8e6; }}
code {{ background: #f5f5f5; padding: 0 0.2rem; }}
</style>
</head>
<body>
{body}
</body>
</html>
"""


def _render_html(md_text: str, *dirs: Path) -> str:
    """Markdown to one self-contained page; figures are looked up in ``dirs`` in order."""
    import markdown

    body = markdown.markdown(md_text, extensions=["tables", "fenced_code"], output_format="html")

    def embed(m: re.Match) -> str:
        rel = m.group(1)
        # figures of this build are in the staging dir; the benchmark's scaling.png is not
        p = next((d / rel for d in dirs if (d / rel).is_file()), None)
        if p is None:
            return m.group(0)
        mime = "image/gif" if rel.endswith(".gif") else "image/png"
        data = base64.b64encode(p.read_bytes()).decode("ascii")
        return f'src="data:{mime};base64,{data}"'

    body = re.sub(r'src="((?:figures)/[^"]+\.(?:png|gif))"', embed, body)
    return _HTML.format(body=body)


def build_report(
    out: str | os.PathLike, *, fast: bool = False, force: bool = False, progress: bool = True
) -> ReportBuild:
    """Compute the study and write the report into ``out``.

    Parameters
    ----------
    out : path-like
        Report directory; created if missing (its parent must exist).
    fast : bool
        Skip the 600-cell and 120-cell solves, the 120-cell figure and the animated GIF (for tests).
    force : bool
        Overwrite files that a previous build did not write.
    progress : bool
        Show a progress bar on stderr (one step per section).

    Returns
    -------
    ReportBuild

    Raises
    ------
    OutputExistsError
        A file in the way was not written by a previous build and ``force`` is false.

    Examples
    --------
    >>> b = build_report("reports", fast=True)  # doctest: +SKIP
    >>> b.missing  # doctest: +SKIP
    []
    """

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise RouteSearchError(f"report output {out.as_posix()!r} exists and is not a directory")
    if not out.parent.is_dir():
        raise RouteSearchError(f"parent directory of {out.as_posix()!r} does not exist")
    own = _previous_files(out)
    created = not out.exists()
    out.mkdir(exist_ok=True)
    for old in out.glob(".report-staging-*"):
        # Left behind by a build that was killed outright (SIGKILL); ours by name.
        shutil.rmtree(old, ignore_errors=True)
    stage = Path(tempfile.mkdtemp(prefix=".report-staging-", dir=out))
    try:
        return _build(out, stage, fast=fast, force=force, own=own, progress=progress)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        if created:  # a failed or interrupted build leaves no empty directory behind
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _build(out: Path, stage: Path, *, fast: bool, force: bool, own: set[str], progress: bool):
    from tqdm import tqdm

    writer = _Writer(out, stage, force=force, own=own)
    # Refuse before computing anything if a foreign file is in the way of the fixed names.
    for rel in ("README.md", "index.html", "report.json", "manifest.json", "timings.json"):
        writer.check(rel)
    ctx = _Ctx(fast=fast, writer=writer)
    texts = [_intro(ctx)]
    t_all = time.perf_counter()
    ctx.timings["sections_s"] = {}
    bar = tqdm(_SECTIONS, desc="report", unit="section", file=sys.stderr, disable=not progress)
    for name, fn in bar:
        bar.set_postfix_str(name)
        t0 = time.perf_counter()
        texts.append(fn(ctx))
        ctx.timings["sections_s"][name] = time.perf_counter() - t0
    bar.close()
    findings = _findings(ctx)
    texts.insert(1, findings)
    texts.append(_files_section(writer))
    md_text = "\n".join(t.rstrip() + "\n" for t in texts if t)
    writer.text("README.md", md_text)
    writer.text("index.html", _render_html(md_text, stage, out))
    ctx.data["missing"] = sorted(set(ctx.missing))
    ctx.data["fast"] = fast
    writer.json("report.json", ctx.data)
    ctx.timings["total_s"] = time.perf_counter() - t_all
    ctx.timings["_note"] = "measured wall times; they vary between runs and are not reproducible"
    writer.json("timings.json", _round_timings(ctx.timings), kind="timings")
    _write_manifest(writer, fast)
    writer.commit()
    _remove_stale(out, own, set(writer.written))
    return ReportBuild(
        out=out,
        files=sorted(writer.written),
        missing=sorted(set(ctx.missing)),
        timings=ctx.timings,
    )


def _round_timings(t):
    if isinstance(t, dict):
        return {k: _round_timings(v) for k, v in t.items()}
    if isinstance(t, float):
        return round(t, 4)
    return t


def _previous_files(out: Path) -> set[str]:
    m = out / "manifest.json"
    if not m.is_file():
        return set()
    try:
        data = json.loads(m.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return set()
    if not isinstance(data, dict) or data.get("schema") != MANIFEST_SCHEMA:
        return set()
    files = data.get("files", {})
    return {str(k) for k in files} | {"manifest.json"}


def _remove_stale(out: Path, own: set[str], keep: set[str]) -> None:
    """Delete files a previous build wrote that this build did not (e.g. after --fast)."""
    for rel in sorted(own - keep):
        p = out / rel
        if p.is_file():
            p.unlink()


def _write_manifest(writer: _Writer, fast: bool) -> None:
    files = {}
    for rel in sorted(writer.written):
        kind = writer.written[rel]
        entry = {"kind": kind}
        if kind == "text":
            entry["sha256"] = hashlib.sha256(writer.staged(rel).read_bytes()).hexdigest()
        files[rel] = entry
    writer.json(
        "manifest.json",
        {
            "schema": MANIFEST_SCHEMA,
            "fast": fast,
            "reproducible_text": [r for r in files if files[r]["kind"] == "text"],
            "not_reproducible": list(NON_REPRODUCIBLE),
            "files": files,
        },
    )

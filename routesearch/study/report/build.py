"""The study as a reproducible report: data -> Markdown + self-contained HTML + figures.

:func:`build_report` recomputes everything the report shows, in one run, and writes into one
directory:

``README.md``
    The study in order (:data:`SECTIONS`), with a table of contents and numbered figures.
``index.html``
    The same text as one responsive page (:mod:`routesearch.study.report.html`), every figure
    embedded as a data URI.
``viewer_24cell.html``
    The interactive 3-D view of the paper's route (plotly embedded; shown in ``index.html``).
``figures/*.svg``, ``figures/route_24cell.gif``
    The figures (SVG by default, or PNG at ``dpi``; no timestamps or software tags, so the bytes
    depend only on the drawing).
``data/*.csv``, ``routes/*.json``, ``report.json``
    Every number of the text, machine-readable.
``timings.json``
    Measured wall times. They vary from run to run, so they are kept out of every other file; it
    is the only text file excluded from the reproducibility check, and it is not committed.
``manifest.json``
    The files this build wrote, with SHA-256 of each byte-reproducible text file.

Each section is a module with ``TITLE`` and ``build(ctx)`` taking the public
:class:`~routesearch.study.report.context.BuildContext`; to add a section, write such a module
and list it in :data:`SECTIONS`. Existing files are replaced only if a previous build listed them
in ``manifest.json`` (they are the report's own output) or with ``force``; a foreign file in the
way stops the build before anything is written.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from routesearch.errors import InvalidInputError, RouteSearchError, SolveInterrupted, shown
from routesearch.io.listing_files import deferred_signals
from routesearch.study.report import (
    benchmarks,
    claims,
    conventions,
    counting,
    crystal_symmetry,
    files,
    findings,
    intro,
    motion,
    motion_ranking,
    polytopes,
    quotient,
    routes,
    table1,
)
from routesearch.study.report.context import BuildContext, ReportWriter
from routesearch.study.report.html import render_html, toc_markdown

__all__ = [
    "FIGURE_FORMATS",
    "MANIFEST_SCHEMA",
    "NON_REPRODUCIBLE",
    "SECTIONS",
    "ReportBuild",
    "build_report",
    "text_artifacts",
]

MANIFEST_SCHEMA = "routesearch.report-manifest/1"
#: Text files whose bytes are *not* reproducible by design (measured wall times).
NON_REPRODUCIBLE = ("timings.json",)
#: Suffixes of the byte-reproducible text artifacts.
TEXT_SUFFIXES = (".md", ".html", ".csv", ".json")
#: Formats of the still figures.
FIGURE_FORMATS = ("svg", "png")

#: The numbered sections, in order: (key for cross-references, module with TITLE and build).
SECTIONS = [
    ("conventions", conventions),
    ("polytopes", polytopes),
    ("table1", table1),
    ("quotient", quotient),
    ("routes", routes),
    ("counting", counting),
    ("ranking", motion_ranking),
    ("claims", claims),
    ("motion", motion),
    ("symmetry", crystal_symmetry),
    ("benchmarks", benchmarks),
]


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


@dataclass
class ReportBuild:
    """What :func:`build_report` produced.

    Attributes
    ----------
    out : Path
        The report directory.
    files : list of str
        Files written, relative to ``out``.
    figures : int
        Numbered figures in the text.
    timings : dict
        Wall time per section (seconds) and solver times, as in ``timings.json``.
    """

    out: Path
    files: list[str]
    figures: int
    timings: dict

    def summary(self) -> str:
        """One line for the command line."""
        return (
            f"report: {len(self.files)} files in {self.out.as_posix()}/ (README.md, index.html, "
            f"{self.figures} numbered figures, viewer_24cell.html)"
        )


def build_report(
    out: str | os.PathLike,
    *,
    fast: bool = False,
    force: bool = False,
    progress: bool = True,
    figure_format: str = "svg",
    dpi: int = 200,
) -> ReportBuild:
    """Compute the study and write the report into ``out``.

    Parameters
    ----------
    out : path-like
        Report directory; created if missing (its parent must exist).
    fast : bool
        Skip the 600-cell and 120-cell solves, the 120-cell figure, the animation and the audit
        (for tests).
    force : bool
        Overwrite files that a previous build did not write.
    progress : bool
        Show a progress bar on stderr (one step per section).
    figure_format : {"svg", "png"}
        Format of the still figures.
    dpi : int
        Resolution of PNG figures (200 = twice the usual 100).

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
    >>> print(b.summary())  # doctest: +SKIP
    report: 27 files in reports/ (README.md, index.html, 5 numbered figures, viewer_24cell.html)
    """
    if figure_format not in FIGURE_FORMATS:
        raise InvalidInputError(
            f"expected svg or png, got {shown(figure_format)}", param="figure_format"
        )
    if int(dpi) < 1:
        raise InvalidInputError(f"expected a positive integer, got {shown(dpi)}", param="dpi")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise RouteSearchError(
            f"{shown(out.as_posix())} exists and is not a directory", param="out"
        )
    if not out.parent.is_dir():
        raise RouteSearchError(
            f"parent directory of {shown(out.as_posix())} does not exist", param="out"
        )
    own = _previous_files(out)
    created = not out.exists()
    out.mkdir(exist_ok=True)
    for old in out.glob(".report-staging-*"):
        # Left behind by a build that was killed outright (SIGKILL); ours by name.
        shutil.rmtree(old, ignore_errors=True)
    stage = Path(tempfile.mkdtemp(prefix=".report-staging-", dir=out))
    try:
        writer = ReportWriter(out, stage, force=force, own=own)
        ctx = BuildContext(
            fast=fast, writer=writer, dpi=int(dpi), figure_suffix=f".{figure_format}"
        )
        try:
            # a signal stops the computation at once (everything is staged: nothing to
            # finish); the flag also catches one a finaliser swallowed, at the next check
            with deferred_signals(True, raise_now=True) as caught:
                ctx.signals = caught  # the handlers append to this very list
                return _build(ctx, progress=progress)
        except SolveInterrupted as exc:  # a solve inside a section stopped: so does the build
            raise exc.cause from None
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        if created:  # a failed or interrupted build leaves no empty directory behind
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _sections(ctx: BuildContext, progress: bool) -> list[str]:
    from tqdm import tqdm

    ctx.timings["sections_s"] = {}
    texts = []
    bar = tqdm(SECTIONS, desc="report", unit="section", file=sys.stderr, disable=not progress)
    for key, mod in bar:
        ctx.stop_if_signalled()
        bar.set_postfix_str(key)
        t0 = time.perf_counter()
        number, title = ctx.sections[key]
        texts.append(f"## {number}. {title}\n\n" + mod.build(ctx))
        ctx.timings["sections_s"][key] = time.perf_counter() - t0
    bar.close()
    return texts


def _build(ctx: BuildContext, *, progress: bool) -> ReportBuild:
    writer = ctx.writer
    # Refuse before computing anything if a foreign file is in the way of the fixed names.
    for rel in ("README.md", "index.html", "report.json", "manifest.json", "timings.json"):
        writer.check(rel)
    t_all = time.perf_counter()
    ctx.sections = {key: (k, mod.TITLE) for k, (key, mod) in enumerate(SECTIONS, 1)}
    head = intro.build(ctx)
    body = _sections(ctx, progress)
    texts = [findings.build(ctx), *body, files.build(writer)]
    main = "\n".join(t.rstrip() + "\n" for t in texts if t)
    md_text = head.rstrip() + "\n\n" + toc_markdown(main) + "\n" + main
    writer.text("README.md", md_text)
    writer.text("index.html", render_html(md_text, writer.stage, writer.out))
    ctx.data["fast"] = ctx.fast
    ctx.data["figures"] = [{"number": f.number, "file": f.rel} for f in ctx.figures]
    writer.json("report.json", ctx.data)
    ctx.timings["total_s"] = time.perf_counter() - t_all
    ctx.timings["_note"] = "measured wall times; they vary between runs and are not reproducible"
    writer.json("timings.json", _round_timings(ctx.timings), kind="timings")
    _write_manifest(writer, ctx.fast)
    ctx.stop_if_signalled()  # last chance before anything appears under the final names
    with deferred_signals(True):  # the files move into place together; a signal now is too late
        writer.commit()
        _remove_stale(writer.out, writer.own, set(writer.written))
    return ReportBuild(
        out=writer.out,
        files=sorted(writer.written),
        figures=len(ctx.figures),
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
    files_ = data.get("files", {})
    return {str(k) for k in files_} | {"manifest.json"}


def _remove_stale(out: Path, own: set[str], keep: set[str]) -> None:
    """Delete files a previous build wrote that this build did not (e.g. after --fast)."""
    for rel in sorted(own - keep):
        p = out / rel
        if p.is_file():
            p.unlink()


def _write_manifest(writer: ReportWriter, fast: bool) -> None:
    entries = {}
    for rel in sorted(writer.written):
        kind = writer.written[rel]
        entry = {"kind": kind}
        if kind == "text":
            entry["sha256"] = hashlib.sha256(writer.staged(rel).read_bytes()).hexdigest()
        entries[rel] = entry
    writer.json(
        "manifest.json",
        {
            "schema": MANIFEST_SCHEMA,
            "fast": fast,
            "reproducible_text": [r for r in entries if entries[r]["kind"] == "text"],
            "not_reproducible": list(NON_REPRODUCIBLE),
            "files": entries,
        },
    )

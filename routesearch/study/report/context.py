"""The build context every report section receives: where files go, what the text collects.

:class:`ReportWriter` writes the report's files into a staging directory and moves them into
place only when every section has been computed, so a failed build leaves the previous report
intact. :class:`BuildContext` carries the writer and what sections hand on to later ones (the
routes solved, the motion drawn, notes for the summary), numbers the figures in the order they
are added (:meth:`BuildContext.add_figure`), and collects every number for ``report.json``.

A section module exposes ``TITLE`` and ``build(ctx: BuildContext) -> str`` (its Markdown);
:mod:`routesearch.study.report.build` calls them in order.
"""

from __future__ import annotations

import csv
import io
import json
import os
import signal
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from routesearch.errors import OutputExistsError, Terminated, mention
from routesearch.io.outputs import atomic_output

__all__ = ["BuildContext", "FigureRef", "ReportWriter", "jsonable"]


def jsonable(obj):
    """Plain JSON types with fixed float formatting (12 significant digits, no -0.0).

    Examples
    --------
    >>> jsonable({"a": np.float64(1 / 3), "b": (np.int64(2), float("nan"))})
    {'a': 0.333333333333, 'b': [2, None]}
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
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


class ReportWriter:
    """Writes the report's files into ``stage``, then moves them into ``out`` (:meth:`commit`).

    Parameters
    ----------
    out : Path
        The report directory.
    stage : Path
        An empty staging directory (inside ``out``, so the final moves are renames).
    force : bool
        Replace files a previous build did not write.
    own : set of str
        Files a previous build wrote (from its manifest): ours to replace.
    """

    def __init__(self, out: Path, stage: Path, *, force: bool, own: set[str]):
        self.out = out
        self.stage = stage
        self.force = force
        self.own = own
        self.written: dict[str, str] = {}  # rel path -> kind ("text", "figure", "timings")

    def check(self, rel: str) -> None:
        """Refuse (:class:`OutputExistsError`) if ``out/rel`` is in the way."""
        p = self.out / rel
        if p.is_dir():
            raise OutputExistsError(
                f"{p.as_posix()} is a directory; the report writes a file there"
            )
        if p.exists() and not self.force and rel not in self.own:
            raise OutputExistsError(
                f"{p.as_posix()} exists and was not written by a previous report build; "
                f"pass {mention('force')} to overwrite it"
            )

    def path(self, rel: str, kind: str = "text") -> Path:
        """The staging path of ``rel``, registered as written (for writers that need a path)."""
        p = self.stage / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        self.written[rel] = kind
        return p

    def text(self, rel: str, content: str, *, kind: str = "text") -> None:
        with atomic_output(self.path(rel, kind), force=True) as fh:
            fh.write(content)

    def json(self, rel: str, obj, *, kind: str = "text") -> None:
        self.text(rel, json.dumps(jsonable(obj), indent=2, ensure_ascii=False) + "\n", kind=kind)

    def csv(self, rel: str, frame: pd.DataFrame) -> None:
        """A DataFrame as CSV (header = columns, no index, ``\\n`` line ends)."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(list(frame.columns))
        w.writerows(frame.itertuples(index=False, name=None))
        self.text(rel, buf.getvalue())

    def figure(self, rel: str, fig, *, dpi: int) -> None:
        """A matplotlib figure, format from the suffix (reproducible bytes), then closed."""
        from routesearch.study.plotting.style import figure_format, save_figure

        with atomic_output(self.path(rel, "figure"), "wb", force=True) as fh:
            save_figure(fig, fh, fmt=figure_format(rel), dpi=dpi)

    def drawn(self, rel: str, draw: Callable[[str], object]) -> None:
        """A file a drawing function writes itself (e.g. a GIF: the format from the suffix)."""
        draw(str(self.path(rel, "figure")))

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


@dataclass(frozen=True)
class FigureRef:
    """A numbered figure of the report.

    Examples
    --------
    >>> f = FigureRef(2, "figures/a.svg", "The traces.")
    >>> f.ref
    '[figure 2](#figure-2)'
    """

    number: int
    rel: str
    caption: str

    @property
    def anchor(self) -> str:
        return f"figure-{self.number}"

    @property
    def ref(self) -> str:
        """A Markdown link to the figure, for the text."""
        return f"[figure {self.number}](#{self.anchor})"

    @property
    def Ref(self) -> str:  # noqa: N802 - the capitalised form, to start a sentence
        """The same link capitalised, to start a sentence: ``[Figure 2](#figure-2)``."""
        return f"[Figure {self.number}](#{self.anchor})"

    def markdown(self) -> str:
        """The figure's block: anchor, image, numbered caption (index.html makes a <figure>)."""
        return (
            f'<a id="{self.anchor}"></a>\n\n'
            f"![Figure {self.number}]({self.rel})\n\n"
            f"**Figure {self.number}.** {self.caption}\n"
        )


@dataclass
class BuildContext:
    """What every section receives.

    Attributes
    ----------
    fast : bool
        Skip the slow parts (600-/120-cell solves, the 120-cell figure, the animation).
    writer : ReportWriter
    dpi : int
        Resolution of PNG figures (SVG figures are vector graphics).
    figure_suffix : str
        ``".svg"`` or ``".png"``: the format of the report's still figures.
    data : dict
        Every number of the text (written to ``report.json``).
    timings : dict
        Measured wall times (``timings.json``; not reproducible, not committed).
    notes : dict
        Findings for the summary, keyed by the audit claim they belong to.
    audit_notes : dict
        The audit's verdicts, which replace ``notes`` on the same claims.
    audit_claim_ids : set
    routes : dict
        Solved routes by key (labels, quaternions, metric), for later sections.
    motion : dict
        Motions built by the motion section, for later sections.
    figures : list of FigureRef
    sections : dict
        Section key -> (number, title), filled by the build before any section runs, for
        :meth:`section_ref`.
    """

    fast: bool
    writer: ReportWriter
    dpi: int = 200
    figure_suffix: str = ".svg"
    data: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    notes: dict[str, str] = field(default_factory=dict)
    audit_notes: dict[str, str] = field(default_factory=dict)
    audit_claim_ids: set[str] = field(default_factory=set)
    routes: dict = field(default_factory=dict)
    motion: dict = field(default_factory=dict)
    figures: list[FigureRef] = field(default_factory=list)
    sections: dict[str, tuple[int, str]] = field(default_factory=dict)
    signals: list[int] = field(default_factory=list)

    def stop_if_signalled(self) -> None:
        """Raise the SIGINT/SIGTERM the build deferred into :attr:`signals`, at a safe point.

        A signal arriving while matplotlib or numpy run finalisers would be swallowed there
        ("Exception ignored in ..."), so the build takes it as a flag and stops between
        sections and figures instead.
        """
        if self.signals:
            if self.signals[0] == signal.SIGTERM:
                raise Terminated(signal.SIGTERM)
            raise KeyboardInterrupt

    def section_ref(self, key: str) -> str:
        """A Markdown link to a section by its key, e.g. ``[section 4](#4-the-quotient-...)``."""
        from routesearch.study.report.markup import heading_slug

        number, title = self.sections[key]
        return f"[section {number}](#{heading_slug(f'{number}. {title}')})"

    def add_figure(self, name: str, fig, caption: str) -> FigureRef:
        """Save a matplotlib figure as ``figures/<name><suffix>`` and give it the next number."""
        self.stop_if_signalled()
        rel = f"figures/{name}{self.figure_suffix}"
        self.writer.figure(rel, fig, dpi=self.dpi)
        return self._register(rel, caption)

    def add_drawn(self, rel: str, draw: Callable[[str], object], caption: str) -> FigureRef:
        """A figure that ``draw(path)`` writes itself (an animation), numbered like the others."""
        self.writer.drawn(rel, draw)
        return self._register(rel, caption)

    def add_linked(self, rel: str, caption: str) -> FigureRef:
        """Number a figure that is already in the report directory (e.g. the benchmark's)."""
        return self._register(rel, caption)

    def _register(self, rel: str, caption: str) -> FigureRef:
        ref = FigureRef(len(self.figures) + 1, rel, caption)
        self.figures.append(ref)
        return ref

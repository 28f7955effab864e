"""Report section: the benchmarks, quoted from ``benchmarks.md`` / ``benchmarks.json``.

Those files are written by ``make bench``, not by the report build: they are inputs here, so
their numbers change only when the benchmarks are re-run.
"""

from __future__ import annotations

import json
import re

import pandas as pd

from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import frame_markdown

__all__ = ["SCALING_FIGURE", "TITLE", "build"]

TITLE = "Benchmarks"
#: The benchmark's own figure (written by ``make bench`` next to the report's figures).
SCALING_FIGURE = "figures/scaling.png"


def _md_section(md: str, title: str) -> str:
    """The body of the ``## title`` section of a Markdown text ('' if absent)."""
    m = re.search(rf"^## {re.escape(title)}\s*$(.*?)(?=^## |\Z)", md, flags=re.M | re.S)
    return m.group(1).strip() + "\n" if m else ""


def _seconds(x: float) -> str:
    x = float(x)
    if x >= 1:
        return f"{x:.3g} s"
    if x >= 1e-3:
        return f"{x * 1e3:.3g} ms"
    return f"{x * 1e6:.3g} µs"


def _side(sd: dict) -> str:
    if not isinstance(sd, dict):
        return ""
    name = f"`{sd.get('short') or sd.get('name', '?')}`"
    if not sd.get("ran") or sd.get("median_s") is None:
        return f"{name}: {sd.get('note') or 'did not run'}"
    extra = " (extrapolated)" if sd.get("extrapolated") else ""
    proved = sd.get("proved_optimal")
    if proved is None:
        pr = ""
    elif isinstance(proved, str):
        pr = f"; proved optimal: {proved}"
    else:
        pr = f"; proved optimal: {'yes' if proved else 'no'}"
    return f"{name}: {_seconds(sd['median_s'])}{extra}, {sd.get('runs')} run(s){pr}"


def _table(data: dict) -> str:
    rows = [
        [
            r.get("case", ""),
            r.get("work", ""),
            _side(r.get("routesearch")),
            _side(r.get("baseline")),
            "—" if r.get("ratio") is None else f"{r['ratio']:.3g}×",
        ]
        for r in data["rows"]
    ]
    frame = pd.DataFrame(rows, columns=["case", "work", "routesearch", "baseline", "ratio"])
    return frame_markdown(frame) + "\n"


def _quote(md: str) -> str:
    # Demote the benchmark file's headings below this section's, keep its tables verbatim.
    lines = []
    for line in md.splitlines():
        m = re.match(r"^(#+)\s", line)
        lines.append(("###" + line[len(m.group(1)) :]) if m else line)
    return "\n".join(lines).strip() + "\n"


def _load(path) -> dict | None:
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except ValueError:
        return None
    return data if isinstance(data, dict) and isinstance(data.get("rows"), list) else None


def build(ctx: BuildContext) -> str:
    """The benchmark's summary table, machine, errors and scaling figure."""
    out = ctx.writer.out
    md, js = out / "benchmarks.md", out / "benchmarks.json"
    if not md.is_file() and not js.is_file():
        return (
            "> **Not computed.** `benchmarks.md` is not present in the report directory; run "
            "`make bench` (the benchmark harness writes it), then `make reports` to quote it "
            "here.\n"
        )
    text = (
        "Quoted from [`benchmarks.md`](benchmarks.md) and `benchmarks.json`, written by "
        "`make bench` (not by this build: they are inputs here, so their numbers change only "
        "when the benchmarks are re-run). Ratio = baseline median / routesearch median, both "
        "measured in the same bench run; > 1 means routesearch is faster.\n\n"
    )
    data = _load(js)
    if data is not None:
        m = data.get("machine") if isinstance(data.get("machine"), dict) else {}
        if m:
            text += (
                f"Machine of that run: {m.get('cpu_model', '?')}, {m.get('usable_cores', '?')} "
                f"usable core(s), Python {m.get('python', '?')}"
                + (" (quick pass: `--quick`)" if data.get("quick") else "")
                + ".\n\n"
            )
        results = _md_section(md.read_text(encoding="utf-8"), "Results") if md.is_file() else ""
        # Their own summary table, verbatim, if it is there; else one built from the JSON.
        text += results if results else _table(data)
        text += "\nEvery row in full (both commands, what ran, extrapolations): `benchmarks.md`.\n"
        errors = data.get("errors") or {}
        if errors:
            text += (
                "\nCases that did not run: "
                + "; ".join(f"`{k}`: {v}" for k, v in sorted(errors.items()))
                + ".\n"
            )
    elif md.is_file():
        text += _quote(md.read_text(encoding="utf-8"))
    if (out / SCALING_FIGURE).is_file():
        fig = ctx.add_linked(
            SCALING_FIGURE,
            "Solve time against problem size, routesearch and the baselines (written by "
            "`make bench`).",
        )
        text += f"\n{fig.Ref} plots the solve time against the problem size.\n\n{fig.markdown()}"
    return text

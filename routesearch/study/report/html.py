"""The report's Markdown as one self-contained, responsive HTML page.

- a viewport tag and a layout that fits a 420 px phone: wide tables scroll sideways inside their
  own box, figures shrink to the page, long words and code break;
- heading ids from :func:`~routesearch.study.report.markup.heading_slug`, the same anchors the
  table of contents links to (and GitHub gives the README);
- each figure block (image + "**Figure N.** caption") becomes a ``<figure>`` with a
  ``<figcaption>``;
- figures embedded as data URIs (PNG, GIF, SVG), so the page is one file; the interactive view
  is a separate page (it carries plotly's bundle) shown in an ``<iframe>``.
"""

from __future__ import annotations

import base64
import re
from pathlib import Path

from routesearch.study.report.markup import heading_slug

__all__ = ["MIME_TYPES", "PAGE_CSS", "toc_markdown", "render_html"]

MIME_TYPES = {".png": "image/png", ".gif": "image/gif", ".svg": "image/svg+xml"}

PAGE_CSS = """
*, *::before, *::after { box-sizing: border-box; }
body { font-family: system-ui, sans-serif; max-width: 72rem; margin: 0 auto;
       padding: 0.5rem 1rem 3rem; line-height: 1.5; color: #222; overflow-wrap: break-word; }
h1 { font-size: 1.7rem; line-height: 1.25; }
h2 { margin-top: 2.5rem; border-bottom: 1px solid #ddd; padding-bottom: 0.2rem; }
.table-scroll { overflow-x: auto; max-width: 100%; margin: 1rem 0; border: 1px solid #e4e4e4; }
table { border-collapse: collapse; font-size: 0.85rem; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.45rem; text-align: left; vertical-align: top; }
th { background: #f3f3f3; position: sticky; top: 0; }
figure { margin: 1.5rem 0; }
figure img, img { max-width: 100%; height: auto; }
figcaption { font-size: 0.92rem; color: #333; margin-top: 0.3rem; }
iframe.viewer { width: 100%; height: 46rem; max-height: 92vh; border: 1px solid #ccc; }
blockquote { border-left: 4px solid #e0a000; margin: 1rem 0; padding: 0.3rem 1rem;
             background: #fff8e6; }
code { background: #f5f5f5; padding: 0 0.2rem; overflow-wrap: anywhere; }
pre { overflow-x: auto; background: #f5f5f5; padding: 0.5rem; }
pre code { overflow-wrap: normal; }
nav.toc ol { padding-left: 1.4rem; }
@media (max-width: 40rem) {
  body { padding: 0.25rem 0.6rem 2rem; }
  h1 { font-size: 1.35rem; }
  table { font-size: 0.78rem; }
}
"""

_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>{css}</style>
</head>
<body>
{body}
</body>
</html>
"""


def toc_markdown(md_text: str, *, title: str = "Contents") -> str:
    """A list of links to the ``##`` headings of ``md_text`` (the same anchors as GitHub's).

    Examples
    --------
    >>> print(toc_markdown("# T\\n## Summary\\n## 1. One\\n### a\\n## 2. Two"))
    ## Contents
    <BLANKLINE>
    - [Summary](#summary)
    - [1. One](#1-one)
    - [2. Two](#2-two)
    <BLANKLINE>
    """
    lines = [f"## {title}", ""]
    for line in md_text.splitlines():
        m = re.match(r"^## (.+?)\s*$", line)
        if m:
            lines.append(f"- [{m.group(1)}](#{heading_slug(m.group(1))})")
    return "\n".join(lines) + "\n"


def _embed(body: str, dirs: tuple[Path, ...]) -> str:
    def embed(m: re.Match) -> str:
        rel = m.group(1)
        p = next((d / rel for d in dirs if (d / rel).is_file()), None)
        if p is None:
            return m.group(0)
        mime = MIME_TYPES[Path(rel).suffix]
        data = base64.b64encode(p.read_bytes()).decode("ascii")
        return f'src="data:{mime};base64,{data}"'

    return re.sub(r'src="(figures/[^"]+\.(?:png|gif|svg))"', embed, body)


def render_html(md_text: str, *dirs: Path, title: str = "routesearch: the study") -> str:
    """Markdown to one self-contained page; figures are looked up in ``dirs`` in order.

    Examples
    --------
    >>> page = render_html("## 1. A\\n\\n| a |\\n| --- |\\n| 1 |\\n")
    >>> '<div class="table-scroll"><table>' in page and 'id="1-a"' in page
    True
    """
    import markdown

    body = markdown.markdown(
        md_text,
        extensions=["tables", "fenced_code", "toc"],
        extension_configs={"toc": {"slugify": heading_slug}},
        output_format="html",
    )
    body = body.replace("<table>", '<div class="table-scroll"><table>')
    body = body.replace("</table>", "</table></div>")
    # Anchor + image + numbered caption -> one <figure> with the anchor as its id.
    body = re.sub(
        r'<p><a id="(figure-\d+)"></a></p>\s*<p>(<img [^>]*>)</p>\s*'
        r"<p><strong>(Figure \d+\.)</strong>(.*?)</p>",
        r'<figure id="\1">\2<figcaption><strong>\3</strong>\4</figcaption></figure>',
        body,
        flags=re.S,
    )
    # Each figure opens full size (for zooming on a phone): a link to its own file.
    body = re.sub(
        r'<figure id="(figure-\d+)"><img alt="([^"]*)" src="(figures/[^"]+)"\s*/?>',
        r'<figure id="\1"><a href="\3"><img alt="\2" src="\3"></a>',
        body,
    )
    body = _embed(body, dirs)
    return _PAGE.format(title=title, css=PAGE_CSS, body=body)

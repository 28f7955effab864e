"""The report: reports/README.md, index.html, figures and a manifest, built reproducibly.

One module per section (``TITLE`` + ``build(ctx)``), a public build context
(:mod:`~routesearch.study.report.context`), Markdown helpers (:mod:`~.markup`), the HTML page
(:mod:`~.html`) and the build itself (:mod:`~.build`).
"""

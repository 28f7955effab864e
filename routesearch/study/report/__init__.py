"""The report: reports/README.md, index.html, figures and a manifest, built reproducibly."""

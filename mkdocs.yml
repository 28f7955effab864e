site_name: routesearch
site_description: Shortest smooth routes through sets of orientations on SO(3)
docs_dir: docs
site_dir: build/docs
theme:
  name: mkdocs
  highlightjs: false  # no scripts fetched from a CDN: the site works offline
use_directory_urls: false
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Command line: cli.md
  - Orientation sets: orientations.md
  - Solving: solving.md
  - Counting and estimating: estimating.md
  - Motion: motion.md
  - The contract: contract.md
  - Python API: api.md
  - Architecture: architecture.md
  - The paper: paper.md

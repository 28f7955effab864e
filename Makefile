# Every target creates .venv and installs what it needs on its own.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
UV     := UV_LINK_MODE=copy $(VENV)/bin/uv
EXTRAS := dev,report,distributed
SEED   := $(VENV)/.numba-seed-stamp
WARM   := $(VENV)/.numba-warm-stamp
SOURCES := $(shell find routesearch -name '*.py')

# Bytecode is written on first import, as Python does by default: where the environment says
# PYTHONDONTWRITEBYTECODE nothing would keep it, and every command the tests start (hundreds)
# would compile its imports again, about a second each.
unexport PYTHONDONTWRITEBYTECODE

.PHONY: test chromium reports bench docs lint format clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@# uv installs the same packages as pip (same resolution, checked with pip freeze) in about a
	@# third of the time, downloading in parallel; pip does it alone where uv cannot be had.
	($(PY) -m pip install --quiet --disable-pip-version-check uv && \
	  $(UV) pip install --quiet --python $(PY) -e '.[$(EXTRAS)]') || \
	  $(PY) -m pip install --quiet --disable-pip-version-check -e '.[$(EXTRAS)]'
	touch $(STAMP)

# numba's compiled functions, once, for the test workers to copy (see tests/conftest.py); these
# imports also write the bytecode of most of what the tests import. Built again when the
# package changes: numba checks a cached function against its own file only, not against the
# compiled functions it calls from other files.
$(SEED): $(STAMP) tests/numba_seed.py $(SOURCES)
	rm -rf $(VENV)/numba-seed
	export NUMBA_CACHE_DIR=$(VENV)/numba-seed; $(PY) tests/numba_seed.py orix frontier & o=$$!; \
	  $(PY) tests/numba_seed.py solve smc motion && wait $$o
	touch $(SEED)

# The venv and Debian's Chromium install side by side (-j2); then the tests, one process per
# core (pytest-xdist -n auto); --dist loadgroup keeps tests that share a costly fixture
# (xdist_group) on one process.
test:
	@$(MAKE) --no-print-directory -j2 $(WARM) chromium
	$(PY) -m pytest -n auto --dist loadgroup --durations=10

# The browser tests drive Debian's Chromium. Install it when missing and we are root; offline or
# unprivileged this does nothing and the browser tests are skipped with a message saying why.
chromium:
	@if [ ! -x /usr/bin/chromium ] && [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  echo "installing Debian's chromium for the browser tests"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium \
	    >/dev/null) || echo "could not install chromium: browser tests will be skipped"; \
	fi

# numba's compiled functions in the cache a user's commands read (beside the package), copied
# from the seed, before anything is timed: a first run would compile for 8-20 s that no time
# limit can interrupt (docs/contract.md), and a benchmark row timed then measures the compiler.
$(WARM): $(SEED)
	$(PY) tests/numba_seed.py beside-sources $(VENV)/numba-seed
	touch $(WARM)

reports: $(STAMP) $(WARM)
	$(PY) -m routesearch.cli report --out reports

bench: $(STAMP) $(WARM)
	$(UV) pip install --quiet --python $(PY) -e '.[$(EXTRAS),bench]' || \
	  $(PY) -m pip install --quiet --disable-pip-version-check -e '.[$(EXTRAS),bench]'
	$(PY) -m bench --out reports

# The documentation site from docs/ into build/docs (offline: the built-in theme, no CDN).
docs: $(STAMP)
	$(PY) -m mkdocs build --strict

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

format: $(STAMP)
	$(VENV)/bin/ruff check --fix .
	$(VENV)/bin/ruff format .

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info

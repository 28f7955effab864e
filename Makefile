# Every target creates .venv and installs what it needs on its own.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: test chromium reports bench docs lint format clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check --no-compile -e '.[dev,report,distributed]'
	@# Bytecode once, on both cores: where PYTHONDONTWRITEBYTECODE is set nothing
	@# writes it later, and every command the tests start would compile its imports again (~1 s).
	@# A file some package ships that does not compile is that package's business: go on.
	-$(PY) -m compileall -q -j 0 "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')" routesearch >/dev/null
	@# numba's compiled functions, once, for the test workers to copy (see tests/conftest.py)
	rm -rf $(VENV)/numba-seed
	export NUMBA_CACHE_DIR=$(VENV)/numba-seed; $(PY) tests/numba_seed.py orix & o=$$!; \
	  $(PY) tests/numba_seed.py routesearch && wait $$o
	touch $(STAMP)

# The venv and Debian's Chromium install side by side (-j2); then the tests, one process per
# core (pytest-xdist -n auto); --dist loadgroup keeps tests that share a costly fixture
# (xdist_group) on one process.
test:
	@$(MAKE) --no-print-directory -j2 $(STAMP) chromium
	$(PY) -m pytest -n auto --dist loadgroup --durations=10

# The browser tests drive Debian's Chromium. Install it when missing and we are root; offline or
# unprivileged this does nothing and the browser tests are skipped with a message saying why.
chromium:
	@if [ ! -x /usr/bin/chromium ] && [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  echo "installing Debian's chromium for the browser tests"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium \
	    >/dev/null) || echo "could not install chromium: browser tests will be skipped"; \
	fi

reports: $(STAMP)
	$(PY) -m routesearch.cli report --out reports

bench: $(STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev,report,distributed,bench]'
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

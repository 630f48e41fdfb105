# Two commands: `make run` (the paper's pseudosteady case -> out/pseudosteady) and `make test`.
# Both create .venv and install the pinned dependencies (requirements.lock) on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv run test lint bench bench-peers peers regen reproduce clean browser-deps mutants docs-tools docs

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.lock
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

venv: $(STAMP)

run: venv
	$(VENV)/bin/eulerdisk run pseudosteady --out out/pseudosteady --force

test: venv
	$(PY) -m pytest -q

lint: venv
	$(VENV)/bin/ruff check src tests benchmarks tools
	$(VENV)/bin/lint-imports --no-cache

bench: venv
	$(PY) benchmarks/bench_pseudosteady.py

# The optional extra eulerdisk[peers] (MuJoCo, Exudyn), pinned, on top of the package's own pins
PEERS_STAMP := $(VENV)/.peers-stamp
$(PEERS_STAMP): $(STAMP) requirements-peers.lock
	$(PY) -m pip install --quiet -r requirements-peers.lock
	touch $(PEERS_STAMP)

peers: $(PEERS_STAMP)

# Work-precision against MuJoCo and Exudyn -> benchmarks/PEERS_RESULTS.md, benchmarks/figures/peers_case*.png
bench-peers: peers
	$(PY) benchmarks/bench_peers.py

# The documentation site -> docs/_build/html (index.html): docs/*.md, the README, the API reference from
# the docstrings, and the gallery (examples/gallery/plot_*.py, run during the build). Its tools (Sphinx,
# numpydoc, myst-parser, sphinx-gallery, pydata-sphinx-theme) are pinned in requirements-docs.lock, on top
# of the package's own pins. Warnings are errors.
DOCS_STAMP := $(VENV)/.docs-stamp
$(DOCS_STAMP): $(STAMP) requirements-docs.lock
	$(PY) -m pip install --quiet -r requirements-docs.lock
	touch $(DOCS_STAMP)

docs-tools: $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	MPLBACKEND=Agg $(VENV)/bin/sphinx-build -W --keep-going -b html docs docs/_build/html

regen: venv
	$(PY) -m eulerdisk.codegen

# Mutation checks of the model (docs/mutants.md): each named physics mistake patched into a
# temporary copy of model/, kernels regenerated there, physics tests run; fails on a survivor.
# Options: make mutants MUTANTS_ARGS="--only d3_ignored --jobs 1"
mutants: venv
	$(PY) tools/mutants.py $(MUTANTS_ARGS)

reproduce: venv
	$(VENV)/bin/eulerdisk reproduce --out out/reproduce --force

# Debian's Chromium and ChromeDriver for tests/test_report_browser.py (skipped when absent, except
# under CI); installed only if missing
browser-deps:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
		apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium chromium-driver; \
	else echo "chromium and chromedriver already installed"; fi

clean:
	rm -rf out .pytest_cache docs/_build docs/auto_examples docs/gen_modules docs/api/generated docs/sg_execution_times.rst

# Two commands: `make run` (the paper's pseudosteady case -> out/pseudosteady) and `make test`.
# Both create .venv and install the pinned dependencies (requirements.lock) on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv run test lint bench bench-peers peers regen reproduce clean browser-deps mutants mutants-ci docs-tools docs

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.lock
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

venv: $(STAMP)

run: venv
	$(VENV)/bin/eulerdisk run pseudosteady --out out/pseudosteady --force

# the kernels compiled once (tools/warm_kernels.py, both cores; cached in the checkout), then the suite
# on every core (pytest-xdist; the tests that share a preset's whole run go to one worker)
TEST_JOBS ?= auto
test: venv
	$(PY) tools/warm_kernels.py
	$(PY) -m pytest -q -n $(TEST_JOBS) --dist loadgroup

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
# temporary copy of the package, kernels regenerated there when model/ is patched, physics tests
# run; fails on a survivor. `make mutants`: all of them, each to its first killer, and the record of
# this complete run written (tools/mutants_record.json, the table in docs/mutants.md): run it
# whenever model/, core/ or a mutant's target changes (with MUTANTS_ARGS, e.g. "--only d3_ignored",
# the chosen ones and no record). `make mutants-ci`: CI's bounded stage (the
# mutants the record does not vouch for, plus a sample drawn from the commit's hash).
# Every killer of every mutant: .venv/bin/python tools/mutants.py (no --first-killer; slower).
mutants: venv
	$(PY) tools/warm_kernels.py
	$(PY) tools/mutants.py --first-killer $(if $(strip $(MUTANTS_ARGS)),$(MUTANTS_ARGS),--record)

mutants-ci: venv
	$(PY) tools/warm_kernels.py
	$(PY) tools/mutants.py --first-killer --since-record $(MUTANTS_ARGS)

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

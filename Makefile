# shockheat: the two commands of the README, from nothing.
#   make demo   installs what is missing, then runs the main job (the paper reproduction study)
#   make study  regenerates the committed outputs in studies/paper_reproduction/
#   make design-study  regenerates the committed outputs in studies/damper_design/
#   make hidden-effect-study  regenerates the committed outputs in studies/hidden_effect/
#   make test   installs what is missing, then runs the whole test suite
#   make fuzz   the parser fuzz tests (tests/fuzz) with a large hypothesis budget
#   make mutate the planted-slip check and mutation testing of the physics layer (tests/mutation)
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip --disable-pip-version-check -q
OUT    ?= out
SOURCES := $(shell git ls-files cpp python CMakeLists.txt pyproject.toml 2>/dev/null)
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: demo study design-study hidden-effect-study test fuzz mutate system-deps browser-deps install bench lint clean

# The main job: the paper reproduction study (figures, tables, REPORT.md) into $(OUT)/paper_reproduction.
demo: install
	$(PY) -m shockheat.cli demo --out $(OUT)/paper_reproduction

# Regenerate the committed outputs of studies/paper_reproduction/ (figures, tables, REPORT.md).
study: install
	$(PY) studies/paper_reproduction/run.py

# Regenerate the committed outputs of studies/damper_design/ (Pareto fronts, curves, semi-active bound, REPORT.md).
design-study: install
	$(PY) studies/damper_design/run.py

# Regenerate the committed outputs of studies/hidden_effect/ (confusion matrices, error figures, REPORT.md).
hidden-effect-study: install
	nice -n 10 $(PY) studies/hidden_effect/run.py

test: install browser-deps
	$(PY) -m pytest -q

# The parser fuzz tests with the "fuzz" hypothesis profile (tests/fuzz/conftest.py); make test runs
# the same tests with a budget of a few seconds per parser.
fuzz: install
	HYPOTHESIS_PROFILE=fuzz nice -n 10 $(PY) -m pytest -q tests/fuzz

# Not part of make test (tens of minutes): re-plant the review's four slips, then mutate the
# physics layer with cosmic-ray. MUTANTS = mutants per module (0: all of them).
# The mutation tool is pinned in pyproject.toml's "mutate" extra and installed only here.
MUTANTS ?= 20
MUTATE_REQUIRES = $(shell $(PY) -c "import tomllib; print(' '.join(repr(r) for r in tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['mutate']))" 2>/dev/null)
mutate: install
	$(PIP) install $(MUTATE_REQUIRES)
	nice -n 10 $(PY) tests/mutation/planted_slips.py
	nice -n 10 $(PY) tests/mutation/run_mutation.py --sample $(MUTANTS)

bench: install
	$(PY) benchmarks/bench_core.py
	$(PY) benchmarks/bench_user.py
	$(PY) benchmarks/bench_diagnose.py

# SUNDIALS (CVODES) and Eigen headers, from Debian, only when they are missing (the packages
# are heavy: MPI and PETSc come along).
system-deps:
	@if [ -f /usr/include/cvodes/cvodes.h ] && [ -f /usr/include/eigen3/Eigen/Dense ]; then :; else \
	  echo "Installing libsundials-dev and libeigen3-dev with apt-get"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends \
	    libsundials-dev libeigen3-dev g++ make; fi

# Headless Chromium for the browser test of the HTML reports (tests/report), from Debian, only
# when no Chromium is on the PATH (39 s on this machine). Without apt-get it says so loudly and
# goes on: the browser test then skips with the same reason (and fails when CI is set).
BROWSERS := chromium-headless-shell chromium chromium-browser
browser-deps:
	@for browser in $(BROWSERS); do command -v $$browser >/dev/null && exit 0; done; \
	if ! command -v apt-get >/dev/null; then \
	  echo "WARNING: no headless Chromium and no apt-get: the browser test of the HTML reports will not run" >&2; exit 0; fi; \
	echo "Installing chromium-headless-shell with apt-get (for the browser test of tests/report)"; \
	$(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends \
	  chromium-headless-shell

$(PY):
	$(PYTHON) -m venv $(VENV)

# The build tools and run-time dependencies go into the venv once; the package is rebuilt
# whenever a tracked source changes.
# Build requirements come from pyproject.toml's [build-system] (stated once, there); the run-time
# and test dependencies from its [project] tables, through pip's resolution of ".[test]".
BUILD_REQUIRES = $(shell $(PY) -c "import tomllib; print(' '.join(repr(r) for r in tomllib.load(open('pyproject.toml', 'rb'))['build-system']['requires']))" 2>/dev/null)

$(VENV)/.deps: pyproject.toml | $(PY)
	$(PIP) install $(BUILD_REQUIRES) cmake ninja
	touch $@

$(VENV)/.installed: $(VENV)/.deps $(SOURCES)
	$(MAKE) --no-print-directory system-deps
	$(PIP) install --no-build-isolation ".[test]"
	touch $@

install: $(VENV)/.installed

lint: install
	$(VENV)/bin/ruff format --check python tests benchmarks studies
	$(VENV)/bin/ruff check python tests benchmarks studies
	$(VENV)/bin/mypy

clean:
	rm -rf build $(VENV) $(OUT)

# One command each, from a clean clone: `make demo` runs the main job on a quick case,
# `make test` runs the tests. Both create the environment first.
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.installed
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache

.PHONY: demo test env clean gpu-wheels

env: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

# The main job on the quick case: a 3 × 3 corner-and-centre subset of the paper's μ0–q grid,
# 0.3 mm of cut, then the spline fit. A few minutes on 2 cores; re-running resumes.
DEMO_SET = --set 'sweep.mu0=[0.1, 0.77, 1.43]' --set 'sweep.q=[0.5, 3.5, 6.5]' \
           --set cut.length_mm=0.3

demo: $(STAMP)
	$(BIN)/sphcut sweep cases/ti6al4v-quick.toml --out results/demo $(DEMO_SET)
	$(BIN)/sphcut fit results/demo

# one worker process per core, each test file on one worker (its module fixtures built once),
# the longest files first (tests/conftest.py)
test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadfile --no-loadscope-reorder

# Wheels for the GPU machines (Python 3.12, no network): what sphcut needs beyond their image.
gpu-wheels:
	$(PYTHON) -m pip download --quiet --dest gpu-wheels --only-binary=:all: \
	    --python-version 3.12 --platform manylinux2014_x86_64 pydantic tomli-w

clean:
	rm -rf $(VENV) .numba_cache results

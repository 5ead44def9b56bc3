# Quick start: `make demo` runs the headline analysis, `make test` runs ruff and the tests.
# Both create .venv and install the project (with its test extras) on first use.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
# pytest-xdist: one test process per core
TEST_WORKERS ?= auto
STAMP := $(VENV)/.installed

.PHONY: demo test install bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	# compile the kernels once, one process per core (numba keeps them on disk): the first demo and tests start at once
	$(BIN)/python -m sim.warm
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/skijump demo --out out

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadgroup

bench: $(STAMP)
	$(BIN)/python -m validation.benchmarks

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache *.egg-info

# hrl-edu: every target sets itself up (creates .venv and installs into it) on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.hrl-edu-installed
PORT   ?= 8888

.PHONY: lab test test-fast demo bench strip lint doctor clean

$(STAMP): pyproject.toml constraints.txt
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev,ray]"
	@touch $(STAMP)

## lab: open the tutorials in JupyterLab (the main job)
lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=tutorials --port=$(PORT) $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

## test: the whole suite, notebooks and slow learning checks included, at the smoke budget
test: $(STAMP)
	HRL_EDU_BUDGET=smoke $(BIN)/python -m pytest

## test-fast: unit tests only (no notebooks, no slow learning checks)
test-fast: $(STAMP)
	HRL_EDU_BUDGET=smoke $(BIN)/python -m pytest -m "not slow" --ignore=tests/test_notebooks.py

doctor: $(STAMP)
	$(BIN)/hrl-edu doctor

## bench: speed benchmarks (env steps/s, render frames/s)
bench: $(STAMP)
	$(BIN)/python benchmarks/bench_env.py

## strip: remove outputs from the tutorials before committing
strip: $(STAMP)
	$(BIN)/python tools/strip_notebooks.py tutorials/*.ipynb

lint: $(STAMP)
	$(BIN)/ruff check hrl_edu tests benchmarks

clean:
	rm -rf $(VENV) .pytest_cache

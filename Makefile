# hrl-edu: every target sets itself up (creates .venv and installs into it) on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
PORT   ?= 8888
# Two installs. The tutorials need the package and gymnasium-robotics (tutorial 10 adapts its maze); the
# test suite adds pytest & co and Ray (the sweep's Ray backend). `make test` installs what `make lab` needs.
LAB_STAMP   := $(VENV)/.hrl-edu-lab
STAMP       := $(VENV)/.hrl-edu-installed
LAB_EXTRAS  ?= robotics,course
TEST_EXTRAS ?= dev,robotics,ray
# where `make lab` puts the student notebooks (a student's work there is kept across `make lab`s)
COURSEWORK  ?= coursework
# pytest-xdist workers for `make test` (tests/conftest.py keeps tests that share a fixture on one worker)
TEST_WORKERS ?= 2

.PHONY: lab lab-instructor test test-fast demo bench strip lint doctor clean assignments grade docs test-browser mutate

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(LAB_STAMP): pyproject.toml constraints.txt | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[$(LAB_EXTRAS)]"
	@touch $(LAB_STAMP)

$(STAMP): pyproject.toml constraints.txt | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[$(TEST_EXTRAS)]"
	@touch $(STAMP) $(LAB_STAMP)

## lab: the student notebooks in JupyterLab (the main job): built as `make assignments` builds them (answers and
## hidden tests removed) and copied to $(COURSEWORK)/ once; a notebook already there is never overwritten
lab: $(LAB_STAMP)
	$(BIN)/python tools/assignments.py --out build/assignments --work $(COURSEWORK)
	$(BIN)/jupyter lab --notebook-dir=$(COURSEWORK) --port=$(PORT) $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

## lab-instructor: the source tutorials (with every answer and hidden test) in JupyterLab
lab-instructor: $(LAB_STAMP)
	$(BIN)/jupyter lab --notebook-dir=tutorials --port=$(PORT) $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

## test: the whole suite, notebooks and slow learning checks included, at the smoke budget, on TEST_WORKERS processes
# one torch thread per test worker: the workers already fill the cores
test: $(STAMP)
	HRL_EDU_BUDGET=smoke OMP_NUM_THREADS=$${OMP_NUM_THREADS:-1} $(BIN)/python -m pytest -n $(TEST_WORKERS) --dist loadgroup

## test-browser: only the tutorials' knobs in JupyterLab + headless Chromium (needs Debian's chromium; part of `make test`)
test-browser: $(STAMP)
	HRL_EDU_BUDGET=smoke $(BIN)/python -m pytest tests/test_browser.py

## test-fast: unit tests only (no notebooks, no slow learning checks)
test-fast: $(STAMP)
	HRL_EDU_BUDGET=smoke $(BIN)/python -m pytest -m "not slow" --ignore=tests/test_notebooks.py

## mutate: mutation testing (mutmut) of the maths modules against the fast tests, one process: tens of hours (README,
## data/benchmarks/mutation.md). MUTATE_ARGS="--modules her --tests tests/test_x.py" narrows it; --report-only
## rewrites the report from data/benchmarks/mutation.json. Not part of `make test`.
MUTATE_ARGS ?=
mutate: $(STAMP)
	$(BIN)/python tools/mutate.py $(MUTATE_ARGS)

## assignments: the students' notebooks (answers replaced by stubs, hidden tests removed) and the instructor's,
## made from the tutorials by nbgrader, in build/assignments (see docs/instructor_guide.md)
assignments: $(STAMP)
	$(BIN)/python tools/assignments.py --out build/assignments

## grade: grade SUBMISSIONS=DIR (DIR/STUDENT/NN_name.ipynb) with nbgrader: build/grades/grades.csv and feedback/
grade: $(STAMP)
	@test -n "$(SUBMISSIONS)" || { echo "usage: make grade SUBMISSIONS=DIR   (one folder per student: DIR/STUDENT/NN_name.ipynb)"; exit 2; }
	$(BIN)/python tools/grade.py "$(SUBMISSIONS)" --out build/grades $(GRADE_ARGS)

## docs: the course site (Sphinx + myst-nb) in build/site, tutorials executed at DOCS_BUDGET (standard to publish)
DOCS_BUDGET ?= standard
docs: $(STAMP)
	$(BIN)/python tools/build_docs.py --out build/site --budget $(DOCS_BUDGET) $(DOCS_ARGS)

doctor: $(LAB_STAMP)
	$(BIN)/hrl-edu doctor

## bench: speed benchmarks (env steps/s, render frames/s)
bench: $(LAB_STAMP)
	$(BIN)/python benchmarks/bench_env.py

## strip: remove outputs from the tutorials before committing
strip: $(LAB_STAMP)
	$(BIN)/python tools/strip_notebooks.py tutorials/*.ipynb

lint: $(STAMP)
	$(BIN)/ruff check hrl_edu tests benchmarks

clean:
	rm -rf $(VENV) .pytest_cache

# graspkit: every target builds .venv from environment.lock first when it is missing or stale.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.graspkit-installed
REFERENCE ?= ../shared/reference
export MPLBACKEND := agg

.PHONY: test reproduce lab lint bench lock data render-test clean

$(STAMP): environment.lock pyproject.toml
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --no-deps -r environment.lock 2>&1 | { grep -v "is ignored: it is neither" || true; }
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e . 2>&1 | { grep -v "is ignored: it is neither" || true; }
	$(PY) -m ipykernel install --sys-prefix --name graspkit --display-name "graspkit (.venv)" >/dev/null
	touch $(STAMP)

## test: the whole suite, notebooks included (QUICK=True)
test: $(STAMP)
	$(PY) -m pytest -n 2 -q

## reproduce: run every notebook in full; figures/ and figures/<notebook>.json are rewritten
reproduce: $(STAMP)
	$(PY) -m graspkit.runner --full
	$(PY) -m graspkit.report --write

## lab: open the notebooks in JupyterLab with the graspkit kernel
lab: $(STAMP)
	$(VENV)/bin/jupyter lab notebooks/

lint: $(STAMP)
	$(VENV)/bin/ruff check graspkit tests benchmarks data

## bench: performance ratios against peers run in the same process
bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(PY) $$b || exit 1; done

## data: rebuild data/objects.csv and data/grasp_labels.csv from the reference files
data: $(STAMP)
	$(PY) data/build_kb.py $(REFERENCE)
	$(PY) data/build_labels.py $(REFERENCE)

## lock: re-resolve requirements.in into environment.lock (a fresh throwaway venv)
lock:
	rm -rf build/lockenv && $(PYTHON) -m venv build/lockenv
	build/lockenv/bin/pip install --quiet -r requirements.in
	build/lockenv/bin/pip freeze --all --exclude-editable | sed 's/+cpu$$//' > environment.lock
	rm -rf build/lockenv

## render-test: open an exported meshcat page in headless chromium (apt-get install chromium)
render-test: $(STAMP)
	GRASPKIT_RENDER=1 $(PY) -m pytest -q -m render

clean:
	rm -rf $(VENV) build

# The README's commands. Each works on a fresh clone: it creates .venv, installs environment.txt
# and the package, and registers the notebooks' Jupyter kernel inside the venv.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
PYTEST_ARGS ?=

.PHONY: install test reproduce smoke thesis lab clean-results help

help:
	@echo "make reproduce   regenerate every result of the default profile into results/default/"
	@echo "                 (executed notebooks + HTML copies, tables, figures, REPORT.md; unchanged ones skipped)"
	@echo "make test        run the test suite (uses real data under \$$THESIS_DATA_ROOT or ../shared/data)"
	@echo "make smoke       regenerate the smoke profile (what CI runs) into results/smoke/"
	@echo "make thesis      the thesis protocol on the real datasets (GPU machine); fails at once if data is missing"
	@echo "make lab         JupyterLab on notebooks/"

$(STAMP): environment.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r environment.txt
	$(PY) -m pip install --quiet --no-deps -e .
	$(PY) -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (thesis_lib)"
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest $(PYTEST_ARGS)

# Notebook 03 has no `threads` parameter yet and its committed results ran on one torch thread:
# run it that way (the thread count changes its digits), then the rest (03 is current by then).
reproduce: $(STAMP)
	OMP_NUM_THREADS=1 $(PY) -m thesis_lib regenerate --profile default --only 03
	$(PY) -m thesis_lib regenerate --profile default

smoke: $(STAMP)
	$(PY) -m thesis_lib regenerate --profile smoke

thesis: $(STAMP)
	$(PY) -m thesis_lib regenerate --profile thesis

lab: $(STAMP)
	$(VENV)/bin/jupyter lab notebooks/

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
	@echo "                 (executed notebooks + HTML copies, tables, figures, REPORT.md; unchanged ones skipped;"
	@echo "                 JOBS=2 parts at once, THREADS=1 torch thread each, as the committed results ran)"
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

# The committed default results ran two parts side by side, one torch thread each (notebook 03 has
# no `threads` parameter, and the thread count changes its digits): JOBS parts at once, THREADS
# threads each. On a larger machine, e.g. make reproduce JOBS=8 (THREADS=1 keeps the digits).
JOBS    ?= 2
THREADS ?= 1
reproduce: $(STAMP)
	OMP_NUM_THREADS=$(THREADS) $(PY) -m thesis_lib regenerate --profile default --jobs $(JOBS)

smoke: $(STAMP)
	$(PY) -m thesis_lib regenerate --profile smoke

thesis: $(STAMP)
	$(PY) -m thesis_lib regenerate --profile thesis

lab: $(STAMP)
	$(VENV)/bin/jupyter lab notebooks/

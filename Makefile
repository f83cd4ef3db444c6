# Reproduction of Grigorie & Sandu, "The Influences of the Gyro Sensors' Errors on the Attitude
# Calculus". `make figures` and `make test` do all their own set-up (see README.md).
SHELL := /bin/bash
.DELETE_ON_ERROR:
.DEFAULT_GOAL := help

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
KERNEL := gyro-attitude
LIB := $(shell find lib/gyro_attitude -name '*.py' -o -name '*.csv' | sort)

FIG_NOTEBOOKS := $(sort $(wildcard notebooks/fig*.ipynb))
# run after the figure notebooks: they read results/fig*.csv
LATE_NOTEBOOKS := $(filter $(wildcard notebooks/*.ipynb),notebooks/discrepancies.ipynb)
EXTRA_NOTEBOOKS := $(filter-out $(FIG_NOTEBOOKS) $(LATE_NOTEBOOKS),$(sort $(wildcard notebooks/*.ipynb)))
EXECUTED = $(patsubst notebooks/%,results/notebooks/%,$(1))

.PHONY: help env test figures bench clean
help:  ## list the targets
	@grep -E '^[a-zA-Z_%.-]+:.*## ' $(MAKEFILE_LIST) | sed -E 's/:.*## /\t/' | sort

# The environment: rebuilt when missing or older than environment.txt / pyproject.toml.
$(STAMP): environment.txt pyproject.toml
	@echo "[env] creating $(VENV) from environment.txt"
	@rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r environment.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps -e .
	$(PY) -m ipykernel install --prefix $(VENV) --name $(KERNEL) --display-name "Python 3 ($(KERNEL))" >/dev/null
	@touch $@

env: $(STAMP)  ## create the project's virtual environment (.venv) from environment.txt

test: $(STAMP)  ## run the test suite (creates the environment first if needed)
	$(PY) -m pytest -q

bench: $(STAMP)  ## throughput and peak memory of the attitude integrator vs a scipy baseline
	$(PY) scripts/bench.py

figures: $(call EXECUTED,$(FIG_NOTEBOOKS) $(EXTRA_NOTEBOOKS) $(LATE_NOTEBOOKS))  ## run every notebook: figures/, results/

# One target per notebook: reruns when it, the library or the environment changed.
results/notebooks/%.ipynb: notebooks/%.ipynb $(LIB) scripts/run_notebook.py $(STAMP)
	@$(PY) scripts/run_notebook.py $< $@ --kernel $(KERNEL)

$(call EXECUTED,$(LATE_NOTEBOOKS)): $(call EXECUTED,$(FIG_NOTEBOOKS) $(EXTRA_NOTEBOOKS))

clean:  ## remove what make generates (figures, results, executed notebooks); keeps .venv
	rm -rf results/notebooks figures/*.png figures/*.svg results/*.csv results/*.md

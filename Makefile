# `make demo` and `make test` each (re)build .venv when pyproject.toml is newer than it.
PYTHON ?= $(shell command -v python3.11 || command -v python3.12 || echo python3)
VENV := .venv
STAMP := $(VENV)/.installed

NOTEBOOK_STAMP := $(VENV)/.notebooks

.PHONY: demo test venv notebooks docs clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[test,dask,peers]'
	@touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/motionlab bench --demo --out out/demo

# Jupyter (the `notebooks` extra) on the course notebooks; they run on the installed package.
notebooks: $(NOTEBOOK_STAMP)
	$(VENV)/bin/jupyter lab notebooks

$(NOTEBOOK_STAMP): $(STAMP)
	$(VENV)/bin/python -m pip install --quiet -e '.[test,notebooks]'
	@touch $(NOTEBOOK_STAMP)

# The API reference, generated from the docstrings by pdoc into docs/api/ (not committed: see .gitignore).
docs: $(STAMP)
	$(VENV)/bin/python docs/build_api.py docs/api

test: $(STAMP)
	$(VENV)/bin/python -m pytest -n 2 --dist loadfile -q

clean:
	rm -rf $(VENV) out .pytest_cache docs/api

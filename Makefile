# `make demo` and `make test` each (re)build .venv when pyproject.toml is newer than it.
PYTHON ?= $(shell command -v python3.11 || command -v python3.12 || echo python3)
VENV := .venv
STAMP := $(VENV)/.installed

.PHONY: demo test venv clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/motionlab bench --demo --out out/demo

test: $(STAMP)
	$(VENV)/bin/python -m pytest -n 2 --dist loadfile -q

clean:
	rm -rf $(VENV) out .pytest_cache

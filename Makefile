# mpc: `make demo` runs the main job on the bundled tasks; `make test` runs the test suite.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
MPC := $(VENV)/bin/mpc
OUT ?= out

.PHONY: demo test lint bench clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $@

demo: $(VENV)/.installed
	@mkdir -p $(OUT)
	@echo "== validate every bundled task"
	$(MPC) validate tasks/*.xml tasks/*.yaml

test: $(VENV)/.installed
	$(PY) -m pytest -n 2 --durations=10

lint: $(VENV)/.installed
	$(VENV)/bin/ruff check mpc tests bench

bench: $(VENV)/.installed
	$(PY) bench/validate.py

clean:
	rm -rf $(OUT) .pytest_cache

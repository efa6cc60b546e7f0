# mpc: `make demo` runs the main job on the bundled tasks; `make test` runs the test suite.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
MPC := $(VENV)/bin/mpc
OUT ?= out
# diagrams as SVG where graphviz's dot is installed, else as DOT source (apt-get install graphviz)
DIAGRAM := $(if $(shell command -v dot 2>/dev/null),svg,dot)

.PHONY: demo test lint bench experiments clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e .
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed
	$(PY) -m pip install -q -e '.[test]'
	touch $@

demo: $(VENV)/.installed
	@mkdir -p $(OUT)
	@echo "== 1. validate every bundled task"
	@echo "   (tasks/grasp_and_lift.xml and .yaml are the paper's Fig. 2 verbatim: they describe no object"
	@echo "   and give no state a timeout, so mpc warns, as it should: MPC204 'moves relative to the default"
	@echo "   scene's object' and MPC501 'no timeout or hardware_failure way out'. These warnings are expected;"
	@echo "   the other tasks, e.g. tasks/pick_and_place.xml, validate without any.)"
	$(MPC) validate tasks/*.xml tasks/*.yaml
	@echo "== 2. where can each task run? (the portability matrix)"
	@for t in tasks/*.xml tasks/*.yaml; do echo "-- $$t"; $(MPC) targets --task $$t; done
	@echo "== 3. compile grasp-and-lift (the paper's Fig. 2) for two robots (its MPC204/MPC501 warnings are expected, see 1.)"
	$(MPC) compile tasks/grasp_and_lift.xml --target melfa -o $(OUT)/grasp_and_lift.melfa.bundle.json
	$(MPC) compile tasks/grasp_and_lift.xml --target uji -o $(OUT)/grasp_and_lift.uji.bundle.json
	@echo "== 4. run both bundles in PyBullet (headless)"
	$(MPC) run $(OUT)/grasp_and_lift.melfa.bundle.json --trace $(OUT)/grasp_and_lift.melfa.trace.json --record $(OUT)/grasp_and_lift.melfa.gif
	$(MPC) run $(OUT)/grasp_and_lift.uji.bundle.json --trace $(OUT)/grasp_and_lift.uji.trace.json --record $(OUT)/grasp_and_lift.uji.gif
	@echo "== 5. draw every task, both bundles, and the runs"
	@for t in tasks/*.xml tasks/*.yaml; do $(MPC) render $$t -o $(OUT)/$$(basename $$t | tr . _).$(DIAGRAM); done
	@for r in melfa uji; do \
	  $(MPC) render $(OUT)/grasp_and_lift.$$r.bundle.json -o $(OUT)/grasp_and_lift.$$r.$(DIAGRAM) && \
	  $(MPC) render $(OUT)/grasp_and_lift.$$r.bundle.json --trace $(OUT)/grasp_and_lift.$$r.trace.json -o $(OUT)/grasp_and_lift.$$r.run.$(DIAGRAM); done
	@echo
	@echo "Outputs are in $(OUT)/: bundles (*.bundle.json), run traces (*.trace.json),"
	@echo "recordings (*.gif) and diagrams (*.$(DIAGRAM))."

test: $(VENV)/.installed-test
	$(VENV)/bin/ruff check mpc tests bench
	$(PY) -m pytest -n 2 --durations=10

lint: $(VENV)/.installed-test
	$(VENV)/bin/ruff check mpc tests bench

bench: $(VENV)/.installed
	$(PY) bench/validate.py
	$(PY) bench/compile.py
	$(PY) bench/render.py
	$(PY) bench/run.py
	$(PY) bench/campaign.py

experiments: $(VENV)/.installed
	$(MPC) experiment grasp
	$(MPC) experiment grasp --estimate camera --out $(OUT)/experiment-grasp-camera
	$(MPC) experiment empty-box
	$(PY) bench/box_roll.py
	$(MPC) experiment cross-embodiment

clean:
	rm -rf $(OUT) .pytest_cache

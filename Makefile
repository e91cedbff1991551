# Quick start: `make demo` and `make test`; each creates .venv if missing and installs into it.
PYTHON ?= python3
, := ,
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: demo docs-images demo-dam-break lint test test-fast test-lower-bounds bench bench-peer clean

# taichi has wheels for Python 3.10-3.12 only: say so before a venv is made that cannot install it
SUPPORTED = import sys; v = sys.version_info[:2]; sys.exit(0 if (3, 10) <= v <= (3, 12) else \
	"taichi_mps needs Python 3.10-3.12 (taichi has no wheels for %d.%d): $(strip $(1))" % v)
$(BIN)/python:
	@$(PYTHON) -c '$(call SUPPORTED, run make demo PYTHON=python3.12 (or another 3.10-3.12 interpreter))'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	@$(BIN)/python -c '$(call SUPPORTED, .venv was made with it: make clean$(,) then make demo PYTHON=python3.12)'
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/python
	@$(BIN)/python -c '$(call SUPPORTED, .venv was made with it: make clean$(,) then make test PYTHON=python3.12)'
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $@

# the demo: the paper's box rolling in waves big enough to see (scenes/demo.yaml: dp = 0.01, 16,357
# particles, 8 s); frames, animation.mp4, phases.png, roll and gauge plots, and the result printed, in
# renders/demo/
demo: $(VENV)/.installed
	$(BIN)/taichi-mps run scenes/demo.yaml --out renders/demo --overwrite

# the README's images: a frame, the phase image and the roll plot of the demo, at 640 px
docs-images: demo
	$(BIN)/taichi-mps render renders/demo --width 640
	$(BIN)/taichi-mps render renders/demo --phases --width 480
	cp renders/demo/frames/frame_00120.png docs/box_in_waves_frame.png
	cp renders/demo/phases.png docs/box_in_waves_phases.png
	cp renders/demo/roll_box.png docs/box_in_waves_roll.png

demo-dam-break: $(VENV)/.installed
	$(BIN)/taichi-mps run scenes/dam_break.yaml --out renders/dam_break --overwrite

# the import layers (pyproject.toml's import-linter contract) and ruff (PLC0415: no function-local imports)
lint: $(VENV)/.installed-test
	$(BIN)/lint-imports
	$(BIN)/ruff check taichi_mps tests bench tools

# everything CI runs: the lint, then every test (unit, integration and the slow validation tests) on two
# pytest workers, a test each at a time; tests sharing a module fixture stay on one (tests/conftest.py)
test: lint
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup --durations=15

# the edit-test loop: the tests not marked slow (tests/unit, most of tests/integration; about 2 min here)
test-fast: $(VENV)/.installed-test
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup -m "not slow"

# the suite with every dependency at its pyproject.toml lower bound (tools/lower_bounds.py), in a venv of its
# own: a bound below an API the code uses fails here, not in a user's install (about 12 min on 2 cores)
LOWER := .venv-lower
test-lower-bounds:
	test -x $(LOWER)/bin/python || $(PYTHON) -m venv $(LOWER)
	$(PYTHON) tools/lower_bounds.py > $(LOWER)/constraints.txt
	$(LOWER)/bin/python -m pip install --quiet -c $(LOWER)/constraints.txt -e ".[test]"
	$(LOWER)/bin/python -m pytest -q -n 2 --dist loadgroup --durations=15 -p no:cacheprovider

bench: $(VENV)/.installed-test
	$(BIN)/python bench/ppe.py
	$(BIN)/python bench/step.py

# issue 7 target 3 in one run: our dam break (fixed step, and adaptive at DFSPH's Courant number 0.4), then
# SPlisHSPlasH's DFSPH on the same geometry and threads (bench/dfsph.py), from a venv of its own: its wheel
# bundles OpenGL libraries
PEER := .venv-peer
$(PEER)/.installed:
	$(PYTHON) -m venv $(PEER)
	$(PEER)/bin/python -m pip install --quiet "pysplishsplash>=2.19" "numpy>=1.24,<2"
	touch $@

bench-peer: $(VENV)/.installed-test $(PEER)/.installed
	$(BIN)/python bench/dam_break.py --courant 0.4 --peer $(PEER)/bin/python

clean:
	rm -rf $(VENV) $(PEER) $(LOWER) renders/*/ .pytest_cache

# robostack: every target bootstraps .venv itself, so a fresh clone needs nothing installed by hand.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv test test-slow lint typecheck sim bench clean

# Re-install only when the project metadata changed; otherwise this is a no-op.
$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e ".[dev]"
	@touch $(STAMP)

venv: $(STAMP)

lint: venv
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

typecheck: venv
	$(PY) -m mypy

test: lint typecheck
	$(PY) -m pytest -m "not slow"

test-slow: venv
	$(PY) -m pytest -m slow

# Until the simulator lands: a Monte-Carlo run of the worst-case chain of the paper's nine soccer EAs,
# lowest priority first: wander, acquire-to-maneuver, maneuver, acquire-for-passing, pass, defense,
# avoid-collision, acquire-for-shooting, shoot (p-hat and Theta in seconds are illustrative).
SIM_P     := 0.95,0.7,0.8,0.7,0.6,0.7,0.95,0.7,0.5
SIM_THETA := 2,3,4,3,2,3,0.5,3,1
sim: venv
	$(VENV)/bin/robostack analyze simulate --p $(SIM_P) --theta $(SIM_THETA) --trials 20000 --seed 1

bench: venv
	$(PY) -m tools.bench --out build/bench.json

clean:
	rm -rf $(VENV) build .pytest_cache .mypy_cache .ruff_cache .hypothesis

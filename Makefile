# robostack: every target bootstraps .venv itself, so a fresh clone needs nothing installed by hand.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv test test-slow lint typecheck sim theory bench clean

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

# A 2v2 match of 2 minutes of sim time: the order-based team (yellow: Algorithm 1 over the paper's ordering) against
# the conventional baseline (blue), the whole stack on both sides (tracker, game state, team, safety, radio codec)
# against the simulated field, in one process; prints the score and each EA's share of the order-based robots' time.
sim: venv
	$(VENV)/bin/robostack sim --match 2v2 --duration 120 --seed 1 --yellow order --blue baseline

# Theorem 1 on the paper's soccer chain: a Monte-Carlo of the worst-case chain against both bounds.
theory: venv
	$(VENV)/bin/robostack analyze simulate --p 0.95,0.7,0.8,0.7,0.6,0.7,0.95,0.7,0.5 --theta 2,3,4,3,2,3,0.5,3,1 \
		--trials 20000 --seed 1

bench: venv
	$(PY) -m tools.bench --out build/bench.json

clean:
	rm -rf $(VENV) build .pytest_cache .mypy_cache .ruff_cache .hypothesis

# robostack: every target bootstraps .venv itself, so a fresh clone needs nothing installed by hand.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

MCAP_CHECK := tools/mcap-check

.PHONY: venv test test-slow lint typecheck sim live theory bench profile clean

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

test: lint typecheck $(MCAP_CHECK)/node_modules/.package-lock.json
	$(PY) -m pytest -m "not slow"

# The independent MCAP reader (the official TypeScript library) for tests/recording/test_independent_reader.py:
# `npm ci` from the committed lock, when npm is on the machine and the lock is newer than what is installed.
# Bounded, quiet, and never a failure: without npm or the registry the test is skipped and says why.
$(MCAP_CHECK)/node_modules/.package-lock.json: $(MCAP_CHECK)/package-lock.json
	@if command -v npm >/dev/null 2>&1; then \
		timeout 180 npm ci --prefix $(MCAP_CHECK) --no-audit --no-fund --loglevel=error >/dev/null 2>&1 \
		|| echo "$(MCAP_CHECK): npm ci failed; the independent-reader test will be skipped"; \
	fi

test-slow: venv
	$(PY) -m pytest -m slow

# A 2v2 match of 2 minutes of sim time: the order-based team (yellow: Algorithm 1 over the paper's ordering) against
# the conventional baseline (blue), the whole stack on both sides (tracker, game state, team, safety, radio codec)
# against the simulated field, in one process; prints the score and each EA's share of the order-based robots' time.
sim: venv
	$(VENV)/bin/robostack sim --match 2v2 --duration 120 --seed 1 --yellow order --blue baseline

# The same match, watched live: a Foxglove WebSocket server on ws://127.0.0.1:8765, the match at real time. In
# Foxglove: Open connection → Foxglove WebSocket → ws://127.0.0.1:8765; import tools/foxglove/robostack-layout.json.
live: venv
	$(VENV)/bin/robostack sim --match 2v2 --duration 120 --seed 1 --yellow order --blue baseline --foxglove

# Theorem 1 on the paper's soccer chain: a Monte-Carlo of the worst-case chain against both bounds.
theory: venv
	$(VENV)/bin/robostack analyze simulate --p 0.95,0.7,0.8,0.7,0.6,0.7,0.95,0.7,0.5 --theta 2,3,4,3,2,3,0.5,3,1 \
		--trials 20000 --seed 1

# Every benchmark, each subject timed beside its reference in one run: the detailed rows and issue 12's summary
# (stable keys, each with its target) in build/bench.json, the summary's table at the end of the output.
# QUICK=1: the same keys with fewer samples and a 10 s serve window instead of 60 s.
bench: venv
	$(PY) -m tools.bench --out build/bench.json $(if $(QUICK),--quick)

# Where a match's time goes: py-spy samples `robostack sim` (the order-based team against the baseline, 30 s of sim
# time) 250 times a second and writes a flame graph, build/profile-2v2.svg (open it in a browser; MATCH=11v11 for the
# large field, FORMAT=speedscope for https://www.speedscope.app). py-spy reads the process from outside, so it needs
# ptrace permission (in Docker: --cap-add SYS_PTRACE); docs/flamegraphs/ keeps one per release.
MATCH  ?= 2v2
FORMAT ?= flamegraph
profile: venv
	@mkdir -p build
	$(VENV)/bin/py-spy record --rate 250 --format $(FORMAT) \
		--output build/profile-$(MATCH).$(if $(filter speedscope,$(FORMAT)),json,svg) -- \
		$(VENV)/bin/robostack sim --match $(MATCH) --duration 30 --seed 1 --yellow order --blue baseline

clean:
	rm -rf $(VENV) build .pytest_cache .mypy_cache .ruff_cache .hypothesis

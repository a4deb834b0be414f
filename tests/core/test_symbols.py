"""The symbol sequence s(k): a new symbol at each switch, or after Θ without switching."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.core import Symbol, symbol_sequence

THETA = {"a": 1.0, "b": 0.5}


def test_a_switch_starts_a_new_symbol() -> None:
    trace = [(0.0, "a"), (0.3, "a"), (0.6, "b"), (0.8, "b")]
    assert symbol_sequence(trace, THETA) == [
        Symbol("a", 0.0, 0.6, "switch"),
        Symbol("b", 0.6, 0.8, "end"),
    ]


def test_running_theta_without_switching_cuts_exactly_at_theta() -> None:
    trace = [(0.0, "b"), (0.4, "b"), (0.7, "b"), (1.2, "b"), (1.3, "a")]
    assert symbol_sequence(trace, THETA) == [
        Symbol("b", 0.0, 0.5, "timeout"),
        Symbol("b", 0.5, 1.0, "timeout"),
        Symbol("b", 1.0, 1.3, "switch"),
        Symbol("a", 1.3, 1.3, "end"),
    ]


def test_a_gap_in_the_trace_still_cuts_every_theta() -> None:
    symbols = symbol_sequence([(0.0, "a"), (3.5, "a")], THETA)
    assert [s.reason for s in symbols] == ["timeout", "timeout", "timeout", "end"]
    assert [s.start for s in symbols] == [0.0, 1.0, 2.0, 3.0]


def test_mission_ends_a_run_and_a_later_action_starts_another() -> None:
    trace = [(0.0, "a"), (0.5, None), (0.6, None), (1.0, "b"), (1.2, "b")]
    assert symbol_sequence(trace, THETA) == [
        Symbol("a", 0.0, 0.5, "mission"),
        Symbol("b", 1.0, 1.2, "end"),
    ]


def test_time_going_backwards_is_an_error() -> None:
    with pytest.raises(ValueError, match="backwards"):
        symbol_sequence([(1.0, "a"), (0.5, "a")], THETA)


def test_unknown_action_and_non_finite_time_are_errors() -> None:
    with pytest.raises(ValueError, match="no nominal duration for 'c'"):
        symbol_sequence([(0.0, "c")], THETA)
    with pytest.raises(ValueError, match="finite"):
        symbol_sequence([(math.nan, "a")], THETA)


traces = st.lists(
    st.tuples(st.floats(0.0, 0.7), st.sampled_from(["a", "b", None])), min_size=1, max_size=40
).map(lambda steps: [(sum(dt for dt, _ in steps[: i + 1]), active) for i, (_, active) in enumerate(steps)])


@given(traces)
def test_symbols_never_outlast_theta_and_tile_each_run(trace: list[tuple[float, str | None]]) -> None:
    symbols = symbol_sequence(trace, THETA)
    for symbol in symbols:
        assert 0.0 <= symbol.duration <= THETA[symbol.action] + 1e-12
    for before, after in itertools.pairwise(symbols):
        if before.reason in ("switch", "timeout"):
            assert after.start == before.end
        if before.reason == "timeout":
            assert after.action == before.action
    active_time = sum(
        later - now for (now, active), (later, _) in itertools.pairwise(trace) if active is not None
    )
    assert math.isclose(sum(s.duration for s in symbols), active_time, abs_tol=1e-9)

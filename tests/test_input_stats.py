"""InputStats: bad input is counted by kind and each kind is logged at a bounded rate of the caller's clock."""

from __future__ import annotations

import logging
import math

import pytest

from robostack.input_stats import InputStats


def test_each_kind_is_logged_once_per_interval(caplog: pytest.LogCaptureFixture) -> None:
    stats = InputStats(logging.getLogger("test.stats"), log_interval=10.0)
    with caplog.at_level(logging.WARNING, logger="test.stats"):
        for step in range(100):
            stats.count("not_protobuf", step * 0.1, "garbage")  # 10 s of garbage
            stats.count("non_finite", step * 0.1, "NaN")
        stats.count("not_protobuf", 10.5, "garbage")
    assert stats.counts == {"not_protobuf": 101, "non_finite": 100}
    assert stats.total == 201 and stats["non_finite"] == 100
    assert stats.as_dict() == {"non_finite": 100, "not_protobuf": 101}
    messages = [record.getMessage() for record in caplog.records]
    assert len(messages) == 3
    assert messages[-1].startswith("not_protobuf: garbage") and "+99 more" in messages[-1]


def test_a_clock_going_backwards_or_nan_does_not_silence_a_kind(caplog: pytest.LogCaptureFixture) -> None:
    stats = InputStats(logging.getLogger("test.stats"), log_interval=10.0)
    with caplog.at_level(logging.WARNING, logger="test.stats"):
        stats.count("x", 100.0)
        stats.count("x", 50.0)
        stats.count("x", math.nan)
    assert len(caplog.records) == 3

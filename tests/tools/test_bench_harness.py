"""The bench's measuring part: subject and reference alternate, and each row keeps medians and bests."""

from __future__ import annotations

import pytest

from tools.benchmarks import harness
from tools.benchmarks.harness import Comparison


def test_a_row_keeps_the_median_and_the_best_sample_of_each(monkeypatch: pytest.MonkeyPatch) -> None:
    """Scripted per-call times: subject and reference samples alternate, the median is the row's figure and the
    best the fastest sample (a shared machine only ever adds time)."""
    times = iter([5e-3, 9e-3, 3e-3, 8e-3, 4e-3, 7e-3])  # subject, reference, subject, ...
    monkeypatch.setattr(harness, "_calls_for", lambda run, budget_s: 1)
    monkeypatch.setattr(harness, "_per_call", lambda run, calls: next(times))
    result = harness.measure(
        Comparison("row", "subject", lambda: None, reference="reference", reference_run=lambda: None),
        samples=3,
    )
    assert (result.median_s, result.best_s) == (4e-3, 3e-3)  # subject: 5, 3, 4 ms
    assert (result.reference_median_s, result.reference_best_s) == (8e-3, 7e-3)  # reference: 9, 8, 7 ms
    assert result.ratio == 2.0


def test_a_row_without_a_reference_has_no_reference_best() -> None:
    result = harness.measure(Comparison("row", "subject", lambda: None), samples=3, sample_s=1e-4)
    assert result.best_s is not None and result.best_s <= result.median_s
    assert result.reference_best_s is None and result.reference_median_s is None

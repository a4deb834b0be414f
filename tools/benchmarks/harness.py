"""The measuring part of ``make bench``: a subject and its reference, timed side by side in one run.

Each benchmark module in this folder (``bench_*.py``) defines ``comparisons() -> list[Comparison]``. The runner
times subject and reference alternately, in the same process and the same minute, so that the machine's mood
affects both; it reports medians per call and the ratio reference / subject (> 1: the subject is faster). Each
row also keeps the best sample of each (``best_s``, ``reference_best_s``): another process only ever adds time,
so the best of the samples moves least with a shared machine's load when two days are compared.
Benchmarks live here, not in unit tests: speed is measured, not asserted.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Comparison:
    """One measured thing. ``reference`` is what it is compared with; ``None`` measures the subject alone."""

    name: str
    subject: str
    run: Callable[[], object]
    reference: str | None = None
    reference_run: Callable[[], object] | None = None
    unit: str = "call"
    extra: dict[str, float] | None = None
    """Measured numbers that are not times (e.g. a tracker's accuracy), copied into the result as they are."""
    target_ratio: float | None = None
    """The ratio reference / subject the design or an issue asks for (e.g. 50: at least 50x faster); the result
    says whether this run met it. Reported, never asserted: speed is measured, not tested."""
    key: str | None = None
    """A stable id of the row (``"vision_decode"``), which ``build/bench.json``'s summary reads its figures
    from (:mod:`tools.benchmarks.summary`); the names and subjects are for people and may change."""


@dataclass(frozen=True)
class Result:
    name: str
    subject: str
    median_s: float
    reference: str | None
    reference_median_s: float | None
    ratio: float | None
    unit: str
    samples: int
    extra: dict[str, float] | None = None
    target_ratio: float | None = None
    target_met: bool | None = None
    key: str | None = None
    best_s: float | None = None
    """The fastest sample's time per call (the median is the row's figure; this one drifts least with load)."""
    reference_best_s: float | None = None


def _per_call(run: Callable[[], object], calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        run()
    return (time.perf_counter() - start) / calls


def _calls_for(run: Callable[[], object], budget_s: float) -> int:
    """How many calls make one sample of about ``budget_s`` seconds."""
    calls = 1
    while True:
        elapsed = _per_call(run, calls) * calls
        if elapsed >= budget_s or calls >= 1 << 20:
            return calls
        calls *= 2 if elapsed <= 0 else max(2, min(10, int(budget_s / elapsed) + 1))


def measure(comparison: Comparison, samples: int = 15, sample_s: float = 0.02) -> Result:
    """Alternate subject and reference ``samples`` times; medians (and bests) of the per-call times."""
    subject_calls = _calls_for(comparison.run, sample_s)
    reference_run = comparison.reference_run
    reference_calls = _calls_for(reference_run, sample_s) if reference_run else 0
    subject_times, reference_times = [], []
    for _ in range(samples):
        subject_times.append(_per_call(comparison.run, subject_calls))
        if reference_run is not None:
            reference_times.append(_per_call(reference_run, reference_calls))
    subject_median = statistics.median(subject_times)
    reference_median = statistics.median(reference_times) if reference_times else None
    ratio = reference_median / subject_median if reference_median else None
    target = comparison.target_ratio
    return Result(
        name=comparison.name,
        subject=comparison.subject,
        median_s=subject_median,
        reference=comparison.reference,
        reference_median_s=reference_median,
        ratio=ratio,
        unit=comparison.unit,
        samples=samples,
        extra=comparison.extra,
        target_ratio=target,
        target_met=None if target is None or ratio is None else ratio >= target,
        key=comparison.key,
        best_s=min(subject_times),
        reference_best_s=min(reference_times) if reference_times else None,
    )

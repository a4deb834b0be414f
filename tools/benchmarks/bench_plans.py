"""Enumerating every distinct merge of the paper's four plans, against brute force over interleavings.

Walking all 840,840 interleavings of the four plans would take minutes a sample, so the brute-force
reference and the subject are compared on the first three plans (A, B, C: 27,720 interleavings), like for
like; the subject alone is also timed on all four plans.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from robostack.core.planfile import load_plans
from robostack.core.plans import enumerate_merges, merge
from tools.benchmarks.harness import Comparison

PLANS = Path(__file__).resolve().parents[2] / "examples" / "plans" / "soccer.toml"


def _interleavings(lengths: dict[str, int]) -> Iterator[list[str]]:
    total = sum(lengths.values())
    prefix: list[str] = []

    def extend() -> Iterator[list[str]]:
        if len(prefix) == total:
            yield prefix
            return
        for name, left in lengths.items():
            if left:
                lengths[name] -= 1
                prefix.append(name)
                yield from extend()
                prefix.pop()
                lengths[name] += 1

    return extend()


def comparisons() -> list[Comparison]:
    plans = load_plans(PLANS).plans
    three = {name: plans[name] for name in ("A", "B", "C")}

    def brute_force() -> set[tuple[str, ...]]:
        return {merge(three, order) for order in _interleavings({n: len(s) for n, s in three.items()})}

    return [
        Comparison(
            "merge enumeration, plans A+B+C",
            "enumerate_merges (memoised)",
            lambda: enumerate_merges(three),
            "brute force over 27,720 interleavings",
            brute_force,
        ),
        Comparison(
            "merge enumeration, all four plans",
            "enumerate_merges (memoised)",
            lambda: enumerate_merges(plans),
        ),
    ]

"""Section 5 of the paper (Fig. 3): plans, their merge into one ordering, and Theorem 1's hypothesis.

A *plan* is a sequence of EAs in execution order (lowest priority first) where each EA's postcondition ψ
implies the next one's precondition φ and the last ψ implies the mission. Several plans are *merged* into one
ordering by interleaving them, keeping each plan's relative order; an EA that appears more than once keeps only
its highest-indexed appearance.

Any merge satisfies Theorem 1's hypothesis: take an EA e and the plan P of its highest appearance. Its
successor in P comes after that appearance in the interleaving, and the successor's own kept appearance is at
least as high, so it stays above e (or e is P's last EA and ψ_e implies the mission). ``check`` verifies the
hypothesis for any ordering, merged or written by hand, from what the plans say.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache

from robostack.core.action import unique_names
from robostack.core.errors import RobostackError

Plans = Mapping[str, Sequence[str]]


@dataclass(frozen=True)
class PlanSet:
    """The plans of a plans file and the implications they declare.

    Attributes:
        mission: name of the mission predicate φ*.
        plans: plan name -> EA names in execution order (lowest priority first).
        implies: extra ψ_a ⇒ φ_b that no plan states, as a -> [b, ...]; b may be the mission.
    """

    mission: str
    plans: Mapping[str, tuple[str, ...]]
    implies: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.plans:
            raise ValueError("plans: expected at least one plan")
        for name, steps in self.plans.items():
            if not steps:
                raise ValueError(f"plan {name!r}: expected at least one elementary action")
            unique_names(list(steps), f"plan {name!r}")
            if self.mission in steps:
                raise ValueError(f"plan {name!r}: the mission {self.mission!r} is not an elementary action")

    @property
    def actions(self) -> frozenset[str]:
        """Every EA some plan mentions."""
        return frozenset(action for steps in self.plans.values() for action in steps)

    def implications(self) -> dict[str, frozenset[str]]:
        """What each EA's ψ is known to imply: its successors in every plan, [implies], and the mission."""
        known: dict[str, set[str]] = {}
        for steps in self.plans.values():
            for here, after in zip(steps, [*steps[1:], self.mission], strict=True):
                known.setdefault(here, set()).add(after)
        for here, targets in self.implies.items():
            known.setdefault(here, set()).update(targets)
        return {action: frozenset(targets) for action, targets in known.items()}


def merge(plans: Plans, interleaving: Sequence[str]) -> tuple[str, ...]:
    """Interleave plans as ``interleaving`` says, then keep each EA's highest appearance only.

    Args:
        plans: plan name -> EAs in order.
        interleaving: plan names, one a position, each plan named exactly as often as it has EAs; the k-th
            time a plan is named, its k-th EA goes there.

    Returns:
        The merged ordering, lowest priority first.
    """
    wanted = {name: len(steps) for name, steps in plans.items()}
    given = Counter(interleaving)
    if given != Counter(wanted):
        unknown = sorted(set(given) - set(wanted))
        if unknown:
            raise ValueError(f"interleaving: unknown plans {unknown}; plans are {sorted(wanted)}")
        wrong = {name: given[name] for name in wanted if given[name] != wanted[name]}
        raise ValueError(f"interleaving: each plan must appear once per EA {wanted}, got {wrong}")
    cursor = dict.fromkeys(plans, 0)
    sequence = []
    for name in interleaving:
        sequence.append(plans[name][cursor[name]])
        cursor[name] += 1
    last = {action: position for position, action in enumerate(sequence)}
    return tuple(action for position, action in enumerate(sequence) if last[action] == position)


MAX_ORDERINGS = 100_000
"""The default limit of :func:`enumerate_merges`: how many distinct orderings it may produce."""
WORK_PER_ORDERING = 16
"""The enumeration may build at most this many partial orderings per allowed ordering before it gives up."""


class MergeLimitError(RobostackError, ValueError):
    """The plans merge into more distinct orderings (or take more work) than the limit allows."""

    def __init__(self, limit: int, reason: str) -> None:
        self.limit = limit
        super().__init__(reason)


def enumerate_merges(plans: Plans, limit: int | None = MAX_ORDERINGS) -> list[tuple[str, ...]]:
    """Every distinct ordering that some interleaving of ``plans`` yields, sorted.

    Counting interleavings is hopeless (the paper's four plans have 12.6 million); distinct results are few
    (420). So the interleaving is built from its end: read backwards, an EA's first appearance is its kept
    (highest) one and is emitted, later ones are dropped. The result depends only on how much of each plan is
    still unread, so the sets of orderings are memoized on that tuple of prefix lengths — ∏(len_i + 1) states.

    The count can still be factorial (n one-EA plans give n! orderings), so ``limit`` bounds it: a
    ``MergeLimitError`` as soon as one memoized set holds more than ``limit`` orderings (each such set maps
    one-to-one into the final result, so the result would be larger too), or once ``WORK_PER_ORDERING ×
    limit`` partial orderings were built (many plans sharing EAs: few results, many states). ``None``: no limit.
    """
    sequences = [tuple(steps) for steps in plans.values()]
    if not sequences or any(not steps for steps in sequences):
        raise ValueError("plans: expected at least one plan, each with at least one elementary action")
    budget = [math.inf if limit is None else WORK_PER_ORDERING * limit]
    most = math.inf if limit is None else limit

    @cache
    def orderings(prefix: tuple[int, ...]) -> frozenset[tuple[str, ...]]:
        """The orderings of the unread prefixes, given that everything after ``prefix`` is already placed."""
        if not any(prefix):
            return frozenset({()})
        placed = {action for steps, n in zip(sequences, prefix, strict=True) for action in steps[n:]}
        result: set[tuple[str, ...]] = set()
        for plan, n in enumerate(prefix):
            if n == 0:
                continue
            action = sequences[plan][n - 1]
            rest = orderings((*prefix[:plan], n - 1, *prefix[plan + 1 :]))
            if action in placed:
                result.update(rest)  # a later appearance is kept; this one is dropped
            else:
                result.update((*order, action) for order in rest)
            budget[0] -= len(rest) + len(prefix)  # the tuples built, and the bookkeeping per state
            if len(result) > most:
                raise MergeLimitError(
                    limit or 0, f"the plans merge into more than {limit} distinct orderings"
                )
            if budget[0] < 0:
                raise MergeLimitError(
                    limit or 0, f"enumerating the merges takes more than {WORK_PER_ORDERING} x {limit} steps"
                )
        return frozenset(result)

    try:
        found = orderings(tuple(len(steps) for steps in sequences))
    finally:
        orderings.cache_clear()
    return sorted(found)


def rank_merges(
    orderings: Sequence[Sequence[str]], p_hat: Mapping[str, float]
) -> list[tuple[float, tuple[str, ...]]]:
    """``orderings`` with their rate r (Theorem 1, from ``p_hat`` per EA name), best first: the smallest r (the
    fastest worst-case approach to the mission), ties in the orderings' order."""
    from robostack.core.analysis import rate  # analysis imports numpy; plans stays light without it

    return sorted(
        ((rate([p_hat[name] for name in order]), tuple(order)) for order in orderings),
        key=lambda item: (item[0], item[1]),
    )


@dataclass(frozen=True)
class Violation:
    """An EA of an ordering for which Theorem 1's hypothesis is not known to hold, and why."""

    action: str
    reason: str


@dataclass(frozen=True)
class CheckResult:
    violations: tuple[Violation, ...]

    @property
    def ok(self) -> bool:
        return not self.violations


def check(ordering: Sequence[str], plans: PlanSet) -> CheckResult:
    """Theorem 1's hypothesis: every EA's ψ implies the φ of a higher EA in ``ordering``, or the mission.

    What ψ implies is known from plan adjacency and the plans file's [implies]; nothing else is assumed. An
    EA that no plan mentions and [implies] says nothing about is a violation: nothing is known of it.
    """
    unique_names(list(ordering), "ordering")
    position = {action: index for index, action in enumerate(ordering)}
    known = plans.implications()
    size = len(ordering)
    violations = []
    for index, action in enumerate(ordering):
        targets = known.get(action, frozenset())
        if plans.mission in targets or any(position.get(t, -1) > index for t in targets):
            continue
        where = f"at position {index + 1} of {size} (1 = lowest priority)"
        if not targets:
            if action in plans.actions:
                reason = f"{where}: its postcondition is known to imply nothing"
            else:
                reason = f"{where}: no plan mentions it and [implies] declares nothing for it"
        else:
            placed = [f"{t} (position {position[t] + 1})" for t in sorted(targets) if t in position]
            absent = [t for t in sorted(targets) if t not in position]
            parts = []
            if placed:
                parts.append("not higher: " + ", ".join(placed))
            if absent:
                parts.append("not in the ordering: " + ", ".join(absent))
            reason = (
                f"{where}: its postcondition implies the precondition of no higher action ("
                + "; ".join(parts)
                + ")"
            )
        violations.append(Violation(action, reason))
    return CheckResult(tuple(violations))

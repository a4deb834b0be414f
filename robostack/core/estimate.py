"""p̂ and Θ measured from what an order-based policy decided, and Theorem 1's hypothesis checked against it.

The paper could not measure its transition probabilities (its Section 5 leaves it to future work). A run of
Algorithm 1 that records, every tick and for every agent, the ordering it played, the EA it applied and whether
that EA's ψ held (:class:`Step`) holds what they need:

- **An activation** of EA *A* is a maximal run of consecutive steps of one agent applying *A* under one ordering.
  Its outcome is read at the step after it, where the policy recorded *A*'s ψ in that state
  (``Step.handed_over``): the mission holds (or is seen within :data:`MISSION_LAG_S` after), or ψ_A holds —
  *A* reached its nominal result, the paper's eq. 2 — a **success**; otherwise a **failure**: *A*'s φ stopped
  holding before ψ_A did, or a higher EA's φ came true for another reason. The ordering changed without the
  mission (the game's phase switched orderings), the record ends or has a gap (:data:`MAX_GAP_S`):
  **censored**, neither; censored runs are counted, never guessed. A record without
  ψ at the hand-over (made before it was recorded) is judged by the ordering instead: an EA above *A* applied
  next is a success (the state reached a higher φ, which ψ_A is designed to bring about), one below or none a
  failure (:attr:`Counts.by_order` counts those).
- **p̂** of *A* is then a binomial proportion: successes of successes + failures. Reported as the point
  estimate and as a one-sided lower confidence bound (Clopper–Pearson, exact for a binomial: the bound a
  minimum success probability calls for); **Θ** as a high quantile of the successes' durations (first step to
  the step after the last).
- **Theorem 1's hypothesis** says ψ_A implies the φ of some higher EA or the mission. Algorithm 1 applies *A*
  only while no higher EA's φ holds and the mission does not; so a step that applied *A* and found ψ_A true is
  a counterexample by itself, with its time (:attr:`Counts.violations`).
- **Two rules for an outcome** (:data:`RULES`). ``psi`` is the paper's eq. 2, above. ``progress`` is what the
  proof of Theorem 1 actually uses: the worst-case chain P̂ dominates the run as long as, from EA *A*, the next
  EA applied is *higher* (or the mission holds) with probability at least p̂_A — whether or not ψ_A was reached
  on the way; down or none is a failure. Under the hypothesis a ψ success is a progress success, so the
  progress p̂ is at least the ψ p̂; where the hypothesis breaks (an EA *overtaken* by a higher φ before its ψ,
  or reaching ψ with nothing above it), the two part, and the bound needs the progress one. Its Θ is the
  quantile of *every* decided activation's duration, since the time bound needs each symbol to end within Θ_M.
- **Time to the mission**: :func:`kaplan_meier` estimates a survival P(T > t) from right-censored times (a
  start whose record ended before the mission), the measured curve the bound is set against.

Domain-free, as the rest of :mod:`robostack.core`: agents, EA names and orderings are whatever the caller's
policy has (a robot of an SSL team; the ordering by game phase).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TypeVar

import numpy as np
from scipy.stats import beta

Agent = TypeVar("Agent", bound=Hashable)

MAX_GAP_S = 0.5
"""s between two steps of an agent beyond which the record has a gap: an activation across it is censored."""

MISSION_LAG_S = 1.0
"""s after an activation's hand-over within which the mission, seen then, counts as reached at the hand-over:
the world takes time to show a result an EA brought about (a shot's ball is in flight for up to ≈ 1 s before
the game controller sees the goal and says so), while the agent has gone on to another EA."""

PSI, PROGRESS = "psi", "progress"
RULES = (PSI, PROGRESS)
"""How an activation's outcome is judged (see the module docstring)."""


@dataclass(frozen=True, slots=True)
class Step:
    """One agent's decision at one tick: the ordering it played, the EA applied (``None``: none, the mission
    held or no φ did), whether that EA's ψ held, whether the mission φ* held."""

    t: float
    ordering: str
    active: str | None
    postcondition: bool | None
    mission: bool
    handed_over: bool | None = None
    """On the step after an activation ended: the ended EA's ψ in this step's state (``None`` elsewhere, or
    when not recorded)."""


@dataclass(frozen=True)
class Outcomes:
    """One rule's outcomes of an EA's activations: successes, failures and the durations its Θ is read from."""

    successes: int
    failures: int
    durations: Sequence[float]
    """s: the successes' durations (``psi``), or every decided activation's (``progress``)."""

    @property
    def decided(self) -> int:
        """Activations with an outcome: successes + failures."""
        return self.successes + self.failures

    def p_hat_point(self) -> float | None:
        return self.successes / self.decided if self.decided else None

    def p_hat(self, confidence: float = 0.95) -> float | None:
        """The one-sided lower ``confidence`` bound on p (Clopper–Pearson); ``None`` without an outcome."""
        return lower_bound(self.successes, self.decided, confidence) if self.decided else None

    def theta(self, quantile: float = 0.95) -> float | None:
        """The ``quantile`` of the durations (s); ``None`` without one."""
        if not self.durations:
            return None
        return float(np.quantile(np.asarray(self.durations), quantile, method="higher"))


@dataclass
class Counts:
    """What one EA's activations came to (see the module docstring)."""

    activations: int = 0
    successes: int = 0
    failures: int = 0
    censored: int = 0
    by_order: int = 0
    """Outcomes judged by the ordering, for want of ψ at the hand-over (see the module docstring)."""
    durations: list[float] = field(default_factory=list)
    """s, the successes' durations."""
    violations: list[tuple[float, Hashable, str]] = field(default_factory=list)
    """(t, agent, ordering) of each step that applied the EA with its ψ true and the mission false."""
    advanced: int = 0
    """The ``progress`` rule's successes: a higher EA applied next, or the mission."""
    fell_back: int = 0
    """The ``progress`` rule's failures: a lower EA, or none, applied next."""
    decided_durations: list[float] = field(default_factory=list)
    """s, every activation's duration that the ``progress`` rule decided."""

    def outcomes(self, rule: str = PSI) -> Outcomes:
        """The outcomes by ``rule`` (:data:`RULES`)."""
        if rule == PSI:
            return Outcomes(self.successes, self.failures, self.durations)
        if rule == PROGRESS:
            return Outcomes(self.advanced, self.fell_back, self.decided_durations)
        raise ValueError(f"rule: expected one of {', '.join(RULES)}, got {rule!r}")

    @property
    def decided(self) -> int:
        """Activations with a ``psi`` outcome: successes + failures."""
        return self.successes + self.failures

    def p_hat_point(self) -> float | None:
        return self.outcomes().p_hat_point()

    def p_hat(self, confidence: float = 0.95) -> float | None:
        """The ``psi`` rule's one-sided lower ``confidence`` bound on p; ``None`` without an outcome."""
        return self.outcomes().p_hat(confidence)

    def theta(self, quantile: float = 0.95) -> float | None:
        """The ``quantile`` of the successes' durations (s); ``None`` without a success."""
        return self.outcomes().theta(quantile)


def lower_bound(successes: int, trials: int, confidence: float = 0.95) -> float:
    """The exact (Clopper–Pearson) one-sided lower ``confidence`` bound on a binomial p: the p whose chance of
    ``successes`` or more in ``trials`` is ``1 − confidence``; 0 with no success."""
    if not 0 <= successes <= trials or trials < 1:
        raise ValueError(f"expected 0 <= successes <= trials, trials >= 1; got {successes} of {trials}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence: expected a level in (0, 1), got {confidence!r}")
    if successes == 0:
        return 0.0
    return float(beta.ppf(1.0 - confidence, successes, trials - successes + 1))


def tally(steps: Mapping[Agent, Sequence[Step]], orderings: Mapping[str, Sequence[str]]) -> dict[str, Counts]:
    """Every EA's activations, outcomes and violations over the agents' ``steps`` (each agent's in time order).

    ``orderings`` gives each ordering's EA names, lowest priority first; an EA's counts add up over every
    ordering it plays in (an EA is the same 5-tuple wherever it is placed).
    """
    rank = {name: {action: index for index, action in enumerate(order)} for name, order in orderings.items()}
    counts: dict[str, Counts] = {}
    for agent, agent_steps in steps.items():
        run_start: Step | None = None
        mission_at = _next_mission(agent_steps)
        for index, step in enumerate(agent_steps):
            if step.active is None:
                continue
            tally_of = counts.setdefault(step.active, Counts())
            if step.postcondition and not step.mission:
                tally_of.violations.append((step.t, agent, step.ordering))
            if run_start is None:  # the step before ended an activation, or applied none
                run_start = step
                tally_of.activations += 1
            following = agent_steps[index + 1] if index + 1 < len(agent_steps) else None
            if following is not None and _continues(step, following):
                continue
            if (
                following is not None
                and not following.mission
                and mission_at[index + 1] - following.t <= MISSION_LAG_S
            ):
                following = replace(following, mission=True)  # the mission, seen a moment later
            if following is None or _censored(step, following):
                tally_of.censored += 1
                run_start = None
                continue
            duration = following.t - run_start.t
            advanced = _progress(step, following, rank.get(step.ordering, {}))
            if advanced is not None:
                tally_of.advanced += advanced
                tally_of.fell_back += not advanced
                tally_of.decided_durations.append(duration)
            outcome, by_order = _outcome(following, advanced)
            tally_of.by_order += by_order
            if outcome is None:
                tally_of.censored += 1
            elif outcome:
                tally_of.successes += 1
                tally_of.durations.append(duration)
            else:
                tally_of.failures += 1
            run_start = None
    return counts


def _next_mission(steps: Sequence[Step]) -> list[float]:
    """For each step, the time of the first step at or after it in which the mission held (∞: none)."""
    out = [math.inf] * (len(steps) + 1)
    for index in range(len(steps) - 1, -1, -1):
        out[index] = steps[index].t if steps[index].mission else out[index + 1]
    return out


def _continues(before: Step, after: Step) -> bool:
    """``after`` goes on applying what ``before`` applied: same EA, same ordering, no gap."""
    return (
        before.active == after.active
        and before.ordering == after.ordering
        and 0.0 <= after.t - before.t <= MAX_GAP_S
    )


def _censored(last: Step, following: Step) -> bool:
    """The activation ending at ``last`` has no outcome at ``following``: a gap, or the ordering changes
    without the mission (a goal switches the game to STOP, and so the ordering, in the same tick: that is the
    mission reached, not a censored run). The record's end censors too (no ``following``: the caller's)."""
    return not 0.0 <= following.t - last.t <= MAX_GAP_S or (
        following.ordering != last.ordering and not following.mission
    )


def _outcome(following: Step, advanced: bool | None) -> tuple[bool | None, bool]:
    """The ``psi`` rule's success, failure, or ``None`` (censored) for an activation handed over at
    ``following``, and whether the ordering judged it: a record without ψ at the hand-over falls back on the
    ``progress`` rule's verdict ``advanced``."""
    if following.mission or following.handed_over is not None:
        return following.mission or bool(following.handed_over), False
    return advanced, advanced is not None


def _progress(last: Step, following: Step, rank: Mapping[str, int]) -> bool | None:
    """The ``progress`` rule at an uncensored hand-over: the mission or a higher EA next (``True``), a lower
    one or none (``False``), not comparable (``None``)."""
    if following.mission:
        return True
    if following.active is None:  # no φ held: the stop a hole in the preconditions gets
        return False
    here, there = rank.get(last.active or ""), rank.get(following.active)
    if here is None or there is None:  # an EA the ordering does not name: nothing to compare
        return None
    return there > here


def chain(
    counts: Mapping[str, Counts], order: Iterable[str], confidence: float = 0.95, rule: str = PSI
) -> list[float] | None:
    """The measured p̂ (lower bounds, by ``rule``) of ``order``'s EAs, lowest priority first, for Theorem 1's r;
    ``None`` when one of them has no outcome or a bound of 0 (the chain's P̂ needs every p̂ in (0, 1])."""
    values = []
    for name in order:
        measured = counts.get(name)
        value = None if measured is None else measured.outcomes(rule).p_hat(confidence)
        if value is None or value <= 0.0:
            return None
        values.append(value)
    return values


def kaplan_meier(times: Sequence[float], observed: Sequence[bool]) -> tuple[list[float], list[float]]:
    """The Kaplan–Meier estimate of a survival function P(T > t) from right-censored samples.

    ``times[i]`` is when sample *i* ended: the event (``observed[i]``) or the end of its record (censored: all we
    know is T > times[i]). Returns the distinct event times, ascending, and the survival just after each: a step
    function that is 1 before the first. A censored time equal to an event time counts as still at risk then
    (the usual convention)."""
    if len(times) != len(observed):
        raise ValueError(
            f"times and observed: expected the same length, got {len(times)} and {len(observed)}"
        )
    if any(not (time >= 0.0 and math.isfinite(time)) for time in times):
        raise ValueError("times: expected finite durations >= 0 s")
    order = sorted(range(len(times)), key=lambda index: times[index])
    at_risk, survival = len(times), 1.0
    event_times: list[float] = []
    values: list[float] = []
    index = 0
    while index < len(order):
        time = times[order[index]]
        events = ended = 0
        while index < len(order) and times[order[index]] == time:
            events += bool(observed[order[index]])
            ended += 1
            index += 1
        if events:
            survival *= 1.0 - events / at_risk
            event_times.append(time)
            values.append(survival)
        at_risk -= ended
    return event_times, values


def survival_at(curve: tuple[Sequence[float], Sequence[float]], t: float) -> float:
    """The step function ``curve`` (:func:`kaplan_meier`) read at ``t``: the survival after the last event
    time at or before ``t``, 1 before the first."""
    event_times, values = curve
    position = bisect_right(event_times, t)
    return 1.0 if position == 0 else values[position - 1]

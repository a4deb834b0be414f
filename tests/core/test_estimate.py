"""p̂ and Θ from recorded decisions (robostack/core/estimate.py): outcomes, bounds, Theorem 1's counterexamples."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.stats import binom

from robostack.core.estimate import (
    MAX_GAP_S,
    MISSION_LAG_S,
    PROGRESS,
    PSI,
    Counts,
    Step,
    chain,
    kaplan_meier,
    lower_bound,
    survival_at,
    tally,
)

ORDER = {"running": ["wander", "acquire", "shoot"], "stop": ["keep_distance"]}
DT = 0.01


def run(*parts: tuple[str | None, int], ordering: str = "running", start: float = 0.0) -> list[Step]:
    """Steps of one agent: each part an EA (or None) applied for that many ticks."""
    steps, t = [], start
    for active, ticks in parts:
        for _ in range(ticks):
            steps.append(Step(t, ordering, active, False if active else None, False))
            t = round(t + DT, 9)
    return steps


def test_up_is_a_success_down_a_failure_and_the_duration_runs_to_the_hand_over() -> None:
    steps = run(("wander", 3), ("acquire", 5), ("shoot", 2), ("acquire", 4), ("wander", 1))
    counts = tally({"robot 1": steps}, ORDER)
    assert (counts["wander"].activations, counts["wander"].successes, counts["wander"].censored) == (2, 1, 1)
    assert counts["wander"].durations == [pytest.approx(0.03)]
    acquire = counts["acquire"]
    assert (acquire.activations, acquire.successes, acquire.failures) == (2, 1, 1)
    assert acquire.durations == [pytest.approx(0.05)]
    assert (counts["shoot"].successes, counts["shoot"].failures) == (0, 1)  # fell back to acquire


def test_psi_at_the_hand_over_decides_where_it_was_recorded() -> None:
    def ended(psi: bool, then: str) -> list[Step]:
        steps = run(("acquire", 3))
        return [*steps, Step(0.03, "running", then, False, False, handed_over=psi)]

    counts = tally(
        {"kicked, then lower": ended(True, "wander"), "higher, psi not reached": ended(False, "shoot")}, ORDER
    )
    acquire = counts["acquire"]
    assert (acquire.successes, acquire.failures, acquire.by_order) == (1, 1, 0)  # ψ, not the ordering, judged
    assert acquire.durations == [pytest.approx(0.03)]
    old_record = tally({"a": run(("acquire", 3), ("shoot", 1))}, ORDER)["acquire"]
    assert (old_record.successes, old_record.by_order) == (1, 1)  # no ψ recorded: up the ordering


def test_the_mission_is_a_success_and_no_ea_a_failure() -> None:
    steps = run(("acquire", 2))
    steps.append(Step(0.02, "running", None, None, True))  # scored
    stuck = run(("wander", 2), (None, 1))  # no φ held: the stop a hole in the preconditions gets
    counts = tally({"a": steps, "b": stuck}, ORDER)
    assert counts["acquire"].successes == 1 and counts["wander"].failures == 1


def test_a_phase_change_a_gap_or_the_end_censors() -> None:
    phase = run(("acquire", 3)) + run(("keep_distance", 2), ordering="stop", start=0.03)
    gap = run(("wander", 2)) + run(("acquire", 2), start=0.01 + MAX_GAP_S + 0.1)
    counts = tally({"phase": phase, "gap": gap}, ORDER)
    assert counts["acquire"].censored == 2 and counts["acquire"].decided == 0
    assert counts["keep_distance"].censored == 1
    assert counts["wander"].censored == 1  # the gap cut it: not a success although acquire came next
    assert counts["acquire"].p_hat() is None and counts["acquire"].theta() is None


def test_a_gap_splits_one_ea_into_two_activations() -> None:
    steps = run(("wander", 2)) + run(("wander", 2), start=0.01 + MAX_GAP_S + 0.1)
    assert tally({"a": steps}, ORDER)["wander"].activations == 2


def test_psi_true_while_applied_is_a_counterexample_to_theorem_1s_hypothesis() -> None:
    steps = [
        Step(0.0, "running", "acquire", False, False),
        Step(0.01, "running", "acquire", True, False),  # ψ held, and no higher φ did (acquire was applied)
        Step(0.02, "running", "acquire", True, True),  # the mission held: not a counterexample
    ]
    assert tally({"robot 3": steps}, ORDER)["acquire"].violations == [(0.01, "robot 3", "running")]


def test_the_lower_bound_on_known_values() -> None:
    # all n successes: P(X >= n) = p^n = alpha at the bound, so p = alpha^(1/n)
    assert lower_bound(10, 10, 0.95) == pytest.approx(0.05 ** (1 / 10), rel=1e-12)
    assert lower_bound(0, 7) == 0.0
    assert Counts(successes=5, failures=5).p_hat_point() == 0.5
    assert lower_bound(5, 10, 0.95) < 0.5
    with pytest.raises(ValueError):
        lower_bound(3, 2)
    with pytest.raises(ValueError):
        lower_bound(1, 2, 1.0)


@given(
    st.integers(1, 400).flatmap(lambda n: st.tuples(st.integers(1, n), st.just(n))),
    st.sampled_from([0.9, 0.95, 0.99]),
)
def test_the_bound_leaves_exactly_one_minus_the_confidence_above(
    case: tuple[int, int], confidence: float
) -> None:
    successes, trials = case
    bound = lower_bound(successes, trials, confidence)
    assert 0.0 < bound <= successes / trials
    # at the bound, seeing this many successes or more has probability 1 − confidence
    assert binom.sf(successes - 1, trials, bound) == pytest.approx(1.0 - confidence, rel=1e-6)


def test_theta_is_the_high_quantile_of_the_successes() -> None:
    counts = Counts(successes=20, durations=[float(i) for i in range(1, 21)])
    # "higher": a duration that was measured, never one between two (0.95 × 19 = 18.05 → the 20th)
    assert counts.theta(0.95) == 20.0 and counts.theta(0.5) == 11.0


def test_the_chain_needs_every_ea_with_an_outcome_and_a_positive_bound() -> None:
    good = {name: Counts(successes=9, failures=1) for name in ORDER["running"]}
    p = chain(good, ORDER["running"])
    assert p is not None and len(p) == 3 and all(0 < value < 0.9 for value in p)
    assert chain({**good, "shoot": Counts(failures=4)}, ORDER["running"]) is None
    assert chain({"wander": good["wander"]}, ORDER["running"]) is None
    assert math.isclose(p[0], lower_bound(9, 10))


def test_progress_judges_by_the_next_ea_even_where_psi_was_recorded() -> None:
    def ended(psi: bool, then: str) -> list[Step]:
        return [*run(("acquire", 3)), Step(0.03, "running", then, False, False, handed_over=psi)]

    counts = tally(
        {
            "ψ, then down": ended(True, "wander"),
            "overtaken": ended(False, "shoot"),
            "ψ, up": ended(True, "shoot"),
        },
        ORDER,
    )["acquire"]
    assert (counts.successes, counts.failures) == (2, 1)  # ψ: the two that reached it
    assert (counts.advanced, counts.fell_back) == (2, 1)  # progress: the two that went up
    psi, progress = counts.outcomes(PSI), counts.outcomes(PROGRESS)
    assert (psi.successes, progress.successes, progress.decided) == (2, 2, 3)
    # every decided activation's duration: what Θ_M must bound
    assert list(progress.durations) == [pytest.approx(0.03)] * 3
    assert chain({"acquire": counts}, ["acquire"], rule=PROGRESS) == [progress.p_hat()]
    with pytest.raises(ValueError, match="rule"):
        counts.outcomes("neither")


def test_the_mission_ends_an_activation_even_as_the_phase_switches_and_a_moment_later() -> None:
    goal_now = [*run(("shoot", 2)), Step(0.02, "stop", None, None, True)]  # the goal's STOP, seen at once
    soon = [*run(("shoot", 2), ("wander", 30)), Step(0.32, "stop", None, None, True)]  # ball in flight 0.3 s
    late = [*run(("shoot", 2), ("wander", 1)), *run(("wander", 1), start=0.03 + MISSION_LAG_S + 0.01)]
    late.append(Step(late[-1].t + DT, "stop", None, None, True))
    counts = tally({"now": goal_now, "soon": soon}, ORDER)
    assert (counts["shoot"].successes, counts["shoot"].advanced, counts["shoot"].censored) == (2, 2, 0)
    assert counts["wander"].successes == 1  # wander was applied when the goal was seen
    far = tally({"late": late}, ORDER)["shoot"]
    assert (far.successes, far.advanced) == (0, 0)  # the goal came too late to be the shot's


def test_kaplan_meier_on_known_values() -> None:
    # 5 samples: events at 1, 3 (two), censored at 2 and 4
    times, values = kaplan_meier([1.0, 2.0, 3.0, 3.0, 4.0], [True, False, True, True, False])
    assert times == [1.0, 3.0]
    assert values == pytest.approx([4 / 5, 4 / 5 * (1 - 2 / 3)])  # at 3: 3 at risk, 2 events
    assert survival_at((times, values), 0.5) == 1.0
    assert survival_at((times, values), 1.0) == pytest.approx(0.8)
    assert survival_at((times, values), 10.0) == pytest.approx(values[-1])
    assert kaplan_meier([], []) == ([], [])
    with pytest.raises(ValueError):
        kaplan_meier([1.0], [True, False])
    with pytest.raises(ValueError):
        kaplan_meier([math.nan], [True])


@given(st.lists(st.floats(0.0, 100.0), min_size=1, max_size=60))
def test_kaplan_meier_without_censoring_is_the_empirical_survival(samples: list[float]) -> None:
    curve = kaplan_meier(samples, [True] * len(samples))
    for t in [*samples, 0.0, 50.0, 100.0]:
        empirical = sum(sample > t for sample in samples) / len(samples)
        assert survival_at(curve, t) == pytest.approx(empirical, abs=1e-12)


@given(st.lists(st.tuples(st.floats(0.0, 50.0), st.booleans()), min_size=1, max_size=60))
def test_kaplan_meier_is_a_non_increasing_step_in_zero_one(samples: list[tuple[float, bool]]) -> None:
    times, values = kaplan_meier([t for t, _ in samples], [seen for _, seen in samples])
    assert times == sorted(set(times)) and len(times) == len(values)
    assert all(0.0 <= v <= 1.0 for v in values) and values == sorted(values, reverse=True)


def test_a_mission_soon_after_a_phase_switch_is_the_eas_not_a_censored_run() -> None:
    """A free kick taken (its ordering left for running play's) and the goal seen 0.2 s later: a success of the
    kick; the same phase switch with no goal after it stays censored."""
    orderings = {**ORDER, "free_kick_ours": ["wander", "free_kick"]}
    kick = run(("free_kick", 3), ordering="free_kick_ours")
    scored = [*kick, *run(("wander", 20), start=0.03), Step(0.23, "stop", None, None, True)]
    no_goal = [*kick, *run(("wander", 200), start=0.03)]
    counts = tally({"scored": scored}, orderings)["free_kick"]
    assert (counts.successes, counts.advanced, counts.censored) == (1, 1, 0)
    counts = tally({"no goal": no_goal}, orderings)["free_kick"]
    assert (counts.decided, counts.censored) == (0, 1)

"""Fig. 3: merging plans into orderings, enumerating every distinct merge, and checking Theorem 1."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.core import PlanSet, check, enumerate_merges, merge
from robostack.core.planfile import load_plans
from tests.budgets import budgets

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "plans"


def interleavings(plans: dict[str, tuple[str, ...]]):
    """Every distinct interleaving of the plans (brute force, for small plan sets)."""
    remaining = {name: len(steps) for name, steps in plans.items()}
    total = sum(remaining.values())

    def extend(prefix: list[str]):
        if len(prefix) == total:
            yield tuple(prefix)
            return
        for name in plans:
            if remaining[name]:
                remaining[name] -= 1
                prefix.append(name)
                yield from extend(prefix)
                prefix.pop()
                remaining[name] += 1

    yield from extend([])


def test_merge_interleaves_and_keeps_the_highest_appearance() -> None:
    plans = {"A": ("x", "s"), "B": ("s", "y")}
    assert merge(plans, ["A", "B", "B", "A"]) == ("x", "y", "s")
    assert merge(plans, ["B", "A", "A", "B"]) == ("x", "s", "y")


def test_merge_rejects_a_wrong_interleaving() -> None:
    plans = {"A": ("x", "s"), "B": ("y",)}
    with pytest.raises(ValueError, match="unknown plans"):
        merge(plans, ["A", "A", "C"])
    with pytest.raises(ValueError, match="once per EA"):
        merge(plans, ["A", "B"])


plan_sets = st.dictionaries(
    st.sampled_from("ABC"),
    st.lists(st.sampled_from("abcdef"), min_size=1, max_size=4, unique=True).map(tuple),
    min_size=1,
    max_size=3,
)


@budgets(quick=15, long=400)
def test_enumeration_equals_brute_force(budget: int) -> None:
    @settings(max_examples=budget)
    @given(plan_sets)
    def enumeration(plans: dict[str, tuple[str, ...]]) -> None:
        brute = {merge(plans, order) for order in interleavings(plans)}
        assert enumerate_merges(plans) == sorted(brute)

    enumeration()


@settings(max_examples=80)
@given(plan_sets)
def test_every_merge_passes_check_and_keeps_each_plans_order(plans: dict[str, tuple[str, ...]]) -> None:
    plan_set = PlanSet(mission="done", plans=plans)
    for ordering in enumerate_merges(plans):
        assert check(ordering, plan_set).ok, ordering
        assert set(ordering) == plan_set.actions
        # An EA of one plan only appears once, where the interleaving put it: those keep their plan's order.
        # (A shared EA moves to its highest appearance and may overtake a plan neighbour; `check` above still
        # finds it a higher successor, which is all Theorem 1 needs.)
        position = {action: index for index, action in enumerate(ordering)}
        for name, steps in plans.items():
            others = {a for other, more in plans.items() if other != name for a in more}
            own = [position[a] for a in steps if a not in others]
            assert own == sorted(own)


def test_the_papers_plans_merge_into_the_papers_ordering() -> None:
    plans = load_plans(EXAMPLES / "soccer.toml")
    orderings = enumerate_merges(plans.plans)  # its speed is measured by `make bench`, not asserted here
    paper = (
        "wander",
        "acquire_to_maneuver",
        "maneuver",
        "acquire_to_pass",
        "pass",
        "defend",
        "avoid_collision",
        "acquire_to_shoot",
        "shoot",
    )
    assert paper in orderings
    assert len(orderings) == len(set(orderings))
    # The four plans share only their tail (acquire_to_shoot, shoot), so every plan keeps its whole order.
    for ordering in orderings:
        position = {action: index for index, action in enumerate(ordering)}
        for steps in plans.plans.values():
            assert [position[a] for a in steps] == sorted(position[a] for a in steps)
        assert check(ordering, plans).ok


def test_check_names_every_violator_and_why() -> None:
    plans = PlanSet(
        mission="goal", plans={"A": ("wander", "acquire", "shoot")}, implies={"defend": ("shoot",)}
    )
    result = check(["acquire", "wander", "shoot", "defend", "dance"], plans)
    assert not result.ok
    reasons = {v.action: v.reason for v in result.violations}
    assert set(reasons) == {"wander", "defend", "dance"}
    assert "acquire (position 1)" in reasons["wander"]
    assert "shoot (position 3)" in reasons["defend"]
    assert "no plan mentions it" in reasons["dance"]


def test_check_uses_declared_implications_and_the_mission() -> None:
    plans = PlanSet(mission="goal", plans={"A": ("acquire", "shoot")}, implies={"dance": ("shoot",)})
    assert check(["dance", "acquire", "shoot"], plans).ok
    # acquire's only known successor is absent
    result = check(["acquire"], plans)
    assert "not in the ordering: shoot" in result.violations[0].reason


def test_check_rejects_duplicate_names() -> None:
    plans = PlanSet(mission="goal", plans={"A": ("shoot",)})
    with pytest.raises(ValueError, match="'shoot' appears twice"):
        check(["shoot", "shoot"], plans)


def test_plan_sets_are_validated() -> None:
    with pytest.raises(ValueError, match="at least one plan"):
        PlanSet(mission="goal", plans={})
    with pytest.raises(ValueError, match="'x' appears twice"):
        PlanSet(mission="goal", plans={"A": ("x", "x")})
    with pytest.raises(ValueError, match="not an elementary action"):
        PlanSet(mission="goal", plans={"A": ("goal",)})

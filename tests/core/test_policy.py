"""Algorithm 1: the highest-priority admissible EA wins; the batch path equals the scalar one."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from robostack.core import MISSION, NoAdmissibleActionError, OrderedPolicy, highest_admissible
from tests.core.doubles import Row, scripted, scripted_policy


def test_the_last_listed_admissible_action_wins() -> None:
    policy = scripted_policy(4)
    decision = policy.decide(Row((True, False, True, False), done=(False, False, True, False)))
    assert decision.active == "ea2"
    assert decision.active_index == 2
    assert decision.admissible == ("ea0", "ea2")
    assert decision.postcondition is True
    assert decision.mission is False


def test_act_applies_the_active_control_law() -> None:
    decision, command = scripted_policy(3).act(Row((True, True, False)))
    assert decision.active == "ea1"
    assert command == "ea1"


def test_mission_ends_the_run_without_evaluating_preconditions() -> None:
    calls = []

    def accomplished(row: Row) -> bool:
        calls.append(row)
        return True

    policy = OrderedPolicy([scripted(0)], mission=accomplished)
    decision, command = policy.act(Row(()))  # an empty row would break any precondition
    assert (decision.active, decision.active_index, decision.admissible) == (None, MISSION, ())
    assert decision.mission is True and decision.postcondition is None and command is None
    assert len(calls) == 1


def test_no_admissible_action_outside_the_mission_is_an_error() -> None:
    with pytest.raises(NoAdmissibleActionError, match=r"none of \['ea0', 'ea1'\] is admissible"):
        scripted_policy(2).decide(Row((False, False)))


def test_names_must_be_unique_and_the_ordering_non_empty() -> None:
    with pytest.raises(ValueError, match="'ea0' appears twice"):
        OrderedPolicy([scripted(0), scripted(1, name="ea0")], mission=lambda r: False)
    with pytest.raises(ValueError, match="at least one"):
        OrderedPolicy([], mission=lambda r: False)


def test_from_ordering_reorders_by_name() -> None:
    actions = [scripted(i) for i in range(3)]
    policy = OrderedPolicy.from_ordering(actions, ["ea2", "ea0"], mission=lambda r: False)
    assert policy.names == ("ea2", "ea0")
    assert policy.index("ea0") == 1 and len(policy) == 2
    with pytest.raises(ValueError, match=r"unknown elementary actions \['nope'\]"):
        OrderedPolicy.from_ordering(actions, ["nope"], mission=lambda r: False)


def test_admissibility_matrix_rows_are_states() -> None:
    policy = scripted_policy(3)
    rows = [Row((True, False, True)), Row((False, True, False))]
    assert policy.admissibility_matrix(rows).tolist() == [[True, False, True], [False, True, False]]


matrices = st.integers(1, 12).flatmap(
    lambda actions: arrays(np.bool_, st.tuples(st.integers(0, 11), st.just(actions)))
)


@given(matrix=matrices, data=st.data())
def test_batch_equals_scalar_decisions(matrix: np.ndarray, data: st.DataObject) -> None:
    robots, actions = matrix.shape
    mission = np.array(data.draw(st.lists(st.booleans(), min_size=robots, max_size=robots)), dtype=bool)
    policy = scripted_policy(actions)
    rows = [Row(tuple(map(bool, matrix[r])), mission=bool(mission[r])) for r in range(robots)]
    scalar = []
    stuck = False
    for row in rows:
        try:
            scalar.append(policy.decide(row).active_index)
        except NoAdmissibleActionError:
            stuck = True
    if stuck:
        with pytest.raises(NoAdmissibleActionError):
            highest_admissible(matrix, mission)
    else:
        assert highest_admissible(matrix, mission).tolist() == scalar
        assert highest_admissible(policy.admissibility_matrix(rows), mission).tolist() == scalar


def test_batch_names_the_stuck_rows() -> None:
    with pytest.raises(NoAdmissibleActionError, match=r"rows \[1\]"):
        highest_admissible([[True, False], [False, False]])


def test_batch_rejects_bad_shapes() -> None:
    with pytest.raises(ValueError, match="matrix"):
        highest_admissible([True, False])
    with pytest.raises(ValueError, match="mission"):
        highest_admissible([[True]], mission=[True, False])

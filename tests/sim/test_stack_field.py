"""The in-process match as a scenario field: the operator's calls reach the stacks as packets, observations
carry the referee's and the stacks' side, and an injected match is as reproducible as any other."""

from __future__ import annotations

import pytest

from robostack.model.game import GamePhase
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from sim.errors import NotReachedError
from sim.events import RefereeCall
from sim.stack_field import StackField


def test_a_call_reaches_both_stacks_as_referee_packets_and_shows_in_the_view() -> None:
    with StackField.two_v_two(seed=1) as field:
        field.step_to(2.0)
        assert field.match_view().command is RefereeCommand.STOP
        field.call(RefereeCommand.HALT)
        field.step_to(2.2)  # the next 10 Hz packet is out by then
        view = field.match_view()
        assert view.command is RefereeCommand.HALT and view.since == pytest.approx(2.01)
        assert view.phases == {TeamColor.YELLOW: GamePhase.HALT, TeamColor.BLUE: GamePhase.HALT}
        assert view.blue_on_positive_half and view.score == {TeamColor.YELLOW: 0, TeamColor.BLUE: 0}
        events = field.pop_events()
        calls = [(e.command, e.counter) for e in events if isinstance(e, RefereeCall)]
        assert calls == [(RefereeCommand.STOP, 1), (RefereeCommand.HALT, 2)]
        assert [e.time for e in events] == sorted(e.time for e in events)


def test_the_same_seed_and_the_same_calls_play_the_same_match() -> None:
    def play() -> tuple[object, ...]:
        with StackField.two_v_two(seed=3) as field:
            field.call(RefereeCommand.FORCE_START, at=1.5)
            field.call(RefereeCommand.STOP, at=3.0)
            field.step_to(4.0)
            return field.truth(), tuple(field.pop_events()), field.match.result()

    assert play() == play()


def test_a_setup_that_does_not_get_there_says_so() -> None:
    with StackField.two_v_two(seed=1) as field, pytest.raises(NotReachedError, match=r"0\.5 s"):
        field.play_until(lambda view: view.command is RefereeCommand.NORMAL_START, timeout=0.5)

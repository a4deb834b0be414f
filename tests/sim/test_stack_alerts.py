"""The stack's alerts on the simulated field: a radio outage, a robot whose firmware hears nothing."""

from __future__ import annotations

from robostack.model.health import AlertKind, LinkState
from robostack.model.world import TeamColor
from sim.faults import LinkFaults
from sim.runner import MATCHES, InProcessMatch, MatchOptions


def test_a_radio_outage_is_reported_within_half_a_second_and_cleared_after() -> None:
    options = MatchOptions(MATCHES["2v2"], duration_s=4.0, seed=3, faults=LinkFaults(outages=((1.0, 2.0),)))
    with InProcessMatch(options) as match:
        states = []
        while match.time < 3.0:
            match.step()
            states.append((match.time, match.pipelines[TeamColor.YELLOW].link_state))
        alerts = [a for a in match.pipelines[TeamColor.YELLOW].alerts if a.kind is AlertKind.LINK_LOST]
    assert [a.raised for a in alerts] == [True, False]
    assert 1.0 < alerts[0].t <= 1.0 + 0.3 + 0.01  # the link's loss timeout and a tick
    assert 2.0 <= alerts[1].t <= 2.1
    assert all(state is LinkState.OK for t, state in states if 0.5 < t < 1.0 or t > 2.2)

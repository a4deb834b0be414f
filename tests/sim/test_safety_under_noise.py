"""STOP under noise (issue 10): whole matches with the harsh camera, the referee counting no STOP violation.

The harsh camera (10 mm of noise against the tracker's configured 3 mm, 60 ms of latency, a fifth of the
detections lost, cameras at 60, 75 and 100 Hz) is where a fixed 0.1 m margin on the ball distance was thin:
the safety layer now widens it with the tracker's uncertainty (``robostack.safety.distance_margin``). The
referee judges the truth, once per robot per stoppage, for being nearer than 0.5 m to the ball or faster than
1.5 m/s from 2 s into STOP.
"""

from __future__ import annotations

import pytest

from robostack.model.world import TeamColor
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE


def _teams(yellow: str) -> dict[TeamColor, Team]:
    if yellow == "order":
        return {YELLOW: OrderedTeam(), BLUE: BaselineTeam()}
    return {YELLOW: BaselineTeam(), BLUE: OrderedTeam()}


@pytest.mark.slow
@pytest.mark.parametrize("yellow", ["order", "baseline"])
@pytest.mark.parametrize("seed", [1, 2])
def test_two_minutes_of_2v2_under_the_harsh_camera_break_no_stop_rule(seed: int, yellow: str) -> None:
    options = MatchOptions(MATCHES["2v2"], duration_s=120.0, seed=seed, camera="harsh")
    with InProcessMatch(options, _teams(yellow)) as match:
        match.run()
        violations = match.game_controller.team_rule_violations
    assert violations == {YELLOW: {"stop_distance": 0}, BLUE: {"stop_distance": 0}}

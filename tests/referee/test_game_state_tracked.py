"""The game state fed by the tracker: a free kick turns RUNNING when the tracked ball really moves.

Camera noise (3 mm) must not start the game; the kick must, within the vision latency and a couple of frames.
"""

from __future__ import annotations

from robostack.model.game import GamePhase
from robostack.model.world import FieldGeometry, Side, TeamColor
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from robostack.vision.world_view import to_world
from tools.tracker_scenarios import camera_frames, rolling_then_kicked


def test_a_free_kick_runs_when_the_tracked_ball_is_kicked() -> None:
    geometry = FieldGeometry.division_a()
    scenario, kicker = rolling_then_kicked(start=(1.0, 0.5), roll_velocity=(0.0, 0.0), kick_time=2.0)
    tracker = Tracker(TrackerConfig(), geometry)
    machine = GameStateMachine(GameStateConfig(our_color=TeamColor.YELLOW))
    free_kick = RefereeMessage(
        1.0e9,
        Stage.NORMAL_FIRST_HALF,
        RefereeCommand.DIRECT_FREE_YELLOW,
        5,
        1.0e9,
        blue_team_on_positive_half=True,
    )
    phases: list[tuple[float, GamePhase]] = []
    for delivery in camera_frames(scenario, 3.0, seed=2):
        now = delivery.now
        if now >= 1.0:
            machine.update(free_kick, now)
        tracker.update(delivery.frame, now)
        tracked = tracker.snapshot(now)
        if tracked.ball is not None:
            machine.observe_ball(tracked.ball.x, tracked.ball.y, now)
        phases.append((now, machine.state(now).phase))
    during = {phase for now, phase in phases if 1.0 <= now < 2.0}
    after = [now for now, phase in phases if phase is GamePhase.RUNNING]
    assert during == {GamePhase.FREE_KICK}
    assert after and 2.0 < after[0] < 2.0 + 0.035 + 3 / 60.0
    state = machine.state(3.0)
    world = to_world(
        tracker.snapshot(3.0),
        our_color=TeamColor.YELLOW,
        we_attack_positive_x=state.we_attack_positive_x,
        geometry=geometry,
        t=3.0,
    )
    assert state.we_attack_positive_x is True  # yellow attacks +x when blue's goal is at +x
    assert world.robot(Side.US, kicker[1]) is not None
    assert world.ball is not None and world.ball.vx > 2.0

"""Tracker accuracy against known trajectories, filmed with a real camera's imperfections.

Two overlapping cameras at 60 and 75 Hz, 3 mm position noise, 35 ms latency, 5 % dropped detections, a vision
clock 1.7e9 s away from ours (tools/tracker_scenarios.py). The errors are measured at the caller's ``now``, so
they include the latency the tracker compensates; the bounds are well under what no compensation costs
(35 ms × speed) and what the naive last-detection-wins merge achieves.
"""

from __future__ import annotations

import math

import pytest

from robostack.model.world import FieldGeometry, TeamColor
from robostack.vision.tracked import BallEventKind
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from tools.tracker_accuracy import Accuracy, evaluate
from tools.tracker_scenarios import (
    Camera,
    CameraNoise,
    camera_frames,
    circling_robot,
    many_robots,
    rolling_then_kicked,
    shuttling_robot,
    standing_robot,
    start_stop_robot,
)

LATENCY = 0.035


def _report(capsys: pytest.CaptureFixture[str], accuracy: Accuracy, what: str) -> None:
    with capsys.disabled():
        print(f"\n  {accuracy.line(what)}")


def test_a_robot_on_a_circle_through_both_cameras(capsys: pytest.CaptureFixture[str]) -> None:
    speed = 2.0
    accuracy = evaluate(circling_robot(radius=1.5, speed=speed), 8.0, seed=3).robots
    _report(capsys, accuracy, "robot on a circle at 2 m/s")
    assert accuracy.samples > 900
    assert accuracy.position_rms < 0.25 * LATENCY * speed  # 17.5 mm; uncompensated latency alone is 70 mm
    assert accuracy.position_rms < 0.2 * accuracy.naive_position_rms
    assert accuracy.position_max < LATENCY * speed
    assert accuracy.velocity_rms < 0.15 * speed
    assert accuracy.heading_rms < math.radians(2.0)


def test_a_slower_camera_whose_frames_arrive_out_of_order(capsys: pytest.CaptureFixture[str]) -> None:
    # Camera 1 needs 20 ms more: its frames arrive after newer ones of camera 0 and update the filter "late".
    cameras = (Camera(0, 60.0, -6.6, 0.5), Camera(1, 75.0, -0.5, 6.6, phase=0.004, extra_latency=0.020))
    evaluation = evaluate(circling_robot(radius=1.5, speed=2.0), 8.0, seed=3, cameras=cameras)
    _report(capsys, evaluation.robots, "robot on a circle, one camera 20 ms slower")
    assert evaluation.robots.position_rms < 0.25 * LATENCY * 2.0
    assert evaluation.robots.velocity_rms < 0.15 * 2.0
    assert evaluation.tracker.stats.total == 0


def test_a_robot_shuttling_with_hard_accelerations(capsys: pytest.CaptureFixture[str]) -> None:
    accuracy = evaluate(shuttling_robot(amplitude=2.0, omega=1.5), 8.0, seed=4).robots
    _report(capsys, accuracy, "robot shuttling, 3 m/s and 4.5 m/s²")
    assert accuracy.position_rms < 0.02
    assert accuracy.position_rms < 0.2 * accuracy.naive_position_rms
    assert accuracy.velocity_rms < 0.12 * 3.0


def test_a_robot_starting_and_stopping_hard(capsys: pytest.CaptureFixture[str]) -> None:
    accuracy = evaluate(start_stop_robot(accel=6.0, top_speed=2.0), 16.0, seed=8).robots
    _report(capsys, accuracy, "robot standing, then 6 m/s² to 2 m/s and back")
    assert accuracy.position_rms < 0.015
    assert accuracy.position_max < LATENCY * 2.0
    assert accuracy.velocity_rms < 0.25


def test_a_standing_robot_is_steadier_than_the_camera(capsys: pytest.CaptureFixture[str]) -> None:
    # Predicting 35 ms ahead with a noisy velocity could make a still robot worse than its raw detections:
    # the process noise adapts down, so it does not.
    accuracy = evaluate(standing_robot(), 6.0, seed=9).robots
    _report(capsys, accuracy, "robot standing in the camera overlap")
    assert accuracy.position_rms < accuracy.naive_position_rms
    assert accuracy.velocity_rms < 0.06
    assert accuracy.heading_rms < math.radians(1.0)


def test_eleven_robots_a_team_are_all_tracked(capsys: pytest.CaptureFixture[str]) -> None:
    evaluation = evaluate(many_robots(11), 3.0, seed=5)
    _report(capsys, evaluation.robots, "22 robots at 2 m/s")
    assert len(evaluation.tracker.snapshot(evaluation.deliveries[-1].now).robots) == 22
    assert evaluation.robots.position_rms < 0.02
    assert evaluation.robots.velocity_rms < 0.3


@pytest.mark.parametrize(
    ("start", "where"),
    [((-3.0, -1.0), "seen by one camera"), ((-1.14, -0.4), "kicked in the overlap of both cameras")],
)
def test_a_rolling_ball_kicked_by_a_robot(
    capsys: pytest.CaptureFixture[str], start: tuple[float, float], where: str
) -> None:
    scenario, kicker = rolling_then_kicked(start=start, kick_time=2.0, kick_speed=4.0, kick_direction=0.3)
    # Nobody can see a kick before its frames arrive: the 0.2 s after it are measured by the next test.
    evaluation = evaluate(scenario, 4.0, seed=6, skip=(2.0, 2.2))
    _report(
        capsys, evaluation.ball, f"ball rolling, kicked to 4 m/s, {where} (0.2 s after the kick excluded)"
    )
    assert evaluation.ball.position_rms < 0.015
    assert evaluation.ball.position_rms < 0.2 * evaluation.ball.naive_position_rms
    assert evaluation.ball.velocity_rms < 0.25
    kick = evaluation.tracker.snapshot(4.0).ball
    assert kick is not None and kick.last_kick is not None
    event = kick.last_kick
    truth_at_kick = scenario(2.0).ball
    assert truth_at_kick is not None
    assert event.kind is BallEventKind.KICK
    assert event.kicker == kicker
    assert 2.0 <= event.t <= 2.0 + 2 / 60.0
    assert math.hypot(event.x - truth_at_kick[0], event.y - truth_at_kick[1]) < 0.05
    assert abs(math.remainder(event.direction - 0.3, math.tau)) < 0.05
    assert event.speed == pytest.approx(4.0, abs=0.4)


def test_false_ball_blobs_do_not_disturb_the_ball(capsys: pytest.CaptureFixture[str]) -> None:
    scenario, _ = rolling_then_kicked(kick_time=2.0, kick_speed=4.0, kick_direction=0.3)
    noisy = CameraNoise(false_balls=0.2)  # one frame in five also shows a ghost ball somewhere
    evaluation = evaluate(scenario, 4.0, seed=6, skip=(2.0, 2.2), noise=noisy)
    _report(capsys, evaluation.ball, "ball with a ghost blob in 20 % of the frames")
    assert evaluation.ball.position_max < 0.05
    assert evaluation.ball.position_rms < 0.015
    assert evaluation.tracker.stats["ball_relocated"] == 0


def test_the_ball_track_follows_a_kick_within_a_few_frames() -> None:
    scenario, _ = rolling_then_kicked(kick_time=2.0, kick_speed=4.0, kick_direction=0.3)
    tracker = Tracker(TrackerConfig(), FieldGeometry.division_a())
    off_track: list[float] = []
    for delivery in camera_frames(scenario, 3.0, seed=7):
        tracker.update(delivery.frame, delivery.now)
        ball, truth = tracker.snapshot(delivery.now).ball, scenario(delivery.now).ball
        if delivery.now < 0.5:
            continue
        assert ball is not None and truth is not None
        if math.hypot(ball.x - truth[0], ball.y - truth[1]) > 0.03:
            off_track.append(delivery.now)
    assert off_track, "a kick must show as a transient: the frames after it are still in flight"
    assert min(off_track) >= 2.0
    # Off by more than 3 cm only until the latency plus two frames of 60 Hz have passed, and one to confirm.
    assert max(off_track) < 2.0 + LATENCY + 4 / 60.0


def test_the_same_frames_give_the_same_tracks() -> None:
    first = evaluate(circling_robot(), 2.0, seed=9)
    second = evaluate(circling_robot(), 2.0, seed=9)
    assert first.robots == second.robots
    assert first.tracker.snapshot(2.0) == second.tracker.snapshot(2.0)
    assert TeamColor.BLUE in {key[0] for key in first.tracker.snapshot(2.0).robots}

"""The tracker's behaviour, scenario by scenario: merge, latency, teleports, loss, ball candidates, clocks."""

from __future__ import annotations

import math
import random
from dataclasses import replace

import pytest

from robostack.model.world import BallModels, FieldGeometry, TeamColor
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from robostack.vision.tracked import BallEventKind
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig

LATENCY = 0.035
BLUE_3 = (TeamColor.BLUE, 3)


class Camera:
    """A scripted camera: frames at a fixed rate on a vision clock 1000 s ahead of ours, received 35 ms later.

    Processing takes 34 ms of that (``t_sent − t_capture``), the network 1 ms.
    """

    def __init__(self, tracker: Tracker, camera_id: int = 0, rate: float = 60.0) -> None:
        self.tracker, self.camera_id, self.period = tracker, camera_id, 1.0 / rate
        self.number = 0

    def shoot(
        self,
        t: float,
        robots: tuple[RobotDetection, ...] = (),
        balls: tuple[BallDetection, ...] = (),
    ) -> float:
        """Show the field as it is at true time ``t``; returns the caller time the frame arrived."""
        self.number += 1
        t_capture = 1000.0 + t
        frame = DetectionFrame(
            self.camera_id, self.number, t_capture, t_capture + LATENCY - 0.001, balls, robots
        )
        now = t + LATENCY
        self.tracker.update(frame, now)
        return now


def robot(x: float, y: float, theta: float = 0.0, key: tuple[TeamColor, int] = BLUE_3) -> RobotDetection:
    return RobotDetection(key[0], key[1], x, y, theta, 0.9)


def ball(x: float, y: float) -> BallDetection:
    return BallDetection(x, y, 0.9)


@pytest.fixture
def tracker() -> Tracker:
    return Tracker(TrackerConfig(), FieldGeometry.division_a())


def test_two_cameras_seeing_one_robot_make_one_robot(tracker: Tracker) -> None:
    left, right = Camera(tracker, 0, 60.0), Camera(tracker, 1, 75.0)
    for step in range(120):
        left.shoot(step / 60.0, (robot(0.0, 1.0),))
        right.shoot(step / 75.0 + 0.003, (robot(0.002, 1.0),))
    snapshot = tracker.snapshot(2.0)
    assert list(snapshot.robots) == [BLUE_3]
    assert snapshot.robots[BLUE_3].x == pytest.approx(0.001, abs=0.002)


def test_the_snapshot_is_predicted_to_now_not_to_the_capture(tracker: Tracker) -> None:
    camera = Camera(tracker)
    now = 0.0
    for step in range(120):
        t = step / 60.0
        now = camera.shoot(t, (robot(-2.0 + 2.0 * t, 0.0),))
    tracked = tracker.snapshot(now).robots[BLUE_3]
    assert tracked.vx == pytest.approx(2.0, abs=0.02)
    # Not the 7 cm behind of the capture; the 1 ms network delay nobody can see costs 2 mm.
    assert tracked.x == pytest.approx(-2.0 + 2.0 * now, abs=0.003)


def test_a_one_frame_teleport_is_an_outlier(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(30):
        camera.shoot(step / 60.0, (robot(1.0, 1.0),))
    camera.shoot(30 / 60.0, (robot(-3.0, -2.0),))
    for step in range(31, 40):
        now = camera.shoot(step / 60.0, (robot(1.0, 1.0),))
    assert tracker.stats["robot_outlier"] == 1
    assert tracker.snapshot(now).robots[BLUE_3].x == pytest.approx(1.0, abs=0.01)


def test_a_robot_really_moved_is_reinitialised_where_it_now_is(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(30):
        camera.shoot(step / 60.0, (robot(1.0, 1.0),))
    for step in range(30, 36):
        now = camera.shoot(step / 60.0, (robot(-3.0, -2.0),))
    assert tracker.stats["robot_outlier"] == 2  # the first two; the third agrees with them
    assert tracker.stats["robot_reinitialised"] == 1
    tracked = tracker.snapshot(now).robots[BLUE_3]
    assert (tracked.x, tracked.y) == pytest.approx((-3.0, -2.0), abs=0.01)
    assert math.hypot(tracked.vx, tracked.vy) < 0.1


def test_a_robot_unseen_is_extrapolated_only_briefly(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(60):
        t = step / 60.0
        now = camera.shoot(t, (robot(-2.0 + 2.0 * t, 0.0),))
    last_capture = 59 / 60.0
    soon = tracker.snapshot(last_capture + 0.1).robots[BLUE_3]
    late = tracker.snapshot(last_capture + 0.4).robots[BLUE_3]
    assert soon.x == pytest.approx(-2.0 + 2.0 * (last_capture + 0.1), abs=0.01)
    assert late.x == pytest.approx(-2.0 + 2.0 * (last_capture + 0.15), abs=0.01)  # held after 0.15 s
    assert now < last_capture + 0.1


def test_a_robot_unseen_for_the_timeout_is_forgotten(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(10):
        now = camera.shoot(step / 60.0, (robot(1.0, 1.0),))
    assert tracker.snapshot(now + 0.4).robots[BLUE_3].visible is False
    assert BLUE_3 in tracker.snapshot(now + 0.4).robots
    assert tracker.snapshot(now + 0.6).robots == {}
    camera.shoot(2.0, ())
    assert tracker.snapshot(2.0 + LATENCY).robots == {}


def test_a_new_robot_shows_after_its_second_detection(tracker: Tracker) -> None:
    camera = Camera(tracker)
    now = camera.shoot(0.0, (robot(1.0, 1.0),))
    assert tracker.snapshot(now).robots == {}
    now = camera.shoot(1 / 60.0, (robot(1.0, 1.0),))
    assert BLUE_3 in tracker.snapshot(now).robots


def test_a_robot_without_orientation_keeps_its_heading(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(10):
        camera.shoot(step / 60.0, (robot(1.0, 1.0, theta=3.1),))
    now = camera.shoot(11 / 60.0, (RobotDetection(TeamColor.BLUE, 3, 1.0, 1.0, None, 0.9),))
    assert tracker.snapshot(now).robots[BLUE_3].theta == pytest.approx(3.1, abs=0.02)


def test_heading_is_filtered_across_the_pi_seam(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(60):
        theta = math.remainder(math.pi - 0.5 + 1.0 * step / 60.0, math.tau)  # turns through ±π at 1 rad/s
        now = camera.shoot(step / 60.0, (robot(1.0, 1.0, theta=theta),))
    tracked = tracker.snapshot(now).robots[BLUE_3]
    assert tracked.omega == pytest.approx(1.0, abs=0.1)
    assert abs(math.remainder(tracked.theta - (math.pi - 0.5 + now), math.tau)) < 0.005


def test_a_false_ball_blob_does_not_move_the_ball(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(60):
        blobs = (ball(0.5, 0.5), ball(3.0, -2.0)) if step % 10 == 0 else (ball(0.5, 0.5),)
        now = camera.shoot(step / 60.0, balls=blobs)
    tracked = tracker.snapshot(now).ball
    assert tracked is not None
    assert (tracked.x, tracked.y) == pytest.approx((0.5, 0.5), abs=0.005)


def test_of_two_blobs_in_every_frame_the_surer_one_is_the_ball(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(30):
        now = camera.shoot(step / 60.0, balls=(BallDetection(3.0, -2.0, 0.3), BallDetection(0.5, 0.5, 0.9)))
    tracked = tracker.snapshot(now).ball
    assert tracked is not None
    assert (tracked.x, tracked.y) == pytest.approx((0.5, 0.5), abs=0.005)


def test_a_ball_picked_up_and_put_down_elsewhere_is_found_there(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(30):
        camera.shoot(step / 60.0, balls=(ball(0.5, 0.5),))
    for step in range(30, 60):
        now = camera.shoot(step / 60.0, balls=(ball(-2.0, 1.0),))
    tracked = tracker.snapshot(now).ball
    assert tracked is not None
    assert (tracked.x, tracked.y) == pytest.approx((-2.0, 1.0), abs=0.005)
    assert tracker.stats["ball_relocated"] == 1


def test_the_ball_unseen_for_its_timeout_is_gone(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(30):
        now = camera.shoot(step / 60.0, balls=(ball(0.5, 0.5),))
    assert tracker.snapshot(now + 0.9).ball is not None
    assert tracker.snapshot(now + 1.1).ball is None


def test_a_rolling_ball_slows_down_while_unseen(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(60):
        t = step / 60.0
        now = camera.shoot(t, balls=(ball(-1.0 + 1.0 * t - 0.13 * t * t, 0.0),))
    early, late = tracker.snapshot(now), tracker.snapshot(now + 0.5)
    assert early.ball is not None and late.ball is not None
    assert late.ball.vx == pytest.approx(early.ball.vx - 0.26 * 0.5, abs=0.05)


def test_a_kick_next_to_a_robot_names_the_kicker(tracker: Tracker) -> None:
    camera = Camera(tracker)
    kicker = robot(-0.1, 0.0, key=(TeamColor.YELLOW, 4))
    for step in range(30):
        camera.shoot(step / 60.0, (kicker,), (ball(0.0, 0.0),))
    for step in range(30, 45):
        dt = (step - 29.5) / 60.0
        now = camera.shoot(step / 60.0, (kicker,), (ball(3.0 * dt, 0.0),))
    tracked = tracker.snapshot(now).ball
    assert tracked is not None and tracked.last_kick is not None
    assert tracked.last_kick.kicker == (TeamColor.YELLOW, 4)
    assert tracked.vx == pytest.approx(3.0, abs=0.3)  # the blobs fly at 3 m/s, whatever friction says


def test_camera_time_going_backwards_is_dropped_and_a_restart_relearned(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(30):
        camera.shoot(step / 60.0, (robot(1.0, 1.0),))
    repeat = DetectionFrame(0, 999, 1000.0 + 29 / 60.0, 1000.0 + 29 / 60.0, (), (robot(1.0, 1.0),))
    tracker.update(repeat, 29 / 60.0 + LATENCY + 0.001)
    assert tracker.stats["duplicate_frame"] == 1
    # The vision computer restarts: its clock now reads 5 s.
    for step in range(12):
        t = 0.5 + step / 60.0
        frame = DetectionFrame(0, step, 5.0 + step / 60.0, 5.0 + step / 60.0, (), (robot(1.0, 1.0),))
        tracker.update(frame, t + LATENCY)
    assert tracker.stats["camera_time_backwards"] == TrackerConfig().camera_reset_frames - 2
    assert tracker.stats["camera_reset"] == 1
    assert tracker.camera_offsets[0] == pytest.approx(
        0.5 + LATENCY - 5.0, abs=1e-9
    )  # t_sent = t_capture here
    assert BLUE_3 in tracker.snapshot(0.7).robots


def test_the_camera_clock_offset_is_learned_from_the_quickest_frame(tracker: Tracker) -> None:
    for step in range(20):
        t = step / 60.0
        delay = 0.001 if step == 7 else 0.004
        frame = DetectionFrame(2, step, 50.0 + t, 50.0 + t + 0.030, (), (robot(1.0, 1.0),))
        tracker.update(frame, t + 0.030 + delay)
    assert tracker.camera_offsets[2] == pytest.approx(0.001 - 50.0, abs=1e-3 * 0.3)


def test_a_geometry_packet_changes_the_limits_and_the_friction(tracker: Tracker) -> None:
    camera = Camera(tracker)
    tracker.set_geometry(FieldGeometry.division_b())  # 9 × 6 m: x beyond 4.5 + 0.3 + 0.5 m is absurd
    camera.shoot(0.0, (robot(5.5, 0.0),))
    assert tracker.stats["out_of_field"] == 1
    slippery = replace(FieldGeometry.division_a(), ball_models=BallModels(acc_roll=-1.0))
    tracker.set_geometry(slippery)
    for step in range(1, 61):
        t = step / 60.0
        now = camera.shoot(t, balls=(ball(-1.0 + 2.0 * t - 0.5 * t * t, 0.0),))
    early, late = tracker.snapshot(now), tracker.snapshot(now + 0.3)
    assert early.ball is not None and late.ball is not None
    assert late.ball.vx == pytest.approx(early.ball.vx - 1.0 * 0.3, abs=0.03)


def test_a_ball_bouncing_off_a_robot_is_a_collision(tracker: Tracker) -> None:
    camera = Camera(tracker)
    wall = robot(1.1, 0.0, key=(TeamColor.BLUE, 9))
    for step in range(1, 31):  # rolling at 2 m/s towards the robot at x = 1.1, touching it at t = 0.5
        t = step / 60.0
        camera.shoot(t, (wall,), (ball(2.0 * t, 0.0),))
    for step in range(31, 45):  # bounced back at 1 m/s
        t = step / 60.0
        now = camera.shoot(t, (wall,), (ball(1.0 - 1.0 * (t - 0.5), 0.0),))
    tracked = tracker.snapshot(now).ball
    assert tracked is not None and tracked.last_kick is not None
    assert tracked.last_kick.kind is BallEventKind.COLLISION
    assert tracked.vx == pytest.approx(-1.0, abs=0.2)


def test_a_ball_deflected_far_from_any_robot_has_no_kicker(tracker: Tracker) -> None:
    camera = Camera(tracker)
    for step in range(1, 30):
        camera.shoot(step / 60.0, balls=(ball(0.0, 0.0),))
    for step in range(30, 40):
        now = camera.shoot(step / 60.0, balls=(ball(2.0 * (step - 29.5) / 60.0, 0.0),))
    tracked = tracker.snapshot(now).ball
    assert tracked is not None and tracked.last_kick is not None
    assert (tracked.last_kick.kind, tracked.last_kick.kicker) == (BallEventKind.COLLISION, None)


def test_a_hidden_ball_moves_with_the_robot_that_holds_it(tracker: Tracker) -> None:
    camera = Camera(tracker)
    dribbler = (TeamColor.BLUE, 5)
    for step in range(1, 31):  # standing, the ball at its dribbler, both seen
        camera.shoot(step / 60.0, (robot(0.0, 0.0, key=dribbler),), (ball(0.095, 0.0),))
    assert tracker.snapshot(0.5 + LATENCY).ball.holder == dribbler  # type: ignore[union-attr]
    for step in range(31, 61):  # driving sideways at 1 m/s, the ball hidden under the camera's view
        t = step / 60.0
        now = camera.shoot(t, (robot(0.0, t - 0.5, key=dribbler),))
    held = tracker.snapshot(now).ball
    assert held is not None and held.holder == dribbler
    assert (held.x, held.y) == pytest.approx((0.095, now - 0.5), abs=0.01)
    assert held.vy == pytest.approx(1.0, abs=0.1)
    for step in range(61, 70):  # it shows again, still at the dribbler: no kick, no outlier
        t = step / 60.0
        now = camera.shoot(t, (robot(0.0, t - 0.5, key=dribbler),), (ball(0.095, t - 0.5),))
    back = tracker.snapshot(now).ball
    assert back is not None and back.last_kick is None
    assert back.vy == pytest.approx(1.0, abs=0.15)
    assert tracker.stats.total == 0


def test_the_position_uncertainty_follows_the_noise_and_grows_while_unseen() -> None:
    """``position_sigma`` (m) is the filter's, scaled up when the camera is noisier than configured."""
    rng = random.Random(1)

    def sigmas(noise: float) -> tuple[float, float, float]:
        tracker = Tracker(TrackerConfig(), FieldGeometry.division_a())
        camera = Camera(tracker)
        now = 0.0
        for i in range(120):  # 2 s standing still at (1, 2), ball beside it
            x, y = 1.0 + rng.gauss(0.0, noise), 2.0 + rng.gauss(0.0, noise)
            now = camera.shoot(i / 60.0, (robot(x, y),), (ball(x + 0.5, y),))
        seen = tracker.snapshot(now)
        ball_sigma = seen.ball.position_sigma if seen.ball is not None else math.nan
        return (
            seen.robots[BLUE_3].position_sigma,
            ball_sigma,
            tracker.snapshot(now + 0.3).robots[BLUE_3].position_sigma,
        )

    quiet, quiet_ball, quiet_unseen = sigmas(0.003)  # the configured 3 mm
    noisy, noisy_ball, _ = sigmas(0.010)  # a bad day's 10 mm
    assert 0.001 < quiet < 0.005 and 0.001 < quiet_ball < 0.01  # a few mm, 35 ms of latency predicted over
    assert noisy > 2.0 * quiet and noisy_ball > 2.0 * quiet_ball
    assert quiet_unseen > 5.0 * quiet  # 0.3 s without a frame

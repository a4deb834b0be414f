"""Absurd input to the tracker: every kind is dropped, counted, logged at a bounded rate, and never raised."""

from __future__ import annotations

import logging
import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.model.world import FieldGeometry, TeamColor
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from tests.budgets import budgets

GOOD = RobotDetection(TeamColor.YELLOW, 1, 1.0, 1.0, 0.0, 0.9)


def _tracker() -> Tracker:
    return Tracker(TrackerConfig(), FieldGeometry.division_a())


def _frame(
    t: float, robots: tuple[RobotDetection, ...] = (), balls: tuple[BallDetection, ...] = ()
) -> DetectionFrame:
    return DetectionFrame(0, 0, t, t, balls, robots)


def _warm(tracker: Tracker) -> None:
    for step in range(5):
        tracker.update(_frame(step / 60.0, (GOOD,)), step / 60.0)


@pytest.mark.parametrize(
    ("kind", "detection"),
    [
        ("non_finite", RobotDetection(TeamColor.BLUE, 2, math.nan, 1.0, 0.0, 0.9)),
        ("non_finite", RobotDetection(TeamColor.BLUE, 2, 1.0, math.inf, 0.0, 0.9)),
        ("non_finite", RobotDetection(TeamColor.BLUE, 2, 1.0, 1.0, math.nan, 0.9)),
        ("non_finite", RobotDetection(TeamColor.BLUE, 2, 1.0, 1.0, 0.0, math.nan)),
        ("out_of_field", RobotDetection(TeamColor.BLUE, 2, 40.0, 1.0, 0.0, 0.9)),
        ("out_of_field", RobotDetection(TeamColor.BLUE, 2, 1.0, -6.0, 0.0, 0.9)),
        ("bad_robot_id", RobotDetection(TeamColor.BLUE, 16, 1.0, 1.0, 0.0, 0.9)),
        ("bad_robot_id", RobotDetection(TeamColor.BLUE, -1, 1.0, 1.0, 0.0, 0.9)),
        ("unidentified_robot", RobotDetection(TeamColor.BLUE, None, 1.0, 1.0, 0.0, 0.9)),
        ("unknown_color", RobotDetection(TeamColor.UNKNOWN, 2, 1.0, 1.0, 0.0, 0.9)),
        ("low_confidence", RobotDetection(TeamColor.BLUE, 2, 1.0, 1.0, 0.0, 0.05)),
    ],
)
def test_an_absurd_robot_is_dropped_and_counted(kind: str, detection: RobotDetection) -> None:
    tracker = _tracker()
    for step in range(5):
        tracker.update(_frame(step / 60.0, (GOOD, detection)), step / 60.0)
    assert tracker.stats[kind] == 5
    assert tracker.stats.total == 5
    assert list(tracker.snapshot(5 / 60.0).robots) == [(TeamColor.YELLOW, 1)]


@pytest.mark.parametrize(
    ("kind", "blob"),
    [
        ("non_finite", BallDetection(math.nan, 0.0, 0.9)),
        ("non_finite", BallDetection(0.0, 0.0, 0.9, z=math.inf)),
        ("out_of_field", BallDetection(0.0, 100.0, 0.9)),
        ("low_confidence", BallDetection(0.0, 0.0, 0.0)),
    ],
)
def test_an_absurd_ball_is_dropped_and_counted(kind: str, blob: BallDetection) -> None:
    tracker = _tracker()
    for step in range(5):
        tracker.update(_frame(step / 60.0, balls=(blob,)), step / 60.0)
    assert tracker.stats[kind] == 5
    assert tracker.snapshot(0.1).ball is None


def test_the_same_id_twice_in_one_camera_frame_drops_both() -> None:
    tracker = _tracker()
    twin = RobotDetection(TeamColor.BLUE, 2, 2.0, 2.0, 0.0, 0.9)
    other_twin = RobotDetection(TeamColor.BLUE, 2, -2.0, 2.0, 0.0, 0.9)
    for step in range(5):
        tracker.update(_frame(step / 60.0, (GOOD, twin, other_twin)), step / 60.0)
    assert tracker.stats["duplicate_robot_id"] == 10
    assert list(tracker.snapshot(0.1).robots) == [(TeamColor.YELLOW, 1)]


def test_the_same_id_in_two_colours_is_two_robots() -> None:
    tracker = _tracker()
    blue = RobotDetection(TeamColor.BLUE, 1, -1.0, 1.0, 0.0, 0.9)
    for step in range(5):
        tracker.update(_frame(step / 60.0, (GOOD, blue)), step / 60.0)
    assert tracker.stats.total == 0
    assert len(tracker.snapshot(0.1).robots) == 2


def test_a_colour_given_as_its_wire_number_is_that_colour_in_every_count() -> None:
    """A caller's ``DetectionFrame`` may carry the wire's numbers for the colours (1 yellow, 2 blue): a
    duplicate, an outlier and a reinitialisation of such a robot are counted and named, not an AttributeError."""
    tracker = _tracker()
    plain = [RobotDetection(1, 3, 0.0, 0.0, 0.0, 0.9), RobotDetection(2, 3, 2.0, 2.0, 0.0, 0.9)]  # type: ignore[arg-type]
    for step in range(5):
        tracker.update(_frame(step / 60.0, tuple(plain)), step / 60.0)
    twins = (RobotDetection(2, 4, 1.0, 1.0, 0.0, 0.9),) * 2  # type: ignore[arg-type]
    tracker.update(_frame(5 / 60.0, twins), 5 / 60.0)
    for step in range(6, 12):  # yellow 3 jumps 3 m and stays there: outliers, then a new track
        tracker.update(_frame(step / 60.0, (RobotDetection(1, 3, 3.0, 0.0, 0.0, 0.9),)), step / 60.0)  # type: ignore[arg-type]
    assert tracker.stats["duplicate_robot_id"] == 2
    assert tracker.stats["robot_outlier"] >= 1 and tracker.stats["robot_reinitialised"] == 1
    assert set(tracker.snapshot(12 / 60.0).robots) == {(TeamColor.YELLOW, 3), (TeamColor.BLUE, 3)}


def test_bad_times_are_dropped() -> None:
    tracker = _tracker()
    _warm(tracker)
    tracker.update(_frame(math.nan, (GOOD,)), 0.1)
    tracker.update(_frame(1.0, (GOOD,)), math.inf)
    tracker.update(_frame(0.01, (GOOD,)), 0.2)  # this camera's time went backwards
    # the caller's clock went backwards: clamped to 0.2 s, where a frame of 0.3 s (offset 0) is from the future
    tracker.update(_frame(0.3, (GOOD,)), 0.05)
    expected = {"camera_time_backwards": 1, "clock_backwards": 1, "non_finite": 2}
    assert tracker.stats.as_dict() == {
        **expected,
        "camera_clock_jump": 1,  # its offset sample is not believed
        "camera_time_future": 1,  # so it would have been taken 0.1 s after it arrived: dropped
    }
    tracker.update(_frame(0.31, (GOOD,)), 0.31)  # the next frame in step is used
    assert tracker.last_used == 0.31
    assert (TeamColor.YELLOW, 1) in tracker.snapshot(0.31).robots


def test_a_flood_of_camera_ids_is_bounded() -> None:
    tracker = Tracker(TrackerConfig(max_cameras=4), FieldGeometry.division_a())
    for camera in range(10):
        tracker.update(DetectionFrame(camera, 0, 1.0, 1.0), 1.0)
    assert len(tracker.camera_offsets) == 4
    assert tracker.stats["too_many_cameras"] == 6


def test_rejections_are_logged_at_a_bounded_rate(caplog: pytest.LogCaptureFixture) -> None:
    tracker = _tracker()  # log_interval 5 s of the caller's clock
    bad = RobotDetection(TeamColor.BLUE, 2, math.nan, 1.0, 0.0, 0.9)
    with caplog.at_level(logging.WARNING, logger="robostack.vision.tracker"):
        for step in range(1000):  # garbage at 100 Hz for 10 s
            t = step / 100.0
            tracker.update(_frame(t, (bad,)), t)
    lines = [r.getMessage() for r in caplog.records if "non_finite" in r.getMessage()]
    assert tracker.stats["non_finite"] == 1000
    assert len(lines) == 2
    assert "+499 more" in lines[1]


finite = st.floats(-10.0, 10.0)
anything = st.floats(allow_nan=True, allow_infinity=True)
robots = st.builds(
    RobotDetection,
    st.sampled_from(TeamColor),
    st.one_of(st.none(), st.integers(-3, 20)),
    st.one_of(finite, anything),
    st.one_of(finite, anything),
    st.one_of(st.none(), finite, anything),
    st.one_of(st.floats(0.0, 1.0), anything),
)
balls = st.builds(
    BallDetection,
    st.one_of(finite, anything),
    st.one_of(finite, anything),
    st.one_of(st.floats(0.0, 1.0), anything),
    st.one_of(st.none(), anything),
)
frames = st.builds(
    DetectionFrame,
    st.integers(0, 5),
    st.integers(0, 2**32),
    st.one_of(st.floats(0.0, 5.0), anything),
    st.one_of(st.floats(0.0, 5.0), anything),
    st.lists(balls, max_size=4).map(tuple),
    st.lists(robots, max_size=8).map(tuple),
)


@budgets(quick=25, long=1500)
def test_the_tracker_never_raises_and_reports_only_finite_numbers(budget: int) -> None:
    @settings(max_examples=budget)
    @given(st.lists(st.tuples(frames, st.one_of(st.floats(0.0, 5.0), anything)), max_size=30))
    def hostile(stream: list[tuple[DetectionFrame, float]]) -> None:
        tracker = _tracker()
        for frame, now in stream:
            tracker.update(frame, now)
            snapshot = tracker.snapshot(now if math.isfinite(now) else 0.0)
            for tracked in snapshot.robots.values():
                assert all(
                    math.isfinite(v) for v in (tracked.x, tracked.y, tracked.theta, tracked.vx, tracked.vy)
                )
            if snapshot.ball is not None:
                assert all(math.isfinite(v) for v in (snapshot.ball.x, snapshot.ball.y, snapshot.ball.vx))

    hostile()


def test_absurd_times_are_refused_not_tracked() -> None:
    # Found by hypothesis: a caller clock of 1e148 s, then a camera stamping 1e155 s, left a robot's filter
    # predicting across a gap no double resolves (NaN in the snapshot).
    tracker = _tracker()
    robot = RobotDetection(TeamColor.YELLOW, 0, 0.0, 0.0, None, 1.0)
    tracker.update(_frame(0.0), 0.0)
    tracker.update(_frame(0.0), 7.8e148)
    tracker.update(DetectionFrame(1, 0, 0.0, 0.0, (), (robot,)), 0.0)
    tracker.update(DetectionFrame(0, 0, 1.07e155, 0.0, (), (robot,)), 0.0)
    assert tracker.stats["absurd_time"] == 2
    for tracked in tracker.snapshot(0.0).robots.values():
        assert math.isfinite(tracked.x) and math.isfinite(tracked.vx)


def test_one_spoofed_t_sent_does_not_blind_its_camera() -> None:
    """t_sent = t_capture + 0.99 s once: the sample is not believed, every frame after it is still used."""
    tracker = _tracker()
    _warm(tracker)
    t = 5 / 60.0
    tracker.update(DetectionFrame(0, 5, t, t + 0.99, (), (GOOD,)), t)
    for step in range(6, 60):
        t = step / 60.0
        tracker.update(_frame(t, (GOOD,)), t)
        assert tracker.last_used == t
    assert tracker.stats["camera_clock_jump"] == 1
    assert tracker.stats["stale_measurement"] == 0
    assert tracker.camera_offsets[0] == pytest.approx(0.0, abs=1e-9)
    assert tracker.snapshot(t).robots[(TeamColor.YELLOW, 1)].visible


@pytest.mark.parametrize("ahead", [1e8, 1000.0, 2.0, 0.2])
def test_one_frame_stamped_in_the_future_neither_moves_nor_freezes_a_track(ahead: float) -> None:
    """A hostile or corrupt t_capture (a field day's bit flip): the frame would be taken after it arrived, so it
    is dropped. Used, it moved the robot's filter into the future, where every true frame after it was stale:
    the track froze at the hostile position while vision stayed fresh (found by a rehearsal, session 10)."""
    tracker = _tracker()
    _warm(tracker)
    t = 5 / 60.0
    hostile = RobotDetection(TeamColor.YELLOW, 1, GOOD.x + 3.0, GOOD.y, 0.0, 0.9)
    tracker.update(DetectionFrame(0, 5, t + ahead, t + ahead, (), (hostile,)), t)
    for step in range(6, 60):  # the robot drives at 1 m/s along x
        t = step / 60.0
        tracker.update(_frame(t, (replace(GOOD, x=GOOD.x + (step - 5) / 60.0),)), t)
        assert tracker.last_used == t
    assert tracker.stats["camera_time_future"] == 1
    assert tracker.stats["stale_measurement"] == tracker.stats["camera_time_backwards"] == 0
    tracked = tracker.snapshot(t).robots[(TeamColor.YELLOW, 1)]
    assert tracked.x == pytest.approx(GOOD.x + 54 / 60.0, abs=0.02) and tracked.vx == pytest.approx(
        1.0, abs=0.2
    )


def test_a_camera_clock_stepped_ahead_costs_its_frames_until_believed() -> None:
    """The vision computer's clock steps 2 s ahead for good: its frames are from the future until
    ``camera_reset_frames`` agree on the step; then they are used, and the track never froze."""
    tracker = _tracker()
    _warm(tracker)
    for step in range(5, 60):
        t = step / 60.0
        tracker.update(_frame(t + 2.0, (replace(GOOD, x=GOOD.x + (step - 4) / 60.0),)), t)
    assert 0 < tracker.stats["camera_time_future"] < TrackerConfig().camera_reset_frames
    assert tracker.stats["stale_measurement"] == 0
    assert tracker.snapshot(t).robots[(TeamColor.YELLOW, 1)].x == pytest.approx(GOOD.x + 55 / 60.0, abs=0.02)


def test_a_camera_clock_that_really_stepped_is_followed() -> None:
    tracker = _tracker()
    _warm(tracker)
    for step in range(5, 30):  # the vision computer's clock jumped 0.5 s ahead: every frame says so
        t = step / 60.0
        tracker.update(_frame(t + 0.5, (GOOD,)), t)
    assert tracker.camera_offsets[0] == pytest.approx(-0.5, abs=1e-9)
    assert 0 < tracker.stats["camera_clock_jump"] < TrackerConfig().camera_reset_frames
    assert (TeamColor.YELLOW, 1) in tracker.snapshot(30 / 60.0).robots


def test_only_a_frame_that_changed_a_track_is_news() -> None:
    tracker = _tracker()
    _warm(tracker)
    used = tracker.last_used
    assert used == 4 / 60.0
    tracker.update(_frame(0.1), 0.1)  # empty
    assert tracker.last_used == used
    tracker.update(_frame(0.11, (RobotDetection(TeamColor.BLUE, 2, math.nan, 1.0, 0.0, 0.9),)), 0.11)
    tracker.update(DetectionFrame(9, 0, 0.12, 0.12, (), (GOOD,)), 0.12)  # another camera sees the robot: news
    assert tracker.last_used == 0.12
    limited = Tracker(TrackerConfig(max_cameras=1), FieldGeometry.division_a())
    _warm(limited)
    limited.update(DetectionFrame(7, 0, 0.2, 0.2, (), (GOOD,)), 0.2)  # a second camera: over the limit
    assert limited.stats["too_many_cameras"] == 1
    assert limited.last_used == 4 / 60.0


def test_the_tracker_never_hands_on_a_robot_off_the_field_or_too_fast() -> None:
    tracker = _tracker()
    limit_x = FieldGeometry.division_a().half_length + FieldGeometry.division_a().boundary_width_goal_line
    x = limit_x + 0.4
    for step in range(6):  # a robot racing along the edge of what is plausible, at 20 m/s
        t = step / 60.0
        tracker.update(
            _frame(t, (RobotDetection(TeamColor.BLUE, 3, x - 0.3 * (5 - step), 0.0, 0.0, 0.9),)), t
        )
    robot = tracker.snapshot(5 / 60.0 + 0.15).robots[(TeamColor.BLUE, 3)]
    assert abs(robot.x) <= limit_x + TrackerConfig().field_margin + 1e-9
    assert math.hypot(robot.vx, robot.vy) <= TrackerConfig().robot_max_speed + 1e-9
    assert tracker.stats["output_bounded"] >= 1

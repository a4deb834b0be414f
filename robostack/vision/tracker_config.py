"""``TrackerConfig``: how the tracker filters, gates and forgets (``[tracker]`` in a team file).

A module of its own so that what configures the tracker is not mixed with what it hands on
(:mod:`robostack.vision.tracked`), and a team file reads it without the tracker.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robostack.config import check, setting
from robostack.vision.filters import NoiseModel


@dataclass(frozen=True, slots=True)
class TrackerConfig:
    """How the tracker filters, gates and forgets. The defaults suit a real F180 field at 60–75 Hz.

    Attributes:
        min_confidence: detections below this SSL-Vision confidence are ignored.
        robot_noise, ball_noise: measurement σ (m, rad) and process noise of the filters.
        robot_max_speed: fastest plausible robot, m/s; widens the teleport gate while a robot is unseen.
        robot_gate: a robot detection farther than this (plus the unseen slack) from the prediction is an
            outlier, m.
        reinit_detections: consecutive, mutually consistent outliers after which the robot is re-initialised
            there (it really was moved).
        robot_min_detections: detections before a new robot shows in snapshots (one-frame ghosts stay out).
        robot_lost_timeout: unseen this long (s), a robot is forgotten.
        robot_max_prediction: a snapshot extrapolates a robot by at most this long past its last update (s);
            beyond, it holds (latency is 35–50 ms; a robot unseen for longer may well have stopped).
        ball_max_speed: fastest plausible ball, m/s (the rules cap kicks at 6.5 m/s; vision overshoots).
        ball_kick_residual: a ball innovation above this (m) and above ``ball_gate_sigmas`` σ starts a kick check.
        ball_gate_sigmas: the same threshold in standard deviations of the innovation.
        kick_reach: a robot whose centre is this close to the ball when its motion changed is the kicker, m.
        dribbler_distance: the ball's centre is this far ahead of a robot's centre when it touches its front, m.
        hold_radius: the ball within this of a robot's dribbler point is held by that robot, m.
        ball_held_after: the ball missing from the frames this long (s) while held is reported at the holder.
        ball_min_detections: consistent detections before a ball candidate becomes the ball.
        ball_switch_time: the ball track unconfirmed this long (s), a persistent candidate elsewhere replaces it.
        ball_lost_timeout: the ball unseen this long (s) is forgotten (it is predicted with friction until then).
        max_measurement_lag: a detection older than the filter by more than this (s) is dropped as stale.
        field_margin: detections beyond field + boundary + this margin (m) are absurd.
        max_cameras: distinct camera ids accepted (a hostile stream of random ids cannot grow memory).
        camera_reset_frames: consecutive frames with the camera's time going backwards after which the camera
            is taken to have restarted and its clock is re-learned.
        clock_drift: how fast (s/s) the learned camera clock offset may creep up, to follow drift.
        log_interval: seconds between two log lines of the same kind of rejected input.
    """

    min_confidence: float = setting(0.1, minimum=0.0, maximum=1.0)
    robot_noise: NoiseModel = field(
        default_factory=lambda: NoiseModel(
            position_sigma=0.003,
            accel_density=1.0,
            heading_sigma=0.01,
            angular_accel_density=20.0,
            adapt_min=0.05,
            adapt_max=2.0,
        )
    )
    ball_noise: NoiseModel = field(
        default_factory=lambda: NoiseModel(position_sigma=0.003, accel_density=1.0)
    )
    robot_max_speed: float = setting(5.0, above=0.0)
    robot_gate: float = setting(0.5, above=0.0)
    reinit_detections: int = setting(3, minimum=1)
    robot_min_detections: int = setting(2, minimum=1)
    robot_lost_timeout: float = setting(0.5, above=0.0)
    robot_max_prediction: float = setting(0.15, above=0.0)
    ball_max_speed: float = setting(10.0, above=0.0)
    ball_kick_residual: float = setting(0.015, above=0.0)
    ball_gate_sigmas: float = setting(5.0, above=0.0)
    kick_reach: float = setting(0.2, above=0.0)
    dribbler_distance: float = setting(0.095, above=0.0)
    hold_radius: float = setting(0.04, above=0.0)
    ball_held_after: float = setting(0.05, minimum=0.0)
    ball_min_detections: int = setting(3, minimum=1)
    ball_switch_time: float = setting(0.15, above=0.0)
    ball_lost_timeout: float = setting(1.0, above=0.0)
    max_measurement_lag: float = setting(0.05, above=0.0)
    field_margin: float = setting(0.5, minimum=0.0)
    max_cameras: int = setting(16, minimum=1)
    camera_reset_frames: int = setting(10, minimum=1)
    clock_drift: float = setting(1e-3, minimum=0.0)
    log_interval: float = setting(5.0, minimum=0.0)

    def __post_init__(self) -> None:
        check(self)

"""What the simulated camera and game controller cost per sim second, next to what they cannot avoid.

- cameras: 11v11 on the Division A field (four cameras, realistic profile), ticked after every 2 ms physics step
  on a precomputed moving truth; the reference is the bare wire cost of the same frames — building the
  ``DetectionFrame``s by hand from the truth and ``encode_detection`` — so the ratio shows the model's overhead
  (views, noise, drops, occlusion, the send queue) above the codec.
- game controller: one sim second of a 6v6 Division B world at 100 Hz control ticks with the GC ticking and
  sending 10 Hz packets; the reference is the same world stepped without it.
"""

from __future__ import annotations

import functools
import math

from robostack.model.world import FieldGeometry, TeamColor
from robostack.vision.codec import encode_detection
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from sim import SimWorld
from sim.camera import PROFILES, CameraSystem
from sim.game_controller import GameController, MatchConfig
from sim.truth import BallTruth, RobotTruth, Truth
from tools.benchmarks.harness import Comparison

STEP = 0.002  # s: 500 Hz physics


def _truths(per_side: int) -> list[Truth]:
    """One sim second of 2·per_side robots circling and a rolling ball, one truth per physics step."""
    out = []
    for step in range(1, round(1.0 / STEP) + 1):
        t = step * STEP
        robots = tuple(
            RobotTruth(
                color,
                i,
                4.0 * math.cos(t + i) * (1 if color is TeamColor.BLUE else -1),
                3.0 * math.sin(t + i),
                t,
                -4.0 * math.sin(t + i),
                3.0 * math.cos(t + i),
                1.0,
            )
            for color in (TeamColor.YELLOW, TeamColor.BLUE)
            for i in range(per_side)
        )
        out.append(Truth(t, robots, BallTruth(-2.0 + t, 0.5, 0.0, 1.0, 0.0, 0.0)))
    return out


def _cameras(truths: list[Truth]) -> int:
    cameras = CameraSystem(FieldGeometry.division_a(), PROFILES["realistic"], seed=1)
    sent = 0
    for truth in truths:
        cameras.tick(truth)
        sent += len(cameras.due(truth.time))
    return sent


def _bare_codec(truths: list[Truth]) -> int:
    """As many frames as 4 cameras at 75 Hz send in the second, each with half the robots, straight encoded."""
    sent = 0
    frames = 4 * 75
    for number in range(frames):
        truth = truths[number * len(truths) // frames]
        robots = tuple(RobotDetection(r.color, r.id, r.x, r.y, r.theta, 0.9, 0.15) for r in truth.robots)
        ball = truth.ball
        balls = (BallDetection(ball.x, ball.y, 0.9),) if ball is not None else ()
        half = len(robots) // 2
        frame = DetectionFrame(
            number % 4, number, 1.7e9 + truth.time, 1.7e9 + truth.time, balls, robots[:half]
        )
        encode_detection(frame)
        sent += 1
    return sent


def _match_world() -> SimWorld:
    world = SimWorld(FieldGeometry.division_b(), seed=1)
    for i in range(6):
        world.add_robot(TeamColor.YELLOW, i, -1.0 - 0.5 * i, -2.0 + 0.8 * i)
        world.add_robot(TeamColor.BLUE, i, 1.0 + 0.5 * i, -2.0 + 0.8 * i)
    return world


def _with_gc(world: SimWorld, gc: GameController) -> None:
    for _ in range(100):
        world.step(0.01)
        gc.tick(world)
        gc.due(world.time)


def _without_gc(world: SimWorld) -> None:
    for _ in range(100):
        world.step(0.01)


def comparisons() -> list[Comparison]:
    truths = _truths(11)
    config = MatchConfig(half_duration_s=1e9)
    return [
        Comparison(
            "sim cameras 11v11, Div A, realistic, ticked at 500 Hz",
            "CameraSystem.tick + due (4 cameras at 75 Hz)",
            functools.partial(_cameras, truths),
            "bare encode_detection of ~300 frames",
            functools.partial(_bare_codec, truths),
            unit="sim second",
        ),
        Comparison(
            "sim game controller 6v6, Div B, 100 Hz ticks",
            "SimWorld.step + GameController.tick + due",
            functools.partial(_with_gc, _match_world(), GameController(config)),
            "SimWorld.step alone",
            functools.partial(_without_gc, _match_world()),
            unit="sim second",
        ),
    ]

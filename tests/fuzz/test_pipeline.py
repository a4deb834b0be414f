"""Fuzz the whole stack's input side: absurd camera frames and Referee packets into one ``TeamPipeline``.

Absurd but well-formed values (NaN, ±inf, huge, off the field, duplicate ids, ids above 15, confidences above
1, time going backwards, a camera clock far ahead) and hostile bytes, interleaved with ticks. No exception
escapes; every vision datagram the decoder refuses is counted by the pipeline, every detection it drops too;
and what leaves for the radio is finite.
"""

from __future__ import annotations

import math
from typing import cast

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robostack.errors import DecodeError
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import PipelineConfig, TeamPipeline
from robostack.proto import ssl_gc_referee_message_pb2 as referee_pb2
from robostack.proto import ssl_vision_wrapper_pb2 as wrapper_pb2
from robostack.referee.codec import decode_referee
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.baseline import BaselineTeam
from robostack.vision.codec import decode_vision
from tests.budgets import budgets
from tests.fuzz.mutations import hostile
from tests.fuzz.samples import EVERY, REFEREE, VISION

Robot = tuple[int, float, float, float, float]


def _frame(
    cam: int,
    number: int,
    t: float,
    lag: float,
    balls: list[tuple[float, float, float]],
    yellow: list[Robot],
    blue: list[Robot],
) -> bytes:
    packet = wrapper_pb2.SSL_WrapperPacket()
    frame = packet.detection
    frame.camera_id, frame.frame_number, frame.t_capture, frame.t_sent = cam, number, t, t + lag
    for x, y, confidence in balls:
        frame.balls.add(confidence=confidence, x=x, y=y, pixel_x=0, pixel_y=0)
    for team, robots in ((frame.robots_yellow, yellow), (frame.robots_blue, blue)):
        for robot_id, x, y, orientation, confidence in robots:
            item = team.add(confidence=confidence, x=x, y=y, pixel_x=0, pixel_y=0, robot_id=robot_id)
            item.orientation = orientation / 1000.0
    return packet.SerializeToString()


def _referee(command: int, counter: int, t: float, x: float) -> bytes:
    message = referee_pb2.Referee()
    message.packet_timestamp = max(0, int(t * 1e6)) if math.isfinite(t) else 0
    message.stage = referee_pb2.Referee.NORMAL_FIRST_HALF
    message.command = cast(referee_pb2.Referee.Command, command if command <= 17 else 0)
    message.command_counter = counter
    message.command_timestamp = message.packet_timestamp
    for team in (message.yellow, message.blue):
        team.name, team.score, team.red_cards, team.yellow_cards = "T", 0, 0, 0
        team.timeouts, team.timeout_time, team.goalkeeper = 0, 0, counter % 20
    message.designated_position.x, message.designated_position.y = x, -x
    message.blue_team_on_positive_half = counter % 2 == 0
    return message.SerializeToString()


ABSURD = st.one_of(
    st.floats(-1e4, 1e4, width=32),  # millimetres: on and off the field
    st.sampled_from([math.nan, math.inf, -math.inf, 3.4e38, -1e6, 1e5, 0.0]),
)
TIME = st.one_of(st.floats(1990.0, 2010.0), st.sampled_from([math.nan, math.inf, 0.0, -5.0, 1e12, 2.0e9]))
robot = st.tuples(st.integers(0, 20), ABSURD, ABSURD, ABSURD, st.floats(-0.5, 1.5, width=32))
camera = st.builds(
    _frame,
    st.sampled_from([0, 1, 3, 7, 2**31]),
    st.integers(0, 2**32 - 1),
    TIME,
    st.sampled_from([0.005, -0.1, 0.99, 1e9]),
    st.lists(st.tuples(ABSURD, ABSURD, st.floats(-0.5, 1.5, width=32)), max_size=3),
    st.lists(robot, max_size=6),
    st.lists(robot, max_size=6),
)
referee = st.builds(
    _referee,
    st.integers(0, 20),
    st.integers(0, 2**32 - 1),
    st.sampled_from([1000.0, 999.0, 0.0, 1e12, -1.0]),
    ABSURD,
)
noise = st.integers(0, 10**6).map(lambda seed: hostile(VISION + REFEREE, EVERY, 1, seed)[0])
event = st.one_of(
    st.tuples(st.just("vision"), camera),
    st.tuples(st.just("referee"), referee),
    st.tuples(st.sampled_from(["vision", "referee"]), noise),
    st.tuples(st.just("tick"), st.floats(-0.05, 0.2)),
)


def _whole_frame_rejections(stack: TeamPipeline) -> int:
    return sum(
        n for kind, n in stack.stats.counts.items() if kind.startswith("vision_") and "detection_" not in kind
    )


@budgets(quick=100, long=3000)
def test_absurd_and_hostile_input_never_stops_the_stack(budget: int) -> None:
    @settings(max_examples=budget, derandomize=True, suppress_health_check=list(HealthCheck), deadline=None)
    @given(st.lists(event, min_size=1, max_size=40), st.sampled_from([TeamColor.YELLOW, TeamColor.BLUE]))
    def run(events: list[tuple[str, object]], color: TeamColor) -> None:
        config = PipelineConfig(GameStateConfig(our_color=color), geometry=FieldGeometry.division_b())
        stack = TeamPipeline(config, BaselineTeam())
        now, refused, dropped, referee_refused = 0.0, 0, 0, 0
        for kind, value in events:
            if kind == "tick":
                assert isinstance(value, float)
                now += value  # a replay's clock may step back a little
                tick = stack.tick(now)
                for command in tick.commands:
                    assert all(math.isfinite(v) for v in (command.vx, command.vy, command.omega)), command
                continue
            assert isinstance(value, bytes)
            if kind == "vision":
                try:
                    dropped += len(decode_vision(value).dropped)
                except DecodeError:
                    refused += 1
                stack.vision(value, now)
            else:
                try:
                    decode_referee(value)
                except DecodeError:
                    referee_refused += 1
                stack.referee(value, now)
        assert _whole_frame_rejections(stack) == refused
        counts = stack.stats.counts
        repaired = counts["referee_invalid_utf8"]  # kept and counted, not refused
        assert (
            sum(n for kind, n in counts.items() if kind.startswith("referee_")) - repaired == referee_refused
        )
        detections = sum(n for kind, n in stack.stats.counts.items() if kind.startswith("vision_detection_"))
        assert detections == dropped
        stack.tick(now + 0.01)

    run()

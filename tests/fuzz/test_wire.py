"""Fuzz every wire decoder with hostile datagrams (random, truncated, bit-flipped, wrong type, spliced).

The promise (shared/DESIGN.md §4): only the adapter's ``DecodeError`` ever escapes a decoder, so a receiver
can count it by kind; and what a decoder accepts is usable: finite, within the wire's sane range, text as
``str``. The short budget runs in ``make test``, the long one under ``-m slow`` (``tests.budgets``).
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from firmware_proto import StreamDecoder, frames
from firmware_proto.records import Telemetry
from robostack.errors import DecodeError
from robostack.proto.units import ABSURD_M
from robostack.referee.codec import decode_referee
from robostack.vision.codec import decode_vision
from robostack.vision.detections import ABSURD_TIME_S
from robostack.vision.legacy import decode_vision_legacy
from robostack.vision.tracker_packet import decode_tracked
from sim.simproto import apply_robot_control
from sim.simproto_control import apply_simulator_command
from tests.budgets import budgets
from tests.fuzz.mutations import hostile
from tests.fuzz.samples import EVERY, REFEREE, TRACKED, VISION
from tests.sim.test_simproto import BLUE, command, local, world_with
from tests.sim.test_simproto_control import teleport_ball, teleport_robot
from tests.wire import f32

FUZZ = budgets(quick=1000, long=50_000)
DECODERS: dict[str, tuple[Callable[[bytes], Any], list[bytes]]] = {
    "vision": (decode_vision, VISION),
    "vision_legacy": (decode_vision_legacy, VISION),
    "referee": (decode_referee, REFEREE),
    "tracked": (decode_tracked, TRACKED),
}


def _values(value: Any) -> Iterator[Any]:
    """Every leaf of a decoded message (dataclasses, tuples, dicts)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        for item in dataclasses.fields(value):
            yield from _values(getattr(value, item.name))
    elif isinstance(value, tuple | list):
        for item in value:
            yield from _values(item)
    elif isinstance(value, dict):
        for item in value.values():
            yield from _values(item)
    else:
        yield value


def _usable(message: Any) -> None:
    """What a decoder hands on: finite numbers, text as ``str`` (never the runtime's ``bytes``)."""
    for leaf in _values(message):
        assert not isinstance(leaf, bytes), message
        if isinstance(leaf, float):
            assert math.isfinite(leaf), message
    detection = getattr(message, "detection", None)
    for item in (*detection.balls, *detection.robots) if detection is not None else ():
        assert abs(item.x) <= ABSURD_M and abs(item.y) <= ABSURD_M and 0.0 <= item.confidence <= 1.0
    if detection is not None:
        assert abs(detection.t_capture) <= ABSURD_TIME_S


@FUZZ
@pytest.mark.parametrize("path", sorted(DECODERS))
def test_decoders_raise_only_their_decode_error_and_accept_only_usable_messages(
    path: str, budget: int
) -> None:
    decode, valid = DECODERS[path]
    others = [datagram for datagram in EVERY if datagram not in valid]
    kinds: Counter[str] = Counter()
    for datagram in hostile(valid, others, budget, seed=sum(map(ord, path))):
        try:
            message = decode(datagram)
        except DecodeError as error:
            kinds[error.kind] += 1
            continue
        kinds["accepted"] += 1
        _usable(message)
    assert kinds["accepted"] < budget and sum(kinds.values()) == budget  # every one decoded or counted


@FUZZ
def test_radio_frames_in_both_directions_raise_only_frame_errors(budget: int) -> None:
    """The stack's side decodes telemetry, the robot's side commands: the same framing and stream decoder."""
    from robostack.model import Command
    from robostack.radio.wire import WireConverter

    wire = WireConverter()
    commands = [
        frames.encode(frames.RadioFrame.of(seq, [wire(Command(seq % 16, 0.5, -0.2, 1.0))]))
        for seq in range(3)
    ]
    telemetry = [frames.encode(frames.TelemetryFrame(Telemetry(robot_id, 7))) for robot_id in range(3)]
    for valid in (commands, telemetry):
        stream = StreamDecoder()
        datagrams = hostile(valid, commands + telemetry, budget, seed=len(valid[0]))
        decoded = stream.feed(b"".join(datagrams))
        assert all(isinstance(frame, frames.RadioFrame | frames.TelemetryFrame) for frame in decoded)
        assert sum(stream.errors.values()) > 0  # the damage was seen and counted by kind


@FUZZ
def test_the_simulation_protocol_never_raises_and_answers_every_datagram(budget: int) -> None:
    from robostack.proto.ssl_simulation_control_pb2 import SimulatorResponse
    from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse

    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 1, 1.0, 0.0, 0.0))
    robot_control = [command(0, local(1.0, 0.0, 0.5)), command(1, local(0.0, 1e30, math.nan))]
    simulator = [teleport_ball(f32(1, -1.5) + f32(5, 1.25)), teleport_robot(2, 1, f32(2, 0.5))]
    for datagram in hostile(robot_control, simulator, budget, seed=5):
        counts: Counter[str] = Counter()
        response = RobotControlResponse.FromString(apply_robot_control(world, BLUE, datagram, counts=counts))
        assert sum(counts.values()) == len(response.errors)  # every refusal counted and answered
    for datagram in hostile(simulator, robot_control, budget, seed=6):
        counts = Counter()
        outcome = apply_simulator_command(world, datagram, counts=counts)
        SimulatorResponse.FromString(outcome[0])
        world.step(0.01)
    truth = world.truth()  # nothing absurd got into the physics
    assert all(
        math.isfinite(value) for robot in truth.robots for value in (robot.x, robot.y, robot.vx, robot.vy)
    )


@FUZZ
def test_the_grsim_port_never_raises_and_counts_every_refusal(budget: int) -> None:
    """Random, truncated, flipped, spliced and foreign datagrams, NaN values and unknown ids on grSim's port."""
    from google.protobuf.message import DecodeError as ProtobufDecodeError

    from robostack.proto.grSim_Packet_pb2 import grSim_Packet
    from sim.grsim import apply_grsim_packet
    from tests.proto.test_grsim import commands, replace_ball, replace_robot, robot_command

    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 1, 1.0, 0.0, 0.0))
    valid = [
        commands(robot_command(0, forward=1.0, x=2.0), robot_command(1, wheels=(10.0, -10.0, 10.0, -10.0))),
        commands(robot_command(1, forward=math.nan, angular=1e30), robot_command(9, spinner=True)),
        replace_robot(1, 0.5, -0.5, 45.0) + replace_ball(x=0.2, vy=1.0),
        replace_robot(0, 0.0, 0.0, 0.0, turnon=False) + replace_robot(0, -1.0, 0.0, 90.0),
    ]
    others = [command(0, local(1.0, 0.0, 0.5)), teleport_ball(f32(1, -1.5)), *VISION[:1], *REFEREE[:1]]
    kinds: Counter[str] = Counter()
    for datagram in hostile(valid, others, budget, seed=14):
        counts: Counter[str] = Counter()
        errors = apply_grsim_packet(world, datagram, counts=counts)
        assert sum(counts.values()) == len(errors)  # every refusal counted, each one recorded
        kinds.update(counts)
        try:
            complete = grSim_Packet.FromString(datagram).IsInitialized()
        except ProtobufDecodeError:  # not a grSim_Packet at all
            complete = False
        assert complete or errors or not datagram  # what is not a complete packet is refused
        world.step(0.01)
    assert {"DECODE_FAILED", "MISSING_FIELD", "NOT_FINITE", "UNKNOWN_ROBOT"} <= set(kinds), kinds
    truth = world.truth()  # nothing absurd got into the physics
    assert all(math.isfinite(v) for robot in truth.robots for v in (robot.x, robot.y, robot.vx, robot.vy))


@FUZZ
def test_the_stacks_radio_link_counts_hostile_bytes_and_never_raises(budget: int) -> None:
    """A base station (or a noisy cable) sending garbage, damaged and foreign frames back to the stack."""
    from robostack.radio import open_link
    from robostack.radio.pair import open_end

    telemetry = [frames.encode(frames.TelemetryFrame(Telemetry(robot_id, 7))) for robot_id in range(3)]
    with open_link("pair://fuzz-radio", clock=lambda: 0.0) as link, open_end("pair://fuzz-radio") as station:
        for datagram in hostile(telemetry, [b"\x00"], budget, seed=9):
            station.write(datagram)
            while link.recv() is not None:
                pass
        errors = link.stats().errors
    assert sum(errors.values()) > 0, errors


def test_every_wire_string_that_is_not_utf8_arrives_as_text() -> None:
    """proto2 strings: a field line name (ignored), a tracker's uuid and source name, the Referee's strings."""
    from robostack.vision.tracker_packet import encode_tracked

    bad = b"\xff\xfe"
    geometry = VISION[2].replace(b"TopTouchLine", bad + b"pTouchLine")  # same length: framing kept
    assert geometry != VISION[2] and decode_vision(geometry).geometry is not None
    tracked = decode_tracked(TRACKED[0].replace(b"uuid-1", bad + b"id-1").replace(b"tracker", bad + b"acker"))
    assert tracked.uuid == "\ufffd\ufffdid-1" and tracked.source_name == "\ufffd\ufffdacker"
    assert decode_tracked(encode_tracked(tracked)) == tracked
    referee = decode_referee(
        REFEREE[0].replace(b"Yellows", bad + b"llows").replace(b"autoref", bad + b"toref")
    )
    assert referee.invalid_text == ("yellow.name", "game_events[0].origin")
    for message in (tracked, referee):
        _usable(message)

"""Synchronous stepping (``sim.simproto_sync``, ``sim.sync_server``'s framing): hand-built requests, the world
stepped in whole physics steps, the same bytes for the same requests, and bad requests refused whole."""

from __future__ import annotations

import math
import struct
from collections.abc import Iterator

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robostack.model.world import TeamColor
from robostack.proto.ssl_simulation_synchronous_pb2 import SimulationSyncRequest, SimulationSyncResponse
from sim.runner import MATCHES, MatchOptions, SimulatedField
from sim.simproto_sync import MAX_SIM_STEP, SyncStepper
from sim.sync_server import MAX_REQUEST_BYTES, FramingError, frame, split
from tests.sim.test_simproto import command, local
from tests.wire import f32, nested, uint, varint

BLUE, YELLOW = TeamColor.BLUE, TeamColor.YELLOW


_OPEN: list[SimulatedField] = []


def stepper(camera: str = "ideal", seed: int = 0, team: TeamColor = BLUE) -> SyncStepper:
    """A stepper on a fresh 2v2 field, closed after the test (its base stations hold in-memory cables)."""
    field = SimulatedField(MatchOptions(MATCHES["2v2"], seed=seed, camera=camera))
    _OPEN.append(field)
    return SyncStepper(field, team)


@pytest.fixture(autouse=True)
def _close_fields() -> Iterator[None]:
    yield
    while _OPEN:
        _OPEN.pop().close()


@pytest.fixture(scope="module")
def shared() -> Iterator[SyncStepper]:
    """One field for every hypothesis example: building one per example would dominate the test."""
    field = SimulatedField(MatchOptions(MATCHES["2v2"], camera="ideal"))
    yield SyncStepper(field, BLUE)
    field.close()


def request(sim_step: float | None = None, control: bytes = b"", simulator: bytes = b"") -> bytes:
    """SimulationSyncRequest from field numbers: 1 sim_step (float), 2 simulator_command, 3 robot_control."""
    out = f32(1, sim_step) if sim_step is not None else b""
    out += nested(2, simulator) if simulator else b""
    return out + (nested(3, control) if control else b"")


def answer(sync: SyncStepper, payload: bytes) -> SimulationSyncResponse:
    return SimulationSyncResponse.FromString(sync.handle(payload))


def teleport_ball(x: float, y: float) -> bytes:
    """SimulatorCommand.control (1) .teleport_ball (1) x (1), y (2)."""
    return nested(1, nested(1, f32(1, x) + f32(2, y)))


def test_the_request_schema_reads_hand_built_bytes():
    data = request(0.02, command(1, local(1.0, 0.0, 0.0)), teleport_ball(0.5, -0.5))
    parsed = SimulationSyncRequest.FromString(data)
    assert parsed.sim_step == pytest.approx(0.02)
    assert parsed.simulator_command.control.teleport_ball.x == 0.5
    assert parsed.robot_control.robot_commands[0].move_command.local_velocity.forward == 1.0


def test_the_response_encodes_to_the_documented_bytes():
    response = SimulationSyncResponse()
    response.detection.add(frame_number=3, t_capture=1.5, t_sent=1.5, camera_id=1)
    response.robot_control_response.feedback.add(id=2, dribbler_ball_contact=False)
    detection = uint(1, 3) + tag_double(2, 1.5) + tag_double(3, 1.5) + uint(4, 1)
    assert response.SerializeToString() == nested(1, detection) + nested(
        2, nested(2, uint(1, 2) + uint(2, 0))
    )


def tag_double(field: int, value: float) -> bytes:
    return varint(field << 3 | 1) + struct.pack("<d", value)


def test_a_step_moves_the_world_and_answers_every_camera_and_every_robot_of_the_team():
    sync = stepper()
    before = sync.field.world.truth().robot(BLUE, 1)
    response = answer(sync, request(0.5, command(1, local(1.0, 0.0, 0.0))))
    assert sync.field.world.steps == 250
    assert [d.camera_id for d in response.detection] == [0, 1]
    assert [d.frame_number for d in response.detection] == [0, 0]
    assert all(d.t_capture == pytest.approx(1.7e9 + 0.5) for d in response.detection)
    assert [f.id for f in response.robot_control_response.feedback] == [0, 1]
    assert not response.robot_control_response.errors
    after = sync.field.world.truth().robot(BLUE, 1)
    assert before is not None and after is not None and after.x < before.x - 0.2  # blue faces -x
    seen = [r for d in response.detection for r in d.robots_blue if r.robot_id == 1]
    assert seen and all(r.x == pytest.approx(after.x * 1000.0, abs=0.01) for r in seen)  # ideal: the truth
    second = answer(sync, request(0.0))
    assert [d.frame_number for d in second.detection] == [1, 1] and sync.field.world.steps == 250


def test_the_yellow_team_is_driven_when_the_stepper_serves_it():
    sync = stepper(team=YELLOW)
    response = answer(sync, request(0.2, command(1, local(1.0, 0.0, 0.0))))
    robot = sync.field.world.truth().robot(YELLOW, 1)
    assert (
        robot is not None
        and robot.vx > 0.5
        and [f.id for f in response.robot_control_response.feedback] == [0, 1]
    )


def test_a_step_that_is_not_whole_physics_steps_does_not_drift():
    """1/60 s is 8.33 physics steps at 500 Hz: the world stays within half a step of the sum asked for."""
    sync = stepper()
    for count in range(1, 121):
        sync.handle(request(1.0 / 60.0))
        assert abs(sync.field.world.time - count / 60.0) <= 0.5 / 500 + 1e-9
    assert sync.field.world.steps == 1000


def test_a_missing_sim_step_applies_the_commands_and_does_not_move_the_clock():
    sync = stepper()
    response = answer(sync, request(None, simulator=teleport_ball(1.0, 0.5)))
    ball = sync.field.world.truth().ball
    assert sync.field.world.steps == 0 and ball is not None and (ball.x, ball.y) == (1.0, 0.5)
    assert len(response.detection) == 2 and not response.robot_control_response.errors


@pytest.mark.parametrize(
    ("payload", "code"),
    [
        (request(math.nan), "BAD_SIM_STEP"),
        (request(math.inf), "BAD_SIM_STEP"),
        (request(-0.01), "BAD_SIM_STEP"),
        (request(MAX_SIM_STEP * 2), "BAD_SIM_STEP"),
        (b"\xff\xff\xff", "DECODE_FAILED"),
        (nested(1, nested(1, f32(1, 1.0))), "WRONG_MESSAGE"),  # a SimulatorCommand (control.teleport_ball)
        (uint(7, 1) + request(0.1), "WRONG_MESSAGE"),
    ],
)
def test_a_bad_request_is_refused_whole(payload: bytes, code: str):
    sync = stepper()
    response = answer(sync, payload + nested(3, command(1, local(1.0, 0.0, 0.0))))
    assert [e.code for e in response.robot_control_response.errors] == [code]
    assert not response.detection and sync.field.world.steps == 0
    assert sync.field.world.last_command(BLUE, 1).vx == 0.0  # the robot control was not applied
    assert sync.counts[code] == 1


def test_simulation_speed_is_refused_and_the_rest_of_the_command_applies():
    sync = stepper()
    speed = nested(1, nested(1, f32(1, 2.0)) + f32(3, 4.0))  # teleport_ball x=2, simulation_speed 4
    response = answer(sync, request(0.01, simulator=speed))
    assert [e.code for e in response.robot_control_response.errors] == ["UNSUPPORTED_IN_SYNC"]
    ball = sync.field.world.truth().ball
    assert ball is not None and ball.x == pytest.approx(2.0, abs=0.05)


def test_robot_control_errors_are_answered_and_the_other_commands_apply():
    sync = stepper()
    control = command(9, local(1.0, 0.0, 0.0)) + command(1, local(1.0, 0.0, 0.0))
    response = answer(sync, request(0.2, control))
    assert [e.code for e in response.robot_control_response.errors] == ["UNKNOWN_ROBOT"]
    assert sync.field.world.last_command(BLUE, 1).vx == pytest.approx(1.0)


def test_the_same_requests_give_the_same_bytes_with_a_noisy_camera():
    def run() -> list[bytes]:
        sync = stepper("harsh", seed=3)
        return [sync.handle(request(0.013 * (i % 4), command(1, local(1.0, 0.2, 0.5)))) for i in range(40)]

    first = run()
    assert first == run()
    frames = [SimulationSyncResponse.FromString(r).detection for r in first]
    assert len({d.robots_blue[0].x for f in frames[5:] for d in f if d.robots_blue}) > 1  # noise is drawn


def test_the_game_controller_referees_the_stepped_field():
    sync = stepper()
    for _ in range(50):
        sync.handle(request(0.1))
    referee = sync.take_referee()
    assert len(referee) == 51  # 10 Hz of sim time, the one at t = 0 included
    assert sync.take_referee() == []
    assert sync.field.game_controller.command_counter > 0


@settings(max_examples=200, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(payload=st.binary(max_size=200))
def test_arbitrary_bytes_never_raise(shared: SyncStepper, payload: bytes):
    sync = shared
    steps = sync.field.world.steps
    response = answer(sync, payload)
    refused = any(
        e.code in ("DECODE_FAILED", "WRONG_MESSAGE", "BAD_SIM_STEP")
        for e in response.robot_control_response.errors
    )
    assert not refused or sync.field.world.steps == steps


@given(st.binary(max_size=MAX_REQUEST_BYTES // 64))
def test_framing_round_trips(payload: bytes):
    buffer = bytearray(frame(payload) + frame(b"x"))
    assert split(buffer) == payload and split(buffer) == b"x" and not buffer


def test_framing_waits_for_a_whole_message_and_refuses_broken_prefixes():
    buffer = bytearray(frame(b"abc")[:-1])
    assert split(buffer) is None and len(buffer) == 3
    assert split(bytearray(b"\x80" * 5)) is None  # a varint still coming
    with pytest.raises(FramingError) as bad:
        split(bytearray(b"\x80" * 10))
    assert bad.value.kind == "bad_length_prefix"
    with pytest.raises(FramingError) as huge:
        split(bytearray(varint(MAX_REQUEST_BYTES + 1)))
    assert huge.value.kind == "too_large"
    assert frame(b"\0" * 300)[:2] == varint(300)

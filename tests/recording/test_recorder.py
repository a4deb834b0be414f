"""The recorder on its own: every channel round-trips, a cut file keeps what was flushed, a disk that fails stops
the recording once and never the caller, a full queue drops and counts."""

from __future__ import annotations

import base64
import io
import json
import logging
import shutil
import struct
import threading
import time
from pathlib import Path
from typing import Any

import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Message
from mcap.stream_reader import StreamReader

from firmware_proto import RadioFrame, RobotCommand, frames
from robostack.model.game import GamePhase, GameState
from robostack.model.health import Alert, AlertKind
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.proto import ssl_gc_referee_message_pb2 as referee_pb2
from robostack.proto import ssl_vision_wrapper_pb2 as wrapper_pb2
from robostack.recording import Recorder, channels, scene
from robostack.recording import messages as m
from robostack.recording.schemas import ChannelSpec
from tests.recording.jsonshape import violations


class ManualClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _wait_for(condition: object, timeout: float = 5.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():  # type: ignore[operator]
        if time.monotonic() > deadline:
            pytest.fail("the writer thread did not get there in time")
        time.sleep(0.005)


def wrapper_datagram() -> bytes:
    packet = wrapper_pb2.SSL_WrapperPacket()
    detection = packet.detection
    detection.frame_number, detection.t_capture, detection.t_sent, detection.camera_id = 7, 1.5, 1.51, 0
    ball = detection.balls.add()
    ball.confidence, ball.x, ball.y, ball.pixel_x, ball.pixel_y = 0.9, 120.0, -40.0, 1.0, 2.0
    return packet.SerializeToString()


def referee_datagram() -> bytes:
    packet = referee_pb2.Referee()
    packet.packet_timestamp, packet.stage = 10, referee_pb2.Referee.NORMAL_FIRST_HALF_PRE
    packet.command = referee_pb2.Referee.HALT
    packet.command_counter, packet.command_timestamp = 1, 10
    for team in (packet.yellow, packet.blue):
        team.name, team.score, team.red_cards, team.yellow_cards = "t", 0, 0, 0
        team.timeouts, team.timeout_time, team.goalkeeper = 4, 300, 0
    return packet.SerializeToString()


def sample_messages() -> dict[str, bytes]:
    """One message for every channel, as the team recorder makes them."""
    geometry = FieldGeometry.division_b()
    ours = (Robot(Side.US, 0, 1.0, 0.5, 0.1, 0.2, 0.0, 1.5),)
    world = WorldState(2.0, geometry, ours, (), Ball(0.1, 0.2, 0.0, 1.0, 0.0, 0.0))
    game = GameState(GamePhase.RUNNING)
    tx = frames.encode(RadioFrame(3, (RobotCommand(0, vx=0.5),)))
    alert = Alert(1.9, AlertKind.VISION_STALE, True, None, "no camera frame")
    decision = type(
        "Decision",
        (),
        {
            "robot_id": 0,
            "admissible": ("wander", "shoot"),
            "active": "shoot",
            "active_for": 0.25,
            "postcondition": False,
            "mission": False,
            "ordering": "running",
        },
    )()
    return {
        "/vision/wrapper": wrapper_datagram(),
        "/referee": referee_datagram(),
        "/radio/tx": m.radio_message("pair://x", tx),
        "/radio/rx": m.radio_message("pair://x", tx[::-1]),
        "/radio/link": m.link_message("pair://x", "down", "pair://x: read failed (test); reopening"),
        "/world": m.world_message(2.0, world, game),
        "/decisions": m.decisions_message(2.0, (decision,)),
        "/diagnostics": m.diagnostics_message(
            2.0, {"pipeline": {"vision_truncated": 2}, "tracker": {}, "game": {}}, "ok", (alert,), 0
        ),
        "/config": m.config_message(
            FieldGeometry.division_b(), {"type": "a.Team", "orderings": {"x": ("a",)}}
        ),
        "/foxglove/scene": scene.scene_message(2.0, world, game, (decision,)),
    }


def _message_class(schema_name: str, data: bytes) -> Any:
    """The class of ``schema_name`` built only from the recorded FileDescriptorSet (a fresh pool)."""
    descriptors = descriptor_pb2.FileDescriptorSet.FromString(data)
    pool = descriptor_pool.DescriptorPool()
    for file in descriptors.file:
        pool.Add(file)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema_name))


def test_every_channel_round_trips(tmp_path: Path) -> None:
    path = tmp_path / "all.mcap"
    sent = sample_messages()
    with Recorder(str(path), clock=ManualClock()) as recorder:
        for index, (topic, payload) in enumerate(sent.items()):
            handle = recorder.channel(topic, channels()[topic])
            assert recorder.record(handle, 1_000 + index, payload)
    assert recorder.error is None and recorder.written == len(sent)
    with path.open("rb") as file:
        got = {
            channel.topic: (schema, channel, message)
            for schema, channel, message in make_reader(file).iter_messages()
        }
    assert set(got) == set(sent) == set(channels())
    for topic, (schema, channel, message) in got.items():
        assert message.data == sent[topic], topic  # exactly the bytes given
        assert schema is not None
        if channel.message_encoding == "protobuf":
            assert schema.encoding == "protobuf"
            decoded = _message_class(schema.name, schema.data).FromString(message.data)
            assert decoded.SerializeToString() == sent[topic]
        else:
            assert (channel.message_encoding, schema.encoding) == ("json", "jsonschema")
            document = json.loads(message.data)
            assert violations(document, json.loads(schema.data)) == [], topic
    tx = json.loads(got["/radio/tx"][2].data)
    assert frames.decode(base64.b64decode(tx["data"])) == RadioFrame(3, (RobotCommand(0, vx=0.5),))


def test_a_wrong_message_is_caught_by_the_schema_checker() -> None:
    """The checker the round trip relies on does refuse: a robot without ``x``, a string for a number, a link
    state that is none of the schema's."""
    schema = json.loads(channels()["/world"].schema_data)
    world = json.loads(sample_messages()["/world"])
    del world["ours"][0]["x"]
    world["t"] = "two"
    assert len(violations(world, schema)) == 2
    link = json.loads(sample_messages()["/radio/link"])
    assert violations(link, json.loads(channels()["/radio/link"].schema_data)) == []
    link["state"] = "up"
    assert len(violations(link, json.loads(channels()["/radio/link"].schema_data))) == 1


def test_the_same_messages_make_the_same_file_whenever_the_writer_wakes() -> None:
    """Chunks end by log time, not when the writer thread happens to look at the clock: the messages of 3 s
    taken in one batch, or one by one with the clock running ahead, are the same bytes (a match recorded
    twice is the same file)."""

    def record(one_by_one: bool) -> tuple[bytes, int]:
        clock, output = ManualClock(), io.BytesIO()
        recorder = Recorder(output, clock=clock, flush_interval=0.5)
        vision = recorder.channel("/vision/wrapper", channels()["/vision/wrapper"])
        referee = recorder.channel("/referee", channels()["/referee"])
        for i in range(300):
            clock.t = i * 0.01 + (0.3 if one_by_one else 0.0)  # the clock ahead of the log times
            recorder.record(vision, i * 10_000_000, wrapper_datagram())
            if i % 10 == 0:
                recorder.record(referee, i * 10_000_000 + 1, referee_datagram())
            if one_by_one:
                expected = i + 1 + (i // 10 + 1)
                _wait_for(lambda: recorder.written == expected)  # noqa: B023 (called here, in this iteration)
        recorder.close()
        return output.getvalue(), recorder.flushes

    (batched, flushes), (woken, flushes_woken) = record(False), record(True)
    assert batched == woken
    assert flushes == flushes_woken == 5  # 3 s of messages, a chunk every 0.5 s of log time (the last: close)


def test_a_cut_file_keeps_every_message_before_the_last_flush(tmp_path: Path) -> None:
    """What a SIGKILL leaves: the file as it is on disk, cut anywhere after the last finished chunk."""
    path, clock = tmp_path / "killed.mcap", ManualClock()
    spec = channels()["/vision/wrapper"]
    recorder = Recorder(str(path), clock=clock, flush_interval=0.5)
    handle = recorder.channel("/vision/wrapper", spec)
    before = [bytes([i]) * 40 for i in range(50)]
    for i, payload in enumerate(before):
        clock.t = i * 0.01
        recorder.record(handle, i, payload)
    _wait_for(lambda: recorder.written == len(before))
    clock.t = 2.0  # more than half a second since the writer last flushed (or started): it finishes the chunk
    _wait_for(lambda: recorder.flushes >= 1)
    for i in range(50, 60):  # in the chunk in progress when the process dies
        recorder.record(handle, i, b"late")
    _wait_for(lambda: recorder.written == 60)
    snapshot = tmp_path / "snapshot.mcap"
    shutil.copyfile(path, snapshot)
    recorder.close()
    data = snapshot.read_bytes()
    for cut in (data, data + b"\x06garbage", data + b"\x06\x01"):  # as left, a record begun, its length cut
        assert _messages_until_cut(cut) == before  # the chunk in progress is what is lost


def _messages_until_cut(data: bytes) -> list[bytes]:
    """What the stream reader reads from ``data`` before the cut stops it."""
    got: list[bytes] = []
    try:
        for record in StreamReader(io.BytesIO(data), skip_magic=False).records:
            if isinstance(record, Message):
                got.append(record.data)
    except (McapError, struct.error):  # where the file was cut: a record or its length incomplete
        pass
    return got


def test_an_unwritable_path_stops_the_recording_with_one_error(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.ERROR, logger="robostack.recording")
    recorder = Recorder(str(tmp_path / "missing" / "x.mcap"), clock=ManualClock())
    handle = recorder.channel("/referee", channels()["/referee"])
    _wait_for(lambda: recorder.error is not None)
    for i in range(100):
        assert recorder.record(handle, i, b"x") is False  # refused, never raised
    recorder.close()
    assert isinstance(recorder.error, OSError)
    assert recorder.lost == 100
    assert recorder.missing == recorder.dropped + 100  # what the reports count as dropped
    assert len([r for r in caplog.records if r.levelno >= logging.ERROR]) == 1


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_full_disk_stops_the_recording_with_one_error(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.ERROR, logger="robostack.recording")
    clock = ManualClock()
    recorder = Recorder("/dev/full", clock=clock, flush_interval=0.5)
    handle = recorder.channel("/referee", channels()["/referee"])
    for i in range(200):  # the caller goes on as if nothing happened
        clock.t = i * 0.01
        recorder.record(handle, round(clock.t * 1e9), referee_datagram())
        time.sleep(0.0005 if i < 100 else 0)
    _wait_for(lambda: recorder.error is not None)
    assert recorder.record(handle, 201, b"x") is False
    recorder.close()
    assert isinstance(recorder.error, OSError)
    assert len([r for r in caplog.records if r.levelno >= logging.ERROR]) == 1
    assert "recording stopped" in caplog.records[0].getMessage()


def test_a_full_queue_drops_and_counts() -> None:
    release = threading.Event()
    started = threading.Event()

    def slow() -> bytes:  # holds the writer thread, as a stalled disk would
        started.set()
        release.wait(5.0)
        return b"slow"

    spec = ChannelSpec("/x", "json", "x", "jsonschema", b"{}")
    output = io.BytesIO()
    recorder = Recorder(output, clock=ManualClock(), queue_size=3)
    handle = recorder.channel("/x", spec)
    assert recorder.record(handle, 0, slow)
    assert started.wait(5.0)
    accepted = [recorder.record(handle, i, b"{}") for i in range(1, 11)]
    assert accepted == [True] * 3 + [False] * 7
    assert recorder.dropped == 7
    release.set()
    recorder.close()
    assert recorder.written == 4 and recorder.error is None
    output.seek(0)
    assert sum(1 for _ in make_reader(output).iter_messages()) == 4


def test_a_message_that_cannot_be_encoded_is_lost_alone(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.ERROR, logger="robostack.recording")
    spec = ChannelSpec("/x", "json", "x", "jsonschema", b"{}")
    output = io.BytesIO()

    def broken() -> bytes:
        raise ValueError("NaN")

    with Recorder(output, clock=ManualClock()) as recorder:
        handle = recorder.channel("/x", spec)
        for i in range(5):
            recorder.record(handle, i, broken if i % 2 else b"{}")
    assert (recorder.written, recorder.unencodable, recorder.error) == (3, 2, None)
    assert len(caplog.records) == 1
